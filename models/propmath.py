"""Constants and numeric helpers of the propeller modules (`openwater`, `fourquadrant`, `cpp`,
`propulsors`): one code path for floats, numpy arrays and CasADi expressions, the validity-range
check of the open-water polynomials and their zero-thrust advance ratio.
"""

import math

import casadi as ca
import numpy as np
from scipy.optimize import brentq

from shipident.errors import UserError

PI = math.pi
#: tangential speed factor of the blade section at 0.7 R: 0.7 pi n D
K07 = 0.7 * PI
#: radius of that section over D (0.7 R = 0.35 D): tangential force = Q / (0.35 D)
R07 = 0.35


# ------------------------------------------------------------------------------------------
# numeric helpers: one code path for floats, numpy arrays and CasADi expressions
# ------------------------------------------------------------------------------------------
def _symbolic(*xs):
    return any(isinstance(x, (ca.SX, ca.MX, ca.DM)) for x in xs)


def _tanh(x):
    return ca.tanh(x) if _symbolic(x) else np.tanh(x)


def _exp(x):
    return ca.exp(x) if _symbolic(x) else np.exp(x)


def _sqrt(x):
    return ca.sqrt(x) if _symbolic(x) else np.sqrt(x)


def _cos(x):
    return ca.cos(x) if _symbolic(x) else np.cos(x)


def _sin(x):
    return ca.sin(x) if _symbolic(x) else np.sin(x)


def _atan(x):
    return ca.atan(x) if _symbolic(x) else np.arctan(x)


def _step(z):
    """Smooth unit step 0.5 (1 + tanh z)."""
    return 0.5 * (1.0 + _tanh(z))


def _check_range(what, value, lo, hi, model):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise UserError(f"{model}: {what} must be a number, got {value!r}") from None
    if not math.isfinite(x) or x < lo or x > hi:
        raise UserError(f"{model}: {what} = {value!r} is outside the validity range "
                        f"{lo:g}-{hi:g} of the series")
    return x


def _zero_thrust_J(K_T, J_hi=3.0):
    """Advance ratio of zero thrust of a first-quadrant K_T(J) (float function)."""
    grid = np.linspace(0.0, J_hi, 601)
    vals = np.array([float(K_T(j)) for j in grid])
    idx = np.nonzero(vals <= 0.0)[0]
    if idx.size == 0 or idx[0] == 0:
        raise UserError(f"open-water curve: K_T does not fall from positive to zero on "
                        f"0 <= J <= {J_hi:g}")
    i = idx[0]
    return float(brentq(lambda j: float(K_T(j)), grid[i - 1], grid[i], xtol=1e-12))

