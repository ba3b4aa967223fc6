"""Manoeuvre protocols as data: a chain of phases, each with constant control orders and an
event that ends it. The forward simulator (`shipident.simulation`) and the multiple-shooting
transcription read the same objects, so a zig-zag means the same thing in a prediction and in
a fit.

Events follow IMO MSC/Circ.1053: a turning circle is timed from the rudder order and passes
90 deg (advance, transfer) and 180 deg (tactical diameter) of heading change; a zig-zag reverses
the rudder when the heading deviation reaches the threshold and records the overshoot where
the yaw rate crosses zero; a stop ends when the ship's forward speed reaches zero.
"""

import math
from dataclasses import dataclass, field

from .errors import UserError
from .models.operation import Event

DEG = math.pi / 180.0


@dataclass(frozen=True)
class Phase:
    """Constant control orders (by control name, SI) held until `event` or `max_time` (s)."""

    name: str
    orders: dict
    event: Event
    max_time: float


@dataclass(frozen=True)
class Protocol:
    """A manoeuvre as a phase chain. `start` is "approach" (steady straight run at u0) or
    "rest" (u = 0). `side` is +1 for a manoeuvre whose first turn is to starboard, -1 to port."""

    spec: object
    phases: tuple
    start: str = "approach"
    side: int = 1
    notes: tuple = field(default_factory=tuple)


def _limit(t_ref, factor):
    return factor * t_ref


def build_protocol(spec, ship, t_ref, side=None, cond=None):
    """The phase chain of `spec` (a ManoeuvreSpec) for `ship`.

    `t_ref` (s) scales the phase time limits (L / U of the approach); `side` overrides the
    direction of a turn with zero rudder (found by the simulator from the ship's asymmetry);
    `cond` (Conditions) is passed to the ship's operation for crash stops and stop sequences.
    Raises UserError for a manoeuvre the ship cannot perform.
    """
    kind = spec.kind
    if kind == "turn":
        s = side if spec.delta_deg == 0 else (1 if spec.delta_deg > 0 else -1)
        if s is None:
            raise UserError(f"{spec}: the turn direction of a zero-rudder turn is unknown")
        delta = spec.delta_deg * DEG
        o = {"delta_cmd": delta}
        # 540 deg: the last full circle (180..540 deg) is past the transient, so the final
        # row is a steady turn (checked by the simulator against the 450 deg values).
        phases = tuple(
            Phase(f"turn to {a} deg", o, Event(f"psi_{a}", "psi", s * a * DEG, s), _limit(t_ref, 150))
            for a in (90, 180, 360, 540))
        return Protocol(spec, phases, "approach", s)
    if kind == "zigzag":
        s = 1 if spec.first == "starboard" else -1
        d, p = spec.delta_deg * DEG, spec.psi_deg * DEG
        phases = [Phase("first rudder order", {"delta_cmd": s * d},
                        Event("execute_2", "psi", s * p, s), _limit(t_ref, 60))]
        for k in range(1, spec.n + 1):
            side_k = s * (-1) ** k  # rudder side after the (k+1)-th execute
            phases.append(Phase(f"overshoot {k}", {"delta_cmd": side_k * d},
                                Event(f"overshoot_{k}", "r", 0.0, side_k), _limit(t_ref, 60)))
            if k < spec.n:
                phases.append(Phase(f"swing {k}", {"delta_cmd": side_k * d},
                                    Event(f"execute_{k + 2}", "psi", side_k * p, side_k),
                                    _limit(t_ref, 60)))
        return Protocol(spec, tuple(phases), "approach", s)
    if kind in ("crashstop", "stop"):
        phases = []
        for name, orders, event, max_time in ship.operation.stop_phases(ship, spec, cond, t_ref):
            phases.append(Phase(name, dict(orders), event or Event("stopped", "u", 0.0, -1),
                                max_time))
        return Protocol(spec, tuple(phases), "approach", 1)
    if kind == "straightrun":
        return Protocol(spec, (Phase("run from rest", {}, Event("distance", "x0", spec.distance_m, 1),
                                     _limit(t_ref, 400)),), "rest", 1)
    if kind == "accel":
        return Protocol(spec, (), "rest", 1, ("accel phases are set by the simulator",))
    if kind == "williamson":
        d = spec.delta_deg * DEG
        phases = (
            Phase("rudder hard over", {"delta_cmd": d}, Event("psi_60", "psi", 60 * DEG, 1),
                  _limit(t_ref, 60)),
            Phase("rudder to the other side", {"delta_cmd": -d},
                  Event("psi_-160", "psi", -160 * DEG, -1), _limit(t_ref, 150)),
            Phase("rudder midships", {"delta_cmd": 0.0}, Event("steadied", "r", 0.0, 1),
                  _limit(t_ref, 60)),
        )
        return Protocol(spec, phases, "approach", 1)
    raise UserError(f"{spec}: the {kind} manoeuvre is not implemented yet")


#: an acceleration runs until this fraction of the steady final speed; its last row is the
#: "final speed" of the metrics (0.1 % below the asymptote, which is never reached)
ACCEL_FINAL_FRACTION = 0.999


def accel_protocol(spec, t_ref, U_final, speed_fraction=0.95):
    """Acceleration from rest: to `speed_fraction` of the run's final speed (the metric
    time_to_speed_s ends exactly at that event), then on to ACCEL_FINAL_FRACTION of the steady
    speed `U_final` (m/s)."""
    f1 = speed_fraction * ACCEL_FINAL_FRACTION
    return Protocol(spec, (
        Phase(f"accelerate to {100 * speed_fraction:g} % of final speed", {},
              Event("speed_to", "U", f1 * U_final, 1, of_final=f1), _limit(t_ref, 400)),
        Phase("accelerate to the final speed", {},
              Event("speed_final", "U", ACCEL_FINAL_FRACTION * U_final, 1,
                    of_final=ACCEL_FINAL_FRACTION), _limit(t_ref, 400)),
    ), "rest", 1)
