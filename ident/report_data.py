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
from .fitdir import BOOTSTRAP_FILE, LOO_FILE, PARTICULARS_FILE
from .identification.verification import sign_changes
from .imo import applicability, imo_criteria
from .predict import FittedModel
from .simulation import SimulationResult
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
    std_parameters : float or None
        Its standard deviation from the fit's parameter covariance (same unit); None when
        unknown.
    std_model : float or None
        The model-error part of its standard deviation (fit.json ``model_error`` of the
        quantity's family, same unit); None when the prediction carries none (a fit that
        predates the estimate, or a family without a fitted value).
    std : float or None
        The total standard deviation (parameters and model error); None when the prediction
        carries no total.
    file : list of (float, str)
        The trial file's values of this quantity and index, each with its kind.
    """

    quantity: str
    value: float
    std_parameters: float | None
    std_model: float | None = None
    std: float | None = None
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
        {quantity: (value, std)} as `shipident.compare.case_changes` takes it (lists for list
        quantities; std the parameters' part); registry units.
    values : list of PredictedValue
        The same flattened, one per value, in the order of `metrics`, with the file's values.
    notes : list of str
        The nominal run's own notes (a model outside its range); the fit's notes, the same for
        every run, are in `ReportData.fit_warning` and `ReportData.outside`.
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
    fit_warning : str or None
        The fitted model's own warning (its sign changes), which `FittedModel.predict` adds
        to every run's notes; the runs' notes here are without it, the report states it once.
    speed_range, rudder_range : (float, float) or None
        The fitted trials' approach speeds (m/s; the top speed for a run from rest) and
        steering angles (|deg|, 0 for a straight run or a stop), lowest and highest.
    outside : list of str
        Every prediction (trial not fitted, IMO manoeuvre) whose approach speed or steering
        angle lies outside those ranges: an extrapolation of the fit, one sentence each.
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
    fit_warning: str | None = None
    speed_range: tuple[float, float] | None = None
    rudder_range: tuple[float, float] | None = None
    outside: list[str] = field(default_factory=list)
    loo: dict | None = None
    particulars: dict | None = None
    bootstrap: dict | None = None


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
                      loo=studies.get(LOO_FILE), particulars=studies.get(PARTICULARS_FILE),
                      bootstrap=studies.get(BOOTSTRAP_FILE))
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
            data.fit_warning = model.warning
            _predict_trials(data, ts, rec, model)
            data.imo = _imo(model, data)
            return data
    data.unavailable = f"No simulations with the fitted model: {err}."
    return data


def _predict_trials(data, ts, rec, model):
    """The fitted trials with the fitted model; then every other trial, each with its case's
    model (a fitted value carried over to another case); then the case changes."""
    fitted_ids = {r["trial"] for r in rec.get("residuals", [])}
    warning = model.warning
    for t in ts.trials:
        if t.id in fitted_ids:
            data.fitted.append(_run(t, lambda t=t: model.predict(t.spec, t.conditions),
                                    warning))
    runs = [t.result for t in data.fitted if t.result is not None]
    data.speed_range = _range([_approach_speed(r) for r in runs])
    data.rudder_range = _range([_steering_deg(r.spec) for r in runs])
    models = {model.case: model}
    preds = {}

    def other(t):
        if t.case not in models:
            models[t.case] = FittedModel(rec, case=t.case)
        return models[t.case].predict(t.spec, t.conditions)

    for t in ts.trials:
        if t.id not in fitted_ids:
            run = _run(t, lambda t=t: other(t), warning)
            if run.error is None:
                preds[t.id] = run.metrics
                _check_range(data, f"trial {t.id} ({t.manoeuvre})", run.result)
            data.offdesign.append(run)
    data.case_changes = case_changes(ts, rec, preds)


def _range(values):
    return (min(values), max(values)) if values else None


def _approach_speed(result):
    """The speed a run is made at (m/s): its first speed, or its top speed from rest (a
    straight run's `u0` is the approach it would have had, not the speed it starts at)."""
    U = result.trajectory["U"]
    return float(U.iloc[0]) if U.iloc[0] > 0 else float(U.max())


def _steering_deg(spec):
    """The |steering angle| of a manoeuvre (deg), 0 for one with none (straight run, stop)."""
    return abs(float(getattr(spec, "delta_deg", None) or 0.0))


#: Slack of the range check: a speed within 2 % and an angle within 0.5 deg of the fitted
#: trials' is not called an extrapolation (the approach speeds of one trial set differ by the
#: steady self-propulsion point's rounding).
RANGE_SLACK = {"speed": 0.02, "deg": 0.5}


def _check_range(data, what, result):
    """Append to data.outside when `result`'s speed or steering angle is outside the fitted
    trials' ranges."""
    if result is None:
        return
    if data.speed_range:
        lo, hi = data.speed_range
        u = _approach_speed(result)
        if u < lo * (1 - RANGE_SLACK["speed"]) or u > hi * (1 + RANGE_SLACK["speed"]):
            data.outside.append(f"{what}: speed {u:.3g} m/s outside the fitted trials' "
                                f"{lo:.3g} to {hi:.3g} m/s")
    if data.rudder_range:
        lo, hi = data.rudder_range
        d = _steering_deg(result.spec)
        if d < lo - RANGE_SLACK["deg"] or d > hi + RANGE_SLACK["deg"]:
            data.outside.append(f"{what}: steering angle {d:g} deg outside the fitted trials' "
                                f"{lo:g} to {hi:g} deg")


def _run(t: Trial, predict, warning=None) -> TrialPrediction:
    """`predict()` -> (metrics, nominal result) of trial `t` as a TrialPrediction; the fit's
    `warning` left out of its notes (the report states it once)."""
    try:
        metrics, nominal = predict()
    except ShipidentError as exc:
        return TrialPrediction(t.id, t.manoeuvre, t.case, error=str(exc))
    return _trial_prediction(t, metrics, nominal, warning)


def metric_stds(entry) -> tuple:
    """(value, std, std_parameters, std_model) of one predicted metric, as the prediction
    gives it: a (value, std) pair (std the parameters' part: a prediction without a
    model-error part), a mapping or object with the contract's fields value, std,
    std_parameters, std_model, or such a 4-tuple. Lists for a list metric; a part not given
    is None."""
    if isinstance(entry, Mapping):
        get = entry.get
    elif isinstance(entry, tuple):
        if len(entry) == 2:
            return entry[0], None, entry[1], None
        return tuple(entry)
    else:
        def get(key):
            return getattr(entry, key, None)
    return get("value"), get("std"), get("std_parameters"), get("std_model")


def _elements(x, n):
    """x as a list of n (None-padded; a scalar or None repeated)."""
    if isinstance(x, list):
        return list(x) + [None] * (n - len(x))
    return [x] * n


def _trial_prediction(t: Trial, metrics, nominal, warning=None):
    """A predicted trial: its values flattened and paired with the file's, its run."""
    values, pairs = [], {}
    for name, entry in metrics.items():
        v, total, sd_p, sd_m = metric_stds(entry)
        pairs[name] = (v, sd_p)
        vals = v if isinstance(v, list) else [v]
        cols = [_elements(x, len(vals)) for x in (sd_p, sd_m, total)]
        for k, (a, b, c, d) in enumerate(zip(vals, *cols), 1):
            file = [(q.target, q.kind) for q in t.measured
                    if q.quantity == name and (q.index or 1) == k]
            values.append(PredictedValue(name + (f"[{k}]" if isinstance(v, list) else ""),
                                         a, b, c, d, file))
    cond = ", ".join(f"{k}={v}" for k, v in conditions_to_json(t.conditions).items())
    measured = [(q.quantity + (f"[{q.index}]" if q.index else ""), q.target) for q in t.measured]
    notes = [n for n in nominal.notes if n != warning]
    return TrialPrediction(t.id, t.manoeuvre, t.case, cond, pairs, values, notes, nominal,
                           measured)


def _imo(model, data):
    """The standard's manoeuvres with the fitted model at the service speed, checked; each
    outside the fitted trials' speeds or steering angles noted in data.outside."""
    ship = model.ship
    imo = ImoData(applicability(ship.L, high_speed_craft=False), ship.U_service)
    metrics_by = {}
    delta = min(35.0, math.degrees(ship.delta_max))
    bands_by = {}
    for spec in (s.format(delta=delta) for s in IMO_SPECS):
        try:
            bands, result = model.bands(spec)
        except ShipidentError as exc:
            text = str(exc)  # most name the manoeuvre already
            imo.notes.append(text if text.startswith(spec) else f"{spec}: {text}")
            continue
        metrics_by[spec], bands_by[spec] = result.metrics, bands
        _check_range(data, f"IMO {spec}", result)
    try:
        imo.rows = imo_criteria(ship.L, ship.U_service, metrics_by, max_rudder_deg=delta)
    except ShipidentError as exc:  # a UserError among them: no length or speed to check with
        imo.notes.append(str(exc))
    for row in imo.rows:
        row.update(imo_band(bands_by[row["spec"]], row))
    return imo


def imo_band(bands, row) -> dict:
    """The prediction bands of an IMO row's metric: std (the total), std_parameters,
    std_model (None where not known), and p_within, the probability that the ship meets the
    limit (value <= limit) under the Gaussian total band: Phi((limit - value) / std), None
    without a positive std."""
    name, _, index = row["metric"].partition("[")
    band = bands.get(name) or {}

    def part(key):
        x = band.get(key)
        if isinstance(x, list):
            k = int(index.rstrip("]")) if index else 0
            x = x[k] if k < len(x) else None
        return None if x is None or not math.isfinite(x) else float(x)

    out = {key: part(key) for key in ("std", "std_parameters", "std_model")}
    sd = out["std"]
    out["p_within"] = (0.5 * math.erfc(-row["margin"] / (sd * math.sqrt(2.0)))
                       if sd and sd > 0 else None)
    return out
