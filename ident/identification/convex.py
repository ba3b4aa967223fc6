"""The convex start: a bounded, sign-constrained Gauss-Newton step from the prior (or given)
start, solved as a QP by cvxpy, on the forward simulator's objective (`forward_objective`).
cvxpy is imported where a step is taken: it costs about a second at start-up."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..errors import ManoeuvreError, UserError
from ..models.ship import Ship
from ..simulation import prepare, run_setup
from .data import DataPoint, table_value
from .finite import partial
from .space import ParameterSpace

START_FD_STEP = 1e-4  # forward-difference step of the start's Jacobian, in prior std


def forward_objective(ship: Ship, trials: Sequence, space: ParameterSpace,
                      data: Sequence[DataPoint], prior_weight: float, z: np.ndarray,
                      runs: dict | None = None) -> tuple[float, np.ndarray | None]:
    """The MAP objective evaluated with the forward simulator, and the whitened residuals.

    Returns
    -------
    objective : float
        Chi-square units; inf if a trial fails or a parameter is out of bounds.
    residuals : ndarray or None
        (target - model) / sigma per data point (None where the objective is inf).

    `runs`, a dict, receives {trial id: (RunSetup, SimulationResult)} of the simulations.
    """
    theta = space.values(z)
    try:
        s = ship.with_params(**theta)
    except UserError:
        return math.inf, None
    by_id = {t.id: t for t in trials}
    sims, res = {}, []
    for d in data:
        if d.trial not in sims:
            try:
                t = by_id[d.trial]
                setup = prepare(s, t.spec, conditions=t.conditions)
                sim = run_setup(setup)
                sims[d.trial] = sim.metrics
                if runs is not None:
                    runs[d.trial] = (setup, sim)
            except ManoeuvreError:
                return math.inf, None
        v = table_value(sims[d.trial], d.quantity, d.index)
        if v is None:
            return math.inf, None
        res.append((d.target - v) / d.sigma)
    res = np.array(res)
    return float(np.sum(res**2) + prior_weight * np.sum(np.asarray(z) ** 2)), res


_QPS = {}


def _start_qp(m, n):
    """The start QP for m residuals and n parameters, with its data as cvxpy Parameters:
    (problem, {name: Parameter}, step variable). Written in disciplined parametrised form
    (the products J dz and w |z|^2 each of a parameter and a variable), so cvxpy compiles it
    once per shape and later solves only substitute the data (about 4 times faster)."""
    import cvxpy as cp  # start-up cost: only where a start is computed

    if (m, n) not in _QPS:
        par = {"J": cp.Parameter((m, n)), "r": cp.Parameter(m), "z0": cp.Parameter(n),
               "lo": cp.Parameter(n), "hi": cp.Parameter(n), "w": cp.Parameter(nonneg=True),
               "trust": cp.Parameter(nonneg=True)}
        dz, model, z = cp.Variable(n), cp.Variable(m), cp.Variable(n)
        obj = cp.sum_squares(par["r"] - model) + par["w"] * cp.sum_squares(z)
        cons = [model == par["J"] @ dz, z == par["z0"] + dz, z >= par["lo"], z <= par["hi"],
                cp.abs(dz) <= par["trust"]]
        _QPS[(m, n)] = (cp.Problem(cp.Minimize(obj), cons), par, dz)
    return _QPS[(m, n)]


def convex_step(ship: Ship, trials: Sequence, space: ParameterSpace, data: Sequence[DataPoint],
                prior_weight: float, z0: np.ndarray, trust: float = 1.0,
                runs: dict | None = None) -> tuple[np.ndarray, dict]:
    """A bounded, sign-constrained Gauss-Newton step solved as a convex QP with cvxpy.

    At the start z0 the data residuals r and their sensitivities J (forward differences of the
    forward simulator, one run per parameter) define the model r + J dz. The QP minimises
    |r + J dz|^2 + w |z0 + dz|^2 subject to the parameter bounds (which carry the physical
    signs, e.g. Y_v <= 0, m_y >= 0) and a trust region |dz|_inf <= trust (prior stds). The
    step is accepted with the largest of 1, 1/2, 1/4, 1/8 that lowers the forward objective;
    otherwise z0 is kept.

    Returns
    -------
    z : ndarray
        The start, whitened.
    info : dict
        objective_before, objective_after, step (the fraction taken), method.

    `runs` (a dict) receives the simulations at z (see `forward_objective`), which the fit's
    initial guess then reuses.
    """
    import cvxpy as cp  # start-up cost: only where a start is computed

    runs = {} if runs is None else runs
    f0, r0 = forward_objective(ship, trials, space, data, prior_weight, z0, runs)
    info = {"objective_before": f0, "objective_after": f0, "step": 0.0, "method":
            "bounded Gauss-Newton QP (cvxpy), finite-difference Jacobian of the simulator"}
    if not math.isfinite(f0):
        return z0, info
    n = len(space.free)
    lo, hi = space.z_bounds_finite()

    def residuals(z):
        return forward_objective(ship, trials, space, data, prior_weight, z)[1]

    J = np.zeros((len(r0), n))
    for k in range(n):
        # one-sided differences (inward at an upper bound): their O(1e-4) relative error is
        # immaterial for a starting step that is checked against the forward objective, at
        # half the runs of central ones
        col = partial(residuals, z0, k, START_FD_STEP, r0, hi=hi[k], central=False)
        if col is None:
            return z0, info
        J[:, k] = -col  # residual = target - model, so d(model) = -d(residual)
    prob, par, dz = _start_qp(len(r0), n)
    for name, value in (("J", J), ("r", r0), ("z0", z0), ("lo", lo), ("hi", hi),
                        ("w", prior_weight), ("trust", trust)):
        par[name].value = value
    try:
        # the problem object is cached per shape (_start_qp): without this its solver starts
        # from the previous fit's solution, and the same fit repeated in one process started
        # 2e-6 apart and took 65, 73 and 58 least-squares iterations
        prob.solve(warm_start=False)
    except cp.error.SolverError:
        return z0, info
    if dz.value is None:
        return z0, info
    step = np.asarray(dz.value).ravel()
    for frac in (1.0, 0.5, 0.25, 0.125):
        z1 = np.clip(z0 + frac * step, lo, hi)
        runs1 = {}
        f1, _ = forward_objective(ship, trials, space, data, prior_weight, z1, runs1)
        if f1 < f0:
            info.update(objective_after=f1, step=frac)
            runs.clear()
            runs.update(runs1)
            return z1, info
    return z0, info
