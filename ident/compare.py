"""`shipident compare`: every trial of a set simulated with the model, beside each reported
quantity (docs/cli.md: the `trials show` records with `model`, `model_std`, `difference`)."""

import numpy as np

from .errors import ShipidentError
from .simulation import simulate

CHANGE_SIGNIFICANT = 0.05  # a file change below 5 % is not scored
CHANGE_TOLERANCE = 0.5  # a scored change must have the file's sign and be within +/-50 % of it
# the quantities whose case changes are scored (issue 6's HERSO targets: advance, tactical
# diameter, straight-run time); the others are listed beside them, unscored
CHANGE_SCORED = ("advance_m", "tactical_diameter_m", "run_time_s")


def compare_trialset(ts, ship_for_case, predictor=None):
    """Records of `ts.records()` with the model's value added.

    ship_for_case(case) -> Ship; predictor(trial) -> {quantity: (value, std)} overrides the
    plain simulation (a fitted model with uncertainty). A trial that cannot be simulated gets
    `model` null and its reason in `error`. Returns (records, n_failed).
    """
    by_trial = {}
    for t in ts.trials:
        try:
            if predictor is not None:
                by_trial[t.id] = (predictor(t), None)
            else:
                m = simulate(ship_for_case(t.case), t.spec, conditions=t.conditions).metrics
                by_trial[t.id] = ({k: (v, None) for k, v in m.items()}, None)
        except ShipidentError as exc:
            by_trial[t.id] = ({}, str(exc))
    out, failed = [], 0
    for rec in ts.records():
        metrics, err = by_trial[rec["trial"]]
        model = std = diff = None
        q = rec["quantity"]
        if q is not None and q in metrics:
            value, sd = metrics[q]
            if isinstance(value, list):
                k = rec["index"] - 1
                value = value[k] if k < len(value) else None
                sd = sd[k] if isinstance(sd, list) and k < len(sd) else None
            model, std = value, sd
            diff = None if value is None else value - rec["target"]
        out.append({**rec, "model": model, "model_std": std, "difference": diff,
                    **({"error": err} if err else {})})
    failed = sum(1 for _, e in by_trial.values() if e)
    return out, failed


def case_changes(ts, rec, preds):
    """Each other case's change from the fitted case, model beside file.

    rec: a fit.json record (its case and residuals give the fitted case's measured and fitted
    values); preds: {trial id: {quantity: (value, std)}} of other cases' trials. A trial is
    paired with the fitted case's trial of the same manoeuvre and conditions. Returns one dict
    per quantity: case, trial, quantity, index, file_change and model_change (relative), met
    (None when not scored: a quantity outside CHANGE_SCORED or a file change within
    CHANGE_SIGNIFICANT; else whether the model has the file's sign and is within
    CHANGE_TOLERANCE of its size)."""
    fitted_case = rec.get("case")
    if not ts.cases or fitted_case is None:
        return []
    fitted = {(r["trial"], r["quantity"], r.get("index")): r for r in rec.get("residuals", [])}
    base = {(t.manoeuvre, str(t.conditions)): t for t in ts.trials if t.case == fitted_case}
    out = []
    for t in ts.trials:
        b = base.get((t.manoeuvre, str(t.conditions)))
        if t.case == fitted_case or b is None or t.id not in preds:
            continue
        for q in t.measured:
            r = fitted.get((b.id, q.quantity, q.index))
            v, _ = preds[t.id].get(q.quantity, (None, None))
            if isinstance(v, list):
                v = v[(q.index or 1) - 1] if len(v) >= (q.index or 1) else None
            if r is None or v is None or not r["measured"] or not r["fitted"]:
                continue
            file_change = (q.target - r["measured"]) / r["measured"]
            model_change = (v - r["fitted"]) / r["fitted"]
            met = None
            if q.quantity in CHANGE_SCORED and abs(file_change) > CHANGE_SIGNIFICANT:
                met = bool(np.sign(model_change) == np.sign(file_change)
                           and abs(model_change - file_change)
                           <= CHANGE_TOLERANCE * abs(file_change))
            out.append({"case": t.case, "trial": t.id, "quantity": q.quantity, "index": q.index,
                        "file_change": file_change, "model_change": model_change, "met": met})
    return out
