"""One start of a fit, and several: `run_start(job, z0)` takes a start vector to a solved,
verified and analysed outcome (a function of the shared `StartJob` and the start alone, so
that the starts can be mapped in parallel: `fit(..., cluster=...)`), `draw_starts` draws
them, `best` keeps one.

The starts (CONTRACT: `--starts N`, `--seed S`): start 1 at the prior mean (or the given
start), the others drawn from the priors' means and stds, whatever the prior weight,
clipped to the bounds.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from .. import progress
from ..errors import ManoeuvreError, SolveError
from ..models.ship import Ship
from ..shooting import prepare_trial
from .analysis import Analysis, analyse
from .condensed import Condensed
from .convex import convex_step
from .multiple_shooting import ShootingNLP
from .problem import Problem
from .solvers.gauss_newton import solve_gauss_newton
from .solvers.ipopt import solve_ipopt
from .solvers.least_squares import LeastSquaresOptions, solve_least_squares
from .solvers.polish import polish
from .space import ParameterSpace
from .verification import verify

METHODS = ("shooting", "forward")
SOLVERS = ("gauss_newton", "ipopt")


@dataclass
class StartJob:
    """What every start of one fit shares.

    Attributes
    ----------
    ship : Ship
    trials : list of Trial
        The fitted trials.
    forward : set of str
        Ids of the trials fitted by forward simulation.
    space : ParameterSpace
    data : list of DataPoint
    prior_weight : float
    approach : dict
        Approach-speed priors {trial id: (mean, std)}.
    method : str
        "shooting" or "forward" (every trial forward-simulated: the baseline).
    solver : str
        For shooting: "gauss_newton" (the condensed, globalised Gauss-Newton) or "ipopt".
    options : dict
        The solvers' option dataclasses by name (gauss_newton, ipopt, least_squares, polish).
    convex_start : bool
        Take the convex start's step first.
    quiet : bool
    """

    ship: Ship
    trials: list
    forward: set
    space: ParameterSpace
    data: list
    prior_weight: float
    approach: dict
    method: str = "shooting"
    solver: str = "gauss_newton"
    options: dict = field(default_factory=dict)
    convex_start: bool = False
    quiet: bool = True

    @property
    def transcription(self) -> str:
        """fit.json's solver.method."""
        if not self.forward:
            return "multiple_shooting"
        return "forward" if all(t.id in self.forward for t in self.trials) else "mixed"


@dataclass
class StartOutcome:
    """One start's result: the solution (None where it failed), its records and its analysis
    at the solution. Plain data (no CasADi objects), so that it travels from a worker.

    Attributes
    ----------
    z0 : ndarray
        The start (prior-std units).
    w : ndarray or None
        The NLP's solution.
    report : SolverReport or None
        None when the start failed before solving.
    verification : dict or None
        The re-simulation's record (`verify`).
    start_info : dict
        The convex start's record (empty without it).
    wall_s : float
        s, the start from set-up to analysis.
    error : Exception, optional
        Why it failed.
    analysis : Analysis, optional
        The linearised statistics at the solution (`analyse`).
    model : ndarray, optional
        The model's value of every data point at the solution.
    """

    z0: np.ndarray
    w: np.ndarray | None
    report: object
    verification: dict | None
    start_info: dict
    wall_s: float
    error: Exception | None = None
    analysis: Analysis | None = None
    model: np.ndarray | None = None

    @property
    def converged(self) -> bool:
        return self.report is not None and bool(self.report.converged)

    @property
    def success(self) -> bool:
        return self.converged and bool((self.verification or {}).get("ok"))

    @property
    def objective(self) -> float:
        return float(self.report.objective) if self.report is not None else float("inf")

    def record(self, kept: bool) -> dict:
        """fit.json's `starts` entry."""
        obj = self.objective
        rec = {"objective": obj if np.isfinite(obj) else None, "success": self.success,
               "iterations": int(self.report.iterations) if self.report is not None else 0,
               "wall_s": self.wall_s, "kept": kept,
               "start": [float(v) for v in self.z0]}
        if self.start_info.get("pulled_toward_prior"):
            rec["pulled_toward_prior"] = self.start_info["pulled_toward_prior"]
        return rec


def draw_starts(space: ParameterSpace, n: int, seed: int | None, first: np.ndarray
                ) -> list[np.ndarray]:
    """n start vectors in z (prior-std units): `first`, then n - 1 draws from the priors
    (z standard normal), clipped to the bounds."""
    rng = np.random.default_rng(seed)
    out = [np.asarray(first, dtype=float)]
    lo, hi = space.z_lo, space.z_hi
    for _ in range(n - 1):
        # strictly inside the bounds: a start on a bound of zero (an added mass) is a ship,
        # but the forward differences of the convex start need room on one side
        out.append(np.clip(rng.standard_normal(len(space.free)), lo, hi))
    return out


def run_start(job: StartJob, z0: np.ndarray) -> StartOutcome:
    """Solve and verify the fit of `job` from the start z0; never raises for a failed solve
    (its outcome says so), but a trial whose events do not occur at the start raises
    ManoeuvreError (the caller decides whether that start may fail)."""
    t0 = time.perf_counter()
    z0 = np.asarray(z0, dtype=float)
    start_info, runs = {}, {}
    z = z0
    if job.convex_start:
        z, start_info = convex_step(job.ship, job.trials, job.space, job.data,
                                    job.prior_weight, z0, runs=runs)
    # clipped: a start on a bound of 0 maps onto it only to within rounding
    z, shoots, pulled = _shoots_at(job, z, runs)
    if pulled:
        start_info = {**start_info, "pulled_toward_prior": pulled}
    fwd = [t for t in job.trials if t.id in job.forward]
    problem = Problem(job.ship, job.space, job.data, job.prior_weight, shoots, fwd,
                      job.approach)
    nlp = ShootingNLP(problem)
    try:
        nlp, w, report = _solve(job, nlp, z)
    except SolveError as exc:
        return StartOutcome(z0, None, getattr(exc, "report", None), None, start_info,
                            time.perf_counter() - t0, exc)
    report.transcription = job.transcription
    report.forward_trials = [t.id for t in fwd]
    iz = np.flatnonzero(nlp.kinds == "z")
    model = np.asarray(nlp.model_values(w)).ravel()
    fitted = dict(zip(nlp.free, (float(v) for v in job.space.clipped(w[iz]))))
    progress.current().stage("verify (re-simulation)")
    ver = verify(job.ship, [s.trial for s in nlp.shoots] + list(nlp.forward_trials), fitted,
                 nlp.data, model)
    # analysed here, where the NLP is (a worker's start returns its numbers, not the NLP)
    stats = analyse(nlp, w)
    return StartOutcome(z0, w, report, ver, start_info, time.perf_counter() - t0,
                        analysis=stats, model=model)


#: a drawn start whose trials' events do not occur is moved toward the prior mean by these
#: fractions of its distance in turn (the first at which every event occurs is used)
PULL_FRACTIONS = (0.25, 0.5, 0.75, 0.875, 0.9375)


def _shoots_at(job, z, runs):
    """(z, the prepared shooting trials, pulled) at the start z. Where a trial's events do not
    occur at z (a draw far out in the priors' tails: a zig-zag whose yaw rate never turns),
    no transcription exists there, so the start is moved along the line to the prior mean
    (z = 0) by PULL_FRACTIONS of its distance until every event occurs: the start stays as
    far out as the model allows. `pulled` is the fraction used (0: none). The prior mean's
    own start, or one that no fraction rescues, raises ManoeuvreError naming the trial."""
    z = np.asarray(z, dtype=float)
    first = None
    for pulled in (0.0,) + (PULL_FRACTIONS if np.any(z) else ()):
        zk = (1.0 - pulled) * z
        p0 = job.ship.params.with_values(
            **dict(zip(job.space.free, map(float, job.space.clipped(zk))))).values
        shoots = []
        for t in job.trials:
            if t.id in job.forward:
                continue
            try:
                # the convex start's runs belong to z itself, not to a pulled start
                shoots.append(prepare_trial(job.ship, t, p0,
                                            run=None if pulled else runs.get(t.id)))
            except ManoeuvreError as exc:
                first = first or (f"trial {t.id}: its events do not occur with the "
                                  f"starting parameters: {exc}")
                break
        else:
            return zk, shoots, pulled
    raise ManoeuvreError(first + (" (nor on the way to the prior mean)" if np.any(z) else ""))


def _solve(job, nlp, z0):
    """(nlp, w, report) of one start: the condensed Gauss-Newton solver (the default), IPOPT
    and the polish after it, or for the forward baseline scipy's least squares and the
    polish. SolveError (its `report` attribute set) where the solve did not converge."""
    opts = job.options
    quiet = job.quiet
    # every trial forward-simulated (--method forward, or a file that lists them all): the
    # forward baseline, scipy's least squares and the polish
    if job.solver == "gauss_newton" and job.transcription != "forward":
        cond = Condensed(nlp.problem, nlp)
        pt, report = solve_gauss_newton(cond, z0, opts.get("gauss_newton"), quiet=quiet)
        if pt is not None:
            if not report.converged:
                raise _failure(report)
            return pt.nlp, pt.w, report
        # the constraints cannot be solved at the start, not even from the chained
        # intervals: IPOPT, which needs no feasible start, and the polish after it
        fallback = (f"the condensed Gauss-Newton solver could not solve the constraints at "
                    f"the start ({cond.failures.summary()}); IPOPT on the full NLP instead")
        try:
            nlp, w, report = _solve(replace(job, solver="ipopt"), nlp, z0)
        except SolveError as exc:
            if getattr(exc, "report", None) is not None:
                exc.report.fallback = fallback
                exc.solver = exc.report.to_dict()
            raise
        report.notes = [fallback] + report.notes
        report.fallback = fallback
        return nlp, w, report
    w0 = nlp.initial_guess(z0)
    if nlp.g.numel():
        w, report = solve_ipopt(nlp, w0, opts.get("ipopt"), quiet=quiet)
    else:  # every trial forward-simulated: no constraints
        w, report = solve_least_squares(nlp, w0, opts.get("least_squares"), quiet=quiet)
    if not report.success:
        w, report = polish(nlp, w, report, opts.get("polish"), quiet=quiet)
        if not report.converged and report.algorithm == "dogbox":
            first = report
            # from the same start: from dogbox's end point trf stopped at once (xtol)
            base = opts.get("least_squares") or LeastSquaresOptions()
            trf = LeastSquaresOptions(**{**vars(base), "algorithm": "trf"})
            w, report = solve_least_squares(nlp, w0, trf, quiet=quiet)
            w, report = polish(nlp, w, report, opts.get("polish"), quiet=quiet)
            report.notes.append(f"least squares by dogbox ended short of a minimum "
                                f"({first.status}; polish: {first.polish['reason']}); "
                                "trust-region-reflective least squares from the same start")
            report.iterations += first.iterations
            report.wall_s += first.wall_s
        if report.converged:
            what = ("IPOPT stopped with" if report.method == "ipopt"
                    else "scipy's least-squares solver stopped with")
            report.notes.append(f"{what} {report.polish['ipopt_status']} after "
                                f"{report.iterations} iterations (objective "
                                f"{report.polish['objective_before']:.8g}); a reduced-space "
                                f"Newton polish {report.polish['reason']}")
    if not report.converged:
        raise _failure(report)
    return nlp, w, report


def _failure(report):
    """The SolveError of a report that did not converge (its `solver` the record)."""
    what = {"ipopt": "IPOPT", "gauss_newton": "the condensed Gauss-Newton solver"}.get(
        report.method, "the fit")
    why = f"; polish: {report.polish['reason']}" if report.polish is not None else ""
    und = (report.gauss_newton or {}).get("undetermined") or []
    if und:
        sv = (report.gauss_newton or {}).get("singular_values") or []
        why += ("; the data do not determine " + ", ".join(und) + " (singular values "
                + ", ".join(f"{v:.3g}" for v in sv) + " sigma per prior std): fix them, "
                "give them a prior, or add data")
    err = SolveError(f"{what} did not converge: {report.status} after {report.iterations} "
                     f"iterations{why}")
    err.solver = report.to_dict()
    err.report = report
    return err


def best(outcomes: list[StartOutcome]) -> StartOutcome:
    """The start kept: the lowest objective among those that succeeded (converged and
    verified), else among those that converged, else the first."""
    for group in ([o for o in outcomes if o.success], [o for o in outcomes if o.converged]):
        if group:
            return min(group, key=lambda o: o.objective)
    return outcomes[0]
