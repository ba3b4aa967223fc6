"""The fit report's verdict: one table, first on the page, of everything the trial file asks
and every note of the fit, each stated once. Rendering only (a fit record and its
`shipident.report_data.ReportData`).

Its rows: the solve and its verification; the acceptance (the record's own ``acceptance`` when
it has one, else the report's judgement handed in); the changes between the trial file's cases
(`shipident.compare.case_changes`, scored as the report's case-change table scores them); the
IMO MSC.137(76) criteria; the leave-one-out coverage; the model error behind the prediction
bands; and the notes of the fit: derivatives whose speed factor changes sign, parameters on a
bound or not determined by the data, predictions outside the fitted trials' speeds or steering
angles.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from .report_html import esc, num, table

if TYPE_CHECKING:  # annotations only: rendering does not import the compute step
    from .report_data import ReportData

#: What a verdict row's status shows and the CSS class of its row.
STATUS = {"met": ("met", ""), "missed": ("MISSED", "bad"), "note": ("note", "bad"),
          "info": ("for information", ""), "na": ("does not apply", "")}


def acceptance_of(rec: dict, judge: Callable[[dict], list]) -> tuple[dict, list[str], bool]:
    """The fit's acceptance: the record's own (fit.json ``acceptance``), else `judge`'s.

    Parameters
    ----------
    rec : dict
        The fit record.
    judge : callable
        judge(rec) -> [(key, sentence, met)]: the report's judgement of a record without an
        ``acceptance`` (`shipident.report.target_checks`).

    Returns
    -------
    (dict, list of str, bool)
        ``{met, missed: [{what, value, limit, text}]}`` (the contract's shape), the sentences
        to show (each check's for the report's judgement; the missed ones' for the record's)
        and whether it is the record's own.
    """
    own = rec.get("acceptance")
    if isinstance(own, dict) and "met" in own:
        missed = [m for m in own.get("missed") or [] if isinstance(m, dict)]
        texts = [m.get("text") or _missed_text(m) for m in missed]
        return {"met": bool(own["met"]), "missed": missed}, texts, True
    checks = judge(rec)
    missed = [{"what": key, "value": None, "limit": None, "text": text}
              for key, text, met in checks if not met]
    return {"met": not missed, "missed": missed}, [text for _, text, _ in checks], False


def _missed_text(m):
    return f"{m.get('what')}: {num(m.get('value'), 3)} against {num(m.get('limit'), 3)}"


def case_score(data: ReportData) -> tuple[int, int, list[dict]]:
    """(met, scored, the missed ones) of the case changes of `data` (`data.case_changes`)."""
    scored = [c for c in data.case_changes if c["met"] is not None]
    return (sum(bool(c["met"]) for c in scored), len(scored),
            [c for c in scored if not c["met"]])


def verdict_rows(rec: dict, data: ReportData, judge: Callable[[dict], list]) -> list[tuple]:
    """The verdict's rows: [(check, status, detail HTML)], status a key of STATUS.

    Parameters
    ----------
    rec : dict
        The fit record.
    data : ReportData
        The report's computed data (runs, case changes, IMO rows, studies).
    judge : callable
        The report's acceptance judgement for a record without its own (`acceptance_of`).

    Returns
    -------
    list of (str, str, str)
    """
    rows = []
    solver = rec.get("solver") or {}
    verification = rec.get("verification") or {}
    success = bool(solver.get("success"))
    if success:
        rows.append(("solve", "met", "The solver converged and the re-simulation agrees with "
                     "the NLP within its tolerance."))
    else:
        rows.append(("solve", "missed", "This fit did NOT succeed: " + esc(
            f"solver status {solver.get('status')}, verification "
            f"{'ok' if verification.get('ok') else 'failed'}")
            + ". Do not use its values for predictions."))
    if success:
        rows.extend(_acceptance_rows(rec, judge))
    rows.extend(_case_rows(rec, data))
    rows.extend(_imo_rows(data))
    rows.extend(_loo_rows(data))
    rows.append(_model_error_row(rec, data))
    rows.extend(_note_rows(rec, data))
    return rows


def _acceptance_rows(rec, judge):
    acc, texts, own = acceptance_of(rec, judge)
    chi2, dof = rec.get("chi2"), rec.get("dof_effective")
    res = [r for r in rec.get("residuals", []) if r.get("z") is not None]
    if own:
        stats = []
        if chi2 is not None and dof:
            stats.append(f"chi-square per effective dof {chi2 / dof:.3g}")
        if res:
            stats.append(f"largest residual {max(abs(r['z']) for r in res):.3g} sigma")
        detail = ("Judged with the measurement sigma alone (fit.json acceptance)"
                  + (": " + "; ".join(stats) if stats else "") + ".")
        if texts:
            detail += " MISSED: " + "; ".join(texts) + "."
        out = [("acceptance", "met" if acc["met"] else "missed", esc(detail))]
    else:
        out = [("acceptance", "missed" if any(t == m["text"] for m in acc["missed"]) else "met",
                esc(t)) for t in texts]
    if not acc["met"]:
        out.append(("model error", "note", "The model does not reproduce the data within their "
                    "sigmas, so its predictions carry a model error that parameter-only bands "
                    "do not contain."))
    return out


def _case_rows(rec, data):
    met, scored, missed = case_score(data)
    if not scored:
        return []
    fitted = esc(rec.get("case"))
    detail = (f"<b>{met} of {scored} met</b>. The other cases predicted from the case "
              f"{fitted} fit; a change is scored where the trial file's change from case "
              f"{fitted} exceeds {100 * data.change_significant:g} % in "
              f"{esc(', '.join(data.change_scored))}, and met when the model's change has its "
              f"sign and lies within +/-{100 * data.change_tolerance:g} % of it (the table "
              f"under Predictions).")
    if missed:
        detail += " MISSED: " + esc("; ".join(
            f"case {c['case']} {c['quantity']} (file {100 * c['file_change']:+.1f} %, model "
            f"{100 * c['model_change']:+.1f} %)" for c in missed)) + "."
    return [(f"changes between cases ({met} of {scored} met)", "met" if not missed else "missed",
             detail)]


def _imo_rows(data):
    imo = data.imo
    if imo is None or not imo.rows:
        return []
    app = imo.applicability
    within = sum(r["passed"] for r in imo.rows)
    if not app.get("applies"):
        return [("IMO MSC.137(76)", "na", esc(f"{app.get('reason')}; for information the "
                                              f"model is within {within} of {len(imo.rows)} "
                                              f"limits."))]
    failed = [f"{r['criterion']} ({r['spec']})" for r in imo.rows if not r["passed"]]
    detail = f"{within} of {len(imo.rows)} criteria passed at the service speed"
    if failed:
        detail += "; failed: " + ", ".join(failed)
    return [("IMO MSC.137(76)", "missed" if failed else "met", esc(detail + "."))]


def _loo_rows(data):
    loo = data.loo
    if not loo or "error" in loo:
        return []
    cov = loo.get("coverage")
    if not cov:
        s = loo.get("summary", {})
        return [("leave-one-out", "info", esc(
            f"{s.get('beyond')} of {s.get('values')} left-out values beyond "
            f"{s.get('z_fail', 3):g} sigma; this loo.json predates the coverage estimate "
            f"(rerun shipident study loo)."))]
    return [("leave-one-out", "info", esc(
        f"Of {cov['n']} left-out values, {100 * cov['within_1sigma']:.0f} % within 1 total "
        f"sigma (68 % if the bands are right) and {100 * cov['within_2sigma']:.0f} % within 2 "
        f"(95 %)."))]


def model_error_text(rec: dict, total: bool) -> str:
    """One sentence on the bands the report shows: with the record's model_error, what it is
    per family (and whether the predictions carry it: `total`); without it, that the bands
    are parameter-only."""
    me = rec.get("model_error")
    if not me:
        return ("This fit predates the model-error estimate: its bands are parameter-only "
                "(the covariance of the fitted parameters), narrower than the model's real "
                "error.")
    parts = []
    for fam, d in me.items():
        if not isinstance(d, dict):
            continue
        sd, unit = d.get("std"), d.get("unit")
        if not isinstance(sd, int | float):
            parts.append(f"{fam}: none fitted")
            continue
        pred = d.get("std_predictive")
        value = _std_text(sd, unit) + (f", predictive {_std_text(pred, unit)}"
                                       if isinstance(pred, int | float) else "")
        parts.append(f"{fam} {value} ({d.get('n_values')} values)")
    text = "Model error per family (fit.json model_error): " + ", ".join(parts) + ". "
    text += ("Each prediction shows its parameter band and its total band (parameters and "
             "model error)." if total else "These predictions carry no model-error part: "
             "their bands are parameter-only.")
    chi2_total = rec.get("chi2_total")
    if isinstance(chi2_total, int | float):
        text += f" Chi-square with the model error: {chi2_total:.4g}."
    return text


def _std_text(sd, unit):
    return f"{100 * sd:.3g} %" if unit == "rel" else f"{sd:.3g} {unit}"


def has_total(data: ReportData) -> bool:
    """Whether any prediction of `data` carries a total std (parameters and model error)."""
    return any(p.std is not None for t in data.fitted + data.offdesign for p in t.values)


def _model_error_row(rec, data):
    total = has_total(data)
    return ("prediction bands", "info" if rec.get("model_error") and total else "note",
            esc(model_error_text(rec, total)))


def _note_rows(rec, data):
    out = []
    if data.sign_changes:
        out.append(("physically implausible", "note", esc(
            "Physically implausible: " + ", ".join(data.sign_changes) + " change sign within "
            "the Froude numbers of the fitted trials (their speed polynomials). The fit "
            "reproduces the data with derivatives no hull has there; every prediction "
            "carries this note.")))
    params = rec.get("parameters", {})
    bound = [n for n in rec.get("free", []) if params.get(n, {}).get("at_bound")]
    if bound:
        out.append(("bound-limited", "note", esc(
            ", ".join(bound) + " sit on a bound: held there, without a std, so the bands "
            "leave their uncertainty out.")))
    und = (rec.get("identifiability") or {}).get("unidentifiable") or []
    if und:
        out.append(("not determined", "note", esc(
            ", ".join(und) + " not determined by the data (their prior decides them).")))
    if data.outside:
        out.append(("outside the fitted trials", "note", esc(
            f"{len(data.outside)} prediction(s) outside the fitted trials' speeds "
            f"{_span(data.speed_range, 'm/s')} or steering angles "
            f"{_span(data.rudder_range, 'deg')}: ") + "<br>".join(esc(n) for n in data.outside)))
    return out


def _span(r, unit):
    return "" if r is None else f"({r[0]:.3g} to {r[1]:.3g} {unit})"


def verdict_html(rec: dict, data: ReportData, judge: Callable[[dict], list]) -> str:
    """The verdict: a headline sentence and the table of `verdict_rows`."""
    rows = verdict_rows(rec, data, judge)
    missed = [c for c, s, _ in rows if s == "missed"]
    notes = [c for c, s, _ in rows if s == "note"]
    if missed:
        head = ("<p class='bad'>Verdict: NOT every target is met (missed: "
                + esc(", ".join(dict.fromkeys(missed))) + ").</p>")
    else:
        head = ("<p class='ok'>Verdict: every target is met (the solve, the acceptance or "
                "the trial file's targets, and its case changes where it has them).</p>")
    if notes:
        head += ("<p class='bad'>Notes of the fit, each stated once below and holding for "
                 "every prediction of the report: " + esc(", ".join(dict.fromkeys(notes)))
                 + ".</p>")
    cells = [{"check": esc(c), "verdict": STATUS[s][0], "detail": d} for c, s, d in rows]
    return head + table(cells, ["check", "verdict", "detail"], [STATUS[s][1] for _, s, _ in rows])
