"""Shallow water for `shipident.models.ship.Ship`: `ShallowWaterHull`, the MMG hull of
shipident.models.mmg with its derivatives multiplied by `shallow_water_factors(T/h)`;
`shallow_water_validity` flags conditions outside the range the corrections are meant
for; `lackenby_resistance_factor` is Lackenby's (1963) shallow-water resistance
correction for resistance models outside the MMG hull.

The environment's conventions (axes, directions, depth), its calm-water exactness and its
units are those of `shipident.models.wind`, whose docstring states them once.
"""

import math

import casadi as ca

from .mmg import G, MmgHull
from .ship import Component

# ------------------------------------------------------------------------------------------
# Shallow water
# ------------------------------------------------------------------------------------------

#: depth_ratio: q = T d+ / (d+^2 + (Q_EPS T)^2), d+ = max(depth, 0). Keeps q finite for any
#: depth (it peaks at 1/(2 Q_EPS) when the depth is Q_EPS T, i.e. aground) and is T/h within
#: a relative (Q_EPS T/h)^2 = 7e-7 at h/T = 1.2.
Q_EPS = 1e-3
#: q is then saturated smoothly below Q_MAX: q / (1 + (q/Q_MAX)^Q_POW)^(1/Q_POW), so the
#: factors that grow like 1/(1 - q) stay finite aground. The saturation changes q by less than
#: 2.5e-7 (relative) for h/T >= 1.2 and by less than 1e-12 for h/T >= 1.5. Together: q = T/h
#: within 1e-6 for h/T >= 1.2.
Q_MAX, Q_POW = 0.99, 64
#: The added-mass factors grow like (q/(1-q))^0.82, whose slope is infinite at q = 0; they use
#: (r^2 + R_EPS^2)^0.41 - R_EPS^0.82 instead (exactly 0 at r = 0, smooth, within 1.3e-5 of
#: r^0.82 everywhere).
R_EPS = 1e-6
#: Validity limits checked by shallow_water_validity (assumed, see there).
H_OVER_T_MIN = 1.2
FN_H_MAX = 0.7


def depth_ratio(depth, T):
    """q = T/h, the draught over the water depth, with q = 0 EXACTLY for depth <= 0 (the ENV
    convention for deep water) and q -> 0 smoothly as the depth grows.

    Deep water is a sentinel, not a limit: the one non-smooth point, max(depth, 0) at depth = 0,
    separates "deep" from depths below the keel, and no physical run crosses it (the depth is
    held constant in a run). Every depth above the draught maps smoothly to q; see Q_EPS and
    Q_MAX for the (tiny) regularisations that keep q finite and below 1 aground.
    SX or float; depth and T in m.
    """
    d_plus = ca.fmax(depth, 0.0)
    q = T * d_plus / (d_plus**2 + (Q_EPS * T) ** 2)
    return q / (1 + (q / Q_MAX) ** Q_POW) ** (1.0 / Q_POW)


def _sinc(x):
    """sin(x)/x by its Taylor series (12 terms): exactly 1 at x = 0, and within 1 ulp of the
    closed form for |x| <= pi/2, the range used here."""
    x2 = x * x
    coeffs = [(-1) ** k / math.factorial(2 * k + 1) for k in range(12)]
    r = coeffs[-1]
    for ck in reversed(coeffs[:-1]):
        r = ck + x2 * r
    return r


def shallow_water_factors(T_over_h, *, Cb, B_over_T, L_over_T):
    """Multipliers of the deep-water MMG coefficients in water of depth h, draught T.

    The argument is q = T/h (not h/T, which is infinite in deep water): use `depth_ratio`, which
    maps depth <= 0 to q = 0 exactly. At q = 0 every multiplier is EXACTLY 1.0, so multiplying
    the deep-water coefficient by it changes nothing, bit for bit. All are smooth in q on
    [0, Q_MAX] and accept SX or floats. Cb block coefficient, B/T, L/T (L between
    perpendiculars).

    Sources. The formulas reach this project through nikpau/mmgdynamics (src/mmgdynamics/
    dynamics.py, `shallow_water_hdm`), which cites the two papers below; the papers were not
    available here, so their equation numbers are not given and the coefficients are NOT
    checked against them.
    * Furukawa, Ibaragi, Nakiri & Kijima (2016), Shallow water effects on longitudinal
      components of hydrodynamic derivatives, 4th MASHCON, Hamburg, doi:10.18451/978-3-939230-
      38-0_33 (KVLCC2 tests):
        R_0: 1 + 0.388 q^2;  X_vv: 1 + 27.7 q^2 - 70.8 q^4;  X_vr: 1 + 1.3 q^2;
        N_vvr, N_vrr: 1 + 6 q^2.5.
    * Tang et al. (2020), Ocean Eng. 196:106679, doi:10.1016/j.oceaneng.2019.106679: the
      linear derivatives of the Yoshimura-Masumoto (2012) type with the aspect ratio
      k = 2T/L replaced by k_e(n) = k / (q/2 + ((pi q/2) cot(pi q/2))^n). Here they are used as
      RATIOS of the shallow to the deep-water value of those formulas, applied to the ship's
      own derivatives (so the deep-water values stay the ship's):
        Y_v: (pi/2 k_e(2.3) + 1.4 Cb B/L) / (pi/2 k + 1.4 Cb B/L);  Y_r: k_e(0.7)/k;
        N_v: k_e(1.7)/k;  N_r: (0.54 k_e(0.7) - k_e(0.7)^2) / (0.54 k - k^2).
    * The same source gives factors for components this function does not apply itself:
        one_minus_t_P: 1 / (1 - 0.2 q + 0.7295 q^2)  (multiplies 1 - t_P)
        one_minus_w_P0: cos(1.4 Cb q)               (multiplies 1 - w_P0)
        gamma_R: 1 + 0.0161 q + 4.4222 q^2 - 4.9825 q^3
        m_y: 1 + (0.413 + 0.0320 B/T + 0.129 (B/T)^2) (q/(1-q))^0.82
        J_z: 1 + (0.413 + 0.0192 B/T + 0.00554 (B/T)^2) (q/(1-q))^0.82
      (the added-mass forms rewrite ((h/T - 1)^a + K) / (h/T - 1)^a; the 0.82 powers are
      smoothed at q = 0, see R_EPS). The same source's m_x factor,
      1 + (3.77 + 1.14 B/T - 0.233 L/T - 3.43 Cb) (q/(1-q))^1.3, is left out on purpose: its
      constant is negative for slender hulls (roro1 -0.2, herso1 -2.6), which makes the surge
      added mass negative in shallow water.
    Behaviour of the transcribed formulas (KVLCC2, h/T from 100 down to 1.2): R_0 up to 1.27,
    Y_v 1.49, N_v 1.71, N_vvr and N_vrr 4.8, m_y 6.6, J_z 2.9 at h/T = 1.2; Y_r and N_r first
    dip to about 0.91 and 0.93 near h/T = 2.5, and Y_v, N_v to 0.98 and 0.96 near h/T = 5-7,
    before they rise; X_vv changes sign near h/T = 1.53 and reaches -14 at h/T = 1.2 (a
    regression for KVLCC2: use it with care elsewhere).
    """
    q = T_over_h
    k = 2.0 / L_over_T
    x = 0.5 * math.pi * q
    xcotx = ca.cos(x) / _sinc(x)  # (pi q/2) cot(pi q/2), exactly 1 at q = 0

    def k_e(n):
        return k / (0.5 * q + xcotx**n)

    c_v = 1.4 * Cb * B_over_T / L_over_T
    k_r = k_e(0.7)
    q2 = q * q
    r = q / (1 - q)
    r082 = (r**2 + R_EPS**2) ** 0.41 - R_EPS**0.82
    f = {
        "R_0": 1 + 0.388 * q2,
        "X_vv": 1 + 27.7 * q2 - 70.8 * q2 * q2,
        "X_vr": 1 + 1.3 * q2,
        "Y_v": (0.5 * math.pi * k_e(2.3) + c_v) / (0.5 * math.pi * k + c_v),
        "Y_r": k_r / k,
        "N_v": k_e(1.7) / k,
        "N_r": (0.54 * k_r - k_r**2) / (0.54 * k - k**2),
        "N_vvr": 1 + 6 * q**2.5,
        "N_vrr": 1 + 6 * q**2.5,
        "one_minus_t_P": 1 / (1 - 0.2 * q + 0.7295 * q2),
        "one_minus_w_P0": ca.cos(1.4 * Cb * q),
        "gamma_R": 1 + 0.0161 * q + 4.4222 * q2 - 4.9825 * q2 * q,
        "m_y": 1 + (0.413 + 0.0320 * B_over_T + 0.129 * B_over_T**2) * r082,
        "J_z": 1 + (0.413 + 0.0192 * B_over_T + 0.00554 * B_over_T**2) * r082,
    }
    return f


#: Lackenby smoothing: the (A_M/h^2 - 0.05) term uses a smooth positive part of width
#: LACKENBY_WIDTH, shifted to be exactly 0 at A_M/h^2 = 0 (deep water); it differs from
#: max(A_M/h^2 - 0.05, 0) by at most 0.0045 (at the kink; 6e-4 in the speed loss) and by less
#: than 5e-4 once |A_M/h^2 - 0.05| > 0.05. The speed loss is capped
#: smoothly below LACKENBY_CAP (delta / (1 + (delta/cap)^16)^(1/16), 1e-9 relative below 0.25)
#: so that 1/(1 - delta)^2 stays finite; Fn_h^2 gets a floor of 1e-6 inside exp(-2/Fn_h^2),
#: which underflows to exactly 0 (value and slope) at rest or in deep water.
LACKENBY_WIDTH, LACKENBY_CAP = 0.01, 0.9


def lackenby_speed_loss(U, T_over_h, *, A_M, T):
    """Shallow-water speed loss dV/V at constant resistance, Lackenby (1963), The effect of
    shallow water on ship speed, The Shipbuilder and Marine Engine-Builder 70:446-450, in the
    form the ITTC speed/power trial procedures (7.5-04-01-01) quote:

        dV/V = 0.1242 (A_M/h^2 - 0.05) + 1 - sqrt(tanh(g h / V^2)),  for A_M/h^2 >= 0.05,

    A_M the midship-section area (m2), h the depth, V = U (m/s). Written in q = T/h
    (`depth_ratio`) and Fn_h^2 = U^2 q / (g T) with 1 - sqrt(tanh(1/Fn_h^2)) =
    1 - sqrt((1 - E)/(1 + E)), E = exp(-2/Fn_h^2): EXACTLY 0 for q = 0 (deep water), smooth,
    and below A_M/h^2 = 0.05, where the formula does not apply, the first term fades to 0
    instead of going negative (LACKENBY_WIDTH). SX or floats. Not used by ShallowWaterHull
    (whose resistance factor is Furukawa's); meant for resistance models of the Holtrop type
    such as shipident.models.resistance (seed 002 names Lackenby for its shallow-water resistance).
    """
    a = LACKENBY_WIDTH
    x = A_M / T**2 * T_over_h**2 - 0.05
    excess = 0.5 * (x + ca.sqrt(x**2 + a**2)) - 0.5 * (-0.05 + math.sqrt(0.05**2 + a**2))
    fn2 = U**2 * T_over_h / (G * T)
    E = ca.exp(-2.0 / (fn2 + 1e-6))
    return 0.1242 * excess + 1 - ca.sqrt((1 - E) / (1 + E))


def lackenby_resistance_factor(U, T_over_h, *, A_M, T):
    """Multiplier of a deep-water resistance R(U) proportional to U^2 that gives the
    shallow-water resistance by Lackenby's speed loss: R_h(U) = R(U / (1 - d)) = R(U)/(1 - d)^2,
    d = `lackenby_speed_loss` evaluated at U (Lackenby defines d at the deep-water speed; using
    the shallow-water one is an explicit approximation, second order in d). d is capped
    smoothly below LACKENBY_CAP. Exactly 1.0 in deep water (q = 0). SX or floats."""
    d = lackenby_speed_loss(U, T_over_h, A_M=A_M, T=T)
    d = d / (1 + (d / LACKENBY_CAP) ** 16) ** (1.0 / 16)
    return 1 / (1 - d) ** 2


#: The multipliers ShallowWaterHull applies to the MMG hull parameters
#: (shipident.models.mmg.HULL_PARAMS).
HULL_FACTORS = ("R_0", "X_vv", "X_vr", "Y_v", "Y_r", "N_v", "N_r", "N_vvr", "N_vrr")
#: The others, which ShallowWaterHull leaves in ctx.vars as "shallow_" + name.
OTHER_FACTORS = ("one_minus_t_P", "one_minus_w_P0", "gamma_R", "m_y", "J_z")


def shallow_water_validity(U, depth, T, L):
    """Whether a run at speed U (m/s) in water of depth `depth` (m) is inside the range the
    shallow-water corrections are meant for, for a ship of draught T (m) and length L (m).

    Returns {ok, deep, Fn_h, h_over_T, h_over_L, Fn, messages}: Fn_h = U / sqrt(g h) the depth
    Froude number, Fn = U / sqrt(g L). depth <= 0 is deep water: ok, Fn_h = 0, h/T = inf.
    Flags (ok False, one message each):
      depth <= T: aground;
      h/T < H_OVER_T_MIN = 1.2: below the shallowest depth the KVLCC2-type shallow-water
        captive tests behind the regressions reach (assumed limit; the sources' own ranges were
        not available here);
      Fn_h >= FN_H_MAX = 0.7: towards the critical speed Fn_h = 1 wave making, squat and
        resistance rise steeply and a quasi-steady manoeuvring model is no longer adequate
        (assumed limit of the usual subcritical range).
    Plain Python floats; ValueError for non-finite input or non-positive T or L.
    """
    vals = {"U": U, "depth": depth, "T": T, "L": L}
    for name, v in vals.items():
        try:
            vals[name] = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"shallow_water_validity: {name} must be a number, "
                             f"got {v!r}") from None
        if not math.isfinite(vals[name]):
            raise ValueError(f"shallow_water_validity: {name} must be finite, got {v!r}")
    U, depth, T, L = (abs(vals["U"]), vals["depth"], vals["T"], vals["L"])
    if T <= 0 or L <= 0:
        raise ValueError(f"shallow_water_validity: T and L must be positive, got T={T}, L={L}")
    Fn = U / math.sqrt(G * L)
    if depth <= 0:
        return {"ok": True, "deep": True, "Fn_h": 0.0, "h_over_T": math.inf,
                "h_over_L": math.inf, "Fn": Fn, "messages": []}
    h_T = depth / T
    Fn_h = U / math.sqrt(G * depth)
    messages = []
    if depth <= T:
        messages.append(f"depth {depth:g} m is not more than the draught {T:g} m: the ship "
                        "would be aground")
    elif h_T < H_OVER_T_MIN:
        messages.append(f"h/T = {h_T:.3g} is below {H_OVER_T_MIN:g}, the shallowest depth the "
                        "shallow-water corrections are meant for")
    if Fn_h >= FN_H_MAX:
        messages.append(f"depth Froude number U/sqrt(g h) = {Fn_h:.3g} is not below "
                        f"{FN_H_MAX:g}: near-critical speed, outside the quasi-steady model")
    return {"ok": not messages, "deep": False, "Fn_h": Fn_h, "h_over_T": h_T,
            "h_over_L": depth / L, "Fn": Fn, "messages": messages}


class _ParamView:
    """A Context seen with some parameters replaced; everything else (vars, aux, publish)
    is the original's, so what the wrapped component publishes lands in the ship."""

    def __init__(self, ctx, p):
        self._ctx, self.p = ctx, p

    def __getattr__(self, name):
        return getattr(self._ctx, name)


class ShallowWaterHull(Component):
    """A hull component in water of depth h: the wrapped hull's forces with those of R_0, X_vv,
    X_vr, Y_v, Y_r, N_v, N_r, N_vvr, N_vrr that it reads multiplied by
    `shallow_water_factors(T/h)`.

    `hull` defaults to shipident.models.mmg.MmgHull(); any hull component that reads these parameter
    names from ctx.p works (shipident.models.empirical.KijimaHull, an MmgHull with speed-dependent
    derivatives: the factor then scales the derivative's reference value). The wrapper takes
    the hull's name, parameters, states and controls, so it drops in where the hull was.
    q = depth_ratio(depth, d), d the draught from ctx.const; deep water (depth <= 0) multiplies
    by exactly 1.0, which leaves every hull force bit-identical to the bare hull's. The
    factors for the propeller, rudder and added masses are not applied here (they belong to
    other components; see `shallow_water_factors`): the wrapper leaves them in ctx.vars as
    shallow_one_minus_t_P, shallow_one_minus_w_P0, shallow_gamma_R, shallow_m_y, shallow_J_z
    (exactly 1.0 in deep water) for those components to multiply in. Constructor constants:
    B (m), Cb (-). Publishes what the hull does plus T_over_h and Fn_h (the depth Froude
    number U sqrt(q / (g T)) = U / sqrt(g h), 0 in deep water). Check a run with
    `shallow_water_validity` before trusting it.
    """

    def __init__(self, hull=None, *, B, Cb):
        for what, value in (("B", B), ("Cb", Cb)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"ShallowWaterHull: {what} must be a positive number, "
                                 f"got {value!r}")
        self.B, self.Cb = float(B), float(Cb)
        self.hull = MmgHull() if hull is None else hull
        self.name = self.hull.name
        self.requires = tuple(self.hull.requires)
        self.states = tuple(self.hull.states)
        self.controls = tuple(self.hull.controls)
        self.env_inputs = tuple(dict.fromkeys(tuple(self.hull.env_inputs) + ("depth",)))
        self.scaled = tuple(n for n in HULL_FACTORS if n in self.requires)
        if not self.scaled:
            raise ValueError(f"ShallowWaterHull: hull {self.hull.name!r} reads none of "
                             f"{', '.join(HULL_FACTORS)}")

    def forces(self, ctx):
        c = ctx.const
        T = c["d"]
        q = depth_ratio(ctx.e["depth"], T)
        f = shallow_water_factors(q, Cb=self.Cb, B_over_T=self.B / T, L_over_T=c["L"] / T)
        p = dict(ctx.p)
        for name in self.scaled:
            p[name] = ctx.p[name] * f[name]
        ctx.publish(T_over_h=q, Fn_h=ctx.vars["U"] * ca.sqrt(q / (G * T)))
        # for the components that run later and for the rigid body (not aux outputs)
        ctx.vars.update({f"shallow_{name}": f[name] for name in OTHER_FACTORS})
        return self.hull.forces(_ParamView(ctx, p))

    def derivatives(self, ctx):
        return self.hull.derivatives(ctx)

    def initial_values(self, ship, u0):
        return self.hull.initial_values(ship, u0)
