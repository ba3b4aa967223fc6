"""The turning circle, `turn:DELTA` (IMO MSC/Circ.1053): rudder to DELTA deg (< 0 to port)
from a steady approach, timed from the rudder order through 90, 180, 360 and 540 deg of
heading change. `turn:0` turns on differential thrust; the simulator finds its direction."""

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ManoeuvreError, UserError
from ..models.operation import RATE, Event
from .base import DEG, Manoeuvre, Phase, Protocol, angle, boundary_math, limit
from .geometry import (
    LATERAL_PEAK_EVENT,
    Traj,
    fit_circle,
    lateral_peak_time,
    lateral_speed,
    pitch_columns,
)

__all__ = ["Turn", "geometric_turning_radius", "STEADY_TURN_HEADING_RAD"]

#: heading change (rad) a turn must reach before its last row counts as the steady turn. The
#: tolerance absorbs round-off when the simulator stops exactly at a 360 deg event.
STEADY_TURN_HEADING_RAD = 2.0 * math.pi
_HEADING_TOL_RAD = 1e-9


def _turn_sign(spec, psi):
    """+1 for a turn to starboard, -1 to port: the sign of the steering angle, or, for
    `turn:0` (turning on differential thrust), the sign of the heading change at the end."""
    if spec.delta_deg:
        return 1.0 if spec.delta_deg > 0 else -1.0
    return -1.0 if psi[-1] < 0 else 1.0


def geometric_turning_radius(spec: "Turn", traj) -> float | None:
    """Radius (m) of the circle fitted by least squares to the midship positions over the
    last full revolution (heading within 360 deg of its final value), or None if the heading
    did not change by 360 deg.

    A check on `turning_radius_m` = U/|r| at the last row: both agree when the turn is steady
    and there is no current (a current drifts the track and distorts the circle, so the fitted
    circle then differs from U/r). Not a registry metric; the simulator may compare the two.
    """
    psi = np.asarray(traj["psi"], dtype=float)
    if psi.size < 3:
        return None
    heading = _turn_sign(spec, psi) * psi
    if heading.max() < STEADY_TURN_HEADING_RAD - _HEADING_TOL_RAD:
        return None
    last = heading >= heading[-1] - 2.0 * math.pi
    _, _, radius = fit_circle(np.asarray(traj["x0"], dtype=float)[last],
                              np.asarray(traj["y0"], dtype=float)[last])
    return radius


@dataclass(frozen=True)
class Turn(Manoeuvre):
    """`turn:DELTA`: steering angle `delta_deg` (deg, -90..90, < 0 to port)."""

    kind = "turn"
    produces = ("advance_m", "transfer_m", "tactical_diameter_m", "turning_diameter_m",
                "turning_radius_m", "speed_loss_pct", "drift_angle_deg", "yaw_rate_nd",
                "lateral_speed_pct", "pitch_ratio_pct")
    fittable = ("advance_m", "transfer_m", "tactical_diameter_m", "turning_diameter_m",
                "turning_radius_m", "speed_loss_pct", "drift_angle_deg", "yaw_rate_nd",
                "pitch_ratio_pct", "lateral_speed_pct")

    delta_deg: float

    @classmethod
    def parse(cls, text):
        rest = cls.arguments(text)
        if not rest:
            raise UserError(f"manoeuvre {text!r}: turn needs a steering angle, e.g. turn:35")
        return cls(text, delta_deg=angle(rest, "steering angle", text, -90, 90))

    def protocol(self, ship, t_ref, side=None, cond=None):
        s = side if self.delta_deg == 0 else (1 if self.delta_deg > 0 else -1)
        if s is None:
            raise UserError(f"{self}: the turn direction of a zero-rudder turn is unknown")
        o = {"delta_cmd": self.delta_deg * DEG}
        # 540 deg: the last full circle (180..540 deg) is past the transient, so the final
        # row is a steady turn (checked by `result_notes` against the 450 deg values).
        phases = tuple(
            Phase(f"turn to {a} deg", o, Event(f"psi_{a}", "psi", s * a * DEG, s),
                  limit(t_ref, 150))
            for a in (90, 180, 360, 540))
        return Protocol(self, phases, "approach", s)

    def plan(self, run):
        """A zero-rudder turn asks the simulator which way the ship turns."""
        if self.delta_deg != 0:
            return super().plan(run)
        side = run.turn_side()
        if side is None:
            raise ManoeuvreError("turn:0: the ship does not turn without rudder (symmetric "
                                 "thrust); a zero-rudder turn needs differential thrust")
        note = f"zero-rudder turn: the ship turns to {'starboard' if side > 0 else 'port'}"
        return self.protocol(run.ship, run.t_ref, side=side, cond=run.cond), [note]

    def result_notes(self, traj):
        """Warn when the turn is not steady over its last half circle (r changes > 1 %)."""
        r = np.asarray(traj["r"])
        psi = np.abs(np.asarray(traj["psi"]))
        i450 = int(np.searchsorted(psi, 450 * DEG)) if psi[-1] > 450 * DEG else None
        if i450 is None or i450 >= len(r):
            return []
        change = abs(r[-1] - r[i450]) / max(abs(r[-1]), 1e-12)
        if change > 0.01:
            return [f"turn not steady: yaw rate changed {100 * change:.1f} % between 450 and "
                    "540 deg"]
        return []

    def measure(self, tr: Traj, L, U0):
        """Metrics of a turn (DELTA < 0 to port; for `turn:0` the direction is the sign of the
        final heading change):

        advance_m            x0 when the heading change first reaches 90 deg
        transfer_m           |y0| at that moment
        tactical_diameter_m  |y0| when the heading change first reaches 180 deg

        Steady quantities, taken at the LAST ROW and reported only when the heading change
        has reached at least 360 deg (the simulator runs the turn on until it is steady):

        turning_radius_m     U / |r| (midship moves on a circle of radius U/r when steady);
                             `geometric_turning_radius` gives the circle fitted to the last
                             revolution as a check, and agrees without current
        turning_diameter_m   2 turning_radius_m
        speed_loss_pct       100 (1 - U / U0)
        drift_angle_deg      |atan2(-v, u)|
        yaw_rate_nd          |r| L / U
        pitch_ratio_pct      final pitch per shaft (% of design), if pitch columns exist
        lateral_speed_pct    100 max|v| / U0 over the run
        """
        psi = tr.col("psi")
        s = _turn_sign(self, psi)
        out = {}
        t90 = tr.cross_col("psi", math.pi / 2, +1, sign=s)
        if t90 is not None:
            out["advance_m"] = tr.at("x0", t90)
            out["transfer_m"] = abs(tr.at("y0", t90))
        t180 = tr.cross_col("psi", math.pi, +1, sign=s)
        if t180 is not None:
            out["tactical_diameter_m"] = abs(tr.at("y0", t180))
        # the largest heading change in the turning direction (rad) from t = 0 (rows are in
        # time order); s * max or -min of psi: negation is exact
        run = psi[int(tr.t.searchsorted(tr.t_start, side="left")):]
        reached = run.max() if s > 0 else -run.min()
        if reached >= STEADY_TURN_HEADING_RAD - _HEADING_TOL_RAD:
            u, v, r, U = (float(tr.col(c)[-1]) for c in ("u", "v", "r", "U"))
            if r != 0.0:
                out["turning_radius_m"] = U / abs(r)
                out["turning_diameter_m"] = 2.0 * U / abs(r)
            if U0 > 0:
                out["speed_loss_pct"] = 100.0 * (1.0 - U / U0)
            out["drift_angle_deg"] = abs(math.degrees(math.atan2(-v, u)))
            if U > 0:
                out["yaw_rate_nd"] = abs(r) * L / U
            cols = pitch_columns(tr.df)
            if cols:
                out["pitch_ratio_pct"] = [float(tr.col(c)[-1]) for c in cols]
        out.update(lateral_speed(tr, U0))
        return out

    def boundary_quantities(self, side, ends, cum_t, U0, L, names, track=True,
                            events=None):
        """Phases end at 90, 180, 360 and 540 deg; the steady quantities are the last end's
        (pitch_ratio_pct: the pitch states per shaft there, for a ship with pitch states);
        lateral_speed_pct is |v| at the transcription's event `lateral_peak`
        (`transcription_splits`), or at the last end where |v| is largest there."""
        i = {n: k for k, n in enumerate(names)}
        sqrt, atan2 = boundary_math(ends[0])
        s = side
        e90, e180, last = ends[0], ends[1], ends[-1]
        pitch = pitch_columns(dict.fromkeys(names))  # the measure's columns, port first
        U = sqrt(last[i["u"]] ** 2 + last[i["v"]] ** 2)
        return {
            "advance_m": e90[i["x0"]],
            "transfer_m": s * e90[i["y0"]],
            "tactical_diameter_m": s * e180[i["y0"]],
            "turning_radius_m": U / (s * last[i["r"]]),
            "turning_diameter_m": 2 * U / (s * last[i["r"]]),
            "speed_loss_pct": 100 * (1 - U / U0),
            "drift_angle_deg": s * atan2(-last[i["v"]], last[i["u"]]) / DEG,
            "yaw_rate_nd": s * last[i["r"]] * L / U,
            **({"pitch_ratio_pct": [last[i[c]] for c in pitch]} if pitch else {}),
            "lateral_speed_pct": lateral_speed_at_peak(ends, U0, i, events),
        }

    def transcription_splits(self, traj, quantities=()):
        """The largest lateral speed, where the rate of v is zero (lateral_speed_pct)."""
        return lateral_peak_split(traj) if "lateral_speed_pct" in quantities else []


def lateral_peak_split(traj) -> list:
    """The transcription split at the largest |v| of `traj` (`Manoeuvre.transcription_splits`):
    [(t, Event LATERAL_PEAK_EVENT: dv/dt = 0)], or [] where that largest |v| is not inside the
    run."""
    t = lateral_peak_time(Traj(traj))
    return [] if t is None else [(t, Event(LATERAL_PEAK_EVENT, RATE + "v", 0.0, 0))]


def lateral_speed_at_peak(ends, U0, i, events):
    """100 |v| / U0 (percent) at the transcription's event `LATERAL_PEAK_EVENT`, else at the
    last end (where the forward run's |v| is largest when there is no peak inside)."""
    sqrt, _ = boundary_math(ends[0])
    x = (events or {}).get(LATERAL_PEAK_EVENT, (ends[-1],))[0]
    return 100 * sqrt(x[i["v"]] ** 2) / U0
