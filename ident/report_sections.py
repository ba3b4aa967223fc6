"""The fit report's sections of computed data (a `shipident.report_data.ReportData`): the
fitted model's runs of the fitted trials, the predictions of every trial with the case
changes, the IMO MSC.137(76) check, the studies of the fit directory. Rendering only."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from .report_figures import trial_figure
from .report_html import band, esc, num, percent_change, quantity_label, table

if TYPE_CHECKING:  # annotations only: rendering does not import the compute step
    from .report_data import ReportData


def run_sections(rec: dict, data: ReportData,
                 embed: Callable[[object, str], str]) -> list[tuple[str, str]]:
    """The sections of the fitted model's runs: trajectories, predictions, IMO criteria.

    Parameters
    ----------
    rec : dict
        The fit record (its case names the fitted case).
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
        pred_text = _predictions(data) + _offdesign(data, rec)
        imo_text = _imo(data.imo)
    return [("Fitted trials: trajectories and time histories", sim_text),
            ("Predictions of the fitted trials (+/- 1 sigma)", pred_text),
            ("IMO MSC.137(76) criteria for the fitted model", imo_text)]


def _trajectories(data, embed):
    """One figure per fitted trial: the fitted model's track and time histories."""
    parts = []
    for t in data.fitted:
        if t.error is not None:
            parts.append(f"<p class='bad'>{esc(t.id)}: {esc(t.error)}</p>")
            continue
        parts.append(f"<h3>{esc(t.id)}: {esc(t.manoeuvre)}</h3>"
                     + embed(trial_figure(t.result, t.measured), f"trial_{t.id}.png"))
    return "".join(parts)


def _predictions(data):
    """The fitted trials predicted with +/- 1 sigma, beside the measured value."""
    rows = [{"trial": esc(t.id), "quantity": esc(p.quantity), "predicted": num(p.value),
             "std": num(p.std, 3), "band": band(p.value, p.std),
             "measured": num(p.file[0][0] if p.file else None)}
            for t in data.fitted for p in t.values]
    return table(rows, ["trial", "quantity", "predicted", "std", "band", "measured"])


def _offdesign(data, rec):
    """Every trial of the set the fit did not use (other cases, other kinds of record, trials
    with nothing measured: the off-design cases), predicted with +/- 1 sigma; then, for a set
    with cases, each case's change from the fitted case beside the file's."""
    rows, classes = [], []
    for t in data.offdesign:
        if t.error is not None:
            rows.append({"trial": esc(t.id), "case": esc(t.case), "manoeuvre": esc(t.manoeuvre),
                         "quantity": "", "predicted": "FAILED", "note": esc(t.error)})
            classes.append("bad")
            continue
        for p in t.values:
            rows.append({"trial": esc(t.id), "case": esc(t.case),
                         "manoeuvre": esc(f"{t.manoeuvre} {t.conditions}".strip()),
                         "quantity": esc(p.quantity), "predicted": num(p.value),
                         "std": num(p.std, 3), "band": band(p.value, p.std),
                         "file": "<br>".join(f"{num(v)} ({esc(kind)})" for v, kind in p.file),
                         "model - file": "<br>".join(
                             percent_change(p.value, v) for v, _ in p.file if v),
                         "note": esc("; ".join(t.notes))})
            classes.append("")
    if not rows:
        return "<p>Every trial of the set was fitted: no off-design predictions.</p>"
    text = ("<h3>Trials not fitted (off-design, other cases, other kinds of record)</h3>"
            "<p>Predicted with the fitted model; for another case each fitted value is carried "
            "over as its ratio to the fitted case's prior. Values in the file are shown with "
            "their kind; a note flags a model outside its range.</p>"
            + table(rows, ["trial", "case", "manoeuvre", "quantity", "predicted", "std", "band",
                            "file", "model - file", "note"], classes))
    return text + _case_changes(data, rec)


def _case_changes(data, rec):
    """Each other case's change from the fitted case, model beside file (HERSO's retrofits:
    seed 002 Tables 3-4), scored as `shipident.compare.case_changes` defines."""
    changes = data.case_changes
    if not changes:
        return ""
    rows = [{"case": esc(c["case"]), "trial": esc(c["trial"]), "quantity": esc(c["quantity"]),
             "file change": f"{100 * c['file_change']:+.1f} %",
             "model change": f"{100 * c['model_change']:+.1f} %",
             "target": "" if c["met"] is None else ("met" if c["met"] else "MISSED")}
            for c in changes]
    scored = [c for c in changes if c["met"] is not None]
    met = sum(c["met"] for c in scored)
    return (f"<h3>Changes from case {esc(rec.get('case'))}</h3><p>Model change = predicted in "
            f"the case over fitted in case {esc(rec.get('case'))}; file change likewise from "
            f"the trial file. A file change beyond {100 * data.change_significant:g} % in "
            f"{esc(', '.join(data.change_scored))} is met when the model has its sign and is "
            f"within +/-{100 * data.change_tolerance:g} % of its size: "
            f"<b>{met} of {len(scored)} met</b>.</p>"
            + table(rows, ["case", "trial", "quantity", "file change", "model change", "target"],
                     ["bad" if c["met"] is False else "" for c in changes]))


def _imo(imo):
    """The IMO MSC.137(76) criteria of the fitted model at the service speed."""
    if imo is None:
        return "<p class='bad'>No IMO check in the report's data.</p>"
    rows = [{"criterion": esc(r["criterion"]), "spec": esc(r["spec"]),
             "value": num(r["value"]), "limit": num(r["limit"]), "unit": esc(r["unit"]),
             "margin": num(r["margin"]), "passed": "yes" if r["passed"] else "NO",
             "note": esc(r.get("note", ""))} for r in imo.rows]
    app = imo.applicability
    return (f"<p>Applicability: {esc(app.get('reason'))} "
            f"(applies: {esc(app.get('applies'))}). Test speed: the ship's service speed "
            f"{imo.speed:.3g} m/s.</p>"
            + table(rows, ["criterion", "spec", "value", "limit", "unit", "margin", "passed",
                            "note"])
            + "".join(f"<p class='bad'>{esc(n)}</p>" for n in imo.notes))


def study_sections(data: ReportData) -> list[tuple[str, str]]:
    """(title, HTML) of the studies of the fit directory (`shipident study`): leave-one-out
    and particulars sensitivity; a study not run, or unreadable, says so in its section."""
    out = []
    for title, rec, command, render in (
            ("Leave-one-trial-out", data.loo, "shipident study loo", _loo_section),
            ("Sensitivity to assumed particulars", data.particulars,
             "shipident study particulars", _particulars_section)):
        if rec is None:
            text = f"<p>Not run (<code>{command}</code>).</p>"
        elif "error" in rec:
            text = f"<p class='bad'>{esc(rec['error'])}</p>"
        else:
            text = render(rec)
        out.append((title, text))
    return out


def _loo_section(loo):
    s = loo["summary"]
    text = (f"<p>Each of {s['trials']} fitted trials left out in turn, the rest refitted "
            f"with the same options, the left-out trial predicted: z = (measured - "
            f"predicted) / sqrt(sigma<sup>2</sup> + std<sup>2</sup>). {s['values']} values, "
            f"rms z {num(s['rms_z'], 3)}, max |z| {num(s['max_abs_z'], 3)}, "
            f"<b>{s['beyond']} beyond {s['z_fail']:g}</b>.</p>")
    if s["failed_refits"]:
        text += ("<p class='bad'>Refits that failed (not predicted): "
                 + esc(", ".join(s["failed_refits"])) + "</p>")
    rows, classes = [], []
    for r in loo["predictions"]:
        rows.append({"left out": esc(r["trial"]),
                     "quantity": esc(quantity_label(r)),
                     "measured": num(r["measured"]), "sigma": num(r["sigma"], 3),
                     "predicted": num(r["predicted"]), "std": num(r["std"], 3),
                     "z": num(r["z"], 3)})
        classes.append("bad" if r["z"] is not None and abs(r["z"]) > s["z_fail"] else "")
    text += table(rows, ["left out", "quantity", "measured", "sigma", "predicted", "std",
                          "z"], classes)
    rows = [{"left out": esc(r["left_out"]), "success": esc(r.get("success")),
             "chi2": num(r.get("chi2")), "effective dof": num(r.get("dof_effective")),
             "start": esc(r.get("start", "")),
             "note": esc(r.get("error", ""))} for r in loo["refits"]]
    text += table(rows, ["left out", "success", "chi2", "effective dof", "start", "note"])
    return text


def _particulars_section(par):
    step = par["step_pct"]
    text = (f"<p>Each particular scaled by 1 &minus;/+ {step:g} % in a variant of the trial "
            f"file (ship, empirical estimates and targets in units of L rebuilt from it), "
            f"then refitted. A change larger than the nominal std means the assumption "
            f"matters more than the data's uncertainty.</p>")
    rows = [{"particular": esc(r["particular"] or "nominal"), "factor": num(r["factor"], 3),
             "success": esc(r.get("success")), "chi2": num(r.get("chi2")),
             "start": esc(r.get("start", "")),
             "note": esc(r.get("error", ""))} for r in par["runs"]]
    text += table(rows, ["particular", "factor", "success", "chi2", "start", "note"],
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
