"""Prediction with a fitted model: any manoeuvre and conditions, with +/- 1 sigma from the fit's
covariance, linearised (central differences of the forward simulator along each free
parameter, then sqrt(g^T C g)) or by sampling the fitted Gaussian (`samples`).

Holds the fit.json reader (`load_fit`: the record as a dict), `FittedModel` (a ship with a
fit's values and covariance, from that dict), `Prediction` (what `FitResult.predict` returns:
`Metric` value and std per metric) and `predictor_for` (`compare --fit`).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .conditions import KEYS as CONDITION_KEYS
from .errors import ShipidentError, UserError
from .fitrecord import check_fit_record
from .identification.finite import partial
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
    """A ship with a fit's values and covariance."""

    def __init__(self, rec, case=None):
        """The fit `rec` applied to the ship's `case` (default: the fitted case).

        For another case of the same ship (a retrofit), each fitted parameter is carried over
        as its ratio to the fitted case's prior: value_k = prior_k * fitted / prior_fit, where
        prior_k is the case's own built-in (empirical) value, so the fit corrects the
        estimates and the estimates carry what the retrofit changes; the covariance scales
        with the same ratios. A parameter whose fitted-case prior is zero is carried over
        as a difference instead."""
        self.rec = rec
        fit_case = rec.get("case")
        self.case = fit_case if case is None else case
        self.ship = fitted_ship(rec, self.case)
        self.free = list(rec["free"])
        fitted = np.array([rec["parameters"][n]["value"] for n in self.free])
        C = np.array(rec["covariance"]["matrix"], dtype=float) if self.free else np.zeros((0, 0))
        C = np.where(np.isfinite(C), C, 0.0)
        self.carried_over = self.case != fit_case
        if self.carried_over:
            scale = np.ones(len(self.free))
            values = fitted.copy()
            for k, n in enumerate(self.free):
                prior_fit = rec["parameters"][n]["prior"]["mean"]
                prior_here = self.ship.params[n].value
                if prior_fit != 0:
                    scale[k] = prior_here / prior_fit
                    values[k] = fitted[k] * scale[k]
                else:
                    values[k] = prior_here + (fitted[k] - prior_fit)
            fitted = values
            C = C * np.outer(scale, scale)
        self.values, self.cov = fitted, C
        self.std = np.sqrt(np.clip(np.diag(self.cov), 0, None))
        flipped = sign_changes(rec.get("verification"))
        # every prediction carries it: the fitted model is not physical at the trials' speeds
        self.warning = (f"the fit's {', '.join(flipped)} change sign within the Froude numbers "
                        "of its trials (speed polynomials fitted beyond what they can stand "
                        "for; see the fit's notes)") if flipped else None

    def _ship(self, theta, overrides=None):
        vals = dict(zip(self.free, map(float, theta)))
        vals.update(overrides or {})
        return self.ship.with_params(**vals)

    def predict(self, manoeuvre, conditions=None, overrides=None, samples=None, seed=0):
        """{quantity: (value, std)} (lists for list quantities) and the nominal result."""
        nominal = simulate(self._ship(self.values, overrides), manoeuvre, conditions=conditions)
        if self.warning:
            nominal.notes.append(self.warning)
        m0 = nominal.metrics
        if samples:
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
            return {k: _spread(v, [o.get(k) for o in outs]) for k, v in m0.items()}, nominal
        grads = {k: [] for k in m0}
        # every metric as a vector of its nominal length (NaN where a run has fewer), so that
        # a difference of two runs is one vector difference
        ends = np.cumsum([0] + [np.size(v) for v in m0.values()])
        slices = {k: slice(a, b) for k, a, b in zip(m0, ends[:-1], ends[1:])}

        def flat(theta):
            m = simulate(self._ship(theta, overrides), manoeuvre, conditions=conditions).metrics
            out = np.full(ends[-1], np.nan)
            for k, v in m0.items():
                a = np.atleast_1d(m.get(k, np.nan))
                n = min(len(a), np.size(v))
                out[slices[k].start:slices[k].start + n] = a[:n]
            return out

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
            if isinstance(v, list):
                out[k] = (v, [None if not math.isfinite(s) else float(s) for s in sd])
            else:
                out[k] = (v, None if not math.isfinite(sd[0]) else float(sd[0]))
        return out, nominal


def _spread(value, draws):
    if isinstance(value, list):
        cols = []
        for i in range(len(value)):
            xs = [d[i] for d in draws if isinstance(d, list) and len(d) > i]
            cols.append(float(np.std(xs, ddof=1)) if len(xs) > 1 else None)
        return value, cols
    xs = [d for d in draws if d is not None]
    return value, (float(np.std(xs, ddof=1)) if len(xs) > 1 else None)


def predictor_for(rec, ts, samples=None):
    """A function trial -> {quantity: (value, std)} for `compare --fit`."""
    models = {}

    def predict(trial):
        if trial.case not in models:
            models[trial.case] = FittedModel(rec, case=trial.case)
        return models[trial.case].predict(trial.spec, trial.conditions, samples=samples)[0]

    return predict


@dataclass(frozen=True)
class Metric:
    """One predicted metric: value and its std (lists for list metrics; std None where it
    cannot be estimated), in the registry's unit."""

    value: float | list
    std: float | list | None


@dataclass
class Prediction:
    """A manoeuvre predicted with a fitted model.

    Attributes
    ----------
    metrics : dict
        {registry name: Metric}.
    notes : list of str
        The nominal run's notes (and the fit's sign-change warning, if any).
    result : SimulationResult
        The nominal run (``.to_pandas()``, ``.plot()``).
    """

    metrics: dict
    notes: list = field(default_factory=list)
    result: SimulationResult | None = None

    @classmethod
    def of(cls, model: FittedModel, spec: str, conditions: Mapping | None = None,
           overrides: Mapping[str, float] | None = None,
           samples: int | None = None) -> Prediction:
        """`model.predict` of `spec` as a Prediction; UserError for an unknown condition."""
        conditions = dict(conditions or {})
        unknown = sorted(set(conditions) - set(CONDITION_KEYS))
        if unknown:
            raise UserError(f"unknown condition {unknown[0]!r}; known: "
                            f"{', '.join(CONDITION_KEYS)}")
        out, nominal = model.predict(spec, conditions, overrides, samples=samples)
        return cls({k: Metric(v, sd) for k, (v, sd) in out.items()}, list(nominal.notes),
                   nominal)
