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
    # residuals, correlation, the two fitted trials, the predictions over the file's values
    assert int(total.group(1)) >= 5 and loaded.group(1) == total.group(1)
    dom = out.stdout
    # what a first reader sees first: the verdict, before any other section
    assert dom.index("Verdict:") < dom.index("<h2>Trials versus fit</h2>")
    # a fit of today carries its model error: the verdict says what it is per family
    assert "Model error per family" in dom.split("<h2>Trials versus fit</h2>")[0]
    for alt in ("residuals.png", "correlation.png", "predictions.png"):
        assert f'alt="{alt}"' in dom
    prov = dom.split("<h2>Provenance</h2>")[1]
    assert re.search(r"report written</td><td>\d{4}-\d\d-\d\dT", prov)
    assert "<td>None</td>" not in dom


def test_report_judges_the_goodness_of_fit(fit_dir, prepared, tmp_path):
    """The verdict states chi-square per dof against the acceptance of 2 and says MISSED
    when the data are not reproduced within their sigmas."""
    import json

    from shipident.report import write_report

    rec = json.loads((fit_dir / "fit.json").read_text())
    # the report's own judgement: a record written before fit.json carried its acceptance
    rec.pop("acceptance", None)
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
    rec.pop("acceptance", None)  # the report judges the targets set below itself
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

    for module in (shipident.simulation, shipident.predict):
        monkeypatch.setattr(module, "simulate", forbidden)
    for method in ("predict", "bands"):
        monkeypatch.setattr(shipident.predict.FittedModel, method, forbidden)
    monkeypatch.setattr(shipident.report_data, "prepare_report", forbidden)
    page = Path(write_report(rec, str(tmp_path), data)).read_text(encoding="utf-8")
    for section in ("Summary", "Trials versus fit", "Parameters", "Correlation",
                    "Identifiability", "Fitted trials: trajectories and time histories",
                    "Predictions of the fitted trials", "IMO MSC.137(76) criteria",
                    "Leave-one-trial-out", "Sensitivity to assumed particulars", "Provenance"):
        assert f"<h2>{section}" in page
    # residuals, correlation, one per fitted trial, the predictions over the file's values
    assert len(re.findall(r'src="data:image/png;base64,', page)) == 3 + len(data.fitted)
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
                 "report_verdict.py", "plots.py"):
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


# What a first reader sees (issue 15): the verdict first, one sign convention, no raw values,
# the two bands, the notes of the fit once, provenance. Each renders the module's fixture fit
# (no new simulation) or a record changed by hand.

def _section(page, title):
    """The HTML of section `title` (up to the next <h2>)."""
    return page.split(f"<h2>{title}")[1].split("<h2>")[0]


def _cells(html):
    return re.findall(r"<td>(.*?)</td>", html, flags=re.S)


@pytest.fixture(autouse=False)
def small_trial_figures(monkeypatch):
    """The trial figures as a blank 1x1 figure: the tests of tables and text render in a
    second, not in ten (the figures have tests of their own)."""
    import shipident.report_sections as sections
    from shipident.plots import pyplot

    monkeypatch.setattr(sections, "trial_figure",
                        lambda result, measured: pyplot().figure(figsize=(1, 1)))


def _render(rec, data):
    from shipident.report import render_report

    return render_report(rec, data)


def test_no_table_cell_shows_none_a_dict_or_json(prepared, small_trial_figures):
    """Every table cell is words or numbers: never 'None', a Python dict or JSON (bounds with
    an open side, the verification tolerance, the versions, a missing case or command)."""
    rec, data = prepared
    rec = dict(rec, case=None, command=None)
    rec["parameters"] = {n: dict(d, bounds=[0.0, None]) for n, d in rec["parameters"].items()}
    page, _ = _render(rec, data)
    cells = _cells(page)
    assert len(cells) > 100
    bad = [c for c in cells if re.search(r"\bNone\b|[{}]|\bnull\b|\bTrue\b|\bFalse\b", c)]
    assert not bad, bad[:5]
    params = _cells(_section(page, "Parameters"))
    assert "at least 0" in params
    assert any("the larger of 0.2 % of the value and 0.05 measurement sigma" in c
               for c in _cells(_section(page, "Summary")))


def test_residual_table_has_one_sign_convention(prepared, small_trial_figures):
    """residual, residual / sigma and residual / measured are all measured - fitted: each row's
    three have one sign (the fit.json z is (measured - fitted) / sigma)."""
    rec, data = prepared
    page, _ = _render(rec, data)
    section = _section(page, "Trials versus fit")
    head = re.findall(r"<th>(.*?)</th>", section)
    assert head[-3:] == ["residual", "residual / sigma", "residual / measured"]
    assert "Residual = measured - fitted" in section
    rows = re.findall(r"<tr[^>]*>(.*?)</tr>", section.split("<tbody>")[1])
    assert len(rows) == len(rec["residuals"])
    for row, r in zip(rows, rec["residuals"]):
        res, z, pct = (float(c.replace("%", "")) for c in _cells(row)[-3:])
        assert res == pytest.approx(r["measured"] - r["fitted"], rel=1e-3, abs=1e-12)
        assert z == pytest.approx(r["z"], rel=1e-2)
        assert (res > 0) == (z > 0) == (pct > 0) or abs(pct) < 0.05


def test_summary_leads_with_the_verdict_and_the_case_score(prepared, small_trial_figures):
    """The summary's verdict holds the case changes' score, its missed ones named, and says
    NOT met; without scored changes it says every target is met."""
    from dataclasses import replace

    rec, data = prepared
    page, _ = _render(rec, data)
    summary = _section(page, "Summary")
    assert summary.index("Verdict:") < summary.index("<table")
    assert "changes between cases" not in summary
    changes = [{"case": 2, "trial": "t2", "quantity": "advance_m", "index": None,
                "file_change": 0.2, "model_change": 0.15, "met": True},
               {"case": 3, "trial": "t3", "quantity": "run_time_s", "index": None,
                "file_change": 0.18, "model_change": 0.06, "met": False},
               {"case": 3, "trial": "t3", "quantity": "speed_loss_pct", "index": None,
                "file_change": -0.4, "model_change": -0.2, "met": None}]
    page, _ = _render(rec, replace(data, case_changes=changes))
    summary = _section(page, "Summary")
    assert "<b>1 of 2 met</b>" in summary
    assert "case 3 run_time_s (file +18.0 %, model +6.0 %)" in summary
    assert ("Verdict: NOT every target is met (missed: changes between cases (1 of 2 met))"
            in summary)


def test_the_records_own_acceptance_is_the_verdict(prepared, small_trial_figures):
    """A record with fit.json's acceptance ({met, missed: [{what, value, limit, text}]}) is
    judged by it, not by the report's own checks; without it the report's judgement stands."""
    rec, data = prepared
    own = dict(rec, acceptance={"met": False, "missed": [
        {"what": "max_abs_z", "value": 4.2, "limit": 3.0,
         "text": "largest residual 4.2 sigma (acceptance at most 3)"}]})
    summary = _section(_render(own, data)[0], "Summary")
    assert "largest residual 4.2 sigma (acceptance at most 3)" in summary
    assert "fit.json acceptance" in summary and "acceptance at most 2: met" not in summary
    assert "Verdict: NOT every target is met (missed: acceptance)" in summary
    # a record without its own acceptance: the report judges it, sentence by sentence
    legacy = {k: v for k, v in rec.items() if k != "acceptance"}
    summary = _section(_render(legacy, data)[0], "Summary")
    assert "acceptance at most 2: met" in summary


def test_bands_say_when_the_fit_predates_the_model_error(prepared, small_trial_figures):
    """Without fit.json's model_error the report says once that the bands are parameter-only
    and shows no total band; with predictions that carry the total (std, std_model) both bands
    are in every prediction table, and the verdict names the families."""
    from dataclasses import replace

    rec, data = prepared
    # a record written before the model error (a fit of today has one)
    rec = {k: v for k, v in rec.items() if k not in ("model_error", "chi2_total")}
    page, _ = _render(rec, data)
    assert page.count("predates the model-error estimate") == 2  # verdict, predictions
    section = _section(page, "Predictions of the fitted trials")
    assert "parameter band" in section and "total band" not in section
    fitted = [replace(t, values=[replace(p, std_model=0.05 * abs(p.value),
                                         std=((p.std_parameters or 0) ** 2
                                              + (0.05 * p.value) ** 2) ** 0.5)
                                 for p in t.values]) for t in data.fitted]
    me = {"turning": {"std": 0.05, "unit": "rel", "n_values": 2, "method": "ml"},
          "overshoot": {"std": 1.2, "unit": "deg", "n_values": 3, "method": "ml"},
          "stopping": {"std": None, "unit": "rel", "n_values": 0, "method": "ml"}}
    rec2 = dict(rec, model_error=me, chi2_total=4.5)
    page, _ = _render(rec2, data)  # a model error the predictions do not carry: said so
    assert page.count("carry no model-error part") == 2 and "<th>total band</th>" not in page
    page, _ = _render(rec2, replace(data, fitted=fitted))
    assert "predates" not in page
    section = _section(page, "Predictions of the fitted trials")
    assert section.count("<th>total band</th>") == 1
    assert section.count("<th>parameter band</th>") == 1
    summary = _section(page, "Summary")
    assert "turning 5 % (2 values), overshoot 1.2 deg (3 values), stopping: none fitted" in summary
    assert "4.5" in summary


def test_metric_stds_reads_every_shape_of_a_prediction():
    """(value, std) is a parameter-only prediction; the contract's fields in a mapping, an
    object or a 4-tuple give the total and its parts."""
    from shipident.predict import Metric
    from shipident.report_data import metric_stds

    assert metric_stds((10.0, 1.0)) == (10.0, None, 1.0, None)
    assert metric_stds({"value": 10.0, "std": 2.0, "std_parameters": 1.0,
                        "std_model": 1.7}) == (10.0, 2.0, 1.0, 1.7)
    assert metric_stds((10.0, 2.0, 1.0, 1.7)) == (10.0, 2.0, 1.0, 1.7)
    assert metric_stds(Metric(10.0, 2.0))[:2] == (10.0, 2.0)


def test_notes_of_the_fit_are_stated_once(prepared, small_trial_figures):
    """Sign-changing speed factors, bound-limited and undetermined parameters and predictions
    outside the fitted trials' steering angles are each stated once, in the verdict; the fit's
    warning is not repeated in the runs' notes."""
    from dataclasses import replace

    rec, data = prepared
    # the fixture fits turn:35 and zigzag:20/20: the IMO 10/10 zig-zag is outside 20-35 deg
    assert data.rudder_range == (20.0, 35.0)
    assert data.outside == ["IMO zigzag:10/10: steering angle 10 deg outside the fitted "
                            "trials' 20 to 35 deg"]
    warning = "the fit's N_r change sign within the Froude numbers of its trials"
    rec = dict(rec, verification=dict(rec["verification"], speed_dependence={
        "N_r": {"froude_range": [0.1, 0.2], "fn_ref": 0.14, "factor_range": [-0.1, 1.0],
                "sign_change": True}}),
        identifiability=dict(rec["identifiability"], unidentifiable=["Y_v"]))
    first = rec["free"][0]
    rec["parameters"] = dict(rec["parameters"])
    rec["parameters"][first] = dict(rec["parameters"][first], at_bound=True)
    data = replace(data, sign_changes=["N_r"], fit_warning=warning)
    page, _ = _render(rec, data)
    assert page.count("Physically implausible: N_r change sign") == 1
    assert page.count("steering angle 10 deg outside the fitted trials") == 1
    assert page.count("not determined by the data (their prior decides them)") == 1
    assert page.count(f"{first} sit on a bound") == 1
    assert warning not in page
    assert all(n != warning for t in data.fitted for n in t.notes)


def test_imo_rows_that_do_not_apply_say_so(prepared, small_trial_figures):
    """Where MSC.137(76) does not apply (a ship under 100 m) no row says passed: each says it
    does not apply, the reason once above the table; where it applies, passed or FAILED."""
    from dataclasses import replace

    from shipident.imo import applicability, imo_criteria
    from shipident.report_data import ImoData

    rec, data = prepared
    metrics = {"turn:35": {"advance_m": 200.0, "tactical_diameter_m": 300.0},
               "crashstop": {"track_reach_m": 2000.0}}
    small = ImoData(applicability(83.5), 5.0, imo_criteria(83.5, 5.0, metrics))
    section = _section(_render(rec, replace(data, imo=small))[0], "IMO MSC.137(76)")
    cells = _cells(section)
    assert "passed" not in cells and "yes" not in cells
    assert cells.count("does not apply (within the limit)") == 2
    assert cells.count("does not apply (beyond the limit)") == 1  # 2000 m > 15 L
    assert section.count("100 m in length and over") == 1
    big = ImoData(applicability(250.0), 7.0, imo_criteria(250.0, 7.0, metrics))
    cells = _cells(_section(_render(rec, replace(data, imo=big))[0], "IMO MSC.137(76)"))
    assert cells.count("passed") == 3 and "does not apply (within the limit)" not in cells


def test_provenance_has_dates_version_and_commit(prepared, small_trial_figures):
    """The provenance says when the fit was made and the report written, with which shipident
    version and git commit; an older record without them says not recorded."""
    from shipident import __version__
    from shipident.outputs import source_commit

    rec, data = prepared
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", rec["created"])
    prov = _section(_render(rec, data)[0], "Provenance")
    assert rec["created"] in prov and f"shipident {__version__}" in prov
    commit = source_commit()
    assert (commit in prov) if commit else "not run from a git checkout" in prov
    written = re.search(r"<td>report written</td><td>(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ) with "
                        r"shipident ([^,]+), git commit", prov)
    assert written and written.group(2) == __version__
    old = {k: v for k, v in rec.items() if k not in ("created", "versions")}
    prov = _section(_render(old, data)[0], "Provenance")
    assert "not recorded (the fit predates the date stamp)" in prov
    assert "shipident version not recorded" in prov


def test_loo_section_shows_coverage_and_every_z(prepared, small_trial_figures):
    """A loo.json with coverage shows it and a figure of every left-out value's z, its 1 and
    2 sigma lines named; one without coverage says it predates it."""
    from dataclasses import replace

    rec, data = prepared
    preds = [{"trial": "a", "quantity": "advance_m", "index": None, "measured": 10.0,
              "sigma": 1.0, "predicted": 10.5, "std": 0.5, "z": -0.45},
             {"trial": "b", "quantity": "overshoot_deg", "index": 2, "measured": 8.0,
              "sigma": 0.5, "predicted": 6.9, "std": 0.4, "z": 1.7},
             {"trial": "b", "quantity": "overshoot_deg", "index": 1, "measured": 8.0,
              "sigma": 0.5, "predicted": 9.9, "std": 0.4, "z": None}]
    loo = {"summary": {"trials": 2, "values": 3, "rms_z": 1.3, "max_abs_z": 1.7, "beyond": 0,
                       "z_fail": 3.0, "failed_refits": []},
           "predictions": preds,
           "refits": [{"left_out": "a", "success": True, "chi2": 1.0, "dof_effective": 1.0},
                      {"left_out": "b", "success": False, "error": "did not converge"}],
           "coverage": {"n": 2, "within_1sigma": 0.5, "within_2sigma": 1.0}}
    page, figures = _render(rec, replace(data, loo=loo))
    section = _section(page, "Leave-one-trial-out")
    assert "50 % within 1 sigma" in section and "100 % within 2 sigma" in section
    assert "loo.png" in figures and 'alt="loo.png"' in section
    assert "not computed" in _cells(section) and "FAILED" in _cells(section)
    summary = _section(page, "Summary")
    assert "50 % within 1 total sigma" in summary
    old = {k: v for k, v in loo.items() if k != "coverage"}
    section = _section(_render(rec, replace(data, loo=old))[0], "Leave-one-trial-out")
    assert "predates the coverage estimate" in section


def test_loo_figure_has_one_marker_per_value_and_named_sigma_lines():
    from shipident.plots import pyplot
    from shipident.report_figures import loo_figure

    preds = [{"trial": "t", "quantity": "q", "index": k, "z": z}
             for k, z in enumerate([0.3, -1.5, 2.5, None, 0.9], 1)]
    fig = loo_figure(preds)
    ax = fig.axes[0]
    points = sum(len(line.get_xdata()) for line in ax.get_lines() if line.get_marker() == "o")
    assert points == 4  # the value without z is not drawn
    labels = ax.get_legend_handles_labels()[1]
    assert "+/-1 sigma: 68 % expected inside" in labels
    assert "+/-2 sigma: 95 % expected inside" in labels
    assert ax.get_xlabel().startswith("z = (measured - predicted)")
    pyplot().close(fig)


def test_residual_chart_labels_are_readable_and_not_clipped(prepared):
    """The residual chart names each value on its own row at a readable size, and its axis
    label and legend lie inside the figure (the label was clipped, the ticks 6 pt)."""
    from shipident.plots import pyplot
    from shipident.report_figures import residuals_figure

    rec, _ = prepared
    fig = residuals_figure(rec["residuals"])
    fig.canvas.draw()
    ax = fig.axes[0]
    ticks = [t for t in ax.get_yticklabels() if t.get_text()]
    assert len(ticks) == len(rec["residuals"]) and min(t.get_fontsize() for t in ticks) >= 8
    box = fig.bbox
    renderer = fig.canvas.get_renderer()
    for artist in [ax.xaxis.label, ax.get_legend(), *ticks]:
        b = artist.get_window_extent(renderer)
        assert b.x0 >= box.x0 - 1 and b.x1 <= box.x1 + 1 and b.y0 >= box.y0 - 1 \
            and b.y1 <= box.y1 + 1, artist
    assert "3 sigma" in ax.get_legend_handles_labels()[1][0]
    pyplot().close(fig)


def test_trial_figures_name_their_markers(prepared):
    """Every mark of a fitted trial's figure is named: the events and each measured value in
    the legends."""
    from shipident.report_figures import trial_figure

    _, data = prepared
    turn = next(t for t in data.fitted if t.manoeuvre == "turn:35")
    fig = trial_figure(turn.result, turn.measured)
    labels = [t.get_text() for leg in fig.legends for t in leg.get_texts()]
    assert any(t.startswith("events: order, psi 90/180/360/540") for t in labels)
    for q, v in turn.measured:  # each named with its value: two records of one quantity
        assert f"measured {q} = {v:.4g}" in labels
    zig = next(t for t in data.fitted if t.manoeuvre.startswith("zigzag"))
    fig = trial_figure(zig.result, zig.measured)
    heading = fig.axes[1]
    assert "measured overshoots" in heading.get_legend_handles_labels()[1]


def test_a_straight_run_is_drawn_as_distance_and_speed(tmp_path):
    """A straight run has no heading, rudder or yaw: its figure has the distance run and the
    speed (two panels, none flat at zero), the measured speeds as levels, and no time line at
    a speed's value (a max_speed_m_s of 6.15 was drawn as t = 6.15 s)."""
    from shipident import load_ship, simulate
    from shipident.plots import plot_simulation, pyplot

    result = simulate(load_ship("herso1", case=1), "straightrun:300")
    fig = plot_simulation(result, measured=[("run_time_s", 100.0), ("max_speed_m_s", 5.5)])
    assert len(fig.axes) == 2
    for ax in fig.axes:
        ys = [y for line in ax.get_lines() for y in line.get_ydata()]
        assert max(abs(float(y)) for y in ys) > 1.0  # nothing flat at zero
    speed = fig.axes[1]
    levels = [line for line in speed.get_lines()
              if line.get_label() == "measured max_speed_m_s = 5.5"]
    assert len(levels) == 1 and list(levels[0].get_ydata()) == [5.5, 5.5]
    verticals = [line.get_xdata()[0] for ax in fig.axes for line in ax.get_lines()
                 if line.get_label().startswith("measured") and line.get_xdata()[0]
                 == line.get_xdata()[-1] and len(set(line.get_ydata())) > 1]
    assert verticals == [100.0, 100.0]  # the run time, once in each time history
    pyplot().close(fig)


@pytest.mark.parametrize("field, value", [("acceptance", ["met"]), ("model_error", 0.1),
                                          ("chi2_total", "4"), ("created", 20261218)])
def test_a_malformed_field_the_report_reads_is_a_user_error(prepared, field, value):
    """The fields the report reads when present are checked with the rest of fit.json: a
    wrong type is one UserError naming the file and the field."""
    from shipident.errors import UserError
    from shipident.fitrecord import check_fit_record

    rec, _ = prepared
    check_fit_record(dict(rec), "fit.json")
    with pytest.raises(UserError, match=f"fit.json.*{field}"):
        check_fit_record(dict(rec, **{field: value}), "fit.json")


def test_a_prediction_outside_the_fitted_speeds_or_angles_is_named():
    """Each prediction outside the fitted trials' approach speeds or steering angles is named
    once, with its value and the range; one inside them (within the stated slack) is not; a
    run from rest counts at its top speed."""
    from types import SimpleNamespace

    import pandas as pd

    from shipident.report_data import ReportData, _approach_speed, _check_range

    def run(U, delta=None):
        return SimpleNamespace(trajectory=pd.DataFrame({"U": U}),
                               spec=SimpleNamespace(delta_deg=delta))

    assert _approach_speed(run([0.0, 3.0, 6.0])) == 6.0
    data = ReportData(speed_range=(5.0, 6.0), rudder_range=(20.0, 35.0))
    _check_range(data, "a", run([5.05, 4.0], 35.2))  # inside: 2 % and 0.5 deg slack
    _check_range(data, "b", run([7.0, 6.0], -25.0))
    _check_range(data, "c", run([5.5, 5.0], 10.0))
    _check_range(data, "d", run([0.0, 2.0, 4.0]))  # a stop from rest at 4 m/s, no rudder
    assert data.outside == [
        "b: speed 7 m/s outside the fitted trials' 5 to 6 m/s",
        "c: steering angle 10 deg outside the fitted trials' 20 to 35 deg",
        "d: speed 4 m/s outside the fitted trials' 5 to 6 m/s",
        "d: steering angle 0 deg outside the fitted trials' 20 to 35 deg"]


def test_imo_rows_carry_both_bands_and_the_chance_of_meeting_the_limit(prepared,
                                                                      small_trial_figures):
    """Every IMO row of a real fit is a prediction with its two bands: the total no narrower
    than the parameters' part, the probability of meeting the limit Phi(margin / total std)
    and on the side of 50 % the margin's sign says; the table shows them."""
    import math

    rec, data = prepared
    assert data.imo.rows
    for r in data.imo.rows:
        assert r["std_parameters"] is not None and r["std"] >= r["std_parameters"] > 0, r
        expected = 0.5 * math.erfc(-r["margin"] / (r["std"] * math.sqrt(2)))
        assert r["p_within"] == pytest.approx(expected, rel=1e-12)
        assert (r["p_within"] > 0.5) == (r["margin"] > 0)
    section = _section(_render(rec, data)[0], "IMO MSC.137(76)")
    assert "total band (±1σ)" in section and "P(value ≤ limit)" in section
    assert "not computed" not in _cells(section)


def test_bootstrap_section_sets_its_spread_beside_the_fits_std(prepared, small_trial_figures):
    """The report's bootstrap section: every parameter's bootstrap std beside the fit's
    linearised std with their ratio, the failed replicates named, every fitted table value's
    spread; without bootstrap.json it says how to run it."""
    from dataclasses import replace

    rec, data = prepared
    page = _render(rec, data)[0]
    assert "Not run (<code>shipident study bootstrap</code>)" in _section(page, "Bootstrap")
    params = {n: {"nominal": p["value"], "mean": p["value"], "std": 2.0 * p["std"],
                  "p05": p["value"] - p["std"], "p50": p["value"], "p95": p["value"] + p["std"],
                  "n": 9} for n, p in rec["parameters"].items() if n in rec["free"]}
    preds = [{"trial": r["trial"], "quantity": r["quantity"], "index": r["index"],
              "measured": r["measured"], "sigma": r["sigma"], "nominal": r["fitted"],
              "mean": r["fitted"], "std": 0.5, "p05": r["fitted"] - 1, "p50": r["fitted"],
              "p95": r["fitted"] + 1, "n": 9} for r in rec["residuals"]]
    boot = {"study": "bootstrap", "mode": "renoise", "seed": 3, "parameters": params,
            "predictions": preds,
            "summary": {"requested": 10, "succeeded": 9, "failed": [7]}}
    section = _section(_render(rec, replace(data, bootstrap=boot))[0], "Bootstrap")
    cells = _cells(section.split("</table>")[0])  # the parameters' table
    assert "9 of 10 replicate tables" in section
    assert "Replicates whose refit failed (left out of the spread): 7" in section
    assert cells.count("2") == len(params)  # the ratio column: bootstrap std / fit's std
    assert len(re.findall(r"<tr", section)) >= len(params) + len(preds)
