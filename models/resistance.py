"""Calm-water resistance of displacement hulls: the ITTC 1957 friction line and the
approximate power prediction of Holtrop & Mennen (1982, Int. Shipbuilding Progress
29(335):166-170) on a `HoltropHull` form, and a deep-water lateral drag coefficient.

Plain functions of floats or CasADi SX, SI units (speeds m/s, lengths m, forces N). Used by the
inland vessel's cross-flow hull (`shipident.models.inland.CrossFlowHull`) and by the RoRo
ships' resistance (`shipident.models.roro`).
"""

import math
from dataclasses import dataclass

import casadi as ca

from shipident.errors import UserError

from .mmg import soft_floor

G = 9.81  # m/s2; Holtrop & Mennen's example (below) is reproduced with this value
#: Kinematic viscosity (m2/s) at 15 deg C. Fresh water: 1.1386e-6 (ITTC 7.5-02-01-03 fresh
#: water table; IAPWS gives 1.1375 mPa s / 999.1 kg/m3 = 1.1385e-6). Sea water: 1.1883e-6
#: (ITTC 1978 value), which reproduces the C_F = 0.001390 of Holtrop & Mennen's example.
NU_FRESH_15C = 1.1386e-6
NU_SEA_15C = 1.1883e-6
#: Reynolds-number floor of the ITTC line: it is a turbulent-flow correlation, meaningless
#: below about 1e5 and singular at Re = 100. sqrt(Re^2 + RE_FLOOR^2) changes c_F by less than
#: 1e-7 relative above Re = 1e8 (ships); it only keeps c_F finite (<= 0.0083) at rest.
RE_FLOOR = 1e5
#: Width of the smooth ramp max(0, 0.2 (1 - 0.2 F_nT)) of Holtrop's transom coefficient c_6:
#: moves c_6 by at most TRANSOM_EPS/2 = 5e-5 (at F_nT = 5), nothing for a ship without transom.
TRANSOM_EPS = 1e-4


# ----------------------------------------------------------------------------------------
# Resistance: ITTC 1957 and Holtrop & Mennen 1982
# ----------------------------------------------------------------------------------------

def ittc57_cf(Re):
    """ITTC 1957 model-ship correlation line c_F = 0.075 / (log10 Re - 2)^2 (dimensionless).

    Plain formula: valid for turbulent Re (about 1e5 and more); callers that may reach Re -> 0
    floor it (RE_FLOOR). Accepts floats and SX.
    """
    return 0.075 / (ca.log10(Re) - 2) ** 2


@dataclass(frozen=True)
class HoltropHull:
    """Hull particulars in the form Holtrop & Mennen (1982) use (SI units).

    L: waterline length (m; Holtrop's L), B, T_F, T_A: breadth and draughts (m), volume:
    displacement volume (m3), lcb: centre of buoyancy in percent of L forward of 0.5 L,
    C_M, C_WP: midship and waterplane coefficients, A_BT, h_B: transverse bulb area (m2) and
    its centre above the keel (m), A_T: immersed transom area (m2), S_APP: wetted area of
    appendages (m2) with the equivalent (1 + k_2) `one_plus_k2`, C_stern: stern-shape
    coefficient (-25 pram with gondola, -10 V-sections, 0 normal, +10 U-sections with Hogner
    stern), S: wetted surface (m2; None: Holtrop's estimate), C_P: prismatic coefficient
    (None: volume / (L B T C_M)).
    """

    L: float
    B: float
    T_F: float
    T_A: float
    volume: float
    lcb: float
    C_M: float
    C_WP: float
    A_BT: float = 0.0
    h_B: float = 0.0
    A_T: float = 0.0
    S_APP: float = 0.0
    one_plus_k2: float = 1.5
    C_stern: float = 0.0
    S: float | None = None
    C_P: float | None = None

    def __post_init__(self):
        # Holtrop's regression takes powers of (1 - C_P) and (1 - C_WP): a hull fuller than its
        # box (a displacement too large for L, B, T) has no real resistance estimate
        if not (0 < self.prismatic < 1 and 0 < self.C_WP < 1):
            raise UserError(f"hull: volume {self.volume:.5g} m3 in L {self.L:.5g} m x B "
                            f"{self.B:.5g} m x T {self.T:.4g} m gives C_B {self.C_B:.4g}, "
                            f"C_P {self.prismatic:.4g}, C_WP {self.C_WP:.4g}; these must lie "
                            "in (0, 1)")

    @property
    def T(self):
        """Mean draught (m)."""
        return 0.5 * (self.T_F + self.T_A)

    @property
    def C_B(self):
        """Block coefficient on the waterline length."""
        return self.volume / (self.L * self.B * self.T)

    @property
    def prismatic(self):
        return self.C_P if self.C_P is not None else self.C_B / self.C_M

    @property
    def wetted_surface(self):
        """S (m2): the given value, else Holtrop & Mennen's estimate
        S = L (2T + B) sqrt(C_M) (0.453 + 0.4425 C_B - 0.2862 C_M - 0.003467 B/T + 0.3696 C_WP)
            + 2.38 A_BT / C_B."""
        if self.S is not None:
            return float(self.S)
        return (self.L * (2 * self.T + self.B) * math.sqrt(self.C_M)
                * (0.453 + 0.4425 * self.C_B - 0.2862 * self.C_M - 0.003467 * self.B / self.T
                   + 0.3696 * self.C_WP) + 2.38 * self.A_BT / self.C_B)


def holtrop_form_factor(h):
    """Holtrop & Mennen (1982) form factor of the bare hull (floats):

        1 + k_1 = c_13 {0.93 + c_12 (B/L_R)^0.92497 (0.95 - C_P)^-0.521448
                        (1 - C_P + 0.0225 lcb)^0.6906},
        L_R = L (1 - C_P + 0.06 C_P lcb / (4 C_P - 1)),  c_13 = 1 + 0.003 C_stern,
        c_12 = (T/L)^0.2228446 (T/L > 0.05), 48.20 (T/L - 0.02)^2.078 + 0.479948
        (0.02 < T/L < 0.05), 0.479948 (T/L < 0.02).

    Returns (1 + k_1, L_R, c_12, c_13). The regression covers C_P up to about 0.85; the term
    (0.95 - C_P)^-0.52 grows fast beyond it (full inland hulls: C_P ~ 0.9).
    """
    Cp, L, T, lcb = h.prismatic, h.L, h.T, h.lcb
    L_R = L * (1 - Cp + 0.06 * Cp * lcb / (4 * Cp - 1))
    TL = T / L
    if TL > 0.05:
        c12 = TL ** 0.2228446
    elif TL > 0.02:
        c12 = 48.20 * (TL - 0.02) ** 2.078 + 0.479948
    else:
        c12 = 0.479948
    c13 = 1 + 0.003 * h.C_stern
    k = c13 * (0.93 + c12 * (h.B / L_R) ** 0.92497 * (0.95 - Cp) ** -0.521448
               * (1 - Cp + 0.0225 * lcb) ** 0.6906)
    return k, L_R, c12, c13


def holtrop_correlation_allowance(h):
    """Holtrop & Mennen (1982) model-ship correlation allowance (dimensionless):
    C_A = 0.006 (L + 100)^-0.16 - 0.00205 + 0.003 sqrt(L/7.5) C_B^4 c_2 (0.04 - c_4),
    c_4 = min(T_F/L, 0.04)."""
    c2 = _bulb_c2(h)
    c4 = min(h.T_F / h.L, 0.04)
    return (0.006 * (h.L + 100) ** -0.16 - 0.00205
            + 0.003 * math.sqrt(h.L / 7.5) * h.C_B ** 4 * c2 * (0.04 - c4))


def _bulb_c2(h):
    if h.A_BT <= 0:
        return 1.0
    c3 = 0.56 * h.A_BT ** 1.5 / (h.B * h.T * (0.31 * math.sqrt(h.A_BT) + h.T_F - h.h_B))
    return math.exp(-1.89 * math.sqrt(c3))


def holtrop_wave_constants(h):
    """The speed-independent constants of Holtrop & Mennen's (1982) wave resistance for
    F_n < 0.4 (floats): c_1, c_2, c_3, c_5, c_7, i_E (deg), m_1, c_15, c_16, lambda.

        c_1 = 2223105 c_7^3.78613 (T/B)^1.07961 (90 - i_E)^-1.37565
        c_7 = 0.229577 (B/L)^0.33333 (B/L < 0.11), B/L (0.11-0.25), 0.5 - 0.0625 L/B (> 0.25)
        i_E = 1 + 89 exp{-(L/B)^0.80856 (1 - C_WP)^0.30484 (1 - C_P - 0.0225 lcb)^0.6367
                         (L_R/B)^0.34574 (100 V/L^3)^0.16302}
        c_3 = 0.56 A_BT^1.5 / (B T (0.31 sqrt(A_BT) + T_F - h_B)),  c_2 = exp(-1.89 sqrt(c_3))
        c_5 = 1 - 0.8 A_T / (B T C_M)
        m_1 = 0.0140407 L/T - 1.75254 V^(1/3)/L - 4.79323 B/L - c_16
        c_16 = 8.07981 C_P - 13.8673 C_P^2 + 6.984388 C_P^3 (C_P < 0.8), 1.73014 - 0.7067 C_P
        c_15 = -1.69385 (L^3/V < 512), -1.69385 + (L/V^(1/3) - 8)/2.36 (512-1727), 0 (> 1727)
        lambda = 1.446 C_P - 0.03 L/B (L/B < 12), 1.446 C_P - 0.36 (L/B > 12)

    (the piecewise choices depend on particulars only, never on the speed).
    """
    L, B, T, V, Cp = h.L, h.B, h.T, h.volume, h.prismatic
    _, L_R, _, _ = holtrop_form_factor(h)
    BL = B / L
    if BL < 0.11:
        c7 = 0.229577 * BL ** 0.33333
    elif BL < 0.25:
        c7 = BL
    else:
        c7 = 0.5 - 0.0625 / BL
    iE = 1 + 89 * math.exp(-(L / B) ** 0.80856 * (1 - h.C_WP) ** 0.30484
                           * (1 - Cp - 0.0225 * h.lcb) ** 0.6367 * (L_R / B) ** 0.34574
                           * (100 * V / L ** 3) ** 0.16302)
    c1 = 2223105 * c7 ** 3.78613 * (T / B) ** 1.07961 * (90 - iE) ** -1.37565
    c3 = (0.56 * h.A_BT ** 1.5 / (B * T * (0.31 * math.sqrt(h.A_BT) + h.T_F - h.h_B))
          if h.A_BT > 0 else 0.0)
    c2 = math.exp(-1.89 * math.sqrt(c3))
    c5 = 1 - 0.8 * h.A_T / (B * T * h.C_M)
    c16 = (8.07981 * Cp - 13.8673 * Cp ** 2 + 6.984388 * Cp ** 3 if Cp < 0.8
           else 1.73014 - 0.7067 * Cp)
    m1 = 0.0140407 * L / T - 1.75254 * V ** (1 / 3) / L - 4.79323 * B / L - c16
    LV = L ** 3 / V
    if LV < 512:
        c15 = -1.69385
    elif LV < 1727:
        c15 = -1.69385 + (L / V ** (1 / 3) - 8) / 2.36
    else:
        c15 = 0.0
    lam = 1.446 * Cp - 0.03 * L / B if L / B < 12 else 1.446 * Cp - 0.36
    return {"c1": c1, "c2": c2, "c3": c3, "c5": c5, "c7": c7, "iE": iE, "m1": m1,
            "c15": c15, "c16": c16, "lambda": lam, "L_R": L_R}


def holtrop_mennen_1982(V, h, rho, nu, g=G):
    """Resistance components of Holtrop & Mennen (1982), Int. Shipbuilding Progress 29:166-170,
    at speed V (m/s; float or SX, V > 0) for the hull `h` (HoltropHull) in water of density rho
    (kg/m3) and kinematic viscosity nu (m2/s). The paper's equations are cited by their
    symbols (equation numbers not checked here):

        R_T = R_F (1 + k_1) + R_APP + R_W + R_B + R_TR + R_A                      (N)
        R_F = (rho/2) V^2 S C_F (ITTC 1957),  R_APP = (rho/2) V^2 S_APP (1 + k_2) C_F
        R_W = c_1 c_2 c_5 V rho g exp{m_1 F_n^-0.9 + m_2 cos(lambda F_n^-2)}   (F_n < 0.4)
        m_2 = c_15 C_P^2 exp(-0.1 F_n^-2)
        R_B = 0.11 exp(-3 P_B^-2) F_ni^3 A_BT^1.5 rho g / (1 + F_ni^2),
              P_B = 0.56 sqrt(A_BT) / (T_F - 1.5 h_B),
              F_ni = V / sqrt(g (T_F - h_B - 0.25 sqrt(A_BT)) + 0.15 V^2)
        R_TR = (rho/2) V^2 A_T c_6,  c_6 = max(0, 0.2 (1 - 0.2 F_nT)),
              F_nT = V / sqrt(2 g A_T / (B + B C_WP))   (smoothed: TRANSOM_EPS)
        R_A = (rho/2) V^2 S C_A

    Returns a dict with these (N), the coefficients (C_F, C_A, one_plus_k1, ...) and F_n, Re.
    Only the F_n < 0.4 wave-resistance branch is implemented (inland vessels: F_n ~ 0.2); the
    1984 revision (Holtrop 1984) is not. Checked against the paper's worked example in
    tests/test_inland.py.
    """
    S = h.wetted_surface
    k1, L_R, c12, c13 = holtrop_form_factor(h)
    w = holtrop_wave_constants(h)
    q = 0.5 * rho * V**2
    Fn = V / math.sqrt(g * h.L)
    Re = V * h.L / nu
    C_F = ittc57_cf(Re)
    R_F = q * S * C_F
    R_APP = q * h.S_APP * h.one_plus_k2 * C_F
    m2 = w["c15"] * h.prismatic**2 * ca.exp(-0.1 * Fn**-2)
    R_W = (w["c1"] * w["c2"] * w["c5"] * h.volume * rho * g
           * ca.exp(w["m1"] * Fn**-0.9 + m2 * ca.cos(w["lambda"] * Fn**-2)))
    if h.A_BT > 0:
        P_B = 0.56 * math.sqrt(h.A_BT) / (h.T_F - 1.5 * h.h_B)
        F_ni = V / ca.sqrt(g * (h.T_F - h.h_B - 0.25 * math.sqrt(h.A_BT)) + 0.15 * V**2)
        R_B = (0.11 * math.exp(-3 * P_B**-2) * F_ni**3 * h.A_BT**1.5 * rho * g
               / (1 + F_ni**2))
    else:
        R_B = 0.0 * V
    if h.A_T > 0:
        F_nT = V / math.sqrt(2 * g * h.A_T / (h.B + h.B * h.C_WP))
        c6 = soft_floor(0.2 * (1 - 0.2 * F_nT), TRANSOM_EPS)
        R_TR = q * h.A_T * c6
    else:
        R_TR = 0.0 * V
    C_A = holtrop_correlation_allowance(h)
    R_A = q * S * C_A
    R_T = R_F * k1 + R_APP + R_W + R_B + R_TR + R_A
    return {"S": S, "one_plus_k1": k1, "L_R": L_R, "c12": c12, "c13": c13, **w, "m2": m2,
            "Fn": Fn, "Re": Re, "C_F": C_F, "C_A": C_A, "R_F": R_F, "R_APP": R_APP, "R_W": R_W,
            "R_B": R_B, "R_TR": R_TR, "R_A": R_A, "R_T": R_T}


def ufc_deep_water_lateral_drag(h):
    """Deep-water broadside current-drag coefficient of a ship, C_0 = 0.22 sqrt(chi),
    chi = L^2 A_M / (B V), A_M = B T C_M (UFC 4-159-03 (2005), US DoD mooring design, eqs.
    (12)-(13); force (rho/2) V_c^2 L T C). The public extraction of eq. (12) lost the root
    sign; 0.22 chi would give 2.1 for HERSO 1, far above broadside ship drag in deep water,
    0.22 sqrt(chi) gives 0.68. Checked only roughly: with approximate FFG-7 particulars (not on
    the page) the manual's Table 4-6 force, 0.55 MN at 1.5 m/s and T/d = 0.1, implies about
    0.87, the root reading about 0.86. Used as the default cross-flow coefficient c_lat (deep
    water; shallow water raises it several times, ibid. eq. (11))."""
    A_M = h.B * h.T * h.C_M
    chi = h.L**2 * A_M / (h.B * h.volume)
    return 0.22 * math.sqrt(chi)
