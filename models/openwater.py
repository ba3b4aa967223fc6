"""First-quadrant open-water models of propellers: functions of floats, numpy arrays or CasADi
SX alike, giving K_T and K_Q at advance ratio J.

* `BSeries`: Wageningen B-series K_T, K_Q polynomials of Oosterveld & van Oossanen (1975,
  "Further computer-analyzed data of the Wageningen B-screw series", Int. Shipbuilding
  Progress 22, 251-262) at Rn = 2e6, 39 K_T and 47 K_Q terms, with the paper's Reynolds-number
  correction and the validity ranges Z 2-7, A_E/A_0 0.30-1.05, P/D 0.5-1.4.
* `Ka470Nozzle19A`: the ducted Ka4-70 propeller in nozzle 19A of HERSO 1 (seed 002).
* `TabulatedOpenWater`, `pump_propeller_scenario`: a propulsor given by a K_T(J), K_Q(J) table
  (HERSO 1 case 5, an assumed characteristic: the seed has no data).

All four quadrants: `shipident.models.fourquadrant`; controllable pitch:
`shipident.models.cpp`; the shaft component: `shipident.models.propulsors.ShaftPropellers`.
"""

import math

import numpy as np
from scipy.interpolate import CubicSpline

from shipident.errors import UserError

from .propmath import (
    PI,
    _check_range,
    _zero_thrust_J,
)

# ------------------------------------------------------------------------------------------
# Wageningen B-series (first quadrant)
# ------------------------------------------------------------------------------------------
_BSERIES_SOURCE = (
    "Oosterveld & van Oossanen 1975 (ISP 22) regression at Rn = 2e6, transcribed from "
    "cybergalactic/MSS GNC/utils/WageningData.txt (commit e392b9b1); a second public "
    "transcription "
    "(Wageningen_KTKQ.m) has the same 86 values")

#: (C, s, t, u, v): K_T = sum C J^s (P/D)^t (A_E/A_0)^u Z^v
BSERIES_KT = (
    (+0.00880496, 0, 0, 0, 0), (-0.204554, 1, 0, 0, 0), (+0.166351, 0, 1, 0, 0),
    (+0.158114, 0, 2, 0, 0), (-0.147581, 2, 0, 1, 0), (-0.481497, 1, 1, 1, 0),
    (+0.415437, 0, 2, 1, 0), (+0.0144043, 0, 0, 0, 1), (-0.0530054, 2, 0, 0, 1),
    (+0.0143481, 0, 1, 0, 1), (+0.0606826, 1, 1, 0, 1), (-0.0125894, 0, 0, 1, 1),
    (+0.0109689, 1, 0, 1, 1), (-0.133698, 0, 3, 0, 0), (+0.00638407, 0, 6, 0, 0),
    (-0.00132718, 2, 6, 0, 0), (+0.168496, 3, 0, 1, 0), (-0.0507214, 0, 0, 2, 0),
    (+0.0854559, 2, 0, 2, 0), (-0.0504475, 3, 0, 2, 0), (+0.010465, 1, 6, 2, 0),
    (-0.00648272, 2, 6, 2, 0), (-0.00841728, 0, 3, 0, 1), (+0.0168424, 1, 3, 0, 1),
    (-0.00102296, 3, 3, 0, 1), (-0.0317791, 0, 3, 1, 1), (+0.018604, 1, 0, 2, 1),
    (-0.00410798, 0, 2, 2, 1), (-0.000606848, 0, 0, 0, 2), (-0.0049819, 1, 0, 0, 2),
    (+0.0025983, 2, 0, 0, 2), (-0.000560528, 3, 0, 0, 2), (-0.00163652, 1, 2, 0, 2),
    (-0.000328787, 1, 6, 0, 2), (+0.000116502, 2, 6, 0, 2), (+0.000690904, 0, 0, 1, 2),
    (+0.00421749, 0, 3, 1, 2), (+0.0000565229, 3, 6, 1, 2), (-0.00146564, 0, 3, 2, 2),
)
#: (C, s, t, u, v): K_Q = sum C J^s (P/D)^t (A_E/A_0)^u Z^v
BSERIES_KQ = (
    (+0.00379368, 0, 0, 0, 0), (+0.00886523, 2, 0, 0, 0), (-0.032241, 1, 1, 0, 0),
    (+0.00344778, 0, 2, 0, 0), (-0.0408811, 0, 1, 1, 0), (-0.108009, 1, 1, 1, 0),
    (-0.0885381, 2, 1, 1, 0), (+0.188561, 0, 2, 1, 0), (-0.00370871, 1, 0, 0, 1),
    (+0.00513696, 0, 1, 0, 1), (+0.0209449, 1, 1, 0, 1), (+0.00474319, 2, 1, 0, 1),
    (-0.00723408, 2, 0, 1, 1), (+0.00438388, 1, 1, 1, 1), (-0.0269403, 0, 2, 1, 1),
    (+0.0558082, 3, 0, 1, 0), (+0.0161886, 0, 3, 1, 0), (+0.00318086, 1, 3, 1, 0),
    (+0.015896, 0, 0, 2, 0), (+0.0471729, 1, 0, 2, 0), (+0.0196283, 3, 0, 2, 0),
    (-0.0502782, 0, 1, 2, 0), (-0.030055, 3, 1, 2, 0), (+0.0417122, 2, 2, 2, 0),
    (-0.0397722, 0, 3, 2, 0), (-0.00350024, 0, 6, 2, 0), (-0.0106854, 3, 0, 0, 1),
    (+0.00110903, 3, 3, 0, 1), (-0.000313912, 0, 6, 0, 1), (+0.0035985, 3, 0, 1, 1),
    (-0.00142121, 0, 6, 1, 1), (-0.00383637, 1, 0, 2, 1), (+0.0126803, 0, 2, 2, 1),
    (-0.00318278, 2, 3, 2, 1), (+0.00334268, 0, 6, 2, 1), (-0.00183491, 1, 1, 0, 2),
    (+0.000112451, 3, 2, 0, 2), (-0.0000297228, 3, 6, 0, 2), (+0.000269551, 1, 0, 1, 2),
    (+0.00083265, 2, 0, 1, 2), (+0.00155334, 0, 2, 1, 2), (+0.000302683, 0, 6, 1, 2),
    (-0.0001843, 0, 0, 2, 2), (-0.000425399, 0, 3, 2, 2), (+0.0000869243, 3, 3, 2, 2),
    (-0.0004659, 0, 6, 2, 2), (+0.0000554194, 1, 6, 2, 2),
)


def _poly4(terms, J, P_D, AE, Z):
    return sum(C * J**s * P_D**t * AE**u * Z**v for C, s, t, u, v in terms)


def bseries_reynolds_correction(J, P_D, AE_A0, Z, Rn):
    """(dK_T, dK_Q) to add to the Rn = 2e6 polynomials at Reynolds number Rn (Oosterveld &
    van Oossanen 1975), with x = log10(Rn) - 0.301 and Rn ABSOLUTE (Rn = c_0.75 V / nu).

    The convention is settled by the correction itself: with Rn absolute it vanishes at the
    polynomials' own Reynolds number (x = 6.0 at Rn = 2e6: |dK_Q| < 3e-5 and |dK_T| < 5e-4 for
    a B4-70 of P/D 1.0 over J 0-1, tests/test_propulsors.py), while the alternative reading
    log10(Rn/1e6) - 0.301 gives dK_Q = +0.014 there (a 20-30 % change of K_Q at the base
    Reynolds number, impossible for a correction TO 2e6 data). Birk (2019, Fundamentals of Ship
    Hydrodynamics, eqs. 47.14-47.15, as transcribed in public code) writes log10(Rn) - 0.301
    too. No published corrected numerical value was retrievable here.
    Transcriptions differ on one term: 0.0000276305 x^2 Z (A_E/A_0) J^2 is used with x^2 (the
    majority of public codes).
    """
    x = math.log10(float(Rn)) - 0.301
    AE = AE_A0
    dKT = (0.000353485 - 0.00333758 * AE * J**2 - 0.00478125 * AE * P_D * J
           + 0.000257792 * x**2 * AE * J**2 + 0.0000643192 * x * P_D**6 * J**2
           - 0.0000110636 * x**2 * P_D**6 * J**2 - 0.0000276305 * x**2 * Z * AE * J**2
           + 0.0000954 * x * Z * AE * P_D * J + 0.0000032049 * x * Z**2 * AE * P_D**3 * J)
    dKQ = (-0.000591412 + 0.00696898 * P_D - 0.0000666654 * Z * P_D**6 + 0.0160818 * AE**2
           - 0.000938091 * x * P_D - 0.00059593 * x * P_D**2 + 0.0000782099 * x**2 * P_D**2
           + 0.0000052199 * x * Z * AE * J**2 - 0.00000088528 * x**2 * Z * AE * P_D * J
           + 0.0000230171 * x * Z * P_D**6 - 0.00000184341 * x**2 * Z * P_D**6
           - 0.00400252 * x * AE**2 + 0.000220915 * x**2 * AE**2)
    return dKT, dKQ


class BSeries:
    """A Wageningen B-series propeller: Z blades, expanded area ratio A_E/A_0, pitch ratio
    P/D (at 0.7 R), first-quadrant K_T(J), K_Q(J) of Oosterveld & van Oossanen 1975.

    Rn (optional, > 2e6): Reynolds number of the blade section at 0.75 R (chord times the
    section's inflow speed over the kinematic viscosity); the paper's correction is added.
    `bseries_reynolds` estimates it. None: the Rn = 2e6 polynomials (model scale).

    UserError when Z, A_E/A_0, P/D or Rn is outside the validity range, naming the value.
    `J_max` is the advance ratio of zero thrust: the polynomials are regressions of tests up
    to there and are not used beyond it.
    """

    def __init__(self, Z, AE_A0, P_D, Rn=None, name=None):
        model = name or "Wageningen B-series propeller"
        z = _check_range("blade number Z", Z, 2, 7, model)
        if z != int(z):
            raise UserError(f"{model}: blade number Z = {Z!r} must be a whole number")
        self.Z = int(z)
        self.AE_A0 = _check_range("expanded area ratio A_E/A_0", AE_A0, 0.30, 1.05, model)
        self.P_D = _check_range("pitch ratio P/D", P_D, 0.5, 1.4, model)
        if Rn is not None:
            Rn = _check_range("Reynolds number Rn", Rn, 2e6, 1e10, model)
        self.Rn = Rn
        self.name = name or f"B{self.Z}-{round(100 * self.AE_A0)} P/D={self.P_D:g}"
        self.source = _BSERIES_SOURCE + (
            "" if Rn is None else f"; Reynolds correction of the same paper at Rn = {Rn:.3g}")
        self.J_max = _zero_thrust_J(self.K_T)

    def K_T(self, J, P_D=None):
        """Thrust coefficient T / (rho n^2 D^4) at advance ratio J (at pitch ratio P_D, the
        propeller's own unless given)."""
        pd = self.P_D if P_D is None else P_D
        k = _poly4(BSERIES_KT, J, pd, self.AE_A0, self.Z)
        if self.Rn is not None:
            k = k + bseries_reynolds_correction(J, pd, self.AE_A0, self.Z, self.Rn)[0]
        return k

    def K_Q(self, J, P_D=None):
        """Torque coefficient Q / (rho n^2 D^5) at advance ratio J."""
        pd = self.P_D if P_D is None else P_D
        k = _poly4(BSERIES_KQ, J, pd, self.AE_A0, self.Z)
        if self.Rn is not None:
            k = k + bseries_reynolds_correction(J, pd, self.AE_A0, self.Z, self.Rn)[1]
        return k


def bseries_reynolds(D, AE_A0, Z, V_A, n, nu=1.19e-6):
    """Blade-section Reynolds number at 0.75 R of a B-series propeller (D m, V_A m/s, n 1/s,
    nu m2/s): c_0.75 sqrt(V_A^2 + (0.75 pi n D)^2) / nu with the chord c_0.75 = 2.073
    (A_E/A_0) D / Z that public B-series codes use (not checked against the paper)."""
    c = 2.073 * AE_A0 * D / Z
    return c * math.sqrt(V_A**2 + (0.75 * PI * n * D) ** 2) / nu


# ------------------------------------------------------------------------------------------
# ducted Ka4-70 in nozzle 19A (first quadrant)
# ------------------------------------------------------------------------------------------
#: (C, x, y): C (P/D)^x J^y. K_T total (propeller + nozzle), K_T nozzle, K_Q.
KA470_19A_KT = ((0.030550, 0, 0), (-0.148687, 0, 1), (-0.391137, 0, 3), (-0.432612, 1, 1),
                (0.667657, 2, 0), (0.285076, 2, 2), (-0.172529, 3, 0), (-0.017283, 6, 1))
KA470_19A_KTN = ((0.076594, 0, 0), (0.075223, 0, 1), (-0.061881, 0, 2), (-0.138094, 0, 3),
                 (-0.37062, 0, 5), (0.323447, 0, 6), (-0.271337, 1, 0), (-0.687921, 1, 1),
                 (0.225189, 1, 2), (-0.081101, 1, 6), (0.666028, 2, 0), (0.734285, 2, 2),
                 (-0.202467, 3, 0), (-0.54249, 3, 2), (-0.016149, 3, 6), (0.099819, 4, 3),
                 (0.030084, 5, 1), (-0.001876, 6, 2))
KA470_19A_KQ = ((0.006735, 0, 0), (-0.016306, 0, 2), (-0.007244, 0, 4), (-0.024012, 1, 2),
                (0.005193, 2, 2), (0.046605, 3, 0), (-0.007366, 4, 0), (-0.00173, 6, 0),
                (-0.000337, 6, 1), (0.000861, 6, 2))
_KA_SOURCE = (
    "Oosterveld 1970 (Wake adapted ducted propellers, NSMB Publ. 345) polynomial form "
    "K = sum A_xy (P/D)^x J^y for the Ka 3-65, 4-55, 4-70, 5-75 series in nozzle 19A; the "
    "Ka4-70/19A coefficient VALUES are those of one unattributed public code file "
    "(class OpenWaterCurve, 8 K_T, 18 K_Tn, 10 K_Q terms), NOT checked against the primary "
    "source; only physical plausibility is tested (tests/test_propulsors.py)")


class Ka470Nozzle19A:
    """Ducted Kaplan-series propeller Ka4-70 in the accelerating nozzle 19A, P/D 0.6-1.4
    (Oosterveld 1970): K_T (propeller plus nozzle), K_T_nozzle, K_Q as polynomials in J and
    P/D, first quadrant only.

    HERSO 1 (seed 002): 'Ka4-70 19A (P/D = 1.175)', D = 1.55 m. Seed 002 Table 1 calls it a
    '5 bladed FPP', which contradicts the designation (a Ka4-70 has four blades);
    trialdata/herso1.yaml chose Z = 4 because the trials are the paper's simulations with Ka4-70
    data. This class accepts only Z = 4 and says so.

    The coefficient values are UNVERIFIED (see `source`): no citable primary table was
    retrievable. What is checked is physics: the nozzle's own thrust is positive at heavy
    loading (Oosterveld 1970, ch. 1: 'The nozzle itself produces a positive thrust') and
    negative at light loading, and the efficiency peaks below 0.7.
    """

    def __init__(self, P_D, Z=4, name=None):
        model = name or "Ka4-70 in nozzle 19A"
        if Z != 4:
            raise UserError(
                f"{model}: blade number Z = {Z!r}, but a Ka4-70 has 4 blades (seed 002 Table 1 "
                "says '5 bladed FPP' while naming the Ka4-70; trialdata/herso1.yaml uses 4)")
        self.Z, self.AE_A0 = 4, 0.70
        self.P_D = _check_range("pitch ratio P/D", P_D, 0.6, 1.4, model)
        self.name = name or f"Ka4-70/19A P/D={self.P_D:g}"
        self.source = _KA_SOURCE
        self.Rn = None
        self.J_max = _zero_thrust_J(self.K_T)

    def _k(self, terms, J, P_D):
        pd = self.P_D if P_D is None else P_D
        return sum(C * pd**x * J**y for C, x, y in terms)

    def K_T(self, J, P_D=None):
        """Total thrust coefficient (propeller plus nozzle) T / (rho n^2 D^4)."""
        return self._k(KA470_19A_KT, J, P_D)

    def K_T_nozzle(self, J, P_D=None):
        """The nozzle's share of the thrust coefficient."""
        return self._k(KA470_19A_KTN, J, P_D)

    def K_Q(self, J, P_D=None):
        """Torque coefficient Q / (rho n^2 D^5)."""
        return self._k(KA470_19A_KQ, J, P_D)


# ------------------------------------------------------------------------------------------
# tabulated first-quadrant curves
# ------------------------------------------------------------------------------------------
class TabulatedOpenWater:
    """A first-quadrant open-water curve given as a table K_T(J), K_Q(J), J ascending from 0.

    Interpolated by natural cubic splines (scipy, exact at the points, continuous second
    derivative) for evaluation at build time; inside the ship's SX right-hand side it enters
    through `Corrected4Q`, which fits a smooth polynomial to it. A CasADi 'bspline'
    interpolant would work on SX (it becomes a call node in the expression graph) but returns 0
    outside its grid (casadi 3.8), which a propeller curve must never do, so it is not used.
    `J_max` is the last tabulated J.
    """

    def __init__(self, J, K_T, K_Q, name, source):
        J, K_T, K_Q = (np.asarray(a, dtype=float) for a in (J, K_T, K_Q))
        if not (J.ndim == 1 and J.size >= 3 and J.shape == K_T.shape == K_Q.shape):
            raise UserError(f"{name}: the table needs three or more (J, K_T, K_Q) rows of "
                            "equal length")
        if J[0] != 0.0 or np.any(np.diff(J) <= 0) or not np.all(np.isfinite([J, K_T, K_Q])):
            raise UserError(f"{name}: J must start at 0 and increase, all values finite")
        self.J, self.K_T_table, self.K_Q_table = J, K_T, K_Q
        self.name, self.source, self.Rn = name, source, None
        self._kt = CubicSpline(J, K_T, bc_type="natural")
        self._kq = CubicSpline(J, K_Q, bc_type="natural")
        self.J_max = float(J[-1])

    def K_T(self, J):
        """Spline-interpolated K_T (floats or arrays, 0 <= J <= J_max)."""
        return self._kt(J)

    def K_Q(self, J):
        """Spline-interpolated K_Q."""
        return self._kq(J)


KMH = 1.0 / 3.6


def pump_propeller_scenario(original, D, n, w, v_design_kmh=(15.0, 18.0), v_high_kmh=22.0,
                            gain_bollard=0.10, loss_high=0.10):
    """HERSO 1 case 5 (seed 002): the Ship Studio pump propeller (rotor-stator), for which the
    seed has NO data. A labelled SCENARIO, every number assumed:

    The seed says it was 'designed for equal thrust and torque compared to the original
    solution in the speed range of 15-18 km/h', has 'a thrust at lower speeds greater than
    the original', and at other speeds 'the stator ... has greater losses resulting in smaller
    thrust'. Read as: K_Q equal to the original everywhere (equal torque: the engine sees the
    same load), K_T = K_T,orig (J) m(J) with m = 1 between the advance ratios of 15 and 18 km/h
    (J = v (1 - w) / (n D)), m = 1 + gain_bollard (1 - J/J_15)^3 below (+10 % at J = 0 by
    default), m = 1 - loss_high 2 x^2 / (1 + x^2), x = (J - J_18)/(J_22 - J_18), above
    (-10 % at 22 km/h by default, the top speed of the paper's straight runs; the loss
    saturates at 2 loss_high). m is continuously differentiable at the joints; the smooth fit
    of `Corrected4Q` rounds the joints by up to 4e-3 of K_T (degree 16). D (m), n (1/s, the
    revolutions the design speed range refers to: full revolutions) and w (effective wake
    fraction) map speeds to J. Tabulated every 0.025 in J up to the original's zero-thrust J,
    as a `TabulatedOpenWater`.
    """
    lo, hi = (v * KMH * (1.0 - w) / (n * D) for v in v_design_kmh)
    top = v_high_kmh * KMH * (1.0 - w) / (n * D)
    if not 0.0 < lo < hi < top < original.J_max:
        raise UserError(f"pump propeller scenario: design advance ratios {lo:.3f}-{hi:.3f} and "
                        f"{top:.3f} at {v_high_kmh:g} km/h must lie inside 0 < J < "
                        f"{original.J_max:.3f} of {original.name}")
    J = np.round(np.arange(0.0, original.J_max * 0.999, 0.025), 6)
    m = np.ones_like(J)
    m = np.where(J < lo, 1.0 + gain_bollard * (1.0 - J / lo) ** 3, m)
    x = np.maximum(J - hi, 0.0) / (top - hi)
    m = np.where(J > hi, 1.0 - loss_high * 2.0 * x**2 / (1.0 + x**2), m)
    KT = np.array([float(original.K_T(j)) for j in J]) * m
    KQ = np.array([float(original.K_Q(j)) for j in J])
    src = (f"ASSUMED scenario (seed 002 Sec. 3 Option 3 and Sec. 4 text only; no data): "
           f"{original.name} with K_T x {1 + gain_bollard:g} at J = 0, x 1 for J "
           f"{lo:.3f}-{hi:.3f} (15-18 km/h at n = {n:.3f} 1/s, D = {D:g} m, w = {w:g}), "
           f"x {1 - loss_high:g} at J = {top:.3f} ({v_high_kmh:g} km/h); K_Q unchanged")
    table = TabulatedOpenWater(J, KT, KQ, name="pump propeller scenario (HERSO 1 case 5)",
                               source=src)
    table.J_design = (lo, hi)
    table.J_high = top
    return table
