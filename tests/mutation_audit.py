"""The statistics' mutation audit (issue 15): apply each deliberate bug below to the source,
one at a time, run tests/test_statistics.py (ids 12 and up: tests/test_model_error.py), and
put the file back as it was.

    cd WORKTREE && PYTHONPATH=$PWD/.src python tests/mutation_audit.py [ID ...]

Prints CAUGHT or SURVIVED per mutation and the score. Each mutated file is restored from the
text read before the mutation (also on Ctrl-C), so uncommitted edits elsewhere are kept; run
it only in a worktree of your own. Not a test module (pytest does not collect it).
"""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ID = "ident/identification/"
#: (id, what, file, text, replacement): ids 1-6 are the six survivors of the suite's first
#: audit (issue 15); the rest are further bugs of the same statistics.
MUTATIONS = [
    ("1a", "parameter prior dropped (its residual rows)", ID + "multiple_shooting.py",
     "prior_rows = [z]", "prior_rows = [0 * z]"),
    ("1b", "parameter prior dropped from IPOPT's objective only", ID + "solvers/ipopt.py",
     "f = ca.sumsqr(nlp.r)", "f = ca.sumsqr(nlp.r_data)"),
    ("2a", "every std sqrt(2) too large", ID + "analysis.py",
     "C = np.outer(space.std, space.std) * C_z", "C = 2 * np.outer(space.std, space.std) * C_z"),
    ("2b", "every std sqrt(2) too small", ID + "analysis.py",
     "C = np.outer(space.std, space.std) * C_z", "C = 0.5 * np.outer(space.std, space.std) * C_z"),
    ("3a", "report met up to chi2/dof 4 (comparison)", "ident/acceptance.py",
     "met = val <= lim", "met = val <= 2 * lim"),
    ("3b", "report met up to chi2/dof 4 (ACCEPTANCE)", "ident/acceptance.py",
     'ACCEPTANCE = {"chi2_per_dof": 2.0,', 'ACCEPTANCE = {"chi2_per_dof": 4.0,'),
    ("4", "linearised prediction ignores the correlations", "ident/predict.py",
     "G, self.cov, G)", "G, np.diag(np.diag(self.cov)), G)"),
    ("5", "effective dof ignores the prior's share", ID + "analysis.py",
     "float(nd - hat_trace)", "float(nd - len(keep))"),
    ("6a", "verification tolerances 100x looser (constants)", ID + "verification.py",
     "VERIFY_REL, VERIFY_SIGMA = 2e-3, 0.05", "VERIFY_REL, VERIFY_SIGMA = 2e-1, 5.0"),
    ("6b", "verification tolerances 100x looser (comparison)", ID + "verification.py",
     "if diff > max(VERIFY_REL", "if diff > 100 * max(VERIFY_REL"),
    ("7", "covariance without the prior rows", ID + "analysis.py",
     "JtJ = J.T @ J", "JtJ = Jd.T @ Jd"),
    ("8", "sampled prediction ignores the correlations", "ident/predict.py",
     "multivariate_normal(self.values, self.cov,",
     "multivariate_normal(self.values, np.diag(np.diag(self.cov)),"),
    ("9", "within_pct target doubled", "ident/acceptance.py",
     "abs(d) > lim]", "abs(d) > 2 * lim]"),
    ("10", "max |z| threshold 1.5x", "ident/acceptance.py",
     'abs(r["z"]) > lim]', 'abs(r["z"]) > 1.5 * lim]'),
    ("11", "chi-square counts the prior rows", ID + "analysis.py",
     "float(np.sum(r[:nd] ** 2))", "float(np.sum(r ** 2))"),
    # issue 15, the model error, the two bands and the verdict travelling: these run
    # tests/test_model_error.py (NEW_TESTS)
    ("12", "restricted likelihood without the parameters' dof (plain ML)", ID + "modelerror.py",
     "logdet_a = np.linalg.slogdet(A)[1] if len(A) else 0.0", "logdet_a = 0.0"),
    ("13", "leave-one-out without the parameters' predictive variance", ID + "modelerror.py",
     "S = np.diag(vt) + (Xt @ np.linalg.solve(At, Xt.T) if len(At) else 0.0)",
     "S = np.diag(vt)"),
    ("14", "no gate: any positive model error kept", ID + "modelerror.py",
     "\nLR_KEEP = 2.71", "\nLR_KEEP = 0.0"),
    ("15", "relative model error not scaled by the value", ID + "modelerror.py",
     'return max(abs(value), _TINY) if unit_of(family) == "rel" else 1.0', "return 1.0"),
    ("16", "Birge ratio applied to the relative scale, not sigma", ID + "modelerror.py",
     "base = np.where([f in shared for f in fams], sigma, scale)", "base = scale"),
    ("17", "sandwich without the model error (measurement covariance)", ID + "modelerror.py",
     "M = J.T @ (np.asarray(ratio2)[:, None] * J) + P", "M = J.T @ J + P"),
    ("18", "total std without the model error", "ident/predict.py",
     "_total(a, b) for a, b in zip(sps, taus)", "_total(a, None) for a, b in zip(sps, taus)"),
    ("19", "parameters' band from the measurement covariance", "ident/predict.py",
     'C_par = matrix("covariance_total") if "covariance_total" in rec else C', "C_par = C"),
    ("20", "sampled percentiles without the model-error draws", "ident/predict.py",
     "total = draws + (rng.normal(0.0, tau, draws.size) if tau else 0.0)", "total = draws"),
    ("21", "acceptance judged with the total sigma", "ident/acceptance.py",
     'beyond = [_label(r) for r in res if abs(r["z"]) > lim]',
     'beyond = [_label(r) for r in res if abs(r.get("z_total", r["z"])) > lim]'),
    ("22", "the fit's acceptance not carried by a prediction", "ident/predict.py",
     'self.acceptance = rec.get("acceptance") or judge(rec)', "self.acceptance = judge({})"),
    ("23", "compare's z over the measurement sigma alone", "ident/compare.py",
     'combined = math.hypot(rec.get("sigma") or 0.0, band["std"] or 0.0)',
     'combined = rec.get("sigma") or 0.0'),
    ("24", "loo coverage at 2 counts 3 sigma", "ident/studies.py",
     '"within_2sigma": float(np.mean(zs <= 2.0))', '"within_2sigma": float(np.mean(zs <= 3.0))'),
    ("25", "bound-limited parameters not noted", "ident/predict.py",
     'if n in rec.get("free", []) and p.get("at_bound")]',
     'if n in rec.get("free", []) and p.get("at_bound") and False]'),
    ("26", "no extrapolation note for the steering angle", "ident/predict.py",
     "not (span[0] - 1e-6 <= abs(delta) <= span[1] + 1e-6)",
     "not (span[0] - 1e-6 <= abs(delta) <= 10 * span[1] + 1e-6)"),
    # the predictive model error (std_predictive)
    ("27", "predictive model error = the point estimate (no integral)", ID + "modelerror.py",
     "pred[k] = math.sqrt(posterior_mean_square(along, prior_scale, float(s[k])))",
     "pred[k] = float(s[k])"),
    ("28", "half-normal prior instead of the half-t", ID + "modelerror.py",
     "log_post += -0.5 * (nu + 1) * np.log1p((x / A) ** 2 / nu)",
     "log_post += -0.5 * (x / A) ** 2"),
    ("29", "prior scale 1, not the family's measurement sigma", ID + "modelerror.py",
     "prior_scale = float(np.sqrt(np.mean((sigma[m] / base[m]) ** 2)))", "prior_scale = 1.0"),
    ("30", "square of the posterior mean of s, not the mean of s^2", ID + "modelerror.py",
     "return float(np.sum(w * x ** 2) / np.sum(w))",
     "return float((np.sum(w * x) / np.sum(w)) ** 2)"),
    ("31", "quadrature without the nodes at the likelihood's peak", ID + "modelerror.py",
     "    if not estimate > 0:\n        return tail(", "    if True:\n        return tail("),
    ("32", "likelihood left out of the predictive integral", ID + "modelerror.py",
     "log_post = np.array([-0.5 * neg2_loglik(v) for v in x])", "log_post = 0.0 * x"),
    ("33", "bands with the point estimate, not the predictive one", "ident/predict.py",
     "model_std(self.model_error, k, x, predictive=True)", "model_std(self.model_error, k, x)"),
    ("34", "covariance_total at the point estimate", ID + "modelerror.py",
     "(total_sigmas(residuals, rec, predictive=True) / sigma) ** 2", "(total / sigma) ** 2"),
    ("35", "model_std ignores std_predictive", ID + "modelerror.py",
     'fam.get("std_predictive", fam.get("std")) if predictive else', "fam.get(\"std\") if 1 else"),
    ("36", "Birge predictive std not scaled to the family's unit", ID + "modelerror.py",
     "std_predictive=_number(pred[k] * rms)", "std_predictive=_number(pred[k])"),
]
#: the mutations of issue 15's new code run this test file instead of test_statistics.py
NEW_TESTS = {str(k) for k in range(12, 37)}


def main(ids):
    env = dict(os.environ, PYTHONPATH=str(ROOT / ".src"))
    caught = tried = 0
    for mid, what, rel, old, new in MUTATIONS:
        if ids and mid not in ids:
            continue
        path = ROOT / rel
        original = path.read_text()
        if original.count(old) != 1:
            print(f"{mid} {what}: NOT APPLIED ({rel} has the text {original.count(old)} times)")
            continue
        try:
            path.write_text(original.replace(old, new))
            tests = ("tests/test_model_error.py" if mid in NEW_TESTS
                     else "tests/test_statistics.py")
            run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                                  tests], cwd=ROOT, env=env,
                                 capture_output=True, text=True)
        finally:
            path.write_text(original)
        failed = [ln.split()[1] for ln in run.stdout.splitlines() if ln.startswith("FAILED")]
        tried += 1
        caught += run.returncode != 0
        print(f"{mid} {what}: {'CAUGHT' if run.returncode else 'SURVIVED'}", flush=True)
        for name in failed:
            print(f"    {name}")
    print(f"score: {caught}/{tried} caught")
    return 0 if caught == tried else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
