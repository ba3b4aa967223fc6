"""Prediction with a fitted model: any manoeuvre and conditions, with two 1-sigma bands: the
parameters' (the fit's covariance under its model error, linearised by central differences of
the forward simulator along each free parameter, sqrt(g^T C g), or by sampling the fitted
Gaussian, `samples`) and the total, with the model error of the metric's family
(`shipident.identification.modelerror`) added; the fit's acceptance and notes travel with it.

Holds the fit.json reader (`load_fit`: the record as a dict), `FittedModel` (a ship with a
fit's values, covariance, model error and verdict, from that dict), `Prediction` (what
`FitResult.predict` returns: a `Metric` per metric, the notes and the acceptance) and
`predictor_for` (`compare --fit`).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .acceptance import judge
from .conditions import KEYS as CONDITION_KEYS
from .errors import ShipidentError, UserError
from .fitrecord import check_fit_record
from .identification.finite import partial
from .identification.modelerror import family_of, model_std
from .identification.verification import sign_changes
from .ships import load_ship, ship_for
from .simulation import SimulationResult, simulate
from .trials import list_trialsets, load_trialset

FD_STEP = 1e-3  # central-difference step, in units of each parameter's posterior std


def load_fit(fit_dir, require_success=True):
    """The fit.json record of a fit directory (UserError if absent, unreadable or failed;
    with require_success=False a fit whose solver did not succeed is returned, for its
    report)."""
    path = os.path.join(fit_dir, "fit.json") if os.path.isdir(fit_dir) else fit_dir
    try:
        with open(path, encoding="utf-8") as fh:
            rec = json.load(fh)
    except (OSError, ValueError) as exc:
        raise UserError(f"{path}: cannot read a fit ({exc.__class__.__name__})") from None
    if isinstance(rec, dict) and "parameters" not in rec and "error" in rec:
        raise UserError(f"{path}: records a failed fit ({str(rec['error'])[:200]}); it has "
                        "no values")
    if not isinstance(rec, dict) or "parameters" not in rec or "free" not in rec:
        raise UserError(f"{path}: not a fit.json (no parameters/free)")
    solver = rec.get("solver")
    if require_success and not (isinstance(solver, dict) and solver.get("success") is True):
        raise UserError(f"{path}: the fit did not succeed (solver.success is false); "
                        "predictions from it would not be trustworthy")
    check_fit_record(rec, path, need_ship=require_success)
    rec["_path"] = path
    return rec


def fitted_ship(rec, case):
    """The ship a fit was made with, for its `case`: built from the fit's trial file
    (`trialset_file`) when that is a user's file, whose particulars the fit honoured; the
    built-in ship for a shipped set (or a record that names no file)."""
    path = rec.get("trialset_file") or ""
    if path and os.path.isfile(path):
        ts = load_trialset(path)
        if ts.ship == rec["ship"]:
            return ship_for(ts, case)
    elif path and not (rec.get("trialset") in list_trialsets()
                       and os.path.basename(path) == f"{rec.get('trialset')}.yaml"):
        raise UserError(f"{rec.get('_path', 'fit.json')}: the fit's trial file {path} is gone; "
                        "its ship was built from that file's particulars (restore the file "
                        "to predict with this fit)")
    return load_ship(rec["ship"], case=case)


class FittedModel:
    """A ship with a fit's values and covariance, its model error and its verdict."""

    def __init__(self, rec, case=None):
        """The fit `rec` applied to the ship's `case` (default: the fitted case).

        For another case of the same ship (a retrofit), each fitted parameter is carried over
        as its ratio to the fitted case's prior: value_k = prior_k * fitted / prior_fit, where
        prior_k is the case's own built-in (empirical) value, so the fit corrects the
        estimates and the estimates carry what the retrofit changes; the covariance scales
        with the same ratios. A parameter whose fitted-case prior is zero is carried over
        as a difference instead. The model error (relative or in degrees) carries over as
        it is."""
        self.rec = rec
        fit_case = rec.get("case")
        self.case = fit_case if case is None else case
        self.ship = fitted_ship(rec, self.case)
        self.free = list(rec["free"])
        fitted = np.array([rec["parameters"][n]["value"] for n in self.free])
        n = len(self.free)

        def matrix(key):
            if not self.free:
                return np.zeros((0, 0))
            M = np.array(rec[key]["matrix"], dtype=float).reshape(n, n)
            return np.where(np.isfinite(M), M, 0.0)

        C = matrix("covariance")
        # the parameters' band: their covariance under the estimated model error (the
        # sandwich of modelerror.py) where the record has it, else the measurement one
        C_par = matrix("covariance_total") if "covariance_total" in rec else C
        self.carried_over = self.case != fit_case
        if self.carried_over:
            scale = np.ones(len(self.free))
            values = fitted.copy()
            for k, name in enumerate(self.free):
                prior_fit = rec["parameters"][name]["prior"]["mean"]
                prior_here = self.ship.params[name].value
                if prior_fit != 0:
                    scale[k] = prior_here / prior_fit
                    values[k] = fitted[k] * scale[k]
                else:
                    values[k] = prior_here + (fitted[k] - prior_fit)
            fitted = values
            C = C * np.outer(scale, scale)
            C_par = C_par * np.outer(scale, scale)
        self.values, self.cov_measurement, self.cov = fitted, C, C_par
        self.std = np.sqrt(np.clip(np.diag(self.cov_measurement), 0, None))
        self.model_error = rec.get("model_error")
        self.acceptance = rec.get("acceptance") or judge(rec)
        self.trial_range = rec.get("trial_range")
        flipped = sign_changes(rec.get("verification"))
        # every prediction carries it: the fitted model is not physical at the trials' speeds
        self.warning = (f"the fit's {', '.join(flipped)} change sign within the Froude numbers "
                        "of its trials (speed polynomials fitted beyond what they can stand "
                        "for; see the fit's notes)") if flipped else None
        self.fit_notes = fit_notes(rec, self.warning)

    def _ship(self, theta, overrides=None):
        vals = dict(zip(self.free, map(float, theta)))
        vals.update(overrides or {})
        return self.ship.with_params(**vals)

    def predict(self, manoeuvre, conditions=None, overrides=None, samples=None, seed=0):
        """{quantity: (value, std)} (lists for list quantities; std the total: parameters
        and model error) and the nominal result (`bands` for the parts)."""
        out, nominal = self.bands(manoeuvre, conditions, overrides, samples, seed)
        return {k: (b["value"], b["std"]) for k, b in out.items()}, nominal

    def bands(self, manoeuvre, conditions=None, overrides=None, samples=None, seed=0):
        """The prediction of `manoeuvre` with both bands.

        Returns ({quantity: band}, nominal SimulationResult). A band is a dict: value,
        std_parameters (the parameters' covariance propagated: linearised, or the spread of
        `samples` simulated draws), std_model (the predictive model error of the quantity's
        family at this value, `model_error[family].std_predictive`; None where the family had
        no fitted value or the record has none), std
        (their root sum of squares: the total), and with `samples` the mean, p05, p50, p95 of
        the total predictive distribution (each parameter draw's value plus a draw of the
        model error). Lists for list quantities. The nominal result's notes gain the fit's
        notes, an extrapolation beyond the fitted trials' speed or steering range, and the
        families without a model error.
        """
        nominal = simulate(self._ship(self.values, overrides), manoeuvre, conditions=conditions)
        nominal.notes.extend(self.fit_notes)
        nominal.notes.extend(range_notes(self.trial_range, nominal))
        m0 = nominal.metrics
        if samples:
            par = self._sampled(manoeuvre, conditions, overrides, samples, seed, m0)
        else:
            par = self._linearised(manoeuvre, conditions, overrides, m0)
        rng = np.random.default_rng(seed + 1)
        out, missing = {}, []
        for k, v in m0.items():
            vals = v if isinstance(v, list) else [v]
            taus = [model_std(self.model_error, k, x, predictive=True) for x in vals]
            if self.model_error and taus and taus[0] is None:
                missing.append(k)
            sps = par[k][0]
            band = {"value": v, "std_parameters": _one(v, sps), "std_model": _one(v, taus),
                    "std": _one(v, [_total(a, b) for a, b in zip(sps, taus)])}
            if samples:
                draws = par[k][1]
                stats = [_percentiles(d, t, rng) for d, t in zip(draws, taus)]
                for i, key in enumerate(("mean", "p05", "p50", "p95")):
                    band[key] = _one(v, [st[i] if st else None for st in stats])
            out[k] = band
        if not self.model_error:
            nominal.notes.append("the fit record has no model error (a fit made before it): "
                                 "std is the parameters' band only")
        for fam, names in _by_family(missing).items():
            nominal.notes.append(f"no fitted value of the family '{fam}' ({', '.join(names)}): "
                                 "its model error is unknown (std_model null), std is the "
                                 "parameters' band only")
        return out, nominal

    def _linearised(self, manoeuvre, conditions, overrides, m0):
        """{quantity: ([std_parameters per element], None)}: sqrt(g^T C g), g by central
        differences along each free parameter."""
        ends = np.cumsum([0] + [np.size(v) for v in m0.values()])
        slices = {k: slice(a, b) for k, a, b in zip(m0, ends[:-1], ends[1:])}

        # every metric as a vector of its nominal length (NaN where a run has fewer), so that
        # a difference of two runs is one vector difference
        def flat(theta):
            m = simulate(self._ship(theta, overrides), manoeuvre, conditions=conditions).metrics
            out = np.full(ends[-1], np.nan)
            for k, v in m0.items():
                a = np.atleast_1d(m.get(k, np.nan))
                n = min(len(a), np.size(v))
                out[slices[k].start:slices[k].start + n] = a[:n]
            return out

        grads = {k: [] for k in m0}
        for j, sd in enumerate(self.std):
            if not sd > 0:
                for k in m0:
                    grads[k].append(np.zeros(np.size(m0[k])))
                continue
            g = partial(flat, self.values, j, FD_STEP * sd)
            for k in m0:
                grads[k].append(g[slices[k]])
        out = {}
        for k, v in m0.items():
            G = (np.array(grads[k]).reshape(len(self.free), -1) if self.free
                 else np.zeros((0, np.size(v))))
            var = np.einsum("ik,ij,jk->k", G, self.cov, G) if self.free else np.zeros(np.size(v))
            sd = np.sqrt(np.clip(var, 0, None))
            out[k] = ([float(s) if math.isfinite(s) else None for s in sd], None)
        return out

    def _sampled(self, manoeuvre, conditions, overrides, samples, seed, m0):
        """{quantity: ([std_parameters per element], [draws per element])} from `samples`
        simulations at parameters drawn from the fitted Gaussian."""
        rng = np.random.default_rng(seed)
        draws = rng.multivariate_normal(self.values, self.cov, size=int(samples),
                                        check_valid="ignore")
        outs = []
        for th in draws:
            try:
                outs.append(simulate(self._ship(th, overrides), manoeuvre,
                                     conditions=conditions).metrics)
            except ShipidentError:
                continue  # a draw outside the bounds or a manoeuvre that does not complete
        if len(outs) < 2:
            raise UserError("sampling: fewer than two draws could be simulated")
        out = {}
        for k, v in m0.items():
            cols = []
            for i in range(np.size(v)):
                xs = [o[k][i] if isinstance(o.get(k), list) else o.get(k) for o in outs
                      if (isinstance(o.get(k), list) and len(o[k]) > i)
                      or (not isinstance(v, list) and o.get(k) is not None)]
                cols.append(np.array([x for x in xs if x is not None], dtype=float))
            out[k] = ([float(np.std(c, ddof=1)) if c.size > 1 else None for c in cols], cols)
        return out


def _total(sp, sm):
    if sp is None:
        return None
    return float(math.hypot(sp, sm or 0.0))


def _one(value, items):
    """A band's field: the list for a list metric, its one element for a scalar."""
    items = list(items)
    return items if isinstance(value, list) else items[0]


def _percentiles(draws, tau, rng):
    """(mean, p05, p50, p95) of parameter draws plus model-error draws N(0, tau^2)."""
    if draws is None or draws.size < 2:
        return None
    total = draws + (rng.normal(0.0, tau, draws.size) if tau else 0.0)
    p05, p50, p95 = np.percentile(total, [5, 50, 95])
    return float(np.mean(total)), float(p05), float(p50), float(p95)


def _by_family(names):
    out = {}
    for n in names:
        out.setdefault(family_of(n), []).append(n)
    return out


def fit_notes(rec, warning=None):
    """The notes of a fit that every prediction with it carries: the sign-change warning,
    parameters held on a bound and parameters the data do not determine."""
    out = [warning] if warning else []
    bound = [n for n, p in rec.get("parameters", {}).items()
             if n in rec.get("free", []) and p.get("at_bound")]
    if bound:
        out.append("the fit holds " + ", ".join(bound) + " on a bound (bound-limited: its "
                   "uncertainty is not in the band)")
    und = (rec.get("identifiability") or {}).get("unidentifiable") or []
    if und:
        out.append("the fit's data do not determine " + ", ".join(und)
                   + " (held by the prior)")
    return out


#: relative slack of the speed range (the approach speeds of the trials are themselves
#: solved or measured to about this)
RANGE_SLACK = 0.02


def range_notes(trial_range, nominal):
    """Notes for a prediction outside the fitted trials' approach speeds or steering angles."""
    out = []
    if not trial_range:
        return out
    span = trial_range.get("u0_m_s")
    if span and nominal.u0 is not None and not (
            span[0] * (1 - RANGE_SLACK) <= nominal.u0 <= span[1] * (1 + RANGE_SLACK)):
        out.append(f"extrapolation: approach speed {nominal.u0:.3g} m/s outside the fitted "
                   f"trials' {span[0]:.3g}-{span[1]:.3g} m/s")
    span = trial_range.get("rudder_deg")
    delta = getattr(nominal.spec, "delta_deg", None)
    if span and delta is not None and not (span[0] - 1e-6 <= abs(delta) <= span[1] + 1e-6):
        out.append(f"extrapolation: steering angle {abs(delta):g} deg outside the fitted "
                   f"trials' {span[0]:g}-{span[1]:g} deg")
    return out


def predictor_for(rec, ts, samples=None):
    """A function trial -> ({quantity: band}, notes) (`FittedModel.bands`, the nominal run's
    notes) for `compare --fit`."""
    models = {}

    def predict(trial):
        if trial.case not in models:
            models[trial.case] = FittedModel(rec, case=trial.case)
        out, nominal = models[trial.case].bands(trial.spec, trial.conditions, samples=samples)
        return out, list(nominal.notes)

    return predict


@dataclass(frozen=True)
class Metric:
    """One predicted metric in the registry's unit (lists for list metrics; a std None where
    it cannot be estimated): value; std, the total; std_parameters, the parameters' band;
    std_model, the model error (None where its family had no fitted value); with sampling the
    mean and 5, 50, 95 % percentiles of the total predictive distribution."""

    value: float | list
    std: float | list | None
    std_parameters: float | list | None = None
    std_model: float | list | None = None
    mean: float | list | None = None
    p05: float | list | None = None
    p50: float | list | None = None
    p95: float | list | None = None


@dataclass
class Prediction:
    """A manoeuvre predicted with a fitted model.

    Attributes
    ----------
    metrics : dict
        {registry name: Metric}.
    notes : list of str
        The nominal run's notes and the fit's (sign changes, bounds, undetermined parameters,
        extrapolation, families without a model error).
    result : SimulationResult
        The nominal run (``.to_pandas()``, ``.plot()``).
    acceptance : dict
        The fit's verdict {met, missed}.
    """

    metrics: dict
    notes: list = field(default_factory=list)
    result: SimulationResult | None = None
    acceptance: dict = field(default_factory=dict)

    @classmethod
    def of(cls, model: FittedModel, spec: str, conditions: Mapping | None = None,
           overrides: Mapping[str, float] | None = None,
           samples: int | None = None) -> Prediction:
        """`model.bands` of `spec` as a Prediction; UserError for an unknown condition."""
        conditions = dict(conditions or {})
        unknown = sorted(set(conditions) - set(CONDITION_KEYS))
        if unknown:
            raise UserError(f"unknown condition {unknown[0]!r}; known: "
                            f"{', '.join(CONDITION_KEYS)}")
        out, nominal = model.bands(spec, conditions, overrides, samples=samples)
        return cls({k: Metric(**b) for k, b in out.items()}, list(nominal.notes), nominal,
                   dict(model.acceptance))
