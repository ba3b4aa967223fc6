"""The one finite-difference helper: a partial derivative of a vector function along one
coordinate, central where both steps are allowed and succeed, one-sided otherwise (the
forward runs of a trial, the polish's Hessian, the convex start's Jacobian, a prediction's
sensitivity)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Evaluate = Callable[[np.ndarray], "np.ndarray | None"]


def _step(x: np.ndarray, k: int, delta: float) -> np.ndarray:
    xk = np.array(x, dtype=float)
    xk[k] = x[k] + delta
    return xk


def partial(f: Evaluate, x: np.ndarray, k: int, h: float, f0: np.ndarray | None = None,
            lo: float = -np.inf, hi: float = np.inf, central: bool = True) -> np.ndarray | None:
    """d f / d x_k by a difference of step h.

    Parameters
    ----------
    f : callable
        x -> ndarray, or None where it cannot be evaluated (a failed run); an exception it
        raises propagates.
    x : ndarray
        The point.
    k : int
        The coordinate.
    h : float
        The step, in x's units (> 0).
    f0 : ndarray, optional
        f(x), for a one-sided difference.
    lo, hi : float
        The bounds of x_k: a step that leaves [lo, hi] is not taken.
    central : bool
        True: (f(x + h) - f(x - h)) / 2h, falling back to the one-sided difference from
        inside the bounds or on the side that can be evaluated (f(x + h) first). False: the
        forward difference (f(x + h) - f0) / h, inward (step -h) where x + h is beyond hi.

    Returns
    -------
    ndarray or None
        The derivative, None where no side could be taken.
    """
    if not central:
        d = h if x[k] + h <= hi else -h
        up = f(_step(x, k, d))
        return None if up is None else (up - f0) / d
    up = f(_step(x, k, h)) if lo <= x[k] + h <= hi else None
    dn = f(_step(x, k, -h)) if lo <= x[k] - h <= hi else None
    if up is not None and dn is not None:
        return (up - dn) / (2 * h)
    if up is not None:
        return (up - f0) / h
    if dn is not None:
        return (f0 - dn) / h
    return None
