"""The RoRo ferries of seed 001 (Krüger & Haack 2004): `roro1` (single screw, 2-stroke diesel,
CPP on a combinator, crash-stop program fitted) and `roro2` (twin screw, 4-stroke diesels,
CPPs at constant revolutions with load control, no crash-stop program on board).

Source of the ships and their trials: S. Krüger, T. Haack (2004), Design of propulsion control
systems based on the simulation of nautical manoeuvres, PRADS 2004 (seed 001), Tables 2-6;
particulars in trialdata/roro1.yaml and trialdata/roro2.yaml (most of them assumed there, each
saying why). The seed's own simulator is a Söding (1984) body-force model whose hull
coefficients are not published, so the hull here is an ESTIMATE from the particulars, and every
number below is a Parameter naming its source or saying that it is assumed.

Components, in this order (shipident.models.plant requires the plant before the propellers):

1. `shipident.models.mmg.MmgHull` with
   * R'_0 from the Holtrop & Mennen (1982) resistance at the service speed
     (`shipident.models.resistance.holtrop_mennen_1982`) on the hull form of `holtrop_hull` (the
     trial files give L, B, T, volume; the form coefficients are assumed there, see `holtrop_hull`),
     plus the wetted area of the rudder(s) as an appendage. MmgHull scales the resistance with U^2
     (R'_0 constant), so the estimate is exact at the service speed only.
   * the lateral derivatives of Kijima, Nakiri & Tsutsui (1990) (`shipident.models.empirical.
     kijima_derivatives`), mapped to the MMG names: Y'_v, Y'_r, N'_v, N'_r, Y'_vvr, Y'_vrr,
     N'_vvr, N'_vrr are the same monomials in both forms and are taken as they are; Kijima's
     v'|v'| and r'|r'| terms have no MMG counterpart and are replaced by the cubic term that
     fits them best in least squares over |v'| <= V_RANGE and |r'| <= R_RANGE
     (c x|x| ~ c3 x^3 with c3 = 7 c / (6 a) on [-a, a]; `kijima_to_mmg`). Y'_r includes the
     (m' + m'_x) of the MMG motion equation (see kijima_derivatives).
   * surge derivatives X'_vv, X'_vr, X'_rr, X'_vvvv: Kijima gives none; the captive-model
     values of the fine-form single-screw ship SEIUN MARU (C_b 0.508; Yoshimura & Masumoto
     2012) are taken as the nearest published hull (SEIUN).
2. `shipident.models.plant.Plant` (seed 001's plant: governor, 2-/4-stroke engine, CPP actuator,
   combinator or constant revolutions, load control, crash-stop program), parameters from
   `shipident.models.plant_defaults.plant_parameters` with the trial files' power, rpm and propeller
   diameter.
3. `shipident.models.propulsors.ShaftPropellers` with a controllable-pitch propeller built as seed
   001 built its own (`BladeElementCPP`): the Wageningen B-series blade of the trial file's Z,
   A_E/A_0, P/D turned about its spindle, its four-quadrant curves at every pitch from blade-
   element momentum theory with Glauert's empirical turbulent-wake correction, calibrated to
   and corrected to the B-series first quadrant at design pitch (Oosterveld & van Oossanen
   1975). Wake fraction and thrust deduction ahead from Holtrop & Mennen (1982)
   (`holtrop_propulsion_factors`); Ship 1 with the MMG wake change in manoeuvring (KVLCC2
   coefficients, assumed), Ship 2 without (see `_propeller_parameters`). Ship 2's shafts at
   y = -/+ shaft_separation_m / 2 (port first), each in its own cross flow in a turn
   (`oblique_inflow`: the outer shaft in the full geometric cross flow at the stern, the inner
   one in the hull's lee with SEIUN MARU's flow-straightening fraction; assumed).
4. `shipident.models.mmg.MmgRudder`: Ship 2's two rudders are modelled as ONE equivalent rudder of
   the total area behind the mean slipstream of the two propellers (the MMG rudder reads the mean
   thrust per disc), which is exact for straight running and symmetric loading; in a turn the
   inner and outer slipstreams differ and that difference is lost. Interaction coefficients
   t_R, a_H, x'_H, epsilon, kappa, gamma_R, l'_R from SEIUN MARU (single screw: an assumption
   for Ship 2's twin rudders), the lift slope from Fujii's formula with an assumed aspect
   ratio.

Added masses: m'_x from Söding's formula, m'_y and J'_z from Clarke et al. (1983)
(`shipident.models.empirical.clarke_added_masses`).

Symmetry: Ship 1 is NOT exactly symmetric. Its hull, plant and propeller are (a single screw on
the centreline; the four-quadrant characteristic has no side force or transverse wake of a
right-handed screw), but the MMG terms that stand for the rotation asymmetry of a single
right-handed screw are kept: the wake change C_2 differs for beta_P > 0 and < 0 (KVLCC2 values)
and the flow straightening gamma_R for beta_R > 0 and < 0 (SEIUN MARU values), so turns to port
and starboard differ a little; with C_2_plus = C_2_minus and gamma_R_plus = gamma_R_minus they
mirror exactly (tests/test_roro.py). Ship 2's counter-rotating pair of screws has no net
rotation asymmetry: its equivalent rudder takes the mean of SEIUN MARU's gamma_R_plus and
gamma_R_minus for both signs, its shafts are at -/+ y, and its turns mirror exactly.

Speed: with the trial files' assumed plants and propellers full ahead holds about 23.2 kn
(Ship 1) and 21.7 kn (Ship 2), so the trials' approaches (23 and 22.5 kn; 21.5 and 20.3 kn)
are steady. Above the full-ahead speed `RoroOperation` starts the run from u0 at full ahead
(not steady, as `--u0` with `--lever 100` would) instead of refusing it: see
`RoroOperation.controls`.

Known deviations of this prior (measured, not tuned away; see tests/test_roro.py):
* the outer propeller of Ship 2 keeps a slightly HIGHER pitch in a turn (78.4 % against the
  inner's 78.2 %; seed: outer 73 %, inner 82 %): the per-shaft cross flow loads the outer
  shaft more, but only to second order (+0.8 % torque), less than its larger axial inflow
  u - r y_P unloads it (xfail);
* crash stops are shorter than the seed's simulations (Ship 1 829 m with the crash-stop
  program and 867 m without, seed 977 and 1022 m; Ship 2 701 m, seed 775 m), though with the
  program's effect of the seed's size and sign (-4.4 % on Ship 1, seed -4.4 %);
* `stop:idle` (lever 0, zero pitch): at zero pitch the turned blade's inner sections keep a
  positive pitch and the camber lifts, so the propeller at low speed still pushes ahead and
  the ship creeps on; that stop may never end (ManoeuvreError).

The operation (`RoroOperation`): the throttle is the lever(s), `--lever PCT` sets every lever,
`--csp on|off` the crash-stop program (default: on for Ship 1, which has one; off for Ship 2,
which has none; on for Ship 2 is the seed's what-if), full ahead is lever 100 %, a crash stop is
lever -100 % (full astern) until the ship is stopped.
"""

import math

from .cpp import BladeElementCPP
from .empirical import clarke_added_masses, kijima_derivatives
from .mmg import MmgHull, MmgRudder, smoothing_widths
from .parameters import Parameter, ParameterSet
from .plant import Plant
from .plant_defaults import plant_parameters
from .propulsors import ShaftPropellers, shaft_parameters
from .resistance import NU_SEA_15C, HoltropHull, holtrop_mennen_1982
from .roro_operation import RoroOperation, RoroShip, _plant  # noqa: F401 (re-exported)
from .ship import Ship
from .shipdata import ShipData

KNOT = 1852.0 / 3600.0

CITATIONS = (
    "Krüger, S., Haack, T. (2004) Design of propulsion control systems based on the simulation "
    "of nautical manoeuvres. PRADS 2004, Lübeck-Travemünde (seed 001)",
    "Holtrop, J., Mennen, G.G.J. (1982) An approximate power prediction method. International "
    "Shipbuilding Progress 29(335):166-170",
    "Kijima, K., Nakiri, Y., Tsutsui, Y. (1990) Prediction method of ship manoeuvrability in deep "
    "and shallow waters. MARSIM & ICSM'90, Tokyo, pp. 311-318",
    "Clarke, D., Gedling, P., Hine, G. (1983) The application of manoeuvring criteria in hull "
    "design using linear theory. Trans. RINA 125:45-68",
    "Yoshimura, Y., Masumoto, Y. (2012) Hydrodynamic database and manoeuvring prediction method "
    "with medium high-speed merchant ships and fishing vessels. MARSIM 2012",
    "Oosterveld, M.W.C., van Oossanen, P. (1975) Further computer-analyzed data of the "
    "Wageningen B-screw series. Int. Shipbuilding Progress 22:251-262",
    "Yasukawa, H., Yoshimura, Y. (2015) Introduction of MMG standard method for ship maneuvering "
    "predictions. J. Mar. Sci. Technol. 20:37-52",
)

#: least-squares range of the mapping of Kijima's v'|v'| and r'|r'| terms to cubic terms: the
#: drift and yaw-rate range of a hard-over turn of these ships (drift angle up to about 24 deg,
#: r' up to about 0.8 for a tactical diameter of about 2.8 L).
V_RANGE = 0.4
R_RANGE = 0.8

#: SEIUN MARU (training ship, L 105 m, C_b 0.508, single screw), captive-model MMG values of
#: Yoshimura & Masumoto (2012) as transcribed in nikpau/mmgdynamics
#: src/mmgdynamics/calibrated_vessels.py (commit 032fe0cc; a_H there cites Quadvlieg 2013;
#: X'_rr is 0.022 there with an alternative 0.355 commented out). Not checked against the paper.
SEIUN = {"X_vv": -0.0804, "X_vr": 0.072, "X_rr": 0.022, "X_vvvv": 0.439,
         "t_R": 0.341, "a_H": 0.236, "x_H": -0.4, "epsilon": 1.033, "kappa": 0.676,
         "gamma_R_plus": 0.394, "gamma_R_minus": 0.312, "l_R": -0.947}
SEIUN_SRC = ("SEIUN MARU (C_b 0.508, fine single-screw hull), Yoshimura & Masumoto 2012 (MARSIM) "
             "as transcribed in nikpau/mmgdynamics calibrated_vessels.py, not checked against "
             "the paper; taken as the nearest published fine hull (assumed transferable)")

#: MMG wake change in manoeuvring (KVLCC2, Yasukawa & Yoshimura 2015 as coded in public
#: projects: ShipMMG/shipmmg, ShipMMG.jl, nikpau/mmgdynamics, MarWaltz/TUD_RL): the only
#: published set here.
KVLCC2_WAKE = {"C_1": 2.0, "C_2_plus": 1.6, "C_2_minus": 1.1}

#: rudder aspect ratio (span^2 / area) assumed for the lift slope and the span
RUDDER_ASPECT = 1.5

#: steering rate (deg/s): SOLAS II-1 reg. 29 minimum, 35 deg one side to 30 deg the other in
#: 28 s (65/28 deg/s); the seed does not give the steering gear
RUDDER_RATE_DEG_S = 65.0 / 28.0

#: assumed hull form for Holtrop & Mennen (not in the seed; see holtrop_hull)
LCB_PCT = -2.0
C_STERN = 0.0
ONE_PLUS_K2_RUDDER = 1.5




# -- estimates from the particulars --------------------------------------------------------

def kijima_to_mmg(k, v_range=V_RANGE, r_range=R_RANGE):
    """MMG hull derivatives (MmgHull names) from Kijima's v-form (`kijima_derivatives`).

    Same monomials: Y_v, Y_r, Y_vvr, Y_vrr, N_v, N_r, N_vvr, N_vrr. Kijima's c v'|v'| becomes
    c3 v'^3 with c3 = 7 c / (6 a), the least-squares fit of the odd function c x|x| by c3 x^3 on
    [-a, a] (minimise int (c x^2 - c3 x^3)^2 dx over [0, a]: c3 = c (a^6/6) / (a^7/7)); a =
    v_range for v', r_range for r'.
    """
    fv, fr = 7.0 / (6.0 * v_range), 7.0 / (6.0 * r_range)
    out = {}
    for s in ("Y", "N"):
        for key in ("_v", "_r", "_vvr", "_vrr"):
            out[s + key] = k[s + key]
        out[s + "_vvv"] = fv * k[s + "_vv"]
        out[s + "_rrr"] = fr * k[s + "_rr"]
    return out


def holtrop_hull(particular, A_R):
    """The HoltropHull of a ferry from its trial-file particulars (Lpp_m, B_m, T_m, volume_m3)
    and the ASSUMED hull form (the seed gives none):

    * waterline length = Lpp (not given; a transom stern ferry has L_WL close to Lpp);
    * even keel (T_F = T_A = T_m, the trial draught is not stated);
    * lcb 2 % of L aft of midship (LCB_PCT; fast ships at F_n 0.26-0.28 carry it aft);
    * C_M = 1.006 - 0.0056 C_B^-3.56 (Kerlen's regression for the midship coefficient, quoted
      from memory from Schneekluth & Bertram 1998, not checked), C_WP = (1 + 2 C_B)/3
      (Schneekluth & Bertram's estimate, likewise);
    * no bulbous bow and no immersed transom (unknown: the conservative choice, both would
      reduce the estimate at this Froude number), normal stern (C_stern 0);
    * appendages: the rudder(s), wetted area 2 A_R with 1 + k_2 = 1.5 (Holtrop & Mennen's
      value for a rudder behind a skeg/stern, quoted from memory).
    """
    L, B, T, V = (particular(k) for k in ("Lpp_m", "B_m", "T_m", "volume_m3"))
    C_B = V / (L * B * T)
    C_M = 1.006 - 0.0056 * C_B ** -3.56
    C_WP = (1.0 + 2.0 * C_B) / 3.0
    return HoltropHull(L=L, B=B, T_F=T, T_A=T, volume=V, lcb=LCB_PCT, C_M=C_M, C_WP=C_WP,
                       S_APP=2.0 * A_R, one_plus_k2=ONE_PLUS_K2_RUDDER, C_stern=C_STERN)


def holtrop_propulsion_factors(h, D, n_screws, res):
    """Wake fraction w and thrust deduction t of Holtrop & Mennen (1982) (floats).

    `res` is the holtrop_mennen_1982 result at the speed of interest (C_F, C_A, 1 + k_1), from
    which C_V = (1 + k_1) C_F + C_A. The formulas as transcribed identically (constants
    0.0661875, 1.21756, 0.24558, 0.09726, 0.11434; 0.001979, 1.0585, 0.00524, 0.1418; twin
    screw 0.3095, 0.23, 0.325, 0.1885) by several public Holtrop-Mennen codes; one of them has
    0.000524 for 0.00524 and one S/(L T) for c_8 (the majority is taken); the paper was not
    available here.

    Single screw (conventional stern):
        C_P1 = 1.45 C_P - 0.315 - 0.0225 lcb
        c_8 = B S / (L D T_A)  (B/T_A < 5),  S (7 B/T_A - 25) / (L D (B/T_A - 3))  (else)
        c_9 = c_8 (c_8 < 28), 32 - 16 / (c_8 - 24) (else);  c_11 = T_A/D (T_A/D < 2), else
              0.0833333 (T_A/D)^3 + 1.33333
        w = c_9 C_V L/T_A (0.0661875 + 1.21756 c_11 C_V / (1 - C_P1))
            + 0.24558 sqrt(B / (L (1 - C_P1))) - 0.09726 / (0.95 - C_P) + 0.11434 / (0.95 - C_B)
            + 0.75 C_stern C_V + 0.002 C_stern
        c_10 = B/L (L/B > 5.2), 0.25 - 0.003328402 / (B/L - 0.134615385) (else)
        t = 0.001979 L / (B - B C_P1) + 1.0585 c_10 - 0.00524 - 0.1418 D^2 / (B T)
            + 0.0015 C_stern
    Twin screw:
        w = 0.3095 C_B + 10 C_V C_B - 0.23 D / sqrt(B T),  t = 0.325 C_B - 0.1885 D / sqrt(B T)
    """
    L, B, T, T_A = h.L, h.B, h.T, h.T_A
    C_B, C_P, S, lcb = h.C_B, h.prismatic, h.wetted_surface, h.lcb
    C_V = float(res["one_plus_k1"]) * float(res["C_F"]) + float(res["C_A"])
    if n_screws == 2:
        w = 0.3095 * C_B + 10.0 * C_V * C_B - 0.23 * D / math.sqrt(B * T)
        t = 0.325 * C_B - 0.1885 * D / math.sqrt(B * T)
        return w, t
    if n_screws != 1:
        raise ValueError("holtrop_propulsion_factors: one or two screws")
    C_P1 = 1.45 * C_P - 0.315 - 0.0225 * lcb
    if B / T_A < 5:
        c8 = B * S / (L * D * T_A)
    else:
        c8 = S * (7 * B / T_A - 25) / (L * D * (B / T_A - 3))
    c9 = c8 if c8 < 28 else 32 - 16 / (c8 - 24)
    c11 = T_A / D if T_A / D < 2 else 0.0833333 * (T_A / D) ** 3 + 1.33333
    Cs = h.C_stern
    w = (c9 * C_V * L / T_A * (0.0661875 + 1.21756 * c11 * C_V / (1 - C_P1))
         + 0.24558 * math.sqrt(B / (L * (1 - C_P1))) - 0.09726 / (0.95 - C_P)
         + 0.11434 / (0.95 - C_B) + 0.75 * Cs * C_V + 0.002 * Cs)
    c10 = B / L if L / B > 5.2 else 0.25 - 0.003328402 / (B / L - 0.134615385)
    t = (0.001979 * L / (B - B * C_P1) + 1.0585 * c10 - 0.00524 - 0.1418 * D**2 / (B * T)
         + 0.0015 * Cs)
    return w, t


def fujii_lift_slope(aspect_ratio):
    """Rudder normal-force gradient f_alpha = 6.13 Lambda / (Lambda + 2.25) (per rad) of Fujii
    & Tsuda (1961), the formula the MMG method uses (Yasukawa & Yoshimura 2015 cite it; quoted
    from memory, not checked against Fujii's paper)."""
    return 6.13 * aspect_ratio / (aspect_ratio + 2.25)


# -- parameters -------------------------------------------------------------------------------

def roro_prior(particular):
    """The numbers behind a ferry's prior (floats) from its trial-file particulars
    (`particular(name)`): hull form and Holtrop resistance at the service speed, wake fraction,
    thrust deduction, rudder span, R'_0."""
    shafts = int(particular("n_shafts"))
    L, B, d, vol, rho = (particular(k) for k in ("Lpp_m", "B_m", "T_m", "volume_m3",
                                                   "rho_kg_m3"))
    U = particular("speed_kn") * KNOT
    D = particular("Dp_m")
    A_R = particular("AR_m2")
    n_rudders = int(particular("n_rudders"))
    h = holtrop_hull(particular, A_R)
    res = holtrop_mennen_1982(U, h, rho, NU_SEA_15C)
    w, t = holtrop_propulsion_factors(h, D, shafts, res)
    R = float(res["R_T"])
    A_R1 = A_R / n_rudders
    H_R = math.sqrt(RUDDER_ASPECT * A_R1)
    return {"shafts": shafts, "L": L, "B": B, "d": d, "volume": vol, "rho": rho,
            "mass": rho * vol, "C_B": vol / (L * B * d), "U": U, "D": D, "A_R": A_R,
            "n_rudders": n_rudders, "hull": h, "res": res, "R": R,
            "R_0": R / (0.5 * rho * L * d * U**2), "w": w, "t": t, "H_R": H_R}


def _hull_parameters(f, where):
    P = Parameter
    h, res = f["hull"], f["res"]
    src_R = (f"Holtrop & Mennen 1982 (shipident.models.resistance.holtrop_mennen_1982) at the "
             f"service speed {f['U'] / KNOT:g} kn ({where} speed_kn): "
             f"R_T = {f['R'] / 1e3:.0f} kN (R_F "
             f"{float(res['R_F']) / 1e3:.0f}, 1 + k_1 = {float(res['one_plus_k1']):.3f}, R_W "
             f"{float(res['R_W']) / 1e3:.0f}, R_APP {float(res['R_APP']) / 1e3:.0f}, R_A "
             f"{float(res['R_A']) / 1e3:.0f} kN; F_n {float(res['Fn']):.3f}) on the hull form "
             f"of shipident.models.roro.holtrop_hull (C_M {h.C_M:.3f}, C_WP {h.C_WP:.3f}, lcb "
             f"{h.lcb:g} %, no bulb, no transom: assumed), R'_0 = R_T / ((rho/2) L d U^2)")
    m_prime = f["mass"] / (0.5 * f["rho"] * f["L"] ** 2 * f["d"])
    am = clarke_added_masses(f["L"], f["B"], f["d"], f["C_B"], f["volume"], f["rho"])
    k = kijima_derivatives(f["L"], f["B"], f["d"], f["C_B"], m_prime, float(am["m_x"]))
    mmg = kijima_to_mmg(k)
    kij = (f"Kijima et al. 1990 (shipident.models.empirical.kijima_derivatives) from {where} "
           "Lpp_m, B_m, T_m, volume_m3")
    out = [P("R_0", f["R_0"], "-", 0.0, None, src_R,
             "resistance coefficient R'_0 in straight motion")]
    for key in ("X_vv", "X_vr", "X_rr", "X_vvvv"):
        out.append(P(key, SEIUN[key], "-", None, None, f"assumed: {SEIUN_SRC}",
                     f"hull surge derivative {key}'"))
    bounds = {"Y_v": (None, 0.0), "N_r": (None, 0.0)}
    for s in ("Y", "N"):
        for key in ("_v", "_r", "_vvv", "_vvr", "_vrr", "_rrr"):
            name = s + key
            if key in ("_vvv", "_rrr"):
                kk = s + ("_vv" if key == "_vvv" else "_rr")
                a = V_RANGE if key == "_vvv" else R_RANGE
                src = (f"{kij}: Kijima's {kk}' = {k[kk]:.4f} (coefficient of "
                       f"{'v' if key == '_vvv' else 'r'}'|.|) mapped to the cubic term by least "
                       f"squares on |{'v' if key == '_vvv' else 'r'}'| <= {a:g} (x 7/(6 x {a:g})"
                       ", shipident.models.roro.kijima_to_mmg; assumed range)")
            else:
                src = f"{kij}; same monomial in Kijima's and the MMG form"
            lo, hi = bounds.get(name, (None, None))
            out.append(P(name, float(mmg[name]), "-", lo, hi, src, f"hull derivative {name}'"))
    masses = [
        P("m_x", float(am["m_x"]), "-", 0.0, None,
          f"Söding 1982 m_x = m / (pi sqrt(L^3/V) - 14) "
          f"(shipident.models.empirical.clarke_added_masses) from {where} Lpp_m, volume_m3",
          "added mass m'_x = m_x / ((rho/2) L^2 d)"),
        P("m_y", float(am["m_y"]), "-", 0.0, None,
          f"Clarke et al. 1983 (shipident.models.empirical.clarke_added_masses) from {where} "
          "Lpp_m, B_m, T_m, volume_m3", "added mass m'_y = m_y / ((rho/2) L^2 d)"),
        P("J_z", float(am["J_z"]), "-", 0.0, None,
          f"Clarke et al. 1983 (shipident.models.empirical.clarke_added_masses) from {where} "
          "Lpp_m, B_m, T_m, volume_m3", "added moment of inertia J'_z = J_z / ((rho/2) L^4 d)"),
        P("x_G", LCB_PCT / 100.0 * f["L"], "m", -0.5 * f["L"], 0.5 * f["L"],
          f"assumed: G above the assumed centre of buoyancy (lcb {LCB_PCT:g} % of L, "
          "shipident.models.roro.holtrop_hull; even keel)",
          "longitudinal centre of gravity, forward of midship"),
        P("k_zG", 0.25, "-", 0.01, 0.5,
          "assumed: I_zG = m (0.25 L)^2, the usual radius of gyration of merchant ships",
          "yaw radius of gyration about G as a fraction of L"),
    ]
    return out + masses


def _propeller_parameters(f, where, particular):
    shafts = f["shafts"]
    if shafts == 1:
        y = [0.0]
        y_src = "single screw on the centreline"
    else:
        sep = particular("shaft_separation_m")
        y = [-0.5 * sep, 0.5 * sep]
        y_src = f"{where} shaft_separation_m / 2, port negative"
    src = (f"{where} Dp_m; shaft position: {y_src}; wake fraction w_P0 = {f['w']:.3f} and thrust "
           f"deduction t_P = {f['t']:.3f} from Holtrop & Mennen 1982 "
           f"({'single' if shafts == 1 else 'twin'} screw, shipident.models.roro."
           "holtrop_propulsion_factors) at the service speed")
    wake = oblique = None
    if shafts == 2:
        # twin screws off the centreline: in a turn the shafts sit in different cross flows
        # (seed 001: 'the outer propeller is exposed to a greater cross flow than the inner')
        oblique = dict(
            x_P_oblique=-0.5, gamma_P_windward=1.0,
            gamma_P_leeward=0.5 * (SEIUN["gamma_R_plus"] + SEIUN["gamma_R_minus"]),
            source=("assumed: propellers at the aft perpendicular (x'_P = -0.5); the shaft on the "
                    "side the stern moves towards stands outboard of the hull in the full "
                    "geometric cross flow (1), the other in the lee of hull and skeg receives "
                    "the fraction the MMG flow-straightening coefficient gives a rudder behind "
                    f"the hull, SEIUN MARU's mean gamma_R ({SEIUN_SRC})"))
    if shafts == 1:
        # a centreline propeller in the hull's wake shadow: the MMG wake change in manoeuvring
        # applies; Ship 2's outboard propellers run in a weak wake (w_P0 about 0.1) whose
        # change with drift the single-screw regression does not describe, so it has none
        wake = dict(KVLCC2_WAKE, x_P=-0.5,
                    source=("assumed: KVLCC2 values of the MMG standard method (Yasukawa & "
                            "Yoshimura 2015 as coded in public projects: ShipMMG/"
                            "shipmmg, ShipMMG.jl, nikpau/mmgdynamics, MarWaltz/TUD_RL), "
                            "the only published set; x'_P = -0.5 "
                            "(propeller at the aft perpendicular)"))
    return shaft_parameters(D_P=f["D"], y_P=y, w_P0=f["w"], t_P=f["t"], source=src, cpp=True,
                            mmg_wake=wake, dphi_gain=False, oblique=oblique)


def _rudder_parameters(f, where):
    P = Parameter
    f_alpha = fujii_lift_slope(RUDDER_ASPECT)
    n_r = f["n_rudders"]
    eq = ("" if n_r == 1 else f"; the {n_r} rudders as one equivalent rudder of the total area "
          "behind the mean slipstream (shipident.models.roro docstring)")
    vals = dict(SEIUN)
    sym = ""
    if f["shafts"] == 2:
        # counter-rotating twin screws: no net rotation asymmetry for the rudder pair
        vals["gamma_R_plus"] = vals["gamma_R_minus"] = 0.5 * (SEIUN["gamma_R_plus"]
                                                              + SEIUN["gamma_R_minus"])
        sym = ("; gamma_R: the mean of SEIUN MARU's 0.394 (beta_R > 0) and 0.312 (< 0) for both "
               "signs, since a counter-rotating pair of screws has no net rotation asymmetry")
    out = [P(key, vals[key], "-", lo, hi,
             f"assumed: {SEIUN_SRC}{eq}{sym if key.startswith('gamma') else ''}", desc)
           for key, lo, hi, desc in (
               ("t_R", 0.0, 0.99, "steering resistance deduction factor"),
               ("a_H", None, None, "rudder force increase factor"),
               ("x_H", -1.0, 1.0,
                "x'_H: longitudinal position of the additional lateral force, per L"),
               ("epsilon", 0.0, None, "ratio of wake fractions at rudder and propeller"),
               ("kappa", 0.0, None, "experimental constant of the rudder inflow u_R"),
               ("gamma_R_plus", 0.0, None, "flow straightening coefficient, beta_R > 0"),
               ("gamma_R_minus", 0.0, None, "flow straightening coefficient, beta_R < 0"),
               ("l_R", None, None, "l'_R: effective longitudinal rudder position in beta_R"))]
    out += [
        P("x_R", -0.5, "-", -1.0, 1.0, "assumed: rudder stock at the aft perpendicular",
          "x'_R: longitudinal rudder position, per L"),
        P("f_alpha", f_alpha, "-", 0.0, None,
          f"Fujii & Tsuda 1961 f_alpha = 6.13 L/(L + 2.25) "
          f"(shipident.models.roro.fujii_lift_slope) at an assumed aspect ratio "
          f"{RUDDER_ASPECT:g} (rudder span not in the seed)",
          "rudder lift gradient coefficient"),
        P("eta", min(f["D"] / f["H_R"], 1.0), "-", 0.0, 1.0,
          f"D_P / H_R with {where} Dp_m and the span H_R = sqrt({RUDDER_ASPECT:g} x area per "
          f"rudder) = {f['H_R']:.2f} m (assumed aspect ratio; {where} AR_m2 / n_rudders)",
          "ratio of propeller diameter to rudder span"),
        P("A_R", f["A_R"], "m2", 0.0, None, f"{where} AR_m2 (total{eq})",
          "profile area of the movable rudder(s)"),
        P("tau_R", 0.02 * f["L"] / f["U"], "s", 1e-6, None,
          "assumed: 0.02 L/U_service, a small steering-gear lag (as shipident.models.ships for "
          "KVLCC2)",
          "time constant of the steering gear for small errors"),
    ]
    return out


def roro_parameters(name, particular, where, mode=None):
    """The full ParameterSet of a ferry (hull, masses, plant, propellers, rudder) and
    `roro_prior`'s dict. `mode`: the plant's control, "combinator" or "constant_rev"
    (default seed 001's: the combinator on one shaft, constant revolutions on two)."""
    f = roro_prior(particular)
    engine = "2-stroke" if str(particular("propulsion")).startswith("2-stroke") else "4-stroke"
    mode = mode or default_mode(f["shafts"])
    sources = {"power": f"{where} particular power_kW (assumed there, per shaft)",
               "n_rated": f"{where} particular rpm_max_rpm / 60 (assumed there)",
               "D_P": f"{where} particular Dp_m (assumed there)"}
    plant = plant_parameters(engine=engine, mode=mode, power_W=particular("power_kW") * 1e3,
                             n_rated=particular("rpm_max_rpm") / 60.0, D_P=f["D"],
                             sources=sources)
    params = (_hull_parameters(f, where) + plant + _propeller_parameters(f, where, particular)
              + _rudder_parameters(f, where))
    return ParameterSet(params), f


def default_mode(shafts):
    """Seed 001's plant control for a number of shafts: Ship 1's combinator on one shaft,
    Ship 2's constant revolutions on two."""
    return "combinator" if shafts == 1 else "constant_rev"


def assemble_roro(data: ShipData, params, f, rudder_rate, citations=CITATIONS, *, mode=None,
                  delta_max=None, csp=None, extra_components=()) -> Ship:
    """The one path from a ship's parameters to a right-hand side with seed 001's plant (MMG
    hull, seed 001's plant, blade-element CPP(s), MMG rudder(s)), for `roro1` and `roro2`
    (their files are of the generic kinds `mmg` with `plant:` and `twin_screw`), every
    `ship: twin_screw` (shipident.models.generic_twin) and every `ship: mmg` with a `plant:`
    (shipident.models.generic_plant).

    `f` holds shafts, L, d (m), rho (kg/m3), mass (kg), D (propeller diameter, m), U (service
    speed, m/s); rudder_rate (rad/s) is the default rudder rate; `mode` the plant's control
    (default `default_mode`); `delta_max` the hard-over angle (rad; default the particular
    delta_max_deg); `csp` whether a crash-stop program is fitted (default: the particular
    crash_stop_program is "fitted"); `extra_components` are added after the rudder (a bow
    thruster; their parameters must be in `params`). Particulars read: Z_blades, AEA0, PD and
    those defaults."""
    particular = data.__getitem__
    shafts = f["shafts"]
    char = BladeElementCPP(particular("Z_blades"), particular("AEA0"), particular("PD"))
    components = [MmgHull(), Plant(shafts, mode or default_mode(shafts)),
                  ShaftPropellers(char, n_shafts=shafts, cpp=True, pitch_servo=False,
                                  mmg_wake=shafts == 1, oblique_inflow=shafts == 2),
                  MmgRudder(), *extra_components]
    const = {"L": f["L"], "d": f["d"], "rho": f["rho"], "mass": f["mass"],
             **smoothing_widths(f["L"], f["D"])}
    if csp is None:
        csp = str(particular("crash_stop_program")).strip().lower() == "fitted"
    if delta_max is None:
        delta_max = math.radians(particular("delta_max_deg"))
    return RoroShip.build(
        name=data.name, case=data.case, title=data.title, particulars=dict(data.particulars),
        params=params, components=components, const=const, U_service=f["U"],
        delta_max=delta_max, rudder_rate_default=rudder_rate, has_astern=True,
        citations=citations, operation=RoroOperation(shafts, csp))
