"""Generic ship kinds built from a trial file's own particulars (`ship: mmg`).

`build_mmg` makes a single-screw, single-rudder MMG ship with the components and the parameter
names of the built-in KVLCC2 ships (`shipident.models.ships.assemble_mmg`, the one path from
parameters to a right-hand side): every parameter is, in this order of precedence,

* given: in the file's `model.values` (a number, or {value, source}), or a particular
  (x_G from xG_m, D_P, A_R, eta = Dp_m / HR_m);
* an estimate from the particulars (shipident.models.estimates), chosen by `model.hull`
  (kijima | clarke | yoshimura) and `model.propeller` (b_series | quadratic), carrying its
  prior std and, outside its regression's range, a validity note;
* a default: an assumed typical value (k_zG, C_1, C_2, x'_P, x'_R, the servo lag tau_R).

Each Parameter's `origin` says which, its `source` names the estimate and equation. With a
`model.plant` component the ship is built by shipident.models.generic_plant (seed 001's plant
and a controllable-pitch propeller).
"""

from dataclasses import replace
from functools import lru_cache

from shipident.errors import UserError

from .estimates import (
    HOLTROP_PARTICULARS,
    HULL_ESTIMATES,
    PROPELLER_ESTIMATES,
    Hull,
    holtrop_hull,
    hull_estimates,
    mass_estimates,
    propeller_estimates,
    resistance_estimate,
    rudder_estimates,
    thrust_deduction_estimate,
    wake_change_estimates,
    wake_estimate,
)
from .parameters import ParameterSet
from .propulsors import BowThruster, bow_thruster_parameters
from .roro import default_mode
from .ship import Ship
from .shipdata import ShipData
from .ships import CITATIONS, KNOT, assemble_mmg, kvlcc2_parameters

#: an estimate outside its regression's range keeps its value but gets a prior this many times
#: wider (assumed: an extrapolation deserves less trust than an interpolation)
EXTRAPOLATION_STD_FACTOR = 2.0

#: the generic kinds a trial file's `ship:` may name (inland: shipident.models.generic_inland,
#: twin_screw: shipident.models.generic_twin, waterjet: shipident.models.generic_waterjet)
GENERIC_KINDS = ("mmg", "twin_screw", "waterjet", "inland")

#: the particulars `ship: mmg` needs (besides one of each pair in MMG_EITHER), and those of a
#: B-series propeller
MMG_REQUIRED = ("Lpp_m", "B_m", "T_m", "rho_kg_m3", "Cb", "xG_m", "Dp_m", "HR_m", "AR_m2",
                "rudder_rate_deg_s", "rudder_max_deg")
MMG_EITHER = (("volume_m3", "displacement_t"), ("speed_kn", "speed_m_s"))
BSERIES_PARTICULARS = ("Z_blades", "PD", "AEA0")
#: particulars `ship: mmg` reads when given (each is estimated otherwise)
MMG_OPTIONAL = HOLTROP_PARTICULARS
#: the parameters `ship: mmg` takes from the particulars (x_G, D_P, eta, A_R) or a formula of
#: them (the servo lag tau_R), never estimated
FROM_PARTICULARS = ("x_G", "D_P", "eta", "A_R", "tau_R")
#: the keys of a file's `model:` section for `ship: mmg`, and their defaults
MODEL_KEYS = ("hull", "propeller", "values", "bow_thruster", "rudder", "plant")
#: seed 001's propulsion plant (shipident.models.generic_plant): engine 2-stroke | 4-stroke,
#: rated power per shaft (kW) and shaft speed (rpm); control combinator | constant_rev,
#: crash_stop_program fitted | none
PLANT_COMPONENT = (("engine", "power_kW", "rpm"), ("control", "crash_stop_program", "source"))
#: a bow thruster (shipident.models.propulsors.BowThruster): bollard side force (kN), position
#: forward of midship (m)
BOW_THRUSTER_COMPONENT = (("force_kN", "x_m"), ("source",))
#: the components a file's `model:` may add or describe, with their particulars (required,
#: optional): kind -> {component: (required, optional)}
COMPONENTS = {
    "mmg": {"bow_thruster": BOW_THRUSTER_COMPONENT,
            "rudder": (("area_m2", "span_m", "rate_deg_s", "max_deg"), ("source",)),
            "plant": PLANT_COMPONENT},
    "twin_screw": {"bow_thruster": BOW_THRUSTER_COMPONENT, "plant": PLANT_COMPONENT},
    "inland": {"rudder": (("type", "blades", "area_m2", "height_m", "rate_deg_s", "max_deg"),
                          ("source",)),
               "bow_thruster": BOW_THRUSTER_COMPONENT},
    "waterjet": {"bow_thruster": BOW_THRUSTER_COMPONENT},
}
#: a `rudder:` component's particulars are the ship's rudder particulars, written in one
#: place: kind -> {component particular: ship particular}
RUDDER_PARTICULARS = {
    "mmg": {"area_m2": "AR_m2", "span_m": "HR_m", "rate_deg_s": "rudder_rate_deg_s",
            "max_deg": "rudder_max_deg"},
    "inland": {"type": "rudder_type", "blades": "n_rudders", "area_m2": "AR_m2",
               "height_m": "HR_m", "rate_deg_s": "rudder_rate_deg_s", "max_deg": "delta_max_deg"},
}
#: a `plant:` component's particulars are the ship particulars seed 001's plant reads (those
#: `ship: twin_screw` takes from `particulars:` for compatibility); plant_control is read only
#: when given (default: the combinator on one shaft, constant revolutions on two)
PLANT_PARTICULARS = {"engine": "propulsion", "power_kW": "power_kW", "rpm": "rpm_max_rpm",
                     "crash_stop_program": "crash_stop_program", "control": "plant_control"}
#: component particulars that are texts (every other one is a number), and the choices of
#: those that have a fixed set
TEXT_PARTICULARS = ("type", "source", "engine", "control", "crash_stop_program")
CHOICES = {"engine": ("2-stroke", "4-stroke"), "control": ("combinator", "constant_rev"),
           "crash_stop_program": ("fitted", "none")}


def component_particulars(kind: str, model) -> dict:
    """The ship particulars a `model.rudder` or `model.plant` component gives ({} without
    one): {ship particular: value}, e.g. {AR_m2: 10.0} from rudder: {area_m2: 10.0}; a plant
    without `crash_stop_program` has none ("none")."""
    model = model or {}
    out = {}
    for key, names in (("rudder", RUDDER_PARTICULARS.get(kind, {})),
                       ("plant", PLANT_PARTICULARS if "plant" in COMPONENTS.get(kind, {})
                        else {})):
        comp = model.get(key) or {}
        out.update({ship_name: comp[name] for name, ship_name in names.items() if name in comp})
        if key == "plant" and comp and "crash_stop_program" not in comp:
            out["crash_stop_program"] = "none"
    return out
MODEL_DEFAULTS = {"hull": "kijima", "propeller": "b_series"}

GENERIC_CITATIONS = CITATIONS + (
    "Yoshimura, Y., Masumoto, Y. (2012) Hydrodynamic database and manoeuvring prediction "
    "method with medium high-speed merchant ships and fishing vessels. MARSIM 2012",
    "Kijima, K., Nakiri, Y., Tsutsui, Y. (1990) Prediction method of ship manoeuvrability in "
    "deep and shallow waters. MARSIM & ICSM'90, pp. 311-318",
    "Holtrop, J., Mennen, G.G.J. (1982) An approximate power prediction method. Int. "
    "Shipbuilding Progress 29:166-170",
)


@lru_cache(maxsize=1)
def mmg_parameter_names() -> tuple:
    """The parameter names of `ship: mmg` (those of the built-in MMG ships), in order."""
    data = ShipData(name="mmg", title="", particulars={"Dp_m": 1.0, "HR_m": 1.0, "AR_m2": 1.0,
                                                       "xG_m": 0.0})
    return kvlcc2_parameters("", data.__getitem__, 1.0, 1.0).names


def plant_control(data: ShipData, shafts: int) -> str:
    """The plant's control of a ship with seed 001's plant: the `plant:` component's `control`
    (the particular plant_control) when given, else seed 001's for `shafts`
    (shipident.models.roro.default_mode)."""
    return data["plant_control"] if "plant_control" in data else default_mode(shafts)


def check_required(data: ShipData, kind: str, required, either=()) -> None:
    """UserError naming the first particular of `required` (or pair of `either`) that `data`
    lacks, and the ship kind that needs it."""
    for name in required:
        if name not in data.particulars:
            raise UserError(f"{data.where}: particulars: ship kind {kind!r} needs particular "
                            f"{name!r}")
    for group in either:
        if not any(k in data.particulars for k in group):
            raise UserError(f"{data.where}: particulars: ship kind {kind!r} needs particular "
                            f"{' or '.join(repr(k) for k in group)}")


def check_particulars(data: ShipData, propeller: str) -> None:
    """UserError naming the first particular `ship: mmg` needs and `data` lacks."""
    if propeller == "b_series":
        for name in BSERIES_PARTICULARS:
            if name not in data.particulars:
                raise UserError(f"{data.where}: particulars: ship kind 'mmg' (model.propeller "
                                f"b_series) needs particular {name!r}")
    check_required(data, "mmg", MMG_REQUIRED, MMG_EITHER)


def apply_values(params: ParameterSet, data: ShipData, origin_of) -> ParameterSet:
    """`params` with the values of `data.model["values"]` ({name: {value, source}}) given
    (origin "given", bounds checked: UserError naming the file, the field and the bounds) and
    every other parameter's origin set by `origin_of(parameter)`."""
    given = dict((data.model or {}).get("values") or {})
    unknown = sorted(set(given) - set(params.names))
    if unknown:
        raise UserError(f"{data.where}: model.values: unknown parameters {', '.join(unknown)} "
                        f"(known: {', '.join(params.names)})")
    out = []
    for p in params:
        if p.name in given:
            try:
                value = p.check(given[p.name]["value"])
            except UserError as exc:
                raise UserError(f"{data.where}: model.values.{p.name}: {exc}") from None
            src = given[p.name].get("source") or f"{data.where} model.values"
            out.append(replace(p, value=value, source=src, origin="given"))
        else:
            out.append(replace(p, origin=origin_of(p)))
    return ParameterSet(out)


def generic_builders() -> dict:
    """kind -> builder(ShipData) -> Ship, for every generic kind."""
    # they build on this module: imported here
    from .generic_inland import BUILDERS as INLAND
    from .generic_twin import BUILDERS as TWIN
    from .generic_waterjet import BUILDERS as WATERJET

    return {**BUILDERS, **TWIN, **WATERJET, **INLAND}


def kind_spec(kind: str) -> dict:
    """What the trial loader checks of a generic kind's file: its `model:` keys and defaults,
    its parameter names, required particulars (with those a propeller choice adds) and the
    groups of which one is required."""
    if kind == "inland":
        from .generic_inland import (
            INLAND_EITHER,
            INLAND_MODEL_KEYS,
            INLAND_REQUIRED,
            inland_parameter_names,
        )

        return {"keys": INLAND_MODEL_KEYS, "defaults": {}, "names": inland_parameter_names(),
                "components": COMPONENTS["inland"],
                "required": INLAND_REQUIRED, "either": INLAND_EITHER, "by_propeller": {}}
    if kind == "twin_screw":
        from .generic_twin import TWIN_MODEL_KEYS, TWIN_REQUIRED, twin_parameter_names

        return {"keys": TWIN_MODEL_KEYS, "defaults": {}, "names": twin_parameter_names(),
                "components": COMPONENTS["twin_screw"],
                "required": TWIN_REQUIRED, "either": (), "by_propeller": {}}
    if kind == "waterjet":
        from .generic_waterjet import (
            MONOHULL_REQUIRED,
            WATERJET_MODEL_KEYS,
            WATERJET_REQUIRED,
            waterjet_parameter_names,
        )

        return {"keys": WATERJET_MODEL_KEYS, "defaults": {"hulls": 2},
                "names": waterjet_parameter_names(), "required": WATERJET_REQUIRED,
                "components": COMPONENTS["waterjet"], "by_hulls": {1: MONOHULL_REQUIRED},
                "either": (), "by_propeller": {}}
    from .generic_plant import plant_kind_spec  # builds on this module: imported here

    return {"keys": MODEL_KEYS, "defaults": MODEL_DEFAULTS, "names": mmg_parameter_names(),
            "components": COMPONENTS["mmg"],
            "required": MMG_REQUIRED, "either": MMG_EITHER,
            "by_propeller": {"b_series": BSERIES_PARTICULARS}, **plant_kind_spec()}


def _number(data, name):
    value = data[name]
    if isinstance(value, str):
        raise UserError(f"{data.where}: particulars: {name} must be a number for ship kind "
                        f"'mmg', got {value!r}")
    return float(value)


def mmg_parameters(data: ShipData) -> tuple:
    """The parameters of a generic MMG ship from its particulars and `data.model`.

    Parameters
    ----------
    data : ShipData
        Particulars (MMG_REQUIRED, MMG_EITHER, BSERIES_PARTICULARS for b_series, any of
        MMG_OPTIONAL) and `model` ({hull, propeller, values: {name: {value, source}}}, as the
        loader normalises it).

    Returns
    -------
    (ParameterSet, float, float)
        The parameters (names and order of `kvlcc2_parameters`), the displaced volume (m3)
        and the service speed (m/s).

    Raises
    ------
    UserError
        For a missing particular (naming it and the kind), an unknown estimate or parameter
        (naming the known ones) and a value outside a parameter's bounds (naming them).
    """
    model = {**MODEL_DEFAULTS, **dict(data.model or {})}
    where = data.where
    hull_method, propeller = model["hull"], model["propeller"]
    if propeller not in PROPELLER_ESTIMATES:
        raise UserError(f"{where}: model.propeller {propeller!r}: unknown (known: "
                        f"{', '.join(PROPELLER_ESTIMATES)})")
    if hull_method not in HULL_ESTIMATES:
        raise UserError(f"{where}: model.hull {hull_method!r}: unknown estimate (known: "
                        f"{', '.join(HULL_ESTIMATES)})")
    check_particulars(data, propeller)
    num = lambda k: _number(data, k)  # noqa: E731
    L, T, rho = num("Lpp_m"), num("T_m"), num("rho_kg_m3")
    volume = num("volume_m3") if "volume_m3" in data else num("displacement_t") * 1000.0 / rho
    U = num("speed_m_s") if "speed_m_s" in data else num("speed_kn") * KNOT
    template = kvlcc2_parameters(where, data.__getitem__, L, U)
    given = dict(model.get("values") or {})
    unknown = sorted(set(given) - set(template.names))
    if unknown:
        raise UserError(f"{where}: model.values: unknown parameters {', '.join(unknown)} "
                        f"(known: {', '.join(template.names)})")
    if propeller == "quadratic":
        missing = [k for k in ("k_0", "k_1", "k_2") if k not in given]
        if missing:
            raise UserError(f"{where}: model.propeller quadratic needs {', '.join(missing)} in "
                            "model.values (K_T = k_0 + k_1 J + k_2 J^2)")
    values = {}
    for name, entry in given.items():
        try:
            values[name] = template[name].check(entry["value"])
        except UserError as exc:
            raise UserError(f"{where}: model.values.{name}: {exc}") from None

    # a file giving every parameter (a built-in ship's) needs no estimate: the particulars
    # only the estimates read (B_m, Cb, ...) stay unread, so that changing them is warned about
    est = {}
    if any(n not in values and n not in FROM_PARTICULARS for n in template.names):
        if not 0 < num("Cb") < 1:
            raise UserError(f"{where}: particulars: Cb = {num('Cb'):g} must lie in (0, 1) for "
                            "ship kind 'mmg'")
        h = Hull(L=L, B=num("B_m"), T=T, volume=volume, Cb=num("Cb"), xG=num("xG_m"),
                 Dp=num("Dp_m"), HR=num("HR_m"), AR=num("AR_m2"), U=U, rho=rho)

        def val(name, est):
            return values.get(name, est)

        est = mass_estimates(h)
        mx, my = val("m_x", est["m_x"].value), val("m_y", est["m_y"].value)
        est.update(hull_estimates(h, hull_method, mx, my))
        optional = {k: num(k) for k in MMG_OPTIONAL if k in data}
        try:
            hh, info = holtrop_hull(h, optional)
        except UserError as exc:
            raise UserError(f"{where}: the resistance estimate: {exc}") from None
        info = {k: info[k] for k in ("Lwl_m", "S_m2", "lcb_pct", "CM", "CWP")}
        est["R_0"] = resistance_estimate(h, hh, info)
        est["w_P0"] = wake_estimate(h)
        est["t_P"] = thrust_deduction_estimate(h, hh, {k: info[k] for k in ("lcb_pct", "CM")})
        est.update(rudder_estimates(h, val("w_P0", est["w_P0"].value)))
        est.update(wake_change_estimates())
        if propeller == "b_series":
            est.update(propeller_estimates(num("Z_blades"), num("AEA0"), num("PD")))
    params = []
    for p in template:
        if p.name in values:
            src = given[p.name].get("source") or f"{where} model.values"
            params.append(replace(p, value=values[p.name], source=src, origin="given"))
        elif p.name in est:
            e = est[p.name]
            try:
                p.check(e.value)
            except UserError as exc:
                raise UserError(f"{where}: the estimate of {p.name} ({e.source}): {exc}; give "
                                f"{p.name} in model.values") from None
            assumed = e.source.startswith("assumed")
            std, source = float(e.std), e.source
            if e.validity:
                std *= EXTRAPOLATION_STD_FACTOR
                source += (f"; prior std x{EXTRAPOLATION_STD_FACTOR:g} outside the "
                           "regression's range (assumed)")
            params.append(replace(p, value=float(e.value), source=source, std=std,
                                  origin="default" if assumed else "estimate",
                                  validity=e.validity))
        elif p.name == "tau_R":
            params.append(replace(p, origin="default"))
        else:  # x_G, D_P, eta, A_R: from the file's particulars
            params.append(replace(p, origin="given"))
    return ParameterSet(params), volume, U


def build_mmg(data: ShipData, smoothing=None, speed_dependent=(),
              citations=GENERIC_CITATIONS) -> Ship:
    """A generic single-screw MMG ship from its particulars (module docstring).

    Parameters
    ----------
    data : ShipData
        As `mmg_parameters`.
    smoothing, speed_dependent
        As `shipident.models.ships.build_kvlcc2`.
    citations : sequence of str
        The model's references (the built-in KVLCC2 ships give theirs).

    Returns
    -------
    Ship
        With `validity`: the validity notes of its estimates (sorted, one per regression).
    """
    if (data.model or {}).get("plant"):
        from .generic_plant import build_mmg_plant  # builds on this module: imported here

        return build_mmg_plant(data, smoothing, speed_dependent)
    params, volume, U = mmg_parameters(data)
    extra = []
    bt = (data.model or {}).get("bow_thruster")
    if bt:
        params, extra = bow_thruster_component(params, bt, data.where), [BowThruster()]
    ship = assemble_mmg(data, params, volume, U, smoothing, speed_dependent, citations, extra)
    ship.validity = validity_notes(params)
    return ship


def bow_thruster_component(params: ParameterSet, bt, where: str) -> ParameterSet:
    """`params` with a tunnel bow thruster's (shipident.models.propulsors.BowThruster): `bt`
    is the file's `model.bow_thruster` as the loader normalised it ({force_kN: bollard side
    force, x_m: position forward of midship, source}); its loss of effectiveness with speed
    is the model's assumed one."""
    src = bt.get("source") or f"{where} model.bow_thruster"
    return ParameterSet(list(params) + bow_thruster_parameters(
        T_max=1e3 * float(bt["force_kN"]), x_BT=float(bt["x_m"]), source=src))


def validity_notes(params) -> list:
    """The distinct validity notes of `params`, each with the parameters it concerns."""
    by_note = {}
    for p in params:
        if p.validity:
            by_note.setdefault(p.validity, []).append(p.name)
    return [f"{note} (estimates of {', '.join(names)})" for note, names in sorted(by_note.items())]


#: kind -> builder(ShipData) -> Ship
BUILDERS = {"mmg": build_mmg}

