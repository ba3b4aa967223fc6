"""Identification by multiple shooting: synthetic-twin recovery, statistical consistency of the
covariance, a Froude-dependent derivative, NLP gradients, and the failure exits."""

import dataclasses
import json

import casadi as ca
import numpy as np
import pytest
from scipy.stats import chi2

from shipident.cli import main
from shipident.errors import UserError
from shipident.identification import starts, verification
from shipident.identification.convex import convex_step, forward_objective
from shipident.identification.data import select_data
from shipident.identification.fitting import fit
from shipident.identification.forward import FORWARD_FD_STEP, ForwardTrial
from shipident.identification.multiple_shooting import ShootingNLP
from shipident.identification.problem import Problem
from shipident.identification.solvers import gauss_newton
from shipident.identification.solvers.gauss_newton import GaussNewtonOptions
from shipident.identification.solvers.ipopt import IpoptOptions
from shipident.identification.solvers.polish import PolishOptions, bounded_newton_step
from shipident.identification.space import ParameterSpace, priors_for
from shipident.ships import build_ship, load_ship
from shipident.shooting import prepare_trial
from shipident.simulation import simulate
from shipident.synth import synth_trialset, write_synth
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration

FREE = ["Y_v", "Y_r", "N_v", "N_r", "N_rrr", "m_y"]
SPECS = ["turn:35", "turn:-35", "zigzag:10/10", "zigzag:20/20"]
QUANTITIES = ["advance_m", "transfer_m", "tactical_diameter_m", "turning_diameter_m",
              "speed_loss_pct", "overshoot_deg", "execute_time_s"]


@pytest.fixture(scope="module")
def ship(kvlcc2_l7):
    return kvlcc2_l7


@pytest.fixture(scope="module")
def truth(ship):
    # up to 30 % away from the prior (the built-in values)
    factors = {"Y_v": 1.2, "Y_r": 0.8, "N_v": 1.25, "N_r": 0.75, "N_rrr": 1.3, "m_y": 0.8}
    return {n: ship.params[n].value * f for n, f in factors.items()}


@pytest.fixture(scope="module")
def twin_file(tmp_path_factory, truth):
    doc = synth_trialset("kvlcc2_l7", SPECS, overrides=truth, quantities=QUANTITIES)
    return write_synth(doc, str(tmp_path_factory.mktemp("twin") / "twin.yaml"))


def test_synthetic_twin_recovers_the_truth(twin_file, truth):
    res = fit(twin_file, free=FREE, prior_weight=0.0, kinds=["simulation"])
    assert res.success and res.solver.status.startswith("Converged_By_Gauss_Newton")
    for name in FREE:
        # 0.1 % (issue); the floor is the forward simulator's own step error in the data
        assert res.values()[name] == pytest.approx(truth[name], rel=1e-3), name
    assert res.identifiability["unidentifiable"] == []
    assert res.verification["ok"]
    n_data = len(res.residuals)
    assert res.dof_effective == pytest.approx(n_data - len(FREE), abs=1e-6)  # prior off
    assert res.chi2 < 1e-3  # noise-free data: only discretisation left
    rec = res.to_json()
    json.dumps(rec, allow_nan=False)
    assert {"trialset", "ship", "case", "free", "overrides", "parameters", "covariance",
            "residuals", "solver", "identifiability", "verification", "chi2", "dof_effective",
            "versions"} <= set(rec)
    assert rec["solver"]["success"] is True


def test_unidentifiable_parameter_is_named(twin_file):
    # Zig-zag overshoots and turning geometry cannot separate R_0 from k_0 once both are free
    # with a wide prior: with the prior off, at least one direction is undetermined. Only the
    # turning circles are used, whose speed loss and geometry see R_0 and k_0 only together.
    res = fit(twin_file, free=["R_0", "k_0", "N_r"], prior_weight=0.0, kinds=["simulation"],
              only=["turn_35_1"])
    und = res.identifiability["unidentifiable"]
    assert und and set(und) <= {"R_0", "k_0", "N_r"}, res.identifiability


def test_froude_dependent_derivative_from_two_speeds(tmp_path):
    ship = build_ship("kvlcc2_l7", speed_dependent=("N_r",))
    truth = {"N_r": -0.049 * 1.1, "N_r_fn1": 3.0}
    specs = ["turn:35", "zigzag:20/20", "turn:35", "zigzag:20/20"]
    conds = [{"u0": 1.179}, {"u0": 1.179}, {"u0": 0.7}, {"u0": 0.7}]
    doc = synth_trialset("kvlcc2_l7", specs, overrides=truth, ship=ship, per_manoeuvre=conds,
                         quantities=["advance_m", "tactical_diameter_m", "turning_diameter_m",
                                     "overshoot_deg", "execute_time_s"])
    path = write_synth(doc, str(tmp_path / "fn.yaml"))
    res = fit(path, free=["N_r", "N_r_fn1", "Y_v"], prior_weight=0.0, kinds=["simulation"],
              ship=ship)
    assert res.values()["N_r_fn1"] == pytest.approx(3.0, rel=2e-3)
    assert res.values()["N_r"] == pytest.approx(truth["N_r"], rel=1e-3)
    assert "N_r_fn1" not in res.identifiability["unidentifiable"]


def test_nlp_gradient_matches_finite_differences(twin_file, ship):
    ts = load_trialset(twin_file)
    trials = [ts.trial("zigzag_10_10_3")]
    data, _ = select_data(ts, trials, ("simulation",))
    space = ParameterSpace.of(ship, ["N_r", "Y_v"], priors_for(ship, ["N_r", "Y_v"]))
    shoots = [prepare_trial(ship, t, ship.params.values) for t in trials]
    nlp = ShootingNLP(Problem(ship, space, data, 1.0, shoots))
    f = ca.Function("f", [nlp.w], [ca.sumsqr(nlp.r)])
    grad = ca.Function("g", [nlp.w], [ca.gradient(ca.sumsqr(nlp.r), nlp.w)])
    w0 = nlp.initial_guess(np.array([0.3, -0.2]))
    g_ad = np.asarray(grad(w0)).ravel()
    rng = np.random.default_rng(0)
    for k in list(range(2)) + list(rng.choice(len(w0), 6, replace=False)):
        e = np.zeros_like(w0)
        e[k] = 1e-6
        fd = (float(f(w0 + e)) - float(f(w0 - e))) / 2e-6
        # central differences: O(e^2) truncation, ~1e-10/e round-off on an O(10) objective
        assert g_ad[k] == pytest.approx(fd, rel=1e-5, abs=1e-5), k


@pytest.mark.parametrize("track", [False, True])
def test_assembled_constraint_jacobian_matches_casadi(tmp_path, ship, track):
    """The constraints and their Jacobian the solver and the covariance use are assembled by
    hand from the mapped interval Jacobians: they must equal the constraints and CasADi's own
    Jacobian of them, for the free approach speed (rps given), the free revolutions (u0
    given) and the free final speed of an acceleration, with and without the track length as
    a state."""
    quantities = ["advance_m", "overshoot_deg", "time_to_speed_s"]
    doc = synth_trialset("kvlcc2_l7", ["turn:35", "zigzag:10/10", "accel"],
                         per_manoeuvre=[{"rps": 11.85}, {"u0": 1.179}, {"rps": 11.85}],
                         quantities=quantities + ["initial_turning_track_m"] * track)
    ts = load_trialset(write_synth(doc, str(tmp_path / "mixed.yaml")))
    data, _ = select_data(ts, ts.trials, ("simulation",))
    free = ["N_r", "Y_v", "R_0"]
    shoots = [prepare_trial(ship, t, ship.params.values) for t in ts.trials]
    space = ParameterSpace.of(ship, free, priors_for(ship, free))
    nlp = ShootingNLP(Problem(ship, space, data, 1.0, shoots))
    assert {"u0", "n", "uf"} <= set(nlp.kinds)
    assert nlp.nxa == len(ship.state_names) + track
    w = nlp.initial_guess(np.array([0.3, -0.2, 0.1]))
    w = w + 1e-3 * np.random.default_rng(0).normal(size=w.size)  # off the guess, nodes too
    g, ours = nlp.g_function()(w, [])
    g_ref, ref = ca.Function("ref", [nlp.w], [nlp.g, ca.jacobian(nlp.g, nlp.w)])(w)
    assert np.allclose(np.asarray(g), np.asarray(g_ref), rtol=1e-12, atol=1e-12)
    assert ours.sparsity() == ref.sparsity()
    assert np.allclose(np.asarray(ours.nonzeros()), np.asarray(ref.nonzeros()),
                       rtol=1e-12, atol=1e-12)


def test_propagated_nodes_satisfy_continuity_and_keep_every_other_variable(tmp_path, ship):
    """`ShootingNLP.propagated` (the start of the chained re-solve of the constraints) chains
    each trial's intervals from its first state, through a free approach speed, free
    revolutions and an acceleration's free final speed: continuity then holds to rounding
    from a point off the guess, and every variable but the node states is kept."""
    doc = synth_trialset("kvlcc2_l7", ["turn:35", "zigzag:10/10", "accel"],
                         per_manoeuvre=[{"rps": 11.85}, {"u0": 1.179}, {"rps": 11.85}],
                         quantities=["advance_m", "overshoot_deg", "time_to_speed_s"])
    ts = load_trialset(write_synth(doc, str(tmp_path / "chain.yaml")))
    data, _ = select_data(ts, ts.trials, ("simulation",))
    free = ["N_r", "Y_v", "R_0"]
    shoots = [prepare_trial(ship, t, ship.params.values) for t in ts.trials]
    nlp = ShootingNLP(Problem(ship, ParameterSpace.of(ship, free, priors_for(ship, free)),
                              data, 1.0, shoots))
    w = nlp.initial_guess(np.array([0.3, -0.2, 0.1]))
    w = w + 1e-3 * np.random.default_rng(0).normal(size=w.size)
    g_of = ca.Function("g", [nlp.w], [nlp.g])
    x = nlp.kinds == "x"
    n_cont = int(x.sum())  # continuity rows come first, one per node state
    assert np.abs(np.asarray(g_of(w)).ravel()[:n_cont]).max() > 1e-4
    wp = nlp.propagated(w)
    assert np.abs(np.asarray(g_of(wp)).ravel()[:n_cont]).max() < 1e-10
    assert np.array_equal(wp[~x], w[~x])


def test_convex_start_lowers_the_starting_objective(twin_file, ship):
    ts = load_trialset(twin_file)
    data, _ = select_data(ts, ts.trials, ("simulation",))
    priors = priors_for(ship, FREE)
    space = ParameterSpace.of(ship, FREE, priors)
    z0 = np.zeros(len(FREE))
    f0, _ = forward_objective(ship, ts.trials, space, data, 0.0, z0)
    z1, info = convex_step(ship, ts.trials, space, data, 0.0, z0)
    f1, _ = forward_objective(ship, ts.trials, space, data, 0.0, z1)
    assert f1 < 0.5 * f0
    assert info["objective_before"] == pytest.approx(f0)
    assert info["objective_after"] == pytest.approx(f1)
    # the step respects the physical signs (bounds): Y_v <= 0, m_y >= 0
    theta = {n: priors[n][0] + priors[n][1] * z1[k] for k, n in enumerate(FREE)}
    assert theta["Y_v"] <= 0 and theta["m_y"] >= 0


def test_cli_fit_writes_fit_json(twin_file, tmp_path, capsys):
    out = tmp_path / "fit"
    code = main(["fit", twin_file, "--free", "N_r,Y_v", "--kinds", "simulation",
                 "--out", str(out), "--json"])
    assert code == 0
    rec = json.loads((out / "fit.json").read_text())
    assert rec["solver"]["success"] is True and rec["verification"]["ok"] is True
    assert set(rec["parameters"]) == {"N_r", "Y_v"}
    stdout = json.loads(capsys.readouterr().out)
    assert stdout["chi2"] == rec["chi2"]


def test_failed_solve_exits_2_and_writes_no_success(twin_file, tmp_path, capsys, monkeypatch):
    out = tmp_path / "fit"
    out.mkdir()
    (out / "fit.json").write_text(json.dumps({"solver": {"success": True}}))  # a stale success
    monkeypatch.setattr(gauss_newton, "DEFAULTS", GaussNewtonOptions(max_iter=1))
    code = main(["fit", twin_file, "--free", "N_r,Y_v,N_v", "--kinds", "simulation",
                 "--prior-weight", "0", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and "Gauss-Newton solver did not converge" in err
    assert "Maximum_Iterations_Exceeded" in err
    rec = json.loads((out / "fit.json").read_text())
    assert rec["success"] is False and rec["solver"]["success"] is False


def test_verification_failure_exits_3(twin_file, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(verification, "VERIFY_REL", 1e-14)
    monkeypatch.setattr(verification, "VERIFY_SIGMA", 1e-14)
    out = tmp_path / "fit"
    code = main(["fit", twin_file, "--free", "N_r", "--kinds", "simulation", "--out", str(out)])
    assert code == 3
    assert "unverified" in capsys.readouterr().err
    rec = json.loads((out / "fit.json").read_text())
    assert rec["solver"]["success"] is False and rec["verification"]["ok"] is False


@pytest.mark.parametrize("argv, fragment", [
    (["--free", "Q_zz"], "Q_zz"),
    (["--free", "N_r", "--only", "nope"], "nope"),
    (["--free", "N_r", "--kinds", "guess"], "guess"),
    (["--free", "N_r", "--prior-weight", "-1"], "prior-weight"),
])
def test_fit_user_errors_exit_1(twin_file, capsys, argv, fragment):
    code = main(["fit", twin_file, "--kinds", "simulation"] + argv if "--kinds" not in argv
                else ["fit", twin_file] + argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 1 and len(err) == 1 and fragment in err[0]


def test_synth_cli_writes_a_loadable_trial_file(tmp_path, capsys):
    path = tmp_path / "s.yaml"
    code = main(["synth", "kvlcc2_l7", "--manoeuvres", "turn:35,zigzag:20/20,n=3",
                 "--set", "N_r=-0.04", "--out", str(path)])
    assert code == 0
    ts = load_trialset(str(path))
    assert [t.manoeuvre for t in ts.trials] == ["turn:35", "zigzag:20/20,n=3"]
    assert all(q.kind == "simulation" for t in ts.trials for q in t.measured)


@pytest.mark.slow
def test_covariance_is_consistent_over_noisy_seeds(ship, truth):
    """(theta_hat - theta)^T C^-1 (theta_hat - theta) below the chi-square 95 % quantile in at
    least 16 of 20 seeds (issue): the linearised covariance describes the real scatter."""
    free = ["Y_v", "N_r", "m_y"]
    truth = {n: truth[n] for n in free}  # the fixed parameters stay at their true (nominal) values
    sig = {"overshoot_deg": 0.5, "tactical_diameter_m": 0.2, "advance_m": 0.2}
    limit = chi2.ppf(0.95, len(free))
    inside = 0
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(20):
            doc = synth_trialset("kvlcc2_l7", ["turn:35", "zigzag:20/20"], overrides=truth,
                                 quantities=list(sig), noise=sig, seed=seed)
            path = write_synth(doc, f"{tmp}/noisy{seed}.yaml")
            res = fit(path, free=free, prior_weight=0.0, kinds=["simulation"],
                      convex_start=False)
            d = np.array([res.values()[n] - truth[n] for n in free])
            nees = float(d @ np.linalg.solve(res.covariance, d))
            inside += nees < limit
    assert inside >= 16, inside


def test_acceleration_is_fitted_with_its_final_speed_free(tmp_path):
    """An acceleration's events sit at fractions of the steady final speed, which moves with
    the parameters: the NLP carries it as a variable held by the surge balance."""
    ship = load_ship("kvlcc2_l7")
    truth = {"R_0": 0.022 * 1.2}
    # fixed revolutions: without them the MMG ship's "full power" is the service speed's
    # revolutions of whatever model runs, and the final speed could not tell R_0
    doc = synth_trialset("kvlcc2_l7", ["accel"], overrides=truth, conditions={"rps": 11.85},
                         quantities=["time_to_speed_s", "max_speed_m_s"])
    path = write_synth(doc, str(tmp_path / "accel.yaml"))
    res = fit(path, free=["R_0"], prior_weight=0.0, kinds=["simulation"])
    assert res.success
    # the final speed pins R_0 (U_final ~ R_0^-1/2 at fixed revolutions); discretisation of
    # the long, slow approach to the final speed limits the recovery to about 0.5 %
    assert res.values()["R_0"] == pytest.approx(truth["R_0"], rel=5e-3)
    assert {r["quantity"] for r in res.residuals} == {"time_to_speed_s", "max_speed_m_s"}
    assert ship.params["R_0"].value == 0.022  # the built-in ship is untouched


def test_polish_finishes_a_fit_ipopt_stopped_short(twin_file):
    """IPOPT stopped after 2 iterations; the reduced-space Newton polish must reach the
    minimum the full IPOPT solve reaches, and say that it did."""
    free = ["N_r", "Y_v", "N_v"]
    ref = fit(twin_file, free=free, prior_weight=1.0, kinds=["simulation"], solver="ipopt",
              convex_start=True)
    res = fit(twin_file, free=free, prior_weight=1.0, kinds=["simulation"], solver="ipopt",
              convex_start=True, ipopt=IpoptOptions(max_iter=2))
    assert res.success and res.solver.status == "Converged_By_Reduced_Newton_Polish"
    assert res.solver.polish["ipopt_status"] == "Maximum_Iterations_Exceeded"
    assert res.solver.polish["decrement"] < PolishOptions().decrement
    assert any("reduced-space Newton polish" in n for n in res.notes)
    for n in free:
        # the polish stops at EDM < 1e-4, about 0.014 posterior std from the minimum
        std = ref.parameters[n].std
        assert abs(res.values()[n] - ref.values()[n]) < 0.02 * std, n
    assert res.chi2 == pytest.approx(ref.chi2, rel=1e-3, abs=1e-6)


def test_bounded_newton_step_is_the_box_constrained_minimum_of_the_quadratic():
    """The polish's step on a quadratic model 0.5 dz H dz + g dz in a box: inside the box it
    is the Newton step; where that step leaves the box the result is the box-constrained
    minimiser (found here by L-BFGS-B), the blocked parameter on its bound."""
    from scipy.optimize import minimize

    H = np.array([[2.0, 0.8, 0.1], [0.8, 1.0, 0.2], [0.1, 0.2, 3.0]])
    z, lo, hi = np.array([1.0, 1.0, 1.0]), np.zeros(3), np.full(3, 10.0)
    for g in (np.array([0.5, -0.2, 0.3]), np.array([5.0, -1.0, 0.6]),
              np.array([-30.0, 1.0, 9.0])):
        newton = -np.linalg.solve(H, g)
        dz = bounded_newton_step(H, g, z, lo, hi, newton)
        ref = minimize(lambda d, g=g: 0.5 * d @ H @ d + g @ d, np.zeros(3),
                       jac=lambda d, g=g: H @ d + g, bounds=list(zip(lo - z, hi - z)),
                       method="L-BFGS-B", options={"ftol": 1e-14, "gtol": 1e-12}).x
        assert np.all(z + dz >= lo - 1e-12) and np.all(z + dz <= hi + 1e-12)
        assert dz == pytest.approx(ref, abs=1e-6)
        if np.all((z + newton >= lo) & (z + newton <= hi)):
            assert dz == pytest.approx(newton, abs=1e-12)
    assert np.any((z + newton < lo) | (z + newton > hi))  # the last case does leave the box


def test_forward_trial_fits_like_multiple_shooting(twin_file):
    """A trial fitted by forward simulation (single shooting, central differences) gives the
    multiple-shooting fit's values: the same MAP problem by another transcription."""
    free = ["N_r", "Y_v"]
    ms = fit(twin_file, free=free, kinds=["simulation"], only=["turn_35_1", "zigzag_20_20_4"])
    ss = fit(twin_file, free=free, kinds=["simulation"], only=["turn_35_1", "zigzag_20_20_4"],
             forward=["zigzag_20_20_4"])
    assert ss.success and any("forward simulation" in n for n in ss.notes)
    for n in free:
        # the transcriptions differ by discretisation (well below 1e-3 relative: the
        # verification tolerance) and the forward derivatives by O(h^2) at h = 1e-3 std
        assert abs(ss.values()[n] - ms.values()[n]) < 0.01 * ms.parameters[n].std, n
        assert ss.parameters[n].std == pytest.approx(ms.parameters[n].std, rel=0.02)


def test_all_forward_fit_is_a_least_squares_problem_with_the_same_answer(twin_file):
    """With every trial forward-simulated the NLP has no constraints: scipy's bounded least
    squares solves it, and gives the multiple-shooting fit's values and std."""
    free, only = ["N_r", "Y_v"], ["turn_35_1", "zigzag_20_20_4"]
    ms = fit(twin_file, free=free, kinds=["simulation"], only=only)
    ss = fit(twin_file, free=free, kinds=["simulation"], only=only, forward=only)
    assert ss.success and ss.solver.method == "least_squares"
    assert ss.verification["ok"]
    for n in free:
        assert abs(ss.values()[n] - ms.values()[n]) < 0.01 * ms.parameters[n].std, n
        assert ss.parameters[n].std == pytest.approx(ms.parameters[n].std, rel=0.02)


def test_the_same_fit_twice_in_one_process_is_the_same(twin_file):
    """Reproducibility: the convex start's QP is cached per shape, and its solver must not
    start from the previous fit's solution (it did: the catamaran's repeated fit took 65, 73
    and 58 iterations)."""
    kw = {"free": ["N_r", "Y_v", "N_v"], "kinds": ["simulation"], "prior_weight": 1.0,
          "convex_start": True}
    a, b = fit(twin_file, **kw), fit(twin_file, **kw)
    assert a.start["objective_after"] == b.start["objective_after"]
    assert a.values() == b.values() and a.solver.iterations == b.solver.iterations


def test_fit_json_carries_the_trial_files_targets(twin_file):
    """fit.targets reach fit.json as "targets" (what the report checks); none gives {}."""
    ts = load_trialset(twin_file)
    plain = fit(ts, free=["N_r"], kinds=["simulation"], only=["turn_35_1"])
    assert plain.to_json()["targets"] == {}
    ts.fit = dict(ts.fit or {}, targets={"chi2_per_dof": 2, "within_pct": 5})
    res = fit(ts, free=["N_r"], kinds=["simulation"], only=["turn_35_1"])
    assert res.to_json()["targets"] == {"chi2_per_dof": 2.0, "within_pct": 5.0}


def test_least_squares_falls_back_to_trf_where_dogbox_stops_short(twin_file, monkeypatch):
    """Where the polish finds dogbox's end point is not a minimum, the fit runs the
    trust-region-reflective method from the same start, says so, and reaches the answer."""
    free, only = ["N_r", "Y_v"], ["turn_35_1", "zigzag_20_20_4"]
    ref = fit(twin_file, free=free, kinds=["simulation"], only=only, forward=only)
    assert ref.solver.algorithm == "dogbox"
    real, calls = starts.polish, []

    def first_short(nlp, w, before, options=None, quiet=True):
        calls.append(before.algorithm)
        w, out = real(nlp, w, before, options, quiet=quiet)
        if len(calls) == 1:  # as if dogbox had stopped at a saddle
            return w, dataclasses.replace(out, converged=False)
        return w, out

    monkeypatch.setattr(starts, "polish", first_short)
    res = fit(twin_file, free=free, kinds=["simulation"], only=only, forward=only)
    assert calls == ["dogbox", "trf"]
    assert res.success and res.solver.algorithm == "trf"
    assert any("trust-region-reflective least squares from the same start" in n
               for n in res.notes)
    for n in free:
        assert abs(res.values()[n] - ref.values()[n]) < 0.01 * ref.parameters[n].std, n


def _space(ship, name, mean, std):
    """One free parameter with the given prior and the ship's bounds."""
    return ParameterSpace.of(ship, [name], {name: (mean, std)})


def test_forward_jacobian_is_one_sided_at_a_bound(ship, twin_file):
    """A step beyond a bound is not a ship (with_params refuses it): there the forward
    Jacobian is the one-sided difference from inside, elsewhere the central one."""
    ts = load_trialset(twin_file)
    trial = next(t for t in ts.trials if t.id == "turn_35_1")
    mean, std = ship.params["N_r"].value, 0.1 * abs(ship.params["N_r"].value)
    rows = [("tactical_diameter_m", None)]
    h = FORWARD_FD_STEP
    z = np.array([0.3])
    space = _space(ship, "N_r", mean, std)
    free_cb = ForwardTrial("fw_free", ship, trial, space, rows)
    capped = ForwardTrial("fw_cap", ship, trial,
                          dataclasses.replace(space, z_hi=np.array([0.3])), rows)
    f0, up, dn = (free_cb.values(z + d)[0] for d in (0.0, h, -h))
    assert free_cb.jacobian(z)[0, 0] == pytest.approx((up - dn) / (2 * h), rel=1e-12)
    assert capped.jacobian(z)[0, 0] == pytest.approx((f0 - dn) / h, rel=1e-12)
    # and the two agree to O(h) (a smooth quantity): the one-sided value is a derivative
    assert capped.jacobian(z)[0, 0] == pytest.approx(free_cb.jacobian(z)[0, 0], rel=0.01)


def test_forward_run_on_a_lower_bound_of_zero(ship, twin_file):
    """z on a parameter's bound maps onto it only to within rounding: m_y's bound 0 came out
    as -1.1e-16 (with_params refuses it) and the run at the bound returned NaN, so the polish
    could not put an added mass on its bound. The forward run clips to the parameter's own
    bounds."""
    ts = load_trialset(twin_file)
    trial = next(t for t in ts.trials if t.id == "turn_35_1")
    mean, std = 0.7948328959025827, 0.1364055597730084
    lo = (0.0 - mean) / std
    assert mean + std * lo < 0.0  # the rounding this is about
    space = dataclasses.replace(_space(ship, "m_y", mean, std), z_lo=np.array([lo]),
                                z_hi=np.array([np.inf]))
    cb = ForwardTrial("fw_bound", ship, trial, space, [("tactical_diameter_m", None)])
    at_bound = cb.values(np.array([lo]))[0]
    assert np.isfinite(at_bound)
    res = simulate(ship.with_params(m_y=0.0), trial.spec, conditions=trial.conditions)
    assert at_bound == pytest.approx(res.metrics["tactical_diameter_m"], rel=1e-12)


def test_approach_speed_prior_on_a_forward_trial():
    """fit.priors u0:TRIAL on a forward-simulated trial acts on its simulated approach speed:
    a tight prior at 15 kn makes the jets' flow per rpm give 15 kn at 1940 rpm (the built-in
    flow gives about 22 kn)."""
    ts = load_trialset("catamaran")
    tid = "zigzag30_rpm1940"
    ts.fit = {"priors": {f"u0:{tid}": {"mean": "15 kn", "std": "0.05 kn"}}}
    res = fit(ts, free=["jet_flow_coef"], only=[tid], forward=[tid])
    assert res.success
    trial = next(t for t in ts.trials if t.id == tid)
    s = load_ship("catamaran").with_params(**res.values())
    u0 = simulate(s, trial.spec, conditions=trial.conditions).u0
    # 0.2 kn = 4 prior std: the zig-zag's overshoots pull on the flow too, but weakly (2 deg
    # sigma); without the prior row the approach stays near the built-in 22 kn
    assert u0 == pytest.approx(15 * 1852 / 3600, abs=0.2 * 1852 / 3600)


def test_approach_speed_prior_needs_a_free_approach_speed(twin_file):
    # the twin's approaches run at a given speed with the revolutions solved for it
    ts = load_trialset(twin_file)
    ts.fit = {"priors": {"u0:turn_35_1": {"mean": 7.0, "std": 0.1}}}
    for forward in ([], ["turn_35_1"]):
        with pytest.raises(UserError, match="u0:turn_35_1.*no free approach speed"):
            fit(ts, free=["N_r"], kinds=["simulation"], only=["turn_35_1"], forward=forward)


def test_forward_trial_must_exist(twin_file):
    with pytest.raises(UserError, match="fit.forward.*no trial 'nope'"):
        fit(twin_file, free=["N_r"], kinds=["simulation"], forward=["nope"])


def test_a_start_whose_events_do_not_occur_is_moved_toward_the_prior(twin_file, truth, ship):
    """At N_v = -0.3 (about twice the prior) the 10/10 zig-zag's yaw rate never turns, so no
    transcription exists there: the start is moved along the line to the prior mean until
    every event occurs, the fit converges to the truth and the record says how far it was
    moved."""
    others = ship.with_params(**{k: v for k, v in truth.items() if k != "N_v"})
    res = fit(twin_file, free=["N_v"], ship=others, prior_weight=0.0, kinds=["simulation"],
              start={"N_v": -0.3})
    assert res.success
    assert res.values()["N_v"] == pytest.approx(truth["N_v"], rel=1e-3)
    pulled = res.start["pulled_toward_prior"]
    assert 0 < pulled < 1
    assert any(f"moved {100 * pulled:g} % of the way to the prior mean" in n for n in res.notes)
