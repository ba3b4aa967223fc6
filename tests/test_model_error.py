"""The model error (issue 15, ident/identification/modelerror.py, docs/method.md): the
restricted-likelihood estimate against closed forms that have a known answer, zero when the
data are consistent with their sigmas, the Birge ratio of a small family, the sandwich
covariance; the two bands of a prediction (parameters, model error, total, percentiles); the
acceptance judged with the measurement sigma alone, so that a model error never turns a miss
into a pass; compare's z; leave-one-out's coverage.
"""

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.stats import binom, multivariate_normal

from shipident import acceptance
from shipident import predict as predict_module
from shipident.compare import compare_trialset
from shipident.identification import modelerror
from shipident.identification.modelerror import FAMILIES, LR_KEEP, estimate, family_of
from shipident.predict import FittedModel, Prediction
from shipident.registry import METRICS
from shipident.studies import coverage


def records(quantity, measured, fitted, sigma):
    return [{"trial": f"t{k}", "quantity": quantity, "index": None, "measured": float(m),
             "fitted": float(f), "sigma": float(s)}
            for k, (m, f, s) in enumerate(np.broadcast(measured, fitted, sigma))]


def regression(n, p, tau, seed, sigma=1.0):
    """n overshoot values (deg) of a model linear in p parameters (a polynomial in t), fitted
    by least squares with the prior off: (residual records, whitened Jacobian, RSS)."""
    rng = np.random.default_rng(seed)
    t = np.linspace(-1, 1, n)
    X = np.vander(t, p, increasing=True)
    y = X @ np.arange(1.0, p + 1) + 10 + rng.normal(0, math.hypot(sigma, tau), n)
    beta = np.linalg.lstsq(X, y, rcond=None)[0]
    fitted = X @ beta
    J = -X / sigma  # d((measured - model) / sigma) / d beta
    rss = float(np.sum((y - fitted) ** 2))
    return records("overshoot_deg", y, fitted, sigma), J, rss


# -- the estimate against closed forms ----------------------------------------------------------
@pytest.mark.parametrize("p", [1, 2, 3])
def test_restricted_likelihood_has_the_closed_form_answer(p):
    """One family, equal sigmas, a model linear in p parameters with the prior off: the REML
    estimate of the total variance is RSS / (n - p) (Harville 1977), so the model error is
    sqrt(RSS / (n - p) - sigma^2). The plain maximum likelihood would give RSS / n, a model
    error smaller by more than 5 % here: the test tells the two apart. Optimiser tolerance:
    1e-4 relative."""
    n, sigma = 10, 1.0
    recs, J, rss = regression(n, p, tau=3.0, seed=4, sigma=sigma)
    got = estimate(recs, J, method="reml")["overshoot"]
    want = math.sqrt(rss / (n - p) - sigma ** 2)
    ml = math.sqrt(rss / n - sigma ** 2)
    assert got["method"] == "reml" and got["unit"] == "deg" and got["n_values"] == n
    assert got["std"] == pytest.approx(want, rel=1e-4)
    assert abs(ml - want) > 0.05 * want


def test_leave_one_out_has_the_closed_form_answer():
    """Leave-one-value-out with a constant mean (p = 1, prior off, equal sigmas): the left-out
    residual is e_(i) = n/(n-1) (y_i - mean y) with variance v n/(n-1), v = sigma^2 + tau^2,
    whose maximum-likelihood v is RSS / (n - 1): the REML answer again. Without the
    parameters' share in the predictive variance it would be n RSS / (n-1)^2, a model error
    6 % larger here. Each value its own trial, so the default criterion is leave-one-out."""
    n, sigma = 10, 1.0
    recs, J, rss = regression(n, 1, tau=3.0, seed=4, sigma=sigma)
    got = estimate(recs, J)["overshoot"]
    assert got["method"] == "loo"
    want = math.sqrt(rss / (n - 1) - sigma ** 2)
    assert got["std"] == pytest.approx(want, rel=1e-4)
    assert math.sqrt(n * rss / (n - 1) ** 2 - sigma ** 2) > 1.05 * want
    # fewer than LOO_MIN_TRIALS trials: the restricted likelihood
    two = [dict(r, trial="a" if k < 5 else "b") for k, r in enumerate(recs)]
    assert estimate(two, J)["overshoot"]["method"] == "reml"
    assert estimate(two, J)["overshoot"]["std"] == pytest.approx(want, rel=1e-4)


def test_the_criterion_is_the_restricted_and_the_marginal_likelihood():
    """-2 log L_R of the module equals, up to a constant in the model error, Harville's REML
    form log|V| + log|X^T V^-1 X| + e^T P e (prior off) and, with a prior of weight w, minus
    twice the log density of the data integrated over the prior, N(u; 0, V + X X^T / w).
    Compared as differences between two model errors (the constants cancel), to 1e-9."""
    rng = np.random.default_rng(0)
    n, p = 7, 2
    X = rng.normal(size=(n, p))
    sigma2 = rng.uniform(0.5, 2.0, n)
    e = rng.normal(size=n)
    base = rng.uniform(0.5, 1.5, n)

    def ours(s, w, z_hat):
        Jp = math.sqrt(w) * np.eye(p)
        return modelerror._neg2_loglik(s ** 2 * base ** 2, sigma2, e, X, Jp,
                                       math.sqrt(w) * z_hat)

    def harville(s):
        V = np.diag(sigma2 + s ** 2 * base ** 2)
        Vi = np.linalg.inv(V)
        A = X.T @ Vi @ X
        P = Vi - Vi @ X @ np.linalg.solve(A, X.T @ Vi)
        return np.linalg.slogdet(V)[1] + np.linalg.slogdet(A)[1] + e @ P @ e

    zero = np.zeros(p)
    assert ours(0.7, 0.0, zero) - ours(0.2, 0.0, zero) == pytest.approx(
        harville(0.7) - harville(0.2), rel=1e-9)
    w, z_hat = 2.5, rng.normal(size=p)
    u = e + X @ z_hat  # the data minus the model at the prior mean, linearised

    def marginal(s):
        cov = np.diag(sigma2 + s ** 2 * base ** 2) + X @ X.T / w
        return -2 * multivariate_normal(np.zeros(n), cov).logpdf(u)

    assert ours(0.7, w, z_hat) - ours(0.2, w, z_hat) == pytest.approx(
        marginal(0.7) - marginal(0.2), rel=1e-9)


def test_zero_when_the_data_are_consistent():
    """Residuals within their sigmas give no model error: exactly zero residuals, and
    residuals of half a sigma, both give std 0 in every family that has values. Over 200
    tables with no model error (10 values, 2 parameters) the estimate is positive only where
    the restricted likelihood ratio exceeds LR_KEEP = 2.71, the asymptotic 5 % level of the
    boundary test (fewer in so small a table: 6 of these 200). Binomial(200, 0.05)
    lies in 2-21 with probability 0.999; a gate at 1.0 (16 %) or none (over 40 %) falls in
    with probability below 0.02."""
    flat = records("advance_m", [100.0, 200.0, 300.0], [100.0, 200.0, 300.0], 5.0)
    assert estimate(flat)["turning"]["std"] == 0.0
    recs, J, _ = regression(10, 2, tau=0.0, seed=1)
    half = [dict(r, measured=r["fitted"] + 0.5 * (-1) ** k) for k, r in enumerate(recs)]
    assert estimate(half, J)["overshoot"]["std"] == 0.0
    n, lo, hi = 200, 2, 21
    assert binom.cdf(hi, n, 0.05) - binom.cdf(lo - 1, n, 0.05) > 0.999
    for q in (0.16, 0.40):
        assert binom.cdf(hi, n, q) - binom.cdf(lo - 1, n, q) < 0.02
    positive = 0
    for seed in range(n):
        recs, J, _ = regression(10, 2, tau=0.0, seed=100 + seed)
        positive += estimate(recs, J, predictive=False)["overshoot"]["std"] > 0
    assert lo <= positive <= hi, positive
    assert LR_KEEP == 2.71


def test_a_small_family_gets_the_shared_birge_ratio():
    """Two stopping values, nothing fitted: their total sigma is b sigma_i with the maximum-
    likelihood b^2 = mean(z^2) - 1 (z = residual / sigma); the family's std is b times the
    RMS of sigma_i / |fitted_i| (unit rel). A family with no value has std null."""
    recs = records("track_reach_m", [1040.0, 1250.0], [1000.0, 1200.0], [10.0, 10.0])
    got = estimate(recs)
    z2 = np.mean([4.0 ** 2, 5.0 ** 2])
    b = math.sqrt(z2 - 1)
    rms_rel = math.sqrt(np.mean([(10 / 1000) ** 2, (10 / 1200) ** 2]))
    assert got["stopping"]["method"] == "birge"
    assert got["stopping"]["birge_ratio"] == pytest.approx(b, rel=1e-4)
    assert got["stopping"]["std"] == pytest.approx(b * rms_rel, rel=1e-4)
    assert got["turning"] == {"std": None, "std_predictive": None, "unit": "rel", "n_values": 0,
                              "method": "none"}


def test_families_cover_the_registry_with_the_contract_names():
    """The contract's five families; every registry quantity has one; angles of overshoot in
    degrees, the rest relative."""
    assert list(FAMILIES) == ["turning", "overshoot", "stopping", "straight_run", "other"]
    assert {family_of(q) for q in METRICS} <= set(FAMILIES)
    assert family_of("tactical_diameter_m") == "turning"
    assert family_of("overshoot_deg") == "overshoot"
    assert family_of("stop_time_s") == "stopping"
    assert family_of("run_time_s") == "straight_run"
    assert family_of("drift_angle_deg") == "other"
    assert [modelerror.unit_of(f) for f in FAMILIES] == ["rel", "deg", "rel", "rel", "rel"]


def test_sandwich_covariance():
    """With no model error the sandwich is the measurement covariance (J^T J + J_p^T J_p)^-1;
    with every variance scaled by c and the prior off it is c (J^T J)^-1."""
    rng = np.random.default_rng(2)
    J, Jp = rng.normal(size=(8, 3)), 0.7 * np.eye(3)
    np.testing.assert_allclose(modelerror.sandwich(J, Jp, np.ones(8)),
                               np.linalg.inv(J.T @ J + Jp.T @ Jp), rtol=1e-10)
    np.testing.assert_allclose(modelerror.sandwich(J, None, np.full(8, 3.0)),
                               3.0 * np.linalg.inv(J.T @ J), rtol=1e-10)


# -- the predictive model error (std_predictive) -----------------------------------------------
@pytest.mark.parametrize("nu", [3, 5])
def test_predictive_flat_likelihood_gives_the_prior_moment(nu):
    """A likelihood that does not depend on s leaves the half-t prior: E[s^2] = A^2 nu /
    (nu - 2), 3 A^2 at the default nu = 3 (the quadrature reaches the whole half line)."""
    A = 0.7
    got = modelerror.posterior_mean_square(lambda s: 0.0, A, nu=nu)
    assert got == pytest.approx(A ** 2 * nu / (nu - 2), rel=1e-3)
    assert modelerror.PRIOR_NU == 3


def test_predictive_sharply_peaked_likelihood_gives_its_peak():
    """A Gaussian likelihood of s with mean 2 and width 0.02 (1 %) outweighs the prior
    (A = 0.7): E[s^2] = 4 + 0.02^2 to the prior's pull over the peak (below 1e-3); a peak
    the quadrature missed would give the prior's 3 A^2 = 1.47 instead."""
    peak, width = 2.0, 0.02
    got = modelerror.posterior_mean_square(lambda s: ((s - peak) / width) ** 2, 0.7, peak)
    assert got == pytest.approx(peak ** 2 + width ** 2, rel=1e-3)


def test_predictive_of_consistent_data_is_positive_and_below_the_noise():
    """Three turning values with zero residuals, nothing fitted: the estimate stays 0, while
    the predictive std is sqrt(E[s^2]) with the likelihood prod (sigma_i^2 + s^2 f_i^2)^(-1/2)
    and the half-t(3) prior of scale A = RMS(sigma_i / f_i), here by scipy's quad: positive
    and below A, the noise a table of 3 values cannot rule out."""
    from scipy.integrate import quad

    fitted = np.array([100.0, 200.0, 300.0])
    sigma = np.array([5.0, 5.0, 5.0])
    got = estimate(records("advance_m", fitted, fitted, sigma))["turning"]
    A = math.sqrt(np.mean((sigma / fitted) ** 2))

    def post(s, k):
        like = np.prod((sigma ** 2 + (s * fitted) ** 2) ** -0.5)
        return s ** k * like * (1 + (s / A) ** 2 / 3) ** -2

    want = quad(post, 0, np.inf, args=(2,))[0] / quad(post, 0, np.inf, args=(0,))[0]
    assert got["std"] == 0.0
    assert got["std_predictive"] == pytest.approx(math.sqrt(want), rel=1e-3)
    assert 0 < got["std_predictive"] < A
    # half-sigma residuals of a fitted line (leave-one-out): 0 and in (0, sigma)
    recs, J, _ = regression(10, 2, tau=0.0, seed=1)
    half = [dict(r, measured=r["fitted"] + 0.5 * (-1) ** k) for k, r in enumerate(recs)]
    os_ = estimate(half, J)["overshoot"]
    assert os_["std"] == 0.0 and 0 < os_["std_predictive"] < 1.0


def test_predictive_follows_a_model_error_the_data_determine():
    """40 values with a model error 3 times the noise: the likelihood is narrow (relative
    width about 1 / sqrt(2 n) = 11 %) and the prior (A = 1) flat over it, so the predictive std
    is the estimate to 5 %. Two stopping values on their fitted values (a Birge family):
    the ratio b is 0, its predictive value in (0, 1) (a table of two cannot rule out a
    model error of the noise's size), and the family's std_predictive is it times the RMS
    of sigma_i / |fitted_i|, as std is b's."""
    recs, J, _ = regression(40, 2, tau=3.0, seed=7)
    got = estimate(recs, J, method="reml")["overshoot"]
    assert got["std"] > 2
    assert got["std_predictive"] == pytest.approx(got["std"], rel=0.05)
    two = records("track_reach_m", [1000.0, 1200.0], [1000.0, 1200.0], [10.0, 10.0])
    st = estimate(two)["stopping"]
    rms_rel = math.sqrt(np.mean([(10 / 1000) ** 2, (10 / 1200) ** 2]))
    assert st["std"] == 0.0 and st["birge_ratio"] == 0.0
    assert st["std_predictive"] == pytest.approx(st["birge_ratio_predictive"] * rms_rel,
                                                 rel=1e-12)
    assert 0 < st["birge_ratio_predictive"] < 1


def test_covariance_total_uses_the_predictive_model_error():
    """of_fit's covariance_total is the sandwich at the predictive tau (its expectation over
    s, the sandwich being linear in tau^2), while chi2_total is the point estimate's: with
    consistent data chi2_total = chi2 and covariance_total above the measurement one."""
    recs, J, _ = regression(10, 2, tau=0.0, seed=1)
    half = [dict(r, measured=r["fitted"] + 0.5 * (-1) ** k) for k, r in enumerate(recs)]
    me, C, chi2_total = modelerror.of_fit(half, J, None, None, [0, 1], np.ones(2))
    assert me["overshoot"]["std"] == 0.0
    assert chi2_total == pytest.approx(10 * 0.25)
    ratio2 = np.full(10, 1.0 + me["overshoot"]["std_predictive"] ** 2)
    np.testing.assert_allclose(C, modelerror.sandwich(J, None, ratio2), rtol=1e-10)
    assert np.all(np.diag(C) > np.diag(np.linalg.inv(J.T @ J)))


def test_acceptance_ignores_the_predictive_model_error():
    """The acceptance is the measurement sigma's: the same record judged with and without
    its model error (std 0, std_predictive 1.3 sigma, or a large one of each) gets the same
    verdict, a pass for residuals of half a sigma and a miss for 4 sigma."""
    for z, met in ((0.5, True), (4.0, False)):
        res = [{"trial": f"t{k}", "quantity": "overshoot_deg", "index": 1, "measured": z,
                "fitted": 0.0, "sigma": 1.0, "z": z * (-1) ** k} for k in range(10)]
        base = {"chi2": 10 * z * z, "dof_effective": 8.0, "residuals": res}
        for std, pred in ((0.0, 1.3), (5.0, 5.0)):
            me = {"overshoot": {"std": std, "std_predictive": pred, "unit": "deg",
                                "n_values": 10, "method": "loo"}}
            assert acceptance.judge({**base, "model_error": me}) == acceptance.judge(base)
        assert acceptance.judge(base)["met"] is met


# -- the acceptance: measurement sigma alone ----------------------------------------------------
def test_a_model_error_never_turns_a_miss_into_a_pass():
    """A record whose residuals miss the acceptance (chi2/dof 16, |z| 4) misses it whatever its
    model error: the estimate is large (the residuals ask for it), chi2_total per dof is then
    below 2, the z with the total sigma below 3, and still `judge` says missed, naming each
    target with its value and limit."""
    fitted = np.array([100.0, 150.0, 200.0, 250.0, 300.0, 350.0])
    measured = fitted * (1 + 0.2 * np.array([1, -1, 1, -1, 1, -1]))
    recs = records("advance_m", measured, fitted, 0.05 * fitted)
    me, _, chi2_total = modelerror.of_fit(recs, None, None, None, [], np.zeros(0))
    assert me["turning"]["std"] > 0.1
    chi2 = sum(((r["measured"] - r["fitted"]) / r["sigma"]) ** 2 for r in recs)
    assert chi2 / 6 == pytest.approx(16.0)
    assert chi2_total / 6 < 2
    total = modelerror.total_sigmas(recs, me)
    for r, s in zip(recs, total):
        r["z"] = (r["measured"] - r["fitted"]) / r["sigma"]
        r["z_total"] = (r["measured"] - r["fitted"]) / s
        assert abs(r["z_total"]) < 3 < abs(r["z"])
    rec = {"chi2": chi2, "dof_effective": 6.0, "residuals": recs, "model_error": me,
           "chi2_total": chi2_total}
    verdict = acceptance.judge(rec)
    assert verdict["met"] is False
    got = {m["what"]: m for m in verdict["missed"]}
    assert set(got) == {"chi2_per_dof", "max_abs_z"}
    assert got["chi2_per_dof"]["value"] == pytest.approx(16.0)
    assert got["chi2_per_dof"]["limit"] == 2.0
    assert got["max_abs_z"]["value"] == pytest.approx(4.0)
    assert got["max_abs_z"]["limit"] == 3.0 and "MISSED" in got["max_abs_z"]["text"]
    assert acceptance.judge({**rec, "chi2": 1.9 * 6,
                             "residuals": [dict(r, z=0.5) for r in recs]})["met"] is True
    line = acceptance.verdict_line(verdict)
    assert line.startswith("WARNING") and "Chi-square per effective dof 16" in line


# -- the two bands of a prediction --------------------------------------------------------------
FREE = ["N_r", "Y_v"]
VALS = np.array([-0.05, -0.3])
G_ADV = np.array([1000.0, 200.0])  # metre per unit of N_r, Y_v
G_OS = np.array([[50.0, -10.0], [30.0, 5.0]])  # degree per unit: a list metric
G_DRIFT = np.array([20.0, 40.0])  # degree per unit: a family the fit had no value of


def band_record(cov, cov_total, model_error, **extra):
    return {"ship": "kvlcc2_l7", "case": None, "free": FREE, "verification": {},
            "parameters": {n: {"value": float(v), "prior": {"mean": float(v)}}
                           for n, v in zip(FREE, VALS)},
            "covariance": {"matrix": cov.tolist()},
            "covariance_total": {"matrix": cov_total.tolist()},
            "model_error": model_error, **extra}


@pytest.fixture
def linear_ship(monkeypatch):
    """simulate() replaced by metrics linear in N_r, Y_v (turn:DELTA gives delta_deg)."""
    def fake_simulate(ship, manoeuvre, conditions=None):
        th = np.array([ship.params[n].value for n in FREE])
        delta = float(manoeuvre.split(":")[1])
        return SimpleNamespace(metrics={"advance_m": float(G_ADV @ th) + 200.0,
                                        "overshoot_deg": [float(x) for x in G_OS @ th + 10],
                                        "drift_angle_deg": float(G_DRIFT @ th) + 20},
                               notes=[], u0=1.2, spec=SimpleNamespace(delta_deg=delta))

    monkeypatch.setattr(predict_module, "simulate", fake_simulate)


ME = {"turning": {"std": 0.05, "unit": "rel", "n_values": 4, "method": "reml"},
      "overshoot": {"std": 1.5, "unit": "deg", "n_values": 4, "method": "reml"},
      "stopping": {"std": None, "unit": "rel", "n_values": 0, "method": "none"},
      "straight_run": {"std": None, "unit": "rel", "n_values": 0, "method": "none"},
      "other": {"std": None, "unit": "rel", "n_values": 0, "method": "none"}}


def test_prediction_has_both_bands(linear_ship):
    """std_parameters is sqrt(g^T C g) with the fit's covariance under the model error
    (covariance_total, here 4 times the measurement one: twice the std); std_model the
    family's model error at the predicted value (5 % of the advance, 1.5 deg per overshoot);
    std their root sum of squares. The drift angle's family had no fitted value: std_model
    null, std = std_parameters, and a note says so. 1e-6: central differences of a linear
    function."""
    C = np.diag([0.002 ** 2, 0.01 ** 2])
    model = FittedModel(band_record(C, 4 * C, ME))
    out, nominal = model.bands("turn:35")
    adv = out["advance_m"]
    sp = 2 * math.sqrt(G_ADV @ C @ G_ADV)
    assert adv["std_parameters"] == pytest.approx(sp, rel=1e-6)
    assert adv["std_model"] == pytest.approx(0.05 * adv["value"], rel=1e-12)
    assert adv["std"] == pytest.approx(math.hypot(sp, 0.05 * adv["value"]), rel=1e-6)
    os_ = out["overshoot_deg"]
    assert os_["std_model"] == [1.5, 1.5]
    for k in range(2):
        sp_k = 2 * math.sqrt(G_OS[k] @ C @ G_OS[k])
        assert os_["std_parameters"][k] == pytest.approx(sp_k, rel=1e-6)
        assert os_["std"][k] == pytest.approx(math.hypot(sp_k, 1.5), rel=1e-6)
    drift = out["drift_angle_deg"]
    assert drift["std_model"] is None and drift["std"] == drift["std_parameters"]
    assert any("family 'other'" in n and "drift_angle_deg" in n for n in nominal.notes)
    # without a model error in the record (a fit made before it): the parameters' band only
    old = band_record(C, C, None)
    del old["covariance_total"], old["model_error"]
    out, nominal = FittedModel(old).bands("turn:35")
    assert out["advance_m"]["std_model"] is None
    assert out["advance_m"]["std"] == pytest.approx(math.sqrt(G_ADV @ C @ G_ADV), rel=1e-6)
    assert any("no model error" in n for n in nominal.notes)


def test_bands_use_the_predictive_model_error(linear_ship):
    """std_model is the family's std_predictive (0.02 of the advance where the point estimate
    is 0); a record made before it (std alone) gives std."""
    C = np.diag([0.002 ** 2, 0.01 ** 2])
    me = {**ME, "turning": {**ME["turning"], "std": 0.0, "std_predictive": 0.02}}
    adv = FittedModel(band_record(C, C, me)).bands("turn:35")[0]["advance_m"]
    sp = math.sqrt(G_ADV @ C @ G_ADV)
    assert adv["std_model"] == pytest.approx(0.02 * adv["value"], rel=1e-12)
    assert adv["std"] == pytest.approx(math.hypot(sp, 0.02 * adv["value"]), rel=1e-6)
    old = FittedModel(band_record(C, C, ME)).bands("turn:35")[0]["advance_m"]
    assert old["std_model"] == pytest.approx(0.05 * old["value"], rel=1e-12)


def test_sampled_percentiles_are_of_the_total_distribution(linear_ship):
    """With --samples the parameter draws plus the model-error draws: for a linear metric the
    total is Gaussian with std sqrt(g^T C g + tau^2), so p05 and p95 are value -/+ 1.645 std
    and the mean and median the value. 4000 draws: the 5 % points to 5 % of the std (their
    sampling error is about 2 %), the std of the parameter draws to 5 %."""
    C = np.diag([0.002 ** 2, 0.01 ** 2])
    model = FittedModel(band_record(C, C, ME))
    out, _ = model.bands("turn:35", samples=4000, seed=3)
    adv = out["advance_m"]
    sp = math.sqrt(G_ADV @ C @ G_ADV)
    total = math.hypot(sp, 0.05 * adv["value"])
    assert adv["std_parameters"] == pytest.approx(sp, rel=0.05)
    for key, k in (("p05", -1.645), ("p50", 0.0), ("p95", 1.645), ("mean", 0.0)):
        assert adv[key] == pytest.approx(adv["value"] + k * total, abs=0.05 * total), key
    assert len(out["overshoot_deg"]["p95"]) == 2


def test_the_verdict_and_the_fit_notes_travel_with_a_prediction(linear_ship):
    """Prediction.acceptance is the fit's {met, missed}; its notes hold the parameters on a
    bound, those the data do not determine, and a steering angle or speed outside the fitted
    trials' range (a turn at 35 deg when 10-20 deg were fitted; 1.2 m/s against 1.0-1.1)."""
    C = np.diag([0.002 ** 2, 0.01 ** 2])
    verdict = {"met": False, "missed": [{"what": "chi2_per_dof", "value": 3.7, "limit": 2.0,
                                         "text": "Chi-square per effective dof 3.7"}]}
    rec = band_record(C, C, ME, acceptance=verdict,
                      identifiability={"unidentifiable": ["Y_v"]},
                      trial_range={"u0_m_s": [1.0, 1.1], "rudder_deg": [10.0, 20.0]})
    rec["parameters"]["N_r"]["at_bound"] = True
    pred = Prediction.of(FittedModel(rec), "turn:35")
    assert pred.acceptance == verdict
    text = " | ".join(pred.notes)
    assert "N_r on a bound" in text and "do not determine Y_v" in text
    assert "steering angle 35 deg outside the fitted trials' 10-20 deg" in text
    assert "approach speed 1.2 m/s outside" in text
    inside = dict(rec, trial_range={"u0_m_s": [1.2, 1.2], "rudder_deg": [10.0, 35.0]})
    assert not any("extrapolation" in n for n in Prediction.of(FittedModel(inside),
                                                                "turn:35").notes)
    assert pred.metrics["advance_m"].std_model == pytest.approx(
        0.05 * pred.metrics["advance_m"].value)


# -- compare and leave-one-out ------------------------------------------------------------------
def test_compare_z_uses_the_combined_sigma():
    """compare's z = (model - target) / sqrt(sigma_meas^2 + model_std^2), model_std the total,
    its two parts beside it; without a sigma on either side z is null."""
    recs = [{"trial": "a", "quantity": "advance_m", "index": None, "target": 100.0,
             "sigma": 3.0}, {"trial": "a", "quantity": "overshoot_deg", "index": 2,
                             "target": 9.0, "sigma": None}]
    ts = SimpleNamespace(trials=[SimpleNamespace(id="a")], records=lambda: recs)
    band = {"advance_m": {"value": 108.0, "std": 4.0, "std_parameters": 1.0,
                          "std_model": math.sqrt(15.0)},
            "overshoot_deg": {"value": [5.0, 8.0], "std": [None, None],
                              "std_parameters": [None, None], "std_model": [None, None]}}
    out, failed = compare_trialset(ts, None, lambda t: (band, ["a note"]))
    assert failed == 0
    a, o = out
    assert a["difference"] == 8.0 and a["z"] == pytest.approx(8.0 / 5.0)
    assert a["model_std"] == 4.0 and a["model_std_parameters"] == 1.0
    assert a["model_std_model"] == pytest.approx(math.sqrt(15.0))
    assert a["notes"] == ["a note"]
    assert o["model"] == 8.0 and o["difference"] == -1.0 and o["z"] is None


def test_loo_coverage_counts_within_one_and_two_sigma():
    rows = [{"z": z} for z in (0.2, -0.9, 1.5, -1.99, 2.5, None)]
    assert coverage(rows) == {"n": 5, "within_1sigma": 0.4, "within_2sigma": 0.8}
    assert coverage([]) == {"n": 0, "within_1sigma": None, "within_2sigma": None}


# -- the verdict on the command line ------------------------------------------------------------
@pytest.fixture(scope="module")
def mismatched(kvlcc2_l7, tmp_path_factory):
    """A KVLCC2 L7 table whose truth differs in Y_v and N_rrr, fitted with N_r alone: the fit
    cannot reproduce it (a model mismatch) and misses its acceptance."""
    from shipident.synth import synth_trialset, write_synth

    truth = {"Y_v": kvlcc2_l7.params["Y_v"].value * 1.3,
             "N_rrr": kvlcc2_l7.params["N_rrr"].value * 2.0}
    noise = {"advance_m": 0.1, "tactical_diameter_m": 0.1, "overshoot_deg": 0.2}
    doc = synth_trialset("kvlcc2_l7", ["turn:35", "zigzag:10/10", "zigzag:20/20"],
                         overrides=truth, quantities=list(noise), noise=noise, seed=3)
    return write_synth(doc, str(tmp_path_factory.mktemp("mismatch") / "mm.yaml"))


@pytest.mark.integration
def test_fit_strict_exits_4_and_the_verdict_is_the_last_line(mismatched, tmp_path, capsys):
    """`fit --strict` of a fit that converges, verifies and misses its acceptance exits 4;
    without --strict it exits 0 with the WARNING verdict as the last line on stdout; fit.json
    records acceptance.met false, a model error and chi2_total below chi2. `predict --json`
    of that fit carries the acceptance, std = sqrt(std_parameters^2 + std_model^2), and its
    text output ends in the warning line."""
    from shipident.cli import main

    out = tmp_path / "fit"
    args = [mismatched, "--free", "N_r", "--kinds", "simulation", "--out", str(out)]
    assert main(["fit", *args]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert lines[-1].startswith("WARNING: the fit MISSED its acceptance")
    rec = json.loads((out / "fit.json").read_text())
    assert rec["acceptance"]["met"] is False and rec["acceptance"]["missed"]
    assert {"what", "value", "limit", "text"} <= set(rec["acceptance"]["missed"][0])
    assert rec["chi2_total"] < rec["chi2"]
    assert max(d["std"] or 0 for d in rec["model_error"].values()) > 0
    assert main(["fit", *args, "--strict"]) == 4
    capsys.readouterr()
    assert main(["predict", str(out), "turn:25", "--json"]) == 0
    pred = json.loads(capsys.readouterr().out)
    assert pred["acceptance"]["met"] is False
    m = pred["metrics"]["tactical_diameter_m"]
    assert m["std"] == pytest.approx(math.hypot(m["std_parameters"], m["std_model"]), rel=1e-9)
    assert main(["predict", str(out), "turn:25"]) == 0
    assert capsys.readouterr().out.strip().splitlines()[-1].startswith("WARNING")
