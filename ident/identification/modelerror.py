"""The model error: how far the fitted model, not the measurement, is from the ship.

Every sea trial is fitted by a model that is not the ship, so the residuals carry a model
error besides the measurement noise. Per family of quantities (FAMILIES) a model-error
standard deviation tau_f is estimated from the fit's residuals, with

    sigma_total_i^2 = sigma_i^2 + tau_i^2,   tau_i = s_f |fitted_i| (unit "rel") or s_f ("deg"),

by maximising a likelihood of the fit linearised at its solution: y = f(theta_hat) + X (z -
z_hat) + e, e ~ N(0, V(s)), V = diag(sigma_total^2), with the free parameters z re-estimated
inside the criterion, so that the degrees of freedom they take are accounted for. Two
criteria, chosen by the number of fitted trials:

* leave-one-trial-out (method "loo", LOO_MIN_TRIALS trials or more, the default): each
  trial's residuals are predicted by the linearised fit of the other trials and their prior,
  e_(t) = e_t - X_t delta_(-t), with the predictive covariance V_t + X_t A_(-t)^-1 X_t^T, and
  s maximises the likelihood of those left-out residuals: the predictive sample reuse of
  Geisser (1975, JASA 70, 320), the cross-validation of Stone (1974, JRSS B 36, 111). It
  measures what the bands are for, the error of a manoeuvre the fit has not seen. For a model
  linear in one parameter it gives RSS / (n - 1), the REML answer.
* the restricted (marginal) likelihood (method "reml", fewer trials), the free parameters
  integrated out under their Gaussian prior (weight w):

    -2 log L_R(s) = log|V| + log|X^T V^-1 X + w I| + min_z [(u - X z)^T V^-1 (u - X z) + w |z|^2]

  (u = y - f(z_hat) + X z_hat). With the prior off (w = 0) this is the REML criterion of
  Patterson & Thompson (1971, Biometrika 58, 545) as written by Harville (1977, JASA 72, 320,
  eq. 3.3): the log|X^T V^-1 X| term is what takes the degrees of freedom of the fitted
  parameters into account, so that a table of 14 values fitted with 6 parameters does not
  under-state its model error by the factor sqrt(14/8) that the plain maximum likelihood
  would. With a prior it is the marginal likelihood (evidence) of the linear-Gaussian model
  (MacKay 1992, Neural Computation 4, 415), to which REML is the flat-prior limit.

A family with fewer than MIN_VALUES fitted values gets no scale of its own: such families share
one Birge-type ratio b (Birge 1932, Phys. Rev. 40, 207), tau_i = b sigma_i, estimated in the
same likelihood; its std is reported in the family's unit as b times the RMS of the family's
sigma_i (relative to |fitted_i| for "rel").

A component is kept only where the data ask for it: a positive estimate is set back to zero
unless it raises twice the log-likelihood by more than LR_KEEP = 2.71, the 5 % level of the
likelihood-ratio test of a variance at its boundary (the 50:50 mixture of chi2_0 and chi2_1;
Self & Liang 1987, JASA 82, 605). This is the point-mass prior at zero that keeps the model
error at zero when the data are consistent with their sigmas.

That point estimate (`std`) is what the data show; it is not what a prediction should use.
A table of 8 values that is consistent with its sigmas cannot rule out a model error of the
size of its noise, and a band built on tau = 0 then holds only the parameters' scatter. The
predictive band integrates over the uncertainty of each component given the data (the
posterior predictive variance of a hierarchical model, whose variance parameter is
integrated over rather than fixed at its mode: Gelman, Carlin, Stern & Rubin 2004, Bayesian
Data Analysis, 2nd ed., ch. 5):

    E[s_c^2 | data] = int s^2 L(s) p(s) ds / int L(s) p(s) ds,

L the same criterion's likelihood exp(-obj / 2) (restricted or leave-one-out) along s_c with
the other components at their estimates, p a half-t prior with PRIOR_NU = 3 degrees of
freedom and scale A_c, the RMS of the component's sigma_i / base_i (its members'
measurement sigma in the component's unit; 1 for the Birge ratio): the weakly informative
half-t of Gelman (2006, Bayesian Analysis 1, 515: the folded-t family, the half-Cauchy its
nu = 1 member, for a hierarchical scale with few groups), which makes a model error
larger than the noise possible without forcing it. nu = 3 is the heaviest-tailed Student-t
whose second moment is finite (A^2 nu / (nu - 2) = 3 A^2), so that E[s^2] exists for any
likelihood, the flat one included; the heavy tail leaves a model error the data determine
(the likelihood peaked well away from A) close to its estimate. The integral is by the
midpoint rule over s = A tan(phi), phi uniform on [0, pi/2) (the integrand is smooth in phi
up to its end), with nodes dense around a positive estimate, where the likelihood peaks.
sqrt(E[s_c^2]) is `std_predictive`; predictions, the sandwich covariance (`covariance_total`,
linear in tau^2, so that its expectation is the sandwich at E[tau^2]) and the bands use it.
It is positive even when `std` is zero, and the data decide how far above zero.

The fit's parameter values are those of the measurement-sigma fit; only their covariance
under the estimated errors changes: the sandwich A^-1 (J_d^T W J_d + w I) A^-1, A = J_d^T J_d +
w I, W = diag(sigma_total^2 / sigma^2) in the whitened space (Huber 1967; White 1980,
Econometrica 48, 817), which is the covariance of the measurement-sigma estimate when the
errors have the variances V. It equals the measurement covariance when every s_f is zero.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from scipy.optimize import minimize

#: family -> (unit, quantities). Lengths and times relative to the value, angles in degrees;
#: every registry quantity not listed here is in "other" (relative).
FAMILIES = {
    "turning": ("rel", ("advance_m", "transfer_m", "tactical_diameter_m", "turning_diameter_m",
                        "turning_radius_m")),
    "overshoot": ("deg", ("overshoot_deg",)),
    "stopping": ("rel", ("track_reach_m", "head_reach_m", "stop_time_s", "zero_pitch_time_s")),
    "straight_run": ("rel", ("run_time_s", "max_speed_m_s", "mean_speed_m_s",
                             "time_to_speed_s")),
    "other": ("rel", ()),
}
#: fewest fitted values of a family that get a model-error scale of their own
MIN_VALUES = 3
#: 2 log L_R gain below which a component stays at zero (5 % of 1/2 chi2_0 + 1/2 chi2_1)
LR_KEEP = 2.71
#: fewest trials for the leave-one-trial-out criterion (else the restricted likelihood)
LOO_MIN_TRIALS = 3
#: floor of |fitted| for a relative model error (a value of zero has none)
_TINY = 1e-9
#: degrees of freedom of the half-t prior of the predictive model error (module docstring)
PRIOR_NU = 3
#: quadrature nodes of the predictive integral: over the half line, and around the estimate
_NODES_TAN, _NODES_PEAK = 120, 41


def family_of(quantity: str) -> str:
    """The model-error family of a registry quantity ("other" when no family lists it)."""
    for name, (_, quantities) in FAMILIES.items():
        if quantity in quantities:
            return name
    return "other"


def unit_of(family: str) -> str:
    """"rel" (a fraction of the value) or "deg" (an angle)."""
    return FAMILIES[family][0]


def scale_of(family: str, value: float) -> float:
    """The factor turning a family's std into a value's: |value| for "rel", 1 for "deg"."""
    return max(abs(value), _TINY) if unit_of(family) == "rel" else 1.0


def model_std(model_error: Mapping | None, quantity: str, value: float,
              predictive: bool = False) -> float | None:
    """The model-error std of a predicted value (the quantity's unit); None when the fit has
    no model-error record or the quantity's family had no fitted value. predictive: the
    family's `std_predictive` (module docstring; `std` for a record made before it), the
    std of a prediction; else its point estimate `std`, that of the fit's residuals."""
    if not model_error:
        return None
    fam = model_error.get(family_of(quantity)) or {}
    std = fam.get("std_predictive", fam.get("std")) if predictive else fam.get("std")
    if std is None:
        return None
    return float(std) * scale_of(family_of(quantity), value)


def _neg2_loglik(tau2, sigma2, e, X, Jp, rp):
    """-2 log L_R of the linearised model (module docstring), constants dropped: e the
    residuals at the fit, X = d model / dz, Jp and rp the prior rows' Jacobian and values."""
    v = sigma2 + tau2
    Xw = X / v[:, None]
    A = X.T @ Xw + Jp.T @ Jp
    # a tiny ridge: a direction neither data nor prior determine adds a constant only
    A = A + 1e-12 * (np.trace(A) / max(len(A), 1) + 1.0) * np.eye(len(A))
    logdet_a = np.linalg.slogdet(A)[1] if len(A) else 0.0
    b = Xw.T @ e - Jp.T @ rp
    q = float(e @ (e / v) + rp @ rp - (b @ np.linalg.solve(A, b) if len(A) else 0.0))
    return float(np.sum(np.log(v)) + logdet_a + q)


def _neg2_loo(tau2, sigma2, e, X, Jp, rp, groups):
    """-2 log of the leave-one-trial-out predictive likelihood (module docstring): each
    trial's residuals predicted by the linearised fit of the others, e_(t) = e_t - X_t
    delta_(-t), with covariance V_t + X_t A_(-t)^-1 X_t^T."""
    v = sigma2 + tau2
    Xw = X / v[:, None]
    A = X.T @ Xw + Jp.T @ Jp
    ridge = 1e-12 * (np.trace(A) / max(len(A), 1) + 1.0) * np.eye(len(A))
    b = Xw.T @ e - Jp.T @ rp
    total = 0.0
    for idx in groups:
        Xt, et, vt = X[idx], e[idx], v[idx]
        At = A - Xt.T @ (Xt / vt[:, None]) + ridge
        bt = b - Xt.T @ (et / vt)
        delta = np.linalg.solve(At, bt) if len(At) else np.zeros(0)
        pred = et - Xt @ delta
        S = np.diag(vt) + (Xt @ np.linalg.solve(At, Xt.T) if len(At) else 0.0)
        total += float(np.linalg.slogdet(S)[1] + pred @ np.linalg.solve(S, pred))
    return total


def estimate(residuals: Sequence[Mapping], jacobian: np.ndarray | None = None,
             prior_jacobian: np.ndarray | None = None,
             prior_residuals: np.ndarray | None = None, method: str | None = None,
             predictive: bool = True) -> dict:
    """The model error of a fit (module docstring): fit.json's `model_error` record.

    Parameters
    ----------
    residuals : sequence of mapping
        fit.json's residual records (quantity, measured, fitted, sigma), in the data order of
        `jacobian`.
    jacobian : ndarray, optional
        The whitened data Jacobian d((measured - model) / sigma)/dz (n x p, the free
        parameters not held on a bound); None or p = 0: nothing fitted (plain likelihood).
    prior_jacobian, prior_residuals : ndarray, optional
        The whitened prior rows at the fit (sqrt(w) z and any approach-speed priors) and their
        Jacobian with respect to the same z (default: none, a flat prior: REML).
    method : str, optional
        "loo" or "reml" (default: by the number of trials, LOO_MIN_TRIALS).
    predictive : bool
        Compute std_predictive (False: null, for a study of the point estimate alone).

    Returns
    -------
    dict
        {family: {std, std_predictive, unit, n_values, method}} for every family of
        FAMILIES; std (the estimate) and std_predictive (sqrt E[s^2 | data], module
        docstring) in the family's unit ("rel": a fraction of the value, "deg": degrees),
        None where the family has no fitted value; method "loo" or "reml" (own scale),
        "birge" (shared ratio), "none" (no fitted value).
    """
    n = len(residuals)
    fams = [family_of(r["quantity"]) for r in residuals]
    counts = {f: fams.count(f) for f in FAMILIES}
    own = [f for f in FAMILIES if counts[f] >= MIN_VALUES]
    shared = [f for f in FAMILIES if 0 < counts[f] < MIN_VALUES]
    sigma = np.array([float(r["sigma"]) for r in residuals])
    fitted = np.array([float(r["fitted"]) for r in residuals])
    e = np.array([float(r["measured"]) - float(r["fitted"]) for r in residuals])
    scale = np.array([scale_of(f, v) for f, v in zip(fams, fitted)])
    # the linear model in measurement units: model = f(z_hat) + X (z - z_hat), X = -sigma J
    if jacobian is None or n == 0 or np.size(jacobian) == 0:
        X = np.zeros((n, 0))
    else:
        X = -sigma[:, None] * np.asarray(jacobian, dtype=float).reshape(n, -1)
    p = X.shape[1]
    if prior_jacobian is None or p == 0:
        Jp, rp = np.zeros((0, p)), np.zeros(0)
    else:
        Jp = np.asarray(prior_jacobian, dtype=float).reshape(-1, p)
        rp = np.asarray(prior_residuals, dtype=float).ravel()
    sigma2 = sigma ** 2
    comps = own + (["_birge"] if shared else [])
    # tau_i^2 = s_c^2 * base_i^2 for the component c of value i
    base = np.where([f in shared for f in fams], sigma, scale)
    member = np.array([[(f == c) or (c == "_birge" and f in shared) for f in fams]
                       for c in comps], dtype=float).reshape(len(comps), n)

    def tau2(s):
        return (member.T @ np.asarray(s) ** 2) * base ** 2 if comps else np.zeros(n)

    trials = [r.get("trial") for r in residuals]
    groups = [[i for i, t in enumerate(trials) if t == g] for g in dict.fromkeys(trials)]
    if method is None:
        method = "loo" if len(groups) >= LOO_MIN_TRIALS else "reml"

    def obj(s):
        if method == "loo":
            return _neg2_loo(tau2(s), sigma2, e, X, Jp, rp, groups)
        return _neg2_loglik(tau2(s), sigma2, e, X, Jp, rp)

    # back to zero unless the data ask for it (LR_KEEP): the weakest component first, and
    # once at zero it stays there
    zeroed = set()
    s = _maximise(obj, comps, member, e, base, sigma)
    while True:
        full = obj(s)
        weakest = None
        for k in range(len(comps)):
            if k in zeroed:
                continue
            off = _maximise(obj, comps, member, e, base, sigma, fixed_zero=zeroed | {k},
                            start=np.where(np.arange(len(comps)) == k, 0.0, s))
            gain = obj(off) - full
            if gain < LR_KEEP and (weakest is None or gain < weakest[0]):
                weakest = (gain, k, off)
        if weakest is None:
            break
        zeroed.add(weakest[1])
        s = weakest[2]
    pred = np.full(len(comps), np.nan)
    for k in range(len(comps) if predictive else 0):
        m = member[k] > 0
        prior_scale = float(np.sqrt(np.mean((sigma[m] / base[m]) ** 2)))

        def along(x, k=k):
            return obj(np.where(np.arange(len(comps)) == k, x, s))

        pred[k] = math.sqrt(posterior_mean_square(along, prior_scale, float(s[k])))
    out = {}
    for f in FAMILIES:
        rec = {"unit": unit_of(f), "n_values": counts[f]}
        if counts[f] == 0:
            rec.update(std=None, std_predictive=None, method="none")
        elif f in own:
            k = comps.index(f)
            rec.update(std=float(s[k]), std_predictive=_number(pred[k]), method=method)
        else:
            k = comps.index("_birge")
            idx = [i for i in range(n) if fams[i] == f]
            rms = float(np.sqrt(np.mean((sigma[idx] / scale[idx]) ** 2)))
            rec.update(std=float(s[k]) * rms, std_predictive=_number(pred[k] * rms),
                       method="birge", birge_ratio=float(s[k]),
                       birge_ratio_predictive=_number(pred[k]))
        out[f] = rec
    return out


def _maximise(obj, comps, member, e, base, sigma, fixed_zero=(), start=None):
    """argmin of obj over s >= 0 (components in fixed_zero held at 0), from the zero vector,
    a moment estimate and `start`, by L-BFGS-B."""
    k = len(comps)
    if k == 0:
        return np.zeros(0)
    # moment estimate: the RMS of the residual beyond its sigma, in the component's units
    moment = np.zeros(k)
    for c in range(k):
        m = member[c] > 0
        excess = np.mean(np.clip(e[m] ** 2 - sigma[m] ** 2, 0, None) / base[m] ** 2)
        moment[c] = math.sqrt(excess)
    bounds = [(0.0, 0.0) if c in fixed_zero else (0.0, None) for c in range(k)]
    # not from zero: the criterion is even in s, so s = 0 is always stationary
    starts = [np.maximum(moment, 1e-3), 3 * moment + 1e-2]
    if start is not None:
        starts.append(np.asarray(start, dtype=float))
    best, best_val = np.zeros(k), obj(np.zeros(k))
    for s0 in starts:
        s0 = np.where([c in fixed_zero for c in range(k)], 0.0, s0)
        res = minimize(obj, s0, method="L-BFGS-B", bounds=bounds)
        if res.fun < best_val:
            best, best_val = np.asarray(res.x, dtype=float), float(res.fun)
    return best


def _number(x):
    return float(x) if math.isfinite(x) else None


def posterior_mean_square(neg2_loglik, prior_scale: float, estimate: float = 0.0,
                          nu: float = PRIOR_NU) -> float:
    """E[s^2 | data] of a model-error scale s >= 0 (module docstring): the likelihood
    exp(-neg2_loglik(s) / 2) times the half-t prior (1 + (s / A)^2 / nu)^(-(nu + 1) / 2),
    A = prior_scale, by the midpoint rule (_quadrature). s and A in one unit, the result
    in its square."""
    A = float(prior_scale)
    if not A > 0:
        return float(estimate) ** 2
    x, w = _quadrature(A, float(estimate))
    log_post = np.array([-0.5 * neg2_loglik(v) for v in x])
    log_post += -0.5 * (nu + 1) * np.log1p((x / A) ** 2 / nu)
    w = w * np.exp(log_post - np.max(log_post))
    return float(np.sum(w * x ** 2) / np.sum(w))


def _quadrature(A, estimate):
    """Midpoint nodes and weights over s in [0, inf): with estimate = 0 the map s = A tan(phi),
    phi on [0, pi/2), on which a half-t prior times a bounded likelihood (s^2 included) is
    smooth up to the end; with an estimate, [0, e/2] and e [1/2, 3/2] (the likelihood's peak,
    however narrow it is, _NODES_PEAK nodes) linear and beyond it s = 3e/2 + max(A, e)
    tan(phi)."""
    def mid(lo, hi, n):
        h = (hi - lo) / n
        return lo + h * (np.arange(n) + 0.5), np.full(n, h)

    def tail(start, c, n):
        phi, h = mid(0.0, 0.5 * math.pi, n)
        return start + c * np.tan(phi), h * c / np.cos(phi) ** 2

    if not estimate > 0:
        return tail(0.0, A, _NODES_TAN)
    parts = [mid(0.0, 0.5 * estimate, _NODES_PEAK // 2),
             mid(0.5 * estimate, 1.5 * estimate, _NODES_PEAK),
             tail(1.5 * estimate, max(A, estimate), _NODES_TAN)]
    return np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts])


def total_sigmas(residuals: Sequence[Mapping], model_error: Mapping,
                 predictive: bool = False) -> np.ndarray:
    """sqrt(sigma_i^2 + tau_i^2) of each residual record (its quantity's unit); tau the
    point estimate, or with predictive the predictive one (model_std)."""
    out = []
    for r in residuals:
        tau = model_std(model_error, r["quantity"], float(r["fitted"]), predictive) or 0.0
        out.append(math.hypot(float(r["sigma"]), tau))
    return np.array(out)


def sandwich(jacobian: np.ndarray, prior_jacobian: np.ndarray | None,
             ratio2: np.ndarray) -> np.ndarray:
    """The covariance of the scaled parameters z of the measurement-sigma fit when the data
    errors have variances ratio2 * sigma^2 (module docstring): A^-1 M A^-1, with
    A = J_d^T J_d + J_p^T J_p and M = J_d^T diag(ratio2) J_d + J_p^T J_p."""
    J = np.asarray(jacobian, dtype=float)
    Jp = np.zeros((0, J.shape[1])) if prior_jacobian is None else np.asarray(prior_jacobian)
    P = Jp.T @ Jp
    A = J.T @ J + P
    M = J.T @ (np.asarray(ratio2)[:, None] * J) + P
    A_inv = np.linalg.pinv(A, rcond=1e-12)
    return A_inv @ M @ A_inv


def of_fit(residuals: Sequence[Mapping], jacobian_data, jacobian_prior, residual_prior,
           keep: Sequence[int], std: np.ndarray) -> tuple[dict, np.ndarray, float]:
    """The model error of a fit, the parameters' covariance with it and the chi-square with
    the total sigmas.

    Parameters
    ----------
    residuals : sequence of mapping
        fit.json's residual records (data order).
    jacobian_data, jacobian_prior : ndarray
        The whitened data and prior rows of dr/dz (columns `keep`).
    residual_prior : ndarray
        The whitened prior rows' values at the fit.
    keep : sequence of int
        The free parameters (of all `len(std)`) that the Jacobians' columns are.
    std : ndarray
        The parameters' scaling: theta = mean + std z (their units).

    Returns
    -------
    (dict, ndarray, float)
        fit.json's `model_error`, `covariance_total` (the sandwich in the parameters' units
        at the predictive model error; rows and columns of parameters held on a bound zero)
        and `chi2_total` (with the point estimate: the fit's residuals).
    """
    p = len(std)
    n = len(residuals)
    Jd = np.zeros((n, 0)) if jacobian_data is None else np.asarray(jacobian_data).reshape(n, -1)
    Jp = None if jacobian_prior is None else np.asarray(jacobian_prior).reshape(-1, Jd.shape[1])
    rec = estimate(residuals, Jd, Jp, residual_prior)
    total = total_sigmas(residuals, rec)
    sigma = np.array([float(r["sigma"]) for r in residuals])
    e = np.array([float(r["measured"]) - float(r["fitted"]) for r in residuals])
    chi2_total = float(np.sum((e / total) ** 2)) if n else 0.0
    C_z = np.zeros((p, p))
    if Jd.shape[1]:
        C_keep = sandwich(Jd, Jp, (total_sigmas(residuals, rec, predictive=True) / sigma) ** 2)
        C_z[np.ix_(list(keep), list(keep))] = C_keep
    return rec, np.outer(std, std) * C_z, chi2_total
