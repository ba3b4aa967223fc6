"""The automated fit report: DIR/report.html (one self-contained file, figures embedded as
base64 PNG) and DIR/figures/*.png, built from DIR/fit.json alone (`shipident report DIR`).

Contents: verdict and solver summary; trial-versus-fit table with residuals in sigma; the
parameter table (prior, fitted value, 95 % interval, bound-limited ones marked); correlation
heatmap; identifiability; per-trial track and time histories of the fitted model with the
measured values marked; predictions of the fitted trials with +/- 1 sigma bands; predictions
of every trial not fitted (off-design conditions, other cases, with each case's change from the
fitted case beside the file's); the IMO MSC.137(76) criteria for the fitted model with the
standard's applicability; the studies present in DIR (`shipident study`: leave-one-trial-out,
sensitivity to assumed particulars); provenance.
"""

import base64
import html
import io
import json
import math
import os

import numpy as np

from .errors import ShipidentError, UserError

#: The usual acceptance of a least-squares fit, the data reproduced within their sigmas:
#: chi-square per effective dof at most 2 and no residual beyond 3 sigma. A trial file's
#: fit.targets (fit.json "targets") replace these and may add within_pct.
ACCEPTANCE = {"chi2_per_dof": 2.0, "max_abs_z": 3.0}
#: How the report names the solver that ran (FitResult.solver["method"]).
SOLVER_NAMES = {"ipopt": "IPOPT", "least_squares": "scipy least-squares"}


def target_checks(rec):
    """[(key, sentence, met)] for ACCEPTANCE with the trial file's targets over it (keys of
    shipident.trials.FIT_TARGETS), each sentence naming what misses; a trial file's own value
    is called its target, the default the acceptance."""
    own = rec.get("targets") or {}
    targets = dict(ACCEPTANCE, **own)
    res = [r for r in rec.get("residuals", []) if r.get("z") is not None]
    chi2, dof = rec.get("chi2"), rec.get("dof_effective")

    def bound(key):
        return f"{'target' if key in own else 'acceptance'} at most {targets[key]:g}"

    out = []
    if chi2 is not None and dof:
        val = chi2 / dof
        met = val <= targets["chi2_per_dof"]
        text = (f"Chi-square per effective dof {val:.3g} "
                f"({bound('chi2_per_dof')}: {'met' if met else 'MISSED'}).")
        out.append(("chi2_per_dof", text, met))
    if res:
        worst = max(abs(r["z"]) for r in res)
        beyond = [_label(r) for r in res if abs(r["z"]) > targets["max_abs_z"]]
        out.append(("max_abs_z", f"Largest residual {worst:.3g} sigma ({bound('max_abs_z')}: "
                    + ("met)." if not beyond else f"MISSED: {', '.join(beyond)})."), not beyond))
    if "within_pct" in targets:
        lim = targets["within_pct"]
        rel = [(r, 100.0 * (r["fitted"] - r["measured"]) / r["measured"])
               for r in rec.get("residuals", []) if r.get("measured")]
        miss = [f"{_label(r)} {d:+.1f} %" for r, d in rel if abs(d) > lim]
        text = (f"Every fitted value within {lim:g} % of its measurement (target): "
                + ("met." if not miss else f"MISSED ({', '.join(miss)})."))
        out.append(("within_pct", text, not miss))
    return out


def _label(r):
    return f"{r['trial']}:{r['quantity']}" + (f"[{r['index']}]" if r.get("index") else "")


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, fig_dir, name):
    plt = _plt()
    path = os.path.join(fig_dir, name)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    data = buf.getvalue()
    with open(path, "wb") as fh:
        fh.write(data)
    return name, base64.b64encode(data).decode("ascii")


def _esc(x):
    return html.escape(str(x))


def _num(x, digits=5):
    if x is None:
        return ""
    if isinstance(x, float):
        if not math.isfinite(x):
            return ""
        return f"{x:.{digits}g}"
    return _esc(x)


def _table(rows, cols, classes=None):
    head = "".join(f"<th>{_esc(c)}</th>" for c in cols)
    body = []
    for i, r in enumerate(rows):
        cls = f' class="{classes[i]}"' if classes and classes[i] else ""
        body.append(f"<tr{cls}>" + "".join(f"<td>{r.get(c, '')}</td>" for c in cols) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def write_report(rec, out_dir):
    """Write report.html and figures/ for the fit record `rec` (the fit.json dict) into
    out_dir. Returns the report path. Simulations the report needs (fitted trajectories,
    predictions, IMO manoeuvres) are re-run from the record; one that fails is stated in the
    report, not hidden."""
    plt = _plt()
    fig_dir = os.path.join(out_dir, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    figures = []
    sections = []
    free = rec.get("free", [])
    params = rec.get("parameters", {})
    success = bool(rec.get("solver", {}).get("success"))
    verification = rec.get("verification", {})
    solver = rec.get("solver", {})

    # -- verdict -------------------------------------------------------------------------------
    verdict = ("<p class='ok'>The fit converged and its re-simulation agrees with the NLP: "
               "success.</p>" if success else
               "<p class='bad'>This fit did NOT succeed: "
               + _esc(f"solver status {solver.get('status')}, verification "
                      f"{'ok' if verification.get('ok') else 'failed'}")
               + ". Do not use its values for predictions.</p>")
    from .identification.verification import sign_changes

    flipped = sign_changes(verification)
    if flipped:
        verdict += ("<p class='bad'>"
                    + _esc("Physically implausible: " + ", ".join(flipped) + " change sign "
                           "within the Froude numbers of the fitted trials (their speed "
                           "polynomials; see the notes). The fit reproduces the data with "
                           "derivatives no hull has there.") + "</p>")
    und = rec.get("identifiability", {}).get("unidentifiable", [])
    dof = rec.get("dof_effective")
    chi2 = rec.get("chi2")
    checks = target_checks(rec) if success else []
    for _, text, met in checks:
        verdict += f"<p class='{'ok' if met else 'bad'}'>" + _esc(text) + "</p>"
    if any(not met for key, _, met in checks if key in ACCEPTANCE):
        verdict += ("<p class='bad'>The model does not reproduce the data within their "
                    "sigmas, so its predictions carry a model error the bands below do not "
                    "contain.</p>")
    summary = [
        ("trial set", _esc(rec.get("trialset"))), ("ship", _esc(rec.get("ship"))),
        ("case", _esc(rec.get("case"))), ("free parameters", _esc(", ".join(free))),
        ("data fitted", _esc(len(rec.get("residuals", [])))),
        ("chi-square", _num(chi2)), ("effective degrees of freedom", _num(dof)),
        ("chi-square per effective dof", _num(chi2 / dof) if chi2 is not None and dof else "n/a"),
        ("prior weight", _num(rec.get("prior_weight"))),
        ("solver", _esc(f"{solver.get('status')}, {solver.get('iterations')} "
                        f"{SOLVER_NAMES.get(solver.get('method', 'ipopt'), 'solver')}"
                        + (f" ({solver['algorithm']})" if solver.get("algorithm") else "")
                        + " iterations"
                        + (f" and {solver['polish'].get('steps')} polish steps"
                           if isinstance(solver.get("polish"), dict) else "")
                        + f", {solver.get('wall_s', float('nan')):.2f} s")),
        ("verification", _esc(f"max relative difference NLP vs simulator "
                              f"{verification.get('max_rel_diff', float('nan')):.3g}; tolerance "
                              f"{verification.get('tolerance')}; ok = {verification.get('ok')}")),
    ]
    sections.append(("Summary", verdict + _table([{"item": a, "value": b} for a, b in summary],
                                                 ["item", "value"])))

    # -- residuals -----------------------------------------------------------------------------
    res = rec.get("residuals", [])
    rows, classes = [], []
    for r in res:
        z = r.get("z")
        rows.append({"trial": _esc(r["trial"]),
                     "quantity": _esc(r["quantity"] + (f"[{r['index']}]" if r.get("index") else "")),
                     "measured": _num(r["measured"]), "fitted": _num(r["fitted"]),
                     "sigma": _num(r["sigma"], 3), "residual / sigma": _num(z, 3),
                     "fitted - measured": (f"{100 * (r['fitted'] - r['measured']) / r['measured']:+.1f} %"
                                           if r.get("measured") else "")})
        classes.append("bad" if z is not None and abs(z) > 3 else "")
    text = _table(rows, ["trial", "quantity", "measured", "fitted", "sigma", "residual / sigma",
                         "fitted - measured"], classes)
    beyond = [r for r in res if r.get("z") is not None and abs(r["z"]) > 3]
    text += (f"<p class='bad'>{len(beyond)} residual(s) beyond 3 sigma.</p>" if beyond else
             "<p>No residual beyond 3 sigma.</p>")
    if res:
        fig, ax = plt.subplots(figsize=(9, 3.2))
        zs = [r["z"] for r in res]
        labels = [f"{r['trial']}:{r['quantity']}{'' if not r.get('index') else r['index']}" for r in res]
        ax.bar(range(len(zs)), zs, color=["tab:red" if abs(z) > 3 else "tab:blue" for z in zs])
        ax.axhline(3, color="k", lw=0.5, ls="--")
        ax.axhline(-3, color="k", lw=0.5, ls="--")
        ax.set_xticks(range(len(zs)))
        ax.set_xticklabels(labels, rotation=90, fontsize=6)
        ax.set_ylabel("(measured - fitted) / sigma")
        fig.tight_layout()
        figures.append(_save(fig, fig_dir, "residuals.png"))
        text += _img(figures[-1])
    sections.append(("Trials versus fit", text))

    # -- parameters ----------------------------------------------------------------------------
    rows, classes = [], []
    for n in free:
        d = params[n]
        sd = d.get("std")
        lo95 = hi95 = None
        if sd is not None:
            lo95, hi95 = d["value"] - 1.96 * sd, d["value"] + 1.96 * sd
        rows.append({"parameter": _esc(n), "unit": _esc(d.get("unit")),
                     "prior": f"{_num(d['prior']['mean'])} &plusmn; {_num(d['prior']['std'], 3)}",
                     "fitted": _num(d["value"]), "std": _num(sd, 3) if sd is not None else "(at bound)",
                     "95 % interval": f"[{_num(lo95)}, {_num(hi95)}]" if sd is not None else "",
                     "bounds": _esc(d.get("bounds")),
                     "note": "at a bound" if d.get("at_bound") else ""})
        classes.append("bad" if d.get("at_bound") else "")
    sections.append(("Parameters", _table(rows, ["parameter", "unit", "prior", "fitted", "std",
                                                 "95 % interval", "bounds", "note"], classes)))

    # -- correlation -----------------------------------------------------------------------------
    corr = rec.get("correlation", {}).get("matrix")
    if corr and len(free) > 1:
        C = np.array(corr, dtype=float)
        fig, ax = plt.subplots(figsize=(1.0 + 0.6 * len(free), 0.8 + 0.6 * len(free)))
        im = ax.imshow(C, vmin=-1, vmax=1, cmap="RdBu_r")
        ax.set_xticks(range(len(free)))
        ax.set_yticks(range(len(free)))
        ax.set_xticklabels(free, rotation=90, fontsize=8)
        ax.set_yticklabels(free, fontsize=8)
        for i in range(len(free)):
            for j in range(len(free)):
                ax.text(j, i, f"{C[i, j]:.2f}", ha="center", va="center", fontsize=6)
        fig.colorbar(im, ax=ax, shrink=0.8)
        ax.set_title("correlation", fontsize=9)
        fig.tight_layout()
        figures.append(_save(fig, fig_dir, "correlation.png"))
        sections.append(("Correlation", _img(figures[-1])))

    # -- identifiability ---------------------------------------------------------------------
    ident = rec.get("identifiability", {})
    sv = ident.get("singular_values", [])
    text = (f"<p>Singular values of the whitened data Jacobian ({_esc(ident.get('units', ''))}): "
            f"{', '.join(_num(s, 3) for s in sv)}. Threshold {_num(ident.get('threshold'))}.</p>")
    text += ("<p class='bad'>Not determined by the data: " + _esc(", ".join(und)) + "</p>" if und
             else "<p class='ok'>Every free parameter is determined by the data.</p>")
    sections.append(("Identifiability", text))

    # -- simulations with the fitted model ------------------------------------------------------
    sim_text, pred_rows, imo_text = _simulated_sections(rec, fig_dir, figures)
    sections.append(("Fitted trials: trajectories and time histories", sim_text))
    sections.append(("Predictions of the fitted trials (+/- 1 sigma)", pred_rows))
    sections.append(("IMO MSC.137(76) criteria for the fitted model", imo_text))
    sections.extend(_study_sections(out_dir))

    # -- provenance ---------------------------------------------------------------------------
    prov = [("command", _esc(rec.get("command", ""))), ("trial file", _esc(rec.get("trialset_file", ""))),
            ("versions", _esc(json.dumps(rec.get("versions", {})))),
            ("notes", "<br>".join(_esc(n) for n in rec.get("notes", [])))]
    sources = rec.get("sources") or {}
    prov += [(f"source {k}", _esc(v)) for k, v in sources.items()]
    sections.append(("Provenance", _table([{"item": a, "value": b} for a, b in prov],
                                          ["item", "value"])))

    body = "".join(f"<h2>{_esc(t)}</h2>{c}" for t, c in sections)
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>shipident fit report: {_esc(rec.get('trialset'))}</title>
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
<h1>Fit report: {_esc(rec.get('trialset'))} ({_esc(rec.get('ship'))})</h1>
{body}
</body></html>
"""
    path = os.path.join(out_dir, "report.html")
    with open(path + ".part", "w", encoding="utf-8") as fh:
        fh.write(page)
    os.replace(path + ".part", path)
    return path


def _img(fig):
    name, b64 = fig
    return f'<p><img alt="{_esc(name)}" src="data:image/png;base64,{b64}"></p>'


def _study_sections(out_dir):
    """Sections for the studies found in out_dir (`shipident study`): leave-one-out and
    particulars sensitivity; a study not run, or unreadable, says so in its section."""
    from .studies import LOO_FILE, PARTICULARS_FILE, read_studies

    studies = read_studies(out_dir)
    out = []
    for title, name, command, render in (
            ("Leave-one-trial-out", LOO_FILE, "shipident study loo", _loo_section),
            ("Sensitivity to assumed particulars", PARTICULARS_FILE,
             "shipident study particulars", _particulars_section)):
        rec = studies.get(name)
        if rec is None:
            text = f"<p>Not run (<code>{command}</code>).</p>"
        elif "error" in rec:
            text = f"<p class='bad'>{_esc(rec['error'])}</p>"
        else:
            text = render(rec)
        out.append((title, text))
    return out


def _loo_section(loo):
    s = loo["summary"]
    text = (f"<p>Each of {s['trials']} fitted trials left out in turn, the rest refitted "
            f"with the same options, the left-out trial predicted: z = (measured - "
            f"predicted) / sqrt(sigma<sup>2</sup> + std<sup>2</sup>). {s['values']} values, "
            f"rms z {_num(s['rms_z'], 3)}, max |z| {_num(s['max_abs_z'], 3)}, "
            f"<b>{s['beyond']} beyond {s['z_fail']:g}</b>.</p>")
    if s["failed_refits"]:
        text += ("<p class='bad'>Refits that failed (not predicted): "
                 + _esc(", ".join(s["failed_refits"])) + "</p>")
    rows, classes = [], []
    for r in loo["predictions"]:
        rows.append({"left out": _esc(r["trial"]),
                     "quantity": _esc(r["quantity"] + (f"[{r['index']}]" if r.get("index") else "")),
                     "measured": _num(r["measured"]), "sigma": _num(r["sigma"], 3),
                     "predicted": _num(r["predicted"]), "std": _num(r["std"], 3),
                     "z": _num(r["z"], 3)})
        classes.append("bad" if r["z"] is not None and abs(r["z"]) > s["z_fail"] else "")
    text += _table(rows, ["left out", "quantity", "measured", "sigma", "predicted", "std",
                          "z"], classes)
    rows = [{"left out": _esc(r["left_out"]), "success": _esc(r.get("success")),
             "chi2": _num(r.get("chi2")), "effective dof": _num(r.get("dof_effective")),
             "start": _esc(r.get("start", "")),
             "note": _esc(r.get("error", ""))} for r in loo["refits"]]
    text += _table(rows, ["left out", "success", "chi2", "effective dof", "start", "note"])
    return text


def _particulars_section(par):
    step = par["step_pct"]
    text = (f"<p>Each particular scaled by 1 &minus;/+ {step:g} % in a variant of the trial "
            f"file (ship, empirical estimates and targets in units of L rebuilt from it), "
            f"then refitted. A change larger than the nominal std means the assumption "
            f"matters more than the data's uncertainty.</p>")
    rows = [{"particular": _esc(r["particular"] or "nominal"), "factor": _num(r["factor"], 3),
             "success": _esc(r.get("success")), "chi2": _num(r.get("chi2")),
             "start": _esc(r.get("start", "")),
             "note": _esc(r.get("error", ""))} for r in par["runs"]]
    text += _table(rows, ["particular", "factor", "success", "chi2", "start", "note"],
                   ["" if r.get("success") else "bad" for r in par["runs"]])

    def pct(x):
        return "" if x is None else f"{100 * x:+.1f} %"

    rows = [{"particular": _esc(c["particular"]), "parameter": _esc(c["parameter"]),
             "nominal": _num(c["nominal"]), "nominal std": _num(c["nominal_std"], 3),
             f"-{step:g} %": pct(c["minus_rel"]), f"+{step:g} %": pct(c["plus_rel"]),
             "-step / std": _num(c["minus_sigmas"], 3), "+step / std": _num(c["plus_sigmas"], 3)}
            for c in par["changes"]]
    classes = ["bad" if any(c[k] is not None and abs(c[k]) > 1 for k in ("minus_sigmas", "plus_sigmas"))
               else "" for c in par["changes"]]
    text += _table(rows, ["particular", "parameter", "nominal", "nominal std", f"-{step:g} %",
                          f"+{step:g} %", "-step / std", "+step / std"], classes)
    return text


def _offdesign(ts, rec, model, fitted_ids):
    """Every trial of the set the fit did not use (other cases, other kinds of record, trials
    with nothing measured: the off-design cases), predicted with +/- 1 sigma; then, for a set
    with cases, each case's change from the fitted case beside the file's."""
    from .conditions import conditions_to_json
    from .predict import FittedModel

    models = {model.case: model}
    rows, classes, preds = [], [], {}
    for t in ts.trials:
        if t.id in fitted_ids:
            continue
        try:
            if t.case not in models:
                models[t.case] = FittedModel(rec, case=t.case)
            metrics, nominal = models[t.case].predict(t.spec, t.conditions)
        except ShipidentError as exc:
            rows.append({"trial": _esc(t.id), "case": _esc(t.case), "manoeuvre": _esc(t.manoeuvre),
                         "quantity": "", "predicted": "FAILED", "note": _esc(exc)})
            classes.append("bad")
            continue
        preds[t.id] = metrics
        cond = ", ".join(f"{k}={v}" for k, v in conditions_to_json(t.conditions).items())
        notes = "; ".join(nominal.notes)
        for name, (v, sd) in metrics.items():
            vals = v if isinstance(v, list) else [v]
            sds = sd if isinstance(sd, list) else [sd]
            for k, (a, b) in enumerate(zip(vals, sds), 1):
                meas = [q for q in t.measured if q.quantity == name and (q.index or 1) == k]
                rows.append({"trial": _esc(t.id), "case": _esc(t.case),
                             "manoeuvre": _esc(f"{t.manoeuvre} {cond}".strip()),
                             "quantity": _esc(name + (f"[{k}]" if isinstance(v, list) else "")),
                             "predicted": _num(a), "std": _num(b, 3),
                             "band": f"[{_num(a - b)}, {_num(a + b)}]" if b is not None else "",
                             "file": "<br>".join(f"{_num(q.target)} ({_esc(q.kind)})" for q in meas),
                             "model - file": "<br>".join(
                                 f"{100 * (a - q.target) / q.target:+.1f} %" for q in meas if q.target),
                             "note": _esc(notes)})
                classes.append("")
    if not rows:
        return "<p>Every trial of the set was fitted: no off-design predictions.</p>"
    text = ("<h3>Trials not fitted (off-design, other cases, other kinds of record)</h3>"
            "<p>Predicted with the fitted model; for another case each fitted value is carried "
            "over as its ratio to the fitted case's prior. Values in the file are shown with "
            "their kind; a note flags a model outside its range.</p>"
            + _table(rows, ["trial", "case", "manoeuvre", "quantity", "predicted", "std", "band",
                            "file", "model - file", "note"], classes))
    return text + _case_changes(ts, rec, preds)


def _case_changes(ts, rec, preds):
    """Each other case's change from the fitted case, model beside file (HERSO's retrofits:
    seed 002 Tables 3-4), scored as `shipident.compare.case_changes` defines."""
    from .compare import (
        CHANGE_SCORED,
        CHANGE_SIGNIFICANT,
        CHANGE_TOLERANCE,
        case_changes,
    )

    changes = case_changes(ts, rec, preds)
    if not changes:
        return ""
    rows = [{"case": _esc(c["case"]), "trial": _esc(c["trial"]), "quantity": _esc(c["quantity"]),
             "file change": f"{100 * c['file_change']:+.1f} %",
             "model change": f"{100 * c['model_change']:+.1f} %",
             "target": "" if c["met"] is None else ("met" if c["met"] else "MISSED")}
            for c in changes]
    scored = [c for c in changes if c["met"] is not None]
    met = sum(c["met"] for c in scored)
    return (f"<h3>Changes from case {_esc(rec.get('case'))}</h3><p>Model change = predicted in "
            f"the case over fitted in case {_esc(rec.get('case'))}; file change likewise from "
            f"the trial file. A file change beyond {100 * CHANGE_SIGNIFICANT:g} % in "
            f"{_esc(', '.join(CHANGE_SCORED))} is met when the model has its sign and is "
            f"within +/-{100 * CHANGE_TOLERANCE:g} % of its size: "
            f"<b>{met} of {len(scored)} met</b>.</p>"
            + _table(rows, ["case", "trial", "quantity", "file change", "model change", "target"],
                     ["bad" if c["met"] is False else "" for c in changes]))


def _simulated_sections(rec, fig_dir, figures):
    """Trajectory figures, prediction table and IMO table from the fitted model."""
    from .imo import applicability, imo_criteria
    from .plots import plot_simulation
    from .predict import FittedModel
    from .simulation import simulate
    from .trials import load_trialset

    try:
        ts = load_trialset(rec.get("trialset_file") or rec["trialset"])
    except ShipidentError as exc:
        msg = f"<p class='bad'>Cannot re-simulate: {_esc(exc)}</p>"
        return msg, msg, msg
    model, err = None, "the fit did not succeed"
    if rec.get("solver", {}).get("success"):
        try:
            model = FittedModel(rec)
        except ShipidentError as exc:
            err = str(exc)
    if model is None:
        msg = f"<p class='bad'>No simulations with the fitted model: {_esc(err)}.</p>"
        return msg, msg, msg
    fitted_ids = {r["trial"] for r in rec.get("residuals", [])}
    sim_parts, pred_rows = [], []
    for t in ts.trials:
        if t.id not in fitted_ids:
            continue
        try:
            metrics, nominal = model.predict(t.spec, t.conditions)
        except ShipidentError as exc:
            sim_parts.append(f"<p class='bad'>{_esc(t.id)}: {_esc(exc)}</p>")
            continue
        measured = [(q.quantity + (f"[{q.index}]" if q.index else ""), q.target) for q in t.measured]
        fig = plot_simulation(nominal, None, measured=measured)
        figures.append(_save(fig, fig_dir, f"trial_{t.id}.png"))
        sim_parts.append(f"<h3>{_esc(t.id)}: {_esc(t.manoeuvre)}</h3>" + _img(figures[-1]))
        for name, (v, sd) in metrics.items():
            vals = v if isinstance(v, list) else [v]
            sds = sd if isinstance(sd, list) else [sd]
            for k, (a, b) in enumerate(zip(vals, sds), 1):
                meas = next((q.target for q in t.measured if q.quantity == name and
                             (q.index or 1) == k), None)
                pred_rows.append({"trial": _esc(t.id), "quantity": _esc(name + (f"[{k}]" if isinstance(v, list) else "")),
                                  "predicted": _num(a), "std": _num(b, 3),
                                  "band": f"[{_num(a - b)}, {_num(a + b)}]" if b is not None else "",
                                  "measured": _num(meas)})
    pred = _table(pred_rows, ["trial", "quantity", "predicted", "std", "band", "measured"])
    pred += _offdesign(ts, rec, model, fitted_ids)
    # IMO: the standard's manoeuvres at the service speed
    ship = model.ship
    fitted_ship = model._ship(model.values)
    app = applicability(ship.L, high_speed_craft=False)
    metrics_by = {}
    notes = []
    for spec in ("turn:35", "turn:-35", "zigzag:10/10", "zigzag:20/20", "crashstop"):
        try:
            metrics_by[spec] = simulate(fitted_ship, spec).metrics  # nominal values only
        except ShipidentError as exc:
            notes.append(f"{spec}: {exc}")
    try:
        rows = imo_criteria(ship.L, ship.U_service, metrics_by)
    except (ShipidentError, UserError) as exc:
        rows = []
        notes.append(str(exc))
    imo_rows = [{"criterion": _esc(r["criterion"]), "spec": _esc(r["spec"]),
                 "value": _num(r["value"]), "limit": _num(r["limit"]), "unit": _esc(r["unit"]),
                 "margin": _num(r["margin"]), "passed": "yes" if r["passed"] else "NO",
                 "note": _esc(r.get("note", ""))} for r in rows]
    imo = (f"<p>Applicability: {_esc(app.get('reason'))} "
           f"(applies: {_esc(app.get('applies'))}). Test speed: the ship's service speed "
           f"{ship.U_service:.3g} m/s.</p>"
           + _table(imo_rows, ["criterion", "spec", "value", "limit", "unit", "margin", "passed", "note"])
           + "".join(f"<p class='bad'>{_esc(n)}</p>" for n in notes))
    return "".join(sim_parts), pred, imo
