"""models/herso.py: the built-in ship herso1 (seed 002, MV HERSO 1) in its five cases, built
by the generic kind inland from its trial file (trialdata/herso1.yaml, model.kind inland).

Checks the contract (every case builds, every trial of trialdata/herso1.yaml simulates, case
changes as the seed describes them, registration through load_ship), the physics that can be
stated independently of the model's own numbers (the engine delivers its rated power at full
throttle, the rudder force from the jet equals the momentum bound it was built on, mirror
symmetry of a centre-line propeller), and smoothness (AD against finite differences, finite
values at rest and astern).
"""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq

import shipident.models.ships
from shipident.errors import UserError
from shipident.models.herso import (
    kq_quadratic,
    power_limited_revolutions,
    top_speed,
)
from shipident.models.inland import RUDDER_PARAMS
from shipident.ships import build_ship, load_ship
from shipident.simulation import simulate
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration

DEG = math.pi / 180
KMH = 1 / 3.6
N_MAX = 393 / 60  # seed 002 Table 1: 393 rpm, directly driven


@pytest.fixture(scope="module")
def trialset():
    return load_trialset("herso1")


@pytest.fixture(scope="module")
def ships():
    return {c: build_ship("herso1", c) for c in range(1, 6)}


def state(ship, u=0.0, v=0.0, r=0.0, delta=0.0):
    x = np.zeros(ship.nx)
    x[[0, 1, 2, 6]] = [u, v, r, delta]
    return x


# -- building and the cases ----------------------------------------------------------------

def test_registered_builder_and_load_ship():
    # no builder of its own: the generic kind inland builds it from its trial file
    assert shipident.models.ships.BUILTIN_KINDS["herso1"] == "inland"
    assert load_trialset("herso1").model["kind"] == "inland"
    ship = load_ship("herso1", case=3)
    assert ship.name == "herso1" and ship.case == 3
    assert ship.params["A_R"].value == 6.5


def test_no_case_means_case_1_and_unknown_cases_are_user_errors():
    ship = build_ship("herso1", None)
    assert ship.case == 1 and "no case given" in ship.title
    for bad in (0, 6, "2", True, 2.0):
        with pytest.raises(UserError, match="case"):
            build_ship("herso1", bad)


def test_case_2_is_longer_and_heavier(ships):
    # trialdata/herso1.yaml case 2: Lpp 100.0 m (83.50 + 16.50 lengthening), 2368.3 t
    one, two = ships[1], ships[2]
    assert one.L == 83.50 and two.L == 100.0
    assert one.mass == pytest.approx(1977.5e3) and two.mass == pytest.approx(2368.3e3)
    # the empirical estimates follow the new hull: dimensional added masses grow with it
    def dimensional(s):
        half = 0.5 * s.rho * s.L**2 * s.const["d"]
        return (s.params["m_x"].value * half, s.params["m_y"].value * half,
                s.params["J_z"].value * half * s.L**2)
    assert all(b > a for a, b in zip(dimensional(one), dimensional(two)))
    assert two.params["x_BT"].value > one.params["x_BT"].value


def _changed(a, b):
    return {p.name for p in a.params if p.value != b.params[p.name].value}


def test_each_case_changes_only_what_its_retrofit_changes(ships):
    rudder = set(RUDDER_PARAMS) | {"k_slip"}
    propulsion = {"D_P", "y_P_1", "w_P0", "w_P_astern", "t_P", "t_P_astern", "kT_factor",
                  "kQ_factor", "P_max", "eta_S"}
    # case 2: hull and mass (and what scales with L); rudder and propulsion untouched
    assert not (_changed(ships[1], ships[2]) & (rudder | propulsion))
    # cases 3, 4: the rudder system only, and its type-dependent coefficients do change
    for c in (3, 4):
        changed = _changed(ships[1], ships[c])
        assert changed <= rudder
        assert {"A_R", "rudder_CL_a", "rudder_alpha_stall"} <= changed
    # case 5: no parameter; the characteristic itself changed
    assert _changed(ships[1], ships[5]) == set()


def test_case_5_pump_scenario_has_more_bollard_thrust(ships):
    # pump_propeller_scenario default: K_T x 1.10 at J = 0, K_Q unchanged. Tolerance 1 %: the
    # four-quadrant smooth fit (Corrected4Q) rounds the table's joints by up to 4e-3 of K_T.
    x = state(ships[1])
    u = ships[1].controls(0.0, N_MAX)
    a1, a5 = ships[1].aux_values(x, u), ships[5].aux_values(x, u)
    assert a5["thrust"] / a1["thrust"] == pytest.approx(1.10, rel=1e-2)
    assert a5["torque_1"] / a1["torque_1"] == pytest.approx(1.0, abs=1e-2)


def test_rudder_areas_and_types_of_the_seed(ships):
    # seed 002 Sec. 3 Option 2: 4 conventional blades 10.08 m2, 2 fishtail 6.5 m2, 3 Jenckel
    # 7.5 m2 in all
    areas = {c: ships[c].params["A_R"].value for c in ships}
    assert areas == {1: 10.08, 2: 10.08, 3: 6.5, 4: 7.5, 5: 10.08}
    # fishtail and Jenckel rudders keep lift to a larger angle than the conventional profile
    stall = {c: ships[c].params["rudder_alpha_stall"].value for c in ships}
    assert stall[3] > stall[1] and stall[4] > stall[1]
    assert ships[1].particulars["HR_m"] < ships[1].const["d"]


# -- every trial ---------------------------------------------------------------------------

def test_every_trial_of_every_case_simulates(trialset, ships):
    cases = set()
    for trial in trialset.trials:
        res = simulate(ships[trial.case], trial.spec, conditions=trial.conditions)
        for q in trial.measured:
            assert math.isfinite(res.metrics[q.quantity]) and res.metrics[q.quantity] > 0, \
                (trial.id, q.quantity)
        cases.add(trial.case)
    assert cases == {1, 2, 3, 4, 5}


def test_straight_run_reaches_1500_m_on_a_straight_line(ships):
    res = simulate(ships[1], "straightrun:1500")
    traj = res.trajectory
    assert traj["x0"].iloc[-1] == pytest.approx(1500.0, abs=1e-3)  # event refined to 1e-5 s
    assert np.max(np.abs(traj["y0"])) < 1e-9 and np.max(np.abs(traj["psi"])) < 1e-12
    assert res.metrics["run_time_s"] == pytest.approx(traj["t"].iloc[-1])
    # from rest the speed only grows, to at most the steady full-power speed
    assert np.all(np.diff(traj["u"]) >= -1e-12)
    assert res.metrics["max_speed_m_s"] <= top_speed(ships[1]) * (1 + 1e-9)


def test_crash_stop_reaches_rest(ships):
    res = simulate(ships[1], "crashstop", conditions={"u0": "18 km/h"})
    traj = res.trajectory
    assert traj["event"].iloc[-1] == "stopped"
    assert abs(traj["u"].iloc[-1]) < 1e-6
    assert res.metrics["stop_time_s"] > 0 and res.metrics["head_reach_m"] > 0
    # full astern revolutions were ordered (not power-limited astern)
    x = traj.iloc[-2][list(ships[1].state_names)].to_numpy(dtype=float)
    a = ships[1].aux_values(x, ships[1].controls(0.0, -N_MAX))
    assert a["n"] == pytest.approx(-N_MAX, rel=1e-12) and a["thrust"] < 0


@pytest.mark.parametrize("case", [1, 3])
def test_port_and_starboard_turns_mirror(ships, case):
    # One propeller on the centre line and no transverse propeller force (the real right-
    # handed screw's asymmetry is not modelled), so the model is exactly symmetric; the
    # mirrored sums agree to round-off.
    stb = simulate(ships[case], "turn:35", u0=18 * KMH)
    port = simulate(ships[case], "turn:-35", u0=18 * KMH)
    assert stb.metrics.keys() == port.metrics.keys()
    for k, v in stb.metrics.items():
        assert port.metrics[k] == pytest.approx(v, rel=1e-9, abs=1e-9), k
    end = stb.trajectory.iloc[-1]
    assert end["psi"] > 0 and end["r"] > 0  # positive rudder turns to starboard


# -- engine --------------------------------------------------------------------------------

def _root(ship, V_A):
    """Power-limited revolutions from the same quadratic K_Q by bracketing (Brent)."""
    a0, a1, a2, _ = ship.components[1].kq_fit
    D, kQ = ship.params["D_P"].value, ship.params["kQ_factor"].value
    P_D = ship.params["eta_S"].value * ship.params["P_max"].value

    def f(n):
        return (2 * math.pi * ship.rho * D**5 * kQ
                * (a0 * n**3 + a1 * n**2 * V_A / D + a2 * n * V_A**2 / D**2) - P_D)
    return brentq(f, 1e-3 + max(V_A, 0.0) / (2 * D), 100.0, xtol=1e-14, rtol=1e-14)


@pytest.mark.parametrize("V_A", [-1.0, 0.0, 1.0, 3.0, 5.0, 8.0])
def test_newton_power_limit_matches_a_root_finder(ships, V_A):
    ship = ships[1]
    P_D = ship.params["eta_S"].value * ship.params["P_max"].value
    n = power_limited_revolutions(V_A, P_D, 1.55, 1000.0, ship.components[1].kq_fit[:3])
    assert float(n) == pytest.approx(_root(ship, V_A), rel=1e-12)


def test_quadratic_torque_fit_is_close_to_the_characteristic(ships):
    # the limit's K_Q: within 1 % of the propeller's own K_Q (bollard 0.064) on J 0-0.8
    for c in (1, 5):
        a0, _, _, res = ships[c].components[1].kq_fit
        assert res < 0.01 * a0
    assert kq_quadratic(ships[1].components[1].prop.char)[0] == pytest.approx(0.0637, rel=0.01)


def test_full_throttle_delivers_rated_power_at_rest(ships):
    # seed 002 Table 1: 780 kW. Tolerance 0.6 %: the quadratic K_Q fit (residual < 0.5 % of
    # the bollard K_Q) and the smooth min (0.03 % of n here, i.e. 0.1 % of power).
    for c in (1, 2, 5):
        ship = ships[c]
        a = ship.aux_values(state(ship), ship.controls(0.0, N_MAX, full_throttle=1.0))
        assert a["power_ratio"] == pytest.approx(1.0, rel=6e-3)
        assert a["n"] < N_MAX
        ideal = ship.aux_values(state(ship), ship.controls(0.0, N_MAX))
        assert ideal["n"] == N_MAX and ideal["power_ratio"] > 1.2  # the propeller is heavy


def test_full_ahead_is_power_limited_up_to_top_speed(ships):
    ship = ships[1]
    assert ship.operation.full_ahead(ship) == {"n_cmd": N_MAX, "full_throttle": 1.0}
    U = top_speed(ship)
    a = ship.aux_values(state(ship, u=U), ship.controls(0.0, N_MAX, full_throttle=1.0))
    assert a["n"] <= N_MAX and a["power_ratio"] == pytest.approx(1.0, rel=6e-3)


def test_revolutions_are_smooth_ad_against_finite_differences(ships):
    ship = ships[1]
    xs = ca.SX.sym("x", ship.nx)
    for ft in (0.0, 0.5, 1.0):
        u = ca.DM(ship.controls(0.0, N_MAX, full_throttle=ft))
        out = ship.aux.call({"x": xs, "u": u, "p": ca.DM(ship.params.values),
                             "e": ca.DM.zeros(ship.ne)})
        f = ca.Function("f", [xs], [out["n"], ca.jacobian(out["n"], xs[0])])
        x0 = state(ship, u=3.0, r=0.01)
        h = 1e-4  # central differences: truncation error ~ h^2 n''' ~ 1e-9 here
        xp, xm = x0.copy(), x0.copy()
        xp[0] += h
        xm[0] -= h
        fd = (float(f(xp)[0]) - float(f(xm)[0])) / (2 * h)
        ad = float(f(x0)[1])
        assert ad == pytest.approx(fd, rel=1e-6, abs=1e-9)
        assert (ad > 0) == (ft > 0)  # limited revolutions rise as the propeller unloads


@pytest.mark.parametrize("u,v,r,n,ft", [(0, 0, 0, 0, 0), (0, 0, 0, 0, 1), (0, 0, 0, N_MAX, 1),
                                         (-2, 0.3, -0.02, -N_MAX, 0), (-2, 0, 0, N_MAX, 1),
                                         (5, -1, 0.05, -N_MAX, 1)])
def test_finite_at_rest_and_astern(ships, u, v, r, n, ft):
    for c in (1, 5):
        ship = ships[c]
        ctrl = ship.controls(35 * DEG, n, full_throttle=ft, bow_thruster=0.5)
        x = state(ship, u=u, v=v, r=r, delta=-20 * DEG)
        assert np.all(np.isfinite(ship.xdot(x, ctrl)))
        assert all(math.isfinite(val) for val in ship.aux_values(x, ctrl).values())


# -- rudder --------------------------------------------------------------------------------

@pytest.mark.parametrize("case", [1, 3, 4])
def test_jet_rudder_force_is_the_turned_thrust(ships, case):
    # Momentum theory (shipident.models.herso.momentum_bound_k_slip): at bollard the rudder at hard
    # over turns the nozzle jet, of momentum flux T, through its angle: Y_R = -T sin(35 deg). At
    # u = 0 the whole rudder inflow is the slipstream, so this holds to round-off.
    ship = ships[case]
    a = ship.aux_values(state(ship, delta=35 * DEG), ship.controls(0.0, N_MAX))
    assert a["Y_R"] == pytest.approx(-a["thrust"] * math.sin(35 * DEG), rel=1e-9)
    # the drag is of the size of the momentum lost in turning, T (1 - cos 35 deg) = 0.18 T;
    # within 40 %: the profile's C_D/C_L is not derived from momentum
    assert -a["X_R"] == pytest.approx(a["thrust"] * (1 - math.cos(35 * DEG)), rel=0.4)
