"""The error-controlled integrator (Dormand-Prince 5(4) in the compiled phase driver, the
steering gear's stiff state advanced on its own): it converges to the fixed-step solution, keeps
the output grid, does far less work than RK4 where the run is steady, and without a compiler
`simulate` falls back to RK4 at half the step."""

import numpy as np
import pytest

import shipident.simulation as S
from shipident.phasedriver import decoupled
from shipident.ships import load_ship

pytestmark = pytest.mark.integration

U0, RPS = 1.179, 11.851462286786361  # KVLCC2 L7 at its self-propulsion point


@pytest.fixture(scope="module")
def ship(kvlcc2_l7):
    if S.Integrator.of(kvlcc2_l7).driver is None:
        pytest.skip("no C compiler: the error-controlled method needs the compiled driver")
    return kvlcc2_l7


def _dp54(ship, spec, rtol):
    setup = S.prepare(ship, spec, u0=U0, rps=RPS)
    integ = S.Integrator.of(ship)
    run = S._Run(ship, integ, setup.p, setup.e, setup.u_base, setup.h, method="dp54",
                 rtol=rtol, atol=S.tolerances(ship, setup.U0, setup.x0, rtol))
    run._append_row(0.0, setup.x0, "order", "")
    run.phases(setup.x0, 0.0, setup.protocol.phases)
    return S.finish(setup, run.frame(), run.events), integ.driver.nfev


def _fine(ship, spec, steps=160):
    old = S.STEPS_PER_LENGTH
    try:
        S.STEPS_PER_LENGTH = steps
        return S.run_setup(S.prepare(ship, spec, u0=U0, rps=RPS), "rk4")
    finally:
        S.STEPS_PER_LENGTH = old


def _worst(a, b):
    out = 0.0
    for name, ref in b.items():
        x, y = np.atleast_1d(a[name]).astype(float), np.atleast_1d(ref).astype(float)
        out = max(out, float(np.max(np.abs(x - y) / np.maximum(np.abs(y), 1e-9))))
    return out


def test_the_steering_gear_is_the_decoupled_state():
    l7, cat = load_ship("kvlcc2_l7"), load_ship("catamaran")
    # delta' = rate tanh((delta_cmd - delta) / (rate tau_R)) reads no other state; u, v, r and
    # the positions all read others
    assert [l7.state_names[i] for i in decoupled(l7.rhs)] == ["delta"]
    names = [cat.state_names[i] for i in decoupled(cat.rhs)]
    assert "delta" in names and "u" not in names and "psi" not in names


@pytest.mark.parametrize("spec", ["turn:35", "zigzag:20/20"])
def test_error_controlled_steps_converge_to_the_fixed_step_solution(ship, spec):
    fine = _fine(ship, spec).metrics
    loose, _ = _dp54(ship, spec, 1e-4)
    tight, _ = _dp54(ship, spec, 1e-9)
    # a wrong coefficient of the pair or of its continuous extension leaves an error of the
    # order of the step (1e-3 and more) whatever the tolerance; RK4 at 160 steps per L/U is
    # itself within about 1e-7 of the exact solution here
    assert _worst(tight.metrics, fine) < 2e-6
    assert _worst(tight.metrics, fine) < _worst(loose.metrics, fine)


def test_rows_keep_the_grid_and_the_events(ship):
    setup = S.prepare(ship, "zigzag:20/20", u0=U0, rps=RPS)
    rk4 = S.run_setup(setup, "rk4")
    dp, _ = _dp54(ship, "zigzag:20/20", S.RTOL)
    assert [n for n, _, _ in dp.events] == [n for n, _, _ in rk4.events]
    # RK4 at 25 steps per L/U places the events within 4e-3 s of the converged times
    assert np.allclose([t for _, t, _ in dp.events], [t for _, t, _ in rk4.events], atol=0.01)
    # every row between events is on its phase's grid t0 + k h, k = 1, 2, ... without a gap
    t, events = dp.columns["t"], dp.columns["event"]
    start, k = 0.0, 0
    for ti, ev in zip(t[1:], events[1:]):
        if ev:
            start, k = ti, 0
            continue
        k += 1
        assert ti == pytest.approx(start + k * setup.h, abs=1e-9)
    # the continuous extension between steps: the rows follow the converged solution. By the
    # last overshoot (140 s) both have drifted apart by 3e-5 relative in time (the execute
    # times' error), 3e-3 s, which the rudder, moving at 0.27 rad/s, turns into 8e-4 rad
    fine = _fine(ship, "zigzag:20/20")
    for name in ("u", "v", "r", "psi", "delta"):
        ref = np.interp(t, fine.columns["t"], fine.columns[name])
        scale = np.max(np.abs(fine.columns[name]))
        assert np.max(np.abs(dp.columns[name] - ref)) < 5e-3 * scale, name


def test_a_steady_turn_takes_few_steps(ship):
    _, nfev_dp = _dp54(ship, "turn:35", S.RTOL)
    S.run_setup(S.prepare(ship, "turn:35", u0=U0, rps=RPS), "rk4")
    nfev_rk4 = S.Integrator.of(ship).driver.nfev
    # RK4 takes 4 evaluations per grid step; the error-controlled steps grow to several L/U in
    # the steady circle once the steering gear no longer bounds them (with the rudder angle in
    # the error-controlled system they stay at its stability bound, 1.65 h, and the count is
    # about RK4's)
    assert nfev_dp < nfev_rk4 / 4


def test_the_steering_gears_looser_flag_saves_steps_of_a_zigzag(ship, monkeypatch):
    fine = _fine(ship, "zigzag:20/20").metrics
    loose, nfev_loose = _dp54(ship, "zigzag:20/20", S.RTOL)
    monkeypatch.setattr(S, "DECOUPLED_TOL", 1.0)
    tight, nfev_tight = _dp54(ship, "zigzag:20/20", S.RTOL)
    # the rudder's term in the error norm only flags a rate that is not smooth within a step:
    # at DECOUPLED_TOL times its scale the zig-zag takes about 30 % fewer evaluations (832
    # against 1198) and stays within the simulator's stated accuracy, like the tighter flag
    assert nfev_loose < 0.8 * nfev_tight
    assert _worst(loose.metrics, fine) < 1e-4 and _worst(tight.metrics, fine) < 1e-4


def test_without_a_compiler_simulate_takes_rk4_at_half_the_step(ship, monkeypatch):
    ref = _fine(ship, "turn:35").metrics
    fast = S.simulate(ship, "turn:35", u0=U0, rps=RPS)
    monkeypatch.setattr(S.Integrator.of(ship), "driver", None)
    slow = S.simulate(ship, "turn:35", u0=U0, rps=RPS)
    h = S.prepare(ship, "turn:35", u0=U0, rps=RPS).h
    assert np.allclose(np.diff(slow.columns["t"][1:6]), h / S.FALLBACK_REFINE)
    # both within the simulator's stated accuracy of the converged solution
    assert _worst(slow.metrics, ref) < 1e-4 and _worst(fast.metrics, ref) < 1e-4
