"""Ship models, physics only: parameters and force components written in CasADi SX, assembled
into one right-hand side per ship (`Ship.rhs`). Builders take particulars (`ShipData`) and never
open a file; `shipident.load_ship(name)` reads a built-in ship's trial file and builds it."""

from .parameters import Parameter, ParameterSet
from .ship import Component, Context, Ship
from .shipdata import ShipData
from .ships import build, known_ships

__all__ = ["Parameter", "ParameterSet", "Ship", "Component", "Context", "ShipData", "build",
           "known_ships"]
