"""Ships from their trial files: the data layer between the loader and the physics.

A built-in ship's particulars live in its trial file (trialdata/NAME.yaml). `ship_data` reads
them, with a case's changes and any particulars a study replaces, into the `ShipData` that the
builders in `shipident.models` take; `load_ship` builds and caches the ship.
"""

from __future__ import annotations

from collections.abc import Mapping

from .errors import UserError, short_repr
from .models.ship import Ship
from .models.shipdata import ShipData
from .models.ships import build, known_ships
from .trials import TrialSet, load_trialset

__all__ = ["ShipData", "build_ship", "build_ship_from", "known_ships", "load_ship", "ship_data"]

_CACHE: dict = {}


def _check_case(name: str, case) -> None:
    if case is not None and (isinstance(case, bool) or not isinstance(case, int)):
        raise UserError(f"ship {name!r}: case must be a whole number, got {case!r}")


def ship_data(source: str | TrialSet, case: int | None = None,
              changes: Mapping[str, float] | None = None) -> ShipData:
    """The particulars of a built-in ship, as its builder takes them.

    Parameters
    ----------
    source : str or TrialSet
        A built-in ship's name (its trial file is trialdata/NAME.yaml) or a loaded trial set.
    case : int, optional
        The ship's case; its changes are applied. For a ship with cases and no case given the
        first case's particulars are used (the builder says so in the ship's title).
    changes : mapping, optional
        Particular name -> value (unit in the name) replacing the file's, for sensitivity
        studies; the title says which.

    Returns
    -------
    ShipData
    """
    if isinstance(source, str) and source not in known_ships():
        raise UserError(f"unknown ship {source!r}; known ships: {', '.join(known_ships())}")
    ts = source if isinstance(source, TrialSet) else load_trialset(source)
    _check_case(ts.ship, case)
    if case is not None and not ts.cases:
        raise UserError(f"ship {ts.ship!r} has no cases; do not give --case")
    effective = case if case is not None or not ts.cases else min(ts.cases)
    names = list(ts.particulars)
    if effective in ts.cases:
        names += [k for k in ts.cases[effective].changes if k not in ts.particulars]
    values = {k: ts.particular(k, effective) for k in names}
    changed = dict(changes or {})
    unknown = sorted(set(changed) - set(values))
    if unknown:
        raise UserError(f"trialdata/{ts.ship}.yaml: no particulars {unknown} to replace")
    values.update(changed)
    title = ts.title + ("" if not changed else f" (particulars changed: {changed})")
    return ShipData(name=ts.ship, title=title, particulars=values,
                    where=f"trialdata/{ts.ship}.yaml", case=case,
                    cases={n: c.title for n, c in ts.cases.items()})


def _build(data: ShipData, **options) -> Ship:
    """The builder's ship; a particular the builder cannot use (a string where it needs a
    number, a value that makes no hull) is a UserError naming the file, not a traceback."""
    try:
        return build(data, **options)
    except (TypeError, ValueError, KeyError, ZeroDivisionError, OverflowError) as exc:
        raise UserError(f"{data.where}: ship {data.name!r} cannot be built from these "
                        f"particulars ({exc.__class__.__name__}: {short_repr(str(exc))})"
                        ) from None


def build_ship_from(ts: TrialSet, case: int | None = None, **options) -> Ship:
    """A freshly built ship from a loaded trial set whose `ship:` names a built-in ship, with
    that file's particulars (a variant file of a sensitivity study, say)."""
    return _build(ship_data(ts, case), **options)


def build_ship(name: str, case: int | None = None, changes: Mapping[str, float] | None = None,
               **options) -> Ship:
    """A freshly built ship, never from the cache: for variants (changed particulars,
    builder `options` such as KVLCC2's ``smoothing=``) that must not be shared with the
    nominal ship. Arguments as `ship_data`; `options` go to the builder."""
    return _build(ship_data(name, case, changes), **options)


def load_ship(name: str, case: int | None = None) -> Ship:
    """The built-in ship `name` (with the changes of `case`, for ships that have cases).

    The SX right-hand side is built once per (name, case) and shared: ships are cheap to vary
    with `Ship.with_params`. UserError for an unknown name or a case the ship does not have.
    """
    if name not in known_ships():
        raise UserError(f"unknown ship {name!r}; known ships: {', '.join(known_ships())}")
    _check_case(name, case)
    key = (name, case)
    if key not in _CACHE:
        _CACHE[key] = build_ship(name, case)
    return _CACHE[key]
