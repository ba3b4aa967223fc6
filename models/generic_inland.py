"""The generic kind `ship: inland`: a single-screw inland vessel with a ducted propeller (Ka4-70
in nozzle 19A, or the pump-propeller scenario of HERSO 1's case 5), built from a trial file's
own particulars by the HERSO 1 model family of seed 002 (`shipident.models.herso.
assemble_inland`); the built-in `herso1` is such a file (trialdata/herso1.yaml, every case):
the seed-002 cross-flow hull on Holtrop & Mennen's resistance, momentum-thickness added masses,
a power-limited directly driven shaft, coefficient rudder(s) of the file's rudder type and a bow
thruster (assumed, unused by the standard manoeuvres; `model.bow_thruster` gives its own).

A file with cases is built in one of them (the first when none is given): each case's changes
are particulars, so a retrofit changes the rudder system (`rudder_type`, `n_rudders`, `AR_m2`)
or the propulsor (`propulsor`) as any particular; the sources name the case.

Every parameter is, as for `ship: mmg` (shipident.models.generic): given (the file's
`model.values`, or a particular), an estimate from the particulars (the HERSO 1 builder's
formulas, each naming its source), or a default (an assumed value, its source saying why).
These estimates carry no regression scatter: a fit uses its default priors for them
(shipident.identification.space). The hull form is a box-like inland hull unless the file
gives `CM`, `CWP`, `lcb_pct`, `LWL_m` (the HERSO 1 assumptions, herso_hull).
"""

import math
from functools import lru_cache

from shipident.errors import UserError

from .generic import apply_values, check_required
from .herso import (
    CITATIONS,
    PROPULSORS,
    RUDDER_KIND,
    assemble_inland,
    herso_hull,
    inland_parameters,
    propulsor_characteristic,
)
from .parameters import ParameterSet
from .propulsors import bow_thruster_parameters
from .shipdata import ShipData

KMH = 1.0 / 3.6
KNOT = 1852.0 / 3600.0

INLAND_REQUIRED = ("Lpp_m", "B_m", "T_m", "displacement_t", "rho_kg_m3", "Cb", "Dp_m", "PD",
                   "Z_blades", "AR_m2", "n_rudders", "rudder_type", "HR_m", "rpm_max_rpm",
                   "power_kW", "delta_max_deg", "rudder_rate_deg_s")
#: the service speed: one of these is needed
INLAND_EITHER = (("speed_km_h", "speed_kn", "speed_m_s", "design_speed_km_h"),)
#: the order they are read in: a design speed first, where it is not the service speed
#: (HERSO 1: 18 km/h solo, seed 002 Sec. 5, against the 11 km/h of Table 1 pushing a barge)
SPEED_ORDER = ("design_speed_km_h", "speed_m_s", "speed_kn", "speed_km_h")
#: read when given: waterline length, centre of gravity, the hull form of herso_hull and the
#: propulsor (PROPULSORS, default the first)
INLAND_OPTIONAL = ("LWL_m", "xG_m", "CM", "CWP", "lcb_pct", "propulsor")
INLAND_MODEL_KEYS = ("values", "rudder", "bow_thruster")
#: the parameters taken from a particular as it is (origin "given")
FROM_PARTICULARS = ("D_P", "P_max", "A_R")

#: HERSO 1 case 1 (trialdata/herso1.yaml) as a generic inland file would give it: only to
#: list the kind's parameter names (they do not depend on the values)
_NAMES_PARTICULARS = {"Lpp_m": 83.5, "LWL_m": 84.5, "B_m": 9.5, "T_m": 2.7,
                      "displacement_t": 1977.5, "rho_kg_m3": 1000.0, "Cb": 0.9, "Dp_m": 1.55,
                      "PD": 1.175, "Z_blades": 4, "AR_m2": 10.08, "n_rudders": 4,
                      "rudder_type": "conventional profile", "HR_m": 1.8, "rpm_max_rpm": 393.0,
                      "power_kW": 780.0, "delta_max_deg": 35.0, "rudder_rate_deg_s": 4.0,
                      "speed_km_h": 18.0}


_SPEED_UNITS = {"design_speed_km_h": (KMH, "km/h"), "speed_m_s": (1.0, "m/s"),
                "speed_kn": (KNOT, "kn"), "speed_km_h": (KMH, "km/h")}


def _speed(data):
    """The service speed (m/s) and where it comes from: "SOURCE, VALUE UNIT"."""
    name = next(k for k in SPEED_ORDER if k in data)
    factor, unit = _SPEED_UNITS[name]
    value = float(data[name])
    source = data.sources.get(name, f"{data.where} particular {name}")
    return value * factor, f"{source}, {value:g} {unit}"


def _case(data):
    """The case to build (None for a file without cases; the first when none is given) and
    a note for the title."""
    if not data.cases:
        return None, ""
    if data.case is None:
        first = min(data.cases)
        return first, f"no case given: case {first}, the first"
    if data.case not in data.cases:
        raise UserError(f"{data.where}: ship {data.name!r}: unknown case {data.case!r}; cases: "
                        f"{', '.join(str(c) for c in sorted(data.cases))}")
    return data.case, ""


def _hull_source(form, data):
    """What the hull form came from: given values first, then the assumed ones (HERSO 1's)."""
    given, assumed = [], []
    for k, label, default in (("CM", "C_M", 0.99), ("CWP", "C_WP", 0.93),
                              ("lcb_pct", "lcb", 1.0)):
        text = (f"lcb {form.get(k, default):+g} %" if k == "lcb_pct"
                else f"{label} {form.get(k, default):g}")
        (given if k in form else assumed).append(text)
    if "LWL_m" not in data:
        assumed.append("L_WL = Lpp_m")
    return ", ".join([f"{g} given" for g in given] + ([f"{', '.join(assumed)} assumed"]
                                                     if assumed else []))


def inland_parts(data: ShipData):
    """(case, hull, characteristic, ParameterSet, U_ref m/s, n_max 1/s) of a generic inland
    ship, before `model.values` and `model.bow_thruster` (UserError for a missing particular,
    an unknown rudder type or propulsor, or a case the file does not have)."""
    check_required(data, "inland", INLAND_REQUIRED, INLAND_EITHER)
    case, _ = _case(data)
    if data["rudder_type"] not in RUDDER_KIND:
        raise UserError(f"{data.where}: particulars: rudder_type {data['rudder_type']!r} "
                        f"unknown for ship kind 'inland' (known: {', '.join(RUDDER_KIND)})")
    propulsor = data["propulsor"] if "propulsor" in data else PROPULSORS[0]
    if propulsor not in PROPULSORS:
        raise UserError(f"{data.where}: particulars: propulsor {propulsor!r} unknown for ship "
                        f"kind 'inland' (known: {', '.join(PROPULSORS)})")
    U_ref, speed_src = _speed(data)
    n_max = float(data["rpm_max_rpm"]) / 60.0
    form = {k: float(data[k]) for k in ("CM", "CWP", "lcb_pct") if k in data}
    hull = herso_hull(data, C_M=form.get("CM", 0.99), C_WP=form.get("CWP", 0.93),
                      lcb=form.get("lcb_pct", 1.0),
                      L_WL=float(data["LWL_m"]) if "LWL_m" in data else float(data["Lpp_m"]))
    params = inland_parameters(data, case, hull, U_ref, speed_source=speed_src,
                               hull_source=_hull_source(form, data))
    char = propulsor_characteristic(propulsor, data, n_max, params["w_P0"].value)
    return case, hull, char, params, U_ref, n_max


def build_inland(data: ShipData):
    """A generic inland ship from its particulars (module docstring).

    Parameters
    ----------
    data : ShipData
        Particulars INLAND_REQUIRED, one of INLAND_EITHER, any of INLAND_OPTIONAL; `model`
        {values: {name: {value, source}}}.

    Returns
    -------
    Ship
    """
    case, hull, char, params, U_ref, n_max = inland_parts(data)
    bt = (data.model or {}).get("bow_thruster")
    if bt:  # the file's bow thruster in place of the assumed one (same model, BowThruster)
        src = bt.get("source") or f"{data.where} model.bow_thruster"
        own = {q.name: q for q in bow_thruster_parameters(
            T_max=1e3 * float(bt["force_kN"]), x_BT=float(bt["x_m"]), source=src)}
        params = ParameterSet([own.get(p.name, p) for p in params])
    params = apply_values(params, data, origin_of=lambda p: _origin(p, data))
    title = data.title
    if case is not None:
        note = _case(data)[1]
        title = f"{data.title} -- case {case}: {data.cases[case]}" + (f" ({note})" if note
                                                                        else "")
    ship = assemble_inland(data, case, title, hull, char, params, U_ref, n_max,
                           math.radians(float(data["rudder_rate_deg_s"])), CITATIONS)
    cp = hull.prismatic
    ship.validity = ([] if cp <= 0.85 else
                     [f"outside the range of Holtrop & Mennen 1982: C_P = {cp:.3g} above 0.85 "
                      "(estimates of the resistance, hence R, m_x and the cross-flow hull)"])
    return ship


def _origin(p, data):
    """given: a particular of the file as it is, or the file's bow thruster; default: an
    assumed value; else an estimate from the particulars."""
    bt = (data.model or {}).get("bow_thruster")
    if (p.name in FROM_PARTICULARS or (p.name == "x_G" and "xG_m" in data)
            or (bt and p.name in ("BT_T_max", "x_BT"))):
        return "given"
    return "default" if p.source.startswith("assumed") else "estimate"


@lru_cache(maxsize=1)
def inland_parameter_names() -> tuple:
    """The parameter names of `ship: inland`, in order."""
    data = ShipData(name="inland", title="", particulars=_NAMES_PARTICULARS, where="")
    return inland_parts(data)[3].names


BUILDERS = {"inland": build_inland}
