"""The manoeuvre kinds and the parsing of a spec as the contract spells it (`turn:35`,
`zigzag:20/20,n=5,first=port`, `crashstop`, `stop:idle,reverse@1600`, `straightrun:1500`,
`accel`, `williamson`, `spiral`).

A spec is parsed once into a `Manoeuvre` of its kind; the simulator and the fit both build
their phase chains from it. Adding a manoeuvre is its module (a `Manoeuvre` subclass) and one
line here: its import and its entry in the tuple of KINDS (or `register` at run time).
"""

from ..errors import UserError
from ..registry import METRICS
from .accel import Accel
from .base import Manoeuvre
from .crashstop import CrashStop
from .spiral import Spiral
from .stop import Stop
from .straightrun import StraightRun
from .turn import Turn
from .williamson import Williamson
from .zigzag import ZigZag

__all__ = ["KINDS", "register", "parse_spec", "compute_metrics"]

#: the manoeuvre classes by kind, in the contract's order
KINDS: dict[str, type[Manoeuvre]] = {}


def register(cls: type[Manoeuvre]) -> type[Manoeuvre]:
    """Make `cls` (a `Manoeuvre` subclass with a `kind`) the manoeuvre of its kind; returns
    it, so it can decorate the class. Raises TypeError for another class and ValueError when
    it produces a name the metric registry does not know, or fits one it does not produce."""
    if not (isinstance(cls, type) and issubclass(cls, Manoeuvre) and cls.kind):
        raise TypeError(f"{cls!r} is not a Manoeuvre subclass with a kind")
    unknown = set(cls.produces) - set(METRICS)
    if unknown or not set(cls.fittable) <= set(cls.produces):
        raise ValueError(f"manoeuvre {cls.kind!r}: produces unknown quantities "
                         f"{sorted(unknown)} or fits quantities it does not produce")
    KINDS[cls.kind] = cls
    return cls


for _cls in (Turn, ZigZag, CrashStop, Stop, StraightRun, Accel, Williamson, Spiral):
    register(_cls)


def parse_spec(text: str) -> Manoeuvre:
    """Parse a manoeuvre spec string into the `Manoeuvre` of its kind.

    Parameters
    ----------
    text : str
        The spec, e.g. ``"turn:35"``; surrounding blanks are ignored, the kind is not
        case-sensitive.

    Returns
    -------
    Manoeuvre

    Raises
    ------
    UserError
        Naming the problem (an unknown kind, a bad or missing argument).
    """
    if not isinstance(text, str) or not text.strip():
        raise UserError(f"manoeuvre spec must be a non-empty string, got {text!r}")
    spec = text.strip()
    kind = spec.partition(":")[0].strip().lower()
    if kind not in KINDS:
        raise UserError(f"unknown manoeuvre {kind!r} in {spec!r}; known: {', '.join(KINDS)}")
    return KINDS[kind].parse(spec)


def compute_metrics(spec: Manoeuvre | str, traj, L: float, U0: float) -> dict:
    """Registry metrics of manoeuvre `spec` (a `Manoeuvre` or a spec string) measured on
    `traj`: `spec.metrics(traj, L, U0)` (L ship length in m, U0 approach speed in m/s).

    Returns {registry name: value} in registry units (m, s, deg, %, m/s, - for `_nd`), list
    metrics as lists of floats; only the metrics the trajectory defines. Distances and angles
    are magnitudes, so a port turn gives the same values as its mirror image to starboard.
    Each kind's `measure` defines its metrics. Rows before t = 0 (an approach, if the
    simulator includes one) are not measured; path lengths start at t = 0.
    """
    if isinstance(spec, str):
        spec = parse_spec(spec)
    return spec.metrics(traj, L, U0)
