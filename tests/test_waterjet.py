"""Waterjets (models/waterjet.py) on a test ship built like the seed 000 catamaran: the
contract's sign conventions (positive deflection and a faster port jet turn the ship to
starboard), the reversing bucket, the servos' rates, the engine lag, mirror symmetry, finite
values at rest and astern, exact derivatives, and the prior's consistency with the assumed
speed and installed power of trialdata/catamaran.yaml.

The test ship: KijimaHull with Kijima's derivatives for the two demihulls
(shipident.models.empirical), the resistance coefficient R'_0 of the waterjet prior at the assumed
22 kn, Clarke/Soding added masses, and Waterjets(2) with catamaran_waterjet_parameters. Its surge
terms X'_vv, X'_vr, X'_rr are zero (assumed for the test: they do not enter straight-line or
initial-turn checks).
"""

import math

import casadi as ca
import numpy as np
import pytest

from shipident.models import Parameter, ParameterSet, Ship
from shipident.models import empirical as E
from shipident.models.mmg import smoothing_widths
from shipident.models.waterjet import (
    KNOT,
    Waterjets,
    catamaran_prior,
    catamaran_waterjet_parameters,
    flow_for_thrust,
)
from shipident.trials import load_trialset

DEG = math.pi / 180


@pytest.fixture(scope="module")
def part():
    ts = load_trialset("catamaran")
    return lambda k: ts.particular(k)


@pytest.fixture(scope="module")
def ship(part):
    return _build(part, helm=True)


def _build(part, helm=True):
    L, d, rho = part("Lpp_m"), part("T_m"), part("rho_kg_m3")
    mass = part("displacement_t") * 1000.0
    vol = mass / rho
    b, sep = part("B_demi_m"), part("demihull_separation_m")
    Cb = vol / 2 / (L * b * d)
    am = E.clarke_added_masses(L, b, d, Cb, vol, rho, n_hulls=2, hull_spacing=sep)
    prior = catamaran_prior(part)
    a = "assumed (test ship)"
    P = Parameter
    params = E.kijima_parameters(L, b, d, Cb, mass, rho, am["m_x"], n_hulls=2,
                                 where="trialdata/catamaran.yaml")
    params += [P("R_0", prior["R_0"], "-", 0, None, "shipident.models.waterjet.catamaran_prior"),
               P("X_vv", 0.0, "-", None, None, a), P("X_vr", 0.0, "-", None, None, a),
               P("X_rr", 0.0, "-", None, None, a),
               P("m_x", am["m_x"], "-", 0, None, E.SODING),
               P("m_y", am["m_y"], "-", 0, None, E.CLARKE),
               P("J_z", am["J_z"], "-", 0, None, E.CLARKE), P("x_G", 0.0, "m", None, None, a),
               P("k_zG", 0.28, "-", 0.01, 0.5, a), P("tau_R", 0.1, "s", 1e-3, None, a)]
    params += catamaran_waterjet_parameters(part)
    const = {"L": L, "d": d, "rho": rho, "mass": mass,
             **smoothing_widths(L, part("jet_nozzle_diameter_m"))}
    return Ship.build(name="catamaran_test", case=None, title="test", particulars={},
                      params=ParameterSet(params), components=[E.KijimaHull(), Waterjets(2, helm)],
                      const=const, U_service=part("speed_kn") * KNOT, delta_max=30 * DEG,
                      rudder_rate_default=15 * DEG, has_astern=True)


def jets(ship):
    return next(c for c in ship.components if isinstance(c, Waterjets))


def state(ship, u=0.0, v=0.0, r=0.0, rpm=(1940.0, 1940.0), defl=(0.0, 0.0), bucket=(0.0, 0.0)):
    x = np.zeros(ship.nx)
    x[:3] = [u, v, r]
    idx = ship.state_names.index
    for k in (1, 2):
        x[idx(f"jet_rpm_{k}")] = rpm[k - 1]
        x[idx(f"deflection_{k}")] = defl[k - 1]
        x[idx(f"bucket_{k}")] = bucket[k - 1]
    return x


def controls(ship, rpm=(1940.0, 1940.0), defl=(0.0, 0.0), bucket=(0.0, 0.0), delta_cmd=0.0):
    kw = {}
    for k in (1, 2):
        kw.update({f"rpm_{k}": rpm[k - 1], f"deflection_cmd_{k}": defl[k - 1],
                   f"bucket_cmd_{k}": bucket[k - 1]})
    return ship.controls(delta_cmd=delta_cmd, **kw)


def rk4(ship, x, u, T, h=0.05):
    for _ in range(int(round(T / h))):
        k1 = ship.xdot(x, u)
        k2 = ship.xdot(x + 0.5 * h * k1, u)
        k3 = ship.xdot(x + 0.5 * h * k2, u)
        k4 = ship.xdot(x + h * k3, u)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


def test_component_contract(ship):
    names = ship.state_names
    assert names[7:] == ("jet_rpm_1", "jet_rpm_2", "deflection_1", "deflection_2", "bucket_1",
                         "bucket_2")
    for c in ("rpm_1", "rpm_2", "deflection_cmd_1", "deflection_cmd_2", "bucket_cmd_1",
              "bucket_cmd_2"):
        assert c in ship.control_names
    for a in ("thrust_1", "thrust_2", "jet_side_1", "jet_N_2", "jet_flow_1", "jet_power_2",
              "jet_X", "jet_Y", "jet_N"):
        assert a in ship.aux.name_out()
    # port jet first, port negative, at the transom
    assert ship.params["jet_y_1"].value < 0 < ship.params["jet_y_2"].value
    assert ship.params["jet_x_1"].value < 0


def test_prior_meets_assumed_speed_and_power(ship, part):
    """The prior is chosen so that 2 jets at 1940 rpm drive the ship at the assumed 22 kn
    against the resistance estimate: the steady rpm at 22 kn is 1940 (to root-finding
    precision, 1e-6 relative; the idle floor moves the target by 0.02 rpm). The jet power it
    implies must fit the assumed 1200 kW per engine with a pump-and-duct efficiency of 0.85
    to 0.9, and not be so small that the engines would be grossly oversized (> 60 %)."""
    U = part("speed_kn") * KNOT
    rpm = jets(ship).self_propulsion_rpm(ship, U)
    assert rpm == pytest.approx(1940.0, rel=1e-6)
    x = ship.initial_state(U)
    assert x[ship.state_names.index("jet_rpm_1")] == pytest.approx(1940.0, rel=1e-6)
    a = ship.aux_values(x, controls(ship))
    P_shaft_max = part("power_kW") * 1e3
    assert 0.6 * P_shaft_max < a["jet_power_1"] / 0.9 and a["jet_power_1"] / 0.85 < P_shaft_max
    assert a["jet_X"] == pytest.approx(-a["X_H"], rel=1e-9)
    pr = catamaran_prior(part)
    # effective power R U against 2 x 1200 kW: an overall propulsive efficiency of 0.4-0.6
    assert 0.4 < pr["R"] * U / (2 * P_shaft_max) < 0.6
    # flow_for_thrust inverts the gross-thrust formula
    Q = flow_for_thrust(5e4, 10.0, 0.1, 0.1, 1025.0)
    assert 1025.0 * Q * (Q / 0.1 - 0.9 * 10.0) == pytest.approx(5e4, rel=1e-12)


def test_differential_thrust_turns_towards_slower_jet(ship):
    """Seed 000 Table 3 / Fig. 10: port 1940 rpm, starboard 600 rpm, no deflection. The port
    jet pushes harder, N = -sum y_k X_k > 0, and the ship turns to starboard (the slower jet's
    side): r > 0, heading and track to starboard after 30 s."""
    U = ship.U_service
    x = state(ship, u=U, rpm=(1940.0, 600.0))
    u = controls(ship, rpm=(1940.0, 600.0))
    a = ship.aux_values(x, u)
    assert a["jet_N"] > 0 and a["jet_X_1"] > a["jet_X_2"]
    assert a["jet_N"] == pytest.approx(-sum(ship.params[f"jet_y_{k}"].value * a[f"jet_X_{k}"]
                                            for k in (1, 2)), rel=1e-12)
    xe = rk4(ship, x, u, 30.0)
    assert xe[2] > 0 and xe[5] > 0 and xe[4] > 0
    assert np.all(np.isfinite(xe))


@pytest.mark.parametrize("u0, rpm", [(0.0, 600.0), (11.3, 1940.0), (-2.0, 1000.0)])
def test_positive_deflection_turns_to_starboard(ship, u0, rpm):
    """A jet at the transom deflected to turn the ship to starboard pushes the stern to port:
    Y < 0 and x_j Y > 0 (x_j < 0), at rest, at speed and going astern; with both jets alike
    the moments -y_k X_k of the axial forces cancel and the total N is positive."""
    x = state(ship, u=u0, rpm=(rpm, rpm), defl=(10 * DEG, 10 * DEG))
    a = ship.aux_values(x, controls(ship, rpm=(rpm, rpm)))
    for k in (1, 2):
        assert a[f"jet_side_{k}"] < 0
        assert ship.params[f"jet_x_{k}"].value * a[f"jet_side_{k}"] > 0
    assert a["jet_N"] > 0 and a["jet_Y"] < 0
    # one jet deflected alone turns the ship to starboard too
    x1 = state(ship, u=u0, rpm=(rpm, rpm), defl=(0.0, 10 * DEG))
    assert ship.aux_values(x1, controls(ship, rpm=(rpm, rpm)))["jet_N"] > 0


def test_helm_steers_the_jets(ship, part):
    """With helm=True the protocols' delta_cmd drives both nozzles; without, only the jets'
    own commands do. A 30 deg helm order at full speed starts a turn to starboard."""
    x = state(ship, u=ship.U_service)
    i1 = ship.state_names.index("deflection_1")
    assert ship.xdot(x, controls(ship, delta_cmd=30 * DEG))[i1] > 0
    free = _build(part, helm=False)
    assert free.xdot(x, controls(free, delta_cmd=30 * DEG))[i1] == pytest.approx(0.0, abs=1e-12)
    xe = rk4(ship, x, controls(ship, delta_cmd=30 * DEG), 10.0)
    assert xe[2] > 0 and xe[5] > 0


def test_bucket_reverses_thrust(ship):
    """Buckets down at speed give astern force (the stopping trial, seed 000 Table 4); at rest
    the bucket at 1/(1 + eta_rev) is neutral (no axial jet force)."""
    U = ship.U_service
    a = ship.aux_values(state(ship, u=U, rpm=(1600.0, 1600.0), bucket=(1.0, 1.0)), controls(ship))
    assert a["jet_X"] < 0 and a["X"] < 0
    eta = ship.params["jet_eta_rev"].value
    b = 1 / (1 + eta)
    a0 = ship.aux_values(state(ship, rpm=(1600.0, 1600.0), bucket=(b, b)), controls(ship))
    assert a0["jet_X"] == pytest.approx(0.0, abs=1e-9)
    # fully down at rest: -eta_rev of the ahead jet force
    up = ship.aux_values(state(ship, rpm=(1600.0, 1600.0)), controls(ship))["jet_X"]
    down = ship.aux_values(state(ship, rpm=(1600.0, 1600.0), bucket=(1, 1)), controls(ship))
    assert down["jet_X"] == pytest.approx(-eta * up, rel=1e-12)


def test_finite_at_rest_idle_and_astern(ship):
    cases = [dict(), dict(rpm=(0.0, 0.0)), dict(rpm=(600.0, 600.0)),
             dict(u=-3.0, v=0.5, r=-0.05, rpm=(1600.0, 1600.0), bucket=(1, 1)),
             dict(defl=(30 * DEG, -30 * DEG), bucket=(0.5, 0.2))]
    for kw in cases:
        x = state(ship, **kw)
        for u in (controls(ship), controls(ship, rpm=(0, 0), bucket=(1, 1), delta_cmd=-0.5)):
            xd = ship.xdot(x, u)
            assert np.all(np.isfinite(xd)), kw
            assert all(math.isfinite(v) for v in ship.aux_values(x, u).values()), kw


def test_mirror_symmetry(ship):
    """Mirroring the ship (v, r, deflections negated, port and starboard jets swapped) mirrors
    Y and N and leaves X: the two jets are placed symmetrically."""
    x = state(ship, u=8.0, v=0.6, r=0.03, rpm=(1800.0, 900.0), defl=(12 * DEG, 4 * DEG),
              bucket=(0.3, 0.0))
    m = state(ship, u=8.0, v=-0.6, r=-0.03, rpm=(900.0, 1800.0), defl=(-4 * DEG, -12 * DEG),
              bucket=(0.0, 0.3))
    a, b = ship.aux_values(x, controls(ship)), ship.aux_values(m, controls(ship))
    assert b["jet_X"] == pytest.approx(a["jet_X"], rel=1e-12)
    assert b["jet_Y"] == pytest.approx(-a["jet_Y"], rel=1e-12)
    assert b["jet_N"] == pytest.approx(-a["jet_N"], rel=1e-12)
    assert b["N"] == pytest.approx(-a["N"], rel=1e-9)


def test_deflection_slews_at_its_rate(ship):
    """A 30 deg order from amidships: the nozzle turns at jet_slew_rate (15 deg/s) until the
    last few tenths of a degree, so it is at 15 deg after 1 s and at 30 deg after 3 s."""
    rate = ship.params["jet_slew_rate"].value
    x = state(ship, u=0.0, rpm=(600.0, 600.0))
    u = controls(ship, rpm=(600.0, 600.0), defl=(30 * DEG, 30 * DEG))
    i = ship.state_names.index("deflection_1")
    assert ship.xdot(x, u)[i] == pytest.approx(rate, rel=1e-12)  # tanh(20) = 1 - 8e-18
    # the hull turns meanwhile; only the servo states are checked
    x1 = rk4(ship, x, u, 1.0, h=0.01)
    assert x1[i] / DEG == pytest.approx(15.0, abs=1e-6)
    x3 = rk4(ship, x1, u, 2.0, h=0.01)
    # after 2 s at the rate, the tanh tail (time constant jet_tau 0.1 s) closes the last bit
    assert x3[i] / DEG == pytest.approx(30.0, abs=0.01)


def test_bucket_and_engine_dynamics(ship):
    x = state(ship, rpm=(600.0, 600.0))
    u = controls(ship, rpm=(1940.0, 1940.0), bucket=(1.0, 1.0))
    T_b = ship.params["jet_bucket_time"].value
    tau_e = ship.params["tau_engine"].value
    xd = ship.xdot(x, u)
    ib, ir = ship.state_names.index("bucket_1"), ship.state_names.index("jet_rpm_1")
    assert xd[ib] == pytest.approx(1 / T_b, rel=1e-9)
    assert xd[ir] == pytest.approx((1940.0 - 600.0) / tau_e, rel=1e-4)  # idle floor 0.02 rpm
    xe = rk4(ship, x, u, tau_e, h=0.01)
    # first-order lag: 1 - 1/e of the step after one time constant (RK4 error << 1e-6)
    assert xe[ir] == pytest.approx(600.0 + (1 - math.exp(-1)) * 1340.0, rel=1e-4)
    # the bucket runs at its rate: half way after half the stroke time, home after the
    # stroke time plus the servo's tail (5 x rate x tau of the last error, 0.1 s)
    xh = rk4(ship, x, u, 0.5 * T_b, h=0.01)
    assert xh[ib] == pytest.approx(0.5, abs=1e-9)
    xf = rk4(ship, xh, u, 0.5 * T_b + 1.0, h=0.01)
    assert xf[ib] == pytest.approx(1.0, abs=1e-3)
    # ordered below idle the engine settles at idle: the smooth floor puts the target
    # 0.04 rpm above idle for an order of 0 (5 rpm when idle itself is ordered)
    x0 = state(ship, rpm=(900.0, 900.0))
    for order, above in ((0.0, 0.0417), (600.0, 5.0)):
        target = 900.0 + tau_e * ship.xdot(x0, controls(ship, rpm=(order, order)))[ir]
        assert target - 600.0 == pytest.approx(above, abs=1e-3)


def test_ad_matches_finite_differences(ship):
    """rhs Jacobians in x and in the waterjet parameters against central differences."""
    xs, us, ps, es = (ca.SX.sym(n, k) for n, k in (("x", ship.nx), ("u", ship.nu),
                                                    ("p", ship.np), ("e", ship.ne)))
    f = ship.rhs(xs, us, ps, es)
    Jf = ca.Function("J", [xs, us, ps, es], [ca.jacobian(f, xs), ca.jacobian(f, ps)])
    x = state(ship, u=7.0, v=0.4, r=0.02, rpm=(1700.0, 1200.0), defl=(8 * DEG, 5 * DEG),
              bucket=(0.2, 0.1))
    u = controls(ship, rpm=(1800.0, 1000.0), defl=(10 * DEG, 0.0), bucket=(0.5, 0.0))
    p = ship.params.values
    e = np.zeros(ship.ne)
    Jx, Jp = (M.full() for M in Jf(x, u, p, e))
    scale = np.abs(Jx).max(axis=1, keepdims=True) + 1e-12
    for i in range(ship.nx):
        h = 1e-6 * max(1.0, abs(x[i]))
        xp, xm = x.copy(), x.copy()
        xp[i] += h
        xm[i] -= h
        fd = (ship.rhs(xp, u, p, e).full().ravel() - ship.rhs(xm, u, p, e).full().ravel()) / (2 * h)
        # relative to each row's largest entry: truncation and round-off both < 1e-6
        assert np.all(np.abs(Jx[:, i] - fd) <= 1e-6 * scale.ravel() + 1e-9), ship.state_names[i]
    names = ship.params.names
    for name in ("jet_flow_coef", "jet_eta_rev", "jet_w", "jet_y_1", "jet_slew_rate", "tau_engine"):
        j = names.index(name)
        h = 1e-6 * max(1e-3, abs(p[j]))
        pp, pm = p.copy(), p.copy()
        pp[j] += h
        pm[j] -= h
        fd = (ship.rhs(x, u, pp, e).full().ravel() - ship.rhs(x, u, pm, e).full().ravel()) / (2 * h)
        col = Jp[:, j]
        assert np.allclose(col, fd, rtol=1e-5, atol=1e-8 * (np.abs(col).max() + 1)), name
