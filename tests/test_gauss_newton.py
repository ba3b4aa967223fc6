"""The condensed, globalised Gauss-Newton solver (shipident.identification.solvers.gauss_newton):
on small residual functions of its own (the trust region's acceptance test, undetermined
directions, failed evaluations, the NL2SOL secant condition) and on a synthetic twin through
the multiple-shooting transcription."""

import numpy as np
import pytest

from shipident.identification.condensed import Failures, Point
from shipident.identification.fitting import fit
from shipident.identification.solvers.gauss_newton import (
    GaussNewtonOptions,
    _dgw_update,
    solve_gauss_newton,
    trust_region_step,
)
from shipident.identification.starts import _failure
from shipident.synth import synth_trialset, write_synth


class _Space:
    def __init__(self, n, lo=-np.inf, hi=np.inf):
        self.z_lo, self.z_hi = np.full(n, lo), np.full(n, hi)


class _Problem:
    def __init__(self, n):
        self.space = _Space(n)


class _NLP:
    def __init__(self, names):
        self.free = list(names)


class Toy:
    """A condensed problem of a residual function of z alone, with the interface the solver
    reads (start, at, failures, regrids, chained, evaluations); `bad(z)` marks points that cannot be
    evaluated (a re-solve that fails)."""

    def __init__(self, residuals, jacobian, names, bad=None):
        self.residuals, self.jacobian, self.bad = residuals, jacobian, bad
        self.nlp = _NLP(names)
        self.problem = _Problem(len(names))
        self.failures = Failures()
        self.regrids = 0
        self.chained = 0
        self.evaluations = 0
        self.visited = []

    def _point(self, z):
        self.evaluations += 1
        if self.bad is not None and self.bad(z):
            self.failures.add("non-finite constraint values (NaN) in the re-solve")
            return None
        r = np.asarray(self.residuals(z), dtype=float)
        pt = Point(np.array(z, dtype=float), np.array(z, dtype=float), self.nlp, r,
                   np.asarray(self.jacobian(z), dtype=float))
        self.visited.append(pt.f)
        return pt

    def start(self, z0):
        return self._point(z0)

    def at(self, z, base):
        return self._point(z)


def rosenbrock():
    """r = (10 (z1 - z0^2), 1 - z0): the Gauss-Newton model overshoots along the valley, so a
    full step from (-1.2, 1) raises the true objective."""
    return Toy(lambda z: [10 * (z[1] - z[0] ** 2), 1 - z[0]],
               lambda z: [[-20 * z[0], 10], [-1, 0]], ["a", "b"])


def test_a_step_that_raises_the_true_objective_is_rejected():
    toy = rosenbrock()
    pt, rep = solve_gauss_newton(toy, np.array([-1.2, 1.0]),
                                 GaussNewtonOptions(trust=10.0, decrement=1e-14), quiet=True)
    assert rep.converged and np.allclose(pt.z, [1, 1], atol=1e-5)
    # a large first trust radius: the first trial point is worse and must be refused
    assert rep.gauss_newton["rejected"] >= 1
    assert max(toy.visited[1:]) > toy.visited[0]  # some trial point was worse ...
    # ... yet every accepted iterate improved: the solver's path is monotone
    accepted = [toy.visited[0]]
    for f in toy.visited[1:]:
        if f < accepted[-1]:
            accepted.append(f)
    assert accepted[-1] == pytest.approx(pt.f)
    assert pt.f < 1e-10


def test_failed_evaluations_are_rejected_and_summarised_once(capsys):
    toy = rosenbrock()
    # the second and third evaluations (the first trial points) cannot be re-solved
    toy.bad = lambda z: toy.evaluations in (2, 3)
    pt, rep = solve_gauss_newton(toy, np.array([-1.2, 1.0]),
                                 GaussNewtonOptions(trust=3.0, decrement=1e-14), quiet=True)
    n_failed = toy.failures.counts.get("non-finite constraint values (NaN) in the re-solve", 0)
    assert n_failed == 2 and rep.gauss_newton["rejected"] >= 2
    assert rep.gauss_newton["failed_evaluations"] == toy.failures.counts
    lines = [n for n in rep.notes if "could not be evaluated" in n]
    assert len(lines) == 1 and f"{n_failed} x" in lines[0]
    assert capsys.readouterr().err == ""  # quiet: nothing streamed
    assert rep.converged and pt.f < 1e-10


def test_an_undetermined_direction_is_held_and_named():
    # one residual of two parameters: a + b is determined, a - b is not
    toy = Toy(lambda z: [z[0] + z[1] - 1.0], lambda z: [[1.0, 1.0]], ["a", "b"])
    pt, rep = solve_gauss_newton(toy, np.array([0.3, -0.1]), quiet=True)
    assert rep.converged and pt.z.sum() == pytest.approx(1.0, abs=1e-8)
    # not chased: the undetermined component a - b is where it started
    assert pt.z[0] - pt.z[1] == pytest.approx(0.4, abs=1e-8)
    assert rep.gauss_newton["undetermined"] == ["a", "b"]
    assert any("not determined by the data" in n for n in rep.notes)


def test_a_fit_that_does_not_converge_names_the_undetermined_parameters():
    toy = Toy(lambda z: [np.exp(z[0] + z[1]) - 3.0, 0.0],
              lambda z: [[np.exp(z[0] + z[1])] * 2, [0.0, 0.0]], ["N_r", "Y_v"])
    _, rep = solve_gauss_newton(toy, np.zeros(2), GaussNewtonOptions(max_iter=1), quiet=True)
    assert not rep.converged
    msg = str(_failure(rep))
    assert "do not determine N_r, Y_v" in msg and "singular values" in msg


def test_trust_region_step_respects_radius_and_bounds():
    H = np.array([[2.0, 0.0], [0.0, 1.0]])
    g = np.array([-4.0, -4.0])  # Newton step (2, 4)
    d = trust_region_step(H, g, 1.0, np.zeros(2), np.full(2, -10.0), np.full(2, 10.0),
                          np.zeros(2, bool))
    assert np.linalg.norm(d) == pytest.approx(1.0, rel=1e-8)
    d = trust_region_step(H, g, 100.0, np.zeros(2), np.full(2, -10.0), np.array([10, 0.5]),
                          np.zeros(2, bool))
    # b stops on its bound 0.5, a takes its own Newton step (the Hessian is diagonal)
    assert d == pytest.approx([2.0, 0.5])


def test_structured_update_meets_the_secant_condition():
    rng = np.random.default_rng(3)
    A = rng.standard_normal((4, 4))
    S = A + A.T
    s, y_sharp = rng.standard_normal(4), rng.standard_normal(4)
    y = y_sharp + 3 * s  # y^T s > 0
    S1 = _dgw_update(S, s, y, y_sharp)
    assert S1 @ s == pytest.approx(y_sharp, rel=1e-10, abs=1e-12)
    assert S1 == pytest.approx(S1.T)


@pytest.mark.integration
def test_twin_recovered_by_multiple_shooting_from_a_drawn_start(tmp_path, kvlcc2_l7):
    """Noise-free turn and zig-zag of KVLCC2 L7 with N_r and Y_v 20 % off the prior: the
    condensed Gauss-Newton fit (the default) recovers both from two starts, every start
    recorded."""
    truth = {"N_r": kvlcc2_l7.params["N_r"].value * 0.8, "Y_v": kvlcc2_l7.params["Y_v"].value * 1.2}
    doc = synth_trialset("kvlcc2_l7", ["turn:35", "zigzag:20/20"], overrides=truth,
                         quantities=["advance_m", "tactical_diameter_m", "overshoot_deg"])
    path = write_synth(doc, str(tmp_path / "twin.yaml"))
    res = fit(path, free=["N_r", "Y_v"], prior_weight=0.0, kinds=["simulation"], starts=2,
              seed=2)
    assert res.success and res.solver.status.startswith("Converged_By_Gauss_Newton")
    for name, value in truth.items():
        # the data are the simulator's, the fit's the shooting grid's: 1e-3 covers that
        assert res.values()[name] == pytest.approx(value, rel=1e-3), name
    rec = res.to_json()
    assert rec["solver"]["method"] == "multiple_shooting"
    assert [s["kept"] for s in rec["starts"]].count(True) == 1
    assert set(rec["starts"][0]) >= {"objective", "success", "iterations", "wall_s", "kept"}


@pytest.mark.parametrize("argv, fragment", [
    (["--starts", "0"], "--starts"), (["--starts", "two"], "--starts"),
    (["--seed", "-1"], "--seed"), (["--method", "newton"], "--method"),
])
def test_bad_start_options_are_one_line_user_errors(capsys, argv, fragment):
    from shipident.cli import main

    code = main(["fit", "herso1"] + argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 1 and len(err) == 1 and fragment in err[0]
