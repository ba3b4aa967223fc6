"""The statistics' mutation audit (issue 15): apply each deliberate bug below to the source,
one at a time, run tests/test_statistics.py, and put the file back as it was.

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
    ("3a", "report met up to chi2/dof 4 (comparison)", "ident/report.py",
     'met = val <= targets["chi2_per_dof"]', 'met = val <= 2 * targets["chi2_per_dof"]'),
    ("3b", "report met up to chi2/dof 4 (ACCEPTANCE)", "ident/report.py",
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
    ("9", "within_pct target doubled", "ident/report.py",
     "abs(d) > lim]", "abs(d) > 2 * lim]"),
    ("10", "max |z| threshold 1.5x", "ident/report.py",
     'abs(r["z"]) > targets["max_abs_z"]]', 'abs(r["z"]) > 1.5 * targets["max_abs_z"]]'),
    ("11", "chi-square counts the prior rows", ID + "analysis.py",
     "float(np.sum(r[:nd] ** 2))", "float(np.sum(r ** 2))"),
]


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
            run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                                  "tests/test_statistics.py"], cwd=ROOT, env=env,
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
