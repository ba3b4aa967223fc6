"""Force models of the inland-vessel simulator of seed 002 (Hargitai, Schweighofer & Simongáti
2019, Periodica Polytechnica Transp. Eng. 47(2):111-117, doi:10.3311/PPtr.10609; MV HERSO 1), in
CasADi SX, for `shipident.models.ship.Ship`.

Seed 002 eq. (1) survives only as a garbled PDF extraction. Rebuilt here, each from the standard
reference the paper names, in ship axes (X forward, Y to starboard, N turning to starboard):

* rudder:  X_R = c_Kx(delta) (rho/2) v_R^2 A_R,  Y_R = c_Ky(delta) (rho/2) v_R^2 A_R,
  v_R^2 = ((1-w) u)^2 + T / ((rho/2) pi D^2/4).  The extraction keeps the tokens
  "((1-w)u)^2 + T / (... rho pi D ... 1 2 4)": the slipstream term reads T over (rho/2) A_0,
  A_0 = pi D^2/4, i.e. 2T/(rho A_0) = 8T/(rho pi D^2). That is the *far-field* slipstream of
  momentum theory, V_inf^2 = V_A^2 + 2T/(rho A_0) (the velocity at the disc is the half-way
  value (V_A + V_inf)/2, whose square is not linear in T). The far-field value is kept because
  (a) it is what the seed's tokens say, (b) it is the value the MMG standard uses in its
  slipstream term (shipident.models.mmg: u_P^2 + 8T/(pi rho D^2)), (c) it makes the force linear in
  T. A parameter k_slip scales the slipstream term: 1 = far field on the whole rudder area (the
  seed); the disc value (V_A + V_inf)/2 instead gives 0.5 (light loading) to 0.25 (bollard);
  behind a nozzle, whose exit keeps the jet from contracting, momentum theory of the ducted
  disc gives 1 (light) to 0.5 (bollard); and only the part of a wide multi-blade rudder inside
  the jet sees it at all (`slipstream_area_fraction`). Without that fraction the HERSO 1
  rudders (10.08 m2 behind a 1.55 m propeller) get a drag at 35 deg about twice the thrust.
  Coefficients c_Kx, c_Ky of Brix (1992) could not be obtained here: the shapes below are
  documented assumptions checked against a published conventional-rudder table.
* lateral hull force (last line of eq. 1): Y_H = -(rho/2) c_lat int (v + x r)|v + x r| d(x) dx
  over the length (the extraction shows c_lat, (v + (x - x_CG) dpsi/dt)^2, dA_lat/dx = d(x)
  and an integral over L_wl); the square becomes w|w| so that the force opposes the local
  transverse velocity w on both sides; x is measured from midship here (the seed uses x - x_CG
  because its moment is about G). N_H is the same integral with the lever x.
* hull resistance: X_H = -(c_F + c_R) (rho/2) u|u| S, c_F from the ITTC 1957 line, c_R from
  Holtrop & Mennen (1982) (both in `shipident.models.resistance`); Lackenby's shallow-water
  correction (seed 002) is not here (deep water only: `shipident.models.shallow_water` handles
  depth).
* added masses (seed 002, text after eq. 1): lambda11 ~ (rho/8) S L_WL (5.14 C_Fx + C_Rx),
  lambda22 ~ (rho/8) S B_WL (5.14 C_Fy + C_Ry), lambda66 from lambda22 and L_WL with a factor
  the extraction lost. Plain functions at the end of this file.

Smoothing (no if_else, casadi issue 2669): |x| -> x tanh(x/eps) (shipident.models.mmg.smooth_abs)
with eps = U_eps (a speed, shipident.models.mmg.smoothing_widths) for velocities; |sin delta| with
eps = SIN_EPS; the Reynolds number has a floor RE_FLOOR. Everything is zero or finite at rest
(u = v = r = 0), at zero thrust and going astern.
"""

import math

import casadi as ca
import numpy as np

from .mmg import smooth_abs
from .parameters import Parameter
from .resistance import (
    NU_FRESH_15C,
    NU_SEA_15C,
    RE_FLOOR,
    holtrop_correlation_allowance,
    holtrop_form_factor,
    holtrop_mennen_1982,
    ittc57_cf,
    ufc_deep_water_lateral_drag,
)
from .ship import Component

#: Width of the smooth |sin delta| in the rudder's quadratic lift term (dimensionless): the
#: term C_Q sin|sin| is below 1e-4 where the smoothing acts (|sin delta| < 5 SIN_EPS).
SIN_EPS = 2e-3

CITATIONS = (
    "Hargitai, Cs., Schweighofer, J., Simongáti, Gy. (2019) Simulator demonstrations of "
    "different retrofit options of a self-propelled inland vessel. Periodica Polytechnica "
    "Transportation Engineering 47(2):111-117, doi:10.3311/PPtr.10609",
    "Holtrop, J., Mennen, G.G.J. (1982) An approximate power prediction method. International "
    "Shipbuilding Progress 29(335):166-170",
    "ITTC (1957) model-ship correlation line, Proc. 8th ITTC, Madrid",
    "Newman, J.N. (1977) Marine Hydrodynamics, MIT Press, Sec. 7 (slender-body lift)",
)


# ----------------------------------------------------------------------------------------
# Cross-flow hull (seed 002 eq. 1, last line) with slender-body lift and Holtrop resistance
# ----------------------------------------------------------------------------------------

HULL_PARAMS = ("c_lat", "C_lift", "k_form", "C_W_scale", "C_A_corr")


class CrossFlowHull(Component):
    """Hull forces of seed 002: Holtrop resistance, cross-flow lateral force and moment, and a
    slender-body lift for small drift.

    Resistance (seed 002 eq. 1, X_H = (c_F + c_R) rho/2 u^2 S, with c_R = k_1 c_F + C_W + C_A
    the Holtrop & Mennen 1982 decomposition; u|u| so that it opposes the motion astern):

        X_H = -(rho/2) u sqrt(u^2 + U_eps^2) [S ((1 + k_form) c_F(Re) + C_A_corr)
                                               + S_APP (1 + k_2) c_F(Re)]
              - (C_W_scale R_W(F_n) + R_B + R_TR) u / sqrt(u^2 + U_eps^2)

    Re = |u| L_WL/nu and F_n = |u|/sqrt(g L_WL) with |u| -> sqrt(u^2 + U_eps^2). Holtrop is a
    regression for sea-going ships (seed 002 Sec. 3 warns so): going astern it is only a
    sign-consistent extrapolation.

    Cross-flow (seed 002 eq. 1, rebuilt; Hooft 1994, Ocean Eng. 21:329 for the concept):

        Y_cf = -(rho/2) c_lat  int_{x_a}^{x_f} d(x) w|w| dx,  N_cf = -(rho/2) c_lat int x d w|w| dx,
        w = v + x r  (local transverse velocity, x from midship, forward positive)

    by a fixed n-point Gauss-Legendre rule (n = 10: 0.5 % against the closed-form integral of
    w|w| when the zero of w lies on the hull, exact for pure sway), |w| -> w tanh(w/U_eps).

    The cross-flow force is quadratic, so it has no Y_v at small drift. The linear part is the
    slender-body lift of a thin body of draught d (its double-body image is a low-aspect-ratio
    wing of span 2d; Newman 1977, Marine Hydrodynamics, slender-body theory, ch. 7, section not
    checked here): sectional added mass m(x) = (pi/2) rho d(x)^2, steady sectional force
    u d(m w)/dx, and the flow leaves the trailing end with its momentum (a vortex wake), so the
    force collects at the leading end and along the body:

        ahead (u > 0):  Y_L = -u m(x_T) w(x_T),  N_L = -u [x_T m(x_T) w(x_T) + int m w dx]
        astern (u < 0): Y_L =  u m(x_N) w(x_N),  N_L =  u [x_N m(x_N) w(x_N) - int m w dx]

    (x_T = x_aft, x_N = x_fore), blended by u_+ = (u + |u|)/2, u_- = (u - |u|)/2 (|u| smoothed)
    and scaled by C_lift. For a constant draught T over -L/2..L/2 and u > 0 this is, in the
    prime system of (rho/2) L T U^2 and (rho/2) L^2 T U^2,

        Y'_v = -pi T/L,  Y'_r = +pi T/(2L),  N'_v = -pi T/(2L) (the Munk moment),
        N'_r = -pi T/(4L),

    which are exactly the leading terms of the regressions of Clarke, Gedling & Hine (1983,
    Trans. RINA 125; recalled, not checked here), e.g. Y'_v = -pi (T/L)(1 + 0.40 C_B B/T):
    their corrections are what C_lift (and c_lat) must absorb; for HERSO 1 that Y'_v is 2.3
    times the slender value, N'_v and N'_r 1.15 and 1.3 times.

    Deep water only: no `env_inputs`. Publishes X_H, Y_H, N_H (N, N m), C_F, R_W (N),
    Y_crossflow, N_crossflow, Y_lift, N_lift.
    """

    name = "crossflow_hull"
    requires = HULL_PARAMS

    def __init__(self, hull, *, x_aft=None, x_fore=None, draught=None, n_gauss=10, nu=None):
        """`hull`: HoltropHull (resistance; its L is the length for Re and F_n). `x_aft`,
        `x_fore`: ends of the lateral area (m from midship, forward positive; default -+L/2
        with the ship's L). `draught`: local draught d(x) in m, a float or a function of x
        (default the hull's mean draught: the seed's constant draught). `n_gauss`: points of
        the Gauss-Legendre rule. `nu`: kinematic viscosity (m2/s; default NU_FRESH_15C when
        the ship's rho < 1012 kg/m3, else NU_SEA_15C)."""
        if n_gauss < 2:
            raise ValueError("CrossFlowHull needs at least 2 Gauss points")
        self.hull = hull
        self.x_aft, self.x_fore = x_aft, x_fore
        self.draught = hull.T if draught is None else draught
        self.n_gauss = int(n_gauss)
        self.nu = nu

    def _d(self, x):
        return float(self.draught(x)) if callable(self.draught) else float(self.draught)

    def geometry(self, L):
        """(x_a, x_f, nodes, weights, draughts at the nodes) for a ship of length L (m)."""
        x_a = -0.5 * L if self.x_aft is None else float(self.x_aft)
        x_f = 0.5 * L if self.x_fore is None else float(self.x_fore)
        if not x_f > x_a:
            raise ValueError(f"CrossFlowHull: x_fore {x_f} must lie forward of x_aft {x_a}")
        t, wt = np.polynomial.legendre.leggauss(self.n_gauss)
        nodes = 0.5 * (x_f - x_a) * t + 0.5 * (x_f + x_a)
        weights = 0.5 * (x_f - x_a) * wt
        return x_a, x_f, nodes, weights, [self._d(x) for x in nodes]

    def forces(self, ctx):
        p, c, v = ctx.p, ctx.const, ctx.vars
        rho, eps, h = c["rho"], c["U_eps"], self.hull
        nu = self.nu if self.nu is not None else (NU_FRESH_15C if rho < 1012 else NU_SEA_15C)
        u, w0, r = v["u_r"], v["v_r"], ctx.x["r"]

        # -- resistance
        u_mag = ca.sqrt(u**2 + eps**2)
        Re = u_mag * h.L / nu
        C_F = ittc57_cf(ca.sqrt(Re**2 + RE_FLOOR**2))
        hm = holtrop_mennen_1982(u_mag, h, rho, nu)
        S = hm["S"]
        q_u = 0.5 * rho * u * u_mag  # (rho/2) u|u|, odd in u
        X_visc = -q_u * (S * ((1 + p["k_form"]) * C_F + p["C_A_corr"])
                         + h.S_APP * h.one_plus_k2 * C_F)
        X_wave = -(p["C_W_scale"] * hm["R_W"] + hm["R_B"] + hm["R_TR"]) * u / u_mag
        X_H = X_visc + X_wave

        # -- cross-flow drag, by Gauss-Legendre over the length
        x_a, x_f, nodes, weights, ds = self.geometry(c["L"])
        Y_cf = N_cf = 0
        I_mw = 0  # int m(x) w(x) dx of the slender-body moment
        for xi, wi, di in zip(nodes, weights, ds):
            wl = w0 + float(xi) * r
            f = float(wi) * di * wl * smooth_abs(wl, eps)
            Y_cf += f
            N_cf += float(xi) * f
            I_mw += float(wi) * 0.5 * math.pi * rho * di**2 * wl
        Y_cf = -0.5 * rho * p["c_lat"] * Y_cf
        N_cf = -0.5 * rho * p["c_lat"] * N_cf

        # -- slender-body lift: separation at the trailing end, which swaps going astern
        m_T = 0.5 * math.pi * rho * self._d(x_a) ** 2
        m_N = 0.5 * math.pi * rho * self._d(x_f) ** 2
        w_T, w_N = w0 + x_a * r, w0 + x_f * r
        u_abs = smooth_abs(u, eps)
        u_p, u_m = 0.5 * (u + u_abs), 0.5 * (u - u_abs)
        Y_L = p["C_lift"] * (-u_p * m_T * w_T + u_m * m_N * w_N)
        N_L = p["C_lift"] * (-u_p * (x_a * m_T * w_T + I_mw) + u_m * (x_f * m_N * w_N - I_mw))

        Y_H, N_H = Y_cf + Y_L, N_cf + N_L
        ctx.publish(X_H=X_H, Y_H=Y_H, N_H=N_H, C_F=C_F, R_W=hm["R_W"], Y_crossflow=Y_cf,
                    N_crossflow=N_cf, Y_lift=Y_L, N_lift=N_L)
        return X_H, Y_H, N_H


def cross_flow_hull_parameters(hull, *, rho, nu=None, hull_source="the ship's trial file"):
    """The Parameters CrossFlowHull reads, with default values and sources for `hull`
    (HoltropHull) in water of density rho (kg/m3). `hull_source` names where the
    particulars came from (it is quoted in the sources)."""
    nu = nu if nu is not None else (NU_FRESH_15C if rho < 1012 else NU_SEA_15C)
    k1 = holtrop_form_factor(hull)[0]
    C_A = holtrop_correlation_allowance(hull)
    c_lat = ufc_deep_water_lateral_drag(hull)
    range_note = ("" if hull.prismatic <= 0.85 else
                  f"; C_P = {hull.prismatic:.3f} is beyond the regression's range (about 0.85), "
                  "so treat it as a first guess")
    P = Parameter
    return [
        P("c_lat", c_lat, "-", 0.05, 5.0,
          f"UFC 4-159-03 (2005) eqs. (12)-(13), deep water, C_0 = 0.22 sqrt(L^2 A_M/(B V)) "
          f"with {hull_source} (see shipident.models.resistance.ufc_deep_water_lateral_drag)",
          "cross-flow drag coefficient c_lat of seed 002 eq. (1), on the lateral area d(x) dx"),
        P("C_lift", 1.0, "-", 0.0, 10.0,
          "slender-body theory (Newman 1977, Marine Hydrodynamics, ch. 7; Jones' low-aspect-"
          "ratio wing): C_lift = 1 is the theory; a fit may raise it (Clarke et al. 1983 give "
          "about 2 for |Y'_v| of full, shallow hulls)",
          "scale of the linear slender-body lift Y = -C_lift u (pi/2) rho d^2 w(x_T)"),
        P("k_form", k1 - 1, "-", -0.5, 3.0,
          f"Holtrop & Mennen 1982 form factor (1 + k_1) with {hull_source}{range_note}",
          "form factor k_1 of the viscous resistance (1 + k_1) c_F"),
        P("C_W_scale", 1.0, "-", 0.0, 10.0,
          "assumed: 1 = Holtrop & Mennen 1982 wave resistance R_W as it is; seed 002 Sec. 3 "
          "says Holtrop may misjudge inland vessels",
          "scale of Holtrop's wave resistance R_W(F_n)"),
        P("C_A_corr", C_A, "-", -0.002, 0.005,
          f"Holtrop & Mennen 1982 correlation allowance C_A with {hull_source}",
          "model-ship correlation allowance C_A on the wetted surface"),
    ]


# ----------------------------------------------------------------------------------------
# Coefficient rudder (seed 002 eq. 1) with conventional, fishtail and Jenckel coefficients
# ----------------------------------------------------------------------------------------

RUDDER_PARAMS = ("A_R", "x_R", "gamma_R", "rudder_CL_a", "rudder_CL_stall",
                 "rudder_alpha_stall", "rudder_CL_post", "rudder_CD_0", "rudder_CD_k",
                 "rudder_CD_90")


def aspect_ratio_lift_slope(aspect_ratio):
    """Rudder lift slope dC_L/d(sin delta) (per rad) for effective aspect ratio Lambda:
    2 pi Lambda (Lambda + 0.7) / (Lambda + 1.7)^2, the low-aspect-ratio formula attributed to
    Söding in Brix's Manoeuvring Technical Manual (1992 in seed 002, usually dated 1993) and in
    Bertram (2012) (quoted from memory, not checked against those books here). With the
    cross-flow term C_Q = 1 (rudder_coefficients) it reproduces the conventional-rudder table
    of AVEVA Hull & Outfitting ('Default Rudder Data',
    docs.aveva.com/bundle/hull-and-outfitting/page/1122982.html) within 9 % up to 30 deg for
    Lambda = 1 and 2 (tests/test_inland.py)."""
    L = aspect_ratio
    return 2 * math.pi * L * (L + 0.7) / (L + 1.7) ** 2


def _stall_blend(delta, alpha_stall, width):
    # even in delta without |.|: (delta^2 - a^2)/(2 a w) ~ (|delta| - a)/w near the stall
    return 0.5 * (1 - ca.tanh((delta**2 - alpha_stall**2) / (2 * alpha_stall * width)))


def _attached_lift(delta, CL_a, CL_stall, alpha_stall):
    s, cs = ca.sin(delta), ca.cos(delta)
    sa = ca.sin(alpha_stall)
    C_Q = (CL_stall - CL_a * sa) / (sa**2 * ca.cos(alpha_stall))
    return CL_a * s + C_Q * s * smooth_abs(s, SIN_EPS) * cs


def rudder_coefficients(delta, CL_a, CL_stall, alpha_stall, CL_post, CD_0, CD_k, CD_90,
                        width):
    """Lift and drag coefficients (C_L, C_D) of a rudder at angle delta (rad), on its area.

    Attached flow (Söding's two-term form, see aspect_ratio_lift_slope):
        C_L,att = CL_a sin d + C_Q sin d |sin d| cos d,
        with C_Q chosen so that C_L,att(alpha_stall) = CL_stall,
        C_D,att = CD_0 + CD_k C_L,att^2   (induced drag, CD_k = 1/(pi e Lambda));
    separated flow (a low-aspect-ratio plate):
        C_L,sep = CL_post sin 2d,  C_D,sep = CD_0 + CD_90 sin^2 d;
    blended smoothly, sigma = (1 - tanh((d^2 - alpha_stall^2)/(2 alpha_stall width)))/2, which
    falls from 1 to 0 over about +-2 width around the stall angle:
        C_L = sigma C_L,att + (1 - sigma) C_L,sep (odd in delta),
        C_D = sigma C_D,att + (1 - sigma) C_D,sep (even in delta).
    Floats or SX; no branching.
    """
    att = _attached_lift(delta, CL_a, CL_stall, alpha_stall)
    sig = _stall_blend(delta, alpha_stall, width)
    s = ca.sin(delta)
    C_L = sig * att + (1 - sig) * CL_post * ca.sin(2 * delta)
    C_D = CD_0 + sig * CD_k * att**2 + (1 - sig) * CD_90 * s**2
    return C_L, C_D


class CoefficientRudder(Component):
    """Rudder forces of seed 002 eq. (1) in coefficient form, for one rudder system of several
    blades of total area A_R (m2) at x_R L from midship (x_R < 0 aft):

        X_R = -C_D(alpha_R) q_R,  Y_R = -C_L(alpha_R) q_R,  N_R = x_R L Y_R,
        q_R = (rho/2) A_R v_R^2,  v_R^2 = V_A|V_A| + k_slip 8 T / (rho pi D_P^2),
        alpha_R = delta + gamma_R atan((v + x_R L r) / u_Rx),  u_Rx = sign(v_R^2) sqrt|v_R^2|

    (seed 002: c_Kx = -C_D, c_Ky = -C_L in ship axes: positive delta gives Y_R < 0 at the stern
    and turns the ship to starboard). The squared inflow is the momentum-theory far-field
    slipstream (module docstring) and written signed: V_A|V_A| instead of V_A^2 so that with
    the flow from astern (V_A < 0, no thrust) the forces reverse, and a reversed propeller
    (T < 0) with headway weakens the flow at the rudder smoothly through zero instead of
    taking the root of a negative number. Coefficients C_L, C_D: `rudder_coefficients` with
    the rudder_* parameters; `rudder_parameters` gives defaults for conventional, fishtail
    and Jenckel rudders.

    In the seed the coefficients depend on delta alone: that is gamma_R = 0 here. gamma_R > 0
    adds the transverse inflow at the rudder (drift and yaw; a flow-straightening factor as
    gamma_R of the MMG standard, 0.4-0.64 for KVLCC2): without it a rudder in the slipstream
    keeps its full moment however fast the ship turns. Measured on the HERSO 1 test instance
    of tests/test_inland.py (stub propeller at the 5 m/s self-propulsion revolutions): with
    gamma_R = 0 even a 15 deg turn ends spinning on the spot (85 % speed loss); gamma_R = 0.5
    gives a steady 15 deg turn of radius 2.2 L and 27 % speed loss, at 35 deg the ship still
    stops and spins; gamma_R = 1: 35 deg, radius 0.56 L, 70 % loss. Seed 002 Table 4 (its
    simulator, rudder angle not stated) has about 1 L and 52 %: gamma_R, k_slip and the hull
    lift are for a fit to settle. The atan is written
    atan(v u/(u^2 + U_eps^2)) so that it stays finite as the axial inflow vanishes; C_L, C_D
    stay the ship-axes coefficients of the seed (the rotation of lift and drag by the inflow
    angle is neglected).

    With `propeller=True` (default) V_A = u_P and T = thrust, published by a propeller
    component that must come before this one (D_P, k_slip are parameters). With
    `propeller=False` V_A = (1 - w_R) u_r and there is no slipstream. Astern flow uses the
    ahead coefficients (not validated there).

    Publishes U_R2_signed (m2/s2, v_R^2 above), U_R (m/s, its smoothed root magnitude),
    q_R (N), alpha_R (rad), C_L_R, C_D_R, X_R, Y_R (N), N_R (N m).
    """

    name = "rudder"

    def __init__(self, *, propeller=True, stall_width_deg=4.0):
        """`stall_width_deg`: width of the smooth stall transition (deg); assumed 4 deg, the
        range over which a low-aspect-ratio rudder's lift turns over in open-water tests."""
        self.propeller = bool(propeller)
        self.stall_width = math.radians(stall_width_deg)
        self.requires = RUDDER_PARAMS + (("k_slip", "D_P") if self.propeller else ("w_R",))

    def forces(self, ctx):
        p, c, v = ctx.p, ctx.const, ctx.vars
        rho, eps, delta = c["rho"], c["U_eps"], ctx.x["delta"]
        if self.propeller:
            if "thrust" not in v or "u_P" not in v:
                raise ValueError("CoefficientRudder(propeller=True) needs a propeller component "
                                 "before it that publishes thrust and u_P")
            V_A = v["u_P"]
            slip = p["k_slip"] * 8 * v["thrust"] / (rho * math.pi * p["D_P"] ** 2)
        else:
            V_A = (1 - p["w_R"]) * v["u_r"]
            slip = 0
        vR2 = V_A * smooth_abs(V_A, eps) + slip
        q_R = 0.5 * rho * p["A_R"] * vR2
        # signed axial inflow speed sqrt|v_R^2| and the transverse velocity at the rudder
        u_Rx = vR2 / (vR2**2 + eps**4) ** 0.25
        v_Rl = v["v_r"] + p["x_R"] * c["L"] * ctx.x["r"]
        # atan(v/u) written so that it stays finite as the axial inflow vanishes
        alpha_R = delta + p["gamma_R"] * ca.atan(v_Rl * u_Rx / (u_Rx**2 + eps**2))
        C_L, C_D = rudder_coefficients(alpha_R, p["rudder_CL_a"], p["rudder_CL_stall"],
                                       p["rudder_alpha_stall"], p["rudder_CL_post"],
                                       p["rudder_CD_0"], p["rudder_CD_k"], p["rudder_CD_90"],
                                       self.stall_width)
        X_R = -C_D * q_R
        Y_R = -C_L * q_R
        N_R = p["x_R"] * c["L"] * Y_R
        ctx.publish(U_R2_signed=vR2, U_R=(vR2**2 + eps**4) ** 0.25, q_R=q_R, alpha_R=alpha_R,
                    C_L_R=C_L, C_D_R=C_D, X_R=X_R, Y_R=Y_R, N_R=N_R)
        return X_R, Y_R, N_R


#: Per-type defaults relative to a conventional rudder of the same aspect ratio, with their
#: sources. lift: factor on CL_a and CL_stall; alpha_stall (deg); CL_post; CD_0; drag: factor
#: on CD_k; CD_90.
RUDDER_TYPES = {
    "conventional": {
        "lift": 1.0, "alpha_stall": 35.0, "CL_post": 0.9, "CD_0": 0.010, "drag": 1.0,
        "CD_90": 1.2,
        "source": {
            "lift": "Söding's aspect-ratio formula with C_Q = 1 as recalled from Brix 1993 / "
                    "Bertram 2012 (aspect_ratio_lift_slope; not checked in those books), "
                    "within 10 % of the AVEVA conventional-rudder table up to 30 deg",
            "alpha_stall": "assumed: the AVEVA conventional-rudder table stalls between 30 "
                           "and 35 deg at aspect ratio 2 and not below 35 deg at 1",
            "CL_post": "assumed: lift of a low-aspect-ratio plate at 45 deg after stall",
            "CD_0": "AVEVA Hull & Outfitting 'Default Rudder Data', C_D at 0 deg",
            "drag": "CD_k = 1/(pi e Lambda), e = 0.9 assumed (the AVEVA table's C_D within "
                    "20 % from 10 to 30 deg at aspect ratios 1 and 2)",
            "CD_90": "assumed: normal-force coefficient of a low-aspect-ratio flat plate "
                     "(Hoerner 1965, Fluid-Dynamic Drag, about 1.2)",
        },
    },
    "fishtail": {
        "lift": 1.3, "alpha_stall": 45.0, "CL_post": 1.1, "CD_0": 0.020, "drag": 1.0,
        "CD_90": 1.2,
        "source": {
            "lift": "1.3 x conventional: Japan Hamworthy (Schilling licensee), "
                    "japanham.com/en/service/schilling.html: fish-tail lift coefficient "
                    "'about 1.3 times higher than that of the conventional rudder'",
            "alpha_stall": "assumed: fish-tail (Schilling) rudders are built to turn to 70 deg "
                           "(ibid.) and keep lift well beyond a conventional profile's stall",
            "CL_post": "assumed: end plates keep more lift after stall than a plain profile",
            "CD_0": "assumed 2 x conventional: seed 002 Sec. 4.1-4.2 ('greater fishtail "
                    "profile drag'; blunt trailing edge)",
            "drag": "as conventional",
            "CD_90": "as conventional",
        },
    },
    "jenckel": {
        "lift": 1.3, "alpha_stall": 45.0, "CL_post": 1.1, "CD_0": 0.010, "drag": 1.5,
        "CD_90": 1.5,
        "source": {
            "lift": "assumed like the fishtail rudder: no public Jenckel data found (Brix "
                    "1992 and VEB 1973, the seed's sources, were not available)",
            "alpha_stall": "assumed like the fishtail rudder",
            "CL_post": "assumed like the fishtail rudder",
            "CD_0": "assumed as conventional: seed 002 Sec. 4.2 puts the Jenckel rudder's "
                    "extra drag in deflection, not in its profile",
            "drag": "assumed 1.5 x conventional induced drag: seed 002 Sec. 4.2 ('due to its "
                    "special arrangement and operation the Jenckel-type rudder has also great "
                    "drag while deflected')",
            "CD_90": "assumed 1.5: higher drag when deflected (seed 002 Sec. 4.2)",
        },
    },
}


def slipstream_area_fraction(D_P, A_R, n_blades, height, blades_in_jet=1.0, ducted=True):
    """Fraction of a multi-blade rudder's area inside the propeller slipstream, a default for
    k_slip: blades_in_jet blades of chord c = A_R / (n_blades height) each cut by a jet of
    diameter D_jet (D_P behind a nozzle, whose exit keeps the jet from contracting;
    D_P / sqrt(2) for an open propeller, the far-field contraction of momentum theory at heavy
    loading): blades_in_jet min(D_jet, height) c / A_R, at most 1. Momentum theory gives the
    far-field dynamic pressure T / A_0 only inside the jet; applying it to the whole area of a
    wide multi-blade rudder would give rudder drag larger than the thrust."""
    D_jet = D_P if ducted else D_P / math.sqrt(2)
    chord = A_R / (n_blades * height)
    return min(1.0, blades_in_jet * min(D_jet, height) * chord / A_R)


def rudder_parameters(kind, *, A_R, aspect_ratio, x_R, n_blades=1, propeller=True,
                      gamma_R=0.5, k_slip=1.0, w_R=0.0, area_source="the ship's trial file",
                      aspect_source="assumed", x_R_source="assumed", k_slip_source=None,
                      w_R_source="assumed",
                      gamma_R_source="assumed 0.5, within the MMG standard's KVLCC2 flow-"
                                     "straightening factors 0.395-0.640 (Yasukawa & "
                                     "Yoshimura 2015 as coded in public projects); see "
                                     "CoefficientRudder"):
    """Parameters for CoefficientRudder: a rudder system of `n_blades` blades of type `kind`
    ("conventional" NACA-type, "fishtail" Schilling-type, "jenckel"), total area A_R (m2),
    effective aspect ratio per blade `aspect_ratio` (height^2 / blade area, doubled where the
    hull closes the top), position x_R (fraction of L, negative aft). The *_source strings
    say where A_R, the aspect ratio and x_R come from. Only the total area enters the forces:
    several blades act like one of the same area and aspect ratio (no cascade interference
    modelled); the blade count is recorded in the descriptions."""
    if kind not in RUDDER_TYPES:
        raise ValueError(f"unknown rudder type {kind!r}; known: {', '.join(RUDDER_TYPES)}")
    t = RUDDER_TYPES[kind]
    src = t["source"]
    a_conv = aspect_ratio_lift_slope(aspect_ratio)
    a_s = math.radians(t["alpha_stall"])
    conv_s = math.radians(RUDDER_TYPES["conventional"]["alpha_stall"])
    CL_stall_conv = a_conv * math.sin(conv_s) + math.sin(conv_s) ** 2 * math.cos(conv_s)
    CL_a = t["lift"] * a_conv
    CL_stall = (CL_stall_conv * t["lift"] if kind != "conventional" else CL_stall_conv)
    CD_k = t["drag"] / (math.pi * 0.9 * aspect_ratio)
    what = f"{kind} rudder ({n_blades} blade{'s' if n_blades != 1 else ''})"
    ar = f"aspect ratio {aspect_ratio:g} ({aspect_source})"
    P = Parameter
    params = [
        P("A_R", A_R, "m2", 0.0, None, area_source, f"total area of the {what}"),
        P("x_R", x_R, "-", -1.0, 1.0, x_R_source,
          "x'_R: longitudinal rudder position from midship, per L (negative aft)"),
        P("gamma_R", gamma_R, "-", 0.0, 1.5, gamma_R_source,
          "factor on the transverse inflow angle at the rudder, alpha_R = delta + gamma_R "
          "atan((v + x_R L r)/u_R); 0 = seed 002 (coefficients of delta alone)"),
        P("rudder_CL_a", CL_a, "1/rad", 0.0, 10.0, f"{src['lift']}, {ar}",
          f"lift slope dC_L/d(sin delta) of the {what}"),
        P("rudder_CL_stall", CL_stall, "-", 0.0, 5.0,
          f"{src['lift']}; value C_L,att(alpha_stall) of the conventional two-term form, "
          f"{ar}", f"attached-flow lift coefficient at the stall angle, {what}"),
        P("rudder_alpha_stall", a_s, "rad", math.radians(10), math.radians(80),
          src["alpha_stall"], f"stall angle (centre of the smooth transition), {what}"),
        P("rudder_CL_post", t["CL_post"], "-", 0.0, 3.0, src["CL_post"],
          f"post-stall lift amplitude (C_L,sep = CL_post sin 2 delta), {what}"),
        P("rudder_CD_0", t["CD_0"], "-", 0.0, 0.2, src["CD_0"],
          f"profile drag coefficient at zero angle, {what}"),
        P("rudder_CD_k", CD_k, "-", 0.0, 2.0, f"{src['drag']}, {ar}",
          f"induced-drag factor C_D = CD_0 + CD_k C_L^2, {what}"),
        P("rudder_CD_90", t["CD_90"], "-", 0.0, 3.0, src["CD_90"],
          f"separated-flow drag at 90 deg (C_D,sep = CD_0 + CD_90 sin^2 delta), {what}"),
    ]
    if propeller:
        src_k = k_slip_source or ("seed 002 eq. (1) rebuilt: 1 = momentum-theory far-field "
                                  "slipstream (the seed's T / ((rho/2) A_0)) on the whole "
                                  "rudder area; see shipident.models.inland")
        params.append(P("k_slip", k_slip, "-", 0.0, 2.0, src_k,
                        "factor on the slipstream term 8T/(rho pi D^2) of the rudder inflow "
                        "(fraction of the area in the jet, times 1 far field ... 0.25 at the "
                        "disc when heavily loaded)"))
    else:
        params.append(P("w_R", w_R, "-", 0.0, 0.99, w_R_source,
                        "wake fraction at the rudder, V_A = (1 - w_R) u"))
    return params


# ----------------------------------------------------------------------------------------
# Seed-002 added masses (momentum-thickness approximation)
# ----------------------------------------------------------------------------------------

#: 5.14 of seed 002's added-mass formulas read as the turbulent boundary-layer thickness per
#: friction coefficient. The 1/7-power-law flat-plate boundary layer (Prandtl; Schlichting,
#: Boundary-Layer Theory) has momentum thickness theta = (7/72) delta and C_F = 2 theta(L)/L,
#: so delta = (72/14) C_F L = 5.14 C_F L (with delta/L = 0.37 Re^-0.2: C_F = 0.072 Re^-0.2).
#: So lambda11 ~ rho S delta_eff / 8: the water in one eighth of the boundary layer (plus a
#: residual-resistance term) moves with the hull.
BOUNDARY_LAYER_FACTOR = 5.14


def added_mass_surge(rho, S, L_WL, C_Fx, C_Rx):
    """Seed 002: lambda11 ~ (rho/8) S L_WL (5.14 C_Fx + C_Rx) (kg). C_Fx, C_Rx: frictional and
    residual resistance coefficients in surge on the wetted surface S (m2), as in the seed's
    X_H = (c_F + c_R) rho/2 u^2 S; L_WL (m)."""
    return rho / 8 * S * L_WL * (BOUNDARY_LAYER_FACTOR * C_Fx + C_Rx)


def added_mass_sway(rho, S, B_WL, C_Fy, C_Ry):
    """Seed 002: lambda22 ~ (rho/8) S B_WL (5.14 C_Fy + C_Ry) (kg). C_Fy, C_Ry: the sway
    analogues (the seed does not define them; the friction coefficient at a Reynolds number on
    B_WL and the cross-flow drag coefficient c_lat are the natural reading; for HERSO 1 that
    gives lambda22 about half the displaced mass)."""
    return rho / 8 * S * B_WL * (BOUNDARY_LAYER_FACTOR * C_Fy + C_Ry)


def added_inertia_yaw(lambda22, L_WL, k66=1.0 / 12.0):
    """Seed 002: lambda66 from lambda22 and L_WL; the factor is unreadable in the extraction
    (its tokens 'lambda 2 2 11 L_WL' might mean lambda22 L_WL^2 / 11). Default k66 = 1/12:
    lambda66 = k66 lambda22 L_WL^2 is then the yaw inertia of the sway added mass spread
    uniformly over L_WL, fitting a box-like inland hull with a long parallel middle body
    (1/11 would be 9 % more). kg m2."""
    return k66 * lambda22 * L_WL**2


def momentum_thickness_added_masses(*, rho, S, L_WL, B_WL, L, d, C_Fx, C_Rx, C_Fy, C_Ry,
                                    k66=1.0 / 12.0):
    """Seed 002's added masses in the MMG non-dimensional form of shipident.models.ship.rigid_body:
    m'_x = lambda11 / ((rho/2) L^2 d), m'_y = lambda22 / ((rho/2) L^2 d),
    J'_z = lambda66 / ((rho/2) L^4 d), with L, d the ship's L and draught (m). Returns a dict
    with m_x, m_y, J_z (primes) and lambda11, lambda22 (kg), lambda66 (kg m2).

    Only the seed-002 formulas are here; other empirical estimates live in models/empirical.py.
    """
    l11 = added_mass_surge(rho, S, L_WL, C_Fx, C_Rx)
    l22 = added_mass_sway(rho, S, B_WL, C_Fy, C_Ry)
    l66 = added_inertia_yaw(l22, L_WL, k66)
    half = 0.5 * rho * L**2 * d
    return {"m_x": l11 / half, "m_y": l22 / half, "J_z": l66 / (half * L**2),
            "lambda11": l11, "lambda22": l22, "lambda66": l66}
