"""The built-in ships' builders and their registry (`build`, `known_ships`, `ShipData`).

A builder takes a ship's particulars (length, draught, displacement, propeller diameter, ...)
as a `ShipData` and never opens a file: the data layer (`shipident.ships`) reads them from the
ship's trial file, trialdata/NAME.yaml, and hands them over. The ships of BUILTIN_KINDS are
built by a generic kind's code from that file (its `model:` section gives the parameter
values, each with its source); the others' parameters are in their builders' modules.

KVLCC2 parameters: Yasukawa & Yoshimura 2015 (J. Mar. Sci. Technol. 20:37-52) give one set for
the KVLCC2 model. The paper's tables were not retrievable here, so the values are those that
the public codes citing it hard-code:
  S1 ShipMMG/shipmmg (tests/test_mmg_3dof.py, shipmmg_example.ipynb)
  S2 ShipMMG/ShipMMG.jl (src/data.jl)
  S3 nikpau/mmgdynamics (calibrated_vessels.py)   S4 MarWaltz/TUD_RL (MMG_KVLCC2.py)
  S5, S6 unattributed public code files.
"""

import importlib
import math
from collections.abc import Mapping, Sequence

from shipident.errors import UserError

from .empirical import speed_dependent_parameters
from .mmg import MmgHull, MmgPropeller, MmgRudder, smoothing_widths
from .parameters import Parameter, ParameterSet
from .ship import Ship
from .shipdata import ShipData

KNOT = 1852.0 / 3600.0

_ALL = "S1-S6 identical (public codes citing Yasukawa & Yoshimura 2015; paper table not checked)"
_L7 = "S1, S2, S3 kvlcc2_l7, S5, S6 (citing Yasukawa & Yoshimura 2015; paper table not checked)"
_REF = ("public codes: S1 ShipMMG/shipmmg, S2 ShipMMG.jl, S3 nikpau/mmgdynamics, "
        "S4 MarWaltz/TUD_RL, S5-S6 unattributed")

CITATIONS = (
    "Yasukawa, H., Yoshimura, Y. (2015) Introduction of MMG standard method for ship maneuvering "
    "predictions. J. Mar. Sci. Technol. 20:37-52, doi:10.1007/s00773-014-0293-y",
)


def kvlcc2_parameters(trial_file: str, particular, L: float, U_service: float) -> ParameterSet:
    """The MMG parameter set of KVLCC2.

    Parameters
    ----------
    trial_file : str
        Where the particulars come from, as the sources cite it.
    particular : callable
        ``particular(name)`` gives a particular's value (unit in the name).
    L : float
        Length between perpendiculars (m).
    U_service : float
        Service speed (m/s); sets the steering-gear lag.

    Returns
    -------
    ParameterSet
    """
    P = Parameter
    D_P, H_R = particular("Dp_m"), particular("HR_m")
    src = f"{_ALL}, {_REF}"
    hull = [
        P("R_0", 0.022, "-", 0.0, None, src, "resistance coefficient R'_0 in straight motion"),
        P("X_vv", -0.040, "-", None, None, src, "hull surge derivative X'_vv"),
        P("X_vr", 0.002, "-", None, None, src, "hull surge derivative X'_vr"),
        P("X_rr", 0.011, "-", None, None, src, "hull surge derivative X'_rr"),
        P("X_vvvv", 0.771, "-", None, None, src, "hull surge derivative X'_vvvv"),
        P("Y_v", -0.315, "-", None, 0.0, src,
          "hull sway derivative Y'_v (negative: the hull resists sway)"),
        P("Y_r", 0.083, "-", None, None, src, "hull sway derivative Y'_r"),
        P("Y_vvv", -1.607, "-", None, None, src, "hull sway derivative Y'_vvv"),
        P("Y_vvr", 0.379, "-", None, None, src, "hull sway derivative Y'_vvr"),
        P("Y_vrr", -0.391, "-", None, None, src, "hull sway derivative Y'_vrr"),
        P("Y_rrr", 0.008, "-", None, None, src, "hull sway derivative Y'_rrr"),
        P("N_v", -0.137, "-", None, None, src, "hull yaw derivative N'_v"),
        P("N_r", -0.049, "-", None, 0.0, src,
          "hull yaw derivative N'_r (negative: the hull damps yaw)"),
        P("N_vvv", -0.030, "-", None, None, src, "hull yaw derivative N'_vvv"),
        P("N_vvr", -0.294, "-", None, None, src, "hull yaw derivative N'_vvr"),
        P("N_vrr", 0.055, "-", None, None, src, "hull yaw derivative N'_vrr"),
        P("N_rrr", -0.013, "-", None, None, src, "hull yaw derivative N'_rrr"),
    ]
    masses = [
        P("m_x", 0.022, "-", 0.0, None, f"S1, S2 ({_REF})",
          "added mass m'_x = m_x / ((rho/2) L^2 d)"),
        P("m_y", 0.223, "-", 0.0, None, f"S1, S2 ({_REF})",
          "added mass m'_y = m_y / ((rho/2) L^2 d)"),
        P("J_z", 0.011, "-", 0.0, None, f"S1, S2 ({_REF})",
          "added moment of inertia J'_z = J_z / ((rho/2) L^4 d)"),
        P("x_G", particular("xG_m"), "m", -0.5 * L, 0.5 * L,
          f"{trial_file} particular xG_m",
          "longitudinal centre of gravity, forward of midship"),
        P("k_zG", 0.25, "-", 0.01, 0.5,
          "assumed: I_zG = m (0.25 L)^2 as in S1, S2 (SIMMAN 2020 case 1.2 gives 0.24 Lpp in air)",
          "yaw radius of gyration about G as a fraction of L: I_zG = m (k_zG L)^2"),
    ]
    prop = [
        P("k_0", 0.2931, "-", 0.0, None, src, "open-water K_T = k_0 + k_1 J + k_2 J^2"),
        P("k_1", -0.2753, "-", None, None, src, "open-water K_T = k_0 + k_1 J + k_2 J^2"),
        P("k_2", -0.1385, "-", None, None,
          f"{_L7}; S3 kvlcc2_l64/full and S4 use -0.1359 ({_REF})",
          "open-water K_T = k_0 + k_1 J + k_2 J^2"),
        P("w_P0", 0.40, "-", 0.0, 0.99,
          f"{_L7}; S3 kvlcc2_l64/full and S4 use 0.35 'assumed' ({_REF})",
          "effective wake fraction at the propeller in straight motion"),
        P("C_1", 2.0, "-", 0.0, None, f"S3, S4, S5, S6 ({_REF})",
          "wake change in manoeuvring: "
          "(1 - w_P)/(1 - w_P0) = 1 + (1 - exp(-C_1 |beta_P|))(C_2 - 1)"),
        P("C_2_plus", 1.6, "-", 0.0, None, f"S3, S4, S5, S6 ({_REF})", "C_2 for beta_P > 0"),
        P("C_2_minus", 1.1, "-", 0.0, None, f"S3, S4, S5, S6 ({_REF})", "C_2 for beta_P < 0"),
        P("t_P", 0.220, "-", 0.0, 0.99, src, "thrust deduction factor"),
        P("x_P", -0.48, "-", -1.0, 1.0,
          "CONFLICT in the public codes: -0.48 in S1 shipmmg_example.ipynb (which reproduces "
          "the paper's KVLCC2 example), S6 and a third public file; -0.690 in S1 "
          "tests/test_mmg_3dof.py and S2; -0.650 in the S1 docstring; -0.4 'guess' in S5 "
          f"({_REF}). -0.48 taken as the majority of independent transcriptions; NOT checked "
          "against the paper's table. Sensitivity (KVLCC2 L7, 35 deg turn): -0.69 instead "
          "shortens advance by 1.0 % and tactical diameter by 1.2 %",
          "effective longitudinal coordinate x'_P of the propeller in beta_P = beta - x'_P r'"),
        P("D_P", D_P, "m", 1e-3, None, f"{trial_file} particular Dp_m", "propeller diameter"),
    ]
    rudder = [
        P("t_R", 0.387, "-", 0.0, 0.99, src, "steering resistance deduction factor"),
        P("a_H", 0.312, "-", None, None, src, "rudder force increase factor"),
        P("x_H", -0.464, "-", -1.0, 1.0, src,
          "x'_H: longitudinal position of the additional lateral force due to steering, per L"),
        P("x_R", -0.500, "-", -1.0, 1.0, src, "x'_R: longitudinal rudder position, per L"),
        P("f_alpha", 2.747, "-", 0.0, None, src, "rudder lift gradient coefficient"),
        P("epsilon", 1.09, "-", 0.0, None, src,
          "ratio of wake fractions at rudder and propeller, (1 - w_R)/(1 - w_P)"),
        P("kappa", 0.50, "-", 0.0, None, src, "experimental constant of the rudder inflow u_R"),
        P("gamma_R_plus", 0.640, "-", 0.0, None, src, "flow straightening coefficient, beta_R > 0"),
        P("gamma_R_minus", 0.395, "-", 0.0, None, src,
          "flow straightening coefficient, beta_R < 0"),
        P("l_R", -0.710, "-", None, None, src,
          "l'_R: effective longitudinal rudder position in beta_R = beta - l'_R r'"),
        P("eta", D_P / H_R, "-", 0.0, 1.0, f"{trial_file} particulars Dp_m / HR_m",
          "ratio of propeller diameter to rudder span, D_P / H_R"),
        P("A_R", particular("AR_m2"), "m2", 0.0, None, f"{trial_file} particular AR_m2",
          "profile area of the movable rudder"),
    ]
    servo = [
        P("tau_R", 0.02 * L / U_service, "s", 1e-6, None,
          "assumed: 0.02 L/U_service, a small steering-gear lag "
          "(shipident.models.ship.rudder_servo). RK4 with a step of L/U/40 stays stable "
          "(h/tau_R = 1.25 < 2.78). Measured on KVLCC2 "
          "L7 against tau_R/10: 35 deg turn advance +1.5e-4, tactical diameter +2e-5 "
          "(relative); 20/20 zig-zag 1st overshoot +0.04 deg (0.4 %), 2nd +2e-4 relative",
          "time constant of the steering gear for small errors"),
    ]
    return ParameterSet(hull + masses + prop + rudder + servo)


def build_kvlcc2(data: ShipData, smoothing: Mapping[str, float] | None = None,
                 speed_dependent: Sequence[str] = ()) -> Ship:
    """Build a KVLCC2 ship (`kvlcc2` or `kvlcc2_l7`) from its trial file, a file of the
    generic kind `mmg`: the particulars and the `model:` section (`model.values` carries every
    parameter of Yasukawa & Yoshimura (2015), each with its source) go through the one path of
    `ship: mmg`, `shipident.models.generic.build_mmg`.

    Parameters
    ----------
    data : ShipData
        The ship's particulars (Lpp_m, B_m, T_m, Cb, rho_kg_m3, volume_m3, xG_m, Dp_m, HR_m,
        AR_m2, speed_kn or speed_m_s, rudder_max_deg, rudder_rate_deg_s) and `model`.
    smoothing : mapping of str to float, optional
        Overrides of entries of `shipident.models.mmg.smoothing_widths` (U_eps in m/s, n_eps in
        1/s, beta_eps in rad, slip_floor dimensionless); tests use it to measure what the
        smoothing changes.
    speed_dependent : sequence of str, optional
        Hull derivatives made functions of the Froude number (their coefficients NAME_fn1,
        NAME_fn2 nominal 0, relative to the service Froude number).

    Returns
    -------
    Ship
        The built ship, without a model valid astern (``has_astern=False``).
    """
    from .generic import build_mmg  # generic.py builds on this module: imported here

    return build_mmg(data, smoothing, speed_dependent, citations=CITATIONS)


def assemble_mmg(data: ShipData, params: ParameterSet, volume: float, U_service: float,
                 smoothing: Mapping[str, float] | None = None, speed_dependent: Sequence[str] = (),
                 citations: Sequence[str] = CITATIONS, extra_components: Sequence = ()) -> Ship:
    """The one path from an MMG parameter set to a right-hand side: MMG hull, propeller and
    rudder (shipident.models.mmg) with the rigid body of Yasukawa & Yoshimura 2015, for the
    built-in KVLCC2 ships (`build_kvlcc2`) and the generic `ship: mmg`
    (shipident.models.generic).

    Parameters
    ----------
    data : ShipData
        The particulars: Lpp_m, T_m (m), rho_kg_m3 (kg/m3), Dp_m (m), rudder_max_deg (deg),
        rudder_rate_deg_s (deg/s).
    params : ParameterSet
        Every MMG parameter (the names of `kvlcc2_parameters`).
    volume : float
        Displaced volume (m3).
    U_service : float
        Service speed (m/s).
    smoothing, speed_dependent
        As `build_kvlcc2`.
    citations : sequence of str
        The model's references, for reports.
    extra_components : sequence of Component
        Added to hull, propeller and rudder (a bow thruster of `model.bow_thruster`); their
        parameters must be in `params`.

    Returns
    -------
    Ship
    """
    particular = data.__getitem__
    L, d, rho = (particular(k) for k in ("Lpp_m", "T_m", "rho_kg_m3"))
    if speed_dependent:
        params = ParameterSet(list(params) + [q for n in speed_dependent
                                              for q in speed_dependent_parameters(n)])
    const = {"L": L, "d": d, "rho": rho, "mass": rho * volume,
             "Fn_ref": U_service / math.sqrt(9.81 * L),
             **smoothing_widths(L, particular("Dp_m"))}
    unknown = set(smoothing or {}) - {"U_eps", "n_eps", "beta_eps", "slip_floor"}
    if unknown:
        raise ValueError(f"unknown smoothing widths {sorted(unknown)}")
    const.update(smoothing or {})
    return Ship.build(
        name=data.name, case=data.case, title=data.title, particulars=dict(data.particulars),
        params=params, components=[MmgHull(speed_dependent), MmgPropeller(), MmgRudder(),
                                   *extra_components],
        const=const,
        U_service=U_service, delta_max=math.radians(particular("rudder_max_deg")),
        rudder_rate_default=math.radians(particular("rudder_rate_deg_s")),
        has_astern=False, citations=citations)


#: the built-in ships built by a generic kind from their trial file's `model:` section
#: (`model.kind`): built-in ship -> kind
BUILTIN_KINDS = {"kvlcc2": "mmg", "kvlcc2_l7": "mmg", "roro1": "mmg", "roro2": "twin_screw",
                 "catamaran": "waterjet", "herso1": "inland"}

#: name -> builder(ShipData) -> Ship
_BUILDERS = {
    "kvlcc2": build_kvlcc2,
    "kvlcc2_l7": build_kvlcc2,
}


def _register(module_name):
    """Add the builders of a ship module (its BUILDERS dict) to the registry."""
    _BUILDERS.update(importlib.import_module(f"{__package__}.{module_name}").BUILDERS)


for _module in ("catamaran",):
    _register(_module)


def _build_roro1(data: ShipData) -> Ship:
    """roro1 from its trial file, a file of the generic kind `mmg` with a `plant:` and
    `hull: seed001` (`shipident.models.generic.build_mmg`, the one path it shares with any
    single-screw MMG ship)."""
    from .generic import build_mmg  # builds on this module: imported here

    return build_mmg(data)


def _build_roro2(data: ShipData) -> Ship:
    """roro2 from its trial file, a file of the generic kind `twin_screw`
    (`shipident.models.generic_twin.build_twin_screw`, the one path it shares with any
    twin-screw ship)."""
    from .generic_twin import build_twin_screw  # builds on this module: imported here

    return build_twin_screw(data)


def _build_catamaran(data: ShipData, **options) -> Ship:
    """catamaran from its trial file, a file of the generic kind `waterjet` with `hulls: 2`
    (`shipident.models.generic_waterjet.build_waterjet`); `options`: ``speed_form=``."""
    from .generic_waterjet import build_waterjet  # builds on this module: imported here

    return build_waterjet(data, **options)


def _build_herso1(data: ShipData) -> Ship:
    """herso1 (in any of its cases) from its trial file, a file of the generic kind `inland`
    (`shipident.models.generic_inland.build_inland`)."""
    from .generic_inland import build_inland  # builds on this module: imported here

    return build_inland(data)


_BUILDERS["roro1"] = _build_roro1
_BUILDERS["roro2"] = _build_roro2
_BUILDERS["catamaran"] = _build_catamaran
_BUILDERS["herso1"] = _build_herso1


def known_ships() -> list[str]:
    """Names of the built-in ships.

    Returns
    -------
    list of str
        The names `build` accepts, sorted.
    """
    return sorted(_BUILDERS)


def build(data: ShipData, **options) -> Ship:
    """A freshly built ship from its particulars.

    Parameters
    ----------
    data : ShipData
        Names a built-in ship (`known_ships`) or a generic kind (`shipident.models.generic.
        GENERIC_KINDS`) and holds its particulars (units in their names).
    **options
        Go to the ship's builder: ``smoothing=`` and ``speed_dependent=`` for KVLCC2
        (`build_kvlcc2`), ``speed_form=`` for the catamaran.

    Returns
    -------
    Ship
        A new ship (its own SX right-hand side).

    Raises
    ------
    UserError
        For an unknown ship, for a case given to a ship without cases, and for a case a ship
        with cases does not have.
    """
    from .generic import generic_builders  # generic.py builds on this module: imported here

    generic = generic_builders()
    if data.name in generic:
        return generic[data.name](data, **options)
    if data.name not in _BUILDERS:
        raise UserError(f"unknown ship {data.name!r}; known ships: {', '.join(known_ships())}")
    if data.case is not None and not data.cases:
        raise UserError(f"ship {data.name!r} has no cases; do not give --case")
    return _BUILDERS[data.name](data, **options)
