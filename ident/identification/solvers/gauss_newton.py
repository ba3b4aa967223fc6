"""The globalised, condensed Gauss-Newton solver of a multiple-shooting fit (and of a mixed or
all-forward one): iterations on the parameters alone, every iterate feasible, a trust region
judged on the true objective, and a structured quasi-Newton correction for large residuals;
options as `GaussNewtonOptions`.

The method is Bock's generalised Gauss-Newton for multiple-shooting parameter estimation
(Bock 1983, "Recent advances in parameter identification techniques for ODE", Progress in
Scientific Computing 2; Schloeder & Bock 1988), globalised by a trust region instead of a
line search on a merit function:

- each iteration linearises the condensed problem (`shipident.identification.condensed`): the
  node states and phase durations re-solved from the constraints at the current z, the exact
  reduced Jacobian J = dr/dz from the interval Jacobians;
- the step minimises the quadratic model of F = |r|^2 / 2 within |dz| <= Delta (prior-std
  units, the variables' natural scale) and the parameters' bounds (Moré 1983, "Recent
  developments in algorithms and software for trust region methods"; the box by an active
  set as in Bertsekas 1982);
- the trial point is re-solved (feasible again) and the step accepted only if the true
  objective fell by a fair share of the predicted fall; otherwise the region shrinks. A point
  whose constraints cannot be solved (NaN, a stalled Newton iteration) is a rejected step,
  counted and summarised once, never printed per evaluation;
- for large residuals the Gauss-Newton model J^T J lacks sum r_i Hess r_i. The NL2SOL
  correction (Dennis, Gay & Welsch 1981, ACM TOMS 7:348-368, eqs. for the S update with its
  sizing factor) adds a secant approximation S of that sum, and the model that predicted the
  last step better is used for the next (their model switching): large-residual fits then
  converge superlinearly instead of linearly;
- directions that the data and prior do not determine (singular values of J below
  `undetermined`, in whitened-residual units per prior std) are not chased: the step is kept
  out of them and their parameters are named. With the prior on, every singular value is at
  least sqrt(prior_weight), so this acts only with weak or no priors.

Converged when the Newton decrement of the model in use, g^T H^-1 g in chi-square units (twice
the objective still to gain), is below `decrement_target`, or below `decrement` (the
polish's MINUIT-type criterion) once a step no longer lowers the objective (its own noise:
the constraints' tolerance, a forward trial's differences); the components held on a bound
left out.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ... import progress
from ...errors import UserError
from ..analysis import SHARE
from ..condensed import Condensed, Point
from .report import SolverReport


@dataclass
class GaussNewtonOptions:
    """The condensed Gauss-Newton solver's options.

    Attributes
    ----------
    max_iter : int
        Iterations (each a linearisation) at most.
    decrement : float
        Convergence: the Newton decrement, chi-square units (see `PolishOptions.decrement`),
        below which a point counts as the minimum once no further step makes progress.
    decrement_target : float
        The decrement the iteration goes on to while its steps still lower the objective
        (near a minimum each costs about one Gauss-Newton step, and the stationarity of the
        result, J^T r = 0 to rounding, is what the covariance assumes).
    trust : float
        The first trust radius, prior std (whitened z units).
    trust_max : float
        The largest trust radius.
    structured : bool
        The NL2SOL structured quasi-Newton correction of the Gauss-Newton Hessian.
    undetermined : float
        Singular value of the whitened Jacobian (residual sigma per prior std) below which a
        direction is held and its parameters reported undetermined.
    """

    max_iter: int = 100
    decrement: float = 2e-4
    decrement_target: float = 1e-12
    trust: float = 1.0
    trust_max: float = 20.0
    structured: bool = True
    undetermined: float = 1e-2

    def validate(self) -> GaussNewtonOptions:
        """UserError unless the options make sense; self."""
        if not isinstance(self.max_iter, int) or self.max_iter < 0:
            raise UserError(f"gauss-newton max_iter must be a non-negative integer, got "
                            f"{self.max_iter!r}")
        for name in ("decrement", "decrement_target", "trust", "trust_max"):
            if not getattr(self, name) > 0:
                raise UserError(f"gauss-newton {name} must be positive")
        if not self.undetermined >= 0:
            raise UserError("gauss-newton undetermined must be at least 0")
        return self


#: The options a fit uses when it is given none.
DEFAULTS = GaussNewtonOptions()
ETA = 1e-4  # a step is accepted when the objective fell by this share of the prediction


def _tr_quadratic(H: np.ndarray, g: np.ndarray, delta: float) -> np.ndarray:
    """argmin g^T d + d^T H d / 2 over |d| <= delta (Moré & Sorensen 1983: d(mu) = -(H +
    mu I)^-1 g with mu >= max(0, -lambda_min) and |d(mu)| = delta unless the Newton step is
    inside; mu by bisection on log scale, the hard case by the step to the boundary along
    the smallest eigenvector)."""
    if g.size == 0:
        return g.copy()
    lam, V = np.linalg.eigh(H)
    gt = V.T @ g
    scale = max(1.0, float(np.abs(lam).max()))
    if lam.min() > 1e-12 * scale:
        d = -gt / lam
        if np.linalg.norm(d) <= delta:
            return V @ d
    lo = max(0.0, -lam.min()) + 1e-14 * scale
    norm = lambda mu: np.linalg.norm(gt / (lam + mu))  # noqa: E731
    if norm(lo) <= delta:  # the hard case: move to the boundary along the bottom eigenvector
        d = -gt / (lam + lo)
        extra = np.sqrt(max(delta**2 - d @ d, 0.0))
        d[int(np.argmin(lam))] += extra
        return V @ d
    hi = lo + np.linalg.norm(g) / delta + scale
    for _ in range(100):
        mid = np.sqrt(lo * hi) if lo > 0 else 0.5 * hi
        if norm(mid) > delta:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12 * hi:
            break
    return V @ (-gt / (lam + hi))


def trust_region_step(H: np.ndarray, g: np.ndarray, delta: float, z: np.ndarray,
                      lo: np.ndarray, hi: np.ndarray, held: np.ndarray) -> np.ndarray:
    """The step of the quadratic model g^T d + d^T H d / 2 within |d| <= delta and
    lo <= z + d <= hi, components `held` fixed at 0: components the step would carry
    beyond a bound are put on it and the rest re-solved within the remaining radius (an
    active set, as `bounded_newton_step`). All in z units."""
    n = len(z)
    d = np.zeros(n)
    free = ~np.asarray(held, dtype=bool)
    for _ in range(n + 1):
        fi, ci = np.flatnonzero(free), np.flatnonzero(~free)
        rad = np.sqrt(max(delta**2 - d[ci] @ d[ci], 0.0))
        if fi.size:
            d[fi] = _tr_quadratic(H[np.ix_(fi, fi)], g[fi] + H[np.ix_(fi, ci)] @ d[ci], rad)
        out = free & ((z + d < lo) | (z + d > hi))
        if not out.any():
            break
        d[out] = np.clip(z + d, lo, hi)[out] - z[out]
        free &= ~out
    return d


def _dgw_update(S, s, y, y_sharp):
    """The NL2SOL update of the second-order term S (Dennis, Gay & Welsch 1981): sized by
    min(1, |s^T y#| / |s^T S s|), then the symmetric secant update with S+ s = y#, y the
    change of the gradient. Unchanged when y^T s is not positive (no curvature to learn)."""
    ys = float(y @ s)
    if ys <= 1e-12 * np.linalg.norm(y) * np.linalg.norm(s):
        return S
    sSs = float(s @ S @ s)
    if abs(sSs) > 0:
        S = min(1.0, abs(float(s @ y_sharp)) / abs(sSs)) * S
    w = y_sharp - S @ s
    return S + (np.outer(w, y) + np.outer(y, w)) / ys - float(w @ s) * np.outer(y, y) / ys**2


def solve_gauss_newton(cond: Condensed, z0: np.ndarray,
                       options: GaussNewtonOptions | None = None,
                       quiet: bool = False) -> tuple[Point | None, SolverReport]:
    """Minimise |r(z)|^2 over the condensed problem from z0 (see the module docstring).

    Returns
    -------
    point : Point or None
        The last accepted (feasible) point; None when not even the start could be evaluated.
    report : SolverReport
        `converged` by the Newton decrement; `undetermined` (in `notes` and the record)
        names the parameters of the directions that were held.
    """
    opt = (options or DEFAULTS).validate()
    t0 = time.perf_counter()
    nlp = cond.nlp
    free = list(nlp.free)
    n = len(free)
    lo, hi = cond.problem.space.z_lo, cond.problem.space.z_hi
    record = {"trust_radius": [], "model": [], "rejected": 0, "regrids": 0}
    cur = cond.start(np.clip(np.asarray(z0, dtype=float), lo, hi))

    def report(status, converged, it, notes=()):
        rec = dict(record, regrids=cond.regrids, evaluations=cond.evaluations,
                   chained=cond.chained,
                   failed_evaluations=dict(cond.failures.counts))
        notes = list(notes)
        summary = cond.failures.summary()
        if summary:
            notes.append(summary)
        return SolverReport(
            method="gauss_newton", status=status, success=converged, iterations=it,
            wall_s=time.perf_counter() - t0,
            objective=float(cur.f) if cur is not None else float("nan"),
            converged=converged, evaluations=cond.evaluations, gauss_newton=rec, notes=notes)

    if cur is None:
        return None, report("the constraints cannot be solved at the start", False, 0)
    delta = opt.trust
    S = np.zeros((n, n))
    use_s = False
    undetermined, svals = [], []
    for it in range(opt.max_iter + 1):
        z, J, r = cur.z, cur.J, cur.r
        g = J.T @ r  # gradient of F = |r|^2 / 2
        span = 1e-9 * np.maximum(1.0, np.abs(z))
        held = ((z <= lo + span) & (g > 0)) | ((z >= hi - span) & (g < 0))
        JtJ = J.T @ J
        # directions the data and prior cannot determine: held out of the step
        _, s_all, Vt = np.linalg.svd(J, full_matrices=True)
        s_all = np.concatenate([s_all, np.zeros(n - len(s_all))])
        null = Vt[s_all < opt.undetermined]
        svals = s_all.tolist()
        undetermined = sorted({free[k] for v in null for k in np.flatnonzero(np.abs(v) >= SHARE)})
        block = (null.T @ null) * (1e6 * max(1.0, float(s_all.max()) ** 2)) if len(null) else 0
        H = JtJ + (S if use_s else 0) + block
        H = 0.5 * (H + H.T)
        fi = np.flatnonzero(~held)
        Hf, gf = H[np.ix_(fi, fi)], g[fi]
        lam, V = np.linalg.eigh(Hf) if fi.size else (np.ones(0), np.eye(0))
        lam_pos = np.maximum(np.abs(lam), 1e-12 * max(1.0, float(np.abs(lam).max(initial=0))))
        # the Newton decrement in chi-square units (F = |r|^2 / 2: twice g^T H^-1 g)
        decrement = float(2 * ((V.T @ gf) ** 2 / lam_pos).sum()) if fi.size else 0.0
        if not quiet:  # through the progress reporter: a bar on a terminal, plain lines off it
            progress.current().update(f"gauss-newton iteration {it}, objective {cur.f:.8g}, "
                                      f"decrement {decrement:.2g}, trust {delta:.2g}")
        near = decrement < opt.decrement and lam.min(initial=1) > 0

        def converged(cur=cur, decrement=decrement, undetermined=undetermined, svals=svals,
                      it=it):
            notes = []
            if undetermined:
                notes.append("not determined by the data (held, not chased): "
                             + ", ".join(undetermined) + "; singular values "
                             + ", ".join(f"{v:.3g}" for v in svals))
            record.update(decrement=decrement, undetermined=undetermined,
                          singular_values=svals)
            return cur, report(f"Converged_By_Gauss_Newton: objective {cur.f:.8g}, decrement "
                               f"{decrement:.2g}", True, it, notes)

        if near and decrement < opt.decrement_target:
            return converged()
        if it == opt.max_iter:
            if near:
                return converged()
            break
        accepted = False
        while not accepted:
            d = trust_region_step(H, g, delta, z, lo, hi, held)
            dn = float(np.linalg.norm(d))
            if dn < 1e-12 * max(1.0, float(np.linalg.norm(z))):
                if near:
                    return converged()
                record.update(decrement=decrement, undetermined=undetermined,
                              singular_values=svals)
                return cur, report(f"no further step possible (objective {cur.f:.8g}, "
                                   f"decrement {decrement:.2g})", False, it,
                                   _undetermined_notes(undetermined, svals))
            pred = -float(g @ d + 0.5 * d @ H @ d)
            new = cond.at(z + d, cur)
            if new is None:
                record["rejected"] += 1
                if near:  # at the minimum to the accepted decrement: no need to go on
                    return converged()
                delta = 0.25 * dn
                continue
            act = 0.5 * (cur.f - new.f)
            rho = act / pred if pred > 0 else -1.0
            if rho < 0.25:
                delta = 0.25 * dn
            elif rho > 0.75 and dn > 0.99 * delta:
                delta = min(2 * delta, opt.trust_max)
            if rho > ETA:
                accepted = True
            else:
                record["rejected"] += 1
                if near:  # the objective's own noise: the minimum to the accepted decrement
                    return converged()
                if delta < 1e-10:
                    record.update(decrement=decrement, undetermined=undetermined,
                                  singular_values=svals)
                    return cur, report(f"trust region collapsed (objective {cur.f:.8g}, "
                                       f"decrement {decrement:.2g})", False, it,
                                       _undetermined_notes(undetermined, svals))
        # the structured correction: learn the second-order term from the step taken, and
        # keep the model (with or without it) that predicted the actual fall better
        y = new.J.T @ new.r - g
        y_sharp = (new.J - J).T @ new.r
        pred_gn = -float(g @ d + 0.5 * d @ JtJ @ d)
        pred_s = -float(g @ d + 0.5 * d @ (JtJ + S) @ d)
        if opt.structured:
            use_s = abs(pred_s - act) < abs(pred_gn - act)
            S = _dgw_update(S, d, y, y_sharp)
        record["trust_radius"].append(float(delta))
        record["model"].append("structured" if use_s else "gauss_newton")
        cur = new
    record.update(undetermined=undetermined, singular_values=svals)
    return cur, report(f"Maximum_Iterations_Exceeded ({opt.max_iter}; objective "
                       f"{cur.f:.8g})", False, opt.max_iter,
                       _undetermined_notes(undetermined, svals))


def _undetermined_notes(names, svals):
    if not names:
        return []
    return ["directions not determined by the data (held): " + ", ".join(names)
            + "; singular values " + ", ".join(f"{v:.3g}" for v in svals)]
