"""The automated fit report: one self-contained HTML file whose every figure renders in a real
browser (headless Chromium), rebuilt from fit.json alone."""

import base64
import os
import re
import shutil
import subprocess

import pytest

from shipident.cli import main

pytestmark = pytest.mark.integration

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="module")
def fit_dir(tmp_path_factory, twin_fit):
    _, out = twin_fit(tmp_path_factory.mktemp("report"), "rep", ["turn:35", "zigzag:20/20,n=3"],
                      {"N_r": -0.042}, ["advance_m", "tactical_diameter_m", "overshoot_deg"])
    return out


@pytest.fixture(scope="module")
def prepared(fit_dir):
    """The fit record of fit_dir and its ReportData, computed once."""
    import json

    from shipident.report_data import prepare_report

    rec = json.loads((fit_dir / "fit.json").read_text())
    return rec, prepare_report(rec, studies=str(fit_dir))


def test_report_is_self_contained_with_figures(fit_dir):
    page = (fit_dir / "report.html").read_text()
    imgs = re.findall(r'src="data:image/png;base64,([^"]+)"', page)
    assert len(imgs) >= 4  # residuals, correlation, one per fitted trial
    for b64 in imgs:
        assert base64.b64decode(b64)[:8] == b"\x89PNG\r\n\x1a\n"
    assert "src=\"http" not in page and "<link" not in page  # nothing fetched from outside
    for section in ("Trials versus fit", "Parameters", "Correlation", "Identifiability",
                    "IMO MSC.137(76)", "Provenance", "Predictions"):
        assert section in page
    assert {p.name for p in (fit_dir / "figures").iterdir()} >= {"residuals.png", "correlation.png"}


def test_report_rebuilds_from_fit_json(fit_dir, capsys):
    os.remove(fit_dir / "report.html")
    shutil.rmtree(fit_dir / "figures")
    assert main(["report", str(fit_dir)]) == 0
    assert (fit_dir / "report.html").exists() and (fit_dir / "figures" / "residuals.png").exists()


def test_report_of_a_missing_fit_is_a_user_error(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 1
    assert "fit.json" in capsys.readouterr().err


@pytest.mark.skipif(CHROMIUM is None and os.environ.get("CI") != "true",
                    reason="headless Chromium not installed (CI installs it and runs this)")
def test_report_renders_in_headless_chromium(fit_dir, tmp_path):
    assert CHROMIUM, "CI=true but chromium is not installed (.ci/run installs it with apt-get)"
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
           "--no-first-run", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", f"--user-data-dir={tmp_path / 'profile'}",
           "--virtual-time-budget=10000", "--dump-dom", (fit_dir / "report.html").as_uri()]
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    loaded = re.search(r'data-images-loaded="(\d+)"', out.stdout)
    total = re.search(r'data-images-total="(\d+)"', out.stdout)
    assert loaded and total, out.stdout[:500]
    assert int(total.group(1)) >= 4 and loaded.group(1) == total.group(1)


def test_report_judges_the_goodness_of_fit(fit_dir, prepared, tmp_path):
    """The verdict states chi-square per dof against the acceptance of 2 and says MISSED
    when the data are not reproduced within their sigmas."""
    import json

    from shipident.report import write_report

    rec = json.loads((fit_dir / "fit.json").read_text())
    from pathlib import Path

    data = prepared[1]  # the runs do not depend on chi-square
    page = Path(write_report(rec, str(tmp_path / "good"), data)).read_text()
    assert "acceptance at most 2: met" in page
    rec["chi2"] = 5.0 * rec["dof_effective"]  # as if the residuals were larger
    page = Path(write_report(rec, str(tmp_path / "bad"), data)).read_text()
    assert "acceptance at most 2: MISSED" in page and "model error" in page


def test_report_says_when_a_speed_dependent_derivative_changes_sign(fit_dir, tmp_path):
    """The verdict names a derivative whose Froude polynomial changes sign within the fitted
    trials (fit.json verification.speed_dependence), and says nothing when none does."""
    import json
    from pathlib import Path

    from shipident.report import write_report

    rec = json.loads((fit_dir / "fit.json").read_text())
    page = Path(write_report(rec, str(tmp_path / "plain"))).read_text()
    assert "Physically implausible" not in page
    rec["verification"]["speed_dependence"] = {
        "N_r": {"froude_range": [0.1, 0.4], "fn_ref": 0.6, "factor_range": [-0.5, 0.8],
                "sign_change": True}}
    page = Path(write_report(rec, str(tmp_path / "flip"))).read_text()
    assert "Physically implausible: N_r change sign" in page


def test_report_checks_the_trial_files_targets(fit_dir, prepared, tmp_path):
    """fit.targets (in fit.json as "targets") replace the usual acceptance and may add
    within_pct; the verdict checks each once, met or MISSED, naming every value that misses."""
    import json
    from pathlib import Path

    from shipident.report import target_checks, write_report

    rec = json.loads((fit_dir / "fit.json").read_text())
    assert rec["targets"] == {}
    assert [(k, met) for k, _, met in target_checks(rec)] == [("chi2_per_dof", True),
                                                              ("max_abs_z", True)]
    worst = max(rec["residuals"], key=lambda r: abs(r["fitted"] - r["measured"]) / r["measured"])
    off = 100 * abs(worst["fitted"] - worst["measured"]) / worst["measured"]
    assert off > 0
    rec["targets"] = {"chi2_per_dof": 1e-9, "within_pct": 0.5 * off}
    checks = target_checks(rec)
    assert [met for _, _, met in checks] == [False, True, False]
    assert "target at most 1e-09: MISSED" in checks[0][1]
    assert "acceptance at most 3: met" in checks[1][1]  # not in the file: the default
    assert worst["trial"] in checks[2][1] and "MISSED" in checks[2][1]
    page = Path(write_report(rec, str(tmp_path / "t"), prepared[1])).read_text()
    assert page.count("Chi-square per effective dof") == 1 and "model error" in page
    assert "Every fitted value within" in page
    rec["targets"] = {"within_pct": 2 * off}
    assert target_checks(rec)[2][2] is True


def test_report_renders_a_record_and_its_data_without_simulating(prepared, tmp_path,
                                                                 monkeypatch):
    """write_report with a ReportData renders only: every way to a simulation raises."""
    from pathlib import Path

    import shipident.predict
    import shipident.report_data
    import shipident.simulation
    from shipident.report import write_report

    rec, data = prepared

    def forbidden(*args, **kwargs):
        raise AssertionError("the report simulated")

    for module in (shipident.simulation, shipident.predict, shipident.report_data):
        monkeypatch.setattr(module, "simulate", forbidden)
    monkeypatch.setattr(shipident.predict.FittedModel, "predict", forbidden)
    monkeypatch.setattr(shipident.report_data, "prepare_report", forbidden)
    page = Path(write_report(rec, str(tmp_path), data)).read_text(encoding="utf-8")
    for section in ("Summary", "Trials versus fit", "Parameters", "Correlation",
                    "Identifiability", "Fitted trials: trajectories and time histories",
                    "Predictions of the fitted trials", "IMO MSC.137(76) criteria",
                    "Leave-one-trial-out", "Sensitivity to assumed particulars", "Provenance"):
        assert f"<h2>{section}" in page
    assert len(re.findall(r'src="data:image/png;base64,', page)) == 2 + len(data.fitted)
    for t in data.fitted:
        assert f"<h3>{t.id}: {t.manoeuvre}</h3>" in page
    assert "Every trial of the set was fitted" in page and not data.offdesign
    assert "advance" in page.split("IMO MSC.137(76) criteria")[1]


def test_report_states_why_nothing_was_simulated(prepared, tmp_path):
    """A ReportData without runs (trial set unreadable, fit failed) puts its reason in each
    section the runs would fill; a study unreadable or not run says so."""
    from pathlib import Path

    from shipident.report import write_report
    from shipident.report_data import ReportData

    rec, _ = prepared
    why = "Cannot re-simulate: trial set <x> not found"
    data = ReportData(unavailable=why, loo={"error": "loo.json: unreadable (ValueError)"})
    page = Path(write_report(rec, str(tmp_path), data)).read_text()
    assert page.count("<p class='bad'>Cannot re-simulate: trial set &lt;x&gt; not found</p>") == 3
    assert "loo.json: unreadable (ValueError)" in page
    assert "Not run (<code>shipident study particulars</code>)" in page
    assert len(re.findall(r'src="data:image/png;base64,', page)) == 2  # residuals, correlation


def test_the_report_modules_import_no_simulation():
    """The rendering modules (report, report_sections, report_html, report_figures, plots)
    import nothing that simulates or loads; the compute step (report_data) is imported by
    write_report only when it is given no data."""
    import ast
    from pathlib import Path

    import shipident

    heavy = {"simulation", "predict", "ships", "trials", "fit", "identification", "compare",
             "studies", "imo", "api", "models"}
    root = Path(shipident.__file__).parent
    for name in ("report.py", "report_sections.py", "report_html.py", "report_figures.py",
                 "plots.py"):
        tree = ast.parse((root / name).read_text())
        modules = set()  # every import anywhere in the file, functions included
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                modules.add(("." * node.level) + (node.module or ""))
            elif isinstance(node, ast.Import):
                modules.update(a.name for a in node.names)
        imported = {m.lstrip(".").removeprefix("shipident.").split(".")[0] for m in modules
                    if m.startswith((".", "shipident"))}
        assert not imported & heavy, (name, imported & heavy)
        top = {n.module for n in tree.body if isinstance(n, ast.ImportFrom) and n.level}
        assert "report_data" not in top, name


def test_report_of_a_fit_that_did_not_succeed(prepared, tmp_path, capsys):
    """`shipident report` reads fit.json through shipident.predict.load_fit: a solve that did
    not succeed is reported (and says so), a record of a failed fit is a user error."""
    import json

    rec, _ = prepared
    failed = dict(rec, solver=dict(rec["solver"], success=False, status="Infeasible"))
    (tmp_path / "fit.json").write_text(json.dumps(failed))
    assert main(["report", str(tmp_path)]) == 0
    page = (tmp_path / "report.html").read_text()
    assert "This fit did NOT succeed" in page
    assert page.count("No simulations with the fitted model: the fit did not succeed.") == 3
    (tmp_path / "fit.json").write_text(json.dumps({"trialset": "rep", "error": "no solve",
                                                   "solver": {"success": False}}))
    capsys.readouterr()
    assert main(["report", str(tmp_path)]) == 1
    assert "records a failed fit (no solve)" in capsys.readouterr().err
