"""Mean wave drift component for `shipident.models.ship.Ship`: `WaveDrift`, the mean
(second-order) drift force and moment in regular waves, from the wall-sided short-wave
formula on a polygonal waterline, a draught (reflection) factor and an assumed
motion-induced peak in lambda/L.

The environment's conventions (axes, directions, depth), its calm-water exactness and its
units are those of `shipident.models.wind`, whose docstring states them once.
"""

import math

import casadi as ca

from .mmg import G
from .parameters import Parameter
from .ship import Component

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
