"""The MMG standard method (Yasukawa & Yoshimura 2015, J. Mar. Sci. Technol. 20:37-52,
doi:10.1007/s00773-014-0293-y) as force components for `shipident.models.ship.Ship`.

Equation numbers: only eq. (4) (the motion equations, in shipident.models.ship.rigid_body) is cited
by number; the paper's body was not available to check the numbering of the force expressions,
so they are cited by the symbols the paper uses (hull: X'_H, Y'_H, N'_H polynomials with R'_0;
propeller: X_P = (1 - t_P) T, K_T(J_P), the wake model with C_1, C_2, x'_P; rudder: F_N, U_R,
alpha_R, u_R with epsilon, kappa, eta, v_R with gamma_R and l'_R, and X_R, Y_R, N_R with t_R,
a_H, x'_H, x'_R).

The paper writes the forces non-dimensionally (divided by (rho/2) L d U^2 and with v' = v/U,
r' = rL/U, J_P = u_P/(nD)). Those forms are singular at U -> 0 and at n -> 0, and the rudder
inflow sqrt(1 + 8 K_T/(pi J^2)) is undefined for K_T < 0. Here every force is multiplied out
into a dimensional form that is algebraically identical where the paper's form is defined and
finite everywhere else:

* hull: (rho/2) L d U^2 Y'_v v' = (rho/2) L d Y'_v v U, the cubic terms divide by the
  regularised U (shipident.models.ship.flow), and the resistance (rho/2) L d R'_0 U^2 is made odd in
  u, so it still opposes the motion going astern;
* propeller: T = rho D^4 (k_0 n|n| + k_1 |n| u_P/D + k_2 u_P|u_P|/D^2), which is the paper's
  rho n^2 D^4 K_T(J_P) for n > 0, u_P > 0 and changes sign with (n, u_P) -> (-n, -u_P);
* rudder: u_P sqrt(1 + 8 K_T/(pi J^2)) = sqrt(u_P^2 + 8 T/(pi rho D^2)), with a smooth positive
  floor under the square root.

The MMG K_T polynomial is the first quadrant only (has_astern = False for these ships): going
astern the expressions above are finite and sign-consistent, not validated.

Smoothing (no if_else anywhere, casadi issue 2669): |x| -> x tanh(x/eps) and sign switches ->
tanh(x/eps) with eps = `beta_eps` for beta_P and beta_R; |n| -> sqrt(n^2 + n_eps^2),
|u_P| -> sqrt(u_P^2 + U_eps^2). `smoothing_widths` documents the values and their effect.
"""

import math

import casadi as ca

from .ship import Component

G = 9.81  # m/s2: the smoothing widths scale with the ship (Froude similarity); wave and
#            shallow-water formulas use the same value

#: Smoothing widths. U_eps = 1e-3 sqrt(g L) is 0.7 % of the service speed at Fn 0.142, so the
#: regularised U differs from U by 2.5e-5 relative there. Measured effect on KVLCC2 L7 (RK4,
#: step L/U/200) of all widths against widths 100x smaller: 35 deg turns (both sides) advance
#: < 4e-6, tactical diameter < 1.7e-5; 20/20 zig-zag overshoots 1-4 < 6e-5 (relative);
#: self-propulsion rps 1.1e-5. Full-scale KVLCC2 alike (Froude-scaled widths).
#: tests/test_models_mmg.py::test_smoothing_moves_manoeuvre_little keeps it so.
U_EPS_FROUDE = 1e-3
#: beta_eps in rad, for |beta_P| and the C_2 / gamma_R switches: x tanh(x/eps) equals |x|
#: within 1e-4 relative once |x| > 5 eps (0.57 deg). Five times wider (0.01 rad) already moves
#: the zig-zag overshoots by 3e-4 to 6e-4.
BETA_EPS = 2e-3


def smoothing_widths(L, D_P):
    """The smoothing widths for a ship of length L (m) with propeller diameter D_P (m).

    U_eps (m/s): speed floor of the regularised U and of |u_P|, 1e-3 sqrt(g L).
    n_eps (1/s): floor of |n|, U_eps / D_P (a revolution rate whose advance is U_eps).
    beta_eps (rad): width of the smooth |.| and sign switches in beta_P, beta_R.
    slip_floor (m2/s2): floor under u_P^2 + 8 T / (pi rho D^2), U_eps^2.
    """
    U_eps = U_EPS_FROUDE * math.sqrt(G * L)
    return {"U_eps": U_eps, "n_eps": U_eps / D_P, "beta_eps": BETA_EPS, "slip_floor": U_eps**2}


def smooth_abs(x, eps):
    """|x| as x tanh(x/eps): even, zero at zero, smooth, |x| to 1e-4 relative for |x| > 5 eps."""
    return x * ca.tanh(x / eps)


def smooth_switch(x, eps, neg, pos):
    """`pos` for x >> eps, `neg` for x << -eps, their mean at 0 (a tanh blend)."""
    return 0.5 * (pos + neg) + 0.5 * (pos - neg) * ca.tanh(x / eps)


def soft_floor(x, a):
    """A smooth max(x, 0) that stays positive: (x + sqrt(x^2 + a^2)) / 2, a/2 at x = 0."""
    return 0.5 * (x + ca.sqrt(x**2 + a**2))


HULL_PARAMS = ("R_0", "X_vv", "X_vr", "X_rr", "X_vvvv", "Y_v", "Y_r", "Y_vvv", "Y_vvr", "Y_vrr",
               "Y_rrr", "N_v", "N_r", "N_vvv", "N_vvr", "N_vrr", "N_rrr")


class MmgHull(Component):
    """Hull forces X_H, Y_H, N_H of the MMG standard method:

        X_H = (rho/2) L d U^2 (-R'_0 + X'_vv v'^2 + X'_vr v' r' + X'_rr r'^2 + X'_vvvv v'^4)
        Y_H = (rho/2) L d U^2 (Y'_v v' + Y'_r r' + Y'_vvv v'^3 + Y'_vvr v'^2 r' + Y'_vrr v' r'^2
                               + Y'_rrr r'^3)
        N_H = (rho/2) L^2 d U^2 (N'_v v' + ... the same pattern)

    multiplied out with v' = v/U, r' = rL/U so that U appears only to the first power or
    divides a cubic term (finite at rest with the regularised U). The resistance term is
    -(rho/2) L d R'_0 (u^2 + v^2) u / sqrt(u^2 + U_eps^2): the paper's U^2 R'_0 ahead, odd in u so
    that it opposes the motion astern, and zero at rest. Velocities are relative to the water.
    """

    name = "hull"
    requires = HULL_PARAMS

    def __init__(self, speed_dependent=()):
        """speed_dependent: derivative names (e.g. ("Y_v", "N_r")) made smooth functions of
        the instantaneous Froude number (shipident.models.empirical.speed_dependent, seed 000's
        speed-amended derivatives); each needs the parameters NAME_fn1, NAME_fn2 and the
        constant Fn_ref (the Froude number at which NAME is the given value)."""
        self.speed_dependent = tuple(speed_dependent)
        unknown = set(self.speed_dependent) - set(HULL_PARAMS)
        if unknown:
            raise ValueError(f"not hull derivatives: {sorted(unknown)}")
        self.requires = HULL_PARAMS + tuple(f"{n}_fn{k}" for n in self.speed_dependent
                                            for k in (1, 2))

    def forces(self, ctx):
        c, v = ctx.const, ctx.vars
        p = dict(ctx.p)
        if self.speed_dependent:
            # lazy: shipident.models.empirical imports this module (smooth_abs), so a
            # top-level import of it here would be circular
            from .empirical import speed_dependent

            for name in self.speed_dependent:
                p[name] = speed_dependent(ctx, name, c["Fn_ref"])
        L, d, rho = c["L"], c["d"], c["rho"]
        u, w, r, U = v["u_r"], v["v_r"], ctx.x["r"], v["U"]
        rL = r * L
        q = 0.5 * rho * L * d
        sgn_u = u / ca.sqrt(u**2 + c["U_eps"] ** 2)
        X_H = q * (-p["R_0"] * v["U2"] * sgn_u + p["X_vv"] * w**2 + p["X_vr"] * w * rL
                   + p["X_rr"] * rL**2 + p["X_vvvv"] * w**4 / U**2)

        def lateral(k):
            return (p[k + "_v"] * w * U + p[k + "_r"] * rL * U
                    + (p[k + "_vvv"] * w**3 + p[k + "_vvr"] * w**2 * rL
                       + p[k + "_vrr"] * w * rL**2 + p[k + "_rrr"] * rL**3) / U)

        Y_H = q * lateral("Y")
        N_H = q * L * lateral("N")
        ctx.publish(X_H=X_H, Y_H=Y_H, N_H=N_H)
        return X_H, Y_H, N_H


PROPELLER_PARAMS = ("k_0", "k_1", "k_2", "w_P0", "C_1", "C_2_plus", "C_2_minus", "t_P", "x_P",
                    "D_P")


class MmgPropeller(Component):
    """Propeller thrust of the MMG standard method, X_P = (1 - t_P) T, T = rho n^2 D^4 K_T(J_P),
    K_T = k_0 + k_1 J_P + k_2 J_P^2, J_P = u (1 - w_P) / (n D_P), with the wake in manoeuvring

        (1 - w_P) / (1 - w_P0) = 1 + (1 - exp(-C_1 |beta_P|)) (C_2 - 1),  beta_P = beta - x'_P r',

    C_2 = C_2_plus for beta_P > 0 and C_2_minus for beta_P < 0 (both smoothed over beta_eps).
    The thrust is written T = rho D^4 (k_0 n|n| + k_1 |n| u_P/D + k_2 u_P |u_P| / D^2): the
    paper's expression for n, u_P > 0, finite for n -> 0. Revolutions come from the control
    n_cmd unless an earlier component (a propulsion plant) published `n`.

    Publishes n, u_P (m/s, inflow), w_P, beta_P, J_P, K_T, thrust (N), X_P (N).
    """

    name = "propeller"
    requires = PROPELLER_PARAMS

    def forces(self, ctx):
        p, c, v = ctx.p, ctx.const, ctx.vars
        n = v.get("n", ctx.u["n_cmd"])
        D, rho = p["D_P"], c["rho"]
        beta_P = v["beta"] - p["x_P"] * v["r_nd"]
        eps = c["beta_eps"]
        C_2 = smooth_switch(beta_P, eps, p["C_2_minus"], p["C_2_plus"])
        wake_ratio = 1 + (1 - ca.exp(-p["C_1"] * smooth_abs(beta_P, eps))) * (C_2 - 1)
        one_minus_w = (1 - p["w_P0"]) * wake_ratio
        u_P = v["u_r"] * one_minus_w
        n_abs = ca.sqrt(n**2 + c["n_eps"] ** 2)
        uP_abs = ca.sqrt(u_P**2 + c["U_eps"] ** 2)
        thrust = rho * D**4 * (p["k_0"] * n * n_abs + p["k_1"] * n_abs * u_P / D
                               + p["k_2"] * u_P * uP_abs / D**2)
        J_P = u_P / (n_abs * D)
        K_T = thrust / (rho * D**4 * (n**2 + c["n_eps"] ** 2))
        X_P = (1 - p["t_P"]) * thrust
        ctx.publish(n=n, beta_P=beta_P, w_P=1 - one_minus_w, u_P=u_P, J_P=J_P, K_T=K_T,
                    thrust=thrust, X_P=X_P)
        return X_P, 0, 0


RUDDER_PARAMS = ("t_R", "a_H", "x_H", "x_R", "f_alpha", "epsilon", "kappa", "gamma_R_plus",
                 "gamma_R_minus", "l_R", "eta", "A_R", "D_P")


class MmgRudder(Component):
    """Rudder forces of the MMG standard method:

        X_R = -(1 - t_R) F_N sin(delta),  Y_R = -(1 + a_H) F_N cos(delta),
        N_R = -(x'_R + a_H x'_H) L F_N cos(delta),
        F_N = (rho/2) A_R U_R^2 f_alpha sin(alpha_R),  U_R^2 = u_R^2 + v_R^2,
        alpha_R = delta - atan(v_R / u_R),
        u_R = epsilon u (1 - w_P)
              sqrt(eta {1 + kappa (sqrt(1 + 8 K_T/(pi J_P^2)) - 1)}^2 + 1 - eta),
        v_R = U gamma_R beta_R,  beta_R = beta - l'_R r',

    gamma_R = gamma_R_plus for beta_R > 0 and gamma_R_minus for beta_R < 0 (smoothed over
    beta_eps). The propeller slipstream is rewritten without J_P:
    u_P {1 + kappa (sqrt(1 + 8 K_T/(pi J^2)) - 1)} = (1 - kappa) u_P + kappa u_s,
    u_s = sqrt(u_P^2 + 8 T / (pi rho D^2)) (since K_T n^2 D^4 rho = T), with a smooth positive
    floor (slip_floor) under the square root. Needs the propeller component before it.

    Publishes u_R, v_R, U_R, alpha_R, beta_R, F_N (N), X_R, Y_R, N_R.
    """

    name = "rudder"
    requires = RUDDER_PARAMS

    def forces(self, ctx):
        p, c, v = ctx.p, ctx.const, ctx.vars
        if "thrust" not in v:
            raise ValueError("MmgRudder needs a propeller component before it")
        rho, L, delta = c["rho"], c["L"], ctx.x["delta"]
        u_P, T = v["u_P"], v["thrust"]
        u_s = ca.sqrt(soft_floor(u_P**2 + 8 * T / (math.pi * rho * p["D_P"] ** 2),
                                 c["slip_floor"]))
        kap, eta = p["kappa"], p["eta"]
        u_R = p["epsilon"] * ca.sqrt(eta * ((1 - kap) * u_P + kap * u_s) ** 2 + (1 - eta) * u_P**2)
        # U beta_R = U beta - l'_R r L: dimensional, finite at rest
        beta_R = v["beta"] - p["l_R"] * v["r_nd"]
        gamma_R = smooth_switch(beta_R, c["beta_eps"], p["gamma_R_minus"], p["gamma_R_plus"])
        v_R = gamma_R * (v["U"] * v["beta"] - p["l_R"] * ctx.x["r"] * L)
        alpha_R = delta - ca.atan2(v_R, u_R)
        U_R2 = u_R**2 + v_R**2
        F_N = 0.5 * rho * p["A_R"] * U_R2 * p["f_alpha"] * ca.sin(alpha_R)
        X_R = -(1 - p["t_R"]) * F_N * ca.sin(delta)
        Y_R = -(1 + p["a_H"]) * F_N * ca.cos(delta)
        N_R = -(p["x_R"] + p["a_H"] * p["x_H"]) * L * F_N * ca.cos(delta)
        ctx.publish(u_R=u_R, v_R=v_R, U_R=ca.sqrt(U_R2), alpha_R=alpha_R, beta_R=beta_R,
                    F_N=F_N, X_R=X_R, Y_R=Y_R, N_R=N_R)
        return X_R, Y_R, N_R
