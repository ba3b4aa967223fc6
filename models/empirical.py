"""Empirical estimates from a ship's particulars: every ship's built-in prior.

What is here, each with its source (equation numbers are given where the source was seen with
them; the primary papers of Kijima and Clarke were NOT available here, so their formulas are
taken from public transcriptions that agree with each other, named below):

* `kijima_derivatives`: linear and nonlinear hull derivatives of Kijima, Nakiri & Tsutsui
  (1990), "Prediction method of ship manoeuvrability in deep and shallow waters", MARSIM &
  ICSM'90, Tokyo, pp. 311-318 (seed 000 ref. [8]), in Kijima's own |v|v form, converted from
  his drift-angle variable beta to the MMG sway variable v' = -beta (small angles).
* `clarke_derivatives`, `clarke_added_masses`: linear derivatives and sway/yaw added masses of
  Clarke, Gedling & Hine (1983), "The application of manoeuvring criteria in hull design using
  linear theory", Trans. RINA 125:45-68 (read 1982), converted from Clarke's L^2-based prime
  system to the MMG one ((rho/2) L d U^2 for forces, (rho/2) L^2 d for masses).
* `soding_surge_added_mass`: m_x = m / (pi sqrt(L^3/V) - 14) (Soding 1982, as given in Brix
  (ed.) 1993, Manoeuvring Technical Manual).
* `ittc57_cf`, `ittc_resistance`, `wetted_surface_mumford`: ITTC 1957 model-ship correlation
  line with a form factor (ITTC Recommended Procedure 7.5-02-02-01, resistance test; the
  (1 + k) C_F + C_R decomposition), for resistance priors.
* `speed_dependent`, `speed_dependent_parameters`, `speed_factor`: a derivative as a smooth
  function of the instantaneous Froude number (seed 000: "hydrodynamic derivatives ... amended in
  term of the speed", Sec. 6).
* `KijimaHull`: a hull Component in Kijima's own form, with optional speed dependence.

Non-dimensionalisation (MMG, Yasukawa & Yoshimura 2015): forces by (rho/2) L d U^2, yaw moment
by (rho/2) L^2 d U^2, v' = v/U, r' = r L/U, masses by (rho/2) L^2 d, yaw inertia by
(rho/2) L^4 d; L is the length between perpendiculars, d the mean draught.

Every function that takes only numbers accepts plain floats and CasADi SX alike (it uses only
arithmetic and casadi functions), so a fit may make particulars symbolic.
"""

import math

import casadi as ca
import numpy as np

from .mmg import smooth_abs
from .parameters import Parameter
from .ship import Component

G = 9.81  # m/s2
NU_SEA = 1.188e-6  # m2/s, sea water at 15 deg C (ITTC 7.5-02-01-03, fresh/sea water tables)

KIJIMA = ("Kijima, Nakiri & Tsutsui 1990 (MARSIM & ICSM'90 pp. 311-318; seed 000 ref. [8]); "
          "paper not available here: formulas as transcribed identically by several public "
          "codes citing it, equation numbers unknown")
CLARKE = ("Clarke, Gedling & Hine 1983 (Trans. RINA 125:45-68); paper not available here: "
          "regression formulas as reproduced by Fossen's MSS (clarke83.m) and other public "
          "codes, which agree; equation numbers unknown")
SODING = "Soding 1982, m_x = m / (pi sqrt(L^3/V) - 14), as given in Brix (ed.) 1993"

#: Kijima's nonlinear terms in the MMG v-form (see kijima_derivatives).
KIJIMA_LATERAL = ("Y_v", "Y_r", "Y_vv", "Y_rr", "Y_vvr", "Y_vrr",
                  "N_v", "N_r", "N_vv", "N_rr", "N_vvr", "N_vrr")


# -- hydrodynamic derivatives -------------------------------------------------------------

def kijima_derivatives(L, B, d, Cb, m_prime, mx_prime=0.0, trim=0.0, n_hulls=1):
    """Hull derivatives of Kijima et al. (1990) in the MMG prime system, v-form.

    Kijima writes the hull forces in the drift angle beta (beta = -v' for small angles):

        Y'_H = Y'_b b + Y'_r r' + Y'_bb b|b| + Y'_rr r'|r'| + (Y'_bbr b + Y'_brr r') b r'
        N'_H = the same pattern with N,

    with k = 2d/L and

        Y'_b = pi k / 2 + 1.4 Cb B/L            N'_b = k
        Y'_r = (m' + m'_x) - 1.5 Cb B/L         N'_r = -0.54 k + k^2
        Y'_bb = 2.5 d (1 - Cb)/B + 0.5          N'_bb = -0.96 d (1 - Cb)/B + 0.066
        Y'_rr = 0.343 d Cb/B - 0.07             N'_rr = 0.5 Cb B/L - 0.09
        Y'_bbr = 1.5 d Cb/B - 0.65              N'_bbr = -(57.5 (Cb B/L)^2 - 18.4 Cb B/L + 1.6)
        Y'_brr = 5.95 d (1 - Cb)/B              N'_brr = -(0.5 Cb B/L - 0.05)

    (Y'_r contains the centripetal (m' + m'_x) because the MMG motion equation has
    (m + m_x) u r on its left side; the combination Y'_r - m' - m'_x = -1.5 Cb B/L is what
    enters the stability criterion.) Substituting b = -v' gives the v-form returned here:
    Y_v = -Y'_b, Y_vv = -Y'_bb (coefficient of v'|v'|), Y_vvr = Y'_bbr, Y_vrr = -Y'_brr, and
    likewise for N. Keys: KIJIMA_LATERAL.

    Transcription conflict: N'_brr is -(0.5 Cb B/L - 0.05) in one public transcription and
    -(0.5 d Cb/B - 0.05) in another; the first is taken because every other N term of the
    formula set is in Cb B/L and its trim correction (below) is too. For KVLCC2 the two give
    N'_vrr = 0.023 and 0.095 (MMG cubic-form value 0.055).

    Trim (trim = d_aft - d_fore, m, positive by the stern; tau = trim/d) corrects the linear
    terms by the factors transcribed from the same source (one transcription only, not
    checked): Y'_b (1 + (25 Cb B/L - 2.25) tau), Y'_r (1 + (571 s^2 - 81 s + 2.1) tau) with
    s = d (1 - Cb)/B, N'_b (1 - tau), N'_r (1 + (34 Cb B/L - 3.4) tau). Nonlinear terms are not
    trim-corrected here.

    Multi-hull (n_hulls > 1, an assumption, not Kijima's): each of n identical demihulls of
    beam B (the DEMIHULL beam) gets Kijima's values with its share m'/n, m'_x/n of the mass,
    and the ship's derivative is their sum, all referred to the ship's (rho/2) L d U^2; hull
    interaction and the yaw damping from the demihulls' resistance at their lateral offsets
    (about 1 % of N'_r for the seed 000 catamaran) are neglected.

    Units: L, B, d, trim in m; Cb, m_prime = m / ((rho/2) L^2 d), mx_prime dimensionless.
    Regression range: merchant monohulls (the paper's database); slender demihulls are an
    extrapolation and are said to be so wherever they are used.
    """
    n = n_hulls
    k = 2.0 * d / L
    cbl = Cb * B / L
    s = d * (1.0 - Cb) / B
    dcb = d * Cb / B
    tau = trim / d
    m_h, mx_h = m_prime / n, mx_prime / n
    Y_b = (0.5 * math.pi * k + 1.4 * cbl) * (1.0 + (25.0 * cbl - 2.25) * tau)
    Y_r = ((m_h + mx_h) - 1.5 * cbl) * (1.0 + (571.0 * s**2 - 81.0 * s + 2.1) * tau)
    N_b = k * (1.0 - tau)
    N_r = (-0.54 * k + k**2) * (1.0 + (34.0 * cbl - 3.4) * tau)
    Y_bb = 2.5 * s + 0.5
    Y_rr = 0.343 * dcb - 0.07
    Y_bbr = 1.5 * dcb - 0.65
    Y_brr = 5.95 * s
    N_bb = -0.96 * s + 0.066
    N_rr = 0.5 * cbl - 0.09
    N_bbr = -(57.5 * cbl**2 - 18.4 * cbl + 1.6)
    N_brr = -(0.5 * cbl - 0.05)
    v_form = {
        "Y_v": -Y_b, "Y_r": Y_r, "Y_vv": -Y_bb, "Y_rr": Y_rr, "Y_vvr": Y_bbr, "Y_vrr": -Y_brr,
        "N_v": -N_b, "N_r": N_r, "N_vv": -N_bb, "N_rr": N_rr, "N_vvr": N_bbr, "N_vrr": -N_brr,
    }
    return {key: n * val for key, val in v_form.items()}


def clarke_derivatives(L, B, d, Cb, mx_prime=0.0):
    """Linear derivatives and added masses of Clarke et al. (1983), in the MMG prime system.

    Clarke's regressions, with S = pi (d/L)^2 and his prime system (forces by (rho/2) L^2 U^2,
    moments by (rho/2) L^3 U^2, masses by (rho/2) L^3, inertias by (rho/2) L^5):

        Y'_v = -S (1 + 0.4 Cb B/d)               Y'_vdot = -S (1 + 0.16 Cb B/d - 5.1 (B/L)^2)
        Y'_r = -S (-1/2 + 2.2 B/L - 0.08 B/d)    Y'_rdot = -S (0.67 B/L - 0.0033 (B/d)^2)
        N'_v = -S (1/2 + 2.4 d/L)                N'_vdot = -S (1.1 B/L - 0.041 B/d)
        N'_r = -S (1/4 + 0.039 B/d - 0.56 B/L)   N'_rdot = -S (1/12 + 0.017 Cb B/d - 0.33 B/L)

    (one public transcription writes 0.04 for the 0.041 of N'_vdot; N'_vdot is not used by
    the MMG equations). Conversion to the MMG system multiplies by L/d; Clarke's linear
    equation has m u r where the MMG one has (m + m_x) u r, so the MMG Y'_r adds m'_x
    (`mx_prime`). m'_y = -Y'_vdot L/d, J'_z = -N'_rdot L/d.

    Returns a dict: Y_v, Y_r, N_v, N_r, m_y, J_z in the MMG system, and Clarke's own
    clarke_Y_v, clarke_Y_r, clarke_N_v, clarke_N_r, clarke_Y_vdot, clarke_Y_rdot,
    clarke_N_vdot, clarke_N_rdot. Units: L, B, d in m.
    """
    S = math.pi * (d / L) ** 2
    bl, bd = B / L, B / d
    c = {
        "clarke_Y_v": -S * (1.0 + 0.4 * Cb * bd),
        "clarke_Y_r": -S * (-0.5 + 2.2 * bl - 0.08 * bd),
        "clarke_N_v": -S * (0.5 + 2.4 * d / L),
        "clarke_N_r": -S * (0.25 + 0.039 * bd - 0.56 * bl),
        "clarke_Y_vdot": -S * (1.0 + 0.16 * Cb * bd - 5.1 * bl**2),
        "clarke_Y_rdot": -S * (0.67 * bl - 0.0033 * bd**2),
        "clarke_N_vdot": -S * (1.1 * bl - 0.041 * bd),
        "clarke_N_rdot": -S * (1.0 / 12.0 + 0.017 * Cb * bd - 0.33 * bl),
    }
    f = L / d
    c.update(Y_v=c["clarke_Y_v"] * f, Y_r=c["clarke_Y_r"] * f + mx_prime,
             N_v=c["clarke_N_v"] * f, N_r=c["clarke_N_r"] * f,
             m_y=-c["clarke_Y_vdot"] * f, J_z=-c["clarke_N_rdot"] * f)
    return c


def soding_surge_added_mass(L, volume, mass):
    """Surge added mass m_x (kg) = m / (pi sqrt(L^3 / V) - 14) (Soding 1982, Brix 1993).

    L in m, displaced volume V in m3, mass in kg. Valid for ship-like L^3/V (the denominator
    is positive for L^3/V > 19.9, i.e. any real hull).
    """
    return mass / (math.pi * ca.sqrt(L**3 / volume) - 14.0)


def clarke_added_masses(L, B, d, Cb, volume, rho, n_hulls=1, hull_spacing=0.0):
    """Added masses m'_x, m'_y, J'_z in the MMG system ((rho/2) L^2 d, (rho/2) L^4 d).

    m_x from Soding's formula (`soding_surge_added_mass`), m_y and J_z from Clarke et al.
    1983 (`clarke_derivatives`). For n_hulls identical demihulls (B = demihull beam, volume =
    the ship's total) each hull gets its share of the volume and the results are summed; a
    demihull at a lateral offset y moves in surge when the ship yaws, which adds m_x,hull y^2
    to J_z (hull_spacing = centreline-to-centreline distance, m, for n_hulls = 2). Hull
    interaction is neglected (an assumption). Returns a dict m_x, m_y, J_z.
    """
    n = n_hulls
    v_h = volume / n
    q_m, q_j = 0.5 * rho * L**2 * d, 0.5 * rho * L**4 * d
    mx_h = soding_surge_added_mass(L, v_h, rho * v_h)
    c = clarke_derivatives(L, B, d, Cb)
    offset2 = (0.5 * hull_spacing) ** 2 if n == 2 else 0.0
    return {"m_x": n * mx_h / q_m, "m_y": n * c["m_y"],
            "J_z": n * (c["J_z"] + mx_h * offset2 / q_j)}


# -- resistance ---------------------------------------------------------------------------

def ittc57_cf(Re):
    """ITTC 1957 model-ship correlation line C_F = 0.075 / (log10 Re - 2)^2."""
    return 0.075 / (ca.log10(Re) - 2.0) ** 2


def wetted_surface_mumford(L, d, volume):
    """Denny-Mumford wetted-surface approximation S = 1.7 L d + V / d (m2) for one hull."""
    return 1.7 * L * d + volume / d


def ittc_resistance(U, L, S, rho=1025.0, nu=NU_SEA, form_factor=0.0, C_R=0.0, C_A=0.0,
                    Re_min=1e5, U_eps=1e-3):
    """Calm-water resistance R (N) = (rho/2) S U|U| ((1 + k) C_F(Re) + C_R + C_A).

    C_F from the ITTC 1957 line at Re = |U| L / nu, k = `form_factor` (the ITTC form-factor
    method), C_R a residuary (wave) coefficient and C_A a correlation allowance, all supplied
    by the caller (this is the minimal friction-line estimate; wave resistance is not
    predicted here). Odd in U, so it opposes the motion astern; U|U| is smoothed as
    U * U tanh(U/U_eps) and Re is floored smoothly at Re_min (C_F would diverge at Re = 100):
    Re_eff = sqrt(Re^2 + Re_min^2), which changes C_F by less than 1e-6 relative for
    Re > 1e8 and keeps the expression finite at rest. Units: U m/s, L m, S m2, rho kg/m3,
    nu m2/s.
    """
    Re = ca.sqrt((U * L / nu) ** 2 + Re_min**2)
    C_T = (1.0 + form_factor) * ittc57_cf(Re) + C_R + C_A
    return 0.5 * rho * S * C_T * U * smooth_abs(U, U_eps)


# -- speed-dependent derivatives -------------------------------------------------------------

def speed_dependent_parameters(name, bound=20.0):
    """The two Parameters `NAME_fn1`, `NAME_fn2` (per unit Fn, per unit Fn^2) that make the
    parameter NAME a function of the Froude number in `speed_dependent`. Nominal 0: the
    derivative does not change with speed until a fit says otherwise."""
    src = ("assumed: nominal 0 (speed-independent); seed 000 Sec. 6 amends the derivatives "
           "with speed but its formulas were lost, so a fit adjusts this")
    return [
        Parameter(f"{name}_fn1", 0.0, "-", -bound, bound, src,
                  f"relative change of {name} per unit (Fn - Fn_ref)"),
        Parameter(f"{name}_fn2", 0.0, "-", -bound * 10.0, bound * 10.0, src,
                  f"relative change of {name} per unit (Fn - Fn_ref)^2"),
    ]


def speed_dependent(ctx, name, fn_ref, g=G, form="polynomial"):
    """The parameter NAME as a smooth function of the instantaneous Froude number (SX):

        NAME(Fn) = NAME (1 + NAME_fn1 (Fn - Fn_ref) + NAME_fn2 (Fn - Fn_ref)^2),

    or, with form="exponential", NAME exp(NAME_fn1 (Fn - Fn_ref) + NAME_fn2 (Fn - Fn_ref)^2),
    the same to first order about Fn_ref but never of the other sign (`speed_factor`),

    Fn = U / sqrt(g L) with U = ctx.vars["U"] (the regularised speed through the water, from
    shipident.models.ship.flow) and L = ctx.const["L"]. The form is relative (multiplicative), so
    NAME keeps its meaning as the value at Fn_ref (the approach Froude number, say) and the
    coefficients are dimensionless fractions per unit Fn; it equals NAME exactly at
    Fn = Fn_ref. Requires the parameters of `speed_dependent_parameters(name)`.
    """
    p = ctx.p
    Fn = ctx.vars["U"] / math.sqrt(g * ctx.const["L"])
    return p[name] * speed_factor(p[name + "_fn1"], p[name + "_fn2"], Fn, fn_ref, form)


#: The forms of `speed_factor`.
SPEED_FORMS = ("polynomial", "exponential")


def speed_factor(fn1, fn2, Fn, fn_ref, form="polynomial"):
    """The factor by which `speed_dependent` multiplies a derivative at Froude number Fn
    (floats, numpy arrays or SX): 1 + q for form "polynomial", exp(q) for "exponential",
    q = fn1 (Fn - Fn_ref) + fn2 (Fn - Fn_ref)^2. The polynomial can change sign away from
    Fn_ref (a fit to the seed 000 catamaran reversed N_v and N_r over the trials' speeds with
    it); the exponential cannot."""
    dF = Fn - fn_ref
    q = fn1 * dF + fn2 * dF**2
    if form == "polynomial":
        return 1.0 + q
    if form == "exponential":
        return ca.exp(q) if isinstance(q, (ca.SX, ca.MX, ca.DM)) else np.exp(q)
    raise ValueError(f"speed_factor: form must be one of {SPEED_FORMS}, got {form!r}")


# -- hull component ---------------------------------------------------------------------------

KIJIMA_HULL_PARAMS = ("R_0", "X_vv", "X_vr", "X_rr") + KIJIMA_LATERAL


class KijimaHull(Component):
    """Hull forces in Kijima's (1990) form, v-form of `kijima_derivatives`, with MMG surge:

        X_H = (rho/2) L d U^2 (-R'_0 + X'_vv v'^2 + X'_vr v' r' + X'_rr r'^2)
        Y_H = (rho/2) L d U^2 (Y'_v v' + Y'_r r' + Y'_vv v'|v'| + Y'_rr r'|r'|
                               + Y'_vvr v'^2 r' + Y'_vrr v' r'^2)
        N_H = (rho/2) L^2 d U^2 (the same pattern with N)

    Multiplied out with v' = v/U, r' = rL/U so that U^2 v'|v'| = v|v|, U^2 v'^2 r' = v^2 rL/U,
    ...: finite at rest with the regularised U of shipident.models.ship.flow. |x| is smoothed as
    x tanh(x/U_eps) (shipident.models.mmg.smooth_abs, width U_eps m/s; equal to |x| within 1e-4
    relative for |x| > 5 U_eps). The resistance is -(rho/2) L d R'_0 U^2 u/sqrt(u^2 + U_eps^2),
    as in shipident.models.mmg.MmgHull (odd in u). Kijima's paper gives the lateral terms; the surge
    terms X'_vv, X'_vr, X'_rr are the MMG ones and must come from elsewhere (a parameter set
    says where). Velocities are relative to the water.

    `speed_dependent`: names (any of `requires`) that vary with the Froude number by
    `speed_dependent(ctx, name, fn_ref)`; their `_fn1`, `_fn2` parameters are then required
    too. Publishes X_H, Y_H, N_H and Fn.
    """

    name = "hull"

    def __init__(self, speed_dependent=(), fn_ref=None):
        unknown = sorted(set(speed_dependent) - set(KIJIMA_HULL_PARAMS))
        if unknown:
            raise ValueError(f"KijimaHull: no such parameters to make speed dependent: {unknown}")
        if speed_dependent and fn_ref is None:
            raise ValueError("KijimaHull: speed-dependent parameters need fn_ref")
        self.speed_dependent = tuple(speed_dependent)
        self.fn_ref = fn_ref
        extra = [f"{n}_fn{i}" for n in self.speed_dependent for i in (1, 2)]
        self.requires = KIJIMA_HULL_PARAMS + tuple(extra)

    def _coef(self, ctx, name):
        if name in self.speed_dependent:
            return speed_dependent(ctx, name, self.fn_ref)
        return ctx.p[name]

    def forces(self, ctx):
        c, v = ctx.const, ctx.vars
        L, d, rho, eps = c["L"], c["d"], c["rho"], c["U_eps"]
        u, w, U = v["u_r"], v["v_r"], v["U"]
        rL = ctx.x["r"] * L
        q = 0.5 * rho * L * d
        k = lambda name: self._coef(ctx, name)  # noqa: E731
        sgn_u = u / ca.sqrt(u**2 + eps**2)
        X_H = q * (-k("R_0") * v["U2"] * sgn_u + k("X_vv") * w**2 + k("X_vr") * w * rL
                   + k("X_rr") * rL**2)

        def lateral(s):
            return (k(s + "_v") * w * U + k(s + "_r") * rL * U
                    + k(s + "_vv") * w * smooth_abs(w, eps)
                    + k(s + "_rr") * rL * smooth_abs(rL, eps)
                    + (k(s + "_vvr") * w**2 * rL + k(s + "_vrr") * w * rL**2) / U)

        Y_H = q * lateral("Y")
        N_H = q * L * lateral("N")
        ctx.publish(X_H=X_H, Y_H=Y_H, N_H=N_H, Fn=U / math.sqrt(G * L))
        return X_H, Y_H, N_H


def kijima_parameters(L, B, d, Cb, mass, rho, mx_prime=0.0, trim=0.0, n_hulls=1, where=""):
    """Parameters (KIJIMA_LATERAL names) with Kijima's values for a ship, each naming its
    source; `where` says which particulars were used (e.g. 'trialdata/catamaran.yaml
    Lpp_m, B_demi_m, T_m, displacement_t'). Bounds keep the damping signs: Y_v <= 0,
    N_r <= 0."""
    m_prime = mass / (0.5 * rho * L**2 * d)
    vals = kijima_derivatives(L, B, d, Cb, m_prime, mx_prime, trim, n_hulls)
    hull = "" if n_hulls == 1 else (f"; {n_hulls} demihulls summed without interaction "
                                    "(assumed; slender demihulls lie outside Kijima's "
                                    "merchant-ship database)")
    src = f"{KIJIMA}; from {where or 'the particulars'}{hull}"
    bounds = {"Y_v": (None, 0.0), "N_r": (None, 0.0)}
    out = []
    for key in KIJIMA_LATERAL:
        lo, hi = bounds.get(key, (None, None))
        out.append(Parameter(key, float(vals[key]), "-", lo, hi, src,
                             f"hull derivative {key}' (Kijima 1990 form)"))
    return out


# -- cross-flow drag (added for the seed 000 catamaran) -----------------------------------------

HOERNER = ("Hoerner, S.F. (1965) Fluid-dynamic drag, ch. 3, 2-D cross-flow drag of ship-like "
           "sections against half-beam/draught; curve as digitised by Leite, Aranha, Umeda & "
           "de Conti (1998), Current forces in tankers and bifurcation of equilibrium of turret "
           "systems, Appl. Ocean Res. 20:145-156, and used for the cross-flow drag integral of "
           "Fossen (2021), Handbook of marine craft hydrodynamics and motion control, 2nd ed., "
           "Sec. 6.4 (MSS Hoerner.m, crossFlowDrag.m)")

#: Hoerner's 2-D cross-flow drag coefficient against B/(2T) (HOERNER's digitisation).
HOERNER_CURVE = (
    (0.0109, 1.9661), (0.1766, 1.9657), (0.3530, 1.8976), (0.4519, 1.7872), (0.4728, 1.5837),
    (0.4929, 1.2786), (0.4933, 1.2108), (0.5585, 1.0836), (0.6464, 0.9986), (0.8336, 0.8796),
    (0.9880, 0.8284), (1.3081, 0.7599), (1.6392, 0.6914), (1.8600, 0.6571), (2.3129, 0.6307),
    (2.6000, 0.5962), (3.0088, 0.5868), (3.4508, 0.5859), (3.7379, 0.5599), (4.0031, 0.5593),
)


def hoerner_cross_flow_cd(B, T):
    """Hoerner's 2-D cross-flow drag coefficient C_D (based on the draught T) of a ship section
    of beam B (m) and draught T (m), linearly interpolated in B/(2T) on HOERNER_CURVE and held
    constant outside it (HOERNER). Plain floats."""
    x = B / (2.0 * T)
    pts = HOERNER_CURVE
    if x <= pts[0][0]:
        return pts[0][1]
    for i in range(1, len(pts)):
        (x0, c0), (x1, c1) = pts[i - 1], pts[i]
        if x <= x1:
            return c0 + (c1 - c0) * (x - x0) / (x1 - x0)
    return pts[-1][1]


def cross_flow_integrals(v, r, L, eps, n_strips=20):
    """The strip sums of the cross-flow drag integrals over a hull of length L (m), midship at
    x = 0 (Fossen 2021 Sec. 6.4):

        I_Y = int_{-L/2}^{L/2} (v + x r) |v + x r| dx,   I_N = int x (v + x r) |v + x r| dx

    by the midpoint rule on n_strips equal strips, |.| smoothed as shipident.models.mmg.smooth_abs
    with width eps (m/s). v in m/s, r in rad/s (SX or floats); returns (I_Y in m3/s2, I_N in m4/s2).
    For pure sway I_Y = v|v| L exactly; for pure yaw I_N = r|r| L^4/32, which the strips give
    0.5 % low at 20 strips (0.1 % at 40)."""
    dx = L / n_strips
    I_Y, I_N = 0, 0
    for i in range(n_strips):
        x = -0.5 * L + (i + 0.5) * dx
        w = v + x * r
        f = w * smooth_abs(w, eps) * dx
        I_Y, I_N = I_Y + f, I_N + x * f
    return I_Y, I_N
