"""The identification problem, without solving it: the ship, the free parameters' space, the
fitted data, the priors and which trials are transcribed how; and the objective's pieces, the
whitened data residuals and the prior residuals.

Objective: sum over the fitted table values of ((measured - model) / sigma)^2 plus
prior_weight * sum over free parameters of ((theta - prior mean) / prior std)^2 (and of the
approach speeds with a prior). The free parameters are written theta = mean + std * z
(`ParameterSpace`), so every decision variable is of order one; bounds where physics
requires them come from the ship's parameter set.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca

from ..models.ship import Ship
from ..shooting import TRACK
from ..trials import Trial
from .data import DataPoint
from .space import ParameterSpace


@dataclass
class Problem:
    """A MAP fit of one ship's free parameters to table values.

    Attributes
    ----------
    ship : Ship
        The model.
    space : ParameterSpace
        The free parameters, their priors and bounds.
    data : list of DataPoint
        The fitted table values.
    prior_weight : float
        Multiplies the prior term (0 switches it off).
    shootings : list of TrialShooting
        The trials transcribed by multiple shooting (`shipident.shooting.prepare_trial`).
    forward_trials : list of Trial
        The trials fitted by forward simulation (`ForwardTrial`).
    approach_priors : dict
        {trial id: (mean, std) in m/s}: priors on free approach speeds.
    """

    ship: Ship
    space: ParameterSpace
    data: list
    prior_weight: float
    shootings: list = field(default_factory=list)
    forward_trials: list = field(default_factory=list)
    approach_priors: dict = field(default_factory=dict)

    @property
    def free(self) -> list:
        return list(self.space.free)

    @property
    def track(self) -> bool:
        """Whether the track length must be a state: a fitted quantity of a multiple-shooting
        trial needs it."""
        fwd_ids = {t.id for t in self.forward_trials}
        return any(d.quantity in TRACK for d in self.data if d.trial not in fwd_ids)

    def points_of(self, trial: Trial) -> list[DataPoint]:
        """The data points of one trial."""
        return [d for d in self.data if d.trial == trial.id]

    def data_residuals(self, model: ca.MX) -> ca.MX:
        """(target - model) / sigma of every data point, `model` in `data` order."""
        data = self.data
        targets = ca.DM([d.target for d in data]) if data else ca.DM(0, 1)
        sigmas = ca.DM([d.sigma for d in data]) if data else ca.DM(0, 1)
        return (targets - model) / sigmas

    def prior_residuals(self, rows: list) -> ca.MX:
        """sqrt(prior_weight) times the whitened prior rows (z, then approach speeds)."""
        return math.sqrt(self.prior_weight) * ca.vertcat(*rows)
