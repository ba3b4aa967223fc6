"""Physical ranges of a run, relative to the ship (docs/cli.md, "Physical ranges").

`check_conditions` refuses operating conditions no trial or model is meant for (a UserError,
exit 1, naming the condition as the user wrote it); `check_rudder` refuses a rudder order
beyond the ship's limit (the run would clip it and still carry the spec's label);
`check_metrics` ends a run whose metrics leave the physical ranges (a ManoeuvreError, exit 2,
with the reason), so no absurd number is printed as a result.

The thresholds and their reasons:

* approach speed `u0` at most U_MAX_SERVICE (2) times the ship's service speed: the hull
  and propulsor estimates are fitted at and below the service Froude number; at twice of it
  a displacement hull is far up its wave-resistance hump.
* current at most CURRENT_MAX_SERVICE (1) times the service speed: a ship cannot stem a
  current faster than itself, and the trial standards (ITTC 7.5-04-02-01, IMO MSC/Circ.1053)
  treat a current as a small correction of a run in deep, calm water.
* wind at most WIND_MAX_SERVICE (15) times the service speed: the wind force is about
  (rho_air / rho_water) (A_wind / A_lateral) (V_wind / U)^2 of the hull's, which reaches the
  hull's own at about 15 to 30 times U; beyond, the ship is blown off, not manoeuvring (the
  built-in ships' winds of 15 m/s are 1.3 times the catamaran's service speed; hurricane
  force, 33 m/s, is 4 times a 16-knot ship's).
* waves: a steepness H / lambda above WAVE_STEEPNESS_MAX (1/7, Stokes' limit) breaks.
* depth: the keel must clear the bottom (depth above the draught).
* metrics: finite; a speed loss within [SPEED_LOSS_MIN_PCT, 100] % (a turn gains no speed
  from a steady approach; the small negative margin allows an approach that is not
  steady); a lateral speed within [0, 100] % of the approach speed; lengths within
  LENGTH_MAX_L (200) ship lengths (a crash stop of a VLCC takes 15 to 20).
"""

import math

from .conditions import Conditions
from .errors import ManoeuvreError, UserError
from .manoeuvres import DEG

U_MAX_SERVICE = 2.0
CURRENT_MAX_SERVICE = 1.0
WIND_MAX_SERVICE = 15.0
WAVE_STEEPNESS_MAX = 1.0 / 7.0
SPEED_LOSS_MIN_PCT = -5.0
LENGTH_MAX_L = 200.0


def check_conditions(ship, cond: Conditions) -> None:
    """Refuse conditions outside the ship's physical ranges (module docstring).

    Parameters
    ----------
    ship : shipident.models.Ship
        The ship; its service speed `U_service` (m/s) and draught (`const["d"]`, m) set the
        ranges.
    cond : Conditions
        The run's conditions (SI).

    Raises
    ------
    UserError
        Naming the condition (as `condition 'NAME'`), its value and the limit.
    """
    us = ship.U_service
    if cond.u0 is not None and cond.u0 > U_MAX_SERVICE * us:
        raise UserError(f"condition 'u0': {cond.u0:g} m/s is above {U_MAX_SERVICE:g} times "
                        f"the service speed of ship {ship.name!r} ({us:.4g} m/s)")
    for key, factor in (("current", CURRENT_MAX_SERVICE), ("wind", WIND_MAX_SERVICE)):
        value = getattr(cond, key)
        if value is not None and value[0] > factor * us:
            raise UserError(f"condition {key!r}: {value[0]:g} m/s is above {factor:g} times "
                            f"the service speed of ship {ship.name!r} ({us:.4g} m/s)")
    if cond.waves is not None and cond.waves[0] > WAVE_STEEPNESS_MAX * cond.waves[1]:
        raise UserError(f"condition 'waves': height {cond.waves[0]:g} m over length "
                        f"{cond.waves[1]:g} m is steeper than 1/7 (such a wave breaks)")
    draught = getattr(ship, "const", {}).get("d")
    if cond.depth is not None and draught is not None and not cond.depth > draught:
        raise UserError(f"condition 'depth': {cond.depth:g} m is not above the draught "
                        f"of ship {ship.name!r} ({draught:g} m): the ship is aground")


def check_rudder(ship, spec, phases) -> None:
    """Refuse a rudder order beyond the ship's limit (`ship.delta_max`, rad).

    Parameters
    ----------
    ship : shipident.models.Ship
    spec : Manoeuvre
        The manoeuvre, named in the message as written.
    phases : sequence of Phase
        Its phase chain; orders by control name, the rudder `delta_cmd` in rad.

    Raises
    ------
    UserError
        Naming the spec, the angle (deg) and the ship's limit (deg).
    """
    limit = ship.delta_max
    for phase in phases:
        delta = phase.orders.get("delta_cmd")
        if delta is not None and abs(float(delta)) > limit * (1 + 1e-9):
            raise UserError(f"{spec}: a rudder angle of {float(delta) / DEG:g} deg is beyond "
                            f"the limit of ship {ship.name!r} ({limit / DEG:g} deg)")


def check_metrics(ship, spec, metrics: dict) -> None:
    """End a run whose metrics leave the physical ranges (module docstring).

    Parameters
    ----------
    ship : shipident.models.Ship
        The ship; its length `L` (m) scales the length limit.
    spec : Manoeuvre
    metrics : dict
        Registry name -> value (a list for list metrics), registry units.

    Raises
    ------
    ManoeuvreError
        Naming the metric, its value and the range it left.
    """
    for name, value in metrics.items():
        values = value if isinstance(value, (list, tuple)) else [value]
        for v in values:
            v = float(v)
            if not math.isfinite(v):
                _absurd(spec, name, v, "is not finite (the model diverged)")
            if name == "speed_loss_pct" and not SPEED_LOSS_MIN_PCT <= v <= 100.0:
                _absurd(spec, name, v, f"is outside [{SPEED_LOSS_MIN_PCT:g}, 100] %")
            if name == "lateral_speed_pct" and not 0.0 <= v <= 100.0:
                _absurd(spec, name, v, "is outside [0, 100] % of the approach speed")
            if name.endswith("_m") and abs(v) > LENGTH_MAX_L * ship.L:
                _absurd(spec, name, v, f"is beyond {LENGTH_MAX_L:g} ship lengths "
                        f"({LENGTH_MAX_L * ship.L:g} m)")


def _absurd(spec, name, value, why):
    raise ManoeuvreError(f"{spec}: the run left the physical ranges: {name} = {value:.4g} "
                         f"{why}; the model is outside its range for these conditions")
