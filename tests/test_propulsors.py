"""Propulsors (models/openwater.py, fourquadrant.py, cpp.py, propulsors.py): Wageningen B-series
with its Reynolds correction and validity ranges, four-quadrant Fourier series, the seed 001
correction to a known propeller, controllable pitch, the ducted Ka4-70/19A, a tabulated propulsor,
and the shaft-propeller and bow-thruster components in a built Ship (finite everywhere, signs, exact
derivatives)."""

import math
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
import yaml

from shipident.errors import UserError
from shipident.models import Parameter, Ship
from shipident.models.cpp import (
    BladeAngleCPP,
    BladeElementCPP,
    PitchSettings,
    flat_plate_blend,
    momentum_thrust,
)
from shipident.models.fourquadrant import (
    FOURQ_B4_70,
    FOURQ_MARPOWSIM,
    Corrected4Q,
    Rotated,
    design_characteristic,
    first_quadrant,
    thrust_torque,
)
from shipident.models.mmg import MmgHull, MmgPropeller, MmgRudder, smoothing_widths
from shipident.models.openwater import (
    BSeries,
    Ka470Nozzle19A,
    bseries_reynolds_correction,
    pump_propeller_scenario,
)
from shipident.models.propmath import K07
from shipident.models.propulsors import (
    BowThruster,
    ShaftPropellers,
    bow_thruster_parameters,
    shaft_parameters,
)
from shipident.models.ship import Component
from shipident.models.ships import kvlcc2_parameters
from shipident.ships import load_ship
from shipident.trials import load_trialset

REF = yaml.safe_load((Path(__file__).parent / "data" / "propulsors" /
                      "reference_values.yaml").read_text())


@pytest.fixture(scope="module")
def b470():
    return BSeries(4, 0.70, 1.0)


class KnownPolynomial:
    """A first-quadrant curve known as K_T = k0 + k1 J + k2 J^2 (K_Q unknown)."""

    name, source, P_D = "KVLCC2 propeller (MMG K_T)", "Yasukawa & Yoshimura 2015", None

    def __init__(self, k0, k1, k2):
        self.k = (k0, k1, k2)
        self.J_max = (-k1 - math.sqrt(k1**2 - 4 * k2 * k0)) / (2 * k2)

    def K_T(self, J):
        return self.k[0] + self.k[1] * J + self.k[2] * J**2

    def K_Q(self, J):
        raise AssertionError("K_Q is not known and must not be asked for")


def curve(char, beta, pitch=None):
    c, s = np.cos(beta), np.sin(beta)
    return char.coefficients(c, s) if pitch is None else char.coefficients(c, s, pitch)


# -- 1. B-series ------------------------------------------------------------------------
@pytest.mark.parametrize("args, bad", [((8, 0.7, 1.0), "8"), ((1, 0.7, 1.0), "1"),
                                       ((4.5, 0.7, 1.0), "4.5"), ((4, 0.25, 1.0), "0.25"),
                                       ((4, 1.1, 1.0), "1.1"), ((4, 0.7, 0.45), "0.45"),
                                       ((4, 0.7, 1.5), "1.5")])
def test_bseries_outside_validity_range_names_the_value(args, bad):
    with pytest.raises(UserError) as err:
        BSeries(*args)
    assert bad in str(err.value) and "B-series" in str(err.value)


def test_bseries_reynolds_number_below_the_base_is_rejected():
    with pytest.raises(UserError, match="Reynolds number Rn = 1000000.0"):
        BSeries(4, 0.7, 1.0, Rn=1e6)


def test_reynolds_correction_convention_vanishes_at_the_base_reynolds_number():
    """log10(Rn) - 0.301 with Rn absolute: the correction to the Rn = 2e6 polynomials must
    (nearly) vanish at Rn = 2e6. Tolerances: 5e-5 of K_Q (0.1 % of the bollard K_Q) and 5e-4 of
    K_T (0.1 %), the residual of the paper's own fit. The other reading, log10(Rn/1e6) - 0.301
    (equivalent to passing Rn / 1e6), changes K_Q by +0.014 at the base: impossible."""
    for J in np.linspace(0.0, 1.0, 11):
        dKT, dKQ = bseries_reynolds_correction(J, 1.0, 0.70, 4, 2e6)
        assert abs(dKQ) < 5e-5 and abs(dKT) < 5e-4
        assert bseries_reynolds_correction(J, 1.0, 0.70, 4, 2e6 / 1e6)[1] > 0.01


def test_reynolds_correction_at_full_scale_lowers_torque_raises_thrust(b470):
    """A full-scale Reynolds number (1e8) means less friction: K_Q lower, K_T a little higher,
    each by a few percent at most (less than 10 % is what a friction correction can do)."""
    full = BSeries(4, 0.70, 1.0, Rn=1e8)
    for J in np.linspace(0.0, 0.8, 9):
        dKT, dKQ = full.K_T(J) - b470.K_T(J), full.K_Q(J) - b470.K_Q(J)
        assert dKQ < 0 and abs(dKQ) < 0.10 * b470.K_Q(J)
        assert dKT > 0 and dKT < 0.10 * b470.K_T(J)


def test_bseries_matches_published_four_quadrant_fit_of_measured_data(b470):
    ref = REF["b4_70_pd10_first_quadrant"]
    J = np.array(ref["J"])
    assert np.max(np.abs(b470.K_T(J) - np.array(ref["K_T"]))) < ref["tolerance_K_T"]
    assert np.max(np.abs(b470.K_Q(J) - np.array(ref["K_Q"]))) < ref["tolerance_K_Q"]
    bol = REF["b4_70_like_bollard_marpowsim"]
    assert b470.K_T(0.0) == pytest.approx(bol["K_T0"], rel=bol["rel_tolerance"])
    assert b470.K_Q(0.0) == pytest.approx(bol["K_Q0"], rel=bol["rel_tolerance"])


def test_bseries_zero_thrust_advance_ratio(b470):
    """K_T falls to zero near J = P/D + 0.06 for a B4-70 of P/D 1 (camber: zero thrust
    beyond the geometric pitch): J_max is that root."""
    assert b470.K_T(b470.J_max) == pytest.approx(0.0, abs=1e-10)
    assert 1.0 < b470.J_max < 1.15


def test_bseries_polynomial_accepts_sx(b470):
    J = ca.SX.sym("J")
    f = ca.Function("f", [J], [b470.K_T(J), b470.K_Q(J)])
    kt, kq = f(0.5)
    assert float(kt) == pytest.approx(b470.K_T(0.5), rel=1e-12)
    assert float(kq) == pytest.approx(b470.K_Q(0.5), rel=1e-12)


# -- 2. four-quadrant series ------------------------------------------------------------
def test_four_quadrant_scaling_settled_by_continuity_with_first_quadrant(b470):
    """Set (b) columns scaled /100 (thrust) and /(-1000) (torque): at beta = 0 they give the
    polynomial's bollard values within 2 % and 3 % (a different fit of the same tests); the
    leading harmonics agree with the independent MarPowSim set within 2 %."""
    kt0, kq0 = first_quadrant(FOURQ_B4_70, 0.0)
    assert float(kt0) == pytest.approx(b470.K_T(0.0), rel=0.02)
    assert float(kq0) == pytest.approx(b470.K_Q(0.0), rel=0.03)
    a, b = FOURQ_MARPOWSIM, FOURQ_B4_70
    for x, y in ((a.A_T[1], b.A_T[1]), (a.B_T[1], b.B_T[1]), (a.A_Q[1], b.A_Q[1]),
                 (a.B_Q[1], b.B_Q[1])):
        assert y == pytest.approx(x, rel=0.02)


def test_four_quadrant_series_continuous_with_first_quadrant_polynomial(b470):
    """K_T(J), K_Q(J) from the four-quadrant series against the polynomial over J 0-0.8;
    tolerances as for the published reference (Fourier ripple and fairing differences)."""
    J = np.linspace(0.0, 0.8, 33)
    for series in (FOURQ_B4_70, FOURQ_MARPOWSIM):
        kt, kq = first_quadrant(series, J)
        assert np.max(np.abs(kt - b470.K_T(J))) < 0.015
        assert np.max(np.abs(kq - b470.K_Q(J))) < 0.004


@pytest.fixture(scope="module")
def tq_function():
    V, n = ca.SX.sym("V_A"), ca.SX.sym("n")
    char = design_characteristic(BSeries(4, 0.65, 1.0))
    T, Q = thrust_torque(char, V, n, 5.0, 1025.0, 0.04)
    x = ca.vertcat(V, n)
    return ca.Function("tq", [x], [ca.vertcat(T, Q), ca.jacobian(ca.vertcat(T, Q), x)])


def test_four_quadrant_thrust_finite_in_all_quadrants_and_at_rest(tq_function):
    for V in np.linspace(-8, 8, 17):
        for n in np.linspace(-2, 2, 17):
            tq, jac = tq_function([V, n])
            assert np.all(np.isfinite(tq.full())) and np.all(np.isfinite(jac.full()))
    tq, jac = tq_function([0.0, 0.0])
    assert np.allclose(tq.full(), 0.0) and np.all(np.isfinite(jac.full()))


def test_four_quadrant_thrust_signs(tq_function):
    """Full astern revolutions with the ship ahead (second quadrant) push astern; bollard ahead
    pushes ahead, bollard astern astern; a stopped propeller is dragged with the flow."""
    for V in (0.5, 2.0, 5.0, 8.0):
        assert float(tq_function([V, -2.0])[0][0]) < 0  # crash stop
        assert float(tq_function([-V, 2.0])[0][0]) > 0  # ahead revolutions, going astern
        assert float(tq_function([V, 0.0])[0][0]) < 0  # locked propeller, drag aft
        assert float(tq_function([-V, 0.0])[0][0]) > 0
    assert float(tq_function([0.0, 2.0])[0][0]) > 0
    assert float(tq_function([0.0, -2.0])[0][0]) < 0
    assert float(tq_function([0.0, 2.0])[0][1]) > 0  # torque resists rotation
    assert float(tq_function([0.0, -2.0])[0][1]) < 0


def test_direction_cosine_floor_changes_nothing_away_from_rest():
    """The floor eps^2 exp(-r^2/eps^2) vanishes away from rest: at a service point (V_A 6 m/s,
    2 rps, D 5 m) the thrust equals the unfloored series to 1e-12 relative (roundoff)."""
    char = FOURQ_B4_70
    T0, _ = thrust_torque(char, 6.0, 2.0, 5.0, 1025.0, 0.0)
    T1, _ = thrust_torque(char, 6.0, 2.0, 5.0, 1025.0, 0.04)
    assert T1 == pytest.approx(T0, rel=1e-12)
    beta = math.atan2(6.0, K07 * 2.0 * 5.0)
    ct = curve(char, beta)[0]
    assert T0 == pytest.approx(ct * 0.5 * 1025 * (36 + (K07 * 10) ** 2) * math.pi * 25 / 4,
                               rel=1e-12)


# -- 3. correction to a known propeller --------------------------------------------------
@pytest.fixture(scope="module")
def kvlcc2_known():
    r = REF["kvlcc2_known_propeller"]
    return KnownPolynomial(r["k0"], r["k1"], r["k2"])


def test_corrected_curve_matches_known_propeller_in_first_quadrant(kvlcc2_known):
    """Tolerance 1e-4 of K_T (0.03 % of the bollard value): fit residual plus window."""
    corr = Corrected4Q(FOURQ_B4_70, kvlcc2_known, thrust_only=True)
    J = np.linspace(0.0, kvlcc2_known.J_max, 101)
    kt, kq = first_quadrant(corr, J)
    assert np.max(np.abs(kt - kvlcc2_known.K_T(J))) < 1e-4
    # thrust only: the torque stays that of the base
    assert np.allclose(kq, first_quadrant(FOURQ_B4_70, J)[1])


def test_corrected_bseries_matches_polynomial_and_leaves_other_quadrants():
    known = BSeries(5, 0.75, 0.8)
    corr = design_characteristic(known)
    J = np.linspace(0.0, known.J_max, 101)
    kt, kq = first_quadrant(corr, J)
    assert np.max(np.abs(kt - known.K_T(J))) < 1e-4
    assert np.max(np.abs(kq - known.K_Q(J))) < 2e-5
    # second and third quadrants (and deep into the fourth): the base, untouched (1e-6)
    beta = np.concatenate([np.linspace(-math.pi, -0.3, 300), np.linspace(math.pi / 2, math.pi,
                                                                         200)])
    for a, b in zip(curve(corr, beta), curve(corr.base, beta)):
        assert np.max(np.abs(a - b)) < 1e-6


@pytest.mark.parametrize("make", [lambda k: Corrected4Q(FOURQ_B4_70, k, thrust_only=True),
                                  lambda k: design_characteristic(Ka470Nozzle19A(1.175))])
def test_corrected_curve_continuous_across_quadrant_boundaries(make, kvlcc2_known):
    """No jump anywhere on -pi..pi, in particular at beta = 0, beta_max, pi/2 and pi: on a
    grid of 1e-4 rad no step changes C_T* or C_Q* by more than 1e-3 (slopes stay below 10,
    a jump of the correction would be 100 times larger), and the series is periodic."""
    char = make(kvlcc2_known)
    beta = np.linspace(-math.pi, math.pi, 62832)
    for c in curve(char, beta):
        assert np.max(np.abs(np.diff(c))) < 1e-3
        assert c[0] == pytest.approx(c[-1], abs=1e-9)


# -- 4. controllable pitch ---------------------------------------------------------------
@pytest.fixture(scope="module")
def cpp():
    return BladeAngleCPP(design_characteristic(BSeries(4, 0.65, 1.0)), 1.0)


def test_cpp_at_design_pitch_is_the_design_curve(cpp):
    beta = np.linspace(-math.pi, math.pi, 721)
    for a, b in zip(curve(cpp, beta, pitch=1.0), curve(cpp.design, beta)):
        assert np.max(np.abs(a - b)) < 1e-12


def test_cpp_thrust_falls_monotonically_with_pitch(cpp):
    pitches = np.linspace(1.0, -1.0, 41)
    for J in (0.0, 0.3, 0.6, 0.9):
        kt = [float(first_quadrant(cpp, J, pitch=p)[0]) for p in pitches]
        assert np.all(np.diff(kt) < 0), J


def test_cpp_zero_pitch_small_thrust_negative_pitch_astern(cpp):
    """Zero pitch at J = 0: |K_T| below 10 % of the design bollard K_T (the design blade's
    camber still lifts a little; about 5 % here). Negative pitch: astern thrust."""
    kt_design = float(first_quadrant(cpp, 0.0, pitch=1.0)[0])
    assert abs(float(first_quadrant(cpp, 0.0, pitch=0.0)[0])) < 0.10 * kt_design
    for p in (-0.25, -0.5, -0.8):
        for J in (0.0, 0.3, 0.6):
            assert float(first_quadrant(cpp, J, pitch=p)[0]) < 0


def test_cpp_pitch_settings_interpolation(cpp):
    """Curves precomputed at five settings and interpolated in pitch (seed 001): exact at the
    settings; between them within 0.03 of K_T of the blade-angle model they were made from
    (interpolation error of a degree-4 polynomial in pitch over -1..1; 2 % of the largest |K_T|,
    1.8 at p = -0.75, J = 1)."""
    settings = {p: Rotated(cpp.design, cpp.dphi(p)) for p in (-1.0, -0.5, 0.0, 0.5, 1.0)}
    interp = PitchSettings(settings)
    J = np.linspace(0.0, 1.0, 11)
    for p in settings:
        assert np.allclose(first_quadrant(interp, J, pitch=p)[0],
                           first_quadrant(cpp, J, pitch=p)[0], atol=1e-12)
    for p in (-0.75, -0.25, 0.25, 0.75):
        a = first_quadrant(interp, J, pitch=p)[0]
        b = first_quadrant(cpp, J, pitch=p)[0]
        assert np.max(np.abs(a - b)) < 0.03


# -- 4b. controllable pitch from blade-element momentum theory ----------------------------
def test_momentum_thrust_covers_every_state_continuously():
    """Momentum theory in the propeller state, Glauert's empirical curve (Buhl's form) in the
    turbulent-wake state, the assumed join to hover beyond a = 1: continuous (also through
    V_A = 0 and at a = 0.4 and 1), increasing in w, odd in (w, V_A)."""
    mt = momentum_thrust
    # propeller state and hover: 2 (V + w) w
    assert mt(0.3, 1.0) == pytest.approx(2 * 1.3 * 0.3)
    assert mt(0.5, 0.0) == pytest.approx(0.5)
    # windmill brake state: C_T = 4 a (1 - a) on (1/2) V^2, Glauert's curve gives 2 at a = 1
    assert mt(-0.2, 1.0) == pytest.approx(-0.5 * 4 * 0.2 * 0.8)
    assert mt(-1.0, 1.0) == pytest.approx(-0.5 * 2.0)
    # C_T keeps rising with the induction beyond a = 1 instead of momentum theory's fall
    a = np.linspace(0.0, 5.0, 50001)
    C_T = -mt(-a, 1.0) / 0.5
    assert np.all(np.diff(C_T) > 0)
    # value and slope continuous at a = 0.4 and 1: the second differences stay at the
    # curvature's 1e-7 (a slope break of 0.01 would give 1e-6, a jump far more)
    assert np.max(np.abs(np.diff(C_T, 2))) < 1e-6
    # continuous through V_A = 0 at fixed w, on both sides, and odd
    for w in (0.3, -0.3):
        V = np.linspace(-1e-3, 1e-3, 201)
        t = mt(w, V)
        assert np.max(np.abs(t - 2 * w * abs(w))) < 2e-3
    w, V = np.meshgrid(np.linspace(-2, 2, 41), np.linspace(-2, 2, 41))
    assert np.allclose(mt(-w, -V), -mt(w, V))


def test_flat_plate_blend_limits():
    args = dict(alpha0=math.radians(-2), lift_slope=2.5, C_D0=0.006, k_D=1.7, C_Dmax=1.13,
                stall=math.radians(35), width=math.radians(6))
    C_L, C_D = flat_plate_blend(np.radians([-2.0, 3.0]), **args)
    # (the flat-plate share is 1e-5 there: the blend's tanh tail)
    assert C_L[0] == pytest.approx(0.0, abs=1e-6) and C_D[0] == pytest.approx(0.006, abs=1e-6)
    assert C_L[1] == pytest.approx(2.5 * math.radians(5), rel=1e-4)
    # broadside and reversed flow: the flat plate
    C_L, C_D = flat_plate_blend(np.radians([90.0, -90.0, 180.0]), **args)
    assert np.allclose(C_L, 0.0, atol=1e-6) and np.allclose(C_D, [1.136, 1.136, 0.006])


@pytest.fixture(scope="module")
def bem_cpp():
    return BladeElementCPP(4, 0.65, 1.0)


def test_blade_element_cpp_calibration_and_design_curve(bem_cpp):
    """Calibrated to the B4-65 P/D 1.0 at design pitch within 5 % of the largest K_T, K_Q, with
    lifting-surface-like factors (eta_L well below 1, the camber's effect reduced, a small
    profile drag); with the seed's correction the design curve is exact (Corrected4Q)."""
    cal = bem_cpp.calibration
    assert cal["residual"] < 0.05
    assert 0.25 < cal["eta_L"] < 0.6 and 0.2 < cal["k_camber"] < 1.0
    assert 0.002 < cal["C_D0"] < 0.015
    known = bem_cpp.known
    J = np.linspace(0.0, known.J_max, 61)
    kt, kq = first_quadrant(bem_cpp, J, pitch=1.0)
    assert np.max(np.abs(kt - known.K_T(J))) < 2e-4
    assert np.max(np.abs(kq - known.K_Q(J))) < 5e-5
    assert 1.1 < bem_cpp.aspect_ratio < 1.5 and bem_cpp.C_Dmax == pytest.approx(
        1.11 + 0.018 * bem_cpp.aspect_ratio)


def test_blade_element_cpp_series_between_the_fitting_points(bem_cpp):
    """The smooth series against the BEM model on a grid between its fitting points, over the
    operating range (n > 0, pitch -0.8..1.05): rms within 0.006 of C_T* and 0.001 of C_Q*
    (largest |C_T*| about 0.45, |C_Q*| 0.1), largest errors (at stall corners) 0.05, 0.006."""
    beta = np.radians(np.arange(-89.5, 90.0, 1.0))
    pitch = np.linspace(-0.8, 1.05, 38)
    B, Pt = np.meshgrid(beta, pitch, indexing="ij")
    CT, CQ = bem_cpp.open_water(B, Pt)
    fT, fQ = bem_cpp.series(np.cos(B), np.sin(B), Pt)
    assert np.sqrt(np.mean((fT - CT) ** 2)) < 0.006 and np.max(np.abs(fT - CT)) < 0.05
    assert np.sqrt(np.mean((fQ - CQ) ** 2)) < 0.001 and np.max(np.abs(fQ - CQ)) < 0.006


def test_blade_element_cpp_off_design_physics(bem_cpp, cpp):
    """Against the blade-angle model (`cpp`, same propeller): thrust still falls monotonically
    with pitch; zero pitch at J = 0 gives small thrust and 5-12 % of the design bollard
    torque (the no-load loss of a CPP at full revolutions); at J = 0.6 the propeller
    wind-mills (K_Q < 0) over a band of reduced pitch and at zero pitch brakes with a thrust
    coefficient on V_A of order one (Glauert's turbulent-wake state: 0.7-2), where the blade
    angle model, whose induced velocities are not recomputed, brakes with about 3; at full astern
    pitch (-0.7) it absorbs at most 1.5 times the design torque at that J (the blade-angle
    model: 3.5 times)."""
    kt_d, kq_d = first_quadrant(bem_cpp, 0.0, pitch=1.0)
    pitches = np.linspace(1.0, -1.0, 41)
    for J in (0.0, 0.3, 0.6, 0.9):
        kt = [float(first_quadrant(bem_cpp, J, pitch=p)[0]) for p in pitches]
        assert np.all(np.diff(kt) < 0), J
    kt0, kq0 = first_quadrant(bem_cpp, 0.0, pitch=0.0)
    assert abs(kt0) < 0.08 * kt_d and 0.05 * kq_d < kq0 < 0.12 * kq_d
    J = 0.6
    kq = np.array([float(first_quadrant(bem_cpp, J, pitch=p)[1]) for p in pitches])
    wind = pitches[kq < 0]
    assert wind.size and 0.0 < wind.min() and wind.max() < 0.6
    for char, lo, hi in ((bem_cpp, 0.7, 2.0), (cpp, 2.5, 4.0)):
        kt = float(first_quadrant(char, J, pitch=0.0)[0])
        C_Th = -kt / (math.pi / 8 * J**2)  # braking thrust over (rho/2) V_A^2 pi D^2 / 4
        assert lo < C_Th < hi, char.name
    kq_design = float(first_quadrant(bem_cpp, J, pitch=1.0)[1])
    assert float(first_quadrant(bem_cpp, J, pitch=-0.7)[1]) < 1.5 * kq_design
    assert float(first_quadrant(cpp, J, pitch=-0.7)[1]) > 3.0 * kq_design


def test_blade_element_cpp_on_sx_is_finite_with_derivatives(bem_cpp):
    c, s, p = ca.SX.sym("c"), ca.SX.sym("s"), ca.SX.sym("p")
    CT, CQ = bem_cpp.coefficients(c, s, p)
    out = ca.vertcat(CT, CQ)
    F = ca.Function("F", [c, s, p], [out, ca.jacobian(out, ca.vertcat(c, s, p))])
    for beta, pitch in ((0.0, 0.0), (0.3, -0.7), (-1.2, 1.2), (3.0, -1.5), (1.57, 2.0)):
        v, J = F(math.cos(beta), math.sin(beta), pitch)
        assert np.all(np.isfinite(v.full())) and np.all(np.isfinite(J.full()))
        a, b = bem_cpp.coefficients(math.cos(beta), math.sin(beta), pitch)
        assert float(v[0]) == pytest.approx(float(a), rel=1e-12, abs=1e-15)


def test_oblique_inflow_loads_the_exposed_shaft():
    """Twin CPP shafts with oblique_inflow: in a drift with the stern moving to port the
    port shaft is exposed to the cross flow (gamma_P_windward) and the starboard one sits in
    the hull's lee (gamma_P_leeward); the exposed one absorbs more torque and gives more
    thrust. Equal fractions: equal shafts; no drift: no change; the mirror drift swaps them."""
    char = BladeElementCPP(4, 0.65, 1.0)
    obl = {"x_P_oblique": -0.5, "gamma_P_windward": 1.0, "gamma_P_leeward": 0.35,
           "source": "test value"}
    params = shaft_parameters(D_P=3.0, y_P=[-5.0, 5.0], w_P0=0.3, t_P=0.2, cpp=True,
                                dphi_gain=False, oblique=obl, source="test value")
    ship = _ship(ShaftPropellers(char, n_shafts=2, cpp=True, oblique_inflow=True), params)
    assert "cpp_dphi_gain" not in ship.params
    u = ship.controls(0.0, 3.0)
    a = ship.aux_values(_state(ship, 4.0, -1.5, 0.0), u)  # stern moving to port
    assert a["v_c_1"] == pytest.approx(-1.5, rel=1e-6)
    assert a["v_c_2"] == pytest.approx(-0.35 * 1.5, rel=1e-6)
    assert a["torque_1"] > a["torque_2"] and a["thrust_1"] > a["thrust_2"]
    b = ship.aux_values(_state(ship, 4.0, 1.5, 0.0), u)
    assert b["torque_2"] == pytest.approx(a["torque_1"], rel=1e-12)
    straight = ship.aux_values(_state(ship, 4.0), u)
    plain = _ship(ShaftPropellers(char, n_shafts=2, cpp=True), params)
    assert straight["torque_1"] == pytest.approx(
        plain.aux_values(_state(plain, 4.0), plain.controls(0.0, 3.0))["torque_1"], rel=1e-12)
    # the yaw rate adds x_P L r to the cross flow at the propellers
    c = ship.aux_values(_state(ship, 4.0, 0.0, 0.02), u)
    assert c["v_c_1"] == pytest.approx(-0.5 * 100.0 * 0.02, rel=1e-6)
    same = ship.with_params(gamma_P_leeward=1.0).aux_values(_state(ship, 4.0, -1.5, 0.0), u)
    assert same["torque_1"] == pytest.approx(same["torque_2"], rel=1e-12)


# -- 5. ducted and tabulated propulsors -------------------------------------------------
def test_ka470_nozzle_physics():
    """Ka4-70/19A at HERSO 1's P/D 1.175 (coefficients unverified, so physics is checked):
    the accelerating nozzle's own thrust is positive at heavy loading and negative at light
    loading (Oosterveld 1970); the ducted propeller beats the open B4-70 of the same pitch in
    bollard thrust and in efficiency at heavy loading (J = 0.3), and peaks below 0.7."""
    ka, b = Ka470Nozzle19A(1.175), BSeries(4, 0.70, 1.175)
    assert ka.K_T_nozzle(0.0) > 0 and ka.K_T_nozzle(0.95 * ka.J_max) < 0
    assert ka.K_T(0.0) > b.K_T(0.0)

    def eta(c, J):
        return J * c.K_T(J) / (2 * math.pi * c.K_Q(J))

    assert eta(ka, 0.3) > eta(b, 0.3)
    J = np.linspace(0.05, 0.95 * ka.J_max, 200)
    assert 0.5 < np.max(eta(ka, J)) < 0.7


@pytest.mark.parametrize("kw, bad", [({"P_D": 1.5}, "1.5"), ({"P_D": 0.55}, "0.55"),
                                     ({"P_D": 1.175, "Z": 5}, "5 bladed")])
def test_ka470_validity(kw, bad):
    with pytest.raises(UserError) as err:
        Ka470Nozzle19A(**kw)
    assert bad in str(err.value)


@pytest.fixture(scope="module")
def pump():
    # HERSO 1: D 1.55 m, 393 rpm (seed 002 Table 1); wake 0.25 assumed for the test
    return pump_propeller_scenario(Ka470Nozzle19A(1.175), D=1.55, n=393 / 60, w=0.25)


def test_pump_scenario_equal_in_design_range_more_thrust_slow_less_fast(pump):
    orig = Ka470Nozzle19A(1.175)
    lo, hi = pump.J_design
    rows = pump.J[(pump.J >= lo) & (pump.J <= hi)]
    assert rows.size >= 2
    for J in rows:  # the table rows in the design range: equal
        assert pump.K_T_table[pump.J == J][0] == pytest.approx(orig.K_T(J), rel=1e-12)
    for J in np.linspace(lo, hi, 7):  # between rows: the spline rings a little (1e-3) from
        assert pump.K_T(J) == pytest.approx(orig.K_T(J), rel=1e-3)  # the joints nearby
        assert pump.K_Q(J) == pytest.approx(orig.K_Q(J), rel=1e-4)
    assert pump.K_T(0.0) == pytest.approx(1.10 * orig.K_T(0.0), rel=1e-9)
    assert pump.K_T(pump.J_high) < 0.95 * orig.K_T(pump.J_high)


def test_tabulated_propulsor_in_four_quadrants(pump):
    """The table enters the SX model through the correction: it matches the table's spline in
    the first quadrant within 4e-3 of K_T (about 1 % where the scenario's assumed loss sets in
    over 0.08 of J: the degree-16 smooth fit rounds that corner; elsewhere far closer)."""
    char = design_characteristic(pump)
    J = np.linspace(0.0, pump.J_max, 81)
    kt, kq = first_quadrant(char, J)
    assert np.max(np.abs(kt - pump.K_T(J))) < 4e-3
    assert np.max(np.abs(kq - pump.K_Q(J))) < 1e-4
    assert np.allclose(pump.K_T(pump.J), pump.K_T_table)


def test_casadi_bspline_on_sx_is_zero_outside_its_grid():
    """Why the table is not a casadi bspline interpolant: on SX it works, but returns 0
    outside the grid (casadi 3.8), which a propeller curve must never do."""
    f = ca.interpolant("f", "bspline", [np.linspace(0.0, 1.0, 6)], np.linspace(1.0, 2.0, 6))
    x = ca.SX.sym("x")
    g = ca.Function("g", [x], [f(x)])
    assert float(g(0.5)) == pytest.approx(1.5)
    assert float(g(1.5)) == 0.0


# -- 6. components in a built Ship ------------------------------------------------------
class Resistance(Component):
    """A minimal hull for the component tests: X = -R u |u|, Y = -Y v |v|, N = -N_r r |r|,
    smoothed like the MMG hull."""

    name = "test_hull"
    requires = ("R_u", "Y_vv", "N_rr")

    def forces(self, ctx):
        u, v, r = ctx.vars["u_r"], ctx.vars["v_r"], ctx.x["r"]
        e = ctx.const["U_eps"]
        return (-ctx.p["R_u"] * u * ca.sqrt(u**2 + e**2), -ctx.p["Y_vv"] * v * ca.sqrt(v**2 + e**2),
                -ctx.p["N_rr"] * r * ca.sqrt(r**2 + 1e-6))


def _ship(prop, params, bow=False, L=100.0, D=3.0):
    src = "test value"
    base = [Parameter(n, v, "-", None, None, src) for n, v in
            (("m_x", 0.02), ("m_y", 0.2), ("J_z", 0.01), ("x_G", 0.0), ("k_zG", 0.25),
             ("tau_R", 1.0), ("R_u", 2.0e4), ("Y_vv", 2.0e5), ("N_rr", 1.0e9))]
    comps = [Resistance(), prop]
    if bow:
        base += bow_thruster_parameters(T_max=1.0e5, x_BT=40.0, source=src)
        comps.append(BowThruster())
    const = {"L": L, "d": 5.0, "rho": 1025.0, "mass": 1.0e7, **smoothing_widths(L, D)}
    return Ship.build(name="test", case=None, title="test", particulars={},
                      params=base + params, components=comps, const=const, U_service=7.0,
                      delta_max=0.6, rudder_rate_default=0.04, has_astern=True)


@pytest.fixture(scope="module")
def design():
    return design_characteristic(BSeries(4, 0.65, 1.0))


@pytest.fixture(scope="module")
def single(design):
    params = shaft_parameters(D_P=3.0, y_P=[0.0], w_P0=0.3, t_P=0.2, source="test value")
    return _ship(ShaftPropellers(design), params)


@pytest.fixture(scope="module")
def twin_cpp(cpp):
    params = shaft_parameters(D_P=3.0, y_P=[-5.0, 5.0], w_P0=0.3, t_P=0.2, cpp=True,
                                pitch_servo=True, source="test value")
    return _ship(ShaftPropellers(cpp, n_shafts=2, cpp=True, pitch_servo=True), params,
                 bow=True)


def _state(ship, u=0.0, v=0.0, r=0.0, pitch=1.0):
    x = ship.initial_state(0.0)
    x[:3] = [u, v, r]
    for i, n in enumerate(ship.state_names):
        if n.startswith("pitch_"):
            x[i] = pitch
    return x


def test_single_screw_self_propulsion_and_published_outputs(single, design):
    """The steady point exists; the published K_T equals the open-water K_T at the published
    advance ratio (1e-4: K_T divides by n^2 + n_eps^2, n_eps^2/n^2 = 3e-5 here), thrust minus
    deduction balances resistance."""
    n = single.self_propulsion_rps(7.0)
    a = single.aux_values(_state(single, 7.0), single.controls(0.0, n))
    J = a["u_P"] / (n * 3.0)
    assert a["u_P"] == pytest.approx(7.0 * 0.7, rel=1e-6)
    assert a["K_T"] == pytest.approx(float(first_quadrant(design, J)[0]), rel=1e-4)
    assert a["torque_1"] > 0 and a["thrust"] == a["thrust_1"] == a["thrust_total"]
    assert a["X_P"] == pytest.approx(0.8 * a["thrust"], rel=1e-9)
    resistance = 2.0e4 * 7.0 * math.sqrt(49.0 + single.const["U_eps"] ** 2)
    assert (1 - 0.2) * a["thrust"] == pytest.approx(resistance, rel=1e-9)


def test_crash_stop_revolutions_brake_the_ship(single):
    n = single.self_propulsion_rps(7.0)
    a = single.aux_values(_state(single, 7.0), single.controls(0.0, -n))
    assert a["thrust"] < 0 and a["X_P"] < 0


def test_finite_at_rest_with_exact_derivatives(twin_cpp):
    x, u = ca.SX.sym("x", twin_cpp.nx), ca.SX.sym("u", twin_cpp.nu)
    p, e = twin_cpp.params.values, np.zeros(twin_cpp.ne)
    f = twin_cpp.rhs(x, u, p, e)
    jac = ca.Function("j", [x, u], [ca.jacobian(f, ca.vertcat(x, u))])
    x0 = _state(twin_cpp)
    for u0 in (twin_cpp.controls(), twin_cpp.controls(0.0, 2.0), twin_cpp.controls(0.0, -2.0)):
        assert np.all(np.isfinite(twin_cpp.xdot(x0, u0)))
        assert np.all(np.isfinite(jac(x0, u0).full()))


def test_derivatives_match_finite_differences(twin_cpp):
    """AD Jacobian of the right-hand side against central differences at a manoeuvring point
    (rel. 1e-5: differences of step 1e-6 carry about 1e-8 of truncation and roundoff)."""
    x, u = ca.SX.sym("x", twin_cpp.nx), ca.SX.sym("u", twin_cpp.nu)
    p, e = twin_cpp.params.values, np.zeros(twin_cpp.ne)
    z = ca.vertcat(x, u)
    F = ca.Function("F", [z], [twin_cpp.rhs(x, u, p, e)])
    Jf = ca.Function("J", [z], [ca.jacobian(F(z), z)])
    x0 = _state(twin_cpp, 5.0, 0.3, 0.01, pitch=0.8)
    u0 = twin_cpp.controls(0.1, 2.0, dn_cmd_2=-0.3, dpitch_cmd_1=-0.4, bow_thruster=0.5)
    z0 = np.concatenate([x0, u0])
    J_ad = Jf(z0).full()
    h = 1e-6
    for j in range(z0.size):
        dz = np.zeros_like(z0)
        dz[j] = h * max(1.0, abs(z0[j]))
        fd = (F(z0 + dz).full() - F(z0 - dz).full()).ravel() / (2 * dz[j])
        assert np.allclose(J_ad[:, j], fd, rtol=1e-5, atol=1e-8 * max(1.0, np.abs(fd).max()))


def test_twin_screw_yaw_moment_sign(twin_cpp):
    """Port shaft (y < 0) ahead, starboard stopped: the bow turns to starboard (N > 0; the
    stopped propeller's drag adds to it); the mirror image turns it to port; equal shafts give
    no moment; N = -sum y_k X_k."""
    x = _state(twin_cpp, 3.0)
    aux = twin_cpp.aux_values
    port = aux(x, twin_cpp.controls(0.0, 2.0, dn_cmd_2=-2.0))
    stbd = aux(x, twin_cpp.controls(0.0, 2.0, dn_cmd_1=-2.0))
    both = aux(x, twin_cpp.controls(0.0, 2.0))
    assert port["N_P"] > 0 and stbd["N_P"] == pytest.approx(-port["N_P"], rel=1e-9)
    assert abs(both["N_P"]) < 1e-9 * abs(port["N_P"])
    assert port["X_P_2"] < 0
    assert port["N_P"] == pytest.approx(5.0 * (port["X_P_1"] - port["X_P_2"]), rel=1e-9)


def test_cpp_controls_state_and_published_pitch(twin_cpp):
    assert twin_cpp.state_names[-2:] == ("pitch_1", "pitch_2")
    assert {"dn_cmd_1", "dn_cmd_2", "dpitch_cmd_1", "dpitch_cmd_2", "bow_thruster"} <= set(
        twin_cpp.control_names)
    x = _state(twin_cpp, 6.0)
    a = twin_cpp.aux_values(x, twin_cpp.controls(0.0, 2.0))
    assert a["pitch_pct_1"] == pytest.approx(100.0) and a["pitch_pct_2"] == pytest.approx(100.0)
    # order full astern pitch (-0.8 of design): the blades turn at the servo's rate limit
    xd = twin_cpp.xdot(x, twin_cpp.controls(0.0, 2.0, dpitch_cmd_1=-1.8, dpitch_cmd_2=-1.8))
    rate = twin_cpp.params["pitch_rate"].value
    assert xd[-1] == pytest.approx(-rate, rel=1e-6)
    # at astern pitch with ahead revolutions the ship is braked
    xa = _state(twin_cpp, 6.0, pitch=-0.6)
    assert twin_cpp.aux_values(xa, twin_cpp.controls(0.0, 2.0))["X_P"] < 0


def test_wake_and_thrust_deduction_switch_ahead_astern(single):
    n = 2.0
    ahead = single.aux_values(_state(single, 4.0), single.controls(0.0, n))
    astern = single.aux_values(_state(single, -4.0), single.controls(0.0, n))
    assert ahead["u_P"] == pytest.approx(4.0 * 0.7, rel=1e-9)
    assert astern["u_P"] == pytest.approx(-4.0, rel=1e-9)  # w_P_astern = 0
    reverse = single.aux_values(_state(single, 4.0), single.controls(0.0, -n))
    assert reverse["X_P"] == pytest.approx(reverse["thrust"], rel=1e-9)  # t_P_astern = 0


def test_bow_thruster_force_lever_and_loss_with_speed(twin_cpp):
    at_rest = twin_cpp.aux_values(_state(twin_cpp), twin_cpp.controls(bow_thruster=1.0))
    assert at_rest["Y_BT"] == pytest.approx(1.0e5) and at_rest["N_BT"] == pytest.approx(4.0e6)
    fast = twin_cpp.aux_values(_state(twin_cpp, 6.0), twin_cpp.controls(0.0, 2.0,
                                                                        bow_thruster=-1.0))
    assert fast["Y_BT"] < 0 and fast["N_BT"] < 0
    assert fast["BT_effectiveness"] == pytest.approx(0.3, abs=1e-6)


def test_corrected_four_quadrant_reproduces_the_mmg_propeller_ship(kvlcc2_known):
    """KVLCC2 L7 with the MMG propeller replaced by a ShaftPropellers on the B4-70 four-
    quadrant series corrected to the KVLCC2 K_T polynomial (with the MMG wake model): the same
    self-propulsion revolutions and the same accelerations in a turn (1e-4 relative: the
    correction's fit and the smoothing floors differ), but valid astern."""

    mmg = load_ship("kvlcc2_l7")
    ts = load_trialset("kvlcc2_l7")

    def particular(k):
        return ts.particular(k, None)

    params = list(kvlcc2_parameters("trialdata/kvlcc2_l7.yaml", particular, mmg.L,
                                     mmg.U_service))
    extra = [q for q in shaft_parameters(D_P=mmg.params["D_P"].value, y_P=[0.0], w_P0=0.4,
                                           t_P=0.22, source="test")
             if q.name not in {p.name for p in params}]
    char = Corrected4Q(FOURQ_B4_70, kvlcc2_known, thrust_only=True)
    ship = Ship.build(name="kvlcc2_4q", case=None, title="", particulars={},
                      params=params + extra,
                      components=[MmgHull(), ShaftPropellers(char, mmg_wake=True), MmgRudder()],
                      const=mmg.const, U_service=mmg.U_service, delta_max=mmg.delta_max,
                      rudder_rate_default=mmg.rudder_rate_default, has_astern=True)
    assert isinstance(mmg.components[1], MmgPropeller)
    n_mmg, n_4q = mmg.self_propulsion_rps(1.179), ship.self_propulsion_rps(1.179)
    assert n_4q == pytest.approx(n_mmg, rel=1e-4)
    x = mmg.initial_state(1.1)
    x[1:3] = [-0.05, 0.02]
    x[6] = math.radians(20)
    a, b = mmg.xdot(x, mmg.controls(0.3, n_mmg)), ship.xdot(x, ship.controls(0.3, n_mmg))
    assert np.allclose(a[:3], b[:3], rtol=1e-4, atol=1e-6 * np.abs(a[:3]).max())
    # and it can go astern: a crash stop brakes
    assert ship.aux_values(ship.initial_state(1.179), ship.controls(0.0, -n_mmg))["X_P"] < 0


def test_shaft_component_rejects_mismatched_pitch_model(cpp, design):
    with pytest.raises(ValueError, match="pitch-dependent"):
        ShaftPropellers(design, cpp=True)
    with pytest.raises(ValueError, match="needs cpp=True"):
        ShaftPropellers(cpp)
    with pytest.raises(ValueError, match="pitch_servo"):
        ShaftPropellers(design, pitch_servo=True)
