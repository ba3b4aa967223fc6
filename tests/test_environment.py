"""Environment components (models/wind.py, waves.py, shallow_water.py): wind (Isherwood 1972), mean
wave drift, shallow water. Checks the sign conventions of the contract (X forward, Y to starboard, N
to starboard; wind and waves come FROM their direction), exact zeros in calm deep water (the
model with these components is the model without them, to the bit), published table values,
wall-sided limits, smoothness (AD against finite differences) and the validity flags."""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.special import i1, k1

from shipident.models import ParameterSet
from shipident.models.mmg import MmgPropeller, MmgRudder
from shipident.models.parameters import Parameter
from shipident.models.shallow_water import (
    FN_H_MAX,
    H_OVER_T_MIN,
    ShallowWaterHull,
    depth_ratio,
    lackenby_resistance_factor,
    lackenby_speed_loss,
    shallow_water_factors,
    shallow_water_validity,
)
from shipident.models.ship import CONTROLS, CORE_STATES, ENV, Component, Context, Ship, flow
from shipident.models.waves import WaveDrift, ursell_reflection, wave_drift, wave_parameters
from shipident.models.wind import (
    ISHERWOOD_ANGLES_DEG,
    IsherwoodWind,
    isherwood_coefficients,
    wind_parameters,
)
from shipident.ships import load_ship

pytestmark = pytest.mark.integration

DEG = math.pi / 180
G = 9.81


@pytest.fixture(scope="module")
def base():
    return load_ship("kvlcc2")


@pytest.fixture(scope="module")
def dims(base):
    L, T = base.const["L"], base.const["d"]
    return {"L": L, "T": T, "B": base.particulars["B_m"], "Cb": base.particulars["Cb"],
            "L_oa": L, "rho": base.const["rho"]}


@pytest.fixture(scope="module")
def env_params(dims):
    return wind_parameters(dims["L_oa"], dims["B"]) + wave_parameters()


@pytest.fixture(scope="module")
def env_ship(base, dims, env_params):
    """KVLCC2 with every environment component: the shallow-water hull instead of MmgHull."""
    comps = [ShallowWaterHull(B=dims["B"], Cb=dims["Cb"]), MmgPropeller(), MmgRudder(),
             IsherwoodWind(B=dims["B"], L_oa=dims["L_oa"]), WaveDrift(B=dims["B"])]
    return Ship.build(name=base.name, case=None, title=base.title, particulars=base.particulars,
                      params=ParameterSet(list(base.params) + env_params), components=comps,
                      const=base.const, U_service=base.U_service, delta_max=base.delta_max,
                      rudder_rate_default=base.rudder_rate_default, has_astern=base.has_astern)


def component_function(component, params, const):
    """A casadi Function (x, u, p, e) -> [X, Y, N] of one component behind
    shipident.models.ship.flow."""
    xs = ca.SX.sym("x", len(CORE_STATES))
    us = ca.SX.sym("u", len(CONTROLS))
    ps = ca.SX.sym("p", len(params))
    es = ca.SX.sym("e", len(ENV))
    ctx = Context(dict(zip(CORE_STATES, ca.vertsplit(xs))), dict(zip(CONTROLS, ca.vertsplit(us))),
                  dict(zip([p.name for p in params], ca.vertsplit(ps))),
                  dict(zip(ENV, ca.vertsplit(es))), dict(const))
    flow(ctx)
    X, Y, N = component.forces(ctx)
    return ca.Function("f", [xs, us, ps, es], [ca.vertcat(X, Y, N)]), ctx


def state(u=0.0, v=0.0, r=0.0, psi=0.0, delta=0.0):
    return np.array([u, v, r, 0.0, 0.0, psi, delta])


def env(**values):
    e = np.zeros(len(ENV))
    for k, val in values.items():
        e[ENV.index(k)] = val
    return e


@pytest.fixture(scope="module")
def wind(dims, base):
    params = wind_parameters(dims["L_oa"], dims["B"])
    f, _ = component_function(IsherwoodWind(B=dims["B"], L_oa=dims["L_oa"]), params, base.const)
    pv = np.array([p.value for p in params])
    return lambda x, e: f(x, np.zeros(len(CONTROLS)), pv, e).full().ravel()


@pytest.fixture(scope="module")
def waves(dims, base):
    params = wave_parameters()
    f, _ = component_function(WaveDrift(B=dims["B"]), params, base.const)
    pv = np.array([p.value for p in params])
    return lambda x, e: f(x, np.zeros(len(CONTROLS)), pv, e).full().ravel()


# -- calm deep water is the model without the components ---------------------------------------

def test_calm_deep_water_is_bit_identical(base, env_ship, env_params):
    """No wind, no waves, deep water (depth 0 or negative): every rhs component equal to the bit,
    with and without a current, at rest, ahead, astern, turning, with rudder."""
    p_base = base.params.values
    p_env = np.concatenate([p_base, [p.value for p in env_params]])
    rng = np.random.default_rng(7)
    states = [state(), state(u=7.9), state(u=-2.0, v=0.3, r=-0.004, psi=2.0, delta=-0.3)]
    for _ in range(20):
        states.append(state(u=rng.uniform(-3, 9), v=rng.uniform(-2, 2), r=rng.uniform(-0.01, 0.01),
                            psi=rng.uniform(-7, 7), delta=rng.uniform(-0.6, 0.6)))
    envs = [env(), env(depth=-5.0), env(current_speed=1.5, current_dir=60 * DEG),
            env(current_speed=0.7, current_dir=-2.0, wind_dir=1.0, wave_dir=2.0, wave_length=50.0)]
    for x in states:
        for n in (0.0, 1.3):
            u = base.controls(delta_cmd=0.2, n_cmd=n)
            for e in envs:
                a = base.xdot(x, u, p_base, e)
                b = env_ship.xdot(x, u, p_env, e)
                assert np.array_equal(a, b), (x, n, e, a - b)


def test_environment_inputs_are_declared(env_ship):
    for name in ENV:
        assert name in env_ship.env_modelled
    for name in ("X_wind", "Y_wind", "N_wind", "X_wave", "Y_wave", "N_wave", "T_over_h", "Fn_h",
                 "X_H", "wind_apparent_speed"):
        assert name in env_ship.aux.name_out()


def test_environment_rhs_finite_everywhere(env_ship, env_params, base):
    """Finite at rest, astern, at zero revolutions, in wind, waves and very shallow water, even
    aground (depth below the keel) where the model does not apply but must not break a solver."""
    p = np.concatenate([base.params.values, [q.value for q in env_params]])
    for x in (state(), state(u=-3.0, v=1.0, r=0.01), state(u=8.0, v=-0.5, r=-0.003, psi=1.0)):
        for n in (0.0, 1.5):
            for e in (env(wind_speed=20.0, wind_dir=1.0, wave_height=3.0, wave_length=150.0,
                          wave_dir=-2.0, depth=25.0),
                      env(depth=21.0), env(depth=10.0), env(depth=1e-9), env(wave_height=2.0)):
                xd = env_ship.xdot(x, env_ship.controls(0.3, n), p, e)
                assert np.all(np.isfinite(xd)), (x, n, e)
                J = env_ship.rhs.jacobian()(x, env_ship.controls(0.3, n), p, e, 0)
                assert all(np.all(np.isfinite(np.asarray(m.full()))) for m in J)


# -- wind ------------------------------------------------------------------------------------

def test_head_wind_resists_and_beam_wind_from_starboard_pushes_to_port(wind):
    X, Y, N = wind(state(), env(wind_speed=15.0, wind_dir=0.0))
    assert X < 0 and abs(Y) < 1e-9 * abs(X) and abs(N) < 1e-9 * abs(X) * 320
    X, Y, N = wind(state(), env(wind_speed=15.0, wind_dir=90 * DEG))
    assert Y < 0 and abs(X) < abs(Y)
    # the same wind seen from a ship turned by psi: only the angle off the bow matters
    X2, Y2, N2 = wind(state(psi=1.0), env(wind_speed=15.0, wind_dir=1.0 + 90 * DEG))
    assert np.allclose([X2, Y2, N2], [X, Y, N], rtol=1e-12, atol=1e-9)
    # wind on the starboard bow turns the bow away from it (to port), from the quarter towards
    _, _, N_bow = wind(state(), env(wind_speed=15.0, wind_dir=30 * DEG))
    _, _, N_quarter = wind(state(), env(wind_speed=15.0, wind_dir=150 * DEG))
    assert N_bow < 0 < N_quarter


def test_zero_wind_gives_exactly_zero(wind):
    for x in (state(), state(u=8.0), state(u=-2.0, v=0.7, r=0.01, psi=3.0)):
        for wd in (0.0, 1.0, -2.5):
            assert np.array_equal(wind(x, env(wind_dir=wd)), np.zeros(3))


def test_wind_relative_to_the_moving_ship(wind, dims):
    """Head wind V on a ship making u: the still-air part (u^2) is booked in the hull, the wind
    adds C_X(0) (rho_a/2) A_F ((V + u)^2 - u^2) (ITTC trial-analysis convention)."""
    V, u = 12.0, 7.0
    X, Y, _ = wind(state(u=u), env(wind_speed=V, wind_dir=0.0))
    X10, _, _ = wind(state(), env(wind_speed=10.0, wind_dir=0.0))  # C_X(0) (rho_a/2) A_F 10^2
    # tolerance: the direction regularisation, 9 (WIND_V_EPS / V_A)^2 <= 1e-5 here
    assert X == pytest.approx(X10 * ((V + u) ** 2 - u**2) / 100, rel=2e-5)
    assert abs(Y) < 1e-12 * abs(X)
    # and proportional to V^2 at rest (same tolerance)
    X20, _, _ = wind(state(), env(wind_speed=20.0, wind_dir=0.0))
    assert X20 == pytest.approx(4 * X10, rel=2e-5)


def test_wind_mirror_symmetry(wind):
    for ang in (20, 75, 130, 170):
        a = wind(state(u=5.0), env(wind_speed=14.0, wind_dir=ang * DEG))
        b = wind(state(u=5.0), env(wind_speed=14.0, wind_dir=-ang * DEG))
        assert a[0] == pytest.approx(b[0], rel=1e-12)
        assert a[1] == pytest.approx(-b[1], rel=1e-12)
        assert a[2] == pytest.approx(-b[2], rel=1e-12)


# Rows of Isherwood (1972) Tables (C_X: A0..A6, C_Y: B0..B6, C_N: C0..C5) typed here from the
# transcription in T.I. Fossen's MSS toolbox (GNC/isherwood72.m), independently of the module.
ISHERWOOD_ROWS = {
    30: ((1.965, -4.81, 0.243, -0.154, 0, 0, 0.041), (0.225, 1.38, 0, 0.023, 0, -0.29, 0),
         (0.2258, 0.245, 0, 0, 0, -0.380)),
    60: ((0.913, -4.68, 0, -0.104, 0.482, 0, 0.052), (1.163, 0.96, 0.101, 0, -0.177, -0.88, 0),
         (0.1925, 0.480, 0, 0.0115, 0, -0.546)),
    90: ((0.355, 0, 0, 0, -0.247, 0, 0.018), (0.889, 0, 0.138, 0, 0, -0.66, 0),
         (0.2627, 0, 0, 0, 0, -0.508)),
    140: ((-0.677, 3.64, 0, 0.069, -0.529, 0, -0.032), (0.784, 0, 0.166, 0, -0.209, -0.53, 0.38),
          (0.0256, 0, -0.0422, 0.0100, 0.0889, -0.463)),
    180: ((-2.529, 3.76, -0.174, 0.128, 0, 1.55, 0), (0, 0, 0, 0, 0, 0, 0), (0, 0, 0, 0, 0, 0)),
    0: ((2.152, -5.00, 0.243, -0.164, 0, 0, 0), (0, 0, 0, 0, 0, 0, 0), (0, 0, 0, 0, 0, 0)),
}
TANKER = dict(L_oa=325.0, B=58.0, A_F=1300.0, A_L=3800.0, A_SS=900.0, S=400.0, C=175.0, M=1.0)
RORO = dict(L_oa=195.0, B=26.5, A_F=580.0, A_L=4200.0, A_SS=2500.0, S=480.0, C=95.0, M=2.0)


@pytest.mark.parametrize("geo", [TANKER, RORO], ids=["tanker", "roro"])
def test_isherwood_table_values_at_the_nodes(geo):
    """At the 10 deg nodes the smooth interpolant returns Isherwood's regression exactly
    (tolerance: rounding of the 19x19 interpolation solve, ~1e-13), signs converted to the
    project's convention (drag negative, side force and moment to leeward negative)."""
    L, B = geo["L_oa"], geo["B"]
    qx = [1, 2 * geo["A_L"] / L**2, 2 * geo["A_F"] / B**2, L / B, geo["S"] / L, geo["C"] / L,
          geo["M"]]
    qy = qx[:6] + [geo["A_SS"] / geo["A_L"]]
    for deg, (ax, by, cn) in ISHERWOOD_ROWS.items():
        CX, CY, CN = isherwood_coefficients(deg * DEG, **geo)
        assert CX == pytest.approx(-np.dot(ax, qx), abs=1e-12)
        assert CY == pytest.approx(-np.dot(by, qy), abs=1e-12)
        assert CN == pytest.approx(-np.dot(cn, qx[:6]), abs=1e-12)


@pytest.mark.parametrize("geo", [TANKER, RORO], ids=["tanker", "roro"])
def test_isherwood_interpolant_stays_near_the_table(geo):
    """Between the nodes the trigonometric interpolant stays within 0.06 of a linear
    interpolation of the tabulated regression (its steps between 10 deg nodes are up to 0.3):
    it does not ring."""
    nodes = np.array(ISHERWOOD_ANGLES_DEG, dtype=float)
    at_nodes = np.array([isherwood_coefficients(d * DEG, **geo) for d in nodes])
    fine = np.linspace(0, 180, 721)
    smooth = np.array([isherwood_coefficients(d * DEG, **geo) for d in fine])
    for j, tol in ((0, 0.06), (1, 0.06), (2, 0.012)):
        lin = np.interp(fine, nodes, at_nodes[:, j])
        assert np.max(np.abs(smooth[:, j] - lin)) < tol


def test_wind_ad_matches_finite_differences(dims, base):
    params = wind_parameters(dims["L_oa"], dims["B"])
    f, _ = component_function(IsherwoodWind(B=dims["B"], L_oa=dims["L_oa"]), params, base.const)
    check_ad_vs_fd(f, params, state(u=6.0, v=-0.4, r=0.002, psi=0.3),
                   env(wind_speed=13.0, wind_dir=1.1), ("u", "v", "psi"),
                   ("wind_speed", "wind_dir"))
    # and through rest in no wind, where the force is built from regularised direction cosines
    check_ad_vs_fd(f, params, state(u=1e-3, v=-2e-3), env(wind_speed=1e-3, wind_dir=0.4),
                   ("u", "v"), ("wind_speed",), scale=1e-6)


def check_ad_vs_fd(f, params, x, e, xnames, enames, scale=None):
    """Central differences (step 1e-6 relative, so truncation ~1e-12 and rounding ~1e-10 of the
    force scale) against the exact Jacobian; tolerance 1e-6 of the largest entry."""
    pv = np.array([p.value for p in params])
    u = np.zeros(len(CONTROLS))
    xs, es = ca.SX.sym("x", len(x)), ca.SX.sym("e", len(e))
    J = ca.Function("J", [xs, es], [ca.jacobian(f(xs, u, pv, es), ca.vertcat(xs, es))])
    Jv = J(x, e).full()
    cols = [CORE_STATES.index(n) for n in xnames] + [len(x) + ENV.index(n) for n in enames]
    z0 = np.concatenate([x, e])
    for c in cols:
        h = 1e-6 * max(1.0, abs(z0[c])) if scale is None else scale
        zp, zm = z0.copy(), z0.copy()
        zp[c] += h
        zm[c] -= h
        fp = f(zp[:len(x)], u, pv, zp[len(x):]).full().ravel()
        fm = f(zm[:len(x)], u, pv, zm[len(x):]).full().ravel()
        fd = (fp - fm) / (2 * h)
        ref = np.max(np.abs(Jv[:, c])) + 1e-30
        assert np.allclose(Jv[:, c], fd, rtol=1e-5, atol=1e-6 * ref), (c, Jv[:, c], fd)


# -- waves -----------------------------------------------------------------------------------

def test_head_seas_resist_and_beam_seas_from_starboard_push_to_port(waves):
    X, Y, N = waves(state(u=7.0), env(wave_height=2.0, wave_length=100.0, wave_dir=0.0))
    assert X < 0 and abs(Y) < 1e-12 * abs(X) and abs(N) < 1e-9 * abs(X) * 320
    X, Y, N = waves(state(u=7.0), env(wave_height=2.0, wave_length=100.0, wave_dir=90 * DEG))
    assert Y < 0 and abs(X) < abs(Y)
    X, Y, N = waves(state(), env(wave_height=2.0, wave_length=100.0, wave_dir=180 * DEG))
    assert X > 0  # following seas push ahead
    # the drift turns with the ship: only the direction off the bow matters
    a = waves(state(psi=0.7), env(wave_height=2.0, wave_length=100.0, wave_dir=0.7 + 1.0))
    b = waves(state(), env(wave_height=2.0, wave_length=100.0, wave_dir=1.0))
    assert np.allclose(a, b, rtol=1e-12)


def test_wave_drift_scales_with_height_squared_and_vanishes_without_waves(waves):
    for ang in (0.0, 0.6, 2.0, -1.3):
        f1 = waves(state(), env(wave_height=1.0, wave_length=80.0, wave_dir=ang))
        f3 = waves(state(), env(wave_height=3.0, wave_length=80.0, wave_dir=ang))
        assert np.allclose(f3, 9 * f1, rtol=1e-12, atol=0)
        assert np.array_equal(waves(state(u=5.0), env(wave_length=80.0, wave_dir=ang)),
                              np.zeros(3))
        assert np.array_equal(waves(state(u=5.0), env(wave_dir=ang)), np.zeros(3))


def test_wave_drift_mirror_symmetry(waves):
    for ang in (0.3, 1.2, 2.5):
        a = waves(state(), env(wave_height=2.0, wave_length=120.0, wave_dir=ang))
        b = waves(state(), env(wave_height=2.0, wave_length=120.0, wave_dir=-ang))
        assert a[0] == pytest.approx(b[0], rel=1e-12)
        assert a[1] == pytest.approx(-b[1], rel=1e-12)
        assert a[2] == pytest.approx(-b[2], rel=1e-12)


def test_wall_sided_short_wave_limits():
    """Faltinsen's short-wave drift on a wall-sided hull, (1/2) rho g A^2 sin^2(theta) per unit
    length of illuminated waterline: a wedge bow of half-angle psi_e in head seas gives
    -(1/2) rho g A^2 B sin^2(psi_e); a box in beam seas from starboard -(1/2) rho g A^2 L.
    Short waves (kT = 100) and no motion peak, so the draught factor is 1."""
    L, B, T, rho, H = 320.0, 58.0, 20.8, 1025.0, 2.0
    q = 0.5 * rho * G * (H / 2) ** 2
    lam = 2 * math.pi * T / 100
    kw = dict(L=L, B=B, T=T, rho=rho, C_motion=0.0, lambda_peak=1.1, peak_width=0.3)
    for bow in (0.05, 0.15, 0.3):
        X, Y, N = wave_drift(H, lam, 0.0, bow=bow, stern=0.2, transom=0.4, **kw)
        psi_e = math.atan2(B / 2, bow * L)
        assert X == pytest.approx(-q * B * math.sin(psi_e) ** 2, rel=1e-9)
    X, Y, N = wave_drift(H, lam, 90 * DEG, bow=0.01, stern=0.01, transom=1.0, **kw)
    assert -q * L <= Y <= -0.98 * q * L  # the slivers of bow wedge catch a little less
    assert abs(N) < 0.01 * q * L * L


def test_draught_factor_fits_ursell_reflection():
    """The smooth closed form against Ursell's (1947) |R|^2 = pi^2 I1^2 / (pi^2 I1^2 + K1^2)
    (scipy's Bessel functions): within the documented minimax error 0.011."""
    kT = np.concatenate([np.linspace(0.01, 3, 300), [4.0, 6.0, 8.0]])
    exact = np.pi**2 * i1(kT) ** 2 / (np.pi**2 * i1(kT) ** 2 + k1(kT) ** 2)
    fit = np.array([ursell_reflection(float(x)) for x in kT])
    assert np.max(np.abs(fit - exact)) < 0.011


def test_long_waves_do_not_drift(waves):
    short = waves(state(), env(wave_height=2.0, wave_length=60.0, wave_dir=0.0))[0]
    long_ = waves(state(), env(wave_height=2.0, wave_length=20 * 320.0, wave_dir=0.0))[0]
    assert short < 0 and abs(long_) < 1e-3 * abs(short)


def test_wave_ad_matches_finite_differences(dims, base):
    params = wave_parameters()
    f, _ = component_function(WaveDrift(B=dims["B"]), params, base.const)
    check_ad_vs_fd(f, params, state(u=5.0, psi=0.4),
                   env(wave_height=2.5, wave_length=300.0, wave_dir=1.3),
                   ("psi",), ("wave_height", "wave_length", "wave_dir"))


# -- shallow water -----------------------------------------------------------------------------

def test_deep_water_factors_are_exactly_one(dims):
    T = dims["T"]
    for depth in (0.0, -1.0, -1e6):
        q = depth_ratio(depth, T)
        assert q == 0.0
        f = shallow_water_factors(q, Cb=dims["Cb"], B_over_T=dims["B"] / T,
                                  L_over_T=dims["L"] / T)
        assert all(float(v) == 1.0 for v in f.values()), f
    # and symbolically, evaluated at depth 0
    d = ca.SX.sym("d")
    f = shallow_water_factors(depth_ratio(d, T), Cb=dims["Cb"], B_over_T=dims["B"] / T,
                              L_over_T=dims["L"] / T)
    F = ca.Function("F", [d], [ca.vertcat(*f.values())])
    assert np.array_equal(F(0.0).full().ravel(), np.ones(len(f)))
    dF = ca.Function("dF", [d], [ca.jacobian(ca.vertcat(*f.values()), d)])
    assert np.all(np.isfinite(dF(0.0).full())) and np.all(np.isfinite(dF(1e-9).full()))


def test_depth_ratio_is_draught_over_depth(dims):
    """q = T/h within 1e-6 (the documented regularisation) for h/T >= 1.2; finite and below 1
    even aground."""
    T = dims["T"]
    for hT in (1.2, 1.3, 1.5, 2.0, 3.0, 10.0, 100.0):
        assert depth_ratio(hT * T, T) == pytest.approx(1 / hT, rel=1e-6)
    for depth in (1e-12, 0.01 * T, 0.5 * T, T):
        assert 0.0 < depth_ratio(depth, T) < 1.0


def test_shallow_water_strengthens_the_hull_and_fades_in_deep_water(dims):
    """In very shallow water (h/T = 1.2) the sway and yaw damping and the resistance grow
    (|Y_v|, |N_v|, R_0 up); the corrections fade to 1 as the water deepens."""
    T = dims["T"]
    kw = dict(Cb=dims["Cb"], B_over_T=dims["B"] / T, L_over_T=dims["L"] / T)
    f = shallow_water_factors(depth_ratio(1.2 * T, T), **kw)
    for name in ("Y_v", "N_v", "R_0", "m_y", "J_z"):
        assert f[name] > 1.2, name
    deep = shallow_water_factors(depth_ratio(1e4 * T, T), **kw)
    assert all(abs(float(v) - 1) < 2e-3 for v in deep.values()), deep


def test_shallow_water_hull_applies_the_factors(base, env_ship, env_params, dims):
    """In shallow water the hull's linear sway force at a tiny sway velocity (cubic terms
    negligible: relative 1e-8) scales by the Y_v factor; deep water leaves it unchanged."""
    p = np.concatenate([base.params.values, [q.value for q in env_params]])
    x = state(u=7.0, v=-1e-4)
    u = env_ship.controls(0.0, 0.0)
    T, depth = dims["T"], 1.5 * dims["T"]
    deep = env_ship.aux_values(x, u, p, env())
    shallow = env_ship.aux_values(x, u, p, env(depth=depth))
    f = shallow_water_factors(depth_ratio(depth, T), Cb=dims["Cb"], B_over_T=dims["B"] / T,
                              L_over_T=dims["L"] / T)
    assert shallow["Y_H"] / deep["Y_H"] == pytest.approx(float(f["Y_v"]), rel=1e-6)
    assert shallow["T_over_h"] == pytest.approx(1 / 1.5, rel=1e-6)
    assert shallow["Fn_h"] == pytest.approx(shallow["U"] / math.sqrt(G * depth), rel=1e-6)
    assert deep["T_over_h"] == 0.0 and deep["Fn_h"] == 0.0


def test_shallow_water_hull_ad_matches_finite_differences(base, dims):
    comp = ShallowWaterHull(B=dims["B"], Cb=dims["Cb"])
    params = list(base.params)
    f, _ = component_function(comp, params, base.const)
    check_ad_vs_fd(f, params, state(u=6.0, v=-0.3, r=0.002), env(depth=1.4 * dims["T"]),
                   ("u", "v", "r"), ("depth",))


def test_validity_flags_at_the_boundaries():
    T, L = 10.0, 200.0
    deep = shallow_water_validity(5.0, 0.0, T, L)
    assert deep["ok"] and deep["deep"] and deep["Fn_h"] == 0.0 and deep["h_over_T"] == math.inf
    assert deep["messages"] == []
    at = shallow_water_validity(1.0, H_OVER_T_MIN * T, T, L)
    assert at["ok"] and at["h_over_T"] == pytest.approx(1.2) and at["messages"] == []
    below = shallow_water_validity(1.0, H_OVER_T_MIN * T * (1 - 1e-9), T, L)
    assert not below["ok"] and "h/T" in below["messages"][0]
    aground = shallow_water_validity(1.0, T, T, L)
    assert not aground["ok"] and "aground" in aground["messages"][0]
    h = 30.0
    U_crit = FN_H_MAX * math.sqrt(G * h)
    slow = shallow_water_validity(U_crit * (1 - 1e-9), h, T, L)
    assert slow["ok"] and slow["Fn_h"] < FN_H_MAX
    fast = shallow_water_validity(U_crit * (1 + 1e-9), h, T, L)
    assert not fast["ok"] and "Froude" in fast["messages"][0]
    astern = shallow_water_validity(-U_crit * (1 + 1e-9), h, T, L)  # speed counts, not sign
    assert not astern["ok"]
    both = shallow_water_validity(U_crit * 2, 1.1 * T, T, L)
    assert not both["ok"] and len(both["messages"]) == 2
    with pytest.raises(ValueError):
        shallow_water_validity(1.0, float("nan"), T, L)
    with pytest.raises(ValueError):
        shallow_water_validity(1.0, 20.0, 0.0, L)


def test_constructors_reject_bad_constants():
    with pytest.raises(ValueError):
        IsherwoodWind(B=0.0, L_oa=100.0)
    with pytest.raises(ValueError):
        WaveDrift(B=float("nan"))
    with pytest.raises(ValueError):
        ShallowWaterHull(B=10.0, Cb=-1.0)


def test_parameters_carry_sources_and_assumptions(dims):
    params = wind_parameters(dims["L_oa"], dims["B"]) + wave_parameters()
    for p in params:
        assert p.unit and p.source.startswith("assumed: "), p
    given = wind_parameters(100.0, 20.0, A_F=300.0, source="GA drawing")
    assert given[0].value == 300.0 and given[0].source == "GA drawing"
    assert given[1].source.startswith("assumed: ")
    ParameterSet(params)  # names unique, values inside their bounds


def test_lackenby_speed_loss():
    """Exactly no correction in deep water (any speed); in shallow water Lackenby's formula
    0.1242 (A_M/h^2 - 0.05) + 1 - sqrt(tanh(g h/V^2)) within the documented smoothing
    (6e-4 at the A_M/h^2 = 0.05 kink, < 1e-4 away from it); the resistance factor grows as the
    water gets shallower and the ship faster; slopes finite at rest and in deep water."""
    T, B = 2.7, 9.5  # HERSO 1 (seed 002 Table 1)
    A_M = 0.99 * B * T
    for U in (0.0, 1.0, 3.0, 10.0):
        assert lackenby_speed_loss(U, 0.0, A_M=A_M, T=T) == 0.0
        assert lackenby_resistance_factor(U, 0.0, A_M=A_M, T=T) == 1.0
    for hT in (1.3, 1.6, 2.0, 3.0):
        h = hT * T
        for Fn_h in (0.2, 0.4, 0.6):
            U = Fn_h * math.sqrt(G * h)
            exact = 0.1242 * (A_M / h**2 - 0.05) + 1 - math.sqrt(math.tanh(G * h / U**2))
            got = lackenby_speed_loss(U, depth_ratio(h, T), A_M=A_M, T=T)
            assert got == pytest.approx(exact, abs=1e-4)
    f = [lackenby_resistance_factor(3.0, depth_ratio(hT * T, T), A_M=A_M, T=T)
         for hT in (4.0, 2.0, 1.5, 1.2)]
    assert 1.0 < f[0] < f[1] < f[2] < f[3] < 3.0
    assert (lackenby_resistance_factor(4.5, depth_ratio(1.5 * T, T), A_M=A_M, T=T)
            > lackenby_resistance_factor(3.0, depth_ratio(1.5 * T, T), A_M=A_M, T=T))
    z = ca.SX.sym("z", 2)
    J = ca.Function("J", [z], [ca.jacobian(lackenby_resistance_factor(z[0], z[1], A_M=A_M, T=T),
                                           z)])
    for point in ([0.0, 0.0], [3.0, 0.0], [0.0, 0.5], [3.0, 0.99]):
        assert np.all(np.isfinite(J(point).full()))


def test_shallow_water_wraps_any_hull_reading_the_names(dims, base):
    """The wrapper scales exactly the corrected names the wrapped hull reads, keeps its name
    and parameters, and refuses a hull that reads none of them."""

    class SwayOnly(Component):
        name = "toy_hull"
        requires = ("Y_v", "k_toy")

        def forces(self, ctx):
            return 0.0, ctx.p["Y_v"] * ctx.p["k_toy"], 0.0

    params = [Parameter("Y_v", -0.3, "-", None, None, "test"),
              Parameter("k_toy", 2.0, "-", None, None, "test")]
    comp = ShallowWaterHull(SwayOnly(), B=dims["B"], Cb=dims["Cb"])
    assert comp.name == "toy_hull" and comp.requires == ("Y_v", "k_toy")
    assert comp.scaled == ("Y_v",) and "depth" in comp.env_inputs
    f, ctx = component_function(comp, params, base.const)
    # the factors for propeller, rudder and added masses are left for later components
    shared = ["shallow_one_minus_t_P", "shallow_one_minus_w_P0", "shallow_gamma_R",
              "shallow_m_y", "shallow_J_z"]
    e_sym = ca.vertcat(*[ctx.e[n] for n in ENV])
    F = ca.Function("F", [e_sym], [ca.vertcat(*[ctx.vars[n] for n in shared])])
    assert np.array_equal(F(env()).full().ravel(), np.ones(5))
    assert np.all(F(env(depth=1.5 * dims["T"])).full() != 1.0)
    T = dims["T"]
    fac = shallow_water_factors(depth_ratio(2 * T, T), Cb=dims["Cb"], B_over_T=dims["B"] / T,
                                L_over_T=dims["L"] / T)
    Y = f(state(), np.zeros(len(CONTROLS)), [-0.3, 2.0], env(depth=2 * T)).full().ravel()[1]
    assert Y == pytest.approx(-0.6 * float(fac["Y_v"]), rel=1e-14)

    class Nothing(Component):
        requires = ("k_toy",)

    with pytest.raises(ValueError):
        ShallowWaterHull(Nothing(), B=10.0, Cb=0.7)
