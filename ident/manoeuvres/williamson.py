"""The Williamson turn, `williamson[:DELTA]` (man-overboard recovery): rudder hard over to
DELTA deg (default 35) to starboard; at 60 deg of heading change hard over to the other side;
20 deg short of the reciprocal course (-160 deg) rudder midships, and the ship swings on to the
reciprocal course (-180 deg), where the run ends.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..models.operation import Event
from .base import DEG, Manoeuvre, Phase, Protocol, angle, limit
from .geometry import Traj, lateral_speed

__all__ = ["Williamson"]


@dataclass(frozen=True)
class Williamson(Manoeuvre):
    """`williamson[:DELTA]`: steering angle `delta_deg` (deg, 0.5..90, default 35)."""

    kind = "williamson"
    produces = ("advance_m", "transfer_m", "lateral_speed_pct")

    delta_deg: float = 35.0

    @classmethod
    def parse(cls, text):
        rest = cls.arguments(text)
        return cls(text, delta_deg=angle(rest, "steering angle", text, 0.5, 90) if rest else 35.0)

    def protocol(self, ship, t_ref, side=None, cond=None):
        d = self.delta_deg * DEG
        phases = (
            Phase("rudder hard over", {"delta_cmd": d}, Event("psi_60", "psi", 60 * DEG, 1),
                  limit(t_ref, 60)),
            Phase("rudder to the other side", {"delta_cmd": -d},
                  Event("psi_-160", "psi", -160 * DEG, -1), limit(t_ref, 150)),
            Phase("rudder midships", {"delta_cmd": 0.0},
                  Event("reciprocal", "psi", -180 * DEG, -1), limit(t_ref, 60)),
        )
        return Protocol(self, phases, "approach", 1)

    def measure(self, tr: Traj, L, U0):
        """advance_m, transfer_m when |psi| first reaches 90 deg (the swing goes to one side
        and then through the original heading to the other, so the 90 deg point may be on
        either side); lateral_speed_pct."""
        out = {}
        t90 = tr.cross(np.abs(tr.col("psi")), math.pi / 2, +1)
        if t90 is not None:
            out["advance_m"] = tr.at("x0", t90)
            out["transfer_m"] = abs(tr.at("y0", t90))
        out.update(lateral_speed(tr, U0))
        return out
