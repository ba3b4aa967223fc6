"""IMO Standards for ship manoeuvrability, resolution MSC.137(76) (adopted 4 December 2002),
as pass/fail checks with a margin on the metrics of `shipident.manoeuvres`.

    turning ability     advance <= 4.5 L, tactical diameter <= 5 L (35 deg or max rudder)
    initial turning     10 deg rudder: track <= 2.5 L by the time the heading changed 10 deg
    yaw checking        10/10 zig-zag first overshoot  10 deg if L/V < 10 s, 20 deg if
                        L/V >= 30 s, else 5 + 0.5 L/V deg
                        10/10 zig-zag second overshoot 25 deg if L/V < 10 s, 40 deg if
                        L/V >= 30 s, else 17.5 + 0.75 L/V deg
                        20/20 zig-zag first overshoot  25 deg
    stopping ability    full-astern track reach <= 15 L (the Administration may allow more
                        for large-displacement ships, never more than 20 L)

L is the ship's length (m) and V the test speed (m/s), so L/V is in seconds. Both formulas are
continuous at L/V = 10 s and 30 s; the limits are listed by `imo_limits`. Distances are checked
in metres, angles in degrees, the registry units of the metrics they come from.
"""

import math

from .errors import UserError
from .manoeuvres import parse_spec

__all__ = ["applicability", "imo_limits", "imo_criteria", "MIN_LENGTH_M"]

#: MSC.137(76) 1.2: ships of 100 m in length and over
MIN_LENGTH_M = 100.0


def _positive(value, what):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise UserError(f"{what} {value!r} is not a number") from None
    if not math.isfinite(value) or value <= 0:
        raise UserError(f"{what} must be a positive finite number, got {value!r}")
    return value


def applicability(L, high_speed_craft=False):
    """Whether MSC.137(76) applies (its paragraph 1.2): {applies: bool, reason: str}.

    It applies to ships of 100 m in length (`L`, m) and over, and not to high-speed craft as
    defined in the HSC Code.
    """
    L = _positive(L, "ship length L")
    if high_speed_craft:
        return {"applies": False,
                "reason": "MSC.137(76) 1.2: the standards do not apply to high-speed craft"}
    if L < MIN_LENGTH_M:
        return {"applies": False,
                "reason": f"MSC.137(76) 1.2: the standards apply to ships of "
                          f"{MIN_LENGTH_M:g} m in length and over; L = {L:g} m"}
    return {"applies": True,
            "reason": f"MSC.137(76) 1.2: L = {L:g} m >= {MIN_LENGTH_M:g} m, not a high-speed craft"}


def imo_limits(L, V):
    """Numeric MSC.137(76) limits for a ship of length `L` (m) at test speed `V` (m/s).

    Returns {advance_m, tactical_diameter_m, initial_turning_track_m, stopping_track_reach_m,
    stopping_track_reach_max_m (m); overshoot_10_first_deg, overshoot_10_second_deg,
    overshoot_20_first_deg (deg); L_over_V_s (s)}.
    """
    L = _positive(L, "ship length L")
    V = _positive(V, "test speed V")
    lv = L / V
    if lv < 10.0:
        first, second = 10.0, 25.0
    elif lv >= 30.0:
        first, second = 20.0, 40.0
    else:
        first, second = 5.0 + 0.5 * lv, 17.5 + 0.75 * lv
    return {
        "L_over_V_s": lv,
        "advance_m": 4.5 * L,
        "tactical_diameter_m": 5.0 * L,
        "initial_turning_track_m": 2.5 * L,
        "overshoot_10_first_deg": first,
        "overshoot_10_second_deg": second,
        "overshoot_20_first_deg": 25.0,
        "stopping_track_reach_m": 15.0 * L,
        "stopping_track_reach_max_m": 20.0 * L,
    }


def _row(criterion, spec, metric, value, unit, limit, rule, prefix, applies):
    value, limit = float(value), float(limit)
    return {"criterion": criterion, "spec": spec, "metric": metric, "value": value,
            "unit": unit, "limit": limit, "margin": limit - value,
            "passed": bool(value <= limit), "note": prefix + rule, "rule": rule,
            "applies": applies}


def imo_criteria(L, V, metrics_by_spec, high_speed_craft=False, max_rudder_deg=35.0):
    """Check the MSC.137(76) criteria that `metrics_by_spec` allows.

    `L` ship length (m), `V` test speed (m/s), `metrics_by_spec` {spec text: metrics dict as
    `shipident.manoeuvres.compute_metrics` returns it}. Returns one row per criterion and spec,
    in the order of `metrics_by_spec`:
    {criterion, spec, metric (the metric's name, with the 0-based element of a list metric in
    brackets: ``overshoot_deg[1]``), value, unit, limit, margin (= limit - value, in `unit`),
    passed (value <= limit, so a value exactly at the limit passes with margin 0), note, rule
    (the note without the not-applicable prefix: the criterion's own text), applies}.

    Which specs feed which criterion:
      advance, tactical_diameter   every `turn:DELTA` with |DELTA| >= min(35, max_rudder_deg)
                                   (both sides are separate specs, each checked); a smaller
                                   steering angle is not assessed, since the standard asks for
                                   35 deg or the maximum rudder angle permissible at the test
                                   speed (`max_rudder_deg`, the ship's limit)
      initial_turning              `zigzag:10/10` (any first side): initial_turning_track_m
      overshoot_10_first/second    `zigzag:10/10`: overshoot_deg[0], overshoot_deg[1]
      overshoot_20_first           `zigzag:20/20`: overshoot_deg[0]
      stopping_track_reach         `crashstop` (full astern): track_reach_m
    A criterion whose metric is absent is left out. Rows are produced even where the standard
    does not apply (`applicability`); then `applies` is False and the note says why.
    """
    lim = imo_limits(L, V)
    L = float(L)
    app = applicability(L, high_speed_craft)
    prefix = "" if app["applies"] else f"not applicable ({app['reason']}); "
    rows = []

    def add(criterion, spec, metric, value, unit, limit, note):
        rows.append(_row(criterion, spec, metric, value, unit, limit, note, prefix,
                         app["applies"]))

    for text, metrics in metrics_by_spec.items():
        spec = parse_spec(text)
        metrics = metrics or {}
        if spec.kind == "turn" and abs(spec.delta_deg) >= min(35.0, max_rudder_deg):
            side = "starboard" if spec.delta_deg > 0 else "port"
            rudder = (f"{side} turn at {abs(spec.delta_deg):g} deg steering angle "
                      f"(35 deg or max rudder required)")
            if "advance_m" in metrics:
                add("advance", text, "advance_m", metrics["advance_m"], "m", lim["advance_m"],
                    f"advance <= 4.5 L = {lim['advance_m']:g} m; {rudder}")
            if "tactical_diameter_m" in metrics:
                add("tactical_diameter", text, "tactical_diameter_m",
                    metrics["tactical_diameter_m"], "m", lim["tactical_diameter_m"],
                    f"tactical diameter <= 5 L = {lim['tactical_diameter_m']:g} m; {rudder}")
        elif spec.kind == "zigzag" and spec.delta_deg == 10.0 and spec.psi_deg == 10.0:
            if "initial_turning_track_m" in metrics:
                add("initial_turning", text, "initial_turning_track_m",
                    metrics["initial_turning_track_m"], "m", lim["initial_turning_track_m"],
                    f"track <= 2.5 L = {lim['initial_turning_track_m']:g} m by 10 deg heading "
                    f"change with 10 deg rudder")
            overs = metrics.get("overshoot_deg") or []
            lv = lim["L_over_V_s"]
            if len(overs) >= 1:
                add("overshoot_10_first", text, "overshoot_deg[0]", overs[0], "deg",
                    lim["overshoot_10_first_deg"], f"10/10 first overshoot, L/V = {lv:.4g} s")
            if len(overs) >= 2:
                add("overshoot_10_second", text, "overshoot_deg[1]", overs[1], "deg",
                    lim["overshoot_10_second_deg"], f"10/10 second overshoot, L/V = {lv:.4g} s")
        elif spec.kind == "zigzag" and spec.delta_deg == 20.0 and spec.psi_deg == 20.0:
            overs = metrics.get("overshoot_deg") or []
            if overs:
                add("overshoot_20_first", text, "overshoot_deg[0]", overs[0], "deg",
                    lim["overshoot_20_first_deg"], "20/20 first overshoot <= 25 deg")
        elif spec.kind == "crashstop" and "track_reach_m" in metrics:
            add("stopping_track_reach", text, "track_reach_m", metrics["track_reach_m"], "m",
                lim["stopping_track_reach_m"],
                f"full-astern track reach <= 15 L = {lim['stopping_track_reach_m']:g} m; the "
                f"Administration may allow more for large-displacement ships, never more than "
                f"20 L = {lim['stopping_track_reach_max_m']:g} m")
    return rows
