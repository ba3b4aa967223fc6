"""Controllable-pitch propellers (seed 001, Krüger & Haack 2004: a CPP at reduced pitch is NOT a
B-series propeller of that pitch), as four-quadrant characteristics with a pitch argument.

* `BladeAngleCPP`: the design propeller's blades turned by the pitch change; it keeps the
  design propeller's induced velocities and overstates braking and torque at reduced and
  reversed pitch at speed.
* `PitchSettings`: characteristics given at a few pitch settings, blended between them.
* `BladeElementCPP`: seed 001's own method (blade-element momentum theory with Glauert's
  empirical corrections, curves precomputed over pitch, corrected to the known design curve).
"""

import math

import numpy as np
from scipy.interpolate import PchipInterpolator
from scipy.optimize import least_squares

from shipident.errors import UserError

from .fourquadrant import (
    Corrected4Q,
    Rotated,
)
from .openwater import BSeries
from .propmath import (
    K07,
    PI,
    _atan,
    _check_range,
    _sqrt,
)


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
        self.source = (f"blade-element momentum theory (shipident.models.cpp.BladeElementCPP) on "
                       f"{BSERIES_GEOMETRY_SOURCE}, calibrated to and corrected to "
                       f"{getattr(self.known, 'source', 'the known design curve')}")
        self.design_correction = Corrected4Q(_PitchSlice(self, 1.0), self.known)

    # -- the BEM model (numpy) --------------------------------------------------------------
    def _geometry(self):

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
