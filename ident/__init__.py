"""shipident: differentiable ship manoeuvring models identified from sea-trial tables.

The public API (the contract's Python section)::

    import shipident
    ship = shipident.load_ship("kvlcc2_l7")
    result = shipident.simulate(ship, "turn:35", u0=1.0)
    result.metrics["tactical_diameter_m"], result.to_pandas(), result.plot()
    shipident.synth("kvlcc2_l7", ["turn:35", "zigzag:20/20"], overrides={"N_r": -0.04},
                    out="twin.yaml")
    fit = shipident.fit("twin.yaml", free=["N_r", "Y_v"], kinds=["simulation"])
    fit.parameters["N_r"].value, fit.parameters["N_r"].std, fit.chi2, fit.to_pandas()
    fit.save("out"); fit = shipident.load_fit("out")
    fit.predict("turn:25", u0=1.0).metrics["tactical_diameter_m"].std

Layers, each importing only those below (ARCHITECTURE.md): errors and units; `shipident.models`
(physics only); manoeuvres; data (trial files, ships from their particulars); simulation;
identification; reporting; the command line (`shipident.cli`).
"""

__version__ = "0.1.0"

from .api import fit, load_fit, load_ship, simulate, synth  # noqa: E402  (after __version__: cli reads it)
from .errors import ManoeuvreError, ShipidentError, SolveError, UserError  # noqa: E402
from .identification.result import FitResult, Parameter  # noqa: E402
from .predict import Metric, Prediction  # noqa: E402
from .simulation import SimulationResult  # noqa: E402

__all__ = ["load_ship", "simulate", "synth", "fit", "load_fit", "FitResult", "Parameter",
           "Prediction", "Metric", "SimulationResult", "ShipidentError", "UserError",
           "ManoeuvreError", "SolveError", "__version__"]
