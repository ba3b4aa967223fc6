"""Studies built on fits: leave-one-trial-out cross-validation, and the sensitivity of the
fitted values to assumed particulars.

Leave-one-out answers "does the model predict a trial it was not fitted to?": each fitted trial
is dropped in turn, the rest refitted with the same options, and the dropped trial predicted
with the refit's +/- 1 sigma. Its score is z = (measured - predicted) / sqrt(sigma^2 + std^2),
sigma the measurement's and std the prediction's total (parameters and the refit's model
error); |z| > 3 is a failed prediction. Its coverage (loo.json `coverage`) is the fraction of
left-out values within 1 and 2 of that combined sigma (`coverage_parameters` in the summary:
the same with the parameters' band alone).

The particulars study answers "how much do the fitted values depend on what we assumed?" (seed
000 gives no particulars for its catamaran, so its length and displacement are assumptions):
each named particular is scaled by 1 -/+ step in a variant of the trial file, the ship rebuilt
from the variant (so every empirical estimate, the mass and the targets given in units of L
follow), and the fit repeated. A case's own change of a particular (HERSO's lengthened case)
is not scaled: the study varies the base particular.

Both write JSON into a fit directory (`loo.json`, `particulars.json`) which `shipident
report DIR` adds to the report.
"""

import copy
import json
import os
import tempfile

import numpy as np
import yaml

from .errors import ShipidentError, UserError
from .fitdir import (
    BOOTSTRAP_FILE,
    LOO_FILE,
    PARTICULARS_FILE,
    STUDY_FILES,
    fit_id_in,
    foreign_study,
)
from .identification.data import fit_selection
from .identification.fitting import fit
from .jsonio import write_atomic
from .outputs import write_with
from .parallel import Cluster
from .predict import FittedModel
from .progress import current as current_reporter
from .ships import build_ship_from, ship_for
from .trials import load_trialset

Z_FAIL = 3.0  # |z| beyond which a left-out trial counts as not predicted


def _fit(trialset, options, **extra):
    return fit(trialset, **{**options, **extra})


# A study's refit starts from the prior, as `shipident fit` does, and where that does not
# succeed, again from the nominal fit's values. A refit is a perturbation of the nominal
# problem (one trial fewer, a particular 10 % off), and its minimum is sought from the nominal
# minimum as well: the catamaran's nine-parameter NLP from the prior start found no feasible
# point in 5 of 8 such refits. The refits run as tasks (`shipident.parallel.Cluster`): all
# from the prior first, then those that did not succeed from the nominal fit, which is made
# only if one needs it; the second attempt's error is the refit's error.

def _attempt(trialset, options, start, **extra):
    """(result, why): the fit, and why it is to be repeated from the nominal fit (None: it
    stands; a fit from `start` always stands, its error propagates)."""
    if start is not None:
        return _fit(trialset, options, start=start, **extra), None
    try:
        res = _fit(trialset, options, **extra)
    except ShipidentError as exc:
        return None, str(exc)
    return res, (None if res.success else "not successful")


def _no_nominal(why):
    return (f"refit from the prior start failed ({why}) and there is no successful nominal "
            "fit to start from")


def _nominal_values(trialset, options):
    """The values of the fit of all the trials (None when it fails or does not succeed)."""
    current_reporter().stage("nominal fit (a refit's start)")
    try:
        res = _fit(trialset, options)
    except ShipidentError:
        return None
    return res.values() if res.success else None


def _start_text(why):
    return "prior" if why is None else f"nominal fit (from the prior start: {why})"


def _two_starts(cluster, task, items, nominal):
    """Run ``task(*item, None, None)`` for each item; those that return a reason to retry
    (their last element) again as ``task(*item, start, why)`` from `nominal()`'s values, or
    marked failed by ``task(*item, False, why)`` when there are none; `nominal` is given
    the first round's results. Results in order."""
    out = cluster.map(task, [(*it, None, None) for it in items], per_task=1, what="refits")
    retry = [k for k, res in enumerate(out) if res[-1] is not None]
    if retry:
        start = nominal(out)
        again = cluster.map(task, [(*items[k], start if start is not None else False,
                                    out[k][-1]) for k in retry], per_task=1,
                            what="refits from the nominal fit")
        for k, res in zip(retry, again):
            out[k] = res
    return out


def warm_ship(path, case):
    """Build the ship of the trial file `path` in this (worker) process (`Cluster.prepare`):
    the refits that follow find it in `shipident.ships`' cache."""
    ship_for(load_trialset(path), case)


def fitted_trials(trialset, case=None, kinds=None, only=None, exclude=None):
    """Ids of the trials a fit with these options uses (those with fittable data), in file
    order."""
    trials, _, _ = fit_selection(load_trialset(trialset), case, only, exclude, kinds)
    return [t.id for t in trials]


def _loo_one(trialset, options, exclude, tid, start, why):
    """The refit without trial `tid` and its prediction of it (a task of `leave_one_out`):
    (entry, rows, retry); start None: from the prior (retry says why it is to be repeated),
    False: no nominal fit to repeat it from, else from these values."""
    entry = {"left_out": tid}
    if start is False:
        entry.update(success=False, error=_no_nominal(why))
        return entry, [], None
    try:
        res, retry = _attempt(trialset, options, start or None,
                              exclude=list(exclude or ()) + [tid])
    except ShipidentError as exc:
        entry.update(success=False, error=str(exc))
        return entry, [], None
    if retry is not None:
        return entry, [], retry
    entry["start"] = _start_text(why)
    rec = res.to_json()
    entry.update(success=res.success, chi2=res.chi2, dof_effective=res.dof_effective,
                 iterations=res.solver.iterations, values=res.values(),
                 verification_ok=bool(res.verification.get("ok")))
    if not res.success:
        entry["error"] = ("refit converged but did not verify" if res.solver.converged
                          else f"solver status {res.solver.status}")
        return entry, [], None
    ts = load_trialset(trialset)
    trial = ts.trial(tid)
    try:
        pred, _ = FittedModel(rec).bands(trial.spec, trial.conditions)
    except ShipidentError as exc:
        entry.update(success=False, error=f"prediction failed: {exc}")
        return entry, [], None
    return entry, _score(trial, pred, options, ts), None


def _loo_message(entry, rows):
    tid = entry["left_out"]
    if not entry.get("success"):
        return f"without {tid}: refit FAILED: {entry.get('error')}"
    zs = [r["z"] for r in rows if r["z"] is not None]
    return (f"without {tid}: refit chi2 {entry['chi2']:.3g}; predicted with max |z| "
            f"{max(map(abs, zs)) if zs else float('nan'):.2f}")


def leave_one_out(trialset, free=None, prior_weight=1.0, case=None, kinds=None, only=None,
                  exclude=None, progress=None, cluster=None, method="shooting", starts=1,
                  seed=None):
    """Refit without each fitted trial in turn and predict it (see the module docstring).

    Options as `shipident.fit`. progress: a function of one line of text, called per refit
    once the refits are done; cluster: where the refits run (a `shipident.parallel.Cluster`;
    default this process). The record does not depend on the cluster.
    Returns a JSON-ready dict: `refits` (one per left-out trial: success, chi2, dof, values, or
    the error), `predictions` (one row per left-out measured value: measured, sigma, predicted,
    std, z) and `summary` (count, rms and max |z|, how many beyond Z_FAIL, refits that failed).
    """
    ts = load_trialset(trialset)
    case = ts.fit_case(case)  # --case, else the file's fit.case (a set with cases needs one)
    ids = fitted_trials(trialset, case, kinds, only, exclude)
    if len(ids) < 2:
        raise UserError(f"{ts.file}: leave-one-out needs at least two fitted trials; "
                        f"the chosen options fit {len(ids)}")
    options = {"free": free, "prior_weight": prior_weight, "case": case, "kinds": kinds,
               "only": only, "method": method, "starts": starts, "seed": seed}
    out = _two_starts(cluster or Cluster(), _loo_one,
                      [(trialset, options, exclude, tid) for tid in ids],
                      lambda _: _nominal_values(trialset, {**options, "exclude": exclude}))
    refits, rows = [], []
    for entry, scored, _ in out:
        refits.append(entry)
        rows.extend(scored)
        if progress:
            progress(_loo_message(entry, scored))
    zs = np.array([r["z"] for r in rows if r["z"] is not None], dtype=float)
    summary = {"trials": len(ids), "values": int(zs.size),
               "coverage": coverage(rows, "z"),
               "coverage_parameters": coverage(rows, "z_parameters"),
               "rms_z": float(np.sqrt(np.mean(zs ** 2))) if zs.size else None,
               "max_abs_z": float(np.max(np.abs(zs))) if zs.size else None,
               "beyond": int(np.sum(np.abs(zs) > Z_FAIL)), "z_fail": Z_FAIL,
               "failed_refits": [r["left_out"] for r in refits if not r.get("success")]}
    return {"study": "leave_one_out", "trialset": ts.name, "ship": ts.ship, "case": case,
            "free": _free_of(refits) or list(free or []), "kinds": kinds,
            "refits": refits, "predictions": rows, "summary": summary,
            "coverage": summary["coverage"]}


def coverage(rows, key="z"):
    """{n, within_1sigma, within_2sigma}: the fractions of rows[key] (a z-score) within 1 and
    2; n 0 and the fractions null when no row has one."""
    zs = np.array([abs(r[key]) for r in rows if r.get(key) is not None], dtype=float)
    if not zs.size:
        return {"n": 0, "within_1sigma": None, "within_2sigma": None}
    return {"n": int(zs.size), "within_1sigma": float(np.mean(zs <= 1.0)),
            "within_2sigma": float(np.mean(zs <= 2.0))}


def _free_of(refits):
    for r in refits:
        if r.get("values"):
            return list(r["values"])
    return []


def _score(trial, pred, options, ts):
    """Rows measured-vs-predicted for the fitted values of `trial` (the fit's own selection,
    sigma overrides included): z with the total predictive std (parameters and model error),
    z_parameters with the parameters' band alone."""
    _, data, _ = fit_selection(ts, options.get("case"), [trial.id], None, options.get("kinds"))
    rows = []
    for d in data:
        band = pred.get(d.quantity) or {}
        value, std, std_par, std_mod = (band.get(k) for k in
                                        ("value", "std", "std_parameters", "std_model"))
        if isinstance(value, list):
            k = (d.index or 1) - 1

            def pick(x, k=k):
                return x[k] if isinstance(x, list) and k < len(x) else None

            value, std, std_par, std_mod = map(pick, (value, std, std_par, std_mod))
        z = z_par = None
        if value is not None:
            z = (d.target - value) / float(np.hypot(d.sigma, std or 0.0))
            z_par = (d.target - value) / float(np.hypot(d.sigma, std_par or 0.0))
        rows.append({"trial": trial.id, "quantity": d.quantity, "index": d.index,
                     "measured": d.target, "sigma": d.sigma, "predicted": value, "std": std,
                     "std_parameters": std_par, "std_model": std_mod, "z": z,
                     "z_parameters": z_par})
    return rows


def particulars_sensitivity(trialset, vary, step_pct=10.0, out_dir=None, free=None,
                            prior_weight=1.0, case=None, kinds=None, only=None, exclude=None,
                            progress=None, cluster=None, method="shooting", starts=1,
                            seed=None):
    """Fit at the nominal particulars and with each of `vary` scaled by 1 -/+ step_pct/100.

    vary: particular names of the trial file (e.g. Lpp_m, displacement_t); out_dir: where the
    variant trial files are written (out_dir/variants/PARTICULAR_STEP/NAME.yaml, kept for
    provenance; a temporary directory if None). Returns a JSON-ready dict: `runs` (nominal
    first; each with the particular, its factor, success, chi2, and the fitted value and std
    of every free parameter) and `changes` (per particular and parameter: the relative change
    of the fitted value per +/- step, and the change in units of the nominal std). progress
    and cluster as for `leave_one_out`.
    """
    ts = load_trialset(trialset)
    case = ts.fit_case(case)  # --case, else the file's fit.case (a set with cases needs one)
    if not vary:
        raise UserError("--vary: name at least one particular (e.g. Lpp_m,displacement_t)")
    if not (0 < step_pct < 50):
        raise UserError(f"--step: {step_pct} % must be between 0 and 50")
    for key in vary:
        if key not in ts.particulars or not isinstance(ts.particulars[key].value, float):
            numeric = sorted(k for k, p in ts.particulars.items() if isinstance(p.value, float))
            raise UserError(f"{ts.file}: particulars.{key}: no such numeric particular; "
                            f"numeric particulars: {', '.join(numeric)}")
    with open(ts.file, encoding="utf-8") as fh:
        raw = yaml.safe_load(fh)
    options = {"free": free, "prior_weight": prior_weight, "case": case, "kinds": kinds,
               "only": only, "exclude": exclude, "method": method, "starts": starts,
               "seed": seed}
    var_dir = (os.path.join(out_dir, "variants") if out_dir
               else tempfile.mkdtemp(prefix="shipident-"))
    os.makedirs(var_dir, exist_ok=True)

    jobs = [(trialset, options, case, None, 1.0, None, None)]  # the nominal first
    for key in vary:
        for sign in (-1, 1):
            factor = 1.0 + sign * step_pct / 100.0
            doc = copy.deepcopy(raw)
            item = doc["particulars"][key]
            base = ts.particulars[key].value
            if isinstance(item, dict):
                item["value"] = base * factor
                item["note"] = (f"sensitivity variant: {factor:.3g} x the file's {base:g} "
                                f"({item.get('note') or ''})").strip()
            else:
                doc["particulars"][key] = {"value": base * factor, "assumed": "sensitivity variant"}
            # one directory per variant: a trial file's name must be its file name
            sub = os.path.join(var_dir, f"{key}_{sign * step_pct:+g}pct")
            os.makedirs(sub, exist_ok=True)
            path = os.path.join(sub, f"{ts.name}.yaml")
            write_with(path, lambda fh, doc=doc: yaml.safe_dump(doc, fh, sort_keys=False,
                                                                allow_unicode=True))
            jobs.append((trialset, options, case, key, factor, base * factor, path))

    def nominal(first):  # the nominal run's values (it never asks for them itself)
        d = first[0][0]
        return ({n: v["value"] for n, v in d["parameters"].items()} if d.get("success")
                else None)

    out = _two_starts(cluster or Cluster(), _particulars_one, jobs, nominal)
    runs = [entry for entry, _ in out]
    if progress:
        for entry in runs:
            name = f"{entry['particular'] or 'nominal'} x{entry['factor']:.3g}"
            progress(f"{name}: FAILED: {entry['error']}" if "chi2" not in entry else
                     f"{name}: {'ok' if entry['success'] else 'NOT successful'}, chi2 "
                     f"{entry['chi2']:.3g}")
    return {"study": "particulars", "trialset": ts.name, "ship": ts.ship, "case": case,
            "step_pct": step_pct, "vary": list(vary), "runs": runs,
            "changes": _changes(runs, vary)}


def _particulars_one(trialset, options, case, particular, factor, value, path, start, why):
    """One fit of the particulars study (a task): (entry, retry). The nominal (path None) is
    the fit of `trialset`; a variant is the fit of the variant file `path`, its ship built
    from it; start as for `_loo_one`."""
    entry = {"particular": particular, "factor": factor}
    if particular is not None:
        entry["value"] = value
    if start is False:
        entry.update(success=False, error=_no_nominal(why))
        return entry, None
    try:
        if path is None:
            res, retry = _fit(trialset, options), None
        else:
            ship = build_ship_from(load_trialset(path), case)
            res, retry = _attempt(path, options, start or None, ship=ship)
    except ShipidentError as exc:
        entry.update(success=False, error=str(exc))
        return entry, None
    if retry is not None:
        return entry, retry
    entry["start"] = _start_text(why)
    entry.update(success=res.success, chi2=res.chi2, dof_effective=res.dof_effective,
                 parameters={n: {"value": d.value, "std": d.std}
                             for n, d in res.parameters.items()})
    return entry, None


def _changes(runs, vary):
    """Per particular and parameter: fitted value at -step, nominal, +step; relative change;
    change in nominal standard deviations."""
    nominal = runs[0]
    if not nominal.get("parameters"):
        return []
    out = []
    for key in vary:
        lo = next((r for r in runs if r["particular"] == key and r["factor"] < 1), {})
        hi = next((r for r in runs if r["particular"] == key and r["factor"] > 1), {})
        for name, d in nominal["parameters"].items():
            v0, sd0 = d["value"], d["std"]
            row = {"particular": key, "parameter": name, "nominal": v0, "nominal_std": sd0}
            for tag, r in (("minus", lo), ("plus", hi)):
                v = (r.get("parameters") or {}).get(name, {}).get("value")
                row[tag] = v
                row[f"{tag}_rel"] = (v - v0) / abs(v0) if v is not None and v0 else None
                row[f"{tag}_sigmas"] = (v - v0) / sd0 if v is not None and sd0 else None
            out.append(row)
    return out


def write_study(study, out_dir):
    """Write a study's record into out_dir (loo.json, particulars.json or bootstrap.json);
    returns the path.
    The record gains ``fit_id``, that of out_dir's fit.json (None: there is none), unless it
    has one (`shipident.fitdir`)."""
    study["fit_id"] = study.get("fit_id") or fit_id_in(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    name = {"leave_one_out": LOO_FILE, "bootstrap": BOOTSTRAP_FILE}.get(study["study"],
                                                                       PARTICULARS_FILE)
    return write_atomic(study, os.path.join(out_dir, name))


def read_studies(out_dir, fit_id=None):
    """{file name: record} of the studies present in out_dir (unreadable ones as errors; with
    `fit_id`, a study of another fit as an error that says so: it is not this fit's)."""
    found = {}
    for name in STUDY_FILES:
        path = os.path.join(out_dir, name)
        if os.path.exists(path):
            try:
                with open(path, encoding="utf-8") as fh:
                    found[name] = json.load(fh)
            except (OSError, ValueError) as exc:
                found[name] = {"error": f"{path}: unreadable ({exc.__class__.__name__})"}
                continue
            other = foreign_study(found[name], fit_id)
            if other:
                found[name] = {"error": f"{path} belongs to fit {other}, not to this fit "
                                        f"{fit_id} (fit.json): left out; rerun the study"}
    return found
