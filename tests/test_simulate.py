"""Forward simulation: symmetry, straight running, events, AD sensitivities, references,
and the errors a manoeuvre that cannot complete must raise."""

from pathlib import Path

import numpy as np
import pytest
import yaml

import shipident.simulation as S
from shipident.errors import ManoeuvreError, UserError
from shipident.sensitivity import first_event_gradient
from shipident.simulation import Integrator, simulate, simulate_many

pytestmark = pytest.mark.integration

U0, RPS = 1.179, 11.851462286786361  # KVLCC2 L7: SIMMAN Fn 0.142, self-propulsion at U0
REF = yaml.safe_load((Path(__file__).parent / "data" / "kvlcc2_l7_shipmmg.yaml").read_text())


@pytest.fixture(scope="module")
def ship(kvlcc2_l7):
    return kvlcc2_l7


@pytest.fixture(scope="module")
def symmetric(ship):
    # The asymmetric terms of the standard: C_2 and gamma_R differ for +/- beta. Made equal,
    # the model is exactly port-starboard symmetric.
    return ship.with_params(C_2_minus=ship.params["C_2_plus"].value,
                            gamma_R_minus=ship.params["gamma_R_plus"].value)


def _rel(a, b):
    a, b = np.atleast_1d(a).astype(float), np.atleast_1d(b).astype(float)
    return np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-12))


def test_port_and_starboard_turns_mirror_when_the_model_is_symmetric(symmetric):
    stbd = simulate(symmetric, "turn:35", u0=U0, rps=RPS)
    port = simulate(symmetric, "turn:-35", u0=U0, rps=RPS)
    assert stbd.metrics.keys() == port.metrics.keys()
    for name in stbd.metrics:
        # identical arithmetic with mirrored signs: equal to round-off (1e-9 relative)
        assert _rel(port.metrics[name], stbd.metrics[name]) < 1e-9, name
    assert np.allclose(port.trajectory["y0"], -stbd.trajectory["y0"], atol=1e-9)


def test_asymmetric_terms_alone_make_the_turns_differ(ship, symmetric):
    stbd = simulate(ship, "turn:35", u0=U0, rps=RPS).metrics
    port = simulate(ship, "turn:-35", u0=U0, rps=RPS).metrics
    # With the nominal C_2 / gamma_R the two sides differ measurably ...
    assert _rel(port["tactical_diameter_m"], stbd["tactical_diameter_m"]) > 1e-3
    # ... and only through those terms: swapping them swaps the sides.
    swapped = ship.with_params(C_2_plus=ship.params["C_2_minus"].value,
                               C_2_minus=ship.params["C_2_plus"].value,
                               gamma_R_plus=ship.params["gamma_R_minus"].value,
                               gamma_R_minus=ship.params["gamma_R_plus"].value)
    port_swapped = simulate(swapped, "turn:-35", u0=U0, rps=RPS).metrics
    for name in stbd:
        assert _rel(port_swapped[name], stbd[name]) < 1e-9, name


def test_zigzag_first_to_port_mirrors(symmetric):
    a = simulate(symmetric, "zigzag:20/20", u0=U0, rps=RPS).metrics
    b = simulate(symmetric, "zigzag:20/20,first=port", u0=U0, rps=RPS).metrics
    assert _rel(b["overshoot_deg"], a["overshoot_deg"]) < 1e-8
    assert _rel(b["execute_time_s"], a["execute_time_s"]) < 1e-9


def test_zero_rudder_runs_straight_at_the_steady_speed(ship):
    integ = Integrator.of(ship)
    x = ship.initial_state(U0)
    u = ship.controls(0.0, RPS)
    e = np.zeros(ship.ne)
    for _ in range(20):  # 20 sweeps of CHUNK steps: about 1300 s of straight running
        x = integ.sweep(x, u, ship.params.values, e, 0.2)[:, -1]
    names = list(ship.state_names)
    for s in ("v", "r", "y0", "psi", "delta"):
        assert x[names.index(s)] == 0.0, s  # exactly: nothing breaks the symmetry
    assert abs(x[0] - U0) < 1e-6 * U0  # the self-propulsion point holds the speed


def test_event_times_converge_within_contract_tolerance(ship):
    coarse = simulate(ship, "zigzag:20/20", u0=U0, rps=RPS)
    old = S.STEPS_PER_LENGTH
    try:
        S.STEPS_PER_LENGTH = 200  # h capped at 2 tau_R anyway; force a much finer grid
        tau = ship.params["tau_R"].value
        fine_ship = ship.with_params(tau_R=tau)  # same model
        fine = simulate(fine_ship, "zigzag:20/20", u0=U0, rps=RPS)
    finally:
        S.STEPS_PER_LENGTH = old
    t_coarse = [t for _, t, _ in coarse.events]
    t_fine = [t for _, t, _ in fine.events]
    assert len(t_coarse) == len(t_fine)
    # Contract: event times within 0.01 s (or 1e-3 of the phase length at model scale).
    assert max(abs(a - b) for a, b in zip(t_coarse, t_fine)) < 0.01


def test_event_rows_sit_on_their_levels(ship):
    res = simulate(ship, "turn:35", u0=U0, rps=RPS)
    ev = res.trajectory[res.trajectory["event"] == "psi_90"]
    assert len(ev) == 1
    # Refined to EVENT_TOL seconds: |psi - 90 deg| below r * 1e-5 s.
    assert abs(ev["psi"].iloc[0] - np.pi / 2) < 1e-6


def _python_path(setup):
    """A prepared run through the Python path (CHUNK steps per sweep, events refined in
    Python), as on a machine without a C compiler but with the compiled sweep."""
    run = S._Run(setup.ship, Integrator.of(setup.ship), setup.p, setup.e, setup.u_base, setup.h)
    x, t = setup.x0, 0.0
    for phase in setup.protocol.phases:
        x, t = run.phase_chunks(x, t, phase)
    return run


@pytest.mark.parametrize("spec, conditions", [("turn:35", None), ("zigzag:20/20", None),
                                              ("turn:-20", {"current": "0.2@30"})])
def test_compiled_phase_driver_matches_the_python_path(ship, spec, conditions):
    if Integrator.of(ship).driver is None:
        pytest.skip("no C compiler: only the Python path exists")
    setup = S.prepare(ship, spec, u0=U0, rps=RPS, conditions=conditions)
    ref = _python_path(setup)
    run = S._Run(setup.ship, Integrator.of(setup.ship), setup.p, setup.e, setup.u_base, setup.h)
    run.phases(setup.x0, 0.0, setup.protocol.phases)
    assert [(n, ph) for n, _, ph in run.events] == [(n, ph) for n, _, ph in ref.events]
    # The driver steps the split step (parameter part once per phase; in calm water with the
    # environment terms dropped) and the Python path the plain sweep: the same operations, so
    # the rows agree to round-off (bit for bit with gcc on x86-64). A step too many or an event
    # row in the wrong place would differ by a whole step, 1e-2 and more.
    assert np.allclose([t for _, t, _ in run.events], [t for _, t, _ in ref.events],
                       rtol=0, atol=1e-12)
    a, b = run.frame(), ref.frame()
    assert a["event"] == b["event"] and a["phase"] == b["phase"]
    for name in ("t", *setup.ship.state_names, "U"):
        assert np.allclose(a[name], b[name], rtol=1e-12, atol=1e-12), name


def test_a_diverging_integration_is_reported_on_both_paths(ship):
    setup = S.prepare(ship, "turn:35", u0=U0, rps=RPS)
    # h = 100 s (17 L/U) is far outside RK4's stability region of the sway-yaw dynamics: the
    # states overflow within a few steps.
    run = S._Run(setup.ship, Integrator.of(ship), setup.p, setup.e, setup.u_base, 100.0)
    with pytest.raises(ManoeuvreError, match="non-finite"):
        run.phases(setup.x0, 0.0, setup.protocol.phases)
    with pytest.raises(ManoeuvreError, match="non-finite"):
        run.phase_chunks(setup.x0, 0.0, setup.protocol.phases[0])


def _rk4(ship, spec, **kw):
    """A run by RK4 at the fixed step h: the chain the sensitivities differentiate."""
    return S.run_setup(S.prepare(ship, spec, **kw), "rk4")


def test_ad_sensitivity_of_the_advance_matches_finite_differences(ship):
    names = ["N_r", "Y_v", "m_y", "f_alpha"]
    value, grad = first_event_gradient(ship, "turn:35", "x0", names, U0, RPS)
    # the same RK4 chain, evaluated by CasADi's virtual machine instead of the compiled C
    # (another order of floating-point operations over ~270 steps): 1e-8 relative
    advance = _rk4(ship, "turn:35", u0=U0, rps=RPS).metrics["advance_m"]
    assert value == pytest.approx(advance, rel=1e-8)
    for name, g in zip(names, grad):
        p0 = ship.params[name].value
        d = 1e-4 * max(abs(p0), 1e-2)
        hi = _rk4(ship, "turn:35", u0=U0, rps=RPS, **{name: p0 + d}).metrics["advance_m"]
        lo = _rk4(ship, "turn:35", u0=U0, rps=RPS, **{name: p0 - d}).metrics["advance_m"]
        fd = (hi - lo) / (2 * d)
        # central differences have O(d^2) truncation and ~1e-12/d round-off: 1e-5 relative
        assert g == pytest.approx(fd, rel=1e-5, abs=1e-9), name


def test_kvlcc2_turn_against_the_peer_implementation(ship):
    ours = simulate(ship, "turn:35", u0=U0, rps=RPS).metrics
    ref = REF["turn:35"]
    # Tolerances from the two documented departures of shipmmg (wake and drift angle,
    # tests/data/kvlcc2_l7_shipmmg.yaml: 1.2 %, 1.2 %, 3.1 %, 1.1 points); a wrong sign or a
    # missing term moves these by tens of percent.
    assert ours["advance_m"] == pytest.approx(ref["advance_m"], rel=0.02)
    assert ours["tactical_diameter_m"] == pytest.approx(ref["tactical_diameter_m"], rel=0.02)
    assert ours["turning_diameter_m"] == pytest.approx(ref["turning_diameter_m"], rel=0.045)
    assert ours["speed_loss_pct"] == pytest.approx(ref["speed_loss_pct"], abs=2.0)
    # IMO: the KVLCC2 model turns well inside 4.5 L advance and 5 L tactical diameter.
    assert ours["advance_m"] / ship.L < 4.5 and ours["tactical_diameter_m"] / ship.L < 5


def test_kvlcc2_zigzag_against_the_peer_implementation(ship):
    ours = simulate(ship, "zigzag:20/20", u0=U0, rps=RPS).metrics
    ref = REF["zigzag:20/20"]
    assert len(ours["overshoot_deg"]) == 5
    assert np.max(np.abs(np.array(ours["overshoot_deg"]) - ref["overshoot_deg"])) < 1.0  # deg
    assert _rel(ours["execute_time_s"], ref["execute_time_s"]) < 0.02


def test_simulate_many_equals_single_runs(ship):
    runs = [{"manoeuvre": "turn:25", "u0": U0}, {"manoeuvre": "zigzag:10/10", "u0": 1.0},
            {"manoeuvre": "crashstop"}]
    df = simulate_many(ship, runs, processes=1)
    single = simulate(ship, "turn:25", u0=U0).metrics
    assert df.loc[0, "tactical_diameter_m"] == single["tactical_diameter_m"]
    zz = simulate(ship, "zigzag:10/10", u0=1.0).metrics
    assert df.loc[1, "overshoot_deg[2]"] == zz["overshoot_deg"][1]
    assert "astern" in df.loc[2, "error"]  # the MMG ship cannot crash-stop: reported per run
    specs = simulate_many(ship, ["turn:25", "zigzag:10/10"], processes=1)
    td = simulate(ship, "turn:25").metrics["tactical_diameter_m"]
    assert specs.loc[0, "tactical_diameter_m"] == td


def test_simulate_many_in_worker_processes_matches(ship):
    runs = [{"manoeuvre": f"turn:{a}", "u0": U0} for a in (15, 20, 25, 30, 35)] * 14
    par = simulate_many(ship, runs, processes=2)
    ser = simulate_many(ship, runs[:5], processes=1)
    assert list(par["tactical_diameter_m"][:5]) == list(ser["tactical_diameter_m"])
    assert (par["error"] == "").all()


def test_a_reused_set_up_follows_the_request(ship):
    """`simulate` reuses a request's set-up (`_prepared`): another override, other conditions
    or the ship with other parameters must each get their own run after a cached call, and a
    request asked again its own metrics, the same as from a set-up prepared anew."""
    spec, n_r = "turn:35", ship.params["N_r"].value
    base = simulate(ship, spec, u0=U0, rps=RPS).metrics
    hi = simulate(ship, spec, u0=U0, rps=RPS, N_r=1.1 * n_r).metrics
    lo = simulate(ship, spec, u0=U0, rps=RPS, N_r=0.9 * n_r).metrics
    assert _rel(hi["tactical_diameter_m"], lo["tactical_diameter_m"]) > 1e-2
    assert _rel(hi["tactical_diameter_m"], base["tactical_diameter_m"]) > 1e-3
    assert simulate(ship, spec, u0=U0, rps=RPS, N_r=1.1 * n_r).metrics == hi
    assert simulate(ship, spec, u0=U0, rps=RPS).metrics == base
    fresh = S.run_setup(S.prepare(ship, spec, u0=U0, rps=RPS, N_r=0.9 * n_r), S.METHOD)
    assert fresh.metrics == lo
    assert simulate(ship.with_params(N_r=1.1 * n_r), spec, u0=U0, rps=RPS).metrics == hi
    drift = simulate(ship, spec, u0=U0, rps=RPS, conditions={"current": "0.2@90"}).metrics
    assert _rel(drift["advance_m"], base["advance_m"]) > 1e-3
    slow = simulate(ship, spec, u0=0.9 * U0).metrics
    assert _rel(slow["advance_m"], base["advance_m"]) > 1e-3


def test_manoeuvre_that_never_stops_raises(ship):
    # With the propeller stopped the quadratic resistance only slows the ship like 1/t:
    # u never reaches zero within the time limit.
    with pytest.raises(ManoeuvreError) as info:
        simulate(ship, "stop:idle", u0=U0)
    msg = str(info.value)
    assert "stopping" in msg and "stopped" in msg and "time limit" in msg


def test_crashstop_refused_without_astern_model(ship):
    with pytest.raises(UserError, match="astern"):
        simulate(ship, "crashstop")


def test_unknown_parameter_and_out_of_bounds(ship):
    with pytest.raises(UserError, match="no_such"):
        simulate(ship, "turn:35", no_such=1.0)
    with pytest.raises(UserError):
        simulate(ship, "turn:35", m_x=-1.0)


def test_conditions_the_ship_cannot_model_are_refused(ship):
    with pytest.raises(UserError, match="waves"):
        simulate(ship, "turn:35", conditions={"waves": "1/15@90"})


def test_current_carries_the_turning_ship(ship):
    calm = simulate(ship, "turn:35", u0=U0, rps=RPS).metrics
    cur = simulate(ship, "turn:35", u0=U0, rps=RPS, conditions={"current": "0.2@0"}).metrics
    # A following current adds its drift to the ground track: the advance grows.
    assert cur["advance_m"] > calm["advance_m"] * 1.05


def test_straight_run_from_rest_and_acceleration(ship):
    run = simulate(ship, "straightrun:50").metrics
    assert run["mean_speed_m_s"] == pytest.approx(50 / run["run_time_s"], rel=1e-9)
    assert run["max_speed_m_s"] < ship.U_service * 1.001
    acc = simulate(ship, "accel").metrics
    assert acc["max_speed_m_s"] == pytest.approx(ship.U_service, rel=0.01)
    assert acc["time_to_speed_s"] > 0
