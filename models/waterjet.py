"""Steerable waterjets with reversing buckets, as a force Component for
`shipident.models.ship.Ship`.

Seed 000 (Mou, Zou & Zhang, the waterjet catamaran) replaced each
waterjet of its catamaran by an equivalent rotatable propeller; its equations were lost with
the first half of the paper. Here each jet is modelled instead by the momentum balance of the
flow through it, which is how the waterjet literature defines its thrust (Allison 1993,
"Marine waterjet propulsion", SNAME Trans. 101:275-335, seed 000 ref. [6]; the ITTC
recommended procedures for waterjet propulsion tests use the same gross-thrust definition):

    gross thrust   T_G = rho Q (V_j - V_in),   V_j = Q / A_n,   V_in = (1 - w) u,

the jet momentum flux rho Q V_j minus the momentum flux of the water taken in (the inlet
momentum drag), with Q the volume flow, A_n the nozzle area and w the momentum (capture-area)
wake fraction; the force on the hull is (1 - t) T_G with the thrust deduction t. Why this form
rather than the seed's equivalent propeller T = rho n^2 D^4 K_T(J): it has the right speed
dependence by construction (the inlet drag grows with u, the jet momentum does not), it gives
side force, inlet side drag and the reversing bucket from the same two momentum fluxes, and
its one fitted number (the flow per rpm) has a physical size that can be checked against the
installed power. Pump similarity at a fixed operating point of the pump gives Q proportional
to the impeller speed, hence to the engine rpm through a fixed gear: Q = jet_flow_coef * rpm
(the rise of Q with ship speed from inlet ram pressure is neglected, an assumption a fit can
partly absorb into w).

Per jet k (port first, as the contract's slash lists), in ship axes at midship:

    X_k = (1 - t) (J_k cos(d_k) (1 - (1 + eta_rev) b_k) - D_k)
    Y_k = -J_k sin(d_k) (1 - (1 - c_side) b_k) - c_in rho Q_k (v + x_k r)
    N_k = x_k Y_k - y_k X_k

with J_k = rho Q_k^2 / A_n the jet momentum flux, D_k = rho Q_k (1 - w) u the inlet momentum
drag (both water-relative), d_k the nozzle deflection and b_k the reversing-bucket position
(0 up, 1 fully down). Signs (as in `shipident.models.ship`: positive deflection turns the ship to
starboard): a positive deflection sends the jet aft and to starboard, so its reaction pushes the
stern to PORT, Y_k < 0, and with the jet aft of midship (x_k < 0) N_k = x_k Y_k > 0, a turn to
starboard. Differential thrust alone turns the ship too: N = -sum y_k X_k, so a port jet
(y < 0) running faster than the starboard one turns the ship to starboard, towards the slower
jet (seed 000 Table 3, 1940/600 RPM). The inlet term is the lateral momentum of the water
taken in at the jet's station (momentum theory, c_in = 1), a sway and yaw damping. With the
bucket down the jet's axial momentum is turned forward at the astern effectiveness eta_rev;
at b = 1/(1 + eta_rev) the axial jet force vanishes (the 'neutral' bucket position waterjet
craft use to hover).

Dynamics (extra states, all smooth, no if_else):
* engine rpm: first-order lag, jet_rpm' = (target - jet_rpm) / tau_engine, towards the
  command rpm_k floored smoothly at the idle rpm (a running diesel does not go below idle);
* nozzle deflection: the rate-limited servo of shipident.models.ship.rudder_servo,
  d' = rate tanh((cmd - d) / (rate tau_jet)), rate = jet_slew_rate; with helm=True the
  command is delta_cmd (the helm order of the manoeuvre protocols) + deflection_cmd_k;
* bucket: the same servo with rate 1 / jet_bucket_time (a full stroke in that time).
"""

import math

import casadi as ca
import numpy as np
from scipy.optimize import brentq

from shipident.errors import UserError

from .empirical import NU_SEA, ittc_resistance, wetted_surface_mumford
from .mmg import soft_floor
from .parameters import Parameter
from .ship import CORE_STATES, Component

KNOT = 1852.0 / 3600.0
#: rpm: width of the smooth idle floor of the engine command, soft_floor(cmd - idle, 10 rpm):
#: the target is 5 rpm above idle when idle is ordered and within 0.02 rpm of the command
#: for commands 400 rpm or more above idle.
RPM_FLOOR_WIDTH = 10.0

SHARED_PARAMS = ("jet_flow_coef", "jet_A_n", "jet_w", "jet_t", "jet_eta_rev", "jet_c_side",
                 "jet_c_in", "jet_slew_rate", "jet_tau", "jet_bucket_time", "tau_engine",
                 "rpm_idle")

ALLISON = ("Allison 1993, Marine waterjet propulsion, SNAME Trans. 101:275-335 "
           "(seed 000 ref. [6])")


def flow_for_thrust(T_G, u, A_n, w, rho):
    """Volume flow Q (m3/s) of one jet giving gross thrust T_G (N) at ship speed u (m/s):
    the positive root of rho Q^2 / A_n - rho Q (1 - w) u = T_G."""
    a, b = rho / A_n, -rho * (1.0 - w) * u
    return (-b + math.sqrt(b * b + 4.0 * a * T_G)) / (2.0 * a)


class Waterjets(Component):
    """`n_jets` steerable waterjets with reversing buckets (see the module docstring).

    Controls per jet k = 1..n (port first): rpm_k (engine rpm), deflection_cmd_k (rad,
    positive turns the ship to starboard), bucket_cmd_k (0 ahead, 1 bucket fully down).
    With helm=True every jet's deflection command is delta_cmd + deflection_cmd_k, so the
    manoeuvre protocols (which order delta_cmd) steer the jets; the core rudder state delta
    then only records the helm and no rudder force uses it.
    States per jet: jet_rpm_k (rpm), deflection_k (rad), bucket_k (-).
    Parameters: SHARED_PARAMS and jet_x_k, jet_y_k (m, nozzle position: forward of midship,
    to starboard).
    Publishes per jet thrust_k (gross thrust T_G, N), jet_X_k, jet_side_k (Y_k), jet_N_k,
    jet_flow_k (m3/s), jet_velocity_k (m/s), jet_power_k (W: rate of kinetic energy given to
    the water, rho Q (V_j^2 - V_in^2)/2; the shaft power is this over the pump and duct
    efficiency), and jet_X, jet_Y, jet_N (sums). Reads u_r, v_r from shipident.models.ship.flow.
    """

    name = "waterjets"

    def __init__(self, n_jets=2, helm=True):
        if n_jets < 1:
            raise ValueError("Waterjets needs at least one jet")
        self.n_jets, self.helm = int(n_jets), bool(helm)
        ks = range(1, self.n_jets + 1)
        self.states = (tuple(f"jet_rpm_{k}" for k in ks) + tuple(f"deflection_{k}" for k in ks)
                       + tuple(f"bucket_{k}" for k in ks))
        self.controls = (tuple(f"rpm_{k}" for k in ks)
                         + tuple(f"deflection_cmd_{k}" for k in ks)
                         + tuple(f"bucket_cmd_{k}" for k in ks))
        self.requires = SHARED_PARAMS + tuple(f"jet_{a}_{k}" for k in ks for a in ("x", "y"))

    def forces(self, ctx):
        p, x, v, rho = ctx.p, ctx.x, ctx.vars, ctx.const["rho"]
        u_in = (1 - p["jet_w"]) * v["u_r"]
        Xs, Ys, Ns = 0, 0, 0
        for k in range(1, self.n_jets + 1):
            Q = p["jet_flow_coef"] * x[f"jet_rpm_{k}"]
            V_j = Q / p["jet_A_n"]
            J = rho * Q * V_j
            D = rho * Q * u_in
            dk, bk = x[f"deflection_{k}"], x[f"bucket_{k}"]
            xk, yk = p[f"jet_x_{k}"], p[f"jet_y_{k}"]
            X_k = (1 - p["jet_t"]) * (J * ca.cos(dk) * (1 - (1 + p["jet_eta_rev"]) * bk) - D)
            Y_k = (-J * ca.sin(dk) * (1 - (1 - p["jet_c_side"]) * bk)
                   - p["jet_c_in"] * rho * Q * (v["v_r"] + xk * x["r"]))
            N_k = xk * Y_k - yk * X_k
            ctx.publish(**{f"thrust_{k}": J - D, f"jet_X_{k}": X_k, f"jet_side_{k}": Y_k,
                           f"jet_N_{k}": N_k, f"jet_flow_{k}": Q, f"jet_velocity_{k}": V_j,
                           f"jet_power_{k}": 0.5 * rho * Q * (V_j**2 - u_in**2)})
            Xs, Ys, Ns = Xs + X_k, Ys + Y_k, Ns + N_k
        ctx.publish(jet_X=Xs, jet_Y=Ys, jet_N=Ns)
        return Xs, Ys, Ns

    def derivatives(self, ctx):
        p, x, u = ctx.p, ctx.x, ctx.u
        ks = range(1, self.n_jets + 1)
        idle = p["rpm_idle"]
        d_rpm = [(idle + soft_floor(u[f"rpm_{k}"] - idle, RPM_FLOOR_WIDTH) - x[f"jet_rpm_{k}"])
                 / p["tau_engine"] for k in ks]
        rate, tau = p["jet_slew_rate"], p["jet_tau"]
        helm = u["delta_cmd"] if self.helm else 0
        d_defl = [rate * ca.tanh((helm + u[f"deflection_cmd_{k}"] - x[f"deflection_{k}"])
                                 / (rate * tau)) for k in ks]
        b_rate = 1 / p["jet_bucket_time"]
        d_bucket = [b_rate * ca.tanh((u[f"bucket_cmd_{k}"] - x[f"bucket_{k}"]) / (b_rate * tau))
                    for k in ks]
        return d_rpm + d_defl + d_bucket

    # -- steady straight run ------------------------------------------------------------
    def _state(self, rpm):
        n = self.n_jets
        return [rpm] * n + [0.0] * (2 * n)

    def straight_run(self, ship, u0, rpm, p=None):
        """State and control vectors of a straight run at u0 (m/s) with every jet at `rpm`,
        nozzles amidships, buckets up (other components at their own initial values)."""
        x = np.zeros(ship.nx)
        x[0] = float(u0)
        i = len(CORE_STATES)
        for comp in ship.components:
            vals = self._state(rpm) if comp is self else comp.initial_values(ship, u0)
            x[i:i + len(comp.states)] = vals
            i += len(comp.states)
        ctl = ship.controls(**{f"rpm_{k}": rpm for k in range(1, self.n_jets + 1)})
        return x, ctl

    def self_propulsion_rpm(self, ship, u0, p=None):
        """Engine rpm (all jets alike) at which a straight run at u0 (m/s) is steady.

        Idle rpm when u0 <= 0 or when the ship would still accelerate at idle (no lower
        steady point exists). UserError if no rpm up to 1e5 reaches u0.
        """
        pv = ship._p(p)
        idle = float(pv[ship.params.index("rpm_idle")])
        if not u0 > 0:
            return idle

        def surge(rpm):
            x, ctl = self.straight_run(ship, u0, rpm)
            return ship.xdot(x, ctl, pv)[0]

        if surge(idle) >= 0:
            return idle
        hi = 2.0 * max(idle, 1.0)
        while surge(hi) <= 0:
            hi *= 2.0
            if hi > 1e5:
                raise UserError(f"ship {ship.name!r}: no engine rpm reaches u0 = {u0:g} m/s")
        return float(brentq(surge, idle, hi, xtol=1e-9, rtol=1e-12))

    def initial_values(self, ship, u0):
        return self._state(self.self_propulsion_rpm(ship, u0))


# -- priors -------------------------------------------------------------------------------

def waterjet_parameters(*, positions, nozzle_diameter, flow_coef, flow_source, position_source,
                        nozzle_source, rpm_idle=600.0, idle_source=None, w=0.10, t=0.0,
                        eta_rev=0.55, c_side=1.0, c_in=1.0, slew_rate_deg_s=15.0, tau=0.1,
                        bucket_time=2.5, tau_engine=2.5):
    """Parameters of a `Waterjets` component; positions = [(x_k, y_k), ...] in m, port first.

    Defaults are assumptions, each stated in its source string; pass values a ship knows.
    """
    P = Parameter
    out = [
        P("jet_flow_coef", flow_coef, "m3/s/rpm", 0.0, None, flow_source,
          "volume flow per engine rpm, Q = jet_flow_coef rpm (pump similarity)"),
        P("jet_A_n", math.pi / 4 * nozzle_diameter**2, "m2", 1e-4, None, nozzle_source,
          "nozzle area A_n, jet velocity V_j = Q / A_n"),
        P("jet_w", w, "-", 0.0, 0.6,
          "assumed: 0.10, a momentum wake fraction of the order reported for flush waterjet "
          "inlets of fast craft (thin boundary layer at Fn near 0.6); a fit adjusts it",
          "momentum (capture-area) wake fraction, V_in = (1 - w) u"),
        P("jet_t", t, "-", -0.3, 0.5,
          "assumed: 0, between the small positive and the negative thrust deductions reported "
          "for waterjet craft in the semi-planing range (e.g. Eslamdoost 2014, Chalmers PhD "
          "thesis 'The hydrodynamics of waterjet/hull interaction')",
          "thrust deduction factor, hull force (1 - t) T_G"),
        P("jet_eta_rev", eta_rev, "-", 0.0, 1.0,
          "assumed: 0.55, within the 0.45-0.6 of ahead thrust usually quoted for reversing "
          "buckets; no source for this jet",
          "astern effectiveness of the reversing bucket: axial jet force -eta_rev J when down"),
        P("jet_c_side", c_side, "-", -1.0, 1.0,
          "assumed: 1, steering effect kept with the bucket down (buckets of steerable "
          "nozzles are built to keep the helm sense astern); not checked for this jet",
          "fraction of the side force kept with the bucket fully down"),
        P("jet_c_in", c_in, "-", 0.0, 2.0,
          "momentum theory: the lateral momentum of the water taken in is removed (c_in = 1)",
          "factor on the inlet side drag rho Q (v + x r)"),
        P("jet_slew_rate", math.radians(slew_rate_deg_s), "rad/s", 1e-3, None,
          f"assumed: {slew_rate_deg_s:g} deg/s, hard over to hard over (60 deg) in about 4 s, "
          "usual for hydraulic waterjet steering",
          "slew rate of the nozzle deflection"),
        P("jet_tau", tau, "s", 1e-3, None,
          f"assumed: {tau:g} s, a small servo lag (the linear range of the rate-limited "
          "servo, as tau_R of the rudder); RK4 at the simulator's L/U/25 step (0.13 s for "
          "the seed 000 catamaran) is stable for h/tau < 2.78",
          "time constant of the deflection and bucket servos for small errors"),
        P("jet_bucket_time", bucket_time, "s", 0.05, None,
          f"assumed: {bucket_time:g} s for a full bucket stroke, typical hydraulic reversing "
          "buckets of jets of this size",
          "time of a full reversing-bucket stroke"),
        P("tau_engine", tau_engine, "s", 0.05, None,
          f"assumed: {tau_engine:g} s, first-order response of a high-speed diesel and the "
          "jet's impeller to an rpm order",
          "engine/pump rpm time constant"),
        P("rpm_idle", rpm_idle, "rpm", 0.0, None,
          idle_source or f"assumed: {rpm_idle:g} rpm",
          "idle engine rpm (the floor of the rpm command)"),
    ]
    for k, (xk, yk) in enumerate(positions, start=1):
        out += [P(f"jet_x_{k}", float(xk), "m", None, None, position_source,
                  f"longitudinal nozzle position of jet {k}, forward of midship"),
                P(f"jet_y_{k}", float(yk), "m", None, None, position_source,
                  f"lateral nozzle position of jet {k}, to starboard")]
    return out


#: Resistance assumptions for the seed 000 catamaran prior (catamaran_prior).
CAT_FORM_FACTOR = 0.2
CAT_C_R = 0.004


def catamaran_prior(particular, t=0.0, w=0.10, hulls=2):
    """The numbers behind the seed 000 catamaran's waterjet prior, from its trial file.

    `particular(name)` reads trialdata/catamaran.yaml (Lpp_m, T_m, displacement_t,
    rho_kg_m3, speed_kn, rpm_max_rpm, n_jets, jet_nozzle_diameter_m). The resistance at the
    assumed service speed is the ITTC-1957 friction line with a form factor plus a residuary
    term (shipident.models.empirical.ittc_resistance): two demihulls, each of half the displacement
    with the Denny-Mumford wetted surface 1.7 L d + V/d; 1 + k = 1.2 (assumed, slender
    demihulls including viscous interference) and C_R = 0.004 (assumed, order of magnitude for
    slender catamaran demihulls, L/V_h^(1/3) = 8.8, past the main hump at Fn = 0.6; no
    series chart was available here). The flow coefficient is then chosen so that all jets
    at rpm_max give that resistance at that speed: n_jets (1 - t) T_G = R.

    `hulls` 1: one hull of the whole displacement (the generic waterjet monohull), with the
    same assumed 1 + k and C_R.

    Returns a dict: U (m/s), Fn, S (m2, both hulls), C_F, R (N), R_0 (= R / ((rho/2) L d U^2),
    the MMG resistance coefficient for the hull at that speed), T_G (N per jet), Q (m3/s per
    jet), flow_coef (m3/s/rpm), V_j (m/s), jet_power (W per jet).
    """
    L, d = particular("Lpp_m"), particular("T_m")
    rho = particular("rho_kg_m3")
    vol = particular("displacement_t") * 1000.0 / rho
    n_jets = int(particular("n_jets"))
    U = particular("speed_kn") * KNOT
    rpm = particular("rpm_max_rpm")
    A_n = math.pi / 4 * particular("jet_nozzle_diameter_m") ** 2
    S = hulls * wetted_surface_mumford(L, d, vol / hulls)
    R = float(ittc_resistance(U, L, S, rho, NU_SEA, CAT_FORM_FACTOR, CAT_C_R))
    T_G = R / (n_jets * (1 - t))
    Q = flow_for_thrust(T_G, U, A_n, w, rho)
    V_j = Q / A_n
    V_in = (1 - w) * U
    return {"U": U, "Fn": U / math.sqrt(9.81 * L), "S": S,
            "C_F": 0.075 / (math.log10(U * L / NU_SEA) - 2) ** 2, "R": R,
            "R_0": R / (0.5 * rho * L * d * U**2), "T_G": T_G, "Q": Q, "flow_coef": Q / rpm,
            "V_j": V_j, "jet_power": 0.5 * rho * Q * (V_j**2 - V_in**2)}


def catamaran_waterjet_parameters(particular, trial_file="trialdata/catamaran.yaml"):
    """Waterjet parameters of the seed 000 catamaran (two jets, port first) from its trial
    file, with the flow coefficient of `catamaran_prior`."""
    pr = catamaran_prior(particular)
    L, sep = particular("Lpp_m"), particular("demihull_separation_m")
    x_j = -0.5 * L
    flow_src = (
        f"assumed prior: 2 jets at {particular('rpm_max_rpm'):g} rpm ({trial_file} "
        f"rpm_max_rpm, seed 000 Tables 2-4) balance the resistance estimate "
        f"R = {pr['R'] / 1e3:.1f} kN at the assumed {particular('speed_kn'):g} kn "
        f"(ITTC-1957 C_F = {pr['C_F']:.5f}, 1 + k = {1 + CAT_FORM_FACTOR:g}, "
        f"C_R = {CAT_C_R:g}, S = {pr['S']:.0f} m2; shipident.models.waterjet.catamaran_prior): "
        f"Q = {pr['Q']:.2f} m3/s, V_j = {pr['V_j']:.1f} m/s, jet power "
        f"{pr['jet_power'] / 1e3:.0f} kW per jet, within the assumed 1200 kW per engine "
        "with a pump efficiency of 0.85-0.9")
    return waterjet_parameters(
        positions=[(x_j, -0.5 * sep), (x_j, 0.5 * sep)],
        nozzle_diameter=particular("jet_nozzle_diameter_m"), flow_coef=pr["flow_coef"],
        flow_source=flow_src,
        position_source=(f"assumed: nozzles on the demihull centrelines ({trial_file} "
                         "demihull_separation_m / 2, port negative) at the transom, taken at "
                         "the aft perpendicular (-Lpp_m / 2)"),
        nozzle_source=f"{trial_file} particular jet_nozzle_diameter_m (assumed there)",
        rpm_idle=600.0,
        idle_source=("assumed: 600 rpm, the lowest engine speed in seed 000 (Table 3 / Fig. 10 "
                     "run the starboard engine at 600 RPM; Table 4 throttles back 'to idle')"))
