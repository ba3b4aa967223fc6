"""The public Python API of shipident (the contract's Python section).

Each function here is a thin, typed front for the layer that does the work: ships from
`shipident.ships`, simulation from `shipident.simulation`, synthetic trial files from
`shipident.synth`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from .conditions import KEYS as CONDITION_KEYS
from .errors import UserError
from .models.ship import Ship
from .ships import build_ship_from
from .ships import load_ship as _load_builtin
from .simulation import SimulationResult
from .simulation import simulate as _simulate
from .synth import synth_trialset, write_synth
from .trials import load_trialset


def load_ship(name_or_file: str | Path, case: int | None = None) -> Ship:
    """A ship by built-in name (``"kvlcc2_l7"``) or from a trial file.

    Parameters
    ----------
    name_or_file : str or Path
        A built-in ship (``shipident ships`` lists them) or the path of a trial file whose
        ``ship:`` names one; the file's particulars are the ones the ship is built with.
    case : int, optional
        The ship's case, for ships that have cases (HERSO 1: 1..5).

    Returns
    -------
    Ship
        The assembled model: parameters, right-hand side, operation.
    """
    text = str(name_or_file)
    if text.endswith((".yaml", ".yml")) or "/" in text or "\\" in text:
        return build_ship_from(load_trialset(text), case)
    return _load_builtin(text, case)


def _conditions(conditions: Mapping) -> dict:
    unknown = sorted(set(conditions) - set(CONDITION_KEYS) - {"case"})
    if unknown:
        raise UserError(f"unknown condition {unknown[0]!r}; known: {', '.join(CONDITION_KEYS)}, "
                        "case")
    return dict(conditions)


def simulate(ship: Ship | str, spec: str, *, overrides: Mapping[str, float] | None = None,
             **conditions) -> SimulationResult:
    """Simulate one standard manoeuvre.

    Parameters
    ----------
    ship : Ship or str
        A ship, a built-in ship's name or a trial file's path.
    spec : str
        A manoeuvre spec: ``"turn:35"``, ``"zigzag:20/20"``, ``"crashstop"``, ...
    overrides : mapping, optional
        Model parameter values by name, in the units ``shipident params`` lists.
    **conditions
        Operating conditions by their contract names, as on the command line: ``u0`` (m/s),
        ``rps`` (1/s), ``rpm`` (1/min, ``"1940/600"`` per shaft), ``pitch`` (%), ``lever``
        (%), ``csp`` (on/off), ``rudder_rate`` (deg/s), ``depth`` (m), ``current``,
        ``wind`` (``"SPEED@DIR"``, m/s and deg), ``waves`` (``"H/LENGTH@DIR"``, m, m, deg),
        ``case``. An unknown keyword is a UserError naming it.

    Returns
    -------
    SimulationResult
        ``.metrics`` (registry names, registry units), ``.to_pandas()``, ``.plot()``.
    """
    cond = _conditions(conditions)
    case = cond.pop("case", None)
    if not isinstance(ship, Ship):
        ship = load_ship(ship, case)
    return _simulate(ship, spec, conditions=cond, **dict(overrides or {}))


def synth(ship: str | Path, manoeuvres: Sequence[str], overrides: Mapping[str, float] | None = None,
          out: str | Path | None = None, **conditions) -> dict:
    """A synthetic trial file: the manoeuvres simulated with a chosen truth.

    Parameters
    ----------
    ship : str or Path
        A built-in ship's name (the file keeps its particulars).
    manoeuvres : sequence of str
        Manoeuvre specs, one trial each.
    overrides : mapping, optional
        The truth: parameter values by name (recorded in the file's ``sources``).
    out : str or Path, optional
        Where to write the YAML file (its name becomes the trial set's name).
    **conditions
        Operating conditions for every manoeuvre, as for `simulate` (``case`` included).

    Returns
    -------
    dict
        The trial-file document.
    """
    if not manoeuvres:
        raise UserError("synth: name at least one manoeuvre")
    cond = _conditions(conditions)
    case = cond.pop("case", None)
    name = Path(out).stem if out is not None else None
    doc = synth_trialset(str(ship), list(manoeuvres), conditions=cond or None,
                         overrides=overrides, name=name, case=case)
    if out is not None:
        write_synth(doc, str(out))
    return doc
