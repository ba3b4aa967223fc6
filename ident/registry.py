"""The metric registry of docs/cli.md: one name per measured or simulated quantity,
whose suffix is its unit. Definitions follow IMO MSC/Circ.1053 (turning, zig-zag, stopping) and
the ITTC recommended procedure 7.5-04-02-01 (speed loss, drift angle)."""

from dataclasses import dataclass

from .errors import UserError


@dataclass(frozen=True)
class Metric:
    name: str
    unit: str  # registry unit, the suffix of the name
    is_list: bool
    meaning: str


_M = [
    Metric("advance_m", "m", False, "advance at 90 deg heading change, from the rudder order"),
    Metric("transfer_m", "m", False, "transfer at 90 deg heading change, from the rudder order"),
    Metric("tactical_diameter_m", "m", False, "transfer at 180 deg heading change"),
    Metric("turning_diameter_m", "m", False, "diameter of the steady turning circle"),
    Metric("turning_radius_m", "m", False, "radius of the steady turning circle"),
    Metric("speed_loss_pct", "%", False, "100 (1 - U_steady / U_approach) in the steady turn"),
    Metric("drift_angle_deg", "deg", False, "steady drift angle in the turn"),
    Metric("yaw_rate_nd", "-", False, "steady r' = r L / U in the turn"),
    Metric("lateral_speed_pct", "%", False, "100 max |v| / U_approach"),
    Metric("overshoot_deg", "deg", True, "first, second, ... overshoot angle of a zig-zag"),
    Metric("execute_time_s", "s", True, "times of the 2nd, 3rd, ... rudder execute"),
    Metric("initial_turning_track_m", "m", False,
           "track reach when heading has changed by the zig-zag angle"),
    Metric("track_reach_m", "m", False, "distance along the track until stopped"),
    Metric("head_reach_m", "m", False, "distance along the initial heading until stopped"),
    Metric("stop_time_s", "s", False, "time until the ship is stopped (u = 0)"),
    Metric("zero_pitch_time_s", "s", False, "time until a CPP passes zero pitch"),
    Metric("pitch_ratio_pct", "%", True, "steady pitch per shaft, percent of design pitch"),
    Metric("run_time_s", "s", False, "straight run from rest: time to cover the distance"),
    Metric("max_speed_m_s", "m/s", False, "straight run from rest: highest speed"),
    Metric("mean_speed_m_s", "m/s", False, "straight run from rest: distance / run time"),
    Metric("time_to_speed_s", "s", False, "time from rest (or order) to 95 % of final speed"),
]

METRICS = {m.name: m for m in _M}

def metric(name):
    """The registry entry for `name`, or UserError listing the known names."""
    try:
        return METRICS[name]
    except (KeyError, TypeError):
        raise UserError(f"unknown quantity {name!r}; registry names: "
                        f"{', '.join(METRICS)}") from None


#: Default standard uncertainty of a reported value when its trial file gives none:
#: ("abs", x) in the registry unit or ("rel", fraction of the value). Sea-trial practice:
#: heading angles to about 1-2 deg (ITTC 7.5-04-02-01 recommends 0.2 deg resolution, the
#: repeatability of overshoots is worse), positions from DGPS to a few percent of the
#: distances of a turn, stopping distances and times to about 10 % (engine and sea state).
DEFAULT_SIGMA = {
    "overshoot_deg": ("abs", 2.0),
    "execute_time_s": ("rel", 0.05),
    "initial_turning_track_m": ("rel", 0.05),
    "advance_m": ("rel", 0.05), "transfer_m": ("rel", 0.05),
    "tactical_diameter_m": ("rel", 0.05), "turning_diameter_m": ("rel", 0.05),
    "turning_radius_m": ("rel", 0.05),
    "speed_loss_pct": ("abs", 5.0), "lateral_speed_pct": ("abs", 5.0),
    "drift_angle_deg": ("abs", 2.0), "yaw_rate_nd": ("rel", 0.10),
    "track_reach_m": ("rel", 0.10), "head_reach_m": ("rel", 0.10),
    "stop_time_s": ("rel", 0.10), "zero_pitch_time_s": ("rel", 0.10),
    "pitch_ratio_pct": ("abs", 5.0),
    "run_time_s": ("rel", 0.05), "max_speed_m_s": ("rel", 0.05), "mean_speed_m_s": ("rel", 0.05),
    "time_to_speed_s": ("rel", 0.20),
}


def default_sigma(name, value):
    """The default sigma (registry unit) of quantity `name` reported as `value`."""
    kind, x = DEFAULT_SIGMA[name]
    return x if kind == "abs" else max(abs(value) * x, 1e-9)
