"""Tests that would catch a wrong statistic (issue 15): the analysis's covariance and
effective dof against their closed forms on a linear-Gaussian toy (prior on and off), the
parameter prior in the fitted objective, the predictive std sqrt(g^T C g) with a correlated
covariance, two-sided 1-sigma coverage over noisy seeds, the report's acceptance on both
sides of each threshold, and the verification's production tolerance.

Definitions checked (ident/identification/analysis.py, docs/method.md): the whitened
residuals are r = [(y - model) / sigma; sqrt(w) z] with theta = mean + std z and w the prior
weight; the covariance of theta is diag(std) (J^T J)^-1 diag(std) with the prior rows in J,
which for a model linear in theta is (A^T S^-1 A + w P^-1)^-1 (S the data's, P the prior's
variances); the effective dof is n - trace(J_d C_z J_d^T), the data count minus the data
block of the hat matrix, = n - sum_i s_i^2 / (s_i^2 + w) over the singular values s_i of the
data block J_d (n - p with the prior off).
"""

import math
import tempfile
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.stats import binom, norm

from shipident import predict as predict_module
from shipident.identification import analysis, starts, verification
from shipident.identification.data import DataPoint
from shipident.identification.fitting import fit
from shipident.identification.space import ParameterSpace
from shipident.predict import FittedModel
from shipident.report import ACCEPTANCE, target_checks
from shipident.simulation import simulate
from shipident.synth import synth_trialset, write_synth
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration

ROOT = Path(__file__).resolve().parents[1]


# -- a linear-Gaussian toy through analysis.analyse --------------------------------------------
class LinearNLP:
    """The part of a ShootingNLP that `analysis.analyse` reads, for the model
    y = A theta (+ noise) with data sigmas `sigma` and the prior (mean, std, weight w):
    r(z) = [(y - A (mean + std z)) / sigma; sqrt(w) z], exactly linear in z."""

    def __init__(self, A, y, sigma, mean, std, weight):
        self.A, self.y, self.sigma = np.asarray(A, float), np.asarray(y, float), sigma
        p = self.A.shape[1]
        self.free = [f"p{k}" for k in range(p)]
        self.kinds = np.array(["z"] * p)
        self.data = list(range(len(y)))
        self.prior_weight = weight
        inf = np.full(p, np.inf)
        self.space = ParameterSpace(tuple(self.free), np.asarray(mean, float),
                                    np.asarray(std, float), -inf, inf, -inf, inf)
        # the whitened data Jacobian dr_d/dz and its constant part
        self.B = self.A * self.space.std[None, :] / self.sigma[:, None]
        self.b = (self.y - self.A @ self.space.mean) / self.sigma

    def residuals(self, z):
        return np.concatenate([self.b - self.B @ z, math.sqrt(self.prior_weight) * z])

    def reduced_jacobian(self, w, fixed_z=(), cg=None):
        p = len(self.free)
        J = np.vstack([-self.B, math.sqrt(self.prior_weight) * np.eye(p)])
        keep = [k for k in range(p) if k not in set(fixed_z)]
        return self.residuals(w), J[:, keep], keep

    def map_z(self):
        """The closed-form MAP: argmin |b - B z|^2 + w |z|^2."""
        p = len(self.free)
        return np.linalg.solve(self.B.T @ self.B + self.prior_weight * np.eye(p),
                               self.B.T @ self.b)


TOY_TRUTH = np.array([1.5, -0.7, 2.0])


def toy(weight, seed=0):
    """Six data of three correlated parameters (the columns of A overlap), prior std of the
    order of the posterior's so that the prior's share matters."""
    rng = np.random.default_rng(seed)
    A = np.array([[1.0, 0.9, 0.0], [1.0, 1.1, 0.2], [0.5, 0.4, 1.0],
                  [0.0, 0.1, 1.0], [2.0, 1.9, 0.1], [1.0, 0.8, -0.5]])
    sigma = np.array([0.5, 0.4, 0.6, 0.5, 1.0, 0.3])
    y = A @ TOY_TRUTH + sigma * rng.standard_normal(6)
    nlp = LinearNLP(A, y, sigma, mean=[1.0, -1.0, 1.5], std=[0.4, 0.5, 0.3], weight=weight)
    return nlp, A, sigma


@pytest.mark.parametrize("weight", [0.0, 1.0, 4.0])
def test_analysis_matches_the_linear_gaussian_closed_forms(weight):
    """At the closed-form MAP of the toy: covariance (A^T S^-1 A + w P^-1)^-1, effective dof
    n - sum s_i^2 / (s_i^2 + w) (n - p with the prior off), chi-square the data part only.
    Everything is linear algebra of a 6 x 3 problem: 1e-10 relative is rounding."""
    nlp, A, sigma = toy(weight)
    z_hat = nlp.map_z()
    res = analysis.analyse(nlp, z_hat)
    theta_hat = nlp.space.theta(z_hat)
    np.testing.assert_allclose(res.theta, theta_hat, rtol=1e-12)
    P_inv = np.diag(1 / nlp.space.std ** 2)
    C_closed = np.linalg.inv(A.T @ np.diag(1 / sigma ** 2) @ A + weight * P_inv)
    np.testing.assert_allclose(res.covariance, C_closed, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(res.std, np.sqrt(np.diag(C_closed)), rtol=1e-10)
    s = np.linalg.svd(nlp.B, compute_uv=False)
    dof = len(nlp.data) - np.sum(s ** 2 / (s ** 2 + weight))
    assert res.dof_effective == pytest.approx(dof, rel=1e-10)
    if weight == 0:
        assert res.dof_effective == pytest.approx(6 - 3, rel=1e-10)
    else:  # the prior takes a share of the parameters: more dof than n - p
        assert res.dof_effective > 6 - 3 + 0.05
    chi2_data = float(np.sum((nlp.b - nlp.B @ z_hat) ** 2))
    assert res.chi2 == pytest.approx(chi2_data, rel=1e-12)
    # the MAP in theta units, written without the whitening: the prior pulls theta_hat
    # towards its mean by the precision-weighted average
    theta_closed = C_closed @ (A.T @ (nlp.y / sigma ** 2) + weight * P_inv @ nlp.space.mean)
    np.testing.assert_allclose(theta_hat, theta_closed, rtol=1e-10)


def test_toy_coverage_is_68_percent_on_both_sides():
    """Over 2000 noisy draws of the toy (prior off), each parameter's truth lies within 1
    sigma of its estimate in Binomial(2000, 0.683) draws if the std is right; the band
    1307-1423 (0.654-0.712) holds that with probability 0.995 per parameter, and a std
    sqrt(2) too large (coverage 0.843) or too small (0.520) falls in with probability below
    1e-40."""
    n, lo, hi = 2000, 1307, 1423
    p = 2 * norm.cdf(1) - 1
    assert binom.cdf(hi, n, p) - binom.cdf(lo - 1, n, p) > 0.99  # the docstring's numbers
    for q in (2 * norm.cdf(math.sqrt(2)) - 1, 2 * norm.cdf(1 / math.sqrt(2)) - 1):
        assert binom.cdf(hi, n, q) - binom.cdf(lo - 1, n, q) < 1e-40
    inside = np.zeros(3, dtype=int)
    for seed in range(n):
        nlp, _, _ = toy(0.0, seed=seed)
        res = analysis.analyse(nlp, nlp.map_z())
        inside += np.abs(res.theta - TOY_TRUTH) < res.std
    assert np.all((lo <= inside) & (inside <= hi)), inside


# -- the prior in the real objective ------------------------------------------------------------
@pytest.fixture(scope="module")
def pulled(kvlcc2_l7, tmp_path_factory):
    """Noise-free turning data of a truth N_r 20 % below its prior mean (2/3 prior std)."""
    truth = {"N_r": kvlcc2_l7.params["N_r"].value * 0.8}
    doc = synth_trialset("kvlcc2_l7", ["turn:35"], overrides=truth,
                         quantities=["tactical_diameter_m", "advance_m"])
    path = write_synth(doc, str(tmp_path_factory.mktemp("prior") / "prior.yaml"))
    return path, truth["N_r"], kvlcc2_l7.params["N_r"].value


def fit_and_capture(monkeypatch, path, weight):
    """fit() of N_r, and the (nlp, w) its analysis ran at."""
    seen = {}

    def capture(nlp, w):
        seen["nlp"], seen["w"] = nlp, w
        return analysis.analyse(nlp, w)

    monkeypatch.setattr(starts, "analyse", capture)  # where a start is analysed
    res = fit(path, free=["N_r"], prior_weight=weight, kinds=["simulation"])
    assert res.success
    return res, seen["nlp"], seen["w"]


def test_the_parameter_prior_is_in_the_objective(pulled, monkeypatch):
    """Prior off: N_r is the truth (0.1 %, the transcription's discretisation). Prior weight
    1e6: N_r is the prior mean to within 1e-3 prior std (linearised: z = z_t B^2/(B^2 + w),
    B^2 = J_d^T J_d about 11 here). Prior weight 10: the solution is stationary for data and
    prior, J_d^T r_d + w z = 0 (IPOPT gets it to 1e-12 of either term; 1e-6 is the margin),
    and the covariance and effective dof are the closed forms of the reduced Jacobian's data
    block with the prior's share w."""
    path, truth, mean = pulled
    free_fit, _, _ = fit_and_capture(monkeypatch, path, 0.0)
    assert free_fit.values()["N_r"] == pytest.approx(truth, rel=1e-3)
    strong, _, _ = fit_and_capture(monkeypatch, path, 1e6)
    std_prior = strong.parameters["N_r"].prior_std
    assert abs(strong.values()["N_r"] - mean) < 1e-3 * std_prior
    res, nlp, w = fit_and_capture(monkeypatch, path, 10.0)
    r, J, keep = nlp.reduced_jacobian(w)
    nd = len(nlp.data)
    z = w[np.flatnonzero(nlp.kinds == "z")]
    data_pull, prior_pull = J[:nd].T @ r[:nd], 10.0 * z
    assert abs(prior_pull[0]) > 0.1  # the prior matters at this weight
    assert abs(data_pull[0] + prior_pull[0]) < 1e-6 * abs(prior_pull[0])
    Jd = J[:nd]
    C_z = 1.0 / (Jd.T @ Jd + 10.0)[0, 0]
    assert res.covariance[0, 0] == pytest.approx(std_prior ** 2 * C_z, rel=1e-9)
    s2 = float((Jd.T @ Jd)[0, 0])
    assert res.dof_effective == pytest.approx(nd - s2 / (s2 + 10.0), rel=1e-9)
    assert 0.2 < s2 / (s2 + 10.0) < 0.9  # the prior's share is neither nothing nor all


# -- the predictive std -------------------------------------------------------------------------
def test_predictive_std_uses_the_correlations(monkeypatch):
    """FittedModel.predict's linearised std of a metric linear in the parameters is
    sqrt(g^T C g) with the fit's correlated C (correlation -0.9: the diagonal alone would
    give a std 3.2 times larger); the central differences of a linear function are exact up
    to rounding (1e-6 relative). Sampling 4000 draws gives the same std to 5 % (the sampling
    error of a std is 1/sqrt(2 N) = 1.1 %)."""
    free = ["N_r", "Y_v"]
    vals = np.array([-0.05, -0.3])
    sd = np.array([0.002, 0.01])
    rho = -0.9
    C = np.array([[sd[0] ** 2, rho * sd[0] * sd[1]], [rho * sd[0] * sd[1], sd[1] ** 2]])
    rec = {"ship": "kvlcc2_l7", "case": None, "free": free, "verification": {},
           "parameters": {n: {"value": float(v), "prior": {"mean": float(v)}}
                          for n, v in zip(free, vals)},
           "covariance": {"matrix": C.tolist()}}
    model = FittedModel(rec)
    g1 = np.array([1000.0, 200.0])  # metre per unit of N_r, Y_v
    g2 = np.array([[50.0, -10.0], [30.0, 5.0]])  # a list metric: two elements

    def fake_simulate(ship, manoeuvre, conditions=None):
        th = np.array([ship.params[n].value for n in free])
        return SimpleNamespace(metrics={"advance_m": float(g1 @ th),
                                        "overshoot_deg": [float(x) for x in g2 @ th]},
                               notes=[])

    monkeypatch.setattr(predict_module, "simulate", fake_simulate)
    out, _ = model.predict("turn:35")
    want = math.sqrt(g1 @ C @ g1)
    diag_only = math.sqrt(g1 ** 2 @ np.diag(C))
    assert diag_only > 3 * want  # the test tells the two apart
    assert out["advance_m"][1] == pytest.approx(want, rel=1e-6)
    for k in range(2):
        assert out["overshoot_deg"][1][k] == pytest.approx(math.sqrt(g2[k] @ C @ g2[k]),
                                                           rel=1e-6)
    sampled, _ = model.predict("turn:35", samples=4000, seed=1)
    assert sampled["advance_m"][1] == pytest.approx(want, rel=0.05)


# -- two-sided coverage of real fits ------------------------------------------------------------
def test_one_sigma_coverage_of_real_fits_is_68_percent_on_both_sides(kvlcc2_l7):
    """KVLCC2 L7 twin, N_r free (prior off), turn:35 tactical diameter and advance with
    Gaussian noise of 0.2 m, 200 seeds (20-30 s): the number of seeds whose truth lies
    within the fitted 1 sigma is Binomial(200, 0.683) if the std is right. The band 119-153
    holds it with probability 0.992; a std sqrt(2) too large (coverage 0.843) falls in with
    probability 0.003, one sqrt(2) too small (0.520) with 0.020. With these seeds: 138 inside
    (169 with sigma x sqrt(2), 102 with sigma / sqrt(2))."""
    n, lo, hi = 200, 119, 153
    p = 2 * norm.cdf(1) - 1
    assert binom.cdf(hi, n, p) - binom.cdf(lo - 1, n, p) > 0.99  # the docstring's numbers
    for q in (2 * norm.cdf(math.sqrt(2)) - 1, 2 * norm.cdf(1 / math.sqrt(2)) - 1):
        assert binom.cdf(hi, n, q) - binom.cdf(lo - 1, n, q) < 0.025
    truth = {"N_r": kvlcc2_l7.params["N_r"].value * 0.9}
    sig = {"tactical_diameter_m": 0.2, "advance_m": 0.2}
    inside = 0
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(n):
            doc = synth_trialset("kvlcc2_l7", ["turn:35"], overrides=truth,
                                 quantities=list(sig), noise=sig, seed=seed)
            path = write_synth(doc, f"{tmp}/noisy{seed}.yaml")
            res = fit(path, free=["N_r"], prior_weight=0.0, kinds=["simulation"],
                      convex_start=False)
            inside += abs(res.values()["N_r"] - truth["N_r"]) < res.parameters["N_r"].std
    assert lo <= inside <= hi, inside


# -- the report's acceptance --------------------------------------------------------------------
def record(chi2, dof, zs, targets=None, fitted_pct=()):
    res = [{"trial": f"t{k}", "quantity": "advance_m", "index": None, "z": z,
            "measured": 100.0, "fitted": 100.0} for k, z in enumerate(zs)]
    for k, pct in enumerate(fitted_pct):
        res[k]["fitted"] = 100.0 * (1 + pct / 100)
    return {"chi2": chi2, "dof_effective": dof, "residuals": res, "targets": targets or {}}


def checks(rec):
    return {k: met for k, _, met in target_checks(rec)}


def test_acceptance_defaults_on_both_sides_of_each_threshold():
    """The usual acceptance (docs/method.md): chi-square per effective dof at most 2, no
    residual beyond 3 sigma; met just inside (1 % below), MISSED just outside (1 % above)."""
    assert ACCEPTANCE == {"chi2_per_dof": 2.0, "max_abs_z": 3.0}
    assert checks(record(1.98 * 5, 5.0, [0.5]))["chi2_per_dof"] is True
    assert checks(record(2.02 * 5, 5.0, [0.5]))["chi2_per_dof"] is False
    assert checks(record(1.0, 5.0, [0.1, -2.97]))["max_abs_z"] is True
    assert checks(record(1.0, 5.0, [0.1, -3.03]))["max_abs_z"] is False
    assert checks(record(1.0, 5.0, [3.03]))["max_abs_z"] is False
    text = dict((k, t) for k, t, _ in target_checks(record(2.02 * 5, 5.0, [3.03])))
    assert "acceptance at most 2: MISSED" in text["chi2_per_dof"]
    assert "MISSED: t0:advance_m" in text["max_abs_z"]


def test_trial_file_targets_on_both_sides_of_each_threshold():
    """A trial file's fit.targets replace the defaults: chi2/dof 1.5, |z| 2.5 and within 5 %,
    each met just inside and MISSED just outside (1 % of the threshold either side)."""
    t = {"chi2_per_dof": 1.5, "max_abs_z": 2.5, "within_pct": 5.0}
    assert checks(record(1.485 * 4, 4.0, [2.475], t, [4.95])) == {
        "chi2_per_dof": True, "max_abs_z": True, "within_pct": True}
    assert checks(record(1.515 * 4, 4.0, [2.525], t, [5.05])) == {
        "chi2_per_dof": False, "max_abs_z": False, "within_pct": False}
    assert checks(record(1.0, 4.0, [0.0], t, [-5.05]))["within_pct"] is False
    # a stricter file target is met or missed on its own threshold, not the default's
    assert checks(record(1.6 * 4, 4.0, [2.6], t))["chi2_per_dof"] is False
    assert checks(record(1.6 * 4, 4.0, [2.6], t))["max_abs_z"] is False
    loose = {"chi2_per_dof": 4.0}
    assert checks(record(3.96 * 4, 4.0, [0.0], loose))["chi2_per_dof"] is True
    assert checks(record(4.04 * 4, 4.0, [0.0], loose))["chi2_per_dof"] is False


# -- the verification's tolerance ---------------------------------------------------------------
def test_verification_tolerance_is_the_documented_one():
    """docs/method.md: the re-simulation agrees with the NLP to max(0.2 %, 0.05 sigma)."""
    assert (verification.VERIFY_REL, verification.VERIFY_SIGMA) == (2e-3, 0.05)
    method = (ROOT / "docs" / "method.md").read_text()
    assert "NLP to max(0.2 %, 0.05 sigma)" in method


@pytest.fixture(scope="module")
def one_turn(kvlcc2_l7, tmp_path_factory):
    doc = synth_trialset("kvlcc2_l7", ["turn:35"], quantities=["tactical_diameter_m"])
    path = write_synth(doc, str(tmp_path_factory.mktemp("verify") / "turn.yaml"))
    trial = load_trialset(path).trials[0]
    sim = simulate(kvlcc2_l7, trial.spec, conditions=trial.conditions).metrics
    return trial, sim["tactical_diameter_m"]


@pytest.mark.parametrize("sigma_factor", [0.001, 1.0])
def test_verification_fails_just_beyond_its_tolerance(kvlcc2_l7, one_turn, sigma_factor):
    """An NLP value 1 % inside the tolerance max(VERIFY_REL |v|, VERIFY_SIGMA sigma) of the
    simulator's v verifies, 1 % beyond it does not; with a small sigma the relative part
    decides (0.2 % of v), with sigma = v the sigma part (5 % of v)."""
    trial, v = one_turn
    sigma = sigma_factor * v
    tol = max(2e-3 * abs(v), 0.05 * sigma)
    assert tol == pytest.approx(2e-3 * v if sigma_factor < 1 else 0.05 * v)
    point = [DataPoint(trial.id, "tactical_diameter_m", None, v, sigma, "simulation")]
    for sign in (1, -1):
        inside = verification.verify(kvlcc2_l7, [trial], {}, point, [v + sign * 0.99 * tol])
        beyond = verification.verify(kvlcc2_l7, [trial], {}, point, [v + sign * 1.01 * tol])
        assert inside["ok"] is True and beyond["ok"] is False
    assert inside["tolerance"] == {"rel": 2e-3, "sigma": 0.05}
