"""Shaft-driven propellers and a bow thruster, as force components for
`shipident.models.ship.Ship`.

Components: `ShaftPropellers` (one or more shafts with any characteristic of
`shipident.models.openwater`, `shipident.models.fourquadrant` or `shipident.models.cpp`, wake
fraction and thrust deduction ahead and astern, per-shaft revolutions and pitch) and
`BowThruster`.

Conventions: ship axes X forward, Y to starboard, N positive turning the bow to starboard
(r positive to starboard). A thrust X_k at the transverse position y_k (m, port negative) gives
N_k = -y_k X_k: the port shaft (y < 0) pushing ahead turns the bow to starboard. Torques are the
hydrodynamic torque the shaft must overcome, positive in the first quadrant (a plant solves
2 pi I dn/dt = Q_engine - Q).

Smoothness (DESIGN.md, casadi issue 2669: no if_else, no branching on symbols): wake fraction
and thrust deduction switch between their ahead and astern values with a tanh of width U_eps
(inflow) and of a thrust of (rho/2) U_eps^2 pi D^2/4 (thrust deduction); both products
u (1 - w) and (1 - t) T are continuous through zero anyway.
"""

import casadi as ca

from .cpp import BladeAngleCPP, BladeElementCPP, PitchSettings
from .fourquadrant import Corrected4Q, FourQuadrantSeries, Rotated, thrust_torque
from .mmg import smooth_abs, smooth_switch
from .parameters import Parameter
from .propmath import PI
from .ship import Component


# ------------------------------------------------------------------------------------------
# components
# ------------------------------------------------------------------------------------------
def shaft_parameters(*, D_P, y_P, w_P0, t_P, source, w_P_astern=0.0, t_P_astern=0.0,
                     cpp=False, pitch_servo=False, pitch_rate=0.04, tau_pitch=1.0,
                     mmg_wake=None, dphi_gain=True, oblique=None):
    """The Parameters a `ShaftPropellers` component reads, with sources.

    D_P (m), y_P (list, m, transverse shaft positions, port negative), w_P0 and t_P (ahead
    values) come from the ship and must carry `source`. Astern values are ASSUMED (no data:
    seed 001's conclusions say 'there is no knowledge about the thrust deduction during the
    crash stop manoeuvre'): w_P_astern 0 (going astern the propeller is upstream of the hull
    and meets nearly undisturbed water), t_P_astern 0 (reversed thrust, no suction on the
    afterbody assumed). `mmg_wake`: dict with C_1, C_2_plus, C_2_minus, x_P (MMG wake change in
    manoeuvring) and their source, or None. `dphi_gain` (with cpp): add cpp_dphi_gain, which
    only a `BladeAngleCPP` reads. `oblique`: dict with x_P_oblique (x'_P, the propellers'
    longitudinal position per L), gamma_P_windward, gamma_P_leeward (fractions of the
    geometric cross flow that reach the shaft on the side the stern moves towards and on the
    other, in the hull's lee) and their source, or None (ShaftPropellers oblique_inflow).
    """
    P = Parameter
    out = [P("D_P", float(D_P), "m", 1e-3, None, source, "propeller diameter")]
    for k, y in enumerate(y_P, start=1):
        out.append(P(f"y_P_{k}", float(y), "m", None, None, source,
                     f"transverse position of shaft {k} (port negative)"))
    out += [
        P("w_P0", float(w_P0), "-", 0.0, 0.99, source,
          "effective wake fraction at the propeller, ship going ahead"),
        P("w_P_astern", float(w_P_astern), "-", -0.5, 0.99,
          "assumed: no data; going astern the propeller is upstream of the hull",
          "effective wake fraction, ship going astern (u < 0)"),
        P("t_P", float(t_P), "-", -0.5, 0.99, source, "thrust deduction, thrust ahead"),
        P("t_P_astern", float(t_P_astern), "-", -0.5, 0.99,
          "assumed: no data (seed 001 conclusions: no knowledge of the thrust deduction in a "
          "crash stop)", "thrust deduction, thrust astern (T < 0)"),
        P("kT_factor", 1.0, "-", 0.0, None,
          "assumed: 1 (the open-water characteristic as given); a fit may adjust it",
          "factor on the open-water thrust (propeller not exactly the series one, behind-hull "
          "effects)"),
        P("kQ_factor", 1.0, "-", 0.0, None,
          "assumed: 1 (the open-water characteristic as given); a fit may adjust it",
          "factor on the open-water torque (relative rotative efficiency and alike)"),
    ]
    if cpp and dphi_gain:
        out.append(P("cpp_dphi_gain", 1.0, "-", 0.0, 2.0,
                     "assumed: 1, pure blade geometry (shipident.models.cpp.BladeAngleCPP)",
                     "effective fraction of the blade-angle change of a CPP"))
    if pitch_servo:
        out += [P("pitch_rate", float(pitch_rate), "1/s", 1e-4, None,
                  "assumed: 4 %/s of design pitch; seed 001 Table 5 measured zero pitch 25 s "
                  "after a crash-stop order from full ahead (at most 100 % in 25 s)",
                  "maximum blade turning rate, design-pitch ratio per second"),
                P("tau_pitch", float(tau_pitch), "s", 1e-3, None,
                  "assumed: 1 s, a small lag of the pitch servo for small errors",
                  "time constant of the pitch servo for small errors")]
    if mmg_wake:
        src = mmg_wake["source"]
        out += [P("C_1", float(mmg_wake["C_1"]), "-", 0.0, None, src,
                  "wake change in manoeuvring (MMG): (1 - w)/(1 - w_P0) = 1 + (1 - exp(-C_1 "
                  "|beta_P|))(C_2 - 1)"),
                P("C_2_plus", float(mmg_wake["C_2_plus"]), "-", 0.0, None, src,
                  "C_2 for beta_P > 0"),
                P("C_2_minus", float(mmg_wake["C_2_minus"]), "-", 0.0, None, src,
                  "C_2 for beta_P < 0"),
                P("x_P", float(mmg_wake["x_P"]), "-", -1.0, 1.0, src,
                  "x'_P in beta_P = beta - x'_P r'")]
    if oblique:
        src = oblique["source"]
        out += [P("x_P_oblique", float(oblique["x_P_oblique"]), "-", -1.0, 1.0, src,
                  "x'_P: longitudinal position of the propellers per L (cross flow v + x_P r)"),
                P("gamma_P_windward", float(oblique["gamma_P_windward"]), "-", 0.0, 1.5, src,
                  "fraction of the geometric cross flow reaching the shaft on the side the "
                  "stern moves towards"),
                P("gamma_P_leeward", float(oblique["gamma_P_leeward"]), "-", 0.0, 1.5, src,
                  "fraction of the geometric cross flow reaching the shaft in the hull's lee")]
    return out


class ShaftPropellers(Component):
    """One or more shaft-driven propellers with a four-quadrant open-water characteristic.

    Per shaft k = 1..N at y_k (Parameter y_P_k, m, port negative):

        u_k   = u_r - r y_k                      (local longitudinal water speed; r to starboard)
        V_A,k = u_k (1 - w),  w = w_P0 ahead (u_k > 0), w_P_astern astern (tanh switch)
        T_k, Q_k from the characteristic at (V_A,k, n_k, pitch_k) times kT_factor, kQ_factor
        X_k = (1 - t) T_k, t = t_P for T_k > 0, t_P_astern for T_k < 0 (tanh switch)
        N_k = -y_k X_k

    With `mmg_wake=True`, (1 - w_P0) is multiplied by the MMG wake change in manoeuvring
    (Yasukawa & Yoshimura 2015, as shipident.models.mmg.MmgPropeller; needs C_1, C_2_plus,
    C_2_minus, x_P).

    With `oblique_inflow=True` each shaft also sees its own cross flow (for twin screws, whose
    shafts sit in different flows in a turn): the geometric lateral velocity at the propellers
    v_P = v_r + x_P_oblique L r, of which the fraction gamma_k reaches shaft k,
        gamma_k = gamma_P_leeward + (gamma_P_windward - gamma_P_leeward) s_k,
        s_k = (1 + tanh(y_k v_P / (|y_k| U_eps))) / 2,
    s_k = 1 on the side the stern moves towards (exposed to the cross flow; in a turn the
    outer shaft), 0 on the other (in the lee of the hull and skeg: the flow straightening
    that the MMG method writes as gamma_R for the rudder, Yasukawa & Yoshimura 2015; for
    twin rudders the two sides differ, Khanfir et al. 2011, J. Mar. Sci. Technol. 16:472-490),
    and the characteristic is taken at the rms tangential blade speed with v_c^2 = (gamma_k
    v_P)^2 (coefficients_at): the shaft in the stronger cross flow is the more loaded one.
    Needs x_P_oblique, gamma_P_windward, gamma_P_leeward (shaft_parameters(oblique=...)).

    Revolutions: `ctx.vars["n_k"]` if a plant published them (single shaft: also
    `ctx.vars["n"]`), else the control n_cmd plus, for N > 1, a per-shaft control dn_cmd_k
    (1/s, default 0: every shaft at n_cmd, so Ship.self_propulsion_rps, which varies n_cmd
    alone, still works; --rps 5/3 means n_cmd = 5, dn_cmd_2 = -2).
    Pitch (cpp=True): `ctx.vars["pitch_k"]` if published, else the state pitch_k of a rate-
    limited servo (pitch_servo=True), else 1 + the control dpitch_cmd_k. Pitch is a ratio to
    design pitch; the controls are deviations from design (default 0 = design pitch) because
    Ship.controls sets every extra control to 0, which as an absolute pitch would mean zero
    pitch. The servo: pitch' = pitch_rate tanh((1 + dpitch_cmd_k - pitch)/(pitch_rate
    tau_pitch)), as the rudder servo.

    `characteristic`: a four-quadrant object with coefficients(c, s) (FourQuadrantSeries,
    Corrected4Q, design_characteristic(...)) or, with cpp=True, a pitch-dependent one
    (BladeAngleCPP, PitchSettings, BladeElementCPP). A ship using this component is valid
    astern: build it with has_astern=True.

    Publishes per shaft thrust_k (N), torque_k (N m, absorbed), u_P_k (m/s, V_A), n_k,
    X_P_k, v_c_k (m/s, the cross flow reaching the shaft, with oblique_inflow), and pitch_k,
    pitch_pct (one shaft) or pitch_pct_k for a CPP; for the MMG rudder and metrics: thrust
    (mean thrust per propeller disc, which the slipstream formula needs), thrust_total, u_P,
    n (means), K_T = thrust / (rho D^4 (n^2 + n_eps^2)), X_P, N_P.
    """

    def __init__(self, characteristic, n_shafts=1, cpp=False, pitch_servo=False,
                 mmg_wake=False, oblique_inflow=False, name="propeller"):
        if int(n_shafts) != n_shafts or n_shafts < 1:
            raise ValueError("n_shafts must be a positive whole number")
        if pitch_servo and not cpp:
            raise ValueError("pitch_servo needs cpp=True")
        pitch_dependent = isinstance(characteristic, (BladeAngleCPP, PitchSettings,
                                                      BladeElementCPP))
        if cpp and isinstance(characteristic, (FourQuadrantSeries, Rotated, Corrected4Q)):
            raise ValueError("cpp=True needs a pitch-dependent characteristic "
                             "(BladeAngleCPP or PitchSettings)")
        if pitch_dependent and not cpp:
            raise ValueError(f"{type(characteristic).__name__} needs cpp=True")
        self.char = characteristic
        self.N = int(n_shafts)
        self.cpp, self.pitch_servo, self.mmg_wake = bool(cpp), bool(pitch_servo), bool(mmg_wake)
        self.oblique_inflow = bool(oblique_inflow)
        self.name = name
        ks = range(1, self.N + 1)
        req = ["D_P", "w_P0", "w_P_astern", "t_P", "t_P_astern", "kT_factor", "kQ_factor"]
        req += [f"y_P_{k}" for k in ks]
        if self.cpp and isinstance(characteristic, BladeAngleCPP):
            req.append("cpp_dphi_gain")
        if self.pitch_servo:
            req += ["pitch_rate", "tau_pitch"]
        if self.mmg_wake:
            req += ["C_1", "C_2_plus", "C_2_minus", "x_P"]
        if self.oblique_inflow:
            req += ["x_P_oblique", "gamma_P_windward", "gamma_P_leeward"]
        self.requires = tuple(req)
        ctrl = [f"dn_cmd_{k}" for k in ks] if self.N > 1 else []
        if self.cpp:
            ctrl += [f"dpitch_cmd_{k}" for k in ks]
        self.controls = tuple(ctrl)
        self.states = tuple(f"pitch_{k}" for k in ks) if self.pitch_servo else ()

    def _revolutions(self, ctx, k):
        v = ctx.vars
        if f"n_{k}" in v:
            return v[f"n_{k}"]
        if self.N == 1:
            return v.get("n", ctx.u["n_cmd"])
        return ctx.u["n_cmd"] + ctx.u[f"dn_cmd_{k}"]

    def _pitch(self, ctx, k):
        if f"pitch_{k}" in ctx.vars:
            return ctx.vars[f"pitch_{k}"]
        if self.pitch_servo:
            return ctx.x[f"pitch_{k}"]
        return 1.0 + ctx.u[f"dpitch_cmd_{k}"]

    def forces(self, ctx):
        p, c, v = ctx.p, ctx.const, ctx.vars
        rho, D, U_eps = c["rho"], p["D_P"], c["U_eps"]
        one_minus_w0 = 1 - p["w_P0"]
        if self.mmg_wake:
            beta_P = v["beta"] - p["x_P"] * v["r_nd"]
            C_2 = smooth_switch(beta_P, c["beta_eps"], p["C_2_minus"], p["C_2_plus"])
            one_minus_w0 = one_minus_w0 * (
                1 + (1 - ca.exp(-p["C_1"] * smooth_abs(beta_P, c["beta_eps"]))) * (C_2 - 1))
        T_eps = 0.5 * rho * U_eps**2 * PI * D**2 / 4
        gain = p["cpp_dphi_gain"] if "cpp_dphi_gain" in self.requires else 1.0
        v_P = v["v_r"] + p["x_P_oblique"] * c["L"] * ctx.x["r"] if self.oblique_inflow else None
        X = N = 0
        T_sum = uP_sum = n_sum = 0
        out = {}
        for k in range(1, self.N + 1):
            y_k = p[f"y_P_{k}"]
            n_k = self._revolutions(ctx, k)
            u_k = v["u_r"] - ctx.x["r"] * y_k
            V_A = u_k * smooth_switch(u_k, U_eps, 1 - p["w_P_astern"], one_minus_w0)
            pitch = self._pitch(ctx, k) if self.cpp else None
            v_c2 = None
            if self.oblique_inflow:
                s_k = 0.5 * (1 + ca.tanh(y_k * v_P / (ca.sqrt(y_k**2 + 1e-12) * U_eps)))
                gamma = p["gamma_P_leeward"] + (p["gamma_P_windward"] - p["gamma_P_leeward"]) * s_k
                v_c2 = (gamma * v_P) ** 2
                out[f"v_c_{k}"] = gamma * v_P
            T, Q = thrust_torque(self.char, V_A, n_k, D, rho, U_eps, pitch, gain, v_c2)
            T, Q = T * p["kT_factor"], Q * p["kQ_factor"]
            t = smooth_switch(T, T_eps, p["t_P_astern"], p["t_P"])
            X_k = (1 - t) * T
            X, N = X + X_k, N - y_k * X_k
            T_sum, uP_sum, n_sum = T_sum + T, uP_sum + V_A, n_sum + n_k
            out.update({f"thrust_{k}": T, f"torque_{k}": Q, f"u_P_{k}": V_A, f"n_{k}": n_k,
                        f"X_P_{k}": X_k})
            if self.cpp:
                out[f"pitch_{k}"] = pitch
                out["pitch_pct" if self.N == 1 else f"pitch_pct_{k}"] = 100 * pitch
        T_mean, n_mean = T_sum / self.N, n_sum / self.N
        K_T = T_mean / (rho * D**4 * (n_mean**2 + c["n_eps"] ** 2))
        ctx.publish(**out, thrust=T_mean, thrust_total=T_sum, u_P=uP_sum / self.N, n=n_mean,
                    K_T=K_T, X_P=X, N_P=N)
        return X, 0, N

    def derivatives(self, ctx):
        if not self.pitch_servo:
            return []
        rate, tau = ctx.p["pitch_rate"], ctx.p["tau_pitch"]
        return [rate * ca.tanh((1 + ctx.u[f"dpitch_cmd_{k}"] - ctx.x[f"pitch_{k}"])
                               / (rate * tau)) for k in range(1, self.N + 1)]

    def initial_values(self, ship, u0):
        return [1.0] * len(self.states)


def bow_thruster_parameters(*, T_max, x_BT, source, f_inf=0.3, u_ref=1.5):
    """Parameters of a `BowThruster`: T_max (N) and x_BT (m, forward of midship) from the ship
    (with `source`); the loss of effectiveness with forward speed is ASSUMED: f_inf = 0.3 of
    the bollard side force remains at speed, most of the loss within u_ref = 1.5 m/s (about
    3 kn), the usual qualitative behaviour of tunnel thrusters (no data in the seeds)."""
    P = Parameter
    return [
        P("BT_T_max", float(T_max), "N", 0.0, None, source, "bow thruster side force at rest"),
        P("x_BT", float(x_BT), "m", None, None, source,
          "longitudinal position of the bow thruster, forward of midship"),
        P("BT_f_inf", float(f_inf), "-", 0.0, 1.0,
          "assumed: tunnel thrusters keep a fraction of their side force at speed",
          "bow thruster effectiveness at high forward speed"),
        P("BT_u_ref", float(u_ref), "m/s", 1e-3, None,
          "assumed: effectiveness falls within a few knots",
          "speed scale of the bow thruster's loss of effectiveness"),
    ]


class BowThruster(Component):
    """Tunnel bow thruster: Y = T_max b f(u), N = x_BT Y, X = 0, with b the control
    `bow_thruster` in [-1, 1] (positive pushes the bow to starboard; the caller clamps it, as
    the simulator clamps delta_cmd) and the effectiveness

        f(u) = f_inf + (1 - f_inf) exp(-(u_r / u_ref)^2)

    (1 at rest, falling to f_inf with speed either way; smooth, even in u_r). Seed 002 lists a
    bow thruster force Y_BT (Fig. 1) and HERSO 1 has one; its size and effectiveness are not in
    the seeds: every value is a Parameter (bow_thruster_parameters). Publishes Y_BT, N_BT,
    BT_effectiveness.
    """

    name = "bow_thruster"
    requires = ("BT_T_max", "x_BT", "BT_f_inf", "BT_u_ref")
    controls = ("bow_thruster",)

    def forces(self, ctx):
        p, v = ctx.p, ctx.vars
        f = p["BT_f_inf"] + (1 - p["BT_f_inf"]) * ca.exp(-(v["u_r"] / p["BT_u_ref"]) ** 2)
        Y = p["BT_T_max"] * ctx.u["bow_thruster"] * f
        N = p["x_BT"] * Y
        ctx.publish(Y_BT=Y, N_BT=N, BT_effectiveness=f)
        return 0, Y, N
