"""The fit's names where the command line, the studies and older scripts find them: `fit`
(shipident.identification.fitting), `FitResult` and `write_fit` (its result), `fit_selection`,
`select_data`, `priors_for`, the convex start and the verification helpers. The work is done
in shipident.identification, one module per noun."""

from .identification.convex import convex_step, forward_objective
from .identification.data import DataPoint, fit_selection, select_data
from .identification.fitting import fit
from .identification.result import FitResult, Parameter, write_fit
from .identification.space import ParameterSpace, approach_priors, priors_for
from .identification.verification import sign_changes, speed_dependence, verify

__all__ = ["fit", "FitResult", "Parameter", "write_fit", "DataPoint", "fit_selection",
           "select_data", "priors_for", "approach_priors", "ParameterSpace", "convex_step",
           "forward_objective", "sign_changes", "speed_dependence", "verify"]
