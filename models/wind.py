"""Wind force component for `shipident.models.ship.Ship`: `IsherwoodWind`, wind forces from
the regression of Isherwood (1972), with the 10 deg tables turned into a smooth
trigonometric interpolant of the apparent wind angle.

The uniform current needs no component: `shipident.models.ship.flow` already writes the
hydrodynamic forces on the water-relative velocities. The environment components read the
other environment inputs (`ctx.e`, shipident.models.ship.ENV) and declare them in `env_inputs`:
wind (`shipident.models.wind`), mean wave drift (`shipident.models.waves`) and shallow water
(`shipident.models.shallow_water`).

Conventions (those of `shipident.models.ship`): ship axes at midship, X forward, Y to
starboard, N positive turning the bow to starboard. Wind and wave directions are where they
come FROM, in rad, clockwise from the initial heading (pi/2 = from starboard); relative to the
bow that is `dir - psi`. depth in m, <= 0 meaning deep water.

Calm, deep water is exact: with wind_speed = wave_height = 0 and depth <= 0 every force of the
environment components is exactly 0.0 and every shallow-water multiplier exactly 1.0, so a ship
built with them computes the same right-hand side, to the bit, as one built without them
(tests/test_environment.py::test_calm_deep_water_is_bit_identical). No `if_else` anywhere; the
few switches are smooth and their widths are documented where they are defined.

Units: SI; angles in rad; forces in N, moments in N m.
"""

import math

import casadi as ca
import numpy as np

from .parameters import Parameter
from .ship import Component

RHO_AIR = 1.225  # kg/m3, ISO standard atmosphere at sea level, 15 deg C
#: m/s, regularisation of the apparent wind direction at rest (see IsherwoodWind): a wind of
#: 1 cm/s is no wind for any ship, and the error it causes falls off as (WIND_V_EPS/V)^2.
WIND_V_EPS = 0.01

# ------------------------------------------------------------------------------------------
# Wind: Isherwood (1972)
# ------------------------------------------------------------------------------------------

#: Isherwood, R.M. (1972) Wind resistance of merchant ships. Trans. RINA 115:327-338,
#: regression tables of C_X (A_0..A_6), C_Y (B_0..B_6) and C_N (C_0..C_5) at 0, 10, ..., 180 deg
#: of apparent wind angle off the bow (0 = head wind). Values as transcribed in two public codes
#: that agree digit for digit: T.I. Fossen's MSS toolbox (GNC/isherwood72.m, cybergalactic/MSS)
#: and an independent Python transcription with the same table; the paper itself was not
#: available here. Isherwood's sign convention: C_X > 0 is a drag (force aft), C_Y > 0 a force
#: to leeward, C_N > 0 a moment turning the bow to leeward.
#:   C_X = A0 + A1 2A_L/L^2 + A2 2A_F/B^2 + A3 L/B + A4 S/L + A5 C/L + A6 M
#:   C_Y = B0 + B1 2A_L/L^2 + B2 2A_F/B^2 + B3 L/B + B4 S/L + B5 C/L + B6 A_SS/A_L
#:   C_N = C0 + C1 2A_L/L^2 + C2 2A_F/B^2 + C3 L/B + C4 S/L + C5 C/L
#: X = C_X (rho_a/2) V^2 A_F, Y = C_Y (rho_a/2) V^2 A_L, N = C_N (rho_a/2) V^2 A_L L, with L the
#: length overall, A_F/A_L the frontal/lateral projected windage areas, A_SS the lateral area of
#: the superstructure, S the perimeter of the lateral projection without the waterline and
#: slender bodies, C the distance of the lateral-area centroid from the bow, M the number of
#: distinct groups of masts or king posts.
ISHERWOOD_CX = (
    (2.152, -5.00, 0.243, -0.164, 0.000, 0.00, 0.000),
    (1.714, -3.33, 0.145, -0.121, 0.000, 0.00, 0.000),
    (1.818, -3.97, 0.211, -0.143, 0.000, 0.00, 0.033),
    (1.965, -4.81, 0.243, -0.154, 0.000, 0.00, 0.041),
    (2.333, -5.99, 0.247, -0.190, 0.000, 0.00, 0.042),
    (1.726, -6.54, 0.189, -0.173, 0.348, 0.00, 0.048),
    (0.913, -4.68, 0.000, -0.104, 0.482, 0.00, 0.052),
    (0.457, -2.88, 0.000, -0.068, 0.346, 0.00, 0.043),
    (0.341, -0.91, 0.000, -0.031, 0.000, 0.00, 0.032),
    (0.355, 0.00, 0.000, 0.000, -0.247, 0.00, 0.018),
    (0.601, 0.00, 0.000, 0.000, -0.372, 0.00, -0.020),
    (0.651, 1.29, 0.000, 0.000, -0.582, 0.00, -0.031),
    (0.564, 2.54, 0.000, 0.000, -0.748, 0.00, -0.024),
    (-0.142, 3.58, 0.000, 0.047, -0.700, 0.00, -0.028),
    (-0.677, 3.64, 0.000, 0.069, -0.529, 0.00, -0.032),
    (-0.723, 3.14, 0.000, 0.064, -0.475, 0.00, -0.032),
    (-2.148, 2.56, 0.000, 0.081, 0.000, 1.27, -0.027),
    (-2.707, 3.97, -0.175, 0.126, 0.000, 1.81, 0.000),
    (-2.529, 3.76, -0.174, 0.128, 0.000, 1.55, 0.000),
)
ISHERWOOD_CY = (
    (0.000, 0.00, 0.000, 0.000, 0.000, 0.00, 0.00),
    (0.096, 0.22, 0.000, 0.000, 0.000, 0.00, 0.00),
    (0.176, 0.71, 0.000, 0.000, 0.000, 0.00, 0.00),
    (0.225, 1.38, 0.000, 0.023, 0.000, -0.29, 0.00),
    (0.329, 1.82, 0.000, 0.043, 0.000, -0.59, 0.00),
    (1.164, 1.26, 0.121, 0.000, -0.242, -0.95, 0.00),
    (1.163, 0.96, 0.101, 0.000, -0.177, -0.88, 0.00),
    (0.916, 0.53, 0.069, 0.000, 0.000, -0.65, 0.00),
    (0.844, 0.55, 0.082, 0.000, 0.000, -0.54, 0.00),
    (0.889, 0.00, 0.138, 0.000, 0.000, -0.66, 0.00),
    (0.799, 0.00, 0.155, 0.000, 0.000, -0.55, 0.00),
    (0.797, 0.00, 0.151, 0.000, 0.000, -0.55, 0.00),
    (0.996, 0.00, 0.184, 0.000, -0.212, -0.66, 0.34),
    (1.014, 0.00, 0.191, 0.000, -0.280, -0.69, 0.44),
    (0.784, 0.00, 0.166, 0.000, -0.209, -0.53, 0.38),
    (0.536, 0.00, 0.176, -0.029, -0.163, 0.00, 0.27),
    (0.251, 0.00, 0.106, -0.022, 0.000, 0.00, 0.00),
    (0.125, 0.00, 0.046, -0.012, 0.000, 0.00, 0.00),
    (0.000, 0.00, 0.000, 0.000, 0.000, 0.00, 0.00),
)
ISHERWOOD_CN = (
    (0.0000, 0.000, 0.0000, 0.0000, 0.0000, 0.000),
    (0.0596, 0.061, 0.0000, 0.0000, 0.0000, -0.074),
    (0.1106, 0.204, 0.0000, 0.0000, 0.0000, -0.170),
    (0.2258, 0.245, 0.0000, 0.0000, 0.0000, -0.380),
    (0.2017, 0.457, 0.0000, 0.0067, 0.0000, -0.472),
    (0.1759, 0.573, 0.0000, 0.0118, 0.0000, -0.523),
    (0.1925, 0.480, 0.0000, 0.0115, 0.0000, -0.546),
    (0.2133, 0.315, 0.0000, 0.0081, 0.0000, -0.526),
    (0.1827, 0.254, 0.0000, 0.0053, 0.0000, -0.443),
    (0.2627, 0.000, 0.0000, 0.0000, 0.0000, -0.508),
    (0.2102, 0.000, -0.0195, 0.0000, 0.0335, -0.492),
    (0.1567, 0.000, -0.0258, 0.0000, 0.0497, -0.457),
    (0.0801, 0.000, -0.0311, 0.0000, 0.0740, -0.396),
    (-0.0189, 0.000, -0.0488, 0.0101, 0.1128, -0.420),
    (0.0256, 0.000, -0.0422, 0.0100, 0.0889, -0.463),
    (0.0552, 0.000, -0.0381, 0.0109, 0.0689, -0.476),
    (0.0881, 0.000, -0.0306, 0.0091, 0.0366, -0.415),
    (0.0851, 0.000, -0.0122, 0.0025, 0.0000, -0.220),
    (0.0000, 0.000, 0.0000, 0.0000, 0.0000, 0.000),
)
ISHERWOOD_ANGLES_DEG = tuple(range(0, 181, 10))


def _trig_interpolants():
    """Fourier coefficients that interpolate each Isherwood column exactly at the 19 nodes.

    C_X is even in the angle (cosine series k = 0..18, a square 19x19 system); C_Y and C_N are
    odd, zero at 0 and 180 deg (sine series k = 1..17 through the 17 interior nodes). The
    interpolant is a trigonometric polynomial: smooth and 2 pi periodic, so it needs no switch
    at +-180 deg and its derivatives exist everywhere. Between the nodes it differs from a
    linear interpolation of the table by at most 0.053 (C_X), 0.051 (C_Y), 0.009 (C_N) for a
    laden tanker and a RoRo geometry, below the scatter of the regression itself; see
    tests/test_environment.py::test_isherwood_interpolant_stays_near_the_table.
    """
    g = np.radians(np.array(ISHERWOOD_ANGLES_DEG, dtype=float))
    kc = np.arange(19)
    ks = np.arange(1, 18)
    cx = np.linalg.solve(np.cos(np.outer(g, kc)), np.array(ISHERWOOD_CX))
    sin_interior = np.sin(np.outer(g[1:-1], ks))
    cy = np.linalg.solve(sin_interior, np.array(ISHERWOOD_CY)[1:-1])
    cn = np.linalg.solve(sin_interior, np.array(ISHERWOOD_CN)[1:-1])
    return cx, cy, cn


#: (harmonic k, table column j) coefficient matrices of the interpolants.
_FX, _FY, _FN = _trig_interpolants()


def _harmonics(c, s, n):
    """Re and Im of z^k, k = 0..n, for z = c + i s (cos k g and sin k g when |z| = 1).

    A complex-power recurrence instead of cos(k atan2(s, c)): no atan2 (undefined at rest), and
    for |z| < 1 the harmonics shrink smoothly towards zero with |z|.
    """
    re, im = [1.0], [0.0]
    for _ in range(n):
        re_k, im_k = re[-1], im[-1]
        re.append(re_k * c - im_k * s)
        im.append(re_k * s + im_k * c)
    return re, im


def _isherwood_sums(c, s, ratios, ratios_y, ratios_n):
    """Isherwood's C_X, C_Y, C_N in his convention (see ISHERWOOD_CX), from the direction
    cosines (c, s) of the apparent wind, the even C_X and the odd C_Y, C_N of the full circle.

    `ratios` are the seven C_X regressors (1, 2A_L/L^2, 2A_F/B^2, L/B, S/L, C/L, M); `ratios_y`
    the seven C_Y ones (M replaced by the C_Y term that the caller supplies), `ratios_n` the
    six C_N ones.
    """
    re, im = _harmonics(c, s, 18)
    cx = sum(float(_FX[k, j]) * re[k] * ratios[j] for k in range(19) for j in range(7)
             if _FX[k, j] != 0.0)
    cy = sum(float(_FY[k - 1, j]) * im[k] * ratios_y[j] for k in range(1, 18) for j in range(7)
             if _FY[k - 1, j] != 0.0)
    cn = sum(float(_FN[k - 1, j]) * im[k] * ratios_n[j] for k in range(1, 18) for j in range(6)
             if _FN[k - 1, j] != 0.0)
    return cx, cy, cn


def isherwood_coefficients(gamma, *, L_oa, B, A_F, A_L, A_SS, S, C, M):
    """Wind coefficients (C_X, C_Y, C_N) at apparent wind angle `gamma` (rad) in THIS project's
    convention: gamma = 0 wind from ahead, pi/2 from starboard; X = C_X (rho_a/2) V^2 A_F
    (negative in a head wind), Y = C_Y (rho_a/2) V^2 A_L (negative, to port, for wind from
    starboard), N = C_N (rho_a/2) V^2 A_L L_oa (positive turning the bow to starboard).

    Isherwood (1972) tables (ISHERWOOD_CX, _CY, _CN) with a smooth trigonometric interpolant of
    the 10 deg nodes: at the nodes the values are the regression's exactly. Isherwood's C_X is
    a drag and his C_Y, C_N act to leeward, hence the signs: C_X = -C_X^Ish(|gamma|),
    C_Y = -sign(gamma) C_Y^Ish(|gamma|), C_N = -sign(gamma) C_N^Ish(|gamma|). Lengths in m,
    areas in m2, M a count. Accepts SX or floats.
    """
    ratios = [1.0, 2 * A_L / L_oa**2, 2 * A_F / B**2, L_oa / B, S / L_oa, C / L_oa, M]
    ratios_y = ratios[:6] + [A_SS / A_L]
    cx, cy, cn = _isherwood_sums(ca.cos(gamma), ca.sin(gamma), ratios, ratios_y, ratios[:6])
    return -cx, -cy, -cn


WIND_PARAMS = ("A_F_wind", "A_L_wind", "A_SS_wind", "S_wind", "C_wind", "M_wind")


def wind_parameters(L_oa, B, *, A_F=None, A_L=None, A_SS=None, S=None, C=None, M=None,
                    source=None):
    """The Parameters `IsherwoodWind` reads, for a ship of length overall L_oa (m), beam B (m).

    Give the windage from the general arrangement where it is known (`source` then names where
    it comes from). Every value not given is ASSUMED, and says so in its source:
      A_L = 0.05 L_oa^2 and A_F = 0.5 B^2 (2A_L/L_oa^2 = 0.10, 2A_F/B^2 = 1.0): round values
        between a laden tanker (about 0.07 and 0.8) and a RoRo ferry (about 0.23 and 1.7),
        rough estimates from typical profiles, not data; the forces scale linearly with them;
      A_SS = 0.2 A_L; S = L_oa + 2 A_L/L_oa (the perimeter above water of a rectangular
        profile of the same area); C = 0.5 L_oa (centroid at mid-length); M = 1.
    """
    def entry(value, default, why):
        if value is not None:
            return float(value), source or "given by the ship builder (no source named)"
        return float(default), f"assumed: {why}"

    A_L_v, A_L_s = entry(A_L, 0.05 * L_oa**2,
                         "2 A_L/L_oa^2 = 0.10, between a laden tanker (~0.07) and a RoRo ferry "
                         "(~0.23); rough estimate, not data; Y and N scale with it")
    A_F_v, A_F_s = entry(A_F, 0.5 * B**2,
                         "2 A_F/B^2 = 1.0, between a laden tanker (~0.8) and a RoRo ferry "
                         "(~1.7); rough estimate, not data; X scales with it")
    A_SS_v, A_SS_s = entry(A_SS, 0.2 * A_L_v, "superstructure one fifth of the lateral area")
    S_v, S_s = entry(S, L_oa + 2 * A_L_v / L_oa,
                     "perimeter of a rectangular lateral profile of area A_L (waterline excluded)")
    C_v, C_s = entry(C, 0.5 * L_oa, "lateral-area centroid at mid-length")
    M_v, M_s = entry(M, 1.0, "one group of masts")
    P = Parameter
    return [
        P("A_F_wind", A_F_v, "m2", 0.0, None, A_F_s, "frontal projected windage area"),
        P("A_L_wind", A_L_v, "m2", 0.0, None, A_L_s, "lateral projected windage area"),
        P("A_SS_wind", A_SS_v, "m2", 0.0, None, A_SS_s,
          "lateral projected area of the superstructure"),
        P("S_wind", S_v, "m", 0.0, None, S_s,
          "perimeter of the lateral projection, without waterline and slender bodies"),
        P("C_wind", C_v, "m", 0.0, L_oa, C_s, "distance of the lateral-area centroid from the bow"),
        P("M_wind", M_v, "-", 0.0, None, M_s,
          "number of distinct groups of masts or king posts (Isherwood's M)"),
    ]


class IsherwoodWind(Component):
    """Wind force and moment from Isherwood (1972) on the apparent wind.

    The apparent wind is the true wind seen from the ship moving over ground: in ship axes the
    vector pointing to where it comes from is a = V_w (cos(b_w - psi), sin(b_w - psi)) + (u, v),
    V_w = wind_speed, b_w = wind_dir (from, clockwise from the initial heading), (u, v) the
    ground velocity at midship. V_A = |a|, gamma = angle of a off the bow (starboard positive).
    Forces X = (rho_a/2) V_A^2 A_F C_X(gamma), Y = (rho_a/2) V_A^2 A_L C_Y(gamma),
    N = (rho_a/2) V_A^2 A_L L_oa C_N(gamma) with `isherwood_coefficients`; the moment is taken
    about midship (Isherwood's reference is mid-length overall; the offset is not known from the
    particulars and is ignored).

    Still air: the calm-water hull model is taken to contain the air resistance of the ship's
    own motion through still air (a trial-fitted resistance does, and it is how the ITTC
    speed/power trial procedures, 7.5-04-01-01, book the wind correction: the force at the
    apparent wind minus the force in still air at the ship's speed). So this component returns
    F(a) - F(u, v): exactly zero with no wind, whatever the motion. A resistance from tank
    tests without superstructure lacks that still-air drag; it is small (for the default
    KVLCC2 windage about 1.4 % of the hull resistance at service speed) and not added here.

    Smoothness: the direction cosines are a / sqrt(|a|^2 + WIND_V_EPS^2), so the force is
    smooth through a = 0 and the harmonics need no atan2. The k-th harmonic then shrinks by
    (1 + (WIND_V_EPS/V_A)^2)^(-k/2): the coefficients are exact within 9 (WIND_V_EPS/V_A)^2,
    9e-4 at V_A = 1 m/s, 4e-6 at 15 m/s.

    Parameters: WIND_PARAMS (`wind_parameters`). Constructor constants: B (m), L_oa (m),
    rho_air (kg/m3). Publishes X_wind, Y_wind, N_wind (N, N m) and wind_apparent_speed (m/s,
    regularised: sqrt(|a|^2 + WIND_V_EPS^2), so that it stays differentiable at rest).
    """

    name = "wind"
    requires = WIND_PARAMS
    env_inputs = ("wind_speed", "wind_dir")

    def __init__(self, *, B, L_oa, rho_air=RHO_AIR):
        for what, value in (("B", B), ("L_oa", L_oa), ("rho_air", rho_air)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"IsherwoodWind: {what} must be a positive number, got {value!r}")
        self.B, self.L_oa, self.rho_air = float(B), float(L_oa), float(rho_air)

    def _force(self, ax, ay, p, eps):
        V2 = ax**2 + ay**2
        V_reg = ca.sqrt(V2 + eps**2)
        c, s = ax / V_reg, ay / V_reg
        L, B = self.L_oa, self.B
        A_F, A_L, A_SS = p["A_F_wind"], p["A_L_wind"], p["A_SS_wind"]
        ratios = [1.0, 2 * A_L / L**2, 2 * A_F / B**2, L / B, p["S_wind"] / L, p["C_wind"] / L,
                  p["M_wind"]]
        # A_L C_Y is formed as A_L (B0 + ... + B5 C/L) + B6 A_SS: no division by A_L
        ratios_y = [A_L * r for r in ratios[:6]] + [A_SS]
        cx, cyA, cn = _isherwood_sums(c, s, ratios, ratios_y, ratios[:6])
        half = 0.5 * self.rho_air * V2
        return -half * A_F * cx, -half * cyA, -half * A_L * L * cn

    def forces(self, ctx):
        x, e, p = ctx.x, ctx.e, ctx.p
        rel = e["wind_dir"] - x["psi"]
        ax = e["wind_speed"] * ca.cos(rel) + x["u"]
        ay = e["wind_speed"] * ca.sin(rel) + x["v"]
        eps = WIND_V_EPS
        X1, Y1, N1 = self._force(ax, ay, p, eps)
        X0, Y0, N0 = self._force(x["u"], x["v"], p, eps)
        X, Y, N = X1 - X0, Y1 - Y0, N1 - N0
        ctx.publish(X_wind=X, Y_wind=Y, N_wind=N,
                    wind_apparent_speed=ca.sqrt(ax**2 + ay**2 + eps**2))
        return X, Y, N
