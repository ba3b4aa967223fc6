"""The condensed multiple-shooting problem: the objective as a function of the whitened
parameters z alone, every other variable (node states, phase-duration factors, approach
unknowns) re-solved from the constraints at each z (condensing, Bock 1983; Schloeder & Bock
1988), with the grid following the phases.

At fixed z the constraints c(z, y) = 0 of the multiple-shooting NLP (continuity, events,
steady balances) are a square, well-posed system in y; Newton's method solves it in a few
steps from the linear prediction y + dy/dz dz, where dy/dz = -c_y^-1 c_z. The residuals then
have the exact reduced Jacobian J = r_z + r_y dy/dz from the interval Jacobians, the same one
the covariance uses (`ShootingNLP.reduced_jacobian`). Every point a solver sees is feasible:
an infeasible point is never taken as progress.

The grid follows the phases: a trial's shooting intervals are laid out at a forward
simulation (`shipident.shooting.prepare_trial`), each RK4 sub-step at most the simulator's
step h, which keeps h <= 2 tau of every first-order actuator (shipident.simulation). A phase
whose duration moves by more than REGRID from the one its grid was laid out for is re-gridded
at the new parameters: the sub-step then never exceeds REGRID h <= 2.6 tau, inside RK4's
stability limit of 2.785 tau on a first-order lag, whatever duration the phase takes.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np
import scipy.sparse.linalg as spla

from ..errors import ManoeuvreError, SolveError, UserError
from ..shooting import prepare_trial
from .multiple_shooting import ShootingNLP, sparse_csc
from .problem import Problem

#: A phase is re-gridded when its duration factor leaves [1 / REGRID, REGRID]: RK4's
#: stability limit on a first-order lag, 2.785 tau, over the simulator's h <= 2 tau, is 1.39.
REGRID = 1.3
#: Newton iterations of the constraints at fixed z, and their tolerance (scaled defects).
RESTORE_MAX_IT, RESTORE_TOL = 12, 1e-9
#: The shortest Newton step tried: from points where a full step multiplies the defects
#: (a zig-zag whose events moved far), halving on to 1e-3 cost ten evaluations and never
#: succeeded on the benchmark's mismatch table; the point is then re-gridded instead.
MIN_DAMPING = 1 / 16
#: Chord steps (the base point's Jacobian) at most, and the contraction each must reach,
#: before full Newton takes over: on the mismatch table the chord contracts by 0.1-0.4 a
#: step at a fifth of a Newton step's cost.
CHORD_MAX_IT, CHORD_RATE = 20, 0.7
#: Newton from the node states is given up (for Newton from the intervals chained forward,
#: `ShootingNLP.propagated`) when a step after the first SLOW_AFTER cuts the largest defect by
#: less than SLOW_RATE. RoRo 2's turn (load control and governor switches of 0.2-1 % rack
#: width): from the forward run's nodes (defects up to 3.5e-3, in the pitch) the steps cut
#: the defect by 0.5-0.9 each and stood at 2.6e-5 after 20; the second-order term along the
#: first Newton step was 4.7e-3, larger than the defect it was to remove. Chained, the events'
#: defect went 1.1e-3, 7.6e-7, 2.3e-12.
SLOW_AFTER, SLOW_RATE = 3, 0.5


class Point:
    """A feasible point of the condensed problem.

    Attributes
    ----------
    z : ndarray
        The whitened parameters.
    w : ndarray
        Every NLP variable of `nlp` (z included), the constraints satisfied.
    nlp : ShootingNLP
        The transcription whose variables `w` are (its grid laid out for this point or an
        earlier one).
    r : ndarray
        The whitened residuals (data, then prior rows).
    J : ndarray
        Their reduced Jacobian dr/dz (all z columns), computed when first read: a rejected
        trial point never needs it, and where trials are forward-simulated it costs two
        simulations per parameter.
    dy : ndarray or None
        dy/dz, the non-z variables' sensitivity (None without constraints), with J.
    """

    def __init__(self, z, w, nlp, r, J=None, jacobian=None):
        self.z, self.w, self.nlp, self.r = z, w, nlp, r
        self._J, self._jacobian, self._dy, self._lu = J, jacobian, None, None

    @property
    def f(self) -> float:
        """The objective |r|^2, chi-square units."""
        return float(self.r @ self.r)

    @property
    def J(self) -> np.ndarray:
        if self._J is None:
            self._J, self._dy, self._lu = self._jacobian()
        return self._J

    @property
    def lu(self):
        """The LU factors of the constraints' Jacobian in the non-z variables here (None
        without constraints), with J: the next points' chord iterations use them."""
        self.J  # noqa: B018 (computed with J)
        return self._lu

    @property
    def dy(self) -> np.ndarray | None:
        self.J  # noqa: B018 (computed with J)
        return self._dy


@dataclass
class Failures:
    """What went wrong in evaluations, counted (a solver summarises it, never streams it).
    `consequence`: what the solver did about such a point, for the summary."""

    counts: dict = field(default_factory=dict)
    consequence: str = "rejected, the trust region shrunk"

    def add(self, why: str) -> None:
        self.counts[why] = self.counts.get(why, 0) + 1

    def summary(self) -> str | None:
        """One sentence, or None when nothing failed."""
        if not self.counts:
            return None
        parts = [f"{n} x {why}" for why, n in sorted(self.counts.items())]
        return (f"trial points that could not be evaluated ({self.consequence}): "
                + "; ".join(parts))


class Condensed:
    """The objective of a `Problem` as a function of z alone (see the module docstring).

    Parameters
    ----------
    problem : Problem
        The problem, its shooting trials prepared (laid out) at some start.
    nlp : ShootingNLP, optional
        Its transcription, if already built.
    """

    def __init__(self, problem: Problem, nlp: ShootingNLP | None = None):
        self.problem = problem
        self.nlp = nlp or ShootingNLP(problem)
        self.failures = Failures()
        self.regrids = 0
        self.evaluations = 0
        self.chained = 0  # evaluations whose constraints were solved from chained intervals
        self._why = []  # what went wrong in the current evaluation's attempts

    # -- the grid --------------------------------------------------------------------------
    def regridded(self, z: np.ndarray) -> ShootingNLP | None:
        """A transcription laid out at a forward simulation at z (None where a trial's events
        do not occur there)."""
        pb = self.problem
        # clipped: z on a bound of 0 maps onto it only to within rounding (-4e-19 is refused)
        theta = pb.space.clipped(np.asarray(z, dtype=float))
        try:
            p = pb.ship.params.with_values(**dict(zip(pb.space.free, map(float, theta)))).values
            shoots = [prepare_trial(pb.ship, s.trial, p) for s in pb.shootings]
        except (ManoeuvreError, UserError):
            self.failures.add("a forward simulation for a new grid failed")
            return None
        return ShootingNLP(replace(pb, shootings=shoots))

    def needs_regrid(self, nlp: ShootingNLP, w: np.ndarray) -> bool:
        """Whether a phase duration factor of w has left [1 / REGRID, REGRID]."""
        tau = w[nlp.kinds == "tau"]
        return bool(tau.size and (tau.max() > REGRID or tau.min() < 1.0 / REGRID))

    # -- evaluation ------------------------------------------------------------------------
    def start(self, z0: np.ndarray) -> Point | None:
        """The point at z0 from the transcription's own initial guess."""
        nlp = self.nlp
        return self._solve_at(nlp, nlp.initial_guess(z0), None, allow_regrid=True)

    def at(self, z: np.ndarray, base: Point) -> Point | None:
        """The feasible point at z, its states predicted from `base` to first order and
        re-solved; re-gridded where a phase's duration has moved beyond REGRID. None (counted
        in `failures`) where the constraints cannot be solved or the residuals are not
        finite."""
        nlp = base.nlp
        w = base.w.copy()
        iz = np.flatnonzero(nlp.kinds == "z")
        iy = np.flatnonzero(nlp.kinds != "z")
        dz = np.asarray(z, dtype=float) - base.z
        w[iz] = z
        if base.dy is not None:
            w[iy] += base.dy @ dz
        return self._solve_at(nlp, w, base.w, allow_regrid=True, lu=base.lu)

    def _solve_at(self, nlp, w, fallback, allow_regrid, lu=None):
        self.evaluations += 1
        z = w[nlp.kinds == "z"]
        w_new = self._chord(nlp, w, lu) if lu is not None else None
        if w_new is None:
            w_new = self._restores(nlp, w, fallback)
        # what went wrong counts only if the point cannot be evaluated at all
        why = list(self._why) if w_new is None else []
        if allow_regrid and nlp.shoots and (w_new is None or self.needs_regrid(nlp, w_new[0])):
            fresh = self.regridded(z)
            if fresh is not None:
                self.regrids += 1
                pt = self._solve_at(fresh, fresh.initial_guess(z), None, allow_regrid=False)
                if pt is not None:
                    self.nlp = fresh
                else:
                    self._count(why)
                return pt
        if w_new is None:
            self._count(why)
            return None
        w_new, cg = w_new
        return self._point(nlp, w_new, cg)

    def _restores(self, nlp, w, fallback):
        """`_restore`'s attempts in turn, from the cheapest start; what went wrong in them is
        left in `_why` (counted by `_solve_at` only if the point cannot be evaluated)."""
        self._why = []
        z = w[nlp.kinds == "z"]
        w_new = self._restore(nlp, w)
        if w_new is None:
            # Newton from the nodes outside its quadratic region (steep plant switches): from
            # the intervals chained forward instead, re-chained after every step
            w_new = self._restore(nlp, w, chained=True)
            self.chained += w_new is not None
        if w_new is None and fallback is not None:
            # the linear prediction can overshoot where the states respond nonlinearly:
            # from the base point's states instead
            w2 = fallback.copy()
            w2[nlp.kinds == "z"] = z
            w_new = self._restore(nlp, w2)
        return w_new

    def _count(self, why):
        for reason in dict.fromkeys(why):
            self.failures.add(reason)

    def _chord(self, nlp, w, lu):
        """(w, None) with the constraints solved by the chord method: Newton steps with the
        base point's factorised Jacobian and the constraint values alone (about a fifth of
        the cost of values and Jacobian); None unless each step cuts the largest defect by
        CHORD_RATE (then full Newton takes over). The Jacobian at the solution is taken
        when the point is accepted (`Point.J`)."""
        iy = np.flatnonzero(nlp.kinds != "z")
        if getattr(nlp, "_g_only", None) is None:
            nlp._g_only = ca.Function("g", [nlp.w], [nlp.g])
        c = np.asarray(nlp._g_only(w)).ravel()
        norm = np.inf
        for _ in range(CHORD_MAX_IT):
            if not np.all(np.isfinite(c)):
                return None
            new = float(np.abs(c).max())
            if new > CHORD_RATE * norm:
                return None
            norm = new
            if norm < RESTORE_TOL:
                return (w, None) if np.all(w[nlp.kinds == "tau"] > 0) else None
            w = w.copy()
            w[iy] -= lu.solve(c)
            c = np.asarray(nlp._g_only(w)).ravel()
        return None

    def _restore(self, nlp, w, chained=False):
        """(w, (c, J_c)) with the constraints solved at w's z by damped Newton, or None. The
        step lengths are tried on the constraint values alone (one mapped call of the
        intervals, without their Jacobians), the Jacobian taken once a step is accepted.

        Plain (`chained` False), the iteration gives up as soon as a step after the first
        SLOW_AFTER cuts the largest defect by less than SLOW_RATE: Newton is then outside its
        quadratic region. `chained`: the node states are first, and after every step again,
        the intervals chained forward from each trial's first state (`ShootingNLP.
        propagated`), so continuity holds exactly and Newton works on the events, steady
        balances and the phase durations, approach unknowns that they fix (at a point where
        continuity holds, the same step as Newton on that reduced system)."""
        if not nlp.g.numel():
            return w, None
        iy = np.flatnonzero(nlp.kinds != "z")
        fun = nlp.g_function()
        if getattr(nlp, "_g_only", None) is None:
            nlp._g_only = ca.Function("g", [nlp.w], [nlp.g])
        if chained:
            w = nlp.propagated(w)
            if w is None:
                self._why.append("non-finite states in the chained intervals")
                return None
        c, Jc = fun(w, [])
        c = np.asarray(c).ravel()
        norm = np.inf
        for it in range(RESTORE_MAX_IT):
            if not np.all(np.isfinite(c)):
                self._why.append("non-finite constraint values (NaN) in the re-solve")
                return None
            last, norm = norm, float(np.abs(c).max())
            if not chained and it > SLOW_AFTER and norm > SLOW_RATE * last:
                return None  # not a failure: the chained iteration takes over
            if norm < RESTORE_TOL:
                if np.all(w[nlp.kinds == "tau"] > 0):
                    return w, (c, Jc)
                self._why.append("a phase duration not positive")
                return None
            try:
                lu = spla.splu(sparse_csc(Jc)[:, iy].tocsc())
            except RuntimeError:
                self._why.append("a singular constraint Jacobian")
                return None
            step = lu.solve(c)
            a = 1.0
            while True:
                w2 = w.copy()
                w2[iy] -= a * step
                if chained:
                    w2 = nlp.propagated(w2)
                c2 = np.asarray(nlp._g_only(w2)).ravel() if w2 is not None else [np.nan]
                if np.all(np.isfinite(c2)) and np.abs(c2).max() < norm:
                    break
                a *= 0.5
                if a < MIN_DAMPING:
                    self._why.append("the constraints' Newton iteration stalled")
                    return None
            w = w2
            c, Jc = fun(w, [])
            c = np.asarray(c).ravel()
        self._why.append("the constraints not solved in "
                          f"{RESTORE_MAX_IT} Newton steps")
        return None

    def _point(self, nlp, w, cg):
        """The Point at a feasible w: its residuals now, their reduced Jacobian when read."""
        if getattr(nlp, "_r_only", None) is None:
            nlp._r_only = ca.Function("r", [nlp.w], [nlp.r])
        r = np.asarray(nlp._r_only(w)).ravel()
        if not np.all(np.isfinite(r)):
            self.failures.add("non-finite residuals (NaN)")
            return None
        iz = np.flatnonzero(nlp.kinds == "z")
        return Point(np.asarray(w[iz], dtype=float), w, nlp, r,
                     jacobian=lambda: self._jacobian(nlp, w, cg))

    def _jacobian(self, nlp, w, cg):
        """(J, dy/dz) at a feasible w: J = r_z + r_y dy/dz, dy/dz = -c_y^-1 c_z. A column
        that cannot be evaluated (a forward trial's runs failing on both sides) is zero: no
        step along it from here."""
        Jr = sparse_csc(nlp.r_function()(w)[1])
        iz = np.flatnonzero(nlp.kinds == "z")
        iy = np.flatnonzero(nlp.kinds != "z")
        dy = lu = None
        J = Jr[:, iz].toarray()
        if nlp.g.numel() and iy.size:
            if cg is None:  # solved by the chord method: the Jacobian here, once
                cg = nlp.g_function()(w, [])
            Jc = sparse_csc(cg[1])
            try:
                lu = spla.splu(Jc[:, iy].tocsc())
            except RuntimeError:
                raise SolveError("the constraints do not determine every state and phase "
                                 "variable at an accepted point (singular constraint "
                                 "Jacobian)") from None
            dy = -lu.solve(Jc[:, iz].toarray())
            J = J + Jr[:, iy] @ dy
        if not np.all(np.isfinite(J)):
            self.failures.add("non-finite derivatives (NaN), taken as zero")
            J = np.where(np.isfinite(J), J, 0.0)
        return np.asarray(J), dy, lu
