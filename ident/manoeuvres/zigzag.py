"""The zig-zag, `zigzag:DELTA/PSI[,n=N][,first=port|starboard]` (IMO MSC/Circ.1053): rudder to
DELTA deg, reversed each time the heading deviation reaches PSI deg; the overshoots are where
the yaw rate crosses zero."""

import math
from dataclasses import dataclass

import numpy as np

from ..errors import UserError
from ..models.operation import Event
from .base import DEG, Manoeuvre, Phase, Protocol, angle, limit, number
from .geometry import Traj, lateral_speed
from .turn import lateral_peak_split, lateral_speed_at_peak

__all__ = ["ZigZag"]


@dataclass(frozen=True)
class ZigZag(Manoeuvre):
    """`zigzag:DELTA/PSI`: steering angle `delta_deg` and heading deviation `psi_deg` (deg,
    0.5..90), `n` overshoots recorded (1..20, default 5), `first` rudder side."""

    kind = "zigzag"
    produces = ("overshoot_deg", "execute_time_s", "initial_turning_track_m", "lateral_speed_pct")
    fittable = ("overshoot_deg", "execute_time_s", "initial_turning_track_m",
                "lateral_speed_pct")

    delta_deg: float
    psi_deg: float
    n: int = 5
    first: str = "starboard"

    @classmethod
    def parse(cls, text):
        head, *opts = cls.arguments(text).split(",")
        if "/" not in head:
            raise UserError(f"manoeuvre {text!r}: zigzag needs DELTA/PSI, e.g. zigzag:20/20")
        d, p = head.split("/", 1)
        delta = angle(d, "steering angle", text, 0.5, 90)
        psi = angle(p, "heading deviation", text, 0.5, 90)
        n, first = 5, "starboard"
        for opt in opts:
            key, _, val = opt.partition("=")
            key, val = key.strip(), val.strip()
            if key == "n":
                n_val = number(val, "n", text)
                if n_val != int(n_val) or not 1 <= n_val <= 20:
                    raise UserError(f"manoeuvre {text!r}: n must be a whole number 1..20")
                n = int(n_val)
            elif key == "first":
                if val not in ("port", "starboard"):
                    raise UserError(f"manoeuvre {text!r}: first must be port or starboard")
                first = val
            else:
                raise UserError(f"manoeuvre {text!r}: unknown zigzag option {key!r} (n, first)")
        return cls(text, delta_deg=delta, psi_deg=psi, n=n, first=first)

    @property
    def side(self) -> int:
        """+1 when the first rudder order is to starboard, -1 to port."""
        return 1 if self.first == "starboard" else -1

    def protocol(self, ship, t_ref, side=None, cond=None):
        s = self.side
        d, p = self.delta_deg * DEG, self.psi_deg * DEG
        phases = [Phase("first rudder order", {"delta_cmd": s * d},
                        Event("execute_2", "psi", s * p, s), limit(t_ref, 60))]
        for k in range(1, self.n + 1):
            side_k = s * (-1) ** k  # rudder side after the (k+1)-th execute
            phases.append(Phase(f"overshoot {k}", {"delta_cmd": side_k * d},
                                Event(f"overshoot_{k}", "r", 0.0, side_k), limit(t_ref, 60)))
            if k < self.n:
                phases.append(Phase(f"swing {k}", {"delta_cmd": side_k * d},
                                    Event(f"execute_{k + 2}", "psi", side_k * p, side_k),
                                    limit(t_ref, 60)))
        return Protocol(self, tuple(phases), "approach", s)

    def measure(self, tr: Traj, L, U0):
        """Metrics of a zig-zag (first rudder order to `first`):

        execute_time_s       times of the 2nd, 3rd, ... rudder executes: the heading passes
                             +PSI, -PSI, +PSI, ... (-PSI first for first=port), each side
                             searched after the previous swing has turned back
        overshoot_deg        for each of those executes, |psi| at the next zero of the yaw
                             rate minus PSI
        initial_turning_track_m  path length from t = 0 until |psi| first reaches PSI
        lateral_speed_pct    100 max|v| / U0 over the run

        Both lists hold at most `n` values, as many as the trajectory contains; an execute
        whose swing has not turned back by the last row has no overshoot yet.
        """
        psi = tr.col("psi")
        PSI = math.radians(self.psi_deg)
        side = 1.0 if self.first == "starboard" else -1.0
        out = {}
        executes, overshoots = [], []
        after = tr.t_start
        # The k-th execute (k = 2, 3, ...) is where the heading passes the threshold on the
        # side the rudder last pointed to; the swing then stops where the yaw rate changes
        # sign, and the next execute is on the other side.
        while len(executes) < self.n:
            t_exec = tr.cross_col("psi", PSI, +1, after, sign=side)
            if t_exec is None:
                break
            executes.append(t_exec)
            t_peak = tr.cross_col("r", 0.0, -1, t_exec, sign=side)
            if t_peak is None:
                break
            overshoots.append(math.degrees(abs(tr.at("psi", t_peak)) - PSI))
            after, side = t_peak, -side
        if executes:
            out["execute_time_s"] = executes
        if overshoots:
            out["overshoot_deg"] = overshoots
        t_first = tr.cross(np.abs(psi), PSI, +1)
        if t_first is not None:
            out["initial_turning_track_m"] = tr.track_to(t_first)
        out.update(lateral_speed(tr, U0))
        return out

    def boundary_quantities(self, side, ends, cum_t, U0, L, names, track=True,
                            events=None):
        """Phases: execute_2, overshoot_1, execute_3, overshoot_2, ..., overshoot_n."""
        i = {n: k for k, n in enumerate(names)}
        s, PSI = self.side, self.psi_deg * DEG
        out = {
            "execute_time_s": [cum_t[2 * k] for k in range(self.n)],
            "overshoot_deg": [(s * (-1) ** k * ends[2 * k + 1][i["psi"]] - PSI) / DEG
                              for k in range(self.n)],
        }
        if track:
            out["initial_turning_track_m"] = ends[0][len(names)]
        out["lateral_speed_pct"] = lateral_speed_at_peak(ends, U0, i, events)
        return out

    def transcription_splits(self, traj, quantities=()):
        """The largest lateral speed, where the rate of v is zero (lateral_speed_pct)."""
        return lateral_peak_split(traj) if "lateral_speed_pct" in quantities else []
