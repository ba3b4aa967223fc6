"""The generic kind `ship: waterjet`: a waterjet craft built from a trial file's own particulars
by the seed-000 catamaran model family (`shipident.models.catamaran.build_catamaran`, the one
path shared with the built-in `catamaran`): Clarke's linear derivatives per hull, amended with
speed, the cross-flow drag of the hull sections, shallow-water corrections, steerable waterjets
with reversing buckets, wind and wave drift.

* `model.hulls: 2` (the default): a catamaran of two demihulls, the parameters of
  `shipident.models.catamaran.catamaran_parameters` (the built-in `catamaran`'s);
* `model.hulls: 1`: a monohull, `monohull_parameters`: the same estimates for the single hull
  (the demihull formulas with the ship's own beam, block coefficient and the whole
  displacement), no interaction terms (no hull separation: no yaw damping from the two hulls'
  resistance, no demihull offset in the yaw inertia); the Delft catamaran 372, pooled into the
  catamaran's lateral prior, is a catamaran and is not used. Its jets are on the centreline
  (`n_jets: 1`) or a symmetric pair `jet_separation_m` apart (`n_jets: 2`).

Every parameter is, as for `ship: mmg`: given (the file's `model.values`, or a particular),
an estimate from the particulars (each naming its source) or a default (an assumed value).
`model.bow_thruster` adds a `shipident.models.propulsors.BowThruster`.
"""

import dataclasses
import math
from functools import lru_cache

from shipident.errors import UserError

from . import empirical as E
from .catamaran import (
    CITATIONS,
    KNOT,
    SPEED_DEPENDENT,
    SPEED_FORM,
    YOSHIMURA,
    build_catamaran,
    catamaran_parameters,
    yoshimura_surge,
)
from .empirical import speed_dependent_parameters
from .estimates import MERCHANT_RANGE, YM2012_RANGE, outside
from .generic import apply_values, bow_thruster_component, check_required, validity_notes
from .parameters import Parameter, ParameterSet
from .propulsors import BowThruster
from .shipdata import ShipData
from .waterjet import CAT_C_R, CAT_FORM_FACTOR, catamaran_prior, waterjet_parameters
from .waves import wave_parameters
from .wind import wind_parameters

WATERJET_REQUIRED = ("Lpp_m", "LOA_m", "B_m", "B_demi_m", "T_m", "demihull_separation_m",
                     "displacement_t", "rho_kg_m3", "speed_kn", "n_jets", "rpm_max_rpm",
                     "jet_nozzle_diameter_m", "jet_deflection_max_deg")
#: what `hulls: 1` needs: no demihull beam, no separation (and jet_separation_m for 2 jets)
MONOHULL_REQUIRED = tuple(k for k in WATERJET_REQUIRED
                          if k not in ("B_demi_m", "demihull_separation_m"))
WATERJET_MODEL_KEYS = ("hulls", "values", "bow_thruster")
#: the hull counts of `model.hulls`
WATERJET_HULLS = (1, 2)
#: the jets of a monohull: on the centreline, or a symmetric pair
MONOHULL_JETS = (1, 2)

#: catamaran's particulars (trialdata/catamaran.yaml), only to list the kind's parameter names
_NAMES_PARTICULARS = {"Lpp_m": 36.0, "LOA_m": 40.0, "B_m": 11.0, "B_demi_m": 2.8,
                      "T_m": 1.4, "demihull_separation_m": 8.2, "displacement_t": 140.0,
                      "rho_kg_m3": 1025.0, "speed_kn": 22.0, "n_jets": 2, "rpm_max_rpm": 1940.0,
                      "jet_nozzle_diameter_m": 0.4, "jet_deflection_max_deg": 30.0}


def _jet_positions(data: ShipData):
    """The monohull's nozzle positions [(x, y)] in m, port first, at the aft perpendicular."""
    n = data["n_jets"]
    if n not in MONOHULL_JETS or isinstance(n, bool):
        raise UserError(f"{data.where}: particulars: n_jets = {n!r}: ship kind 'waterjet' with "
                        "hulls: 1 has its jets on the centreline (1) or a symmetric pair (2)")
    x = -0.5 * float(data["Lpp_m"])
    if n == 1:
        return [(x, 0.0)], "on the centreline"
    check_required(data, "waterjet", ("jet_separation_m",))
    half = 0.5 * float(data["jet_separation_m"])
    return [(x, -half), (x, half)], (f"{data.where} jet_separation_m apart, symmetric about "
                                      "the centreline (port first)")


def monohull_parameters(data: ShipData) -> ParameterSet:
    """The parameters of a waterjet monohull (`hulls: 1`, module docstring) from its particulars
    (MONOHULL_REQUIRED; jet_separation_m for two jets): the names and order of
    `catamaran_parameters`, jet_x_2, jet_y_2 only with two jets."""
    check_required(data, "waterjet", MONOHULL_REQUIRED)
    where = data.where
    num = lambda k: float(data[k])  # noqa: E731
    L, B, d, rho = num("Lpp_m"), num("B_m"), num("T_m"), num("rho_kg_m3")
    vol = num("displacement_t") * 1000.0 / rho
    Cb = vol / (L * B * d)
    if not 0 < Cb < 1:
        raise UserError(f"{where}: particulars: the block coefficient displacement / (rho Lpp "
                        f"B T) = {Cb:.3g} must lie in (0, 1) for ship kind 'waterjet'")
    P = Parameter
    parts = f"{where} Lpp_m, B_m, T_m, displacement_t, rho_kg_m3 (C_B = {Cb:.3f})"
    one = "; one hull (the catamaran family's demihull estimate for the single hull)"
    am = E.clarke_added_masses(L, B, d, Cb, vol, rho, n_hulls=1)
    c = E.clarke_derivatives(L, B, d, Cb, float(am["m_x"]))
    clarke = f"{E.CLARKE}; from {parts}{one}"
    masses = [
        P("m_x", float(am["m_x"]), "-", 0.0, None, f"{E.SODING}; from {parts}{one}",
          "added mass m'_x = m_x / ((rho/2) L^2 d)"),
        P("x_G", 0.0, "m", -0.5 * L, 0.5 * L,
          "assumed: centre of gravity at midship (fast craft trim their LCG near the centre "
          "of buoyancy, a little aft of midship)",
          "longitudinal centre of gravity, forward of midship"),
        P("k_zG", 0.25, "-", 0.01, 0.5,
          "assumed: the usual 0.25 L of a monohull (no weight distribution given)",
          "yaw radius of gyration about G as a fraction of L: I_zG = m (k_zG L)^2"),
        P("m_y", float(am["m_y"]), "-", 0.0, None, f"{clarke}: m'_y = -Y'_vdot L/d",
          "added mass m'_y = m_y / ((rho/2) L^2 d)"),
        P("J_z", float(am["J_z"]), "-", 0.0, None, f"{clarke}: J'_z = -N'_rdot L/d",
          "added moment of inertia J'_z = J_z / ((rho/2) L^4 d)"),
    ]
    desc = "hull derivative {}'{} (linear)"
    hull = [P(k, float(c[k]), "-", *({"Y_v": (None, 0.0), "N_r": (None, 0.0)}.get(k, (None, None))),
              clarke + ("; plus this ship's m'_x for the MMG form" if k == "Y_r" else ""),
              desc.format(k[0], k[1:])) for k in ("Y_v", "Y_r", "N_v", "N_r")]
    hull.append(P("C_cf", float(E.hoerner_cross_flow_cd(B, d)), "-", 0.0, None,
                  f"{E.HOERNER}; 2-D coefficient of a hull section of B/(2T) = {B / (2 * d):.2f} "
                  f"({where} B_m, T_m)", "cross-flow drag coefficient of a hull section "
                  "(on its draught)"))
    sur = yoshimura_surge(L, B, Cb, float(am["m_y"]), 0.0, n_hulls=1)
    sur_src = f"{YOSHIMURA}; one hull of {where} B_m, with Clarke's m'_y"
    prior = catamaran_prior(data.__getitem__, hulls=1)
    surge = [
        P("R_0", prior["R_0"], "-", 0.0, None,
          f"assumed prior (shipident.models.waterjet.catamaran_prior, one hull): ITTC-1957 "
          f"friction with 1 + k = {1 + CAT_FORM_FACTOR:g} and C_R = {CAT_C_R:g}, the "
          "catamaran's assumed values kept for a slender fast hull (no series chart here), "
          f"at the assumed {num('speed_kn'):g} kn ({where} speed_kn), R = "
          f"{prior['R'] / 1e3:.1f} kN made R'_0 = R / ((rho/2) L d U^2); the same estimate "
          "sets the jets' flow, so the prior runs at that speed at rpm_max",
          "resistance coefficient R'_0 in straight motion (quadratic in speed)"),
        *[P(k, sur[k], "-", None, None, sur_src, f"hull surge derivative X'_{k[2:]}")
          for k in ("X_vv", "X_vr", "X_rr")],
    ]
    U = num("speed_kn") * KNOT
    speed = [dataclasses.replace(q, description=q.description + f", Fn_ref = "
                                 f"{U / math.sqrt(E.G * L):.3f} (the assumed "
                                 f"{num('speed_kn'):g} kn)")
             for n in SPEED_DEPENDENT for q in speed_dependent_parameters(n)]
    servo = [P("tau_R", 0.1, "s", 1e-3, None,
               "assumed: 0.1 s, the jets' servo lag jet_tau, as the catamaran's (the core rudder "
               "state only records the helm order)",
               "time constant of the helm record (shipident.models.ship.rudder_servo) for small "
               "errors")]
    positions, where_jets = _jet_positions(data)
    n_jets = len(positions)
    jets = waterjet_parameters(
        positions=positions, nozzle_diameter=num("jet_nozzle_diameter_m"),
        flow_coef=prior["flow_coef"],
        flow_source=(f"assumed prior: {n_jets} jet(s) at {num('rpm_max_rpm'):g} rpm ({where} "
                     f"rpm_max_rpm) balance the resistance estimate R = {prior['R'] / 1e3:.1f} "
                     f"kN at the assumed {num('speed_kn'):g} kn (shipident.models.waterjet."
                     f"catamaran_prior): Q = {prior['Q']:.2f} m3/s, V_j = {prior['V_j']:.1f} "
                     f"m/s, jet power {prior['jet_power'] / 1e3:.0f} kW per jet"),
        position_source=(f"assumed: nozzles {where_jets} at the transom, taken at the aft "
                         "perpendicular (-Lpp_m / 2)"),
        nozzle_source=f"{where} particular jet_nozzle_diameter_m",
        idle_source="assumed: 600 rpm idle, as the catamaran's (seed 000's lowest engine speed)")
    L_oa = num("LOA_m")
    wind = wind_parameters(
        L_oa, B, A_L=0.115 * L_oa**2,
        source=(f"assumed: lateral windage 2 A_L/L_oa^2 = 0.23 ({0.115 * L_oa**2:.0f} m2 for "
                f"L_oa = {L_oa:g} m, {where} LOA_m), the catamaran's passenger-ferry profile; "
                "Isherwood's regression is for merchant ships"))
    # the regressions' ranges (Clarke's assumed as for ship: mmg): a fast hull is often outside
    ratios = {"L/B": L / B, "B/T": B / d, "Cb": Cb}
    notes = {k: outside("Clarke et al. 1983 (assumed range)", MERCHANT_RANGE, ratios)
             for k in ("Y_v", "Y_r", "N_v", "N_r", "m_y", "J_z")}
    notes.update(dict.fromkeys(("X_vv", "X_vr", "X_rr"),
                               outside("Yoshimura & Masumoto 2012", YM2012_RANGE, ratios)))
    params = masses + hull + surge + speed + servo + jets + wind + wave_parameters()
    return ParameterSet([dataclasses.replace(q, validity=notes[q.name]) if notes.get(q.name)
                         else q for q in params])


def build_waterjet(data: ShipData, speed_form: str = SPEED_FORM):
    """A generic waterjet craft from its particulars (module docstring).

    Parameters
    ----------
    data : ShipData
        Particulars WATERJET_REQUIRED (hulls: 2) or MONOHULL_REQUIRED (hulls: 1); `model`
        {hulls: 1 | 2, values: {name: {value, source}}, bow_thruster: {force_kN, x_m, source}
        (optional)}.
    speed_form : str, optional
        As `shipident.models.catamaran.build_catamaran`.

    Returns
    -------
    Ship
    """
    hulls = (data.model or {}).get("hulls", 2)
    if hulls == 1:
        params = monohull_parameters(data)
    else:
        check_required(data, "waterjet", WATERJET_REQUIRED)
        params = catamaran_parameters(data.__getitem__, data.where)
    params = apply_values(params, data, origin_of=lambda p: _origin(p, data.where))
    extra = []
    bt = (data.model or {}).get("bow_thruster")
    if bt:
        params, extra = bow_thruster_component(params, bt, data.where), [BowThruster()]
    ship = build_catamaran(data, speed_form, params=params, citations=CITATIONS, hulls=hulls,
                           extra_components=extra)
    if hulls == 1:
        ship.validity = validity_notes(params)
    return ship


def _origin(p, where):
    if p.source.startswith(f"{where} particular") or p.source == f"{where} rpm_max_rpm":
        return "given"
    return "default" if p.source.startswith("assumed") else "estimate"


@lru_cache(maxsize=1)
def waterjet_parameter_names() -> tuple:
    """The parameter names of `ship: waterjet` (those of hulls: 2 with two jets; a monohull
    has the same ones, jet_x_2 and jet_y_2 with two jets only), in order."""
    data = ShipData(name="waterjet", title="", particulars=_NAMES_PARTICULARS, where="")
    return catamaran_parameters(data.__getitem__, "").names


BUILDERS = {"waterjet": build_waterjet}
