"""The HERSO 1 model family: the inland motor cargo vessel MV HERSO 1 (Johann Welker type) of
seed 002 (Hargitai, Schweighofer & Simongáti 2019, Periodica Polytechnica Transp. Eng.
47(2):111-117, doi:10.3311/PPtr.10609), the parts from which the generic kind `ship: inland`
(shipident.models.generic_inland) builds any inland ship, the built-in `herso1` in its five
retrofit cases among them (trialdata/herso1.yaml, `model: {kind: inland}`):

* hull: `shipident.models.inland.CrossFlowHull` (Holtrop & Mennen 1982 resistance, seed-002
  cross-flow lateral force and moment, slender-body lift) on a `HoltropHull` of the case's
  particulars;
* propulsion: `PowerLimitedShaft` (this module: for HERSO 1 the 780 kW Deutz RBV 8M 545,
  directly driven, 393 rpm at most) around `shipident.models.propulsors.ShaftPropellers` with
  the particular `propulsor`: the ducted Ka4-70 in nozzle 19A (HERSO 1: P/D 1.175, D 1.55 m,
  Z = 4; `Ka470Nozzle19A` made four-quadrant by `design_characteristic`), or (case 5)
  `pump_propeller_scenario`, an ASSUMED characteristic;
* rudder: `shipident.models.inland.CoefficientRudder` with `rudder_parameters` of the rudder
  system (HERSO 1: 4-bladed conventional 10.08 m2 in cases 1, 2, 5; 2-bladed fishtail 6.5 m2
  in case 3; 3-bladed Jenckel 7.5 m2 in case 4); its slipstream factor k_slip bounded by the
  jet's momentum (`momentum_bound_k_slip`: the jet part of the hard-over lateral force is the
  thrust turned through the rudder angle);
* `shipident.models.propulsors.BowThruster` (control `bow_thruster`, 0 in every trial);
* added masses from seed 002's momentum-thickness formulas (`shipident.models.inland.
  momentum_thickness_added_masses`), evaluated with the case's hull.

Each HERSO 1 case changes only what its retrofit changes, as particulars of its trial-file
entry: case 2 the length and displacement (every empirical estimate follows the new hull),
cases 3-4 the rudder system (type, area, blade count, hence blade geometry and coefficients),
case 5 the `propulsor`. Fresh water, rho = 1000 kg/m3 (trial file).

Engine (`PowerLimitedShaft`): the shaft turns at the ordered revolutions n_cmd (1/s; rps =
rpm/60, directly driven), except with the control `full_throttle` = 1, when the fuel rack is at
its limit: the shaft then turns where the propeller absorbs the rated power, but never faster
than n_cmd (the governor's maximum speed). `full_ahead` orders n_cmd = 393/60 1/s with
full_throttle = 1 (the straight runs from rest, 'accelerated with full throttle ... with the same
engine power', seed 002 Sec. 4, 4.1). A revolutions order (--rps/--rpm, the steady approach of a
turn at a given speed, the crash stop) is held whatever the load: an ideal governor, whose shaft
power is published (`P_shaft`, `power_ratio`) so that an overload shows. This split is needed,
not chosen for convenience: with the Holtrop prior the ship's top speed at 780 kW is about
17.7 km/h, below the 18 km/h approach of the trial file's turns (which then needs about
860 kW delivered, 112 % of eta_S x 780 kW, at 379 rpm; the lengthened case 2 even 1070 kW at
407 rpm), so a power limit in every run would make those trials impossible.

Symmetry: one propeller on the centre line (y_P = 0) and ShaftPropellers has no transverse
force from the propeller's sense of rotation, so the model is port/starboard symmetric (a real
right-handed screw would make it slightly asymmetric; not modelled).
"""

import math

import casadi as ca
import numpy as np

from .fourquadrant import (
    FOURQ_B4_70,
    Corrected4Q,
    Rotated,
    design_characteristic,
    first_quadrant,
    pitch_angle,
)
from .inland import CITATIONS as INLAND_CITATIONS
from .inland import (
    CoefficientRudder,
    CrossFlowHull,
    cross_flow_hull_parameters,
    momentum_thickness_added_masses,
    rudder_coefficients,
    rudder_parameters,
    slipstream_area_fraction,
)
from .mmg import smooth_switch, smoothing_widths, soft_floor
from .openwater import Ka470Nozzle19A, pump_propeller_scenario
from .operation import ShaftOperation
from .parameters import Parameter, ParameterSet
from .propulsors import BowThruster, ShaftPropellers, bow_thruster_parameters, shaft_parameters
from .resistance import NU_FRESH_15C, HoltropHull, holtrop_mennen_1982, ittc57_cf
from .ship import Component, Ship
from .shipdata import ShipData

SEED = "seed 002"

# the seed paper and Holtrop & Mennen, as in shipident.models.inland
CITATIONS = INLAND_CITATIONS[:2] + (
    "Oosterveld, M.W.C. (1970) Wake adapted ducted propellers. NSMB Publ. 345 (Ka-series in "
    "nozzle 19A)",
    "Roddy, R.F., Hess, D.E., Faller, W.E. (2006) Neural network predictions of the 4-quadrant "
    "Wageningen propeller series. NSWCCD-50-TR-2006/004",
)

#: The trial file's rudder_type of a case -> the type of shipident.models.inland.RUDDER_TYPES.
RUDDER_KIND = {"conventional profile": "conventional", "fishtail profile": "fishtail",
               "Jenckel type": "jenckel"}

#: The propulsors of the particular `propulsor` (the trial file's text -> the characteristic
#: `propulsor_characteristic` makes): the Ka4-70 in nozzle 19A, or case 5's assumed
#: pump-propeller scenario (shipident.models.openwater.pump_propeller_scenario).
PROPULSORS = ("nozzle propeller", "pump propeller")

#: Assumed geometry and interaction values (each becomes a Parameter or a documented constant).
#: Blades counted in the propeller jet for the geometric bound of k_slip: the jet of the ducted
#: propeller keeps about the nozzle's width (1.55 m) and its momentum is counted once, so at most
#: one blade's chord times the jet's width sees the slipstream (shipident.models.inland.
#: slipstream_area_fraction; the reading of the HERSO 1 instance in tests/test_inland.py).
BLADES_IN_JET = 1.0
#: Smoothing width of the smooth min of the ordered and the power-limited revolutions, as a
#: fraction of the maximum revolutions: the smooth min is within 5e-4 n_max of the exact min
#: once they differ by 5 % of n_max, and 0.5 % below both where they are equal.
N_MIN_EPS = 0.01
#: Newton iterations of the power-limited revolutions: from the starting point below the error
#: is < 1e-12 relative after 6 (tests/test_herso.py compares with a bracketing root finder).
NEWTON_ITERATIONS = 6
#: Range of advance ratio over which the propeller's K_Q is fitted by a quadratic for the
#: engine limit (covers bollard to the top speed, J about 0.35, with margin).
KQ_FIT_J = (0.0, 0.8)
#: CoefficientRudder's default stall width (rad), for evaluating its coefficients here
STALL_WIDTH = math.radians(4.0)


def herso_hull(pt, C_M=0.99, C_WP=0.93, lcb=1.0, L_WL=None):
    """HoltropHull of a case from its particulars `pt` (dict name -> value).

    Holtrop's L is the waterline length (the seed's L_WL). Not in the seed, ASSUMED for a
    box-like Johann Welker hull (the same values as tests/test_inland.py): midship coefficient
    C_M = 0.99 (nearly rectangular section), waterplane coefficient C_WP = 0.93, centre of
    buoyancy 1 % of L forward of midship, no bulb, no immersed transom at full draught, normal
    stern shape (C_stern = 0), even keel at T. The ship's C_P (0.92) is beyond Holtrop's
    regression range (about 0.85): treat the resistance as a first guess (seed 002 Sec. 3 warns
    that Holtrop is a seagoing method). A generic inland ship (shipident.models.generic_inland)
    passes its own C_M, C_WP, lcb (percent of L forward of midship) and L_WL (m) when given.
    """
    return HoltropHull(L=pt["LWL_m"] if L_WL is None else L_WL, B=pt["B_m"], T_F=pt["T_m"],
                       T_A=pt["T_m"], volume=pt["displacement_t"] * 1000.0 / pt["rho_kg_m3"],
                       lcb=lcb, C_M=C_M, C_WP=C_WP)


def _cite(name, pt, where):
    """A parameter's source that is the particular `name` of `pt`: "SOURCE (WHERE particular
    NAME)", or "WHERE particular NAME" when the trial file's source is not known."""
    given = f"{where} particular {name}"
    return f"{pt.sources[name]} ({given})" if name in pt.sources else given


def kq_quadratic(char, J_range=KQ_FIT_J, n_points=81):
    """Least-squares quadratic K_Q(J) ~ a0 + a1 J + a2 J^2 of a characteristic's first quadrant
    (shipident.models.fourquadrant.first_quadrant) over J_range; returns (a0, a1, a2, max
    residual)."""
    J = np.linspace(*J_range, n_points)
    KQ = first_quadrant(char, J)[1]
    a2, a1, a0 = np.polyfit(J, KQ, 2)
    res = float(np.max(np.abs(np.polyval([a2, a1, a0], J) - KQ)))
    return float(a0), float(a1), float(a2), res


def power_limited_revolutions(V_A, P_D, D, rho, a, kQ=1.0, iterations=NEWTON_ITERATIONS):
    """Revolutions (1/s) at which a propeller with K_Q(J) = a0 + a1 J + a2 J^2 (a = (a0, a1,
    a2), times kQ) absorbs the delivered power P_D (W) at advance speed V_A (m/s):

        2 pi rho D^5 kQ (a0 n^3 + a1 n^2 V_A/D + a2 n V_A^2/D^2) = P_D.

    Scaled by the bollard value n_b = (P_D / (2 pi rho D^5 kQ a0))^(1/3), x = n / n_b solves
    g(x) = x^3 + (a1/a0) b x^2 + (a2/a0) b^2 x - 1 = 0 with b = V_A / (n_b D). Newton's method
    from x0 = 1 + b+ / J_0 (b+ = (b + sqrt(b^2 + 1e-6))/2, a smooth max(b, 0); J_0 the
    zero-torque advance ratio of the quadratic, a2 < 0): for b > 0, x0 - 1 exceeds the positive
    zero of g' (compare the two roots), and right of it g is increasing and convex, so the
    iteration converges monotonically after at most one step. Going astern (b < 0, not an
    operating point of the limit) it starts at x0 = 1, where g' > 0 while |b| < 2 (V_A > -18 m/s
    for HERSO 1). A fixed number of iterations keeps the expression smooth (no branching).
    Floats or SX.
    """
    a0, a1, a2 = a
    c1, c2 = a1 / a0, a2 / a0
    disc = c1 * c1 - 4.0 * c2
    J0 = 2.0 / (-c1 + math.sqrt(disc))  # positive root of 1 + c1 J + c2 J^2 (c2 < 0)
    n_b = (P_D / (2 * math.pi * rho * D**5 * kQ * a0)) ** (1.0 / 3.0)
    b = V_A / (n_b * D)
    x = 1.0 + soft_floor(b, 1e-3) / J0
    for _ in range(iterations):
        g = x**3 + c1 * b * x**2 + c2 * b**2 * x - 1.0
        dg = 3.0 * x**2 + 2.0 * c1 * b * x + c2 * b**2
        x = x - g / dg
    return n_b * x


class PowerLimitedShaft(Component):
    """The HERSO 1 main engine (seed 002 Table 1: Deutz RBV 8M 545, 780 kW, 393 rpm maximum,
    directly driven) as an algebraic shaft-speed relation, wrapped around a `ShaftPropellers`
    component (single shaft on the centre line) that it drives.

        n = n_cmd + f (min_s(n_cmd, n_P) - n_cmd),
        n_P: 2 pi n_P Q(n_P, V_A) = eta_S P_max   (power_limited_revolutions),
        min_s(a, b) = (a + b - sqrt((a - b)^2 + (N_MIN_EPS n_max)^2)) / 2,

    f = the control `full_throttle` (0: revolutions as ordered, an ideal governor; 1: fuel rack at
    its limit, the shaft speed capped where the rated power is absorbed). No plant state: the
    shaft's inertia and the governor's dynamics are neglected (their time constants, seconds,
    are short against the 280 s straight runs). V_A is the propeller's inflow as ShaftPropellers
    computes it ((1 - w) u with the ahead/astern switch); Q uses a quadratic fit of the
    characteristic's first-quadrant K_Q (`kq_quadratic`, residual recorded in `kq_fit`) times
    kQ_factor. Astern (n_cmd < 0) the smooth min is n_cmd itself: the limit acts ahead only (the
    first-quadrant fit does not describe a reversed propeller; astern revolutions are as
    ordered).

    Publishes n (1/s, read by ShaftPropellers), n_power_limit (n_P), then what ShaftPropellers
    publishes, and P_shaft (W, 2 pi n Q of the propeller), power_ratio (P_shaft / (eta_S
    P_max)).
    """

    name = "propeller"
    controls = ("full_throttle",)

    def __init__(self, characteristic, n_max, kq_fit=None):
        self.prop = ShaftPropellers(characteristic)
        self.n_max = float(n_max)
        self.kq_fit = kq_fit if kq_fit is not None else kq_quadratic(characteristic)
        self.requires = tuple(self.prop.requires) + ("P_max", "eta_S")
        self.controls = ("full_throttle",) + tuple(self.prop.controls)

    def forces(self, ctx):
        p, c, v = ctx.p, ctx.const, ctx.vars
        u_k = v["u_r"] - ctx.x["r"] * p["y_P_1"]
        V_A = u_k * smooth_switch(u_k, c["U_eps"], 1 - p["w_P_astern"], 1 - p["w_P0"])
        n_P = power_limited_revolutions(V_A, p["eta_S"] * p["P_max"], p["D_P"], c["rho"],
                                        self.kq_fit[:3], p["kQ_factor"])
        n_cmd = ctx.u["n_cmd"]
        eps = N_MIN_EPS * self.n_max
        n_min = 0.5 * (n_cmd + n_P - ca.sqrt((n_cmd - n_P) ** 2 + eps**2))
        n = n_cmd + ctx.u["full_throttle"] * (n_min - n_cmd)
        ctx.publish(n=n, n_power_limit=n_P)
        X, Y, N = self.prop.forces(ctx)
        P_shaft = 2 * math.pi * n * ctx.vars["torque_1"]
        ctx.publish(P_shaft=P_shaft, power_ratio=P_shaft / (p["eta_S"] * p["P_max"]))
        return X, Y, N


class HersoOperation(ShaftOperation):
    """Operation of HERSO 1: revolutions n_cmd (1/s, directly driven: rps = rpm/60) are the
    throttle; full ahead from rest is the maximum revolutions with the fuel rack at its limit
    (PowerLimitedShaft, control full_throttle = 1); a crash stop orders the full astern
    revolutions -393/60 1/s (the reversible, directly driven engine; astern not power-limited).
    Stopping sequences (idle, reverse@RPM) as ShaftOperation."""

    def __init__(self, n_max):
        self.n_max = float(n_max)

    def full_ahead(self, ship):
        return {"n_cmd": self.n_max, "full_throttle": 1.0}

    def stop_phases(self, ship, spec, cond, t_ref):
        if spec.kind == "crashstop":
            return [("stopping", {"n_cmd": -self.n_max}, None, 400 * t_ref)]
        return super().stop_phases(ship, spec, cond, t_ref)


def momentum_bound_k_slip(rudder, D_P, delta_max):
    """The k_slip at which the slipstream part of the rudder's lateral force at hard over
    (delta_max, rad, no drift) equals the thrust turned through delta_max:

        C_L(delta_max) A_R k_slip T / A_0 = T sin(delta_max),  A_0 = pi D_P^2 / 4,

    so k_slip = A_0 sin(delta_max) / (C_L(delta_max) A_R). Why: by momentum theory of a ducted
    disc at bollard the jet leaves the nozzle, which keeps it from contracting, with the
    momentum flux T (T = rho A_e V_j^2), and rudder blades in that jet can at most turn it to
    the blade angle: lateral force T sin(delta), lost thrust T (1 - cos delta). The drag that
    follows from the coefficients' C_D/C_L at delta_max is of that size too (0.21 T against
    0.18 T for the conventional rudder). Without the bound the prior was unphysical: the seed's
    far-field slipstream (k_slip = 1) on the jet's share of the 10.08 m2 (two blades in the jet,
    k_slip 0.43) gave a lateral rudder force of 3.7 T and a rudder drag of 1.2 T at the start of
    the turn; the ship went astern and spun (drift angle 173 deg). The bound uses the blades'
    coefficients at zero drift; in a turn the flow straightening (gamma_R) lowers the angle of
    attack and the force. `rudder`: {name: value} of the rudder_parameters (rudder_*
    coefficients and A_R)."""
    C_L, _ = rudder_coefficients(delta_max, rudder["rudder_CL_a"], rudder["rudder_CL_stall"],
                                 rudder["rudder_alpha_stall"], rudder["rudder_CL_post"],
                                 rudder["rudder_CD_0"], rudder["rudder_CD_k"],
                                 rudder["rudder_CD_90"], STALL_WIDTH)
    A_0 = math.pi * D_P**2 / 4
    return float(A_0 * math.sin(delta_max) / (float(C_L) * rudder["A_R"]))


def _interaction(pt, where):
    """Wake fraction and thrust deduction ahead, from the block coefficient (floats, sources)."""
    Cb = pt["Cb"]
    w = 0.5 * Cb - 0.05
    t = 0.6 * w + 0.01
    src = (f"assumed: Taylor's single-screw estimate w = 0.5 C_B - 0.05 and t = 0.6 w + 0.01 "
           f"(Taylor 1943 / Harvald 1983, as given by shipcalculators.com 'Wake Fraction & "
           f"Thrust Deduction'; not checked in the books) with C_B = {Cb:g} ({where}); "
           f"no data for a ducted propeller in a tunnel (Kulczyk & Tabaczek 2014, TransNav 8(3), "
           f"doi:10.12716/1001.08.03.08: no reliable early-design method for inland tunnel "
           f"sterns)")
    return w, t, src


def propulsor_characteristic(propulsor, pt, n_max, w):
    """The four-quadrant characteristic of a propulsor of PROPULSORS: the Ka4-70 in nozzle
    19A of pitch ratio PD and Z_blades blades (`design_characteristic`), or the pump-propeller
    scenario derived from it (diameter Dp_m, m; maximum revolutions n_max, 1/s; wake w)."""
    ka = Ka470Nozzle19A(pt["PD"], Z=int(pt["Z_blades"]))
    if propulsor == "nozzle propeller":
        return design_characteristic(ka)
    pump = pump_propeller_scenario(ka, D=pt["Dp_m"], n=n_max, w=w)
    # the other quadrants as the original propeller's (the same turned B4-70 base)
    base = Rotated(FOURQ_B4_70, float(pitch_angle(pt["PD"]) - pitch_angle(1.0)))
    return Corrected4Q(base, pump, name="pump propeller scenario (4Q)")


def inland_parameters(pt, case, hull, U_ref, speed_source, hull_source):
    """The ParameterSet of an inland ship (every value with its source) from its particulars
    `pt` (a ShipData: Lpp_m, T_m, rho_kg_m3, Cb, Dp_m, power_kW, AR_m2, n_rudders,
    rudder_type, HR_m (blade height, m), delta_max_deg, xG_m if given (else the assumed 1 %
    of L_WL); their trial-file sources in `pt.sources` where the parameters cite them), its
    `case` (None: a ship without cases), `hull` (herso_hull), the service speed U_ref (m/s)
    and what that speed and the hull form came from (texts)."""
    where = pt.where
    rho, L = pt["rho_kg_m3"], pt["Lpp_m"]
    rudder_height = float(pt["HR_m"])
    x_G = float(pt["xG_m"]) if "xG_m" in pt else None
    of_case = f" case {case}" if case is not None else ""
    hull_src = (f"{where}{of_case} particulars (LWL_m, B_m, T_m, displacement_t), "
                f"{hull_source} (shipident.models.herso.herso_hull)")
    params = list(cross_flow_hull_parameters(hull, rho=rho, hull_source=hull_src))
    c_lat = next(q.value for q in params if q.name == "c_lat")

    # -- added masses: seed 002's momentum-thickness formulas with this case's hull
    S = hull.wetted_surface
    hm = holtrop_mennen_1982(U_ref, hull, rho, NU_FRESH_15C)
    q = 0.5 * rho * U_ref**2 * S
    C_Fx = float(hm["C_F"])
    C_Rx = float(hm["R_T"] - hm["R_F"]) / q
    v_ref = 0.1 * U_ref
    C_Fy = float(ittc57_cf(v_ref * hull.B / NU_FRESH_15C))
    am = momentum_thickness_added_masses(rho=rho, S=S, L_WL=hull.L, B_WL=hull.B, L=L,
                                         d=pt["T_m"], C_Fx=C_Fx, C_Rx=C_Rx, C_Fy=C_Fy,
                                         C_Ry=c_lat)
    am_src = (f"{SEED} added-mass formulas (text after eq. 1; shipident.models.inland."
              f"momentum_thickness_added_masses) with this case's hull (S = {S:.0f} m2 Holtrop, "
              f"L_WL, B_WL from {where}) and coefficients at the design speed "
              f"{U_ref:g} m/s ({speed_source}): C_Fx = {C_Fx:.5f} (ITTC 1957), "
              f"C_Rx = {C_Rx:.5f} (Holtrop R_T - R_F), C_Fy = {C_Fy:.5f} (ITTC 1957 on B_WL at "
              f"an assumed sway speed 0.1 U), C_Ry = c_lat = {c_lat:.3f}")
    P = Parameter
    masses = [
        P("m_x", am["m_x"], "-", 0.0, None, am_src + "; lambda11",
          "added mass m'_x = m_x / ((rho/2) L^2 d)"),
        P("m_y", am["m_y"], "-", 0.0, None, am_src + "; lambda22",
          "added mass m'_y = m_y / ((rho/2) L^2 d)"),
        P("J_z", am["J_z"], "-", 0.0, None,
          am_src + "; lambda66 = lambda22 L_WL^2 / 12 (the seed's factor is unreadable; "
          "shipident.models.inland.added_inertia_yaw)",
          "added moment of inertia J'_z = J_z / ((rho/2) L^4 d)"),
        P("x_G", 0.01 * hull.L if x_G is None else x_G, "m", -0.5 * L, 0.5 * L,
          "assumed: at the assumed centre of buoyancy, 1 % of L_WL forward of midship "
          "(even keel; not in the seed)" if x_G is None else f"{where} particular xG_m",
          "longitudinal centre of gravity, forward of midship"),
        P("k_zG", 0.27, "-", 0.01, 0.5,
          "assumed: between the usual 0.25 L and the 0.289 L of a uniformly loaded box "
          "(cargo spread along the hold of a fully loaded inland vessel); not in the seed",
          "yaw radius of gyration about G as a fraction of L: I_zG = m (k_zG L)^2"),
        P("tau_R", 0.02 * L / U_ref, "s", 1e-6, None,
          "assumed: 0.02 L/U, a small steering-gear lag (as shipident.models.ships for KVLCC2)",
          "time constant of the steering gear for small errors"),
    ]

    # -- propulsion
    w, t, wt_src = _interaction(pt, where)
    shaft = shaft_parameters(D_P=pt["Dp_m"], y_P=[0.0], w_P0=w, t_P=t, source=wt_src)
    shaft = [s if s.name not in ("D_P", "y_P_1") else
             Parameter(s.name, s.value, s.unit, s.lo, s.hi,
                       f"{where} particular Dp_m" if s.name == "D_P" else
                       f"{SEED} Sec. 3 (one propeller in a tunnel on the centre line)",
                       s.description) for s in shaft]
    engine = [
        P("P_max", pt["power_kW"] * 1e3, "W", 1.0, None, _cite("power_kW", pt, where),
          "rated brake power of the main engine"),
        P("eta_S", 0.98, "-", 0.5, 1.0,
          "assumed: shaft-line efficiency of a directly driven shaft (bearings and seals, no "
          "gearbox; 0.98-0.99 usual)", "delivered power / brake power"),
    ]

    # -- rudder system of the case
    kind = RUDDER_KIND[pt["rudder_type"]]
    n_bl, A_R = int(pt["n_rudders"]), pt["AR_m2"]
    A_blade = A_R / n_bl
    aspect = 2.0 * rudder_height**2 / A_blade
    k_area = slipstream_area_fraction(pt["Dp_m"], A_R, n_bl, rudder_height,
                                      blades_in_jet=BLADES_IN_JET, ducted=True)
    area = f"{where}{of_case} particular AR_m2"
    height = ("assumed" if pt.sources.get("HR_m", "").startswith("assumed")
              else f"({where} particular HR_m)")
    common = dict(
        A_R=A_R, aspect_ratio=aspect, x_R=-0.5, n_blades=n_bl, propeller=True,
        area_source=f"{area} ({pt.sources['AR_m2']})" if "AR_m2" in pt.sources else area,
        aspect_source=(f"assumed: 2 h^2 / A_blade, blade height h = {rudder_height} m "
                       f"{height}, "
                       f"A_blade = {A_blade:.3g} m2 = A_R / {n_bl} blades; doubled because the "
                       "hull closes the blades' upper ends"),
        x_R_source="assumed: rudders at the aft perpendicular")
    trial = {q.name: q.value for q in rudder_parameters(kind, k_slip=1.0, **common)}
    k_mom = momentum_bound_k_slip(trial, pt["Dp_m"], math.radians(pt["delta_max_deg"]))
    k_slip = min(k_area, k_mom)
    rud = rudder_parameters(
        kind, k_slip=k_slip, **common,
        k_slip_source=(
            f"min of two bounds: the jet's momentum (shipident.models.herso.momentum_bound_k_slip: "
            f"{k_mom:.4f}, the jet part of the lateral force at {pt['delta_max_deg']:g} deg "
            f"equal to the thrust turned through that angle) and the area in the jet "
            f"(shipident.models.inland.slipstream_area_fraction, {BLADES_IN_JET:g} blade of height "
            f"{rudder_height} m in a jet of the nozzle's diameter: {k_area:.4f}); seed 002 eq. 1 "
            f"reads 1 (far-field slipstream on the whole area), which gives a rudder force of "
            f"several times the thrust"))

    # -- bow thruster (not used in the trials)
    bt = bow_thruster_parameters(
        T_max=24e3, x_BT=0.45 * L,
        source="assumed: not in the seed; a 200 kW tunnel thruster at 0.12 kN/kW bollard "
               "(typical 0.11-0.14) at 0.45 L forward of midship")
    return ParameterSet(params + masses + shaft + engine + rud + bt)


def assemble_inland(data: ShipData, case, title, hull, char, params, U_ref, n_max,
                    rudder_rate, citations=CITATIONS) -> Ship:
    """The one path from an inland ship's parts to a right-hand side: cross-flow hull,
    power-limited shaft with the characteristic `char`, coefficient rudder(s) and a bow
    thruster, for `herso1` and the generic `ship: inland` (shipident.models.generic_inland).
    Particulars read: Lpp_m, T_m, rho_kg_m3, displacement_t, Dp_m, delta_max_deg; U_ref (m/s)
    the service speed, n_max (1/s) the maximum revolutions, rudder_rate (rad/s) the default
    rudder rate."""
    pt = data
    L, d, rho = pt["Lpp_m"], pt["T_m"], pt["rho_kg_m3"]
    const = {"L": L, "d": d, "rho": rho, "mass": pt["displacement_t"] * 1000.0,
             "n_max": n_max, **smoothing_widths(L, pt["Dp_m"])}
    comps = [CrossFlowHull(hull), PowerLimitedShaft(char, n_max), CoefficientRudder(),
             BowThruster()]
    return Ship.build(
        name=data.name, case=case, title=title, particulars=dict(data.particulars),
        params=params, components=comps,
        const=const, U_service=U_ref, delta_max=math.radians(pt["delta_max_deg"]),
        rudder_rate_default=rudder_rate, has_astern=True, citations=citations,
        operation=HersoOperation(n_max))


def top_speed(ship, p=None):
    """Steady straight-run speed (m/s) at full ahead (the operation's full_ahead orders)."""
    return ship.steady_speed(ship.operation.full_ahead(ship), p)
