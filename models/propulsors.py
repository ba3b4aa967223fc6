"""Shaft-driven propellers in all four quadrants, controllable pitch, ducted and tabulated
propulsors, and a bow thruster, as force components for `shipident.models.ship.Ship`.

Open-water models (functions of floats, numpy arrays or CasADi SX alike):

* `BSeries`: Wageningen B-series K_T, K_Q polynomials of Oosterveld & van Oossanen (1975,
  "Further computer-analyzed data of the Wageningen B-screw series", Int. Shipbuilding
  Progress 22, 251-262) at Rn = 2e6, 39 K_T and 47 K_Q terms, with the paper's Reynolds-number
  correction and the validity ranges Z 2-7, A_E/A_0 0.30-1.05, P/D 0.5-1.4.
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
* `BladeAngleCPP`, `PitchSettings`, `BladeElementCPP`: controllable-pitch propellers (seed
  001: a CPP at reduced pitch is NOT a B-series propeller of that pitch). `BladeElementCPP`
  is seed 001's own method (blade-element momentum theory with Glauert's empirical
  corrections, curves precomputed over pitch, corrected to the known design curve); the
  blade-angle model keeps the design propeller's induced velocities and overstates braking
  and torque at reduced and reversed pitch at speed.
* `Ka470Nozzle19A`: the ducted Ka4-70 propeller in nozzle 19A of HERSO 1 (seed 002).
* `TabulatedOpenWater`, `pump_propeller_scenario`: a propulsor given by a K_T(J), K_Q(J) table
  (HERSO 1 case 5, an assumed characteristic: the seed has no data).

Components: `ShaftPropellers` (one or more shafts with any of the characteristics above, wake
fraction and thrust deduction ahead and astern, per-shaft revolutions and pitch) and
`BowThruster`.

Conventions: ship axes X forward, Y to starboard, N positive turning the bow to starboard
(r positive to starboard). A thrust X_k at the transverse position y_k (m, port negative) gives
N_k = -y_k X_k: the port shaft (y < 0) pushing ahead turns the bow to starboard. Torques are the
hydrodynamic torque the shaft must overcome, positive in the first quadrant (a plant solves
2 pi I dn/dt = Q_engine - Q).

Smoothness (DESIGN.md, casadi issue 2669: no if_else, no branching on symbols):

* beta itself is never formed: atan2 has an undefined derivative at V_A = n = 0 (CasADi gives
  NaN there). The series is evaluated on direction cosines with a floor, c = x / r_e,
  s = V_A / r_e, x = 0.7 pi n D, r_e = sqrt(r^2 + eps^2 exp(-r^2/eps^2)), r^2 = x^2 + V_A^2,
  eps = U_eps (shipident.models.mmg.smoothing_widths), and cos(k beta), sin(k beta) from (c + i s)^k.
  r_e >= eps everywhere and r_e = r within 1e-11 relative once r > 5 eps (0.15 m/s for a
  100 m ship), so away from rest this is the series exactly; at rest c = s = 0 and every
  harmonic but k = 0 vanishes, while the dimensional factor r^2 makes T = Q = 0, so thrust,
  torque and their derivatives are finite everywhere.
* wake fraction and thrust deduction switch between their ahead and astern values with a tanh
  of width U_eps (inflow) and of a thrust of (rho/2) U_eps^2 pi D^2/4 (thrust deduction); both
  products u (1 - w) and (1 - t) T are continuous through zero anyway.
* the correction window of `Corrected4Q` is a product of tanh steps of width 0.02 (in the
  direction cosines) placed 0.1 outside the data range, so it is 1 within 1e-4 there.
"""

import math

import casadi as ca
import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

from shipident.errors import UserError

from .mmg import smooth_abs, smooth_switch
from .parameters import Parameter
from .ship import Component

PI = math.pi
#: tangential speed factor of the blade section at 0.7 R: 0.7 pi n D
K07 = 0.7 * PI
#: radius of that section over D (0.7 R = 0.35 D): tangential force = Q / (0.35 D)
R07 = 0.35


# ------------------------------------------------------------------------------------------
# numeric helpers: one code path for floats, numpy arrays and CasADi expressions
# ------------------------------------------------------------------------------------------
def _symbolic(*xs):
    return any(isinstance(x, (ca.SX, ca.MX, ca.DM)) for x in xs)


def _tanh(x):
    return ca.tanh(x) if _symbolic(x) else np.tanh(x)


def _exp(x):
    return ca.exp(x) if _symbolic(x) else np.exp(x)


def _sqrt(x):
    return ca.sqrt(x) if _symbolic(x) else np.sqrt(x)


def _cos(x):
    return ca.cos(x) if _symbolic(x) else np.cos(x)


def _sin(x):
    return ca.sin(x) if _symbolic(x) else np.sin(x)


def _atan(x):
    return ca.atan(x) if _symbolic(x) else np.arctan(x)


def _step(z):
    """Smooth unit step 0.5 (1 + tanh z)."""
    return 0.5 * (1.0 + _tanh(z))


def _check_range(what, value, lo, hi, model):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise UserError(f"{model}: {what} must be a number, got {value!r}") from None
    if not math.isfinite(x) or x < lo or x > hi:
        raise UserError(f"{model}: {what} = {value!r} is outside the validity range "
                        f"{lo:g}-{hi:g} of the series")
    return x


def _zero_thrust_J(K_T, J_hi=3.0):
    """Advance ratio of zero thrust of a first-quadrant K_T(J) (float function)."""
    grid = np.linspace(0.0, J_hi, 601)
    vals = np.array([float(K_T(j)) for j in grid])
    idx = np.nonzero(vals <= 0.0)[0]
    if idx.size == 0 or idx[0] == 0:
        raise UserError(f"open-water curve: K_T does not fall from positive to zero on "
                        f"0 <= J <= {J_hi:g}")
    i = idx[0]
    return float(brentq(lambda j: float(K_T(j)), grid[i - 1], grid[i], xtol=1e-12))


# ------------------------------------------------------------------------------------------
# Wageningen B-series (first quadrant)
# ------------------------------------------------------------------------------------------
_BSERIES_SOURCE = (
    "Oosterveld & van Oossanen 1975 (ISP 22) regression at Rn = 2e6, transcribed from "
    "cybergalactic/MSS GNC/utils/WageningData.txt (commit e392b9b1), "
    "../shared/reference/wageningen_B_KT_KQ_MSS.txt; a second public transcription "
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
    majority of public codes, ../shared/reference/wageningen_Re_correction.txt).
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
# public Modelica ShipSIM function WageningenB_4Q_Matrix (../shared/reference/
# wageningen_4Q_fourier.txt set (b)). The file states no scaling. Settled by continuity with
# the first-quadrant polynomial at beta -> 0: C_T* = column / 100 and C_Q* = column / (-1000)
# give K_T(J=0) = 0.4499 and K_Q(J=0) = 0.06607 against the B4-70 P/D 1.0 polynomial's 0.4547
# and 0.06754 (-1.1 %, -2.2 %), and K_T, K_Q within 0.01 and 0.004 of it over J 0-0.8; the
# leading terms then agree with set (a) of an independent public file (MarPowSim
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
            "in the public Modelica ShipSIM WageningenB_4Q_Matrix (../shared/reference/"
            "wageningen_4Q_fourier.txt set b); scaling C_T* = col/100, C_Q* = -col/1000 "
            "settled by continuity with the B-series polynomial (models/propulsors.py)"))

#: Set (a): stored directly as C_T*, C_Q* in NTNU-MCS/MarPowSim thrusterInit.m (header cites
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
    source="NTNU-MCS/MarPowSim Example/DrillingRigMSStoolbox/Files/thrusterInit.m "
           "(../shared/reference/wageningen_4Q_fourier.txt set a)")


def hydrodynamic_pitch_angle(V_A, n, D):
    """beta = atan2(V_A, 0.7 pi n D) (rad), numpy, for plots and tables; the SX model never
    forms it (see the module docstring)."""
    return np.arctan2(V_A, K07 * np.asarray(n) * D)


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


# ------------------------------------------------------------------------------------------
# controllable pitch
# ------------------------------------------------------------------------------------------
class BladeAngleCPP:
    """Controllable-pitch propeller modelled by the blade-angle change relative to design.

    The pitch ratio p = P/P_design (at 0.7 R; 1 = design, 0 = zero pitch, < 0 astern) is a
    blade turned by dphi = g (atan(p tan phi_0) - phi_0), phi_0 = pitch_angle(P/D_design)
    (every radius turns by the same angle; 0.7 R is where beta is defined), and the
    characteristic at p is `Rotated(design, dphi)`. This honours seed 001's warning: a CPP at
    reduced pitch is NOT a B-series propeller of that pitch (it keeps the design blade's
    camber and radial pitch distribution, now mismatched); it is the design blade turned.

    g (`cpp_dphi_gain`, a Parameter, default 1: pure geometry) lets a fit shrink the effective
    angle change where the real propeller's induced velocities (not recomputed here, see
    `Rotated`) reduce it. Properties (tests/test_propulsors.py): the design curve at p = 1;
    thrust decreasing monotonically with pitch at fixed J for -1 <= p <= 1; at p = 0 and J = 0
    a small thrust (5-8 % of the design bollard thrust for a B4-65/70: camber, not pitch);
    astern thrust for p < 0. Above design pitch at J = 0 the model does NOT raise the bollard
    thrust (the base data flatten in the fourth quadrant): use it for p <= about 1.1.
    """

    def __init__(self, design, P_D_design):
        self.design = design
        self.P_D_design = float(P_D_design)
        self.phi0 = math.atan(self.P_D_design / K07)
        self.name = f"CPP ({getattr(design, 'name', 'design')})"
        self.source = getattr(design, "source", "")

    def dphi(self, pitch, gain=1.0):
        return gain * (_atan(pitch * math.tan(self.phi0)) - self.phi0)

    def coefficients(self, c, s, pitch, gain=1.0):
        return Rotated(self.design, self.dphi(pitch, gain)).coefficients(c, s)


class PitchSettings:
    """CPP open-water curves precomputed at several pitch settings and interpolated in pitch,
    as seed 001 did ('a couple of open-water diagrams are calculated in advance ... quickly
    determined by interpolation between these curves').

    `settings`: {pitch ratio p_i: characteristic}. The characteristic at p is
    sum_i L_i(p) C_i with the Lagrange polynomials L_i of the settings: exact at every setting,
    smooth (polynomial) in p, meant for p within the settings' range (a polynomial extrapolates
    poorly). Use a few well-spread settings (5-7). `gain` is ignored (the settings carry it).
    """

    def __init__(self, settings, name="CPP from pitch settings", source=""):
        if len(settings) < 2:
            raise UserError(f"{name}: interpolation needs two or more pitch settings")
        self.p = tuple(sorted(float(k) for k in settings))
        self.chars = tuple(settings[k] for k in sorted(settings))
        self.name, self.source = name, source

    def coefficients(self, c, s, pitch, gain=1.0):
        CT = CQ = 0
        for i, (p_i, ch) in enumerate(zip(self.p, self.chars)):
            L = 1.0
            for j, p_j in enumerate(self.p):
                if j != i:
                    L = L * (pitch - p_j) / (p_i - p_j)
            ct, cq = ch.coefficients(c, s)
            CT, CQ = CT + L * ct, CQ + L * cq
        return CT, CQ


# ------------------------------------------------------------------------------------------
# controllable pitch from blade-element momentum theory (seed 001's CPP model)
# ------------------------------------------------------------------------------------------
#: Wageningen B-series blade geometry at r/R = 0.2 .. 1.0 (Kuiper 1992, The Wageningen
#: Propeller Series, MARIN publ. 92-001), transcribed from the public BEMT code jonny-dc/BEMT
#: Wageningen.m (commit 67222ebb); the four-blade chords agree with a second public
#: transcription (K. Politis' foil library, BseriesFoil). Not checked against Kuiper's tables.
BSERIES_GEOMETRY_SOURCE = (
    "Wageningen B-series geometry (Kuiper 1992, MARIN publ. 92-001) as transcribed in "
    "jonny-dc/BEMT Wageningen.m (commit 67222ebb), not checked against the primary tables")
BSERIES_X = (0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
#: chord c Z / (D A_E/A_0): three-blade outline and the outline of Z = 4..7
BSERIES_CHORD = {3: (1.633, 1.832, 2.000, 2.120, 2.186, 2.168, 2.127, 1.657, 0.0),
                 4: (1.662, 1.882, 2.050, 2.152, 2.187, 2.144, 1.970, 1.582, 0.0)}
#: maximum thickness t/D = A_r - Z B_r
BSERIES_T_A = (0.0526, 0.0464, 0.0402, 0.0340, 0.0278, 0.0216, 0.0154, 0.0092, 0.0030)
BSERIES_T_B = (0.0040, 0.0035, 0.0030, 0.0025, 0.0020, 0.0015, 0.0010, 0.0005, 0.0)
#: radial pitch distribution P(r)/P of the four-blade series (the others: constant pitch)
BSERIES_PITCH_Z4 = (0.822, 0.887, 0.950, 0.992, 1.0, 1.0, 1.0, 1.0, 1.0)


def momentum_thrust(w, V_A):
    """Axial momentum thrust per unit disc area, over the water density, of an annulus with
    induced axial velocity w and inflow V_A (both positive aft, i.e. w > 0 for thrust ahead),
    in every state (numpy, any shapes):

    * propeller state (free stream and slipstream the same way, V_s = sign(w) V_A >= 0):
      2 (V_s + |w|) |w|, momentum theory;
    * windmill states (V_s < 0), induction a = |w| / |V_s|: momentum theory 4 a (1 - a) for
      a <= 0.4, Glauert's empirical turbulent-wake-state curve in Buhl's form (Buhl 2005,
      NREL/TP-500-36834, tip-loss factor 1) 8/9 - 4/9 a + 14/9 a^2 for 0.4 < a <= 1 (value and
      slope continuous at 0.4), and, ASSUMED for a > 1 (the flow at the disc reversed; Glauert's
      curve ends at a = 1 and no theory covers this vortex-ring state), the quadratic
      4 a^2 - 16/3 a + 10/3 that continues Buhl's curve with value 2 and slope 8/3 at a = 1 and
      tends to the momentum-theory hover limit 2 w^2 as V_A -> 0;
    each times (1/2) V_s^2 and with the sign of w. Written without dividing by V_s, so it is
    continuous through V_A = 0 and increasing in w.
    """
    s = np.where(w >= 0.0, 1.0, -1.0)
    ws, Vs = np.abs(w), s * V_A
    V = np.abs(Vs)
    climb = 2.0 * (Vs + ws) * ws
    mom = 2.0 * ws * (V - ws)
    glauert = 0.5 * (8 / 9 * V**2 - 4 / 9 * ws * V + 14 / 9 * ws**2)
    vortex_ring = 0.5 * (4.0 * ws**2 - 16 / 3 * ws * V + 10 / 3 * V**2)
    brake = np.where(ws <= 0.4 * V, mom, np.where(ws <= V, glauert, vortex_ring))
    return s * np.where(Vs >= 0.0, climb, brake)


def flat_plate_blend(alpha, alpha0, lift_slope, C_D0, k_D, C_Dmax, stall, width):
    """Section lift and drag coefficients at any angle of attack alpha (rad, numpy): attached
    flow C_L = lift_slope (alpha - alpha0), C_D = C_D0 + k_D (alpha - alpha0)^2, blended by
    f = (1 - tanh((|alpha - alpha0| - stall) / width)) / 2 into the flat-plate post-stall form of
    Viterna & Corrigan (1982, 'Fixed pitch rotor performance of large horizontal axis wind
    turbines', NASA CP-2230) C_L = C_Dmax sin(alpha) cos(alpha), C_D = C_D0 + C_Dmax
    sin^2(alpha) (their stall-matching terms replaced by the blend). Valid over the full
    circle (the flat-plate terms have period pi; the attached terms are weighted out there)."""
    a = alpha - alpha0
    f = 0.5 * (1.0 - np.tanh((np.abs(a) - stall) / width))
    sa, ca_ = np.sin(alpha), np.cos(alpha)
    C_L = f * lift_slope * a + (1.0 - f) * C_Dmax * sa * ca_
    C_D = C_D0 + f * k_D * a**2 + (1.0 - f) * C_Dmax * sa**2
    return C_L, C_D


class _PitchSlice:
    """A pitch-dependent characteristic at one fixed pitch, as a plain four-quadrant one."""

    def __init__(self, char, pitch):
        self.char, self.pitch = char, pitch
        self.name, self.source = f"{char.name} at pitch {pitch:g}", char.source

    def coefficients(self, c, s):
        return self.char.series(c, s, self.pitch)


_BEM_CACHE = {}


class BladeElementCPP:
    """Controllable-pitch propeller whose four-quadrant curves at every pitch come from blade-
    element momentum theory on the design blade turned about its spindle, corrected to the
    design propeller's known first-quadrant curves: the method of seed 001 (Krüger & Haack
    2004, 'Propeller Model': 'numerically calculated open-water curves for different operating
    conditions (variable pitch and advance coefficients) ... a momentum theory (based on
    Glauert) ... which includes the recirculation effects using empirical corrections ... a
    couple of open-water diagrams are calculated in advance ... interpolation between these
    curves ... correction functions are used additionally'). The seed's own open-water data
    are not published; what follows rebuilds the method, not its numbers.

    Blade: the Wageningen B-series blade of Z, A_E/A_0 and design P/D (chords, thickness and
    the four-blade radial pitch reduction: BSERIES_GEOMETRY_SOURCE), hub at 0.2 R. The pitch
    ratio p = P/P_design at 0.7 R turns every section by dphi = atan(p tan phi_0) - phi_0
    (phi_0 the design pitch angle at 0.7 R, as `BladeAngleCPP`): at reduced pitch the outer
    sections run at negative and the inner ones at positive angles of attack (the mismatch
    that makes a CPP at reduced pitch unlike a B-series propeller of that pitch).

    Blade element momentum theory (Glauert; for marine propellers Molland, Turnock & Hudson
    2011, Ship Resistance and Propulsion, ch. 15), per annulus at radius r, quasi-steady,
    axial induction only:
      U_a = V_A + w, U_t = 2 pi n r, phi = atan2(U_a, U_t), alpha = theta(r) + dphi - phi,
      element thrust per disc area  t_e = sigma (W^2/2) (C_L cos phi - C_D sin phi),
      equal to the momentum thrust `momentum_thrust(w, V_A)` (all four quadrants),
      torque per disc area          r sigma (W^2/2) (C_L sin phi + C_D cos phi),
    sigma = Z c / (2 pi r), W^2 = U_a^2 + U_t^2, solved for w by bisection in each annulus;
    sections by `flat_plate_blend` with the zero-lift angle of thin-aerofoil theory for the
    segmental B-series section, alpha_0 = -2 k_c f/c with f = t/2 (Abbott & von Doenhoff
    1959), the flat-plate C_Dmax = 1.11 + 0.018 AR of Viterna & Corrigan for the blade's
    aspect ratio (span over mean chord), stall blended over STALL_WIDTH_DEG about STALL_DEG.
    No tip-loss factor and no swirl: what lifting-line and lifting-surface corrections (Prandtl
    / Goldstein, Ludwieg-Ginzel) would add is lumped into four factors CALIBRATED to the design
    propeller's first-quadrant K_T(J), K_Q(J) at design pitch (least squares over 0 <= J <=
    0.95 J_max): the lift-slope factor eta_L (C_L slope 2 pi eta_L), the camber factor k_c, and
    the drag polar C_D0, k_D. Stored in `calibration` with the fit residual; for the B4-60..70
    propellers checked, eta_L is about 0.38-0.39, k_c 0.5-0.57, C_D0 0.006, k_D 1.7, and K_T,
    K_Q within 4 % of their largest values.

    Representation (smooth SX): the model is evaluated at build time on N_BETA hydrodynamic
    pitch angles over the full circle and N_PITCH Chebyshev nodes in pitch over PITCH_RANGE and
    fitted by least squares with HARMONICS Fourier harmonics in beta times Chebyshev
    polynomials of degree PITCH_DEGREE in p (the pitch held at the range's ends outside it, by
    a smooth clamp); `fit_residual` keeps the fit's rms and largest error at the fitting
    points (tests/test_propulsors.py checks it between them). Then the seed's correction
    function: `Corrected4Q` of the series at design pitch to the known curve, added at every
    pitch, so that at design pitch the first quadrant is the known curve exactly (to the
    Corrected4Q fit) and elsewhere the BEM model carries the change with pitch.
    `open_water(beta, pitch)` evaluates the BEM model itself (numpy).

    Physics checked in tests/test_propulsors.py: design curve at p = 1; at zero pitch and
    J = 0 a small thrust (camber and the root's residual pitch) and 5-10 % of the design
    bollard torque; at speed (J = 0.67) the propeller wind-mills (negative torque) over a band
    of reduced pitch, and at zero pitch it brakes with a thrust coefficient on V_A of order one
    (Glauert's turbulent-wake state) instead of the blade-angle model's 2.6; full astern pitch
    at speed absorbs about rated torque, not 3.5 times.
    """

    HUB = 0.2
    N_RADII = 12
    STALL_DEG, STALL_WIDTH_DEG = 35.0, 6.0
    N_BETA, N_PITCH, HARMONICS, PITCH_DEGREE = 180, 16, 24, 10
    PITCH_RANGE = (-1.2, 1.3)
    CLAMP, CLAMP_EPS = 1.0, 0.002
    BISECTIONS, W_MAX = 50, 6.0

    def __init__(self, Z, AE_A0, P_D, known=None, name=None):
        model = name or "blade-element CPP"
        z = _check_range("blade number Z", Z, 3, 7, model)
        if z != int(z):
            raise UserError(f"{model}: blade number Z = {Z!r} must be a whole number")
        self.Z = int(z)
        self.known = known if known is not None else BSeries(self.Z, AE_A0, P_D)
        self.AE_A0, self.P_D_design = float(AE_A0), float(P_D)
        self.phi0 = math.atan(self.P_D_design / K07)
        self.name = name or (f"CPP B{self.Z}-{round(100 * self.AE_A0)} P/D={self.P_D_design:g} "
                             "(blade-element momentum)")
        self._geometry()
        key = (self.Z, self.AE_A0, self.P_D_design, getattr(self.known, "name", id(self.known)),
               getattr(self.known, "Rn", None), self.HUB, self.N_RADII, self.STALL_DEG,
               self.STALL_WIDTH_DEG, self.N_BETA, self.N_PITCH, self.HARMONICS,
               self.PITCH_DEGREE, self.PITCH_RANGE, self.BISECTIONS, self.W_MAX)
        if key not in _BEM_CACHE:  # about 1 s of numpy: once per propeller and process
            _BEM_CACHE[key] = self._build()
        self.calibration, self._coef, self.fit_residual = _BEM_CACHE[key]
        self.source = (f"blade-element momentum theory (shipident.models.propulsors.BladeElementCPP) on "
                       f"{BSERIES_GEOMETRY_SOURCE}, calibrated to and corrected to "
                       f"{getattr(self.known, 'source', 'the known design curve')}")
        self.design_correction = Corrected4Q(_PitchSlice(self, 1.0), self.known)

    # -- the BEM model (numpy) --------------------------------------------------------------
    def _geometry(self):
        from scipy.interpolate import PchipInterpolator

        g, wts = np.polynomial.legendre.leggauss(self.N_RADII)
        lo = self.HUB
        self._x = 0.5 * (1 + lo) + 0.5 * (1 - lo) * g
        self._wx = 0.5 * (1 - lo) * wts
        xs = np.array(BSERIES_X)
        chord = BSERIES_CHORD[3 if self.Z == 3 else 4]
        self._c = self.AE_A0 / self.Z * PchipInterpolator(xs, chord)(self._x)  # c / D
        t = PchipInterpolator(xs, np.array(BSERIES_T_A) - self.Z * np.array(BSERIES_T_B))(
            self._x)
        k_p = (PchipInterpolator(xs, BSERIES_PITCH_Z4)(self._x) if self.Z == 4
               else np.ones_like(self._x))
        self._theta = np.arctan(self.P_D_design * k_p / (PI * self._x))
        self._fc = 0.5 * t / self._c  # segmental section: camber = half the thickness
        self._sigma = self.Z * self._c / (PI * self._x)  # Z c / (2 pi r), r = x D / 2
        span = 0.5 * (1 - lo)
        mean_chord = self.AE_A0 * PI / 4 / self.Z / span
        self.aspect_ratio = span / mean_chord
        self.C_Dmax = 1.11 + 0.018 * self.aspect_ratio

    def _bem(self, beta, pitch, cal):
        """C_T*, C_Q* (numpy, broadcast over beta and pitch) of the BEM model with calibration
        `cal` = (eta_L, k_c, C_D0, k_D), at V_A^2 + (0.7 pi n D)^2 = 1, D = 1, rho = 1."""
        eta, kc, cd0, kd = cal
        beta, pitch = np.broadcast_arrays(np.asarray(beta, float), np.asarray(pitch, float))
        dphi = np.arctan(pitch * math.tan(self.phi0)) - self.phi0
        V_A = np.sin(beta)[..., None]
        U_t = np.cos(beta)[..., None] * self._x / 0.7
        theta = self._theta + dphi[..., None]
        a0 = -2.0 * kc * self._fc
        sec = (a0, 2 * PI * eta, cd0, kd, self.C_Dmax, math.radians(self.STALL_DEG),
               math.radians(self.STALL_WIDTH_DEG))

        def element(w):
            U_a = V_A + w
            phi = np.arctan2(U_a, U_t)
            q = 0.5 * (U_a**2 + U_t**2) * self._sigma
            C_L, C_D = flat_plate_blend(theta - phi, *sec)
            sp, cp = np.sin(phi), np.cos(phi)
            return q * (C_L * cp - C_D * sp), q * (C_L * sp + C_D * cp)

        lo = np.full(np.broadcast(V_A, U_t, theta).shape, -self.W_MAX)
        hi = -lo
        for _ in range(self.BISECTIONS):
            mid = 0.5 * (lo + hi)
            up = element(mid)[0] > momentum_thrust(mid, V_A)
            lo, hi = np.where(up, mid, lo), np.where(up, hi, mid)
        w = 0.5 * (lo + hi)
        t_e, q_e = element(w)
        r = 0.5 * self._x
        T = np.sum(t_e * PI * r * self._wx, axis=-1)  # int t_e 2 pi r dr, dr = dx / 2
        Q = np.sum(q_e * PI * r**2 * self._wx, axis=-1)
        q_ref = PI / 8  # (1/2) (pi/4) D^2 at unit speed
        return T / q_ref, Q / q_ref

    def _calibrate(self):
        from scipy.optimize import least_squares

        k = self.known
        J = np.linspace(0.0, 0.95 * k.J_max, 20)
        beta = np.arctan(J / K07)
        f = PI / 8 * (J**2 + K07**2)
        kt = np.array([float(k.K_T(j)) for j in J])
        kq = np.array([float(k.K_Q(j)) for j in J])

        def resid(v):
            CT, CQ = self._bem(beta, 1.0, v)
            return np.concatenate([(CT * f - kt) / np.max(np.abs(kt)),
                                   (CQ * f - kq) / np.max(np.abs(kq))])

        sol = least_squares(resid, [0.4, 0.55, 0.006, 1.7],
                            bounds=([0.05, 0.0, 0.0, 0.0], [1.5, 3.0, 0.1, 20.0]))
        res = float(np.max(np.abs(sol.fun)))
        if not sol.success or res > 0.1:
            raise UserError(f"{self.name}: the blade-element model does not reproduce "
                            f"{getattr(k, 'name', 'the design curve')} at design pitch "
                            f"(largest K_T/K_Q error {res:.1%} of the largest value)")
        return dict(zip(("eta_L", "k_camber", "C_D0", "k_D"), map(float, sol.x)),
                    residual=res)

    def _pitch_z(self, pitch):
        lo, hi = self.PITCH_RANGE
        return (2.0 * pitch - (hi + lo)) / (hi - lo)

    def _build(self):
        cal = self._calibrate()
        v = (cal["eta_L"], cal["k_camber"], cal["C_D0"], cal["k_D"])
        beta = -PI + 2 * PI * np.arange(self.N_BETA) / self.N_BETA
        zn = np.cos(PI * (np.arange(self.N_PITCH) + 0.5) / self.N_PITCH)
        lo, hi = self.PITCH_RANGE
        pn = 0.5 * (hi + lo) + 0.5 * (hi - lo) * zn
        B, Pn = np.meshgrid(beta, pn, indexing="ij")
        CT, CQ = self._bem(B, Pn, v)
        K, M = self.HARMONICS, self.PITCH_DEGREE
        k = np.arange(K + 1)
        F = np.concatenate([np.cos(np.outer(beta, k)), np.sin(np.outer(beta, k[1:]))], axis=1)
        Tz = np.polynomial.chebyshev.chebvander(zn, M)
        coef = {}
        for name, C in (("T", CT), ("Q", CQ)):
            A = np.linalg.lstsq(Tz, np.linalg.lstsq(F, C, rcond=None)[0].T, rcond=None)[0].T
            coef[name] = (A[:K + 1], np.vstack([np.zeros((1, M + 1)), A[K + 1:]]))
        self._coef = coef
        fT, fQ = self.series(np.cos(B), np.sin(B), Pn)
        fit = {"C_T_rms": float(np.sqrt(np.mean((fT - CT) ** 2))),
               "C_T_max": float(np.max(np.abs(fT - CT))),
               "C_Q_rms": float(np.sqrt(np.mean((fQ - CQ) ** 2))),
               "C_Q_max": float(np.max(np.abs(fQ - CQ)))}
        return cal, coef, fit

    def open_water(self, beta, pitch):
        """C_T*, C_Q* of the BEM model itself (numpy) at hydrodynamic pitch angle beta (rad)
        and pitch ratio p = P/P_design, before the series fit and the design correction."""
        c = self.calibration
        return self._bem(beta, pitch, (c["eta_L"], c["k_camber"], c["C_D0"], c["k_D"]))

    # -- the smooth representation ----------------------------------------------------------
    def series(self, c, s, pitch):
        """The fitted BEM series (C_T*, C_Q*) at direction cosines c, s and pitch ratio p
        (floats, numpy arrays or SX), without the design correction."""
        z = self._pitch_z(pitch)
        a, d = self.CLAMP, self.CLAMP_EPS
        z = (z - 0.5 * (z - a + _sqrt((z - a) ** 2 + d**2))
             + 0.5 * (-z - a + _sqrt((z + a) ** 2 + d**2)))
        M = self.PITCH_DEGREE
        Tm = [1.0 + 0 * z, z]
        for _ in range(2, M + 1):
            Tm.append(2.0 * z * Tm[-1] - Tm[-2])
        out = []
        for name in ("T", "Q"):
            A, B = self._coef[name]
            total = 0
            ck, sk = 1.0 + 0 * c, 0 * c
            for k in range(A.shape[0]):
                a_k = sum(A[k, m] * Tm[m] for m in range(M + 1))
                b_k = sum(B[k, m] * Tm[m] for m in range(M + 1)) if k else 0
                total = total + a_k * ck + b_k * sk
                ck, sk = ck * c - sk * s, sk * c + ck * s
            out.append(total)
        return out[0], out[1]

    def coefficients(self, c, s, pitch, gain=1.0):
        """(C_T*, C_Q*) at direction cosines c, s and pitch ratio `pitch`; `gain` is ignored
        (the blade-angle gain of BladeAngleCPP has no meaning here)."""
        CT, CQ = self.series(c, s, pitch)
        dT, dQ = self.design_correction.correction(c, s)
        return CT + dT, CQ + dQ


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
                     "assumed: 1, pure blade geometry (shipident.models.propulsors.BladeAngleCPP)",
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
    (Yasukawa & Yoshimura 2015, as shipident.models.mmg.MmgPropeller; needs C_1, C_2_plus, C_2_minus, x_P).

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
