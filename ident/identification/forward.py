"""The forward transcription: one trial fitted by single shooting, its table values from the
forward simulator as a CasADi function of the whitened parameters z (`ForwardTrial`) with
finite-difference derivatives (`ForwardJacobian`)."""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import numpy as np

from ..errors import ManoeuvreError, UserError
from ..models.ship import Ship
from ..simulation import simulate
from ..trials import Trial
from .data import table_value
from .finite import partial
from .space import ParameterSpace

#: The row of a forward-simulated trial that holds its steady approach speed (m/s), for an
#: approach-speed prior (fit.priors "u0:TRIAL"); not a registry quantity.
APPROACH_ROW = "approach_speed"
FORWARD_FD_STEP = 1e-3  # central-difference step of a forward-simulated trial, in prior std


class ForwardTrial(ca.Callback):
    """One trial fitted by single shooting: its table values (in `rows` order, (quantity,
    index) pairs) from the forward simulator as a function of the whitened parameters z,
    with finite-difference derivatives (`ForwardJacobian`).

    For trials whose model is not smooth enough for multiple shooting: the RoRo crash
    stops, where the crash-stop program's latch, the governor's idle floor and the pitch
    actuator's rate limit switch inside the intervals and IPOPT, given their exact but
    switching interval Jacobians, oscillated for 300 iterations. The simulator integrates
    through the switches with its own step, and differences taken over a finite step are
    steadier than the pointwise derivatives. Also what fits a quantity no phase boundary
    holds (the time to zero pitch). A run that fails (an event never reached) returns NaN,
    which IPOPT treats as an evaluation error and steps back from.

    Parameters
    ----------
    name : str
        The CasADi function's name.
    ship : Ship
        The model.
    trial : Trial
        The trial to simulate.
    space : ParameterSpace
        The free parameters' whitening and bounds; the steps of the Jacobian stay within
        `space.z_lo`, `space.z_hi` (beyond a bound a parameter is not a ship, e.g. a
        reversing-bucket efficiency above 1).
    rows : sequence of (quantity, index)
        The values returned, in order.
    """

    def __init__(self, name: str, ship: Ship, trial: Trial, space: ParameterSpace,
                 rows: Sequence[tuple]):
        ca.Callback.__init__(self)
        self.ship, self.trial, self.space, self.rows = ship, trial, space, list(rows)
        self.free = list(space.free)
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

    def values(self, z: np.ndarray) -> np.ndarray:
        """The trial's values at z (NaN where the run fails), cached."""
        key = tuple(np.round(np.asarray(z, dtype=float).ravel(), 14))
        if key in self.cache:
            return self.cache[key]
        out = np.full(len(self.rows), np.nan)
        try:
            theta = self.space.clipped(key)
            s = self.ship.with_params(**dict(zip(self.free, theta)))
            res = simulate(s, self.trial.spec, conditions=self.trial.conditions)
            # the steady approach speed (m/s) is a row too where it has a prior
            metrics = dict(res.metrics, **{APPROACH_ROW: res.u0})
            for k, (q, index) in enumerate(self.rows):
                v = table_value(metrics, q, index)
                if v is not None:
                    out[k] = v
        except (ManoeuvreError, UserError):
            pass
        if len(self.cache) > 256:
            self.cache.clear()
        self.cache[key] = out
        return out

    def _finite_values(self, z):
        out = self.values(z)
        return out if np.all(np.isfinite(out)) else None

    def jacobian(self, z: np.ndarray) -> np.ndarray:
        """d values / d z by central differences of step FORWARD_FD_STEP, one-sided where a
        parameter is within a step of its bound or where one side's run fails (NaN where
        both do)."""
        z = np.asarray(z, dtype=float).ravel()
        J = np.full((len(self.rows), z.size), np.nan)
        h = FORWARD_FD_STEP
        f0 = self.values(z)
        for k in range(z.size):
            col = partial(self._finite_values, z, k, h, f0, self.space.z_lo[k],
                          self.space.z_hi[k])
            if col is not None:
                J[:, k] = col
        return J

    def eval(self, arg):
        return [ca.DM(self.values(np.asarray(arg[0]).ravel()))]

    def has_jacobian(self):
        return True

    def get_jacobian(self, name, inames, onames, opts):
        self.jac = ForwardJacobian(name, self, opts)
        return self.jac


class ForwardJacobian(ca.Callback):
    """The Jacobian of a `ForwardTrial` (inputs z and its nominal output, as CasADi asks)."""

    def __init__(self, name: str, forward: ForwardTrial, opts: dict):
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
