"""Maximum a-posteriori fit of model parameters to trial tables by multi-phase direct
multiple shooting (shipident.shooting) and IPOPT. Trials listed as forward are fitted by forward
simulation inside the same NLP (`_Forward`); when every trial is, the problem has no states
and is solved as bounded least squares (`_NLP.solve_least_squares`). A reduced-space Newton
polish (`_NLP.polish`) finishes or confirms convergence where the solver stopped short.

Objective: sum over the fitted table values of ((measured - model) / sigma)^2 plus
prior_weight * sum over free parameters of ((theta - prior mean) / prior std)^2. The free
parameters are written theta = mean + std * z, so every decision variable is of order one;
bounds where physics requires them come from the ship's parameter set.

After IPOPT: the constrained Gauss-Newton covariance. With y the states, phase durations and
steady-approach unknowns, the constraints c(z, y) = 0 fix y given z, so dy/dz = -c_y^-1 c_z
and the whitened residuals have the reduced Jacobian J = r_z + r_y dy/dz. The covariance of
z is (J^T J)^-1 (prior rows included), of theta diag(std) C_z diag(std); a parameter at an
active bound is held fixed in it and flagged. Effective degrees of freedom: data count minus
the trace of the data block of the hat matrix J C J^T. Identifiability: singular values of
the data block of J in prior-std units; a direction whose singular value is below
IDENT_THRESHOLD moves the data by less than that many sigma per prior std: the data cannot
determine it, and the parameters with a large share in it are named.

Verification: every trial is re-simulated with the forward simulator at the fitted values and
compared with the NLP's boundary quantities; beyond the tolerance the fit is unverified. The
same runs give the Froude range over which speed-dependent derivatives are checked for a
change of sign (`speed_dependence`).
"""

import math
import os
import platform
import sys
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
import scipy
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .errors import ManoeuvreError, SolveError, UserError
from .registry import METRICS, default_sigma
from .shooting import (
    FITTABLE,
    M_SUB,
    TAU_MAX,
    TAU_MIN,
    TRACK,
    approach_speed_free,
    boundary_function,
    interval_functions,
    prepare_trial,
)
from .simulation import prepare, run_setup, simulate

IDENT_THRESHOLD = 0.1  # singular value (data sigma per prior std) below which a direction is undetermined
PRIOR_REL = 0.3  # default prior std: 30 % of the nominal value ...
PRIOR_ABS_MIN = 0.01  # ... but at least this (in the parameter's unit)
SOLVER_OPTIONS = {}  # extra nlpsol options (benchmarks, experiments)
GAUSS_NEWTON = True  # Gauss-Newton Hessian of the Lagrangian instead of the exact one
#: The row of a forward-simulated trial that holds its steady approach speed (m/s), for an
#: approach-speed prior (fit.priors "u0:TRIAL"); not a registry quantity.
APPROACH_ROW = "approach_speed"
FORWARD_FD_STEP = 1e-3  # central-difference step of a forward-simulated trial, in prior std
POLISH_MAX_STEPS = 10  # reduced-space Newton steps after IPOPT stopped short (see _NLP.polish)
# the polish has converged when the estimated distance to the minimum, EDM = decrement / 2,
# is below MINUIT's default criterion for a chi-square objective (MIGRAD: EDM < 0.001 x
# tolerance 0.1 x UP 1), i.e. the parameters within about 0.014 posterior std of it
POLISH_DECREMENT = 2e-4
POLISH_FD_STEP = 1e-4  # central-difference step of the reduced Hessian, in prior std
#: The same where a trial is forward-simulated: its gradient is itself differenced (step
#: FORWARD_FD_STEP), and a Hessian step three times that keeps the simulator's noise out of
#: the curvature. At the catamaran's all-forward optimum the smallest eigenvalue came out
#: -3.3 with 1e-4 (noise), -1.5 with 3e-3 and -42 with 1e-2 (truncation: the objective is far
#: from quadratic, its curvature along that direction 23 at 0.03 std and 930 at 0.3), while
#: the objective rises along that eigenvector both ways.
POLISH_FD_STEP_FORWARD = 3e-3
VERIFY_REL, VERIFY_SIGMA = 2e-3, 0.05  # verification: |NLP - simulator| <= max(rel |value|, k sigma)
#: Fraction of a run's largest speed below which its rows do not count in the Froude range of
#: the speed-dependent derivatives (`speed_dependence`): there the hull forces, which scale
#: with U^2, are below 6 % of their full-speed size (a stop's or a start's last/first rows).
SPEED_RANGE_FLOOR = 0.25


@dataclass
class DataPoint:
    trial: str
    quantity: str
    index: int | None
    target: float
    sigma: float
    kind: str


@dataclass
class FitResult:
    """The outcome of a fit. `parameters` maps name -> dict(value, std, unit, prior, bounds,
    at_bound); see `to_json` for the contract's fit.json."""

    trialset: str
    ship: str
    case: int | None
    free: list
    overrides: dict
    parameters: dict
    covariance: np.ndarray
    correlation: np.ndarray
    residuals: list
    solver: dict
    identifiability: dict
    verification: dict
    chi2: float
    dof_effective: float
    prior_weight: float
    start: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    command: str = ""
    trialset_file: str = ""
    sources: dict = field(default_factory=dict)
    targets: dict = field(default_factory=dict)  # the trial file's fit.targets

    @property
    def success(self):
        converged = self.solver.get("converged", self.solver.get("ipopt_success"))
        return bool(converged) and bool(self.verification.get("ok"))

    def values(self):
        """{name: fitted value} of the free parameters."""
        return {n: self.parameters[n]["value"] for n in self.free}

    def std(self):
        return {n: self.parameters[n]["std"] for n in self.free}

    def to_pandas(self):
        """(parameters DataFrame, residuals DataFrame)."""
        import pandas as pd

        par = pd.DataFrame([{"name": n, **{k: v for k, v in d.items() if k != "prior"},
                             "prior_mean": d["prior"]["mean"], "prior_std": d["prior"]["std"]}
                            for n, d in self.parameters.items()])
        return par, pd.DataFrame(self.residuals)

    def __iter__(self):  # values, std = fit(...)
        return iter((self.values(), self.std()))

    def to_json(self):
        """The contract's fit.json record."""
        solver = dict(self.solver)
        solver["success"] = self.success
        return {
            "trialset": self.trialset, "ship": self.ship, "case": self.case,
            "free": list(self.free), "overrides": dict(self.overrides),
            "parameters": self.parameters,
            "covariance": {"names": list(self.free), "matrix": self.covariance.tolist()},
            "correlation": {"names": list(self.free), "matrix": self.correlation.tolist()},
            "residuals": self.residuals, "solver": solver,
            "identifiability": self.identifiability, "verification": self.verification,
            "chi2": self.chi2, "dof_effective": self.dof_effective,
            "prior_weight": self.prior_weight, "start": self.start, "notes": self.notes,
            "command": self.command, "trialset_file": self.trialset_file,
            "sources": self.sources, "targets": self.targets, "versions": versions(),
        }


def versions():
    from . import __version__

    return {"shipident": __version__, "python": platform.python_version(),
            "casadi": ca.__version__, "numpy": np.__version__, "scipy": scipy.__version__}


# -- problem set-up ----------------------------------------------------------------------------
def _table_value(metrics, quantity, index):
    """A simulator's value of one table entry: metrics[quantity], its index-th element (1-based)
    for a list quantity; None where the run does not give it."""
    v = metrics.get(quantity)
    if isinstance(v, list):
        return v[index - 1] if index and index <= len(v) else None
    return v


def _forward_ids(spec, forward):
    """The trial ids fitted by forward simulation: `forward`, or the file's fit.forward."""
    return set(spec.get("forward") or ()) if forward is None else set(forward)


def select_data(ts, trials, kinds, forward=(), soft=()):
    """The table values to fit, as DataPoints, for quantities of the given kinds, and the
    list of (trial, quantity) left out because the transcription cannot express them at phase
    boundaries yet (reported in the result's notes, never silently). A trial in `forward` is
    fitted by forward simulation, so any quantity the simulator reports can be fitted; a
    (trial, quantity) in `soft` is fitted whatever its kind (a soft target: the record's own,
    wide sigma)."""
    data, skipped = [], []
    for t in trials:
        for q in t.measured:
            if q.kind not in kinds and (t.id, q.quantity) not in soft:
                continue
            if t.id not in forward and q.quantity not in FITTABLE.get(t.spec.kind, ()):
                skipped.append(f"{t.id}:{q.quantity}")
                continue
            sigma = q.sigma if q.sigma is not None else default_sigma(q.quantity, q.target)
            data.append(DataPoint(t.id, q.quantity, q.index, q.target, sigma, q.kind))
    return data, skipped


def priors_for(ship, free, spec=None):
    """(mean, std) per free parameter: the ship's built-in value and PRIOR_REL of it (at least
    PRIOR_ABS_MIN for a non-dimensional one; for a nominal-zero parameter with bounds, a
    twentieth of its range), unless `spec` (a trial file's fit.priors) gives std or rel.

    The floor is for non-dimensional coefficients only: in a dimensional unit 0.01 means
    nothing (a jet's 0.0017 m3/s/rpm got a prior std six times its value, and the fit's
    scaling with it)."""
    spec = spec or {}
    out = {}
    for name in free:
        if name not in ship.params:
            raise UserError(f"ship {ship.name!r} has no parameter {name!r}; see "
                            f"`shipident params {ship.name}`")
        par = ship.params[name]
        mean = par.value
        floor = PRIOR_ABS_MIN if par.unit in ("-", "") else 0.0
        std = max(PRIOR_REL * abs(mean), floor)
        if mean == 0 and par.lo is not None and par.hi is not None:
            # a correction with nominal 0 (a Froude-number coefficient, say): a twentieth of
            # its physical range, since 30 % of zero says nothing
            std = max(std, (par.hi - par.lo) / 20)
        given = spec.get(name) or {}
        if "std" in given:
            std = float(given["std"])
        elif "rel" in given:
            std = max(float(given["rel"]) * abs(mean), floor)
        if "mean" in given:
            mean = float(given["mean"])
        if not std > 0 or not math.isfinite(std):
            raise UserError(f"prior of {name}: std must be positive, got {std}")
        out[name] = (mean, std)
    return out


def approach_priors(ts, spec):
    """{trial id: (mean, std) in m/s} from fit.priors entries `u0:TRIAL: {mean, std}` (speeds
    as numbers in m/s or strings with a unit, "22 kn"): a Gaussian prior on an approach speed
    the trial does not give (it then follows from the fitted propulsion at the given rpm)."""
    from .conditions import _speed

    out = {}
    for key, val in spec.items():
        key = str(key)
        if not key.startswith("u0:"):
            continue
        tid = key[3:]
        ts.trial(tid)  # UserError if there is no such trial
        if not isinstance(val, dict) or "mean" not in val or "std" not in val:
            raise UserError(f"{ts.file}: fit.priors {key}: needs mean and std")
        mean, std = _speed(val["mean"], key), _speed(val["std"], key)
        if not std > 0:
            raise UserError(f"{ts.file}: fit.priors {key}: std must be positive")
        out[tid] = (mean, std)
    return out


class _Progress(ca.Callback):
    """IPOPT's iterations condensed to one line on stderr."""

    def __init__(self, nx, ng, np_, quiet):
        ca.Callback.__init__(self)
        self.nx, self.ng, self.np_, self.quiet, self.iter = nx, ng, np_, quiet, 0
        self.construct("progress", {})

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        n = ca.nlpsol_out(i)
        if n in ("f",):
            return ca.Sparsity.scalar()
        if n in ("x", "lam_x"):
            return ca.Sparsity.dense(self.nx)
        if n in ("g", "lam_g"):
            return ca.Sparsity.dense(self.ng)
        return ca.Sparsity.dense(self.np_) if n == "lam_p" else ca.Sparsity(0, 0)

    def eval(self, arg):
        self.iter += 1
        if not self.quiet:
            f = float(arg[ca.nlpsol_out().index("f")])
            sys.stderr.write(f"\r  ipopt iteration {self.iter:4d}  objective {f:.6g}   ")
            sys.stderr.flush()
        return [0]


def _theta_bounds(ship, free):
    """(lo, hi) arrays of the free parameters' own bounds, +-inf where a side is open."""
    pars = [ship.params[n] for n in free]
    return (np.array([-np.inf if p.lo is None else p.lo for p in pars], dtype=float),
            np.array([np.inf if p.hi is None else p.hi for p in pars], dtype=float))


class _Forward(ca.Callback):
    """One trial fitted by single shooting: its table values (in `rows` order, (quantity,
    index) pairs) from the forward simulator as a function of the whitened parameters z,
    with finite-difference derivatives (`_ForwardJacobian`).

    For trials whose model is not smooth enough for multiple shooting: the RoRo crash
    stops, where the crash-stop program's latch, the governor's idle floor and the pitch
    actuator's rate limit switch inside the intervals and IPOPT, given their exact but
    switching interval Jacobians, oscillated for 300 iterations. The simulator integrates
    through the switches with its own step, and differences taken over a finite step are
    steadier than the pointwise derivatives. Also what fits a quantity no phase boundary
    holds (the time to zero pitch). A run that fails (an event never reached) returns NaN,
    which IPOPT treats as an evaluation error and steps back from."""

    def __init__(self, name, ship, trial, free, mean, std, rows, lo, hi):
        ca.Callback.__init__(self)
        self.ship, self.trial, self.free, self.rows = ship, trial, list(free), list(rows)
        self.mean, self.std = np.asarray(mean), np.asarray(std)
        self.lo, self.hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        # z on a bound maps onto it only to within rounding, and a value 1e-18 beyond (an
        # added mass of -1e-18) is refused as not a ship
        self.theta_lo, self.theta_hi = _theta_bounds(ship, self.free)
        self.cache = {}
        self.jac = None  # the Jacobian callback must outlive the graph that calls it
        self.construct(name, {})

    def get_n_in(self):
        return 1

    def get_n_out(self):
        return 1

    def get_sparsity_in(self, i):
        return ca.Sparsity.dense(len(self.free))

    def get_sparsity_out(self, i):
        return ca.Sparsity.dense(len(self.rows))

    def values(self, z):
        """The trial's values at z (NaN where the run fails), cached."""
        key = tuple(np.round(np.asarray(z, dtype=float).ravel(), 14))
        if key in self.cache:
            return self.cache[key]
        out = np.full(len(self.rows), np.nan)
        try:
            theta = np.clip(self.mean + self.std * np.asarray(key), self.theta_lo,
                            self.theta_hi)
            s = self.ship.with_params(**dict(zip(self.free, theta)))
            res = simulate(s, self.trial.spec, conditions=self.trial.conditions)
            # the steady approach speed (m/s) is a row too where it has a prior
            metrics = dict(res.metrics, **{APPROACH_ROW: res.u0})
            for k, (q, index) in enumerate(self.rows):
                v = _table_value(metrics, q, index)
                if v is not None:
                    out[k] = v
        except (ManoeuvreError, UserError):
            pass
        if len(self.cache) > 256:
            self.cache.clear()
        self.cache[key] = out
        return out

    def jacobian(self, z):
        """d values / d z by central differences of step FORWARD_FD_STEP, one-sided where a
        parameter is within a step of its bound (a parameter beyond its bound is not a ship,
        e.g. a reversing-bucket efficiency above 1) or where one side's run fails."""
        z = np.asarray(z, dtype=float).ravel()
        J = np.full((len(self.rows), z.size), np.nan)
        h = FORWARD_FD_STEP
        f0 = self.values(z)
        for k in range(z.size):
            e = np.zeros(z.size)
            e[k] = h
            up = self.values(z + e) if z[k] + h <= self.hi[k] else None
            dn = self.values(z - e) if z[k] - h >= self.lo[k] else None
            ok_up = up is not None and np.all(np.isfinite(up))
            ok_dn = dn is not None and np.all(np.isfinite(dn))
            if ok_up and ok_dn:
                J[:, k] = (up - dn) / (2 * h)
            elif ok_up:
                J[:, k] = (up - f0) / h
            elif ok_dn:
                J[:, k] = (f0 - dn) / h
        return J

    def eval(self, arg):
        return [ca.DM(self.values(np.asarray(arg[0]).ravel()))]

    def has_jacobian(self):
        return True

    def get_jacobian(self, name, inames, onames, opts):
        self.jac = _ForwardJacobian(name, self, opts)
        return self.jac


class _ForwardJacobian(ca.Callback):
    """The Jacobian of a `_Forward` (inputs z and its nominal output, as CasADi asks)."""

    def __init__(self, name, forward, opts):
        ca.Callback.__init__(self)
        self.forward = forward
        self.construct(name, opts)

    def get_n_in(self):
        return 2

    def get_n_out(self):
        return 1

    def get_sparsity_in(self, i):
        f = self.forward
        return ca.Sparsity.dense(len(f.free)) if i == 0 else ca.Sparsity(len(f.rows), 1)

    def get_sparsity_out(self, i):
        return ca.Sparsity.dense(len(self.forward.rows), len(self.forward.free))

    def eval(self, arg):
        return [ca.DM(self.forward.jacobian(np.asarray(arg[0]).ravel()))]


def _abs_eig(lam):
    """|eigenvalues| floored at 1e-8 of the largest: the Newton step of an indefinite or
    singular Hessian made a descent direction (Gill, Murray & Wright 1981, sec. 4.4.2)."""
    return np.maximum(np.abs(lam), 1e-8 * max(1.0, np.abs(lam).max()))


def _bounded_newton_step(H, g, z, lo, hi, dz):
    """The Newton step dz = -H^-1 g made to respect lo <= z + dz <= hi by an active set:
    every component the full step would carry beyond a bound is moved onto that bound and
    the step of the others re-solved with it fixed there, until no free component leaves
    the box (projected Newton, Bertsekas 1982, SIAM J. Control Optim. 20:221-246). Without
    it the line search shortens the whole step to the first bound, a parameter heading for
    its bound only halves its distance each step, and the polish crawls (the catamaran with
    its added masses free: ten steps, step lengths 5e-3 down to 1e-5)."""
    free = np.ones(len(z), dtype=bool)
    dz = np.asarray(dz, dtype=float).copy()
    for _ in range(len(z)):
        out = free & ((z + dz < lo) | (z + dz > hi))
        if not out.any():
            break
        free &= ~out
        dz[out] = np.clip(z + dz, lo, hi)[out] - z[out]
        fi, ci = np.flatnonzero(free), np.flatnonzero(~free)
        if fi.size:
            lam, V = np.linalg.eigh(H[np.ix_(fi, fi)])
            rhs = g[fi] + H[np.ix_(fi, ci)] @ dz[ci]
            dz[fi] = -(V @ ((V.T @ rhs) / _abs_eig(lam)))
    return dz


class _NLP:
    """The multiple-shooting NLP of several trials sharing one ship's parameters (and, for
    trials listed as forward, their values by single shooting: `_Forward`)."""

    def __init__(self, ship, shootings, free, priors, data, prior_weight, approach_priors=None,
                 forward_trials=()):
        self.ship, self.shoots, self.free, self.data = ship, shootings, list(free), data
        self.forward_trials = list(forward_trials)
        self.prior_weight = float(prior_weight)
        nfree = len(free)
        self.mean = np.array([priors[n][0] for n in free])
        self.std = np.array([priors[n][1] for n in free])
        # the track length is a state only if a fitted quantity needs it
        fwd_ids = {t.id for t in self.forward_trials}
        track = any(d.quantity in TRACK for d in data if d.trial not in fwd_ids)
        self.phi, self.phi_jac = interval_functions(
            ship.rhs, [ship.params.names.index(n) for n in free], track=track)
        names = list(ship.state_names)
        iu = names.index("u")
        nx = len(names)
        nxa = self.nxa = nx + track
        z = ca.MX.sym("z", nfree)
        theta = ca.DM(self.mean) + ca.DM(self.std) * z
        # The graph is built with few, vectorised MX operations: each costs tens of
        # microseconds in Python, and the solver's set-up (its symbolic constraint Jacobian)
        # grows with the number of nodes.
        base = ca.DM(np.asarray(ship.params.values, dtype=float))
        p = ca.MX(base)
        p[[ship.params.names.index(n) for n in free]] = theta
        w_parts, lbw, ubw, kinds = [z], [], [], []
        lbw += [(ship.params[n].lo - m) / s if ship.params[n].lo is not None else -np.inf
                for n, m, s in zip(free, self.mean, self.std)]
        ubw += [(ship.params[n].hi - m) / s if ship.params[n].hi is not None else np.inf
                for n, m, s in zip(free, self.mean, self.std)]
        kinds += ["z"] * nfree
        g, shots = [], []  # constraints other than continuity; the trials' intervals
        idx = {n: k for k, n in enumerate(names)}
        n_idx = list(ship.control_names).index("n_cmd")
        models, layout = [], {}  # boundary quantities per trial; (trial, quantity) -> rows
        self.trial_vars = {}
        for ts in shootings:
            su, tid = ts.setup, ts.trial.id
            T0, N = np.asarray(ts.T0, dtype=float), np.asarray(ts.N, dtype=int)
            nph, K = len(T0), int(N.sum())
            tau = ca.MX.sym(f"tau_{tid}", nph)
            Xs = ca.MX.sym(f"X_{tid}", nxa, K)  # nodes 1..K, scaled
            x_scale = ts.x_scale[:nxa]
            X = Xs * x_scale[:, None]
            x_init = np.concatenate((su.x0, [0.0]))[:nxa]
            extra = []
            u0_var = n_var = uf_var = None
            x_first = ca.DM(x_init)
            approach = su.protocol.start == "approach"
            if approach and not ts.u0_fixed and not ts.n_free:
                u0_var = ca.MX.sym(f"u0_{tid}")
                x_first = ca.vertcat(ca.DM(x_init[:iu]), u0_var * su.U0, ca.DM(x_init[iu + 1:]))
                extra.append((u0_var, 0.05, 5.0, "u0"))
            if approach and ts.n_free:
                n_var = ca.MX.sym(f"n_{tid}")
                extra.append((n_var, 0.05, 10.0, "n"))
            phase = np.repeat(np.arange(nph), N)  # the phase of each interval
            ends = (np.cumsum(N) - 1).tolist()  # the last node of each phase
            Uc = np.asarray(ts.controls, dtype=float)[phase].T
            U = ca.DM(Uc) if n_var is None else ca.vertcat(
                ca.DM(Uc[:n_idx]), ca.repmat(n_var * su.n, 1, K), ca.DM(Uc[n_idx + 1:]))
            # the sub-step of each interval, T0_j tau_j / (N_j M_SUB), as one sparse product
            Hmap = ca.DM(ca.Sparsity.triplet(nph, K, phase.tolist(), list(range(K))),
                         (T0 / (N * M_SUB))[phase])
            H = ca.mtimes(tau.T, Hmap)
            # the intervals of all trials go through one mapped call (below)
            shots.append((ca.horzcat(x_first, X[:, :K - 1]), U, H, X,
                          np.repeat(np.asarray(su.e, dtype=float)[:, None], K, axis=1),
                          np.repeat(x_scale[:, None], K, axis=1)))
            if any(ph.event.of_final is not None for ph in su.protocol.phases):
                # the steady final speed of an acceleration follows the parameters: a variable
                # held by the surge balance of a straight run at that speed
                U_final0 = su.protocol.phases[-1].event.level / su.protocol.phases[-1].event.of_final
                uf_var = ca.MX.sym(f"uf_{tid}")
                x_f = ca.vertcat(uf_var * U_final0, ca.DM(x_init[1:nx]))
                xd_f = ship.rhs(x_f, ca.DM(ts.controls[-1]), p, ca.DM(su.e))
                g.append(xd_f[iu] * ship.L / U_final0**2)
                extra.append((uf_var, 0.05, 5.0, "uf"))
            # events at the phase ends: a state at its level (one gather for all of them), or
            # the speed at a level, possibly a fraction of the final speed
            flat, level, scale = [], [], []
            for j, ph in enumerate(su.protocol.phases):
                ev = ph.event
                if ev.expr == "U":
                    xe = X[:, ends[j]]
                    val = ca.sqrt(xe[idx["u"]] ** 2 + xe[idx["v"]] ** 2)
                    lev = ev.level if ev.of_final is None else ev.of_final * uf_var * U_final0
                    g.append((val - lev) / su.U0)
                else:
                    flat.append(ends[j] * nxa + idx[ev.expr])
                    level.append(ev.level)
                    scale.append(x_scale[idx[ev.expr]])
            if flat:
                g.append((X[flat] - ca.DM(level)) / ca.DM(scale))
            # steady approach: surge balance at the first node
            if u0_var is not None or n_var is not None:
                u_first = np.asarray(ts.controls[0], dtype=float).copy()
                u_first[0] = 0.0  # rudder amidships and zero rate of turn before the order
                if n_var is not None:
                    u_first = ca.vertcat(ca.DM(u_first[:n_idx]), n_var * su.n,
                                         ca.DM(u_first[n_idx + 1:]))
                xd = ship.rhs(x_first[:nx], u_first, p, ca.DM(su.e))
                g.append(xd[iu] * ship.L / su.U0**2)
            # decision variables of this trial
            w_parts += [tau, ca.vec(Xs)]
            lbw += [TAU_MIN] * nph + [-np.inf] * (nxa * K)
            ubw += [TAU_MAX] * nph + [np.inf] * (nxa * K)
            kinds += ["tau"] * nph + ["x"] * (nxa * K)
            for var, lo_, hi_, kind in extra:
                w_parts.append(var)
                lbw.append(lo_)
                ubw.append(hi_)
                kinds.append(kind)
            bq, rows = boundary_function(ts.trial.spec, ts.side, ship.L, names, nph, track)
            U0 = (u0_var * su.U0) if u0_var is not None else su.U0
            start = sum(m.numel() for m in models)
            models.append(bq(X[:, ends], ca.cumsum(ca.DM(T0) * tau), U0))
            for q, k in rows.items():
                layout[tid, q] = [start + i for i in k] if isinstance(k, list) else start + k
            self.trial_vars[tid] = (tau, Xs, u0_var, n_var, uf_var)
        self.forwards = []  # the callbacks must outlive the graph that calls them
        forward_u0 = {}  # trial id -> its simulated approach speed (m/s), for its prior
        for t in self.forward_trials:
            pts = [d for d in data if d.trial == t.id]
            rows = list(dict.fromkeys((d.quantity, d.index) for d in pts))
            if t.id in (approach_priors or {}) and approach_speed_free(ship, t):
                rows.append((APPROACH_ROW, None))
            cb = _Forward(f"forward_{len(self.forwards)}", ship, t, free, self.mean, self.std,
                          rows, lbw[:nfree], ubw[:nfree])
            self.forwards.append(cb)
            start = sum(m.numel() for m in models)
            out = cb(z)
            if rows[-1][0] == APPROACH_ROW:
                forward_u0[t.id] = out[len(rows) - 1]
            models.append(out)
            for k, (q, index) in enumerate(rows):
                if index:
                    lst = layout.setdefault((t.id, q), [])
                    lst.extend([None] * (index - len(lst)))
                    lst[index - 1] = start + k
                else:
                    layout[t.id, q] = start + k
        self.w = ca.vertcat(*w_parts)
        self.kinds = np.array(kinds)
        self.lbw, self.ubw = np.array(lbw, dtype=float), np.array(ubw, dtype=float)
        g_other = ca.vertcat(*g) if g else ca.MX(0, 1)
        if shots:
            # continuity X_{k+1} = Phi(X_k) of every interval of every trial, scaled
            Xprev, U, H, X = (ca.horzcat(*[s[i] for s in shots]) for i in range(4))
            E, S = (ca.DM(np.hstack([s[i] for s in shots])) for i in (4, 5))
            args = (Xprev, U, theta, base, E, H)
            self.g = ca.vertcat(ca.vec((self.phi.map(U.size2())(*args) - X) / S), g_other)
            # the same constraints and their Jacobian from one pass of the interval Jacobians
            Y, J = self._continuity_jacobian(args, X, S)
            self.g_jac = ca.vertcat(ca.vec((Y - X) / S), g_other)
            self.jac_g = ca.vertcat(J, ca.jacobian(g_other, self.w))
        else:  # every trial by forward simulation: no constraints
            self.g = self.g_jac = g_other
            self.jac_g = ca.MX(0, self.w.numel())
        self.lbg = self.ubg = np.zeros(self.g.numel())
        sel = []
        for d in data:
            k = layout[d.trial, d.quantity]
            sel.append(k[d.index - 1] if isinstance(k, list) else k)
        model = ca.vertcat(*models)[sel] if data else ca.MX(0, 1)
        targets = ca.DM([d.target for d in data]) if data else ca.DM(0, 1)
        sigmas = ca.DM([d.sigma for d in data]) if data else ca.DM(0, 1)
        self.r_data = (targets - model) / sigmas
        prior_rows = [z]
        self.approach_priors = {}
        for tid, (mean_u, std_u) in (approach_priors or {}).items():
            if tid in forward_u0:
                prior_rows.append((forward_u0[tid] - mean_u) / std_u)
                self.approach_priors[tid] = (mean_u, std_u)
                continue
            var = self.trial_vars.get(tid, (None,) * 5)[2]
            if var is None:
                raise UserError(f"fit.priors u0:{tid}: trial {tid} has no free approach speed "
                                "(its u0 is given, or it is not fitted)")
            su = next(t.setup for t in shootings if t.trial.id == tid)
            prior_rows.append((var * su.U0 - mean_u) / std_u)
            self.approach_priors[tid] = (mean_u, std_u)
        self.r_prior = math.sqrt(self.prior_weight) * ca.vertcat(*prior_rows)
        self.r = ca.vertcat(self.r_data, self.r_prior)
        self.z = z
        self.model_values = ca.Function("model", [self.w], [model])

    def _continuity_jacobian(self, args, X, S):
        """(Phi(args), the Jacobian of vec((Phi(args) - X) / S) with respect to w), assembled
        from the mapped interval Jacobians.

        CasADi's own Jacobian of a mapped call costs about 0.2 ms per interval to build
        (60-100 ms for the benchmark's 336 intervals, most of the solver's set-up). Here each
        interval's Jacobian block with respect to its state, controls and sub-step is read as
        one block of a block-diagonal matrix (the mapped outputs, side by side, have the
        nonzeros of that matrix in its order), the blocks with respect to the shared
        parameters are stacked, and the chain rule to w goes through the constant Jacobians
        of the interval inputs, all linear in w. tests/test_fit.py checks the result against
        CasADi's Jacobian."""
        K = int(S.size2())
        nxa = int(S.size1())
        Y, *blocks = self.phi_jac.map(K)(*args)
        diff = [0, 1, 2, 5]  # the blocks' inputs: x, u, q and h (p and e are constants)
        # the interval inputs and X are linear in w: their Jacobians are constants
        lin = [ca.vec(args[i]) for i in diff] + [ca.vec(X)]
        D = ca.evalf(ca.jacobian(ca.vertcat(*lin), self.w))
        rows = np.cumsum([0] + [v.numel() for v in lin]).tolist()
        dY = 0
        for n, i in enumerate(diff):
            b = self.phi_jac.sparsity_out(n + 1)
            r, c = (np.asarray(v) for v in b.get_triplet())
            k = np.repeat(np.arange(K), len(r))
            if i != 2:  # per interval: block diagonal
                sp_i = ca.Sparsity.triplet(nxa * K, b.size2() * K, (np.tile(r, K) + nxa * k)
                                           .tolist(), (np.tile(c, K) + b.size2() * k).tolist())
                d = ca.sparsity_cast(blocks[n], sp_i)
            else:  # shared by all intervals (the parameters): blocks stacked
                sp_i = ca.Sparsity.triplet(nxa * K, b.size2(), (np.tile(r, K) + nxa * k)
                                           .tolist(), np.tile(c, K).tolist())
                colind, nnz = np.asarray(b.colind()), b.nnz()
                perm = np.concatenate([(np.arange(K)[:, None] * nnz + np.arange(
                    colind[j], colind[j + 1])).ravel() for j in range(b.size2())])
                d = ca.sparsity_cast(blocks[n].nz[perm.tolist()], sp_i)
            dY = dY + ca.mtimes(d, D[rows[n]:rows[n + 1], :])
        return Y, ca.mtimes(ca.diag(1 / ca.vec(S)), dY - D[rows[-2]:, :])

    def initial_guess(self, z0):
        parts, nxa = [np.asarray(z0, dtype=float)], self.nxa
        for ts in self.shoots:
            parts.append(np.ones(len(ts.T0)))
            parts.append((ts.guess[:nxa, 1:] / ts.x_scale[:nxa, None]).ravel(order="F"))
            tau, Xs, u0_var, n_var = self.trial_vars[ts.trial.id][:4]
            if u0_var is not None:
                parts.append([1.0])
            if n_var is not None:
                parts.append([1.0])
            if self.trial_vars[ts.trial.id][4] is not None:
                parts.append([1.0])
        return np.concatenate(parts)

    def solve(self, w0, quiet=False, max_iter=300):
        f = ca.sumsqr(self.r)
        nlp = {"x": self.w, "f": f, "g": self.g}
        cb = _Progress(self.w.numel(), self.g.numel(), 0, quiet)
        opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                "ipopt.max_iter": max_iter, "ipopt.tol": 1e-10,
                "ipopt.acceptable_tol": 1e-7, "iteration_callback": cb}
        opts["jac_g"] = self._jac_g()
        if GAUSS_NEWTON:
            opts["hess_lag"] = self._gauss_newton_hessian()
        opts.update(SOLVER_OPTIONS)
        tb = time.perf_counter()
        solver = ca.nlpsol("fit", "ipopt", nlp, opts)
        self.build_s = time.perf_counter() - tb
        t0 = time.perf_counter()
        sol = solver(x0=w0, lbx=self.lbw, ubx=self.ubw, lbg=self.lbg, ubg=self.ubg)
        wall = time.perf_counter() - t0
        if not quiet:
            sys.stderr.write("\n")
        st = solver.stats()
        return np.asarray(sol["x"]).ravel(), {
            "method": "ipopt", "status": st.get("return_status"),
            "ipopt_success": bool(st.get("success")),
            "iterations": int(st.get("iter_count", cb.iter)), "wall_s": wall,
            "objective": float(sol["f"]), "converged": bool(st.get("success"))}

    def solve_least_squares(self, w0, quiet=False, max_nfev=200, algorithm="dogbox"):
        """The fit when every trial is forward-simulated (no states, no constraints): a
        bounded nonlinear least-squares problem in the whitened parameters alone, solved by
        scipy's dogleg method in a rectangular trust region ('dogbox', Voglis & Lagaris 2004),
        which holds a parameter that reaches its bound there as an active constraint, with the
        forward trials' finite-difference Jacobian. The trust-region-reflective method ('trf')
        reached the same optimum of the catamaran's 13-parameter fit (objective 60.65205 both,
        every value within 1e-4 relative) in 189 iterations and 212 s against 75 and 79 s: its
        scaling by the distance to the bounds made it creep (1e-4 per iteration) while the
        added yaw inertia approached its bound 0; but in one study refit (displacement -10 %)
        dogbox stopped where the polish found negative curvature (eigenvalue -12.6) and trf
        from the same start converged: `fit` then runs trf (algorithm="trf"). IPOPT's
        interior point stalled on the same problem for hundreds of iterations at a parameter on its bound
        (its dual-infeasibility test cannot be met with differenced derivatives). Returns
        (w, solver record) as `solve`; the polish decides convergence by the Newton decrement
        as after IPOPT."""
        from scipy.optimize import least_squares

        r_fun = ca.Function("r", [self.w], [self.r])
        j_fun = ca.Function("J", [self.w], [ca.jacobian(self.r, self.w)])
        count = [0]

        def fun(z):
            count[0] += 1
            out = np.asarray(r_fun(z)).ravel()
            if not quiet:
                sys.stderr.write(f"\r  least-squares evaluation {count[0]:4d}  objective "
                                 f"{out @ out:.6g}   ")
                sys.stderr.flush()
            # a failed run (NaN) as a large residual: the trust region shrinks away from it
            return np.where(np.isfinite(out), out, 1e6)

        lo, hi = self.lbw.copy(), self.ubw.copy()
        z0 = np.clip(np.asarray(w0, dtype=float), lo, hi)
        t0 = time.perf_counter()
        self.build_s = 0.0

        def jac(z):
            J = np.asarray(j_fun(z), dtype=float)
            # a direction whose runs fail on both sides: no step along it from here
            return np.where(np.isfinite(J), J, 0.0)

        try:
            res = least_squares(fun, z0, jac=jac, bounds=(lo, hi), method=algorithm,
                                x_scale=1.0, ftol=1e-10, xtol=1e-10, gtol=1e-10, max_nfev=max_nfev)
        except (ValueError, np.linalg.LinAlgError) as exc:
            return z0, {"method": "least_squares", "algorithm": algorithm,
                        "status": f"least_squares ({algorithm}) failed: {exc}",
                        "ipopt_success": False, "iterations": count[0], "evaluations": count[0],
                        "wall_s": time.perf_counter() - t0,
                        "objective": float(np.sum(fun(z0) ** 2)), "converged": False}
        wall = time.perf_counter() - t0
        if not quiet:
            sys.stderr.write("\n")
        return np.asarray(res.x, dtype=float), {
            "method": "least_squares", "algorithm": algorithm,
            "status": f"least_squares ({algorithm}): {res.message}",
            "ipopt_success": False, "iterations": int(res.njev or res.nfev),
            "evaluations": int(res.nfev), "wall_s": wall,
            "objective": float(res.fun @ res.fun), "converged": False}

    def polish(self, w, ipopt, quiet=True, max_steps=None):
        """A reduced-space Newton polish after IPOPT stopped short: (w, solver record).

        With the Gauss-Newton Hessian IPOPT converges linearly where the residuals are large
        (the constraints' curvature times their large multipliers is what it leaves out): the
        catamaran's full fit crawled for hundreds of iterations at objective changes of 1e-7.
        Here the state and phase variables are eliminated, as the covariance does: at fixed
        z they are re-solved from the constraints by Newton's method (multiple shooting at
        fixed parameters is a square, well-posed system), so the objective is a function of
        z alone with its exact gradient 2 J^T r from `reduced_jacobian`. Its Hessian is taken
        by central differences of that gradient (2 n_z + 1 solves a step), made positive
        definite where it is not, and steps are searched back along the Newton direction
        within the bounds; a parameter on its bound with the gradient pushing out stays
        there. Converged when the Newton decrement g^T H^-1 g (twice the objective still to
        gain, chi-square units) is below POLISH_DECREMENT (MINUIT's criterion) with the true
        Hessian positive definite (where trials are forward-simulated, and the gradient is
        itself differenced, to within the Hessian's asymmetry); otherwise the record says
        not converged, and why."""
        max_steps = POLISH_MAX_STEPS if max_steps is None else max_steps
        iz = np.flatnonzero(self.kinds == "z")
        lo, hi = self.lbw[iz], self.ubw[iz]
        rec = {"ipopt_status": ipopt["status"], "ipopt_iterations": ipopt["iterations"],
               "objective_before": ipopt["objective"]}
        t0 = time.perf_counter()

        def evaluate(z, w_from):
            w2 = w_from.copy()
            w2[iz] = z
            restored = self._restore(w2)
            if restored is None:
                return None
            w2, cg = restored
            r, J, _ = self.reduced_jacobian(w2, cg=cg)
            if not (np.all(np.isfinite(r)) and np.all(np.isfinite(J))):
                return None
            return w2, float(r @ r), 2.0 * J.T @ r

        def done(converged, why, steps):
            rec.update(steps=steps, converged=converged, reason=why,
                       wall_s=time.perf_counter() - t0, objective=cur[1])
            if not quiet:
                sys.stderr.write(f"  reduced-space Newton polish: {why}\n")
            solver = dict(ipopt)
            solver.update(converged=converged, objective=cur[1], polish=rec,
                          wall_s=ipopt["wall_s"] + rec["wall_s"])
            if converged:
                solver["status"] = "Converged_By_Reduced_Newton_Polish"
            return cur[0], solver

        cur = evaluate(w[iz], w)
        if cur is None:
            cur = (w, ipopt["objective"], None)
            return done(False, "the constraints cannot be re-solved at IPOPT's last point", 0)
        h = POLISH_FD_STEP_FORWARD if self.forward_trials else POLISH_FD_STEP
        for step in range(max_steps):
            w_c, f, g = cur
            z = w_c[iz]
            span = 1e-9 * np.maximum(1.0, np.abs(z))
            held = ((z <= lo + span) & (g > 0)) | ((z >= hi - span) & (g < 0))
            k_free = np.flatnonzero(~held)
            n = len(k_free)
            H = np.zeros((n, n))
            for j, k in enumerate(k_free):
                # central differences, one-sided within a step of a bound (beyond it the
                # parameter set refuses the value)
                cols = []
                for sgn in (1.0, -1.0):
                    zk = z.copy()
                    zk[k] += sgn * h
                    if not lo[k] <= zk[k] <= hi[k]:
                        cols.append(None)
                        continue
                    res = evaluate(zk, w_c)
                    if res is None:
                        return done(False, f"the model cannot be evaluated {h:g} prior std "
                                    f"from the point in {self.free[k]}", step)
                    cols.append(res[2][k_free])
                up, dn = cols
                if up is None and dn is None:
                    return done(False, f"the bounds of {self.free[k]} are closer than the "
                                f"Hessian's step {h:g} prior std", step)
                if up is not None and dn is not None:
                    H[:, j] = (up - dn) / (2 * h)
                else:
                    H[:, j] = (up - g[k_free]) / h if up is not None else (g[k_free] - dn) / h
            # the asymmetry of the differenced Hessian estimates its error: eigenvalues are
            # known to within it (zero with exact gradients, so the test stays strict there)
            asym = float(np.abs(H - H.T).max()) if n else 0.0
            H = 0.5 * (H + H.T)
            lam, V = np.linalg.eigh(H)
            pd = bool(lam.min() > -asym) if self.forward_trials else bool(lam.min() > 0)
            gf = g[k_free]
            dz_f = -(V @ ((V.T @ gf) / _abs_eig(lam)))
            decrement = float(-gf @ dz_f)
            rec["decrement"] = decrement
            rec["hessian_min_eig"] = float(lam.min())
            rec["hessian_asymmetry"] = asym
            if decrement < POLISH_DECREMENT and pd:
                return done(True, f"converged in {step} steps: objective {f:.8g}, Newton "
                            f"decrement {decrement:.2g}", step)
            dz = np.zeros_like(z)
            dz[k_free] = _bounded_newton_step(H, gf, z[k_free], lo[k_free], hi[k_free], dz_f)
            with np.errstate(divide="ignore", invalid="ignore"):
                room = np.where(dz > 0, (hi - z) / dz, np.where(dz < 0, (lo - z) / dz, np.inf))
            a = min(1.0, float(np.min(room)) if room.size else 1.0)
            slope = float(g @ dz)
            new = None
            while a > 1e-6:
                res = evaluate(np.clip(z + a * dz, lo, hi), w_c)
                if res is not None and res[1] <= f + 1e-4 * a * slope:
                    new = res
                    break
                a *= 0.5
            if new is None:
                return done(decrement < POLISH_DECREMENT and pd,
                            f"no descent along the Newton direction after {step} steps "
                            f"(objective {f:.8g}, decrement {decrement:.2g}, smallest Hessian "
                            f"eigenvalue {lam.min():.3g})", step)
            if not quiet:
                sys.stderr.write(f"  polish step {step + 1}: objective {f:.8g} -> {new[1]:.8g}, "
                                 f"decrement {decrement:.2g}, step {a:.3g}, Hessian "
                                 f"eigenvalues {lam.min():.3g}..{lam.max():.3g}\n")
            cur = new
        return done(False, f"not converged in {max_steps} steps (objective {cur[1]:.8g}, "
                    f"decrement {rec.get('decrement', float('nan')):.2g})", max_steps)

    def _restore(self, w, tol=1e-10, max_it=20):
        """(w with every variable but z re-solved from the constraints by a damped Newton
        method, (c, J_c) there), or None if that fails. The bounds of the phase durations and
        approach speeds are the transcription's safeguards, not physics: only positive
        durations are required."""
        iy = np.flatnonzero(self.kinds != "z")
        w = w.copy()
        c, Jc = self._jac_g()(w, [])
        c = np.asarray(c).ravel()
        for _ in range(max_it):
            if not np.all(np.isfinite(c)):
                return None
            norm = np.abs(c).max() if c.size else 0.0
            if norm < tol:
                return (w, (c, Jc)) if np.all(w[self.kinds == "tau"] > 0) else None
            try:
                lu = spla.splu(_sparse(Jc)[:, iy].tocsc())
            except RuntimeError:
                return None
            dy = lu.solve(c)
            a = 1.0
            while a > 1e-3:
                w2 = w.copy()
                w2[iy] -= a * dy
                c2, Jc2 = self._jac_g()(w2, [])
                c2 = np.asarray(c2).ravel()
                if np.all(np.isfinite(c2)) and np.abs(c2).max() < norm:
                    break
                a *= 0.5
            else:
                return None
            w, c, Jc = w2, c2, Jc2
        return None

    def _gauss_newton_hessian(self):
        """The Gauss-Newton Hessian of the Lagrangian, 2 lam_f J_r^T J_r: the curvature of the
        residuals and of the constraints is dropped (CasADi's sysid example does the same).
        For the small residuals of a good fit it converges about as fast as the exact
        Hessian at a fraction of its cost per iteration."""
        x = self.w
        lam_f = ca.MX.sym("lam_f")
        lam_g = ca.MX.sym("lam_g", self.g.numel())
        p = ca.MX.sym("p", 0)
        Jr = self._jac_r()(x)[1]
        H = 2 * lam_f * ca.mtimes(Jr.T, Jr)
        return ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [ca.triu(H)],
                           ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])

    # -- linearisation at a point ------------------------------------------------------------
    def _jac_r(self):
        """Function w -> (r, J_r), built once."""
        if getattr(self, "_jr", None) is None:
            self._jr = ca.Function("jac_r", [self.w], [self.r, ca.jacobian(self.r, self.w)])
        return self._jr

    def _jac_g(self):
        """The solver's Function (w, []) -> (g, J_g), built once (also for the covariance)."""
        if getattr(self, "_jg", None) is None:
            self._jg = ca.Function("nlp_jac_g", [self.w, ca.MX.sym("p", 0)],
                                   [self.g_jac, self.jac_g], ["x", "p"], ["g", "jac_g_x"])
        return self._jg

    def jacobians(self, w, cg=None):
        """(r, J_r, c, J_c) at w as numpy / scipy.sparse; `cg`, (c, J_c) already evaluated
        at w, saves evaluating them again."""
        r, Jr = self._jac_r()(w)
        c, Jc = self._jac_g()(w, []) if cg is None else cg
        return (np.asarray(r).ravel(), _sparse(Jr), np.asarray(c).ravel(), _sparse(Jc))

    def reduced_jacobian(self, w, fixed_z=(), cg=None):
        """Whitened residuals and their total derivative with respect to z (the constraints
        eliminating every other variable), z entries in `fixed_z` held (`cg` as for
        `jacobians`)."""
        r, Jr, c, Jc = self.jacobians(w, cg)
        iz = np.flatnonzero(self.kinds == "z")
        iy = np.flatnonzero(self.kinds != "z")
        Gy = Jc[:, iy].tocsc()
        Gz = Jc[:, iz].toarray()
        if Gy.shape[0] != Gy.shape[1]:
            raise SolveError(f"internal: constraint Jacobian is {Gy.shape}, not square")
        try:
            lu = spla.splu(Gy)
        except RuntimeError:
            # some variable no constraint determines (e.g. revolutions that no control reads):
            # the covariance is undefined, and saying so beats a traceback
            raise SolveError("the constraints do not determine every state and phase variable "
                             "at the solution (singular constraint Jacobian), so the fit has "
                             "no covariance") from None
        S = -lu.solve(Gz)  # dy/dz
        J = Jr[:, iz].toarray() + Jr[:, iy] @ S
        keep = [k for k in range(len(iz)) if k not in set(fixed_z)]
        return r, J[:, keep], keep


def _sparse(M):
    """A CasADi DM as a scipy CSC matrix (the same compressed-column layout)."""
    M = ca.DM(M)
    s = M.sparsity()
    return sp.csc_matrix((np.asarray(M.nonzeros()), np.asarray(s.row()), np.asarray(s.colind())),
                         shape=M.shape)


# -- the fit ------------------------------------------------------------------------------------
def fit_selection(ts, case=None, only=None, exclude=None, kinds=None, forward=None):
    """The trials and table values a fit with these options uses: (trials with data, in file
    order; DataPoints with the file's fit.sigma applied; quantities skipped as not yet
    expressible at phase boundaries). kinds default to the file's fit.kinds, else sea_trial;
    forward (trial ids fitted by forward simulation) to the file's fit.forward; the file's
    fit.soft records join whatever their kind.
    UserError for an unknown kind or trial id, or when nothing is left to fit."""
    spec = ts.fit or {}
    forward = _forward_ids(spec, forward)
    soft = {tuple(str(k).split(":", 1)) for k in spec.get("soft") or ()}
    kinds = tuple(kinds or spec.get("kinds") or ("sea_trial",))
    for k in kinds:
        if k not in ("sea_trial", "simulation", "estimate"):
            raise UserError(f"--kinds: unknown kind {k!r} (sea_trial, simulation, estimate)")
    trials = [t for t in ts.trials if (case is None or t.case in (None, case))]
    ids = {t.id for t in ts.trials}
    for name, sel in (("--only", only), ("--exclude", exclude), ("fit.forward", forward),
                      ("fit.soft", [tid for tid, _ in soft])):
        for tid in sel or ():
            if tid not in ids:
                raise UserError(f"{name}: trial set {ts.name} has no trial {tid!r}; trials: "
                                f"{', '.join(sorted(ids))}")
    if only:
        trials = [t for t in trials if t.id in only]
    if exclude:
        trials = [t for t in trials if t.id not in exclude]
    data, skipped = select_data(ts, trials, kinds, forward, soft)
    if not data:
        raise UserError(f"{ts.file}: no {'/'.join(kinds)} quantities to fit in the chosen trials")
    sigma_override = spec.get("sigma") or {}
    for d in data:
        if d.quantity in sigma_override:
            d.sigma = float(sigma_override[d.quantity])
    used = {d.trial for d in data}
    return [t for t in trials if t.id in used], data, skipped


def fit(trialset, free=None, prior_weight=1.0, only=None, exclude=None, case=None, kinds=None,
        start=None, quiet=True, convex_start=True, ship=None, forward=None):
    """Fit free model parameters to a trial set (name, path or loaded TrialSet) by MAP
    multiple shooting.

    free: parameter names (default: the trial file's fit.free); prior_weight: multiplies the
    prior term (0 switches it off); only / exclude: trial ids; case: the ship's case; kinds:
    record kinds to fit (default the file's fit.kinds, else sea_trial); start: starting values
    {name: value} (default the prior means); ship: a models.Ship to use instead of loading the
    set's ship (synthetic studies); forward: trial ids fitted by forward simulation instead of
    multiple shooting (default the file's fit.forward; see `_Forward`). Returns a FitResult;
    raises UserError for bad input, ManoeuvreError when a trial's events do not occur at the
    start, SolveError when neither IPOPT nor the polish after it (`_NLP.polish`) converges.
    """
    from .ships import load_ship
    from .trials import TrialSet, load_trialset

    ts = trialset if isinstance(trialset, TrialSet) else load_trialset(trialset)
    spec = ts.fit or {}
    free = list(free or spec.get("free") or [])
    if not free:
        raise UserError(f"{ts.file}: no free parameters: give --free or a fit.free list")
    if len(set(free)) != len(free):
        raise UserError(f"--free lists a parameter twice: {free}")
    if prior_weight < 0 or not math.isfinite(prior_weight):
        raise UserError("--prior-weight must be a non-negative number")
    trials, data, skipped = fit_selection(ts, case, only, exclude, kinds, forward)
    forward = _forward_ids(spec, forward)
    ship = ship or load_ship(ts.ship, case=case)
    param_priors = {k: v for k, v in (spec.get("priors") or {}).items()
                    if not str(k).startswith("u0:")}
    priors = priors_for(ship, free, param_priors)
    approach = approach_priors(ts, spec.get("priors") or {})
    z0 = np.zeros(len(free))
    if start:
        for k, n in enumerate(free):
            if n in start:
                z0[k] = (start[n] - priors[n][0]) / priors[n][1]
    notes = []
    if skipped:
        notes.append("not fitted (not yet expressible at phase boundaries): " + ", ".join(skipped))
    start_info, runs = {}, {}
    if convex_start:
        z0, start_info = convex_step(ship, trials, free, priors, data, prior_weight, z0,
                                     runs=runs)
        notes.append(f"convex start: objective {start_info['objective_before']:.6g} -> "
                     f"{start_info['objective_after']:.6g} (bounded Gauss-Newton step by cvxpy)")
    theta0 = {n: priors[n][0] + priors[n][1] * z0[k] for k, n in enumerate(free)}
    p0 = ship.params.with_values(**theta0).values
    shoots = []
    for t in trials:
        if t.id in forward:
            continue
        try:
            shoots.append(prepare_trial(ship, t, p0, run=runs.get(t.id)))
        except ManoeuvreError as exc:
            raise ManoeuvreError(f"trial {t.id}: its events do not occur with the starting "
                                 f"parameters: {exc}") from None
    approach = {k: v for k, v in approach.items() if k in {t.id for t in trials}}
    fwd = [t for t in trials if t.id in forward]
    if fwd:
        notes.append("fitted by forward simulation (single shooting, central differences): "
                     + ", ".join(t.id for t in fwd))
    nlp = _NLP(ship, shoots, free, priors, data, prior_weight, approach, fwd)
    w0 = nlp.initial_guess(z0)
    if nlp.g.numel():
        w, solver = nlp.solve(w0, quiet=quiet)
    else:  # every trial forward-simulated: no constraints
        w, solver = nlp.solve_least_squares(w0, quiet=quiet)
    if not solver["ipopt_success"]:
        w, solver = nlp.polish(w, solver, quiet=quiet)
        if not solver["converged"] and solver.get("algorithm") == "dogbox":
            first = solver
            # from the same start: from dogbox's end point trf stopped at once (xtol)
            w, solver = nlp.solve_least_squares(w0, quiet=quiet, algorithm="trf")
            w, solver = nlp.polish(w, solver, quiet=quiet)
            notes.append(f"least squares by dogbox ended short of a minimum ({first['status']}; "
                         f"polish: {first['polish']['reason']}); trust-region-reflective "
                         "least squares from the same start")
            solver["iterations"] += first["iterations"]
            solver["wall_s"] += first["wall_s"]
        if solver["converged"]:
            what = ("IPOPT stopped with" if solver["method"] == "ipopt"
                    else "scipy's least-squares solver stopped with")
            notes.append(f"{what} {solver['polish']['ipopt_status']} after "
                         f"{solver['iterations']} iterations (objective "
                         f"{solver['polish']['objective_before']:.8g}); a reduced-space "
                         f"Newton polish {solver['polish']['reason']}")
    if not solver["converged"]:
        why = f"; polish: {solver['polish']['reason']}" if "polish" in solver else ""
        err = SolveError(f"{'IPOPT' if solver['method'] == 'ipopt' else 'the fit'} did not "
                         f"converge: {solver['status']} after "
                         f"{solver['iterations']} iterations{why}")
        err.solver = solver
        raise err
    return _result(ts, ship, case, nlp, w, solver, data, priors, start_info, notes)


def _result(ts, ship, case, nlp, w, solver, data, priors, start_info, notes):
    free = nlp.free
    iz = np.flatnonzero(nlp.kinds == "z")
    z = w[iz]
    # IPOPT relaxes bounds by ~1e-8 (bound_relax_factor): put a value that sits on its
    # bound back inside, so the parameter set accepts it
    theta = np.clip(nlp.mean + nlp.std * z, *_theta_bounds(ship, free))
    at_bound = []
    for k, n in enumerate(free):
        par = ship.params[n]
        tol = 1e-6 * max(1.0, abs(theta[k]))
        at_bound.append(bool((par.lo is not None and theta[k] - par.lo < tol)
                             or (par.hi is not None and par.hi - theta[k] < tol)))
    fixed = [k for k, b in enumerate(at_bound) if b]
    r, J, keep = nlp.reduced_jacobian(w, fixed)
    nd = len(data)
    Jd = J[:nd]
    JtJ = J.T @ J
    C_keep = np.linalg.pinv(JtJ, rcond=1e-12)
    C_z = np.zeros((len(free), len(free)))
    C_z[np.ix_(keep, keep)] = C_keep
    C = np.outer(nlp.std, nlp.std) * C_z
    std = np.sqrt(np.clip(np.diag(C), 0, None))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = C / np.outer(std, std)
    corr = np.where(np.isfinite(corr), corr, 0.0)
    hat_trace = float(np.trace(Jd @ C_keep @ Jd.T)) if nd else 0.0
    sv = np.linalg.svd(Jd, compute_uv=True, full_matrices=False) if nd and keep else None
    unident = []
    svals = []
    if sv is not None:
        _, s, Vt = sv
        svals = s.tolist()
        names_keep = [free[k] for k in keep]
        for i in range(len(keep)):
            si = s[i] if i < len(s) else 0.0
            if si < IDENT_THRESHOLD:
                vec = Vt[i] if i < Vt.shape[0] else np.eye(len(keep))[i]
                for k in np.flatnonzero(np.abs(vec) >= 0.3):
                    if names_keep[k] not in unident:
                        unident.append(names_keep[k])
        if len(s) < len(keep):  # more free parameters than data: the rest are undetermined
            null = Vt.shape[0]
            _, _, Vfull = np.linalg.svd(Jd, full_matrices=True)
            for vec in Vfull[null:]:
                for k in np.flatnonzero(np.abs(vec) >= 0.3):
                    if names_keep[k] not in unident:
                        unident.append(names_keep[k])
    model = np.asarray(nlp.model_values(w)).ravel()
    residuals = []
    for d, mval in zip(data, model):
        residuals.append({"trial": d.trial, "quantity": d.quantity, "index": d.index,
                          "measured": d.target, "fitted": float(mval), "sigma": d.sigma,
                          "z": float((d.target - mval) / d.sigma), "kind": d.kind})
    chi2 = float(np.sum(r[:nd] ** 2))
    fitted = {n: float(v) for n, v in zip(free, theta)}
    verification = verify(ship, nlp, fitted, data, model)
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
        parameters[n] = {"value": float(theta[k]),
                         "std": None if at_bound[k] else float(std[k]),
                         "unit": par.unit,
                         "prior": {"mean": float(priors[n][0]), "std": float(priors[n][1])},
                         "bounds": [par.lo, par.hi], "at_bound": at_bound[k]}
    if any(at_bound):
        notes.append("at a bound (held fixed in the covariance, std null): "
                     + ", ".join(n for n, b in zip(free, at_bound) if b))
    ident = {"singular_values": svals, "threshold": IDENT_THRESHOLD,
             "units": "data sigma per prior std", "unidentifiable": unident}
    targets = {k: float(v) for k, v in ((ts.fit or {}).get("targets") or {}).items()}
    return FitResult(ts.name, ship.name, case, free, {}, parameters, C, corr, residuals,
                     solver, ident, verification, chi2, float(nd - hat_trace),
                     nlp.prior_weight, start_info, notes,
                     trialset_file=os.path.abspath(str(ts.file)),
                     sources=dict(ts.sources), targets=targets)


def verify(ship, nlp, fitted, data, model):
    """Re-simulate every fitted trial with the forward simulator at the fitted values; with
    the speed-dependent derivatives' range over those runs (`speed_dependence`)."""
    fitted_ship = ship.with_params(**fitted)
    worst, ok, rows = 0.0, True, []
    sims, runs = {}, []
    for trial in [ts.trial for ts in nlp.shoots] + list(nlp.forward_trials):
        try:
            run = simulate(fitted_ship, trial.spec, conditions=trial.conditions)
            sims[trial.id] = run.metrics
            runs.append(run)
        except ManoeuvreError as exc:
            sims[trial.id] = exc
    for d, mval in zip(data, model):
        sim = sims[d.trial]
        if isinstance(sim, Exception) or d.quantity not in sim:
            ok = False
            rows.append({"trial": d.trial, "quantity": d.quantity, "index": d.index,
                         "nlp": float(mval), "simulator": None})
            continue
        v = _table_value(sim, d.quantity, d.index)
        if v is None:
            ok = False
            continue
        diff = abs(v - mval)
        rel = diff / max(abs(v), 1e-12)
        worst = max(worst, rel)
        if diff > max(VERIFY_REL * abs(v), VERIFY_SIGMA * d.sigma):
            ok = False
        rows.append({"trial": d.trial, "quantity": d.quantity, "index": d.index,
                     "nlp": float(mval), "simulator": float(v)})
    return {"max_rel_diff": worst, "tolerance": {"rel": VERIFY_REL, "sigma": VERIFY_SIGMA},
            "ok": ok, "compared": rows,
            "speed_dependence": speed_dependence(fitted_ship, runs)}


def sign_changes(verification):
    """Names of the derivatives that a fit's verification record (fit.json, `speed_dependence`)
    finds changing sign within its trials."""
    return [n for n, d in (verification or {}).get("speed_dependence", {}).items()
            if d.get("sign_change")]


def speed_dependence(ship, runs):
    """{NAME: record} for every derivative of `ship` made a function of the Froude number
    (shipident.models.empirical.speed_dependent) with a non-zero coefficient: the Froude range the
    simulated `runs` cover (rows above SPEED_RANGE_FLOOR of each run's largest speed) and the
    range of NAME's speed factor there. A factor that reaches zero means the derivative
    changes sign within the fitted trials: for a damping or stability derivative that is not
    physical, and says the polynomial has been fitted beyond what it can stand for."""
    from shipident.models.empirical import G, speed_factor

    fn_ref = ship.const.get("Fn_ref")
    hulls = [getattr(c, "hull", c) for c in ship.components]
    form = next((h.speed_form for h in hulls if hasattr(h, "speed_form")), "polynomial")
    names = [n[:-4] for n in ship.params.names if n.endswith("_fn1")
             and f"{n[:-4]}_fn2" in ship.params.names]
    coef = {n: (ship.params[f"{n}_fn1"].value, ship.params[f"{n}_fn2"].value) for n in names}
    coef = {n: c for n, c in coef.items() if c != (0.0, 0.0)}
    if fn_ref is None or not coef or not runs:
        return {}
    spans = []
    for run in runs:
        traj = run.trajectory
        U = np.hypot(traj["u"].to_numpy(), traj["v"].to_numpy())
        U = U[U >= SPEED_RANGE_FLOOR * U.max()]
        spans.append((U.min(), U.max()))
    lo = min(a for a, _ in spans) / math.sqrt(G * ship.L)
    hi = max(b for _, b in spans) / math.sqrt(G * ship.L)
    Fn = np.linspace(lo, hi, 201)
    out = {}
    for n, (a, b) in coef.items():
        f = speed_factor(a, b, Fn, fn_ref, form)
        out[n] = {"froude_range": [float(lo), float(hi)], "fn_ref": float(fn_ref), "form": form,
                  "factor_range": [float(f.min()), float(f.max())],
                  "sign_change": bool(f.min() <= 0.0 < f.max() or f.max() <= 0.0)}
    return out


# -- convex start ---------------------------------------------------------------------------------
def forward_objective(ship, trials, free, priors, data, prior_weight, z, runs=None):
    """The MAP objective evaluated with the forward simulator (inf if a trial fails), and the
    whitened data residuals. `runs`, a dict, receives {trial id: (RunSetup, SimulationResult)}
    of the simulations."""
    theta = {n: priors[n][0] + priors[n][1] * z[k] for k, n in enumerate(free)}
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
        v = _table_value(sims[d.trial], d.quantity, d.index)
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
    import cvxpy as cp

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


def convex_step(ship, trials, free, priors, data, prior_weight, z0, trust=1.0, runs=None):
    """A bounded, sign-constrained Gauss-Newton step solved as a convex QP with cvxpy.

    At the start z0 the data residuals r and their sensitivities J (forward differences of the
    forward simulator, one run per parameter) define the model r + J dz. The QP minimises
    |r + J dz|^2 + w |z0 + dz|^2 subject to the parameter bounds (which carry the physical
    signs, e.g. Y_v <= 0, m_y >= 0) and a trust region |dz|_inf <= trust (prior stds). The
    step is accepted with the largest of 1, 1/2, 1/4, ... that lowers the forward objective;
    otherwise z0 is kept. Returns (z, info); `runs` (a dict) receives the simulations at z
    (see `forward_objective`), which the fit's initial guess then reuses."""
    import cvxpy as cp

    runs = {} if runs is None else runs
    f0, r0 = forward_objective(ship, trials, free, priors, data, prior_weight, z0, runs)
    info = {"objective_before": f0, "objective_after": f0, "step": 0.0, "method":
            "bounded Gauss-Newton QP (cvxpy), finite-difference Jacobian of the simulator"}
    if not math.isfinite(f0):
        return z0, info
    n = len(free)
    mean, std = np.array([priors[f][0] for f in free]), np.array([priors[f][1] for f in free])
    lo = np.array([(ship.params[f].lo - m) / s if ship.params[f].lo is not None else -1e9
                   for f, m, s in zip(free, mean, std)])
    hi = np.array([(ship.params[f].hi - m) / s if ship.params[f].hi is not None else 1e9
                   for f, m, s in zip(free, mean, std)])
    J = np.zeros((len(r0), n))
    for k in range(n):
        # one-sided differences (inward at an upper bound): their O(1e-4) relative error is
        # immaterial for a starting step that is checked against the forward objective, at
        # half the runs of central ones
        d = np.zeros(n)
        d[k] = 1e-4 if z0[k] + 1e-4 <= hi[k] else -1e-4
        fp, rp = forward_objective(ship, trials, free, priors, data, prior_weight, z0 + d)
        if rp is None:
            return z0, info
        J[:, k] = -(rp - r0) / d[k]  # residual = target - model, so d(model) = -d(residual)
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
        f1, _ = forward_objective(ship, trials, free, priors, data, prior_weight, z1, runs1)
        if f1 < f0:
            info.update(objective_after=f1, step=frac)
            runs.clear()
            runs.update(runs1)
            return z1, info
    return z0, info


def write_fit(result, out_dir):
    """Write DIR/fit.json atomically (a temporary file renamed into place)."""
    from .jsonio import write_atomic

    os.makedirs(out_dir, exist_ok=True)
    return write_atomic(result.to_json(), os.path.join(out_dir, "fit.json"))


__all__ = ["fit", "FitResult", "write_fit", "convex_step", "forward_objective", "METRICS"]
