"""What the fit report shows that has to be computed, computed once: `prepare_report`.

The report (`shipident.report`) renders a fit record and a `ReportData`; everything in it that
needs a simulation or a file besides fit.json is here: the fitted model's runs of the fitted
trials (their trajectories for the figures, their predictions with +/- 1 sigma), the
predictions of every trial not fitted (off-design conditions, other cases) and each case's
change from the fitted case, the IMO MSC.137(76) manoeuvres of the fitted model, and the
studies of the fit directory (loo.json, particulars.json). A step that fails is recorded as
the text the report shows in its place, never raised.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field

from .compare import CHANGE_SCORED, CHANGE_SIGNIFICANT, CHANGE_TOLERANCE, case_changes
from .conditions import conditions_to_json
from .errors import ShipidentError, UserError
from .fitdir import LOO_FILE, PARTICULARS_FILE
from .identification.verification import sign_changes
from .imo import applicability, imo_criteria
from .predict import FittedModel
from .simulation import SimulationResult, simulate
from .studies import read_studies
from .trials import Trial, TrialSet, load_trialset

#: The manoeuvres of the IMO table, at the ship's service speed.
#: the standard's manoeuvres; the turns run at 35 deg or the ship's largest angle if smaller
IMO_SPECS = ("turn:{delta:g}", "turn:-{delta:g}", "zigzag:10/10", "zigzag:20/20", "crashstop")


@dataclass
class PredictedValue:
    """One predicted value of a trial: a scalar quantity, or one element of a list quantity.

    Attributes
    ----------
    quantity : str
        The label the report shows: the registry name, with ``[k]`` for element k of a list.
    value : float
        The fitted model's nominal value, in the quantity's registry unit.
    std : float or None
        Its standard deviation from the fit's covariance (same unit); None when unknown.
    file : list of (float, str)
        The trial file's values of this quantity and index, each with its kind.
    """

    quantity: str
    value: float
    std: float | None
    file: list[tuple[float, str]] = field(default_factory=list)


@dataclass
class TrialPrediction:
    """A trial of the set run with the fitted model.

    Attributes
    ----------
    id, manoeuvre : str
        The trial's id and manoeuvre (spec text) as in the trial file.
    case : int or None
        The trial's case.
    conditions : str
        Its conditions as ``key=value, ...`` (empty for calm deep water).
    metrics : dict
        {quantity: (value, std)} as `FittedModel.predict` gives it (lists for list
        quantities); registry units.
    values : list of PredictedValue
        The same flattened, one per value, in the order of `metrics`, with the file's values.
    notes : list of str
        The nominal run's notes (a model outside its range, a fit not physical there).
    result : SimulationResult or None
        The nominal run (the fitted trials' figures draw it).
    measured : list of (str, float)
        The file's measured values as (label, value), marked on the figure.
    error : str or None
        Why the trial could not be predicted; then `values` is empty and `result` None.
    """

    id: str
    manoeuvre: str
    case: int | None = None
    conditions: str = ""
    metrics: dict = field(default_factory=dict)
    values: list[PredictedValue] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    result: SimulationResult | None = None
    measured: list[tuple[str, float]] = field(default_factory=list)
    error: str | None = None


@dataclass
class ImoData:
    """The IMO MSC.137(76) check of the fitted model.

    Attributes
    ----------
    applicability : dict
        `shipident.imo.applicability` of the ship: {applies, reason}.
    speed : float
        The test speed, the ship's service speed (m/s).
    rows : list of dict
        `shipident.imo.imo_criteria` rows (empty when the check could not be made).
    notes : list of str
        The manoeuvres that could not be simulated and why, and a check that failed.
    """

    applicability: dict
    speed: float
    rows: list[dict] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


@dataclass
class ReportData:
    """Everything the fit report shows that needs computing (`prepare_report`).

    Attributes
    ----------
    unavailable : str or None
        Why there are no runs of the fitted model (trial set unreadable, fit not successful);
        the trajectories, predictions and IMO sections then show this sentence.
    fitted : list of TrialPrediction
        The fitted trials, in the order of the trial file.
    offdesign : list of TrialPrediction
        Every other trial of the set (other cases, other kinds of record, nothing measured).
    case_changes : list of dict
        `shipident.compare.case_changes` of the other cases' predictions.
    change_significant, change_tolerance : float
        The scoring rule of the case changes (relative): a file change beyond
        `change_significant` in `change_scored` is met within `change_tolerance` of its size.
    change_scored : tuple of str
        The quantities whose case changes are scored.
    imo : ImoData or None
        The IMO check (None with `unavailable`).
    sign_changes : list of str
        Derivatives whose speed polynomial changes sign within the fitted trials.
    loo, particulars : dict or None
        The studies' records (loo.json, particulars.json), {"error": text} when unreadable,
        None when not run.
    """

    unavailable: str | None = None
    fitted: list[TrialPrediction] = field(default_factory=list)
    offdesign: list[TrialPrediction] = field(default_factory=list)
    case_changes: list[dict] = field(default_factory=list)
    change_significant: float = CHANGE_SIGNIFICANT
    change_tolerance: float = CHANGE_TOLERANCE
    change_scored: tuple[str, ...] = CHANGE_SCORED
    imo: ImoData | None = None
    sign_changes: list[str] = field(default_factory=list)
    loo: dict | None = None
    particulars: dict | None = None


def prepare_report(rec: dict, trialset: TrialSet | str | os.PathLike | None = None,
                   studies: Mapping | str | os.PathLike | None = None) -> ReportData:
    """Compute what the report of the fit record `rec` shows besides the record itself.

    Parameters
    ----------
    rec : dict
        A fit record: the fit.json dict, or a FitResult's ``to_json()``.
    trialset : TrialSet, str or path-like, optional
        The fitted trial set, or its name or file; by default the record's trialset_file
        (else its trialset name) is loaded.
    studies : mapping, str or path-like, optional
        The studies: {file name: record} as `shipident.studies.read_studies` returns it, or
        the fit directory to read them from (a study of another fit than rec's fit_id is
        left out, and the report says so). None: no studies (the report says not run).

    Returns
    -------
    ReportData
        Each failure (trial set unreadable, fit not successful, a trial or manoeuvre that
        cannot be simulated) recorded as text in place of what it would have given.
    """
    if studies is not None and not isinstance(studies, Mapping):
        studies = read_studies(os.fspath(studies), rec.get("fit_id"))
    studies = studies or {}
    data = ReportData(sign_changes=sign_changes(rec.get("verification")),
                      loo=studies.get(LOO_FILE), particulars=studies.get(PARTICULARS_FILE))
    ts = trialset
    if not isinstance(ts, TrialSet):
        source = ts or rec.get("trialset_file") or rec.get("trialset")
        try:
            if not source:
                raise UserError("the fit record names no trial set")
            ts = load_trialset(source)
        except ShipidentError as exc:
            data.unavailable = f"Cannot re-simulate: {exc}"
            return data
    err = "the fit did not succeed"
    if rec.get("solver", {}).get("success"):
        try:
            model = FittedModel(rec)
        except ShipidentError as exc:
            err = str(exc)
        else:
            _predict_trials(data, ts, rec, model)
            data.imo = _imo(model)
            return data
    data.unavailable = f"No simulations with the fitted model: {err}."
    return data


def _predict_trials(data, ts, rec, model):
    """The fitted trials with the fitted model; then every other trial, each with its case's
    model (a fitted value carried over to another case); then the case changes."""
    fitted_ids = {r["trial"] for r in rec.get("residuals", [])}
    for t in ts.trials:
        if t.id in fitted_ids:
            data.fitted.append(_run(t, lambda t=t: model.predict(t.spec, t.conditions)))
    models = {model.case: model}
    preds = {}

    def other(t):
        if t.case not in models:
            models[t.case] = FittedModel(rec, case=t.case)
        return models[t.case].predict(t.spec, t.conditions)

    for t in ts.trials:
        if t.id not in fitted_ids:
            run = _run(t, lambda t=t: other(t))
            if run.error is None:
                preds[t.id] = run.metrics
            data.offdesign.append(run)
    data.case_changes = case_changes(ts, rec, preds)


def _run(t: Trial, predict) -> TrialPrediction:
    """`predict()` -> (metrics, nominal result) of trial `t` as a TrialPrediction."""
    try:
        metrics, nominal = predict()
    except ShipidentError as exc:
        return TrialPrediction(t.id, t.manoeuvre, t.case, error=str(exc))
    return _trial_prediction(t, metrics, nominal)


def _trial_prediction(t: Trial, metrics, nominal):
    """A predicted trial: its values flattened and paired with the file's, its run."""
    values = []
    for name, (v, sd) in metrics.items():
        vals = v if isinstance(v, list) else [v]
        sds = sd if isinstance(sd, list) else [sd]
        for k, (a, b) in enumerate(zip(vals, sds), 1):
            file = [(q.target, q.kind) for q in t.measured
                    if q.quantity == name and (q.index or 1) == k]
            values.append(PredictedValue(name + (f"[{k}]" if isinstance(v, list) else ""),
                                         a, b, file))
    cond = ", ".join(f"{k}={v}" for k, v in conditions_to_json(t.conditions).items())
    measured = [(q.quantity + (f"[{q.index}]" if q.index else ""), q.target) for q in t.measured]
    return TrialPrediction(t.id, t.manoeuvre, t.case, cond, metrics, values,
                           list(nominal.notes), nominal, measured)


def _imo(model):
    """The standard's manoeuvres with the fitted model at the service speed, checked."""
    ship = model.ship
    fitted_ship = model._ship(model.values)
    imo = ImoData(applicability(ship.L, high_speed_craft=False), ship.U_service)
    metrics_by = {}
    delta = min(35.0, math.degrees(ship.delta_max))
    for spec in (s.format(delta=delta) for s in IMO_SPECS):
        try:
            metrics_by[spec] = simulate(fitted_ship, spec).metrics  # nominal values only
        except ShipidentError as exc:
            imo.notes.append(f"{spec}: {exc}")
    try:
        imo.rows = imo_criteria(ship.L, ship.U_service, metrics_by, max_rudder_deg=delta)
    except ShipidentError as exc:  # a UserError among them: no length or speed to check with
        imo.notes.append(str(exc))
    return imo
