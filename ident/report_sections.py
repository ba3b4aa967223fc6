"""The fit report's sections of computed data (a `shipident.report_data.ReportData`): the
fitted model's runs of the fitted trials, the predictions of every trial with the case
changes, the IMO MSC.137(76) check, the studies of the fit directory. Rendering only."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from .report_figures import loo_figure, predictions_figure, trial_figure
from .report_html import band, esc, num, percent, quantity_label, table, text_or
from .report_verdict import has_total

if TYPE_CHECKING:  # annotations only: rendering does not import the compute step
    from .report_data import ReportData


def run_sections(rec: dict, data: ReportData,
                 embed: Callable[[object, str], str]) -> list[tuple[str, str]]:
    """The sections of the fitted model's runs: trajectories, predictions, IMO criteria.

    Parameters
    ----------
    rec : dict
        The fit record (its case names the fitted case, its model_error whether the
        predictions have a total band).
    data : ReportData
        The runs; with `data.unavailable` each section states that sentence instead.
    embed : callable
        embed(figure, file name) -> HTML of the saved, embedded figure.

    Returns
    -------
    list of (str, str)
        (title, HTML) of the three sections.
    """
    if data.unavailable:
        sim_text = pred_text = imo_text = f"<p class='bad'>{esc(data.unavailable)}</p>"
    else:
        sim_text = _trajectories(data, embed)
        total = has_total(data)
        pred_text = (_bands_sentence(rec, total) + _predictions(data, total, embed)
                     + _offdesign(data, rec, total))
        imo_text = _imo(data.imo)
    return [("Fitted trials: trajectories and time histories", sim_text),
            ("Predictions of the fitted trials (+/- 1 sigma)", pred_text),
            ("IMO MSC.137(76) criteria for the fitted model", imo_text)]


def _bands_sentence(rec, total):
    """What the bands of the prediction tables and figure are, said once."""
    if total:
        return ("<p>Every prediction with two +/- 1 sigma bands: the parameter band (the "
                "covariance of the fitted parameters) and the total band (parameters and the "
                "model error of the quantity's family, fit.json model_error).</p>")
    if rec.get("model_error"):
        return ("<p class='bad'>The fit has a model-error estimate but these predictions "
                "carry no model-error part: the bands shown are parameter-only.</p>")
    return ("<p class='bad'>This fit predates the model-error estimate: bands are "
            "parameter-only (the covariance of the fitted parameters), narrower than the "
            "model's real error.</p>")


def _band_cells(p, total):
    """The band columns of a predicted value."""
    cells = {"std (parameters)": num(p.std_parameters, 3),
             "parameter band": band(p.value, p.std_parameters, "none")}
    if total:
        cells["std (total)"] = num(p.std, 3) if p.std is not None else "parameters only"
        cells["total band"] = band(p.value, p.std, "parameters only")
    return cells


def _band_cols(total):
    return (["std (parameters)", "parameter band"]
            + (["std (total)", "total band"] if total else []))


def _trajectories(data, embed):
    """One figure per fitted trial: the fitted model's track and time histories."""
    parts = ["<p>The fitted model's run of each fitted trial. Red dots: the run's events "
             "(named in the legend); red dashed or dotted lines and crosses: the trial file's "
             "measured values where they belong (a reach or advance across the course, a "
             "diameter as the transfer it implies, a time as a vertical line, a speed as a "
             "level, an overshoot as the heading it implies), each named in the legend. A run "
             "on a straight course shows the distance run and the speed.</p>"]
    for t in data.fitted:
        if t.error is not None:
            parts.append(f"<p class='bad'>{esc(t.id)}: {esc(t.error)}</p>")
            continue
        parts.append(f"<h3>{esc(t.id)}: {esc(t.manoeuvre)}</h3>"
                     + embed(trial_figure(t.result, t.measured), f"trial_{t.id}.png"))
    return "".join(parts)


def _predictions(data, total, embed):
    """The fitted trials predicted with their bands, beside the measured value; the figure of
    every prediction with a value in the trial file."""
    rows = []
    for t in data.fitted:
        for i, p in enumerate(t.values):
            rows.append({"trial": esc(t.id) if i == 0 else "", "quantity": esc(p.quantity),
                         "predicted": num(p.value), **_band_cells(p, total),
                         "measured": "<br>".join(
                             num(v) + (f" ({esc(kind)})" if len(p.file) > 1 else "")
                             for v, kind in p.file)})
    text = table(rows, ["trial", "quantity", "predicted", *_band_cols(total), "measured"])
    text += _notes_once(data.fitted)
    points = [(f"{t.id}: {p.quantity}" + (f" ({kind})" if len(p.file) > 1 else ""), p.value, v,
               p.std_parameters, p.std)
              for t in data.fitted + data.offdesign for p in t.values for v, kind in p.file if v]
    if points:
        text += ("<p>Every predicted value that has a value in the trial file, over that "
                 "value (fitted trials and trials not fitted alike).</p>"
                 + embed(predictions_figure(points), "predictions.png"))
    return text


def _notes_once(trials):
    """The runs' own notes, each trial's once, under its table."""
    notes = [f"{t.id}: {n}" for t in trials if t.error is None for n in t.notes]
    if not notes:
        return ""
    return "<p>Notes of the runs:<br>" + "<br>".join(esc(n) for n in notes) + "</p>"


def _offdesign(data, rec, total):
    """Every trial of the set the fit did not use (other cases, other kinds of record, trials
    with nothing measured: the off-design cases), predicted with its bands; then, for a set
    with cases, each case's change from the fitted case beside the file's."""
    rows, classes = [], []
    for t in data.offdesign:
        head = {"trial": esc(t.id), "case": text_or(t.case, "none"),
                "manoeuvre": esc(f"{t.manoeuvre} {t.conditions}".strip())}
        if t.error is not None:
            rows.append({**head, "predicted": "FAILED: " + esc(t.error)})
            classes.append("bad")
            continue
        for i, p in enumerate(t.values):
            rows.append({**(head if i == 0 else {}),
                         "quantity": esc(p.quantity), "predicted": num(p.value),
                         **_band_cells(p, total),
                         "file": "<br>".join(f"{num(v)} ({esc(kind)})" for v, kind in p.file),
                         "file - model": "<br>".join(
                             percent(v - p.value, v) for v, _ in p.file if v)})
            classes.append("")
    if not rows:
        return "<p>Every trial of the set was fitted: no off-design predictions.</p>"
    text = ("<h3>Trials not fitted (off-design, other cases, other kinds of record)</h3>"
            "<p>Predicted with the fitted model; for another case each fitted value is carried "
            "over as its ratio to the fitted case's prior. Values in the file are shown with "
            "their kind; file - model in per cent of the file's value (the sign of the "
            "residuals: measured - fitted).</p>"
            + table(rows, ["trial", "case", "manoeuvre", "quantity", "predicted",
                           *_band_cols(total), "file", "file - model"], classes))
    return text + _notes_once(data.offdesign) + _case_changes(data, rec)


def _case_changes(data, rec):
    """Each other case's change from the fitted case, model beside file (HERSO's retrofits:
    seed 002 Tables 3-4), scored as `shipident.compare.case_changes` defines."""
    changes = data.case_changes
    if not changes:
        return ""
    rows = [{"case": esc(c["case"]), "trial": esc(c["trial"]),
             "quantity": esc(quantity_label(c)),
             "file change": f"{100 * c['file_change']:+.1f} %",
             "model change": f"{100 * c['model_change']:+.1f} %",
             "target": "not scored" if c["met"] is None else ("met" if c["met"] else "MISSED")}
            for c in changes]
    scored = [c for c in changes if c["met"] is not None]
    met = sum(c["met"] for c in scored)
    return (f"<h3>Changes from case {esc(rec.get('case'))}</h3><p>Model change = predicted in "
            f"the case over fitted in case {esc(rec.get('case'))}; file change likewise from "
            f"the trial file. A file change beyond {100 * data.change_significant:g} % in "
            f"{esc(', '.join(data.change_scored))} is met when the model has its sign and is "
            f"within +/-{100 * data.change_tolerance:g} % of its size; the others are not "
            f"scored: <b>{met} of {len(scored)} met</b>.</p>"
            + table(rows, ["case", "trial", "quantity", "file change", "model change", "target"],
                     ["bad" if c["met"] is False else "" for c in changes]))


def _imo(imo):
    """The IMO MSC.137(76) criteria of the fitted model at the service speed; where the
    standard does not apply, said once and each row's result 'does not apply'."""
    if imo is None:
        return "<p class='bad'>No IMO check in the report's data.</p>"
    app = imo.applicability
    rows = []
    for r in imo.rows:
        if not r.get("applies", app.get("applies")):
            result = ("does not apply (within the limit)" if r["passed"] else
                      "does not apply (beyond the limit)")
        else:
            result = "passed" if r["passed"] else "FAILED"
        p_within = r.get("p_within")
        rows.append({"criterion": esc(r["criterion"]), "spec": esc(r["spec"]),
                     "value": num(r["value"]), "limit": num(r["limit"]), "unit": esc(r["unit"]),
                     "margin (limit - value)": num(r["margin"]),
                     "total band (±1σ)": band(r["value"], r.get("std"), "not computed"),
                     "parameters' band (±1σ)": band(r["value"], r.get("std_parameters"),
                                                    "not computed"),
                     "P(value ≤ limit)": ("" if p_within is None
                                          else f"{100 * p_within:.0f} %"),
                     "result": result, "rule": esc(r.get("rule", r.get("note", "")))})
    classes = ["bad" if row["result"] == "FAILED" else "" for row in rows]
    if app.get("applies"):
        head = f"<p>The standard applies: {esc(app.get('reason'))}.</p>"
    else:
        head = (f"<p class='bad'>The standard does not apply to this ship: "
                f"{esc(app.get('reason'))}. The criteria are computed for information only.</p>")
    head += (f"<p>Test speed: the ship's service speed {imo.speed:.3g} m/s. Each value is "
             "the fitted model's prediction with its two bands (the parameters' uncertainty, "
             "and the total with the model error); P(value ≤ limit) is the probability that "
             "the ship meets the limit under the total band, taken as Gaussian. The result "
             "column judges the predicted value alone.</p>")
    return (head
            + table(rows, ["criterion", "spec", "value", "total band (±1σ)",
                           "parameters' band (±1σ)", "limit", "unit", "margin (limit - value)",
                           "P(value ≤ limit)", "result", "rule"], classes)
            + "".join(f"<p class='bad'>{esc(n)}</p>" for n in imo.notes))


def study_sections(data: ReportData, embed: Callable[[object, str], str] | None = None,
                   fit_rec: dict | None = None) -> list[tuple[str, str]]:
    """(title, HTML) of the studies of the fit directory (`shipident study`): leave-one-out
    (with the figure of its z, through `embed` as in `run_sections`), particulars
    sensitivity and the bootstrap (its spread beside the fit record `fit_rec`'s std); a
    study not run, or unreadable, says so in its section."""
    out = []
    for title, rec, command, render in (
            ("Leave-one-trial-out", data.loo, "shipident study loo",
             lambda r: _loo_section(r, embed)),
            ("Sensitivity to assumed particulars", data.particulars,
             "shipident study particulars", _particulars_section),
            ("Bootstrap", data.bootstrap, "shipident study bootstrap",
             lambda r: _bootstrap_section(r, fit_rec or {}))):
        if rec is None:
            text = f"<p>Not run (<code>{command}</code>).</p>"
        elif "error" in rec:
            text = f"<p class='bad'>{esc(rec['error'])}</p>"
        else:
            text = render(rec)
        out.append((title, text))
    return out


def _loo_section(loo, embed=None):
    s = loo["summary"]
    cov = loo.get("coverage")
    std = ("its total (parameters and model error)" if cov else
           "the parameters' alone")
    text = (f"<p>Each of {s['trials']} fitted trials left out in turn, the rest refitted "
            f"with the same options, the left-out trial predicted: z = (measured - "
            f"predicted) / sqrt(sigma<sup>2</sup> + std<sup>2</sup>), sigma the measurement's, "
            f"std the prediction's, {esc(std)}. One marker per left-out value below. "
            f"{s['values']} values, "
            f"rms z {num(s['rms_z'], 3)}, max |z| {num(s['max_abs_z'], 3)}, "
            f"<b>{s['beyond']} beyond {s['z_fail']:g}</b>.</p>")
    if cov:
        text += (f"<p>Coverage: of {cov['n']} left-out values "
                 f"<b>{100 * cov['within_1sigma']:.0f} % within 1 sigma</b> (68 % if the bands "
                 f"are right) and <b>{100 * cov['within_2sigma']:.0f} % within 2 sigma</b> "
                 f"(95 %).</p>")
    else:
        text += ("<p class='bad'>This loo.json predates the coverage estimate and its std is "
                 "the parameters' alone; rerun <code>shipident study loo</code>.</p>")
    if s["failed_refits"]:
        text += ("<p class='bad'>Refits that failed (not predicted): "
                 + esc(", ".join(s["failed_refits"])) + "</p>")
    if embed is not None and any(r.get("z") is not None for r in loo["predictions"]):
        text += embed(loo_figure(loo["predictions"]), "loo.png")
    rows, classes = [], []
    for r in loo["predictions"]:
        rows.append({"left out": esc(r["trial"]),
                     "quantity": esc(quantity_label(r)),
                     "measured": num(r["measured"]), "sigma": num(r["sigma"], 3),
                     "predicted": num(r["predicted"]), "std": num(r["std"], 3),
                     "z": num(r["z"], 3) if r["z"] is not None else "not computed"})
        classes.append("bad" if r["z"] is not None and abs(r["z"]) > s["z_fail"] else "")
    text += table(rows, ["left out", "quantity", "measured", "sigma", "predicted", "std",
                          "z"], classes)
    rows = [{"left out": esc(r["left_out"]), "refit": _yes_no(r.get("success"), "FAILED"),
             "chi2": num(r.get("chi2")), "effective dof": num(r.get("dof_effective")),
             "start": esc(r.get("start", "")),
             "note": esc(r.get("error", ""))} for r in loo["refits"]]
    text += table(rows, ["left out", "refit", "chi2", "effective dof", "start", "note"],
                  ["" if r.get("success") else "bad" for r in loo["refits"]])
    return text


def _yes_no(ok, failed):
    """A success flag as words ('succeeded', `failed`, or 'not recorded')."""
    return "not recorded" if ok is None else ("succeeded" if ok else failed)


def _particulars_section(par):
    step = par["step_pct"]
    text = (f"<p>Each particular scaled by 1 &minus;/+ {step:g} % in a variant of the trial "
            f"file (ship, empirical estimates and targets in units of L rebuilt from it), "
            f"then refitted. A change larger than the nominal std means the assumption "
            f"matters more than the data's uncertainty.</p>")
    rows = [{"particular": esc(r["particular"] or "nominal"), "factor": num(r["factor"], 3),
             "refit": _yes_no(r.get("success"), "FAILED"), "chi2": num(r.get("chi2")),
             "start": esc(r.get("start", "")),
             "note": esc(r.get("error", ""))} for r in par["runs"]]
    text += table(rows, ["particular", "factor", "refit", "chi2", "start", "note"],
                   ["" if r.get("success") else "bad" for r in par["runs"]])

    def pct(x):
        return "" if x is None else f"{100 * x:+.1f} %"

    rows = [{"particular": esc(c["particular"]), "parameter": esc(c["parameter"]),
             "nominal": num(c["nominal"]), "nominal std": num(c["nominal_std"], 3),
             f"-{step:g} %": pct(c["minus_rel"]), f"+{step:g} %": pct(c["plus_rel"]),
             "-step / std": num(c["minus_sigmas"], 3), "+step / std": num(c["plus_sigmas"], 3)}
            for c in par["changes"]]
    classes = ["bad" if any(c[k] is not None and abs(c[k]) > 1
                            for k in ("minus_sigmas", "plus_sigmas")) else ""
               for c in par["changes"]]
    text += table(rows, ["particular", "parameter", "nominal", "nominal std", f"-{step:g} %",
                          f"+{step:g} %", "-step / std", "+step / std"], classes)
    return text


def _bootstrap_section(boot, fit_rec):
    """The bootstrap's spread of every parameter beside the fit's linearised std (their ratio
    near 1 where the linearisation holds), then of every fitted table value."""
    s = boot["summary"]
    mode = boot["mode"]
    how = ("the fitted trials drawn with replacement" if mode == "resample" else
           "every fitted value re-drawn about the fit with its measurement sigma")
    text = (f"<p>{s['succeeded']} of {s['requested']} replicate tables ({esc(mode)}: "
            f"{esc(how)}; seed {boot['seed']}) refitted from the fit's values. The spread of "
            f"the refits is a second measure of the parameters' uncertainty, one that needs "
            f"no linearisation; a ratio of bootstrap std to the fit's std far from 1 says the "
            f"linearised band is not to be trusted as it stands.</p>")
    if s["failed"]:
        text += ("<p class='bad'>Replicates whose refit failed (left out of the spread): "
                 + esc(", ".join(str(k) for k in s["failed"])) + "</p>")
    params = fit_rec.get("parameters", {})
    rows = []
    for name, p in boot["parameters"].items():
        fit_std = (params.get(name) or {}).get("std")
        ratio = (p["std"] / fit_std if p.get("std") is not None and fit_std else None)
        rows.append({"parameter": esc(name), "fitted": num(p["nominal"]),
                     "bootstrap mean": num(p["mean"]), "bootstrap std": num(p["std"], 3),
                     "fit's std": num(fit_std, 3), "ratio": num(ratio, 3),
                     "5 to 95 %": (f"{num(p['p05'])} to {num(p['p95'])}"
                                   if p.get("p05") is not None else "not computed"),
                     "replicates": str(p["n"])})
    text += table(rows, ["parameter", "fitted", "bootstrap mean", "bootstrap std",
                         "fit's std", "ratio", "5 to 95 %", "replicates"])
    rows = [{"trial": esc(r["trial"]), "quantity": esc(quantity_label(r)),
             "measured": num(r["measured"]), "sigma": num(r["sigma"], 3),
             "fitted": num(r["nominal"]), "bootstrap std": num(r["std"], 3),
             "5 to 95 %": (f"{num(r['p05'])} to {num(r['p95'])}"
                           if r.get("p05") is not None else "not computed")}
            for r in boot["predictions"]]
    text += table(rows, ["trial", "quantity", "measured", "sigma", "fitted", "bootstrap std",
                         "5 to 95 %"])
    return text
