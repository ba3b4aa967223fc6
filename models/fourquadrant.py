"""Four-quadrant propeller characteristics: Fourier series in the hydrodynamic pitch angle,
their rotation and correction to a known propeller, and thrust and torque from them.

* `FourQuadrantSeries`: four-quadrant characteristics as Fourier series in the hydrodynamic
  pitch angle beta = atan2(V_A, 0.7 pi n D) (van Lammeren, van Manen & Oosterveld 1969, Trans.
  SNAME 77; the form and B-series coefficient sets of Roddy, Hess & Faller 2006,
  NSWCCD-50-TR-2006/004):

      C_T* = sum_k A_T(k) cos(k beta) + B_T(k) sin(k beta),   C_Q* likewise,
      T = C_T* (rho/2) (V_A^2 + (0.7 pi n D)^2) pi D^2 / 4,
      Q = C_Q* (rho/2) (V_A^2 + (0.7 pi n D)^2) pi D^3 / 4,

  so that in the first quadrant K_T = C_T* (pi/8) (J^2 + (0.7 pi)^2), K_Q likewise.
* `Corrected4Q`: the correction function of seed 001 (Krueger & Haack 2004, text of Fig. 2):
  the four-quadrant B-series curves made to coincide with a known propeller's first-quadrant
  curves, the correction carried smoothly to zero outside the first quadrant.

Torques are the hydrodynamic torque the shaft must overcome, positive in the first quadrant (a
plant solves 2 pi I dn/dt = Q_engine - Q).

Smoothness (DESIGN.md, casadi issue 2669: no if_else, no branching on symbols):

* beta itself is never formed: atan2 has an undefined derivative at V_A = n = 0 (CasADi gives
  NaN there). The series is evaluated on direction cosines with a floor, c = x / r_e,
  s = V_A / r_e, x = 0.7 pi n D, r_e = sqrt(r^2 + eps^2 exp(-r^2/eps^2)), r^2 = x^2 + V_A^2,
  eps = U_eps (shipident.models.mmg.smoothing_widths), and cos(k beta), sin(k beta) from
  (c + i s)^k. r_e >= eps everywhere and r_e = r within 1e-11 relative once r > 5 eps
  (0.15 m/s for a 100 m ship), so away from rest this is the series exactly; at rest
  c = s = 0 and every harmonic but k = 0 vanishes, while the dimensional factor r^2 makes
  T = Q = 0, so thrust, torque and their derivatives are finite everywhere.
* the correction window of `Corrected4Q` is a product of tanh steps of width 0.02 (in the
  direction cosines) placed 0.1 outside the data range, so it is 1 within 1e-4 there.
"""

import math

import numpy as np

from .propmath import (
    K07,
    PI,
    R07,
    _atan,
    _cos,
    _exp,
    _sin,
    _sqrt,
    _step,
    _symbolic,
)


# ------------------------------------------------------------------------------------------
# four-quadrant characteristics
# ------------------------------------------------------------------------------------------
def _harmonic_sums(A_T, B_T, A_Q, B_Q, c, s):
    """sum_k A(k) Re (c + i s)^k + B(k) Im (c + i s)^k for thrust and torque."""
    CT = A_T[0] + 0 * c
    CQ = A_Q[0] + 0 * c
    ck, sk = c, s
    for k in range(1, len(A_T)):
        CT = CT + A_T[k] * ck + B_T[k] * sk
        CQ = CQ + A_Q[k] * ck + B_Q[k] * sk
        ck, sk = ck * c - sk * s, sk * c + ck * s
    return CT, CQ


class FourQuadrantSeries:
    """Four-quadrant characteristic as a Fourier series in the hydrodynamic pitch angle beta
    (Roddy, Hess & Faller 2006): `coefficients(c, s)` gives (C_T*, C_Q*) for c = cos beta,
    s = sin beta (direction cosines, see the module docstring for the floor at rest)."""

    def __init__(self, A_T, B_T, A_Q, B_Q, name, source):
        arrs = [np.asarray(a, dtype=float) for a in (A_T, B_T, A_Q, B_Q)]
        if len({a.shape for a in arrs}) != 1 or arrs[0].ndim != 1:
            raise ValueError(f"{name}: A_T, B_T, A_Q, B_Q must be equally long vectors")
        self.A_T, self.B_T, self.A_Q, self.B_Q = arrs
        self.name, self.source = name, source

    def coefficients(self, c, s):
        return _harmonic_sums(self.A_T, self.B_T, self.A_Q, self.B_Q, c, s)


# Roddy, Hess & Faller 2006 B4-70 P/D = 1.0, k = 0..30, columns (A_T, B_T, A_Q, B_Q) as in the
# public Modelica ShipSIM function WageningenB_4Q_Matrix. The file states no scaling. Settled by
# continuity with the first-quadrant polynomial at beta -> 0: C_T* = column / 100 and C_Q* = column
# / (-1000) give K_T(J=0) = 0.4499 and K_Q(J=0) = 0.06607 against the B4-70 P/D 1.0 polynomial's
# 0.4547 and 0.06754 (-1.1 %, -2.2 %), and K_T, K_Q within 0.01 and 0.004 of it over J 0-0.8; the
# leading terms then agree with an independent public file (MarPowSim
# thrusterInit.m: A_T(1) 0.1782 vs 0.17802, B_T(1) -0.74777 vs -0.74797, B_Q(1) -0.11081 vs
# -0.11038). The other sign of the Q columns would make the bollard torque negative, other
# powers of ten put K_T or K_Q off by 10x. tests/test_propulsors.py keeps these checks.
_RHF_B4_70 = (
    (2.6617, 0, -2.2945, 0), (17.802, -74.797, -26.989, 110.38),
    (1.3828, -1.3632, -1.8758, -0.52852), (2.7871, 10.246, -6.3552, -16.544),
    (-1.624, -1.0865, 2.1668, 1.929), (-5.3084, 4.7346, 7.653, -8.448),
    (0.1918, 1.1355, -0.56516, -0.90714), (3.8318, -0.9318, -6.2654, 3.1042),
    (-0.22892, -0.72471, 1.9211, 0.68648), (-1.8656, 2.3747, 3.3456, -4.5196),
    (0.349, 0.86208, -1.2956, -1.0928), (2.2321, 0.0070224, -3.1294, -0.044966),
    (-0.35976, -0.36422, 1.2475, 0.72404), (0.13606, 0.91758, -1.4351, -1.5284),
    (0.47192, 0.089383, -0.83201, -0.23983), (0.87235, -0.59364, 0.034868, 1.6074),
    (-0.35748, -0.070954, 0.89981, -0.66184), (0.35955, 0.48825, -1.4247, -1.2084),
    (0.52896, -0.090587, -1.1064, 0.58384), (0.21045, -0.81163, 0.27359, 1.3397),
    (-0.27057, -0.056659, 0.6759, -0.29095), (0.10509, 0.12011, -0.57328, -0.089605),
    (0.27733, -0.13042, -0.22609, 0.54988), (-0.11596, -0.48187, 0.70691, 0.14626),
    (-0.1745, 0.045412, -0.030228, -0.4838), (0.040782, -0.019469, -0.46043, 0.38709),
    (0.099247, -0.21858, 0.25629, 0.72114), (-0.3465, -0.16314, 0.76092, -0.13767),
    (-0.12357, 0.14865, 0.0026235, -0.45823), (0.063929, 0.10185, -0.19316, 0.1052),
    (0.061933, -0.16735, 0.31487, 0.27547),
)
FOURQ_B4_70 = FourQuadrantSeries(
    [r[0] / 100 for r in _RHF_B4_70], [r[1] / 100 for r in _RHF_B4_70],
    [r[2] / -1000 for r in _RHF_B4_70], [r[3] / -1000 for r in _RHF_B4_70],
    name="Wageningen B4-70 P/D=1.0 four-quadrant series",
    source=("Roddy, Hess & Faller 2006 (NSWCCD-50-TR-2006/004) B4-70 P/D 1.0, k = 0..30, as "
            "in the public Modelica ShipSIM WageningenB_4Q_Matrix; scaling C_T* = col/100, "
            "C_Q* = -col/1000 settled by continuity with the B-series polynomial "
            "(models/fourquadrant.py)"))

#: Stored directly as C_T*, C_Q* in NTNU-MCS/MarPowSim thrusterInit.m (header cites
#: Smogeli 2006; the propeller is not named; its KT0 = 0.445, KQ0 = 0.0666 match a B4-70 of
#: P/D 1.0 within 2 %). An independent transcription used only as a cross-check.
FOURQ_MARPOWSIM = FourQuadrantSeries(
    [2.5350E-02, 1.7820E-01, 1.4674E-02, 2.8054E-02, -1.6328E-02, -5.3041E-02, 6.0605E-04,
     3.6823E-02, -2.5429E-03, -1.7680E-02, 2.7331E-03, 2.1436E-02, -2.4782E-03, 1.2317E-03,
     5.0980E-03, 7.8076E-03, -3.7816E-03, 3.5353E-03, 5.3014E-03, 2.1940E-03, -2.8306E-03],
    [0, -7.4777E-01, -1.3822E-02, 1.0077E-01, -1.1318E-02, 4.7186E-02, 1.0666E-02,
     -9.0239E-03, -7.8452E-03, 2.3941E-02, 8.0787E-03, -1.4942E-04, -3.1925E-03, 9.2620E-03,
     1.5527E-03, -6.5683E-03, -6.1655E-04, 5.1033E-03, -6.0263E-04, -8.2244E-03,
     -6.3789E-04],
    [2.4645E-03, 2.6718E-02, 1.6056E-03, 6.5822E-03, -2.2497E-03, -7.8062E-03, 2.4126E-04,
     6.1475E-03, -1.6065E-03, -3.3291E-03, 1.2311E-03, 3.1123E-03, -1.2559E-03, 1.3948E-03,
     8.8397E-04, 5.0358E-05, -7.9990E-04, 1.3345E-03, 1.1928E-03, -1.3556E-04, -7.0825E-04],
    [0, -1.1081E-01, 1.5909E-04, 1.6455E-02, -2.0601E-03, 8.5343E-03, 8.7856E-04,
     -3.1327E-03, -9.6650E-04, 4.3190E-03, 1.2453E-03, 9.5986E-05, -7.9986E-04, 1.5073E-03,
     2.4595E-04, -1.6918E-03, 5.1603E-04, 1.1504E-03, -4.7976E-04, -1.4566E-03, 2.3280E-04],
    name="MarPowSim thrusterInit.m four-quadrant series",
    source="NTNU-MCS/MarPowSim Example/DrillingRigMSStoolbox/Files/thrusterInit.m")


def pitch_angle(P_D):
    """Geometric pitch angle (rad) of the blade section at 0.7 R: atan(P/D / (0.7 pi))."""
    return _atan(P_D / K07)


class Rotated:
    """A characteristic with every blade turned by dphi (rad, positive: more pitch).

    Single equivalent blade section at 0.7 R (strip theory lumped at the radius where beta is
    defined): the section force depends only on the angle of attack alpha = phi - beta, and the
    force vector (C_T*, C_Q*/0.35) is the section's lift and drag turned by beta. Turning the
    blade by dphi therefore gives, at inflow angle beta, the design section's force at
    beta - dphi turned by dphi:

        C_T*(beta) = cos(dphi) C_T*_d(beta - dphi) - sin(dphi) C_Q*_d(beta - dphi) / 0.35
        C_Q*(beta) = 0.35 sin(dphi) C_T*_d(beta - dphi) + cos(dphi) C_Q*_d(beta - dphi)

    ASSUMED: induced velocities are those of the design characteristic at the shifted angle,
    not recomputed for the new loading, so large blade-angle changes at low J overstate the
    thrust magnitude (full reverse pitch p = -1 at J = 0 gives |K_T| 1.5 times the design
    bollard K_T for a B4-70; a vortex or momentum model, as seed 001 used, would give less).
    Valid in all four quadrants under that assumption. dphi may be symbolic.
    """

    def __init__(self, base, dphi):
        self.base, self.dphi = base, dphi
        self.name = f"{getattr(base, 'name', 'characteristic')} turned"
        self.source = getattr(base, "source", "")

    def coefficients(self, c, s):
        cd, sd = _cos(self.dphi), _sin(self.dphi)
        CT, CQ = self.base.coefficients(c * cd + s * sd, s * cd - c * sd)
        return cd * CT - sd * CQ / R07, R07 * sd * CT + cd * CQ


class Corrected4Q:
    """Seed 001's correction function: a base four-quadrant characteristic made to coincide
    with a KNOWN propeller's first-quadrant curves and carried smoothly into the other quadrants.

    `known` is any first-quadrant curve with K_T(J), K_Q(J) (floats) and J_max (BSeries,
    Ka470Nozzle19A, TabulatedOpenWater, or an object of your own); with `thrust_only=True`
    only K_T is corrected (K_Q of the base kept), for a propeller known by K_T alone.

    CHOICE: an ADDITIVE correction of C_T*, C_Q* (equivalently of K_T, K_Q at fixed J inside
    the first quadrant). A ratio would blow up where the base curve crosses zero (near the zero-
    thrust J), an additive term never does. The correction dC(beta) = C*_known - C*_base is
    fitted on 0 <= beta <= beta_max = atan(J_max / (0.7 pi)) by a least-squares Chebyshev
    series of degree `degree` (16: the base series' ripples need it; the first-quadrant match
    is then within 2e-5 of K_T for the B-series and the Ka4-70 checked) in
    z = 2 sin(beta) / sin(beta_max) - 1 (400 points; the fit residual is kept in
    `fit_residual`), held at its end values outside the data range (smooth clamp), and
    multiplied by a window

        W = H((sin b + m)/e) H((sin b_max + m - sin b)/e) H((cos b - 0.3)/e),
        H(z) = (1 + tanh z)/2,  e = 0.02, m = 0.1:

    W = 1 within 1e-4 on the data range; it fades out where sin(beta) passes 0.1 +- 0.06 below
    zero (fourth quadrant, beta about -3 to -9 deg) or above sin(beta_max) (first quadrant
    past the zero-thrust J), and in the second and third quadrants (cos beta < 0.3). Outside
    the window the base curve is untouched, so a crash stop runs on the base (B-series) four-
    quadrant data, which is what seed 001 does for the three non-tested quadrants. Smooth
    everywhere; jumps are excluded by test (steps of 1e-4 rad change C* by < 1e-3).
    """

    EPS = 0.02
    MARGIN = 0.1
    C_MIN = 0.3
    CLAMP = 1.02
    CLAMP_EPS = 0.002

    def __init__(self, base, known, degree=16, thrust_only=False, name=None):
        self.base, self.known = base, known
        self.name = name or f"{getattr(known, 'name', 'known propeller')} (corrected 4Q)"
        self.source = (f"first quadrant: {getattr(known, 'source', '')}; other quadrants: "
                       f"{getattr(base, 'source', '')} (seed 001 Fig. 2 correction)")
        self.J_max = float(known.J_max)
        self.beta_max = math.atan(self.J_max / K07)
        self.s_max = math.sin(self.beta_max)
        beta = np.linspace(0.0, self.beta_max, 400)
        J = K07 * np.tan(beta)
        f = PI / 8.0 * (J**2 + K07**2)
        CT_b, CQ_b = base.coefficients(np.cos(beta), np.sin(beta))
        CT_k = np.array([float(known.K_T(j)) for j in J]) / f
        dT = CT_k - CT_b
        z = 2.0 * np.sin(beta) / self.s_max - 1.0
        cheb = np.polynomial.chebyshev
        self._pT = cheb.chebfit(z, dT, degree)
        res_T = cheb.chebval(z, self._pT) - dT
        if thrust_only:
            self._pQ = np.zeros(1)
            res_Q = np.zeros(1)
        else:
            dQ = np.array([float(known.K_Q(j)) for j in J]) / f - CQ_b
            self._pQ = cheb.chebfit(z, dQ, degree)
            res_Q = cheb.chebval(z, self._pQ) - dQ
        #: max |fit - correction| in C_T*, C_Q* on the data range
        self.fit_residual = (float(np.max(np.abs(res_T))), float(np.max(np.abs(res_Q))))

    def window(self, c, s):
        e, m = self.EPS, self.MARGIN
        return (_step((s + m) / e) * _step((self.s_max + m - s) / e)
                * _step((c - self.C_MIN) / e))

    def coefficients(self, c, s):
        CT, CQ = self.base.coefficients(c, s)
        dT, dQ = self.correction(c, s)
        return CT + dT, CQ + dQ

    def correction(self, c, s):
        """The windowed correction (dC_T*, dC_Q*) alone, added to the base's coefficients."""
        z = 2.0 * s / self.s_max - 1.0
        # Hold the series at its end values outside the data range (a smooth clamp to
        # +-1.02: |z_c - z| < 1e-4 on the data range): a Chebyshev series grows fast beyond
        # +-1, and between the data range and the window's edge the correction must stay
        # bounded, not extrapolate.
        a, d = self.CLAMP, self.CLAMP_EPS
        z = (z - 0.5 * (z - a + _sqrt((z - a) ** 2 + d**2))
             + 0.5 * (-z - a + _sqrt((z + a) ** 2 + d**2)))
        W = self.window(c, s)

        def poly(coef):
            # Clenshaw recurrence for sum_k coef_k T_k(z)
            b1 = b2 = 0 * z
            for a in coef[:0:-1]:
                b1, b2 = 2.0 * z * b1 - b2 + a, b1
            return z * b1 - b2 + coef[0]

        return W * poly(self._pT), W * poly(self._pQ)


def design_characteristic(curve, base=FOURQ_B4_70, base_P_D=1.0, degree=16,
                          thrust_only=False):
    """A full four-quadrant characteristic for a propeller known in the first quadrant.

    The base four-quadrant series (B4-70 at P/D 1.0, the only complete B-series set here) is
    first turned to the propeller's pitch angle at 0.7 R (`Rotated`, dphi = pitch_angle(P/D) -
    pitch_angle(base_P_D)), so that the other quadrants keep the shape a propeller of that
    pitch would have under the single-section assumption, then corrected to coincide with
    `curve` in the first quadrant (`Corrected4Q`). Without a P_D attribute no turning.
    """
    P_D = getattr(curve, "P_D", None)
    rotated = base if P_D is None else Rotated(base, float(pitch_angle(P_D)
                                                          - pitch_angle(base_P_D)))
    return Corrected4Q(rotated, curve, degree=degree, thrust_only=thrust_only)


def coefficients_at(char, V_A, n, D, eps, pitch=None, gain=1.0, v_c2=None):
    """(C_T*, C_Q*, V2) of a characteristic at inflow V_A (m/s), revolutions n (1/s),
    diameter D (m), with the direction-cosine floor eps (m/s); V2 = V_A^2 + (0.7 pi n D)^2.
    `pitch` (ratio to design) only for pitch-dependent characteristics.

    `v_c2` (m2/s2, optional): mean square in-plane (cross-flow) velocity at the disc. Quasi-
    steadily a blade at azimuth psi sees the tangential speed x + v_c sin(psi), x = 0.7 pi n D,
    whose mean square over a revolution is x^2 + v_c^2 / 2; the characteristic is taken at
    that rms tangential speed, x_eff = x sqrt(1 + v_c^2 / (2 (x^2 + eps^2))) (the sign of n
    kept, continuous through n = 0), which raises the dynamic pressure and lowers beta: a
    propeller in oblique flow is more loaded (the second-order effect of in-plane flow; the
    side force and the first-order azimuthal variation average out and are not modelled)."""
    x = K07 * n * D
    if v_c2 is not None:
        x = x * _sqrt(1.0 + v_c2 / (2.0 * (x**2 + eps**2)))
    V2 = x**2 + V_A**2
    # floor eps^2 exp(-V2/eps^2): r >= eps, and r = sqrt(V2) to 1e-11 once V2 > 25 eps^2
    if not _symbolic(eps) and eps == 0:
        r = _sqrt(V2)
    else:
        r = _sqrt(V2 + eps**2 * _exp(-V2 / eps**2))
    c, s = x / r, V_A / r
    if pitch is None:
        CT, CQ = char.coefficients(c, s)
    else:
        CT, CQ = char.coefficients(c, s, pitch, gain)
    return CT, CQ, V2


def thrust_torque(char, V_A, n, D, rho, eps, pitch=None, gain=1.0, v_c2=None):
    """Thrust T (N) and torque Q (N m) of a four-quadrant characteristic:
    T = C_T* (rho/2) V2 pi D^2/4, Q = C_Q* (rho/2) V2 pi D^3/4 (Roddy, Hess & Faller 2006);
    `v_c2` the mean square cross flow at the disc (see coefficients_at)."""
    CT, CQ, V2 = coefficients_at(char, V_A, n, D, eps, pitch, gain, v_c2)
    q = 0.5 * rho * V2 * PI * D**2 / 4.0
    return CT * q, CQ * q * D


def first_quadrant(char, J, pitch=None, gain=1.0):
    """K_T, K_Q of a four-quadrant characteristic at advance ratio J >= 0 (n > 0), floats or
    arrays: C* (pi/8) (J^2 + (0.7 pi)^2) at beta = atan(J / (0.7 pi))."""
    J = np.asarray(J, dtype=float)
    beta = np.arctan(J / K07)
    c, s = np.cos(beta), np.sin(beta)
    CT, CQ = char.coefficients(c, s) if pitch is None else char.coefficients(c, s, pitch, gain)
    f = PI / 8.0 * (J**2 + K07**2)
    return CT * f, CQ * f
