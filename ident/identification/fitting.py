"""The fit, orchestrated: select the data, set up the priors and the parameter space, run
every start (`shipident.identification.starts`: transcribe, solve by the condensed
Gauss-Newton method, or for the forward baseline by least squares and the polish, verify),
keep the best, analyse it and return a `FitResult`."""

from __future__ import annotations

import functools
import hashlib
import math
import os
import pickle
import time
from collections.abc import Collection, Mapping
from dataclasses import dataclass

import numpy as np

from .. import progress
from ..errors import ManoeuvreError, SolveError, UserError
from ..models.ship import Ship
from ..outputs import new_fit_id
from ..parallel import Cluster, worker_cache
from ..ships import check_ship, ship_for
from ..trials import TrialSet, load_trialset
from .data import fit_selection, forward_ids
from .modelerror import model_std
from .modelerror import of_fit as model_error_of
from .result import FitResult, Parameter
from .solvers import gauss_newton as gn_solver
from .solvers import ipopt as ipopt_solver
from .solvers import least_squares as lsq_solver
from .solvers import polish as polish_solver
from .solvers.gauss_newton import GaussNewtonOptions
from .solvers.ipopt import IpoptOptions
from .solvers.least_squares import LeastSquaresOptions
from .solvers.polish import PolishOptions
from .space import ParameterSpace, approach_priors, priors_for
from .starts import METHODS, SOLVERS, StartJob, StartOutcome, best, draw_starts, run_start
from .verification import sign_changes


def _reported(func):
    """The fit with its progress (`shipident.progress`: its stages, the solver's iterations;
    nothing when quiet) and its wall time, `FitResult.wall_s` (s, set up to verification:
    what the fit took, not only the solver)."""
    @functools.wraps(func)
    def run(*args, quiet=True, **kwargs):
        t0 = time.perf_counter()
        with progress.for_call("fit", quiet):
            result = func(*args, quiet=quiet, **kwargs)
        result.wall_s = time.perf_counter() - t0
        return result
    return run


@_reported
def fit(trialset: str | os.PathLike | TrialSet, free: Collection[str] | None = None,
        prior_weight: float = 1.0, only: Collection[str] | None = None,
        exclude: Collection[str] | None = None, case: int | None = None,
        kinds: Collection[str] | None = None, start: Mapping[str, float] | None = None,
        quiet: bool = True, convex_start: bool | None = None, ship: Ship | None = None,
        forward: Collection[str] | None = None, method: str = "shooting",
        starts: int = 1, seed: int | None = None, solver: str = "gauss_newton",
        gauss_newton: GaussNewtonOptions | None = None, ipopt: IpoptOptions | None = None,
        least_squares: LeastSquaresOptions | None = None,
        polish: PolishOptions | None = None, cluster: Cluster | None = None) -> FitResult:
    """Fit free model parameters to a trial set by MAP multiple shooting.

    Parameters
    ----------
    trialset : str, path or TrialSet
        A trial set's name, a trial file or a loaded TrialSet.
    free : collection of str, optional
        Parameter names (default: the trial file's fit.free).
    prior_weight : float
        Multiplies the prior term (0 switches it off).
    only, exclude : collection of str, optional
        Trial ids.
    case : int, optional
        The ship's case (default the file's fit.case); required for a set with cases.
    kinds : collection of str, optional
        Record kinds to fit (default the file's fit.kinds, else sea_trial).
    start : mapping, optional
        Starting values {name: value} of start 1 (default the prior means).
    quiet : bool
        No progress on stderr.
    convex_start : bool, optional
        Take the convex start's step first (`convex_step`); default: for the forward method
        only (the condensed Gauss-Newton solver's first step is the same step, exact).
    ship : Ship, optional
        A model to use instead of loading the set's ship (synthetic studies).
    forward : collection of str, optional
        Trial ids fitted by forward simulation instead of multiple shooting (default the
        file's fit.forward; see `ForwardTrial`); with method "forward" every trial is.
    method : {"shooting", "forward"}
        Multiple shooting (condensed Gauss-Newton; trials listed as forward joined by single
        shooting: "mixed") or every trial by forward simulation (the baseline: scipy's least
        squares and the polish).
    starts : int
        Number of starts: start 1 at the prior mean (or `start`), the others drawn from the
        priors (`draw_starts`); the best that converged and verified is kept, and every
        start is recorded (`FitResult.starts`).
    seed : int, optional
        The draws' random seed.
    solver : {"gauss_newton", "ipopt"}
        The multiple-shooting solver: the condensed, globalised Gauss-Newton method, or IPOPT
        on the full NLP followed by the polish (kept for comparison).
    gauss_newton, ipopt, least_squares, polish : options, optional
        The solvers' options (default each solver module's DEFAULTS).
    cluster : shipident.parallel.Cluster, optional
        Where the starts run when there are several: one task each, the result the same
        whatever the number of workers (default, and with `ship` given: in this process, in
        turn). The workers set the fit up again from these arguments.

    Returns
    -------
    FitResult

    Raises
    ------
    UserError
        For bad input.
    ManoeuvreError
        When a trial's events do not occur at the start.
    SolveError
        When no start converges (its `solver` attribute holds the solver record of the
        best start).
    """
    progress.current().stage("setup (data, ship, priors, convex start)")
    if isinstance(starts, bool) or not isinstance(starts, int) or starts < 1:
        raise UserError(f"--starts: {starts!r} must be a whole number of at least 1")
    options = {"gauss_newton": (gauss_newton or gn_solver.DEFAULTS).validate(),
               "ipopt": (ipopt or ipopt_solver.DEFAULTS).validate(),
               "least_squares": (least_squares or lsq_solver.DEFAULTS).validate(),
               "polish": (polish or polish_solver.DEFAULTS).validate()}
    spec = {"trialset": trialset, "free": free, "prior_weight": prior_weight, "only": only,
            "exclude": exclude, "case": case, "kinds": kinds, "convex_start": convex_start,
            "forward": forward, "method": method, "solver": solver, "options": options}
    setup = _setup(**spec, ship=ship, quiet=quiet)
    job, space = setup.job, setup.job.space
    progress.current().stage("solve")
    z_starts = draw_starts(space, starts, seed, space.z_of(start or {}))
    if starts > 1 and cluster is not None and cluster.remote and ship is None:
        outcomes = _on_cluster(cluster, spec, setup.ts, z_starts)
        _check_first(outcomes[0])
    else:
        outcomes = []
        for k, z0 in enumerate(z_starts):
            if starts > 1:
                progress.current().update(f"start {k + 1} of {starts}", k, starts)
            outcomes.append(one_start(job, k, z0))
            if k == 0:
                _check_first(outcomes[0])  # before the other starts run
    kept = best(outcomes)
    if kept.report is None or not kept.converged:
        err = kept.error or SolveError("no start converged")
        if starts > 1:
            n_ok = sum(o.converged for o in outcomes)
            err = SolveError(f"{err} (the best of {starts} starts; {n_ok} converged)")
            err.solver = getattr(kept.error, "solver", {})
        raise err
    notes = list(setup.notes)
    fwd = [t.id for t in job.trials if t.id in job.forward]
    if fwd:
        notes.append("fitted by forward simulation (single shooting, central differences): "
                     + ", ".join(fwd))
    info = kept.start_info
    if "objective_before" in info:
        notes.append(f"convex start: objective {info['objective_before']:.6g} -> "
                     f"{info['objective_after']:.6g} (bounded Gauss-Newton step by cvxpy)")
    if info.get("pulled_toward_prior"):
        notes.append(f"the start kept was moved {100 * info['pulled_toward_prior']:g} % of the "
                     "way to the prior mean: at the start drawn, a trial's events did not "
                     "occur")
    pulled = sum(1 for o in outcomes if o.start_info.get("pulled_toward_prior"))
    if pulled and starts > 1:
        notes.append(f"{pulled} of {starts} starts were moved toward the prior mean until "
                     "every trial's events occurred")
    notes += kept.report.notes
    records = [o.record(o is kept) for o in outcomes] if starts > 1 else []
    if starts > 1:
        notes.append(f"{starts} starts (seed {seed}): {sum(o.success for o in outcomes)} "
                     f"succeeded; kept the best, objective {kept.objective:.8g}")
    progress.current().stage("covariance and model error")
    res = _result(setup, kept, notes)
    res.starts = records
    return res


@dataclass
class _Setup:
    """What a fit's starts share, and what its result needs besides them."""

    ts: TrialSet
    case: int | None
    priors: dict
    notes: list
    job: StartJob


def _setup(trialset, free, prior_weight, only, exclude, case, kinds, convex_start, forward,
           method, solver, options, ship=None, quiet=True) -> _Setup:
    """The input checked and the problem set up (`fit`'s parameters); a worker of a cluster
    repeats it from the same arguments (`_start_task`)."""
    ts = trialset if isinstance(trialset, TrialSet) else load_trialset(trialset)
    if ship is None:
        check_ship(ts)  # before any work: the file's ship: names a built-in ship
    spec = ts.fit or {}
    case = ts.fit_case(case)
    free = list(free or spec.get("free") or [])
    if not free:
        raise UserError(f"{ts.file}: no free parameters: give --free or a fit.free list")
    if len(set(free)) != len(free):
        raise UserError(f"--free lists a parameter twice: {free}")
    if prior_weight < 0 or not math.isfinite(prior_weight):
        raise UserError("--prior-weight must be a non-negative number")
    if method not in METHODS:
        raise UserError(f"--method: {method!r} is not one of {', '.join(METHODS)}")
    if solver not in SOLVERS:
        raise UserError(f"solver {solver!r} is not one of {', '.join(SOLVERS)}")
    trials, data, skipped = fit_selection(
        ts, case, only, exclude, kinds,
        [t.id for t in ts.trials] if method == "forward" else forward)
    forward = ({t.id for t in trials} if method == "forward" else forward_ids(spec, forward))
    ship = ship or ship_for(ts, case)
    param_priors = {k: v for k, v in (spec.get("priors") or {}).items()
                    if not str(k).startswith("u0:")}
    priors = priors_for(ship, free, param_priors)
    space = ParameterSpace.of(ship, free, priors)
    approach = approach_priors(ts, spec.get("priors") or {})
    approach = {k: v for k, v in approach.items() if k in {t.id for t in trials}}
    # a generic ship's estimates used outside their regressions' ranges: fit.json, the report
    notes = [f"model validity: {m}" for m in getattr(ship, "validity", ())]
    if skipped:
        notes.append("not fitted (not yet expressible at phase boundaries): " + ", ".join(skipped))
    if convex_start is None:
        convex_start = method == "forward"
    job = StartJob(ship, trials, forward, space, data, prior_weight, approach, method, solver,
                   options, convex_start, quiet)
    return _Setup(ts, case, priors, notes, job)


def _check_first(outcome):
    """The prior's own start: its trials' events must occur."""
    if isinstance(outcome.error, ManoeuvreError):
        raise outcome.error


def one_start(job: StartJob, k: int, z0: np.ndarray) -> StartOutcome:
    """Start k (0: the prior's) of a fit: its outcome, also where its trials' events do not
    occur (then its `error` is the ManoeuvreError, which `fit` raises for start 0)."""
    try:
        return run_start(job, z0)
    except ManoeuvreError as exc:
        return _failed_start(z0, exc if k == 0 else None)


def _start_task(key, spec, k, z0):
    """Start k on a worker: the fit set up once per worker process from `spec` (its digest
    `key`), quietly (a worker's stderr is not the command's)."""
    setup = worker_cache(("fit", key), lambda: _setup(**spec, quiet=True))
    return one_start(setup.job, k, z0)


def _on_cluster(cluster, spec, ts, z_starts):
    """The outcomes of the starts, run as tasks of `cluster` (one start a task). The workers
    get the fit's arguments and set it up themselves; a trial file is named by its path and
    digest, so a worker that kept another version of it sets up anew."""
    if not isinstance(spec["trialset"], TrialSet):
        path = os.path.abspath(str(ts.file)) if ts.file else None
        if path is not None and os.path.isfile(path):
            spec = {**spec, "trialset": path}
    key = hashlib.sha256(pickle.dumps(spec)).hexdigest()
    if isinstance(spec["trialset"], str) and os.path.isfile(spec["trialset"]):
        with open(spec["trialset"], "rb") as fh:
            key += hashlib.sha256(fh.read()).hexdigest()
    return cluster.map(_start_task, [(key, spec, k, z0) for k, z0 in enumerate(z_starts)],
                       per_task=1, what="starts")


def _failed_start(z0, error=None):
    """The outcome of a start whose events do not occur (a drawn start far from the prior)."""
    return StartOutcome(z0, None, None, None, {}, 0.0, error or ManoeuvreError(
        "the trials' events do not occur at this start"))


def _result(setup, kept, notes):
    """The FitResult of the start kept: its analysis, the residuals, the verification (the
    re-simulation's record, `verify`), the model error."""
    ts, case, priors, job = setup.ts, setup.case, setup.priors, setup.job
    ship, space, data = job.ship, job.space, job.data
    report, verification, stats = kept.report, dict(kept.verification), kept.analysis
    free = space.free
    theta, at_bound = stats.theta, stats.at_bound
    residuals = []
    for d, mval in zip(data, kept.model):
        residuals.append({"trial": d.trial, "quantity": d.quantity, "index": d.index,
                          "measured": d.target, "fitted": float(mval), "sigma": d.sigma,
                          "z": float((d.target - mval) / d.sigma), "kind": d.kind})
    trial_range = verification.pop("trial_range", None)
    # the model error from the residuals (measurement sigma), with the parameters' covariance
    # under it; the acceptance below stays with the measurement sigma (acceptance.py)
    nd = len(data)
    model_error, cov_total, chi2_total = model_error_of(
        residuals, stats.jacobian_data, stats.jacobian_prior, stats.residuals[nd:], stats.keep,
        space.std)
    for r in residuals:
        tau = model_std(model_error, r["quantity"], r["fitted"])
        r["sigma_model"] = tau
        r["z_total"] = float((r["measured"] - r["fitted"]) / math.hypot(r["sigma"], tau or 0.0))
    for n in sign_changes(verification):
        rec = verification["speed_dependence"][n]
        notes.append(
            f"{n} changes sign within the fitted trials' Froude numbers "
            f"{rec['froude_range'][0]:.3f}-{rec['froude_range'][1]:.3f}: its speed factor "
            f"1 + {n}_fn1 dFn + {n}_fn2 dFn^2 (about Fn_ref {rec['fn_ref']:.3f}) runs from "
            f"{rec['factor_range'][0]:.2f} to {rec['factor_range'][1]:.2f}; a hull "
            "derivative that flips sign with speed is not physical, so the fit uses the "
            "polynomial beyond what it can stand for")
    parameters = {}
    for k, n in enumerate(free):
        par = ship.params[n]
        parameters[n] = Parameter(float(theta[k]), None if at_bound[k] else float(stats.std[k]),
                                  par.unit, float(priors[n][0]), float(priors[n][1]),
                                  (par.lo, par.hi), at_bound[k])
    if any(at_bound):
        notes.append("at a bound (held fixed in the covariance, std null): "
                     + ", ".join(n for n, b in zip(free, at_bound) if b))
    targets = {k: float(v) for k, v in ((ts.fit or {}).get("targets") or {}).items()}
    return FitResult(ts.name, ship.name, case, free, {}, parameters, stats.covariance,
                     stats.correlation, residuals, report, stats.identifiability, verification,
                     stats.chi2, stats.dof_effective, job.prior_weight, kept.start_info, notes,
                     trialset_file=os.path.abspath(str(ts.file)),
                     sources=dict(ts.sources), targets=targets, fit_id=new_fit_id(),
                     model_error=model_error, chi2_total=chi2_total,
                     covariance_total=cov_total, trial_range=trial_range)
