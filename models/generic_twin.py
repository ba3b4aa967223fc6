"""The generic kind `ship: twin_screw`: a twin-screw, twin-rudder ship with controllable-pitch
propellers on medium-speed (4-stroke) or slow-speed (2-stroke) diesels at constant
revolutions, built from a trial file's own particulars by the seed-001 RoRo model family
(`shipident.models.roro.assemble_roro`, the one path shared with the built-in `roro2`): MMG
hull with Kijima's derivatives and Holtrop & Mennen's resistance and propulsion factors,
seed 001's propulsion plant (governor, pitch actuator, crash-stop program), blade-element CPPs
in oblique inflow, MMG rudders.

Every parameter is, as for `ship: mmg`: given (the file's `model.values`, or a particular),
an estimate from the particulars (shipident.models.roro, each naming its source) or a default
(an assumed value). The estimates carry no regression scatter: a fit uses its default priors.
"""

import math
from dataclasses import replace
from functools import lru_cache

from shipident.errors import UserError

from .generic import apply_values, bow_thruster_component, check_required, plant_control
from .propulsors import BowThruster
from .roro import CITATIONS, RUDDER_RATE_DEG_S, assemble_roro, roro_parameters
from .shipdata import ShipData

TWIN_REQUIRED = ("Lpp_m", "B_m", "T_m", "volume_m3", "rho_kg_m3", "speed_kn", "power_kW",
                 "rpm_max_rpm", "Dp_m", "PD", "AEA0", "Z_blades", "shaft_separation_m",
                 "AR_m2", "n_rudders", "delta_max_deg", "propulsion", "crash_stop_program")
#: read when given: the rudder rate (default RUDDER_RATE_DEG_S, SOLAS' minimum) and n_shafts
#: (must be 2)
TWIN_OPTIONAL = ("rudder_rate_deg_s", "n_shafts")
TWIN_MODEL_KEYS = ("values", "bow_thruster", "plant")

#: roro2's particulars (trialdata/roro2.yaml), only to list the kind's parameter names
_NAMES_PARTICULARS = {"Lpp_m": 182.39, "B_m": 26.0, "T_m": 5.7, "volume_m3": 15000.0,
                      "rho_kg_m3": 1025.0, "speed_kn": 21.5, "power_kW": 7000.0,
                      "rpm_max_rpm": 150.0, "Dp_m": 4.8, "PD": 1.0, "AEA0": 0.6, "Z_blades": 4,
                      "shaft_separation_m": 10.0, "AR_m2": 40.0, "n_rudders": 2,
                      "delta_max_deg": 35.0, "propulsion": "4-stroke diesel + CPP",
                      "crash_stop_program": "not fitted", "n_shafts": 2}


def _two_shafts(data: ShipData) -> ShipData:
    """`data` with n_shafts = 2 (the kind's), refusing another number."""
    if "n_shafts" in data and data["n_shafts"] != 2:
        raise UserError(f"{data.where}: particulars: n_shafts = {data['n_shafts']!r}: ship kind "
                        "'twin_screw' has 2 shafts")
    # the same `read` set: the data layer sees what the build read
    return replace(data, particulars={**data.particulars, "n_shafts": 2})


def twin_parts(data: ShipData):
    """(ParameterSet before model.values, roro_prior dict, the data with n_shafts = 2)."""
    check_required(data, "twin_screw", TWIN_REQUIRED)
    for name in ("propulsion", "crash_stop_program"):
        if not isinstance(data[name], str):
            raise UserError(f"{data.where}: particulars: {name} must be a text for ship kind "
                            "'twin_screw' (e.g. '4-stroke diesel + CPP', 'not fitted')")
    data2 = _two_shafts(data)
    params, f = roro_parameters(data.name, data2.__getitem__, data.where,
                                mode=plant_control(data, 2))
    return params, f, data2


def build_twin_screw(data: ShipData):
    """A generic twin-screw ship from its particulars (module docstring).

    Parameters
    ----------
    data : ShipData
        Particulars TWIN_REQUIRED, any of TWIN_OPTIONAL; `model` {values: {name: {value,
        source}}, bow_thruster: {force_kN, x_m, source} (optional)}.

    Returns
    -------
    Ship
    """
    params, f, data2 = twin_parts(data)
    params = apply_values(params, data, origin_of=lambda p: parameter_origin(p, data.where))
    extra = []
    bt = (data.model or {}).get("bow_thruster")
    if bt:
        params, extra = bow_thruster_component(params, bt, data.where), [BowThruster()]
    rate = float(data["rudder_rate_deg_s"]) if "rudder_rate_deg_s" in data else RUDDER_RATE_DEG_S
    ship = assemble_roro(data2, params, f, math.radians(rate), CITATIONS,
                         mode=plant_control(data, 2), extra_components=extra)
    ship.validity = holtrop_validity(f)
    return ship


def holtrop_validity(f) -> list:
    """The validity note of the RoRo family's Holtrop & Mennen estimates for `roro_prior`'s
    dict `f` ([] inside the regression's range of the prismatic coefficient)."""
    cp = f["hull"].prismatic
    return ([] if 0.55 <= cp <= 0.85 else
            [f"outside the range of Holtrop & Mennen 1982: C_P = {cp:.3g} not in "
             "[0.55, 0.85] (estimates of R_0, w_P0, t_P)"])


def parameter_origin(p, where) -> str:
    """A RoRo-family parameter's origin from its source: given (a particular of the file at
    `where`), default (assumed) or estimate."""
    if p.source.startswith(f"{where} particular") or p.source.startswith(f"{where} AR_m2"):
        return "given"
    return "default" if p.source.startswith("assumed") else "estimate"


@lru_cache(maxsize=1)
def twin_parameter_names() -> tuple:
    """The parameter names of `ship: twin_screw`, in order."""
    data = ShipData(name="twin_screw", title="", particulars=_NAMES_PARTICULARS, where="")
    return twin_parts(data)[0].names


BUILDERS = {"twin_screw": build_twin_screw}
