"""The automated fit report: DIR/report.html (one self-contained file, figures embedded as
base64 PNG) and DIR/figures/*.png, rendered from a fit record (DIR/fit.json, or a FitResult's
to_json) and the `shipident.report_data.ReportData` computed from it (`shipident report DIR`).
Rendering only, no simulation (`shipident.report_data.prepare_report` runs them, here only
when write_report is given no data): this module the page and the record's sections,
`report_sections` those of the computed data, `report_figures` the figures, `report_html` the
HTML pieces.

Contents, in order: the verdict (`report_verdict`: acceptance, the trial file's targets, the
case changes' score, IMO, leave-one-out coverage, the bands, the notes of the fit, each once)
and the fit's summary; trials versus fit (residual = measured - fitted, in the unit, in sigma,
in per cent); the parameter table (prior, fitted value, 95 % interval, bounds, bound-limited
ones marked); correlation heatmap; identifiability; per-trial track and time histories of the
fitted model with its events and the measured values named; predictions of the fitted trials
and of every trial not fitted (off-design conditions, other cases, with each case's change
from the fitted case beside the file's), each with its parameter band and, where the
predictions carry it, its total band; the IMO MSC.137(76) criteria for the fitted model with
the standard's applicability; the studies present in DIR (`shipident study`: leave-one-trial-
out with its coverage and z figure, sensitivity to assumed particulars); provenance (dates,
versions, git commits, command, sources).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from . import __version__
from .acceptance import ACCEPTANCE, target_checks  # noqa: F401 (re-exported)
from .fitdir import commit_report, locked, write_fit_record
from .outputs import FIT_ID_KEY, source_commit, utc_now
from .report_figures import correlation_figure, embedded, png_data, residuals_figure
from .report_html import bounds_text, esc, img, num, percent, quantity_label, table, text_or
from .report_sections import run_sections, study_sections
from .report_verdict import verdict_html

if TYPE_CHECKING:  # annotations only: the renderer does not import the compute step
    from .report_data import ReportData

#: How the report names the solver that ran (fit.json solver.solver; records before it had
#: the solver in solver.method).
SOLVER_NAMES = {"ipopt": "IPOPT", "least_squares": "scipy least-squares",
                "gauss_newton": "condensed Gauss-Newton"}


def render_report(rec: dict, data: ReportData) -> tuple[str, dict[str, bytes]]:
    """The report of the fit record `rec` in memory: (HTML page, {figure name: PNG bytes}).

    Parameters
    ----------
    rec : dict
        The fit record: the fit.json dict, or a FitResult's ``to_json()``.
    data : ReportData
        What the report shows that needs computing (`shipident.report_data.prepare_report`).

    Returns
    -------
    (str, dict)
        The page (its meta ``shipident-fit-id`` is rec's fit_id) and the figures, each
        carrying the fit_id in its PNG text; nothing is written.
    """
    fit_id = rec.get("fit_id")
    figures = {}

    def embed(fig, name):
        """Render `fig` as figures/NAME and return it as an embedded image."""
        figures[name] = png_data(fig, fit_id)
        return img(embedded(name, figures[name]))

    free = rec.get("free", [])
    sections = [("Summary", _summary(rec, data)),
                ("Trials versus fit", _residuals(rec, embed)),
                ("Parameters", _parameters(rec))]
    corr = rec.get("correlation", {}).get("matrix")
    if corr and len(free) > 1:
        sections.append(("Correlation", embed(correlation_figure(corr, free), "correlation.png")))
    sections.append(("Identifiability", _identifiability(rec)))
    sections.extend(run_sections(rec, data, embed))
    sections.extend(study_sections(data, embed, rec))
    sections.append(("Provenance", _provenance(rec)))
    return _page(rec, sections), figures


def _prepare(rec, studies):
    # the compute step (simulations, trial file, studies) only when none is handed over
    from .report_data import prepare_report

    return prepare_report(rec, studies=studies)


def write_report(rec: dict, out_dir: str, data: ReportData | None = None) -> str:
    """Write report.html and figures/ for the fit record `rec` into out_dir.

    Parameters
    ----------
    rec : dict
        The fit record: the fit.json dict, or a FitResult's ``to_json()``.
    out_dir : str
        The directory to write into (created if absent, never its parents).
    data : ReportData, optional
        What the report shows that needs computing (`shipident.report_data.prepare_report`).
        By default it is computed here, from `rec` and the studies found in out_dir (a study
        of another fit is left out, and the report says so).

    Returns
    -------
    str
        The path of report.html. A simulation that failed is stated in the report, not
        hidden. The page and figures are rendered first, then written in the order of
        `shipident.fitdir.commit_report` (a report of another fit removed first, the page
        last), each file atomically.
    """
    if data is None:
        data = _prepare(rec, out_dir)
    html, figures = render_report(rec, data)
    with locked(out_dir):
        return commit_report(out_dir, rec.get("fit_id"), html, figures)


def write_fit_dir(rec: dict, out_dir: str,
                  data: ReportData | None = None) -> tuple[str, str, list[str]]:
    """Write a new fit's directory: fit.json, report.html and figures/, in the order of
    `shipident.fitdir` (render in memory; remove the old report and figures, set the old
    studies aside; replace fit.json; write the figures, report.html last).

    Parameters
    ----------
    rec : dict
        The new fit's record (a FitResult's ``to_json()``, with its fit_id).
    out_dir : str
        The fit directory (created if absent, never its parents).
    data : ReportData, optional
        The computed report data; by default computed here, with no studies (the studies
        in out_dir are of the previous fit).

    Returns
    -------
    (str, str, list of str)
        The paths of fit.json and report.html, and a note per study set aside.
    """
    if data is None:
        data = _prepare(rec, None)
    html, figures = render_report(rec, data)
    with locked(out_dir):  # another writer of out_dir waits: the sequences never interleave
        fit_path, notes = write_fit_record(rec, out_dir)
        return fit_path, commit_report(out_dir, rec.get("fit_id"), html, figures), notes


def _summary(rec, data):
    """The verdict (`shipident.report_verdict`), then the fit's particulars."""
    free = rec.get("free", [])
    verification = rec.get("verification", {})
    solver = rec.get("solver", {})
    dof = rec.get("dof_effective")
    chi2 = rec.get("chi2")
    summary = [
        ("trial set", esc(rec.get("trialset"))), ("ship", esc(rec.get("ship"))),
        ("case", text_or(rec.get("case"), "the ship has no cases")),
        ("free parameters", esc(", ".join(free))),
        ("data fitted", esc(len(rec.get("residuals", [])))),
        ("chi-square", num(chi2)), ("effective degrees of freedom", num(dof)),
        ("chi-square per effective dof", num(chi2 / dof) if chi2 is not None and dof else "n/a"),
    ]
    if rec.get("chi2_total") is not None:
        summary.append(("chi-square with the model error", num(rec["chi2_total"])))
    summary += [
        ("prior weight", num(rec.get("prior_weight"))),
        ("solver", esc(f"{solver.get('status')}, {solver.get('iterations')} "
                        f"{SOLVER_NAMES.get(solver.get('solver', solver.get('method')), 'solver')}"
                        + (f" ({solver['algorithm']})" if solver.get("algorithm") else "")
                        + " iterations"
                        + (f" and {solver['polish'].get('steps')} polish steps"
                           if isinstance(solver.get("polish"), dict) else "")
                        + f", {solver.get('wall_s', float('nan')):.2f} s")),
        ("verification", esc(f"largest relative difference NLP against simulator "
                              f"{verification.get('max_rel_diff', float('nan')):.3g}; "
                              f"tolerance {tolerance_text(verification.get('tolerance'))}; "
                              + ("agrees" if verification.get("ok") else "DISAGREES"))),
    ]
    return (verdict_html(rec, data, target_checks)
            + table([{"item": a, "value": b} for a, b in summary], ["item", "value"]))


def tolerance_text(tol: object) -> str:
    """The verification tolerance as words: ``{'rel': 0.002, 'sigma': 0.05}`` (a difference
    passes within the larger of the two) is "the larger of 0.2 % of the value and 0.05
    measurement sigma"; anything else as text."""
    if isinstance(tol, dict):
        words = {"rel": lambda v: f"{100 * v:g} % of the value",
                 "sigma": lambda v: f"{v:g} measurement sigma"}
        parts = [words[k](v) if k in words else f"{k} {v}" for k, v in tol.items()]
        return parts[0] if len(parts) == 1 else "the larger of " + " and ".join(parts)
    return "not recorded" if tol is None else esc(tol)


def _residuals(rec, embed):
    """Trials versus fit: each fitted value beside its measurement and its residual, measured -
    fitted throughout (in the unit, in sigma, in per cent of the measurement), and the chart."""
    res = rec.get("residuals", [])
    rows, classes = [], []
    for r in res:
        z = r.get("z")
        diff = r["measured"] - r["fitted"]
        rows.append({"trial": esc(r["trial"]),
                     "quantity": esc(quantity_label(r)),
                     "measured": num(r["measured"]), "fitted": num(r["fitted"]),
                     "sigma": num(r["sigma"], 3), "residual": num(diff, 4),
                     "residual / sigma": num(z, 3),
                     "residual / measured": percent(diff, r["measured"])})
        classes.append("bad" if z is not None and abs(z) > 3 else "")
    text = ("<p>Residual = measured - fitted, in the quantity's unit, in measurement sigma "
            "and in per cent of the measured value: a negative residual is a fitted value "
            "above the measurement.</p>"
            + table(rows, ["trial", "quantity", "measured", "fitted", "sigma", "residual",
                           "residual / sigma", "residual / measured"], classes))
    beyond = [r for r in res if r.get("z") is not None and abs(r["z"]) > 3]
    text += (f"<p class='bad'>{len(beyond)} residual(s) beyond 3 sigma.</p>" if beyond else
             "<p>No residual beyond 3 sigma.</p>")
    if res:
        text += embed(residuals_figure(res), "residuals.png")
    return text


def _parameters(rec):
    """The free parameters: prior, fitted value, std, 95 % interval, bounds."""
    params = rec.get("parameters", {})
    rows, classes = [], []
    for n in rec.get("free", []):
        d = params[n]
        sd = d.get("std")
        lo95 = hi95 = None
        if sd is not None:
            lo95, hi95 = d["value"] - 1.96 * sd, d["value"] + 1.96 * sd
        rows.append({"parameter": esc(n), "unit": esc(d.get("unit")),
                     "prior": f"{num(d['prior']['mean'])} &plusmn; {num(d['prior']['std'], 3)}",
                     "fitted": num(d["value"]),
                     "std": num(sd, 3) if sd is not None else "none (held at its bound)",
                     "95 % interval": f"[{num(lo95)}, {num(hi95)}]" if sd is not None else "",
                     "bounds": bounds_text(d.get("bounds")),
                     "note": "at a bound" if d.get("at_bound") else ""})
        classes.append("bad" if d.get("at_bound") else "")
    return table(rows, ["parameter", "unit", "prior", "fitted", "std", "95 % interval",
                         "bounds", "note"], classes)


def _identifiability(rec):
    """The whitened Jacobian's singular values and the parameters the data do not determine."""
    ident = rec.get("identifiability", {})
    und = ident.get("unidentifiable", [])
    sv = ident.get("singular_values", [])
    text = (f"<p>Singular values of the whitened data Jacobian ({esc(ident.get('units', ''))}): "
            f"{', '.join(num(s, 3) for s in sv)}. Threshold {num(ident.get('threshold'))}.</p>")
    text += ("<p class='bad'>Not determined by the data: " + esc(", ".join(und)) + "</p>" if und
             else "<p class='ok'>Every free parameter is determined by the data.</p>")
    return text


def _provenance(rec):
    """When and with what the fit was made and this report written, the command, the trial
    file, the fit's notes and the trial file's sources."""
    versions = rec.get("versions") or {}
    libraries = ", ".join(f"{k} {v}" for k, v in versions.items()
                          if k not in ("shipident", "git_commit"))
    prov = [("fit made", esc(rec.get("created") or "not recorded (the fit predates the date "
                                                     "stamp)")),
            ("fit made with", esc(_made_with(
                versions.get("shipident"), versions.get("git_commit"),
                "not known (not run from a git checkout)" if rec.get("created") else
                "not recorded (the fit predates the commit stamp)"))),
            ("libraries", esc(libraries or "not recorded")),
            ("report written", esc(f"{utc_now()} with "
                                   + _made_with(__version__, source_commit(),
                                                "not known (not run from a git checkout)"))),
            ("fit id", esc(rec.get("fit_id") or "not recorded")),
            ("command", esc(rec.get("command") or "not recorded")),
            ("trial file", esc(rec.get("trialset_file") or "not recorded")),
            ("notes", "<br>".join(esc(n) for n in rec.get("notes", [])) or "none")]
    sources = rec.get("sources") or {}
    prov += [(f"source {k}", esc(v)) for k, v in sources.items()]
    return table([{"item": a, "value": b} for a, b in prov], ["item", "value"])


def _made_with(version, commit, no_commit):
    """'shipident VERSION, git commit COMMIT', `no_commit` in place of a commit not known."""
    return f"shipident {version or 'version not recorded'}, git commit {commit or no_commit}"


def _page(rec, sections):
    """The HTML page of the (title, html) sections."""
    body = "".join(f"<h2>{esc(t)}</h2>{c}" for t, c in sections)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="{FIT_ID_KEY}" content="{esc(rec.get('fit_id') or '')}">
<title>shipident fit report: {esc(rec.get('trialset'))}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; max-width: 1100px; }}
table {{ border-collapse: collapse; margin: 0.5em 0 1em 0; font-size: 0.85em; }}
th, td {{ border: 1px solid #bbb; padding: 2px 6px; text-align: left; }}
tr.bad td {{ background: #fdd; }}
p.bad {{ color: #a00; font-weight: bold; }} p.ok {{ color: #070; }}
img {{ max-width: 100%; }}
</style>
<script>
// For automated checks: how many images decoded (naturalWidth > 0) once the page loaded.
window.addEventListener("load", function () {{
  var ok = 0;
  for (var i = 0; i < document.images.length; i++) {{
    if (document.images[i].complete && document.images[i].naturalWidth > 0) ok++;
  }}
  document.body.setAttribute("data-images-loaded", ok);
  document.body.setAttribute("data-images-total", document.images.length);
}});
</script></head><body>
<h1>Fit report: {esc(rec.get('trialset'))} ({esc(rec.get('ship'))})</h1>
{body}
</body></html>
"""

