"""The analysis at the solution: which parameters sit on a bound, the constrained
Gauss-Newton covariance, the effective degrees of freedom and identifiability.

With y the states, phase durations and steady-approach unknowns, the constraints c(z, y) = 0
fix y given z, so dy/dz = -c_y^-1 c_z and the whitened residuals have the reduced Jacobian
J = r_z + r_y dy/dz. The covariance of z is (J^T J)^-1 (prior rows included), of theta
diag(std) C_z diag(std); a parameter at an active bound is held fixed in it and flagged.
Effective degrees of freedom: data count minus the trace of the data block of the hat matrix
J C J^T. Identifiability: singular values of the data block of J in prior-std units; a
direction whose singular value is below IDENT_THRESHOLD moves the data by less than that many
sigma per prior std: the data cannot determine it, and the parameters with a large share in
it are named.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .multiple_shooting import ShootingNLP

#: The singular value (data sigma per prior std) below which a direction is undetermined.
IDENT_THRESHOLD = 0.1
SHARE = 0.3  # |component| of an undetermined direction from which a parameter is named


@dataclass
class Analysis:
    """The linearised statistics of a solution (theta units: the parameters' own).

    Attributes
    ----------
    theta : ndarray
        The fitted values, clipped to their bounds.
    at_bound : list of bool
        Per free parameter: within 1e-6 (relative, at least absolute) of a bound.
    covariance, correlation : ndarray
        Of theta; rows and columns of parameters at a bound are zero.
    std : ndarray
        sqrt(diag(covariance)).
    residuals : ndarray
        The whitened residuals, data then prior rows.
    chi2 : float
        The data part of the objective.
    dof_effective : float
        Data count minus the hat matrix's data trace.
    identifiability : dict
        singular_values, threshold, units, unidentifiable (fit.json's record).
    jacobian_data, jacobian_prior : ndarray
        The whitened data and prior rows of the reduced Jacobian dr/dz, columns `keep`
        (the model-error estimate, `shipident.identification.modelerror`, reads them).
    keep : list of int
        The free parameters not held on a bound (the Jacobians' columns).
    """

    theta: np.ndarray
    at_bound: list
    covariance: np.ndarray
    correlation: np.ndarray
    std: np.ndarray
    residuals: np.ndarray
    chi2: float
    dof_effective: float
    identifiability: dict
    jacobian_data: np.ndarray | None = None
    jacobian_prior: np.ndarray | None = None
    keep: list | None = None


def at_bounds(theta: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> list:
    """Per value: whether it is within 1e-6 (relative, at least absolute) of a bound."""
    out = []
    for k in range(len(theta)):
        tol = 1e-6 * max(1.0, abs(theta[k]))
        out.append(bool(theta[k] - lo[k] < tol or hi[k] - theta[k] < tol))
    return out


def unidentifiable(Jd: np.ndarray, names: list) -> tuple[list, list]:
    """(singular values of the data Jacobian Jd, names of the parameters with a share of at
    least SHARE in a direction below IDENT_THRESHOLD or in the null space)."""
    _, s, Vt = np.linalg.svd(Jd, compute_uv=True, full_matrices=False)
    unident = []
    for i in range(len(names)):
        si = s[i] if i < len(s) else 0.0
        if si < IDENT_THRESHOLD:
            vec = Vt[i] if i < Vt.shape[0] else np.eye(len(names))[i]
            for k in np.flatnonzero(np.abs(vec) >= SHARE):
                if names[k] not in unident:
                    unident.append(names[k])
    if len(s) < len(names):  # more free parameters than data: the rest are undetermined
        null = Vt.shape[0]
        _, _, Vfull = np.linalg.svd(Jd, full_matrices=True)
        for vec in Vfull[null:]:
            for k in np.flatnonzero(np.abs(vec) >= SHARE):
                if names[k] not in unident:
                    unident.append(names[k])
    return s.tolist(), unident


def analyse(nlp: ShootingNLP, w: np.ndarray) -> Analysis:
    """The statistics of the solution w of `nlp` (see the module docstring)."""
    space, free = nlp.space, nlp.free
    iz = np.flatnonzero(nlp.kinds == "z")
    # IPOPT relaxes bounds by ~1e-8 (bound_relax_factor): put a value that sits on its
    # bound back inside, so the parameter set accepts it
    theta = space.clipped(w[iz])
    at_bound = at_bounds(theta, space.theta_lo, space.theta_hi)
    fixed = [k for k, b in enumerate(at_bound) if b]
    r, J, keep = nlp.reduced_jacobian(w, fixed)
    nd = len(nlp.data)
    Jd = J[:nd]
    JtJ = J.T @ J
    C_keep = np.linalg.pinv(JtJ, rcond=1e-12)
    C_z = np.zeros((len(free), len(free)))
    C_z[np.ix_(keep, keep)] = C_keep
    C = np.outer(space.std, space.std) * C_z
    std = np.sqrt(np.clip(np.diag(C), 0, None))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = C / np.outer(std, std)
    corr = np.where(np.isfinite(corr), corr, 0.0)
    hat_trace = float(np.trace(Jd @ C_keep @ Jd.T)) if nd else 0.0
    svals, unident = (unidentifiable(Jd, [free[k] for k in keep]) if nd and keep
                      else ([], []))
    ident = {"singular_values": svals, "threshold": IDENT_THRESHOLD,
             "units": "data sigma per prior std", "unidentifiable": unident}
    # the Jacobians as fresh C-ordered arrays: the model error's BLAS products of a view
    # differ in the last bits from those of the same numbers received from a worker (which
    # arrive C-ordered), and a fit's record must not depend on where its start ran
    return Analysis(theta, at_bound, C, corr, std, r, float(np.sum(r[:nd] ** 2)),
                    float(nd - hat_trace), ident, np.ascontiguousarray(Jd),
                    np.ascontiguousarray(J[nd:]), list(keep))
