"""Seed 001's propulsion plant on a generic single-screw MMG ship: `ship: mmg` with a
`model.plant:` component (docs/trial-files.md, "Components").

The plant is seed 001's (Krüger & Haack 2004; `shipident.models.plant.Plant`: governor with
dead band and anti-windup, 2-stroke or 4-stroke torque envelope, turbocharger lag and smoke
limiter, CPP pitch actuator, combinator or constant revolutions, load control, optional
crash-stop program) with its parameters from `shipident.models.plant_defaults.
plant_parameters`. A CPP's thrust coefficient depends on its pitch, which the MMG propeller's
K_T(J) polynomial at one fixed pitch cannot express, so the screw is the RoRo family's
blade-element CPP (`shipident.models.cpp.BladeElementCPP`: the Wageningen B-series blade of the
particulars Z_blades, AEA0, PD turned about its spindle, four-quadrant at every pitch) on
`ShaftPropellers` with the MMG wake change in manoeuvring; hull and rudder stay the MMG ones.
Everything is put together by `shipident.models.roro.assemble_roro`, the one path of every
ship with this plant.

Two hull choices (`model.hull`):

* kijima | clarke | yoshimura: the estimates of `ship: mmg` (shipident.models.generic) for hull,
  masses, wake fraction, thrust deduction, wake change and rudder; the plant's and the shaft's
  own parameters from `plant_parameters` and `shaft_parameters`;
* seed001: the estimates of the seed-001 RoRo family for the whole ship (Kijima's derivatives
  mapped to the MMG cubic terms, SEIUN MARU's surge and rudder coefficients, Clarke's and
  Söding's added masses, Holtrop & Mennen's resistance and propulsion factors:
  `shipident.models.roro.roro_parameters`), from the family's particulars; the built-in `roro1`
  is this ship.

Each parameter is given (`model.values`, or a particular: the plant's power and rpm), an
estimate (naming its source) or an assumed default; a dimensional one given outright in
`model.values` keeps its value whatever the particulars ("not scaled", its source says).
"""

import math
from dataclasses import replace
from functools import lru_cache

from shipident.errors import UserError

from .estimates import HULL_ESTIMATES
from .generic import (
    BSERIES_PARTICULARS,
    GENERIC_CITATIONS,
    MMG_REQUIRED,
    apply_values,
    bow_thruster_component,
    check_required,
    mmg_parameter_names,
    mmg_parameters,
    plant_control,
    validity_notes,
)
from .generic_twin import holtrop_validity, parameter_origin
from .parameters import ParameterSet
from .plant_defaults import plant_parameters
from .propulsors import BowThruster, shaft_parameters
from .roro import CITATIONS as RORO_CITATIONS
from .roro import RUDDER_RATE_DEG_S, assemble_roro, roro_parameters
from .shipdata import ShipData

#: `model.hull` for the seed-001 RoRo family's estimates (with a plant only)
SEED001_HULL = "seed001"
#: the ship particulars a plant needs (its component writes them; `particulars:` may too)
PLANT_REQUIRED = ("propulsion", "power_kW", "rpm_max_rpm")
#: the particulars `ship: mmg` with `hull: seed001` needs (those of the RoRo family's single
#: screw), besides the plant's; rudder_rate_deg_s is optional (default 65/28 deg/s, SOLAS'
#: minimum)
SEED001_REQUIRED = ("Lpp_m", "B_m", "T_m", "volume_m3", "rho_kg_m3", "speed_kn", "Dp_m", "PD",
                    "AEA0", "Z_blades", "AR_m2", "n_rudders", "delta_max_deg")
#: the MMG propeller's parameters that a CPP on the plant replaces (its K_T(J) polynomial)
MMG_PROPELLER_ONLY = ("k_0", "k_1", "k_2")
#: the MMG propeller's parameters the shaft keeps (the estimates of `ship: mmg`)
MMG_SHAFT = ("D_P", "w_P0", "t_P", "C_1", "C_2_plus", "C_2_minus", "x_P")


def plant_kind_spec() -> dict:
    """What the trial loader checks of `ship: mmg` with a `plant:`: the hull choices, the
    parameter names, and the particulars `hull: seed001` needs instead of `ship: mmg`'s."""
    return {"hulls": (*HULL_ESTIMATES, SEED001_HULL),
            "with_plant": {"names": plant_parameter_names(),
                           "required": MMG_REQUIRED + BSERIES_PARTICULARS + PLANT_REQUIRED,
                           "required_by_hull": {SEED001_HULL: SEED001_REQUIRED + PLANT_REQUIRED},
                           "no_propeller": "quadratic"}}


def _single_screw(data: ShipData) -> ShipData:
    """`data` with n_shafts = 1, refusing another number."""
    if "n_shafts" in data and data["n_shafts"] != 1:
        raise UserError(f"{data.where}: particulars: n_shafts = {data['n_shafts']!r}: ship kind "
                        "'mmg' has 1 shaft")
    return replace(data, particulars={**data.particulars, "n_shafts": 1})


def _check_plant(data: ShipData) -> None:
    model = data.model or {}
    if model.get("propeller") == "quadratic":
        raise UserError(f"{data.where}: model.plant: the plant's controllable-pitch propeller "
                        "is a B-series blade (model.propeller b_series), not quadratic")
    if str(data["propulsion"]).split(" ")[0] not in ("2-stroke", "4-stroke"):
        raise UserError(f"{data.where}: model.plant.engine {data['propulsion']!r}: unknown "
                        "(known: 2-stroke, 4-stroke)")


def build_mmg_plant(data: ShipData, smoothing=None, speed_dependent=()):
    """A single-screw MMG ship with seed 001's plant and a blade-element CPP (module
    docstring).

    Parameters
    ----------
    data : ShipData
        `ship: mmg` particulars (or, with `hull: seed001`, SEED001_REQUIRED), the plant's
        (propulsion: its engine, power_kW per shaft in kW, rpm_max_rpm in rpm, optional
        crash_stop_program and plant_control, as `model.plant` writes them) and `model`.
    smoothing, speed_dependent
        Not available with a plant (UserError when given).

    Returns
    -------
    Ship
        A `RoroShip`, valid astern, operated by its lever (`--lever`, `--csp`).
    """
    if smoothing or speed_dependent:
        raise UserError(f"{data.where}: smoothing widths and speed-dependent derivatives are "
                        "not available for a ship with model.plant")
    if (data.model or {}).get("hull") == SEED001_HULL:
        return _build_seed001(data)
    _check_plant(data)
    check_required(data, "mmg", PLANT_REQUIRED + BSERIES_PARTICULARS)
    params, volume, U = mmg_plant_parameters(data)
    params, extra = _bow_thruster(params, data)
    L, T, rho = (float(data[k]) for k in ("Lpp_m", "T_m", "rho_kg_m3"))
    f = {"shafts": 1, "L": L, "d": T, "rho": rho, "mass": rho * volume,
         "D": params["D_P"].value, "U": U}
    csp = str(data["crash_stop_program"]).strip().lower() == "fitted"
    ship = assemble_roro(data, params, f, math.radians(float(data["rudder_rate_deg_s"])),
                         GENERIC_CITATIONS + RORO_CITATIONS[:1], mode=plant_control(data, 1),
                         delta_max=math.radians(float(data["rudder_max_deg"])), csp=csp,
                         extra_components=extra)
    ship.validity = validity_notes(params)
    return ship


def _bow_thruster(params, data: ShipData):
    """(params, extra components) with the file's `model.bow_thruster`, if any."""
    bt = (data.model or {}).get("bow_thruster")
    if not bt:
        return params, []
    return bow_thruster_component(params, bt, data.where), [BowThruster()]


def _build_seed001(data: ShipData):
    """`ship: mmg` with `hull: seed001`: the RoRo family's single screw (`roro1`)."""
    check_required(data, "mmg (model.hull seed001)", SEED001_REQUIRED + PLANT_REQUIRED)
    _check_plant(data)
    data1 = _single_screw(data)
    mode = plant_control(data, 1)
    params, f = roro_parameters(data.name, data1.__getitem__, data.where, mode=mode)
    params = apply_values(params, data, origin_of=lambda p: parameter_origin(p, data.where))
    params, extra = _bow_thruster(params, data)
    rate = float(data["rudder_rate_deg_s"]) if "rudder_rate_deg_s" in data else RUDDER_RATE_DEG_S
    ship = assemble_roro(data1, params, f, math.radians(rate), RORO_CITATIONS, mode=mode,
                         extra_components=extra)
    ship.validity = holtrop_validity(f)
    return ship


def mmg_plant_parameters(data: ShipData) -> tuple:
    """The parameters of `ship: mmg` with a plant (hull choices kijima | clarke | yoshimura):
    (ParameterSet, displaced volume in m3, service speed in m/s). The order is the RoRo
    family's: hull, masses, plant, shaft, rudder, steering gear."""
    where, model = data.where, dict(data.model or {})
    given = dict(model.get("values") or {})
    names = plant_parameter_names()
    unknown = sorted(set(given) - set(names))
    if unknown:
        raise UserError(f"{where}: model.values: unknown parameters {', '.join(unknown)} for "
                        f"ship kind 'mmg' with a plant (known: {', '.join(names)})")
    mmg_names = set(mmg_parameter_names())
    own = replace(data, model={**model, "propeller": "b_series",
                               "values": {k: v for k, v in given.items() if k in mmg_names}})
    base, volume, U = mmg_parameters(own)
    D_P = base["D_P"].value
    sources = {"power": f"{where} particular power_kW (model.plant, per shaft)",
               "n_rated": f"{where} particular rpm_max_rpm / 60 (model.plant rpm)",
               "D_P": f"{where} particular Dp_m"}
    engine = str(data["propulsion"]).split(" ")[0]
    plant = plant_parameters(engine=engine, mode=plant_control(data, 1),
                             power_W=float(data["power_kW"]) * 1e3,
                             n_rated=float(data["rpm_max_rpm"]) / 60.0, D_P=D_P, sources=sources)
    shaft = shaft_parameters(
        D_P=D_P, y_P=[0.0], w_P0=base["w_P0"].value, t_P=base["t_P"].value,
        source=f"{where} particular Dp_m; single screw on the centreline", cpp=True,
        mmg_wake={k: base[k].value for k in ("C_1", "C_2_plus", "C_2_minus", "x_P")} | {
            "source": base["C_1"].source}, dphi_gain=False)
    # the shaft keeps the MMG estimates (their sources, priors and validity notes)
    shaft = [base[p.name] if p.name in MMG_SHAFT else p for p in shaft]
    hull_end = base.names.index(MMG_PROPELLER_ONLY[0])
    rudder = [p for p in list(base)[hull_end:] if p.name not in MMG_PROPELLER_ONLY + MMG_SHAFT]
    out = []
    for p in plant + shaft:
        if p.name in given and p.name not in mmg_names:
            try:
                value = p.check(given[p.name]["value"])
            except UserError as exc:
                raise UserError(f"{where}: model.values.{p.name}: {exc}") from None
            src = given[p.name].get("source") or f"{where} model.values"
            if p.unit not in ("-", "%"):
                src += " (given outright: not scaled with the particulars)"
            out.append(replace(p, value=value, source=src, origin="given"))
        elif p.name in mmg_names:
            out.append(p)
        else:
            out.append(replace(p, origin=parameter_origin(p, where)))
    params = ParameterSet(list(base)[:hull_end] + out + rudder)
    other = sorted(set(given) - set(params.names))
    if other:  # the other control's set-points (comb_n_* or n_const)
        raise UserError(f"{where}: model.values: {', '.join(other)}: not a parameter of a plant "
                        f"with control {plant_control(data, 1)!r}")
    return params, volume, U


@lru_cache(maxsize=1)
def plant_parameter_names() -> tuple:
    """The parameter names of `ship: mmg` with a plant (either hull choice), in order."""
    shaft = shaft_parameters(D_P=1.0, y_P=[0.0], w_P0=0.3, t_P=0.2, source="", cpp=True,
                             mmg_wake={"C_1": 2.0, "C_2_plus": 1.6, "C_2_minus": 1.1,
                                       "x_P": -0.5, "source": ""}, dphi_gain=False)
    plant = plant_parameters(engine="2-stroke", mode="combinator", power_W=1.0, n_rated=1.0,
                             D_P=1.0, sources={"power": "", "n_rated": "", "D_P": ""})
    mmg = mmg_parameter_names()
    hull_end = mmg.index(MMG_PROPELLER_ONLY[0])
    rudder = [n for n in mmg[hull_end:] if n not in MMG_PROPELLER_ONLY + MMG_SHAFT]
    # constant_rev has n_const for the combinator's speed table: both are accepted
    return (*mmg[:hull_end], *(p.name for p in plant), "n_const", *(p.name for p in shaft),
            *rudder)
