"""Environment force components for `shipident.models.ship.Ship`: wind, mean wave drift, shallow water.

The uniform current needs no component: `shipident.models.ship.flow` already writes the hydrodynamic
forces on the water-relative velocities. What is here reads the other environment inputs
(`ctx.e`, shipident.models.ship.ENV) and declares them in `env_inputs`:

* `IsherwoodWind`: wind forces from the regression of Isherwood (1972), with the 10 deg tables
  turned into a smooth trigonometric interpolant of the apparent wind angle.
* `WaveDrift`: the mean (second-order) drift force and moment in regular waves, from the
  wall-sided short-wave formula on a polygonal waterline, a draught (reflection) factor and an
  assumed motion-induced peak in lambda/L.
* `ShallowWaterHull`: the MMG hull of shipident.models.mmg with its derivatives multiplied by
  `shallow_water_factors(T/h)`; `shallow_water_validity` flags conditions outside the range
  the corrections are meant for; `lackenby_resistance_factor` is Lackenby's (1963)
  shallow-water resistance correction for resistance models outside the MMG hull.

Conventions (../shared/CONTRACT.md): ship axes at midship, X forward, Y to starboard, N positive
turning the bow to starboard. Wind and wave directions are where they come FROM, in rad,
clockwise from the initial heading (pi/2 = from starboard); relative to the bow that is
`dir - psi`. depth in m, <= 0 meaning deep water.

Calm, deep water is exact: with wind_speed = wave_height = 0 and depth <= 0 every force here is
exactly 0.0 and every shallow-water multiplier exactly 1.0, so a ship built with these
components computes the same right-hand side, to the bit, as one built without them
(tests/test_environment.py::test_calm_deep_water_is_bit_identical). No `if_else` anywhere; the
few switches are smooth and their widths are documented where they are defined.

Units: SI; angles in rad; forces in N, moments in N m.
"""

import math

import casadi as ca
import numpy as np

from .mmg import MmgHull
from .parameters import Parameter
from .ship import Component

G = 9.81  # m/s2, gravity (the same value shipident.models.mmg uses)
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


# ------------------------------------------------------------------------------------------
# Mean wave drift in regular waves
# ------------------------------------------------------------------------------------------

#: Reflection (draught) factor: |R|^2 of a fixed thin vertical barrier of draught T in deep
#: water, Ursell (1947, Proc. Camb. Phil. Soc. 43:374-382): |R|^2 = pi^2 I_1^2(kT) /
#: (pi^2 I_1^2(kT) + K_1^2(kT)), the same expression as the draught correction alpha_T of
#: Fujii & Takahashi (1975) used in short-wave added-resistance formulas. Replaced here by the
#: smooth closed form 1 / (1 + a (kT)^-p), minimax-fitted (in this project) to the Bessel form
#: over 0.005 <= kT <= 8: max |error| 0.011 (tests/test_environment.py checks it against
#: scipy's Bessel functions). Beyond kT = 8 both are 1 within 4e-6.
URSELL_FIT_A, URSELL_FIT_P = 0.1247, 5.1188
#: Width (in c, the cosine of the angle between a segment's inward normal and the direction
#: the waves travel) of the smooth illuminated/shadow switch: c^2 (1 + tanh(c / eps)) / 2 is
#: c^2 on the illuminated side and 0 in the shadow within 1e-4 c^2 for |c| >= 0.1 (6 deg off
#: parallel) and 1e-11 c^2 for |c| >= 0.25, and exactly 0 at c = 0 (a face parallel to the waves
#: gets nothing). The switch sits where c^2 is already small, so the force stays smooth.
ILLUMINATION_EPS = 0.02
#: Regularisation of the wave length, lambda -> sqrt(lambda^2 + (1e-3 L)^2): k stays finite
#: when the inputs hold no waves (wave_length = 0); shorter waves than L/1000 are not modelled.
LAMBDA_EPS_L = 1e-3


def ursell_reflection(kT):
    """Fraction of the incident wave energy reflected by a ship side of draught T, as a function
    of kT (wave number times draught): the smooth fit URSELL_FIT_A/P to Ursell's |R|^2. 0 for
    long waves, 1 for short ones. SX or float; kT must be > 0."""
    return 1.0 / (1.0 + URSELL_FIT_A * kT ** (-URSELL_FIT_P))


def _waterline_segments(L, B, bow, stern, transom):
    """Straight segments (length, n_x, n_y, x, y) of a symmetric polygonal waterline: a bow
    wedge over `bow` L, parallel sides, a stern taper over `stern` L down to a transom of
    breadth `transom` B. (n_x, n_y): outward unit normal; (x, y): midpoint, from midship."""
    b = 0.5 * B
    xb, xs = 0.5 * L - bow * L, -0.5 * L + stern * L
    lf = ca.sqrt((bow * L) ** 2 + b**2)
    la = ca.sqrt((stern * L) ** 2 + ((1 - transom) * b) ** 2)
    ls = xb - xs
    segs = []
    for side in (1.0, -1.0):
        segs.append((lf, b / lf, side * bow * L / lf, 0.5 * (0.5 * L + xb), side * 0.5 * b))
        segs.append((ls, 0.0, side, 0.5 * (xb + xs), side * b))
        segs.append((la, -(1 - transom) * b / la, side * stern * L / la, 0.5 * (xs - 0.5 * L),
                     side * 0.5 * (1 + transom) * b))
    segs.append((transom * B, -1.0, 0.0, -0.5 * L, 0.0))
    return segs


def wave_drift(H, wave_length, alpha, *, L, B, T, rho, bow, stern, transom, C_motion,
               lambda_peak, peak_width):
    """Mean drift force and moment (X, Y, N) in regular waves of height H (m), length
    wave_length (m), coming from `alpha` (rad) off the bow (0 head seas, pi/2 from starboard).

    Short-wave limit (reflection from a wall-sided hull; Faltinsen, Minsaas, Liapis & Skjordal
    1980, Proc. 13th Symp. Naval Hydrodynamics, and Faltinsen 1990, Sea Loads on Ships and
    Offshore Structures, Ch. 5): each illuminated element dl of the waterline gets the mean
    force (1/2) rho g A^2 sin^2(theta) (-n) dl, A = H/2, theta the angle between the waterline
    and the direction the waves travel, n the outward normal. On the polygon of
    `_waterline_segments` sin^2(theta) = c^2 with c = -n.k (k the travel direction), so

        F = -(1/2) rho g A^2 sum_i l_i n_i c_i^2 s(c_i),  N = sum_i (x_i F_y,i - y_i F_x,i),

    s a smooth illuminated/shadow switch (ILLUMINATION_EPS). A wedge bow of half-angle psi_e in
    head seas gives X = -(1/2) rho g A^2 B sin^2(psi_e); a box gives -(1/2) rho g A^2 B head on
    and Y = -(1/2) rho g A^2 L in beam seas from starboard.

    Wave-length dependence (multiplies F and N):
        f = |R|^2(kT) + C_motion exp(-((lambda/L - lambda_peak) / peak_width)^2),
    |R|^2 the reflected energy fraction (`ursell_reflection`, deep water k = 2 pi / lambda): the
    short-wave formula only holds for the part of the wave that the draught reflects. The second
    term is an ASSUMED stand-in for the motion-induced (radiation) drift, which peaks near
    lambda/L ~ 1 where heave and pitch resonate: a Gaussian bump whose height, position and width
    are Parameters for a fit, given the same direction dependence as the reflection part.
    Forward speed, encounter frequency and shallow-water dispersion are not modelled.

    bow, stern, transom: fractions of L, L and B (see `_waterline_segments`). SX or floats.
    """
    amp2 = 0.25 * H**2
    q = 0.5 * rho * G * amp2
    kx, ky = -ca.cos(alpha), -ca.sin(alpha)
    X = Y = N = 0.0
    for length, nx, ny, xm, ym in _waterline_segments(L, B, bow, stern, transom):
        c = -(nx * kx + ny * ky)
        w = length * c**2 * 0.5 * (1 + ca.tanh(c / ILLUMINATION_EPS))
        fx, fy = -w * nx, -w * ny
        X, Y, N = X + fx, Y + fy, N + xm * fy - ym * fx
    lam = ca.sqrt(wave_length**2 + (LAMBDA_EPS_L * L) ** 2)
    kT = 2 * math.pi * T / lam
    shape = ursell_reflection(kT) + C_motion * ca.exp(-((lam / L - lambda_peak) / peak_width) ** 2)
    scale = q * shape
    return scale * X, scale * Y, scale * N


WAVE_PARAMS = ("wave_bow", "wave_stern", "wave_transom", "wave_C_motion", "wave_lambda_peak",
               "wave_peak_width")


def wave_parameters(*, bow=0.15, stern=0.20, transom=0.4, C_motion=2.0, lambda_peak=1.1,
                    peak_width=0.3, source=None):
    """The Parameters `WaveDrift` reads. Defaults are ASSUMED (no wave data for the seed ships):
      bow 0.15 L: the bow wedge length (the ITTC L_BWL, bow to 95 % of the maximum breadth, is
        about 0.1-0.15 L on full ships and up to 0.25 L on fine ones);
      stern 0.20 L, transom 0.4 B: a moderate stern taper;
      C_motion 2.0, lambda_peak 1.1, peak_width 0.3: a motion-induced peak at lambda/L = 1.1
        (heave/pitch resonance of a conventional ship at moderate speed) twice the short-wave
        value, of the order seen in head-sea added-resistance curves; not from data.
    `source` replaces the 'assumed' text when the caller has real values."""
    def src(why):
        return source or f"assumed: {why}"

    P = Parameter
    return [
        P("wave_bow", bow, "-", 0.01, 0.5, src("bow wedge 0.15 L, between full (~0.1) and fine "
                                               "(~0.25) waterlines"),
          "length of the bow wedge of the drift waterline, fraction of L"),
        P("wave_stern", stern, "-", 0.01, 0.5, src("stern taper over 0.2 L"),
          "length of the stern taper of the drift waterline, fraction of L"),
        P("wave_transom", transom, "-", 0.0, 1.0, src("transom 0.4 B"),
          "transom breadth of the drift waterline, fraction of B"),
        P("wave_C_motion", C_motion, "-", 0.0, None,
          src("motion-induced peak twice the short-wave drift; order of magnitude only"),
          "height of the motion-induced drift peak relative to the short-wave drift"),
        P("wave_lambda_peak", lambda_peak, "-", 0.1, 5.0,
          src("heave/pitch resonance near lambda/L = 1.1"),
          "lambda/L of the motion-induced drift peak"),
        P("wave_peak_width", peak_width, "-", 0.01, 5.0, src("peak width 0.3 in lambda/L"),
          "width (in lambda/L) of the motion-induced drift peak"),
    ]


class WaveDrift(Component):
    """Mean wave drift force and moment in regular waves (`wave_drift`).

    Reads wave_height (m), wave_length (m), wave_dir (rad, where the waves come from, clockwise
    from the initial heading); the direction off the bow is wave_dir - psi, so the drift turns
    with the ship. Zero wave height gives exactly zero. Parameters: WAVE_PARAMS
    (`wave_parameters`); constructor constant B (m); L, d (draught) and rho from ctx.const.
    Publishes X_wave, Y_wave, N_wave (N, N m).
    """

    name = "waves"
    requires = WAVE_PARAMS
    env_inputs = ("wave_height", "wave_length", "wave_dir")

    def __init__(self, *, B):
        if not (isinstance(B, (int, float)) and math.isfinite(B) and B > 0):
            raise ValueError(f"WaveDrift: B must be a positive number, got {B!r}")
        self.B = float(B)

    def forces(self, ctx):
        e, p, c = ctx.e, ctx.p, ctx.const
        X, Y, N = wave_drift(e["wave_height"], e["wave_length"], e["wave_dir"] - ctx.x["psi"],
                             L=c["L"], B=self.B, T=c["d"], rho=c["rho"], bow=p["wave_bow"],
                             stern=p["wave_stern"], transom=p["wave_transom"],
                             C_motion=p["wave_C_motion"], lambda_peak=p["wave_lambda_peak"],
                             peak_width=p["wave_peak_width"])
        ctx.publish(X_wave=X, Y_wave=Y, N_wave=N)
        return X, Y, N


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
    such as shipident.models.inland (seed 002 names Lackenby for its shallow-water resistance).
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


#: The multipliers ShallowWaterHull applies to the MMG hull parameters (shipident.models.mmg.HULL_PARAMS).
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
