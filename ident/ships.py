"""Ships from their trial files: the data layer between the loader and the physics.

A built-in ship's particulars live in its trial file (trialdata/NAME.yaml). `ship_data` reads
them, with a case's changes and any particulars a study replaces, into the `ShipData` that the
builders in `shipident.models` take; `load_ship` builds and caches the ship.

A user's trial file names a built-in ship in `ship:` and gives its own particulars; those the
file omits take the built-in ship's values. `ship_for(ts, case)` is the one way a loaded trial
set becomes a ship: the cached built-in ship when `ts` is that ship's shipped file, else a ship
built from the file's particulars (cached per file path and modification time).

A file whose `ship:` names a generic kind (`mmg`, shipident.models.generic) is built from its
own particulars and `model:` section alone: no built-in ship stands behind it.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping
from pathlib import Path

from .errors import ShipidentWarning, TrialDataError, UserError, short_repr
from .models.generic import GENERIC_KINDS, component_particulars
from .models.ship import Ship
from .models.shipdata import ShipData
from .models.ships import build, known_ships
from .trials import TrialSet, load_trialset, resolve

__all__ = ["ShipData", "build_ship", "build_ship_from", "check_ship", "is_generic", "is_shipped",
           "known_ships",
           "load_ship", "looks_like_file", "ship_data", "ship_for", "ship_from"]

_CACHE: dict = {}
_FILE_CACHE: dict = {}  # (path, mtime_ns, size, case) -> Ship built from a user's file
_WARNED: dict = {}  # the warnings already shown (under the default filter: each text once a run)


def _check_case(name: str, case) -> None:
    if case is not None and (isinstance(case, bool) or not isinstance(case, int)):
        raise UserError(f"ship {name!r}: case must be a whole number, got {case!r}")


def is_shipped(ts: TrialSet) -> bool:
    """Whether `ts` is the shipped trial file of its ship (trialdata/SHIP.yaml), not a
    user's file that names that ship."""
    if ts.ship not in known_ships():
        return False
    try:
        return Path(ts.file).resolve() == resolve(ts.ship).resolve()
    except (OSError, UserError):
        return False


def _unknown_ship(ts: TrialSet) -> UserError:
    return TrialDataError(ts.file, "top level", "ship", f"{short_repr(ts.ship)} is not a "
                          f"built-in ship or a generic kind (known ships: "
                          f"{', '.join(known_ships())}; generic kinds: "
                          f"{', '.join(GENERIC_KINDS)})")


def is_generic(ts: TrialSet) -> bool:
    """Whether `ts.ship` names a generic kind (`ship: mmg`), built from the file alone."""
    return ts.ship in GENERIC_KINDS


def check_ship(ts: TrialSet) -> None:
    """TrialDataError (file, field `ship`, the known ships and kinds) unless `ts.ship` names
    a built-in ship or a generic kind; the trial commands call it first, so that a file is
    refused before any work."""
    if ts.ship not in known_ships() and not is_generic(ts):
        raise _unknown_ship(ts)


def ship_data(source: str | TrialSet, case: int | None = None,
              changes: Mapping[str, float] | None = None) -> ShipData:
    """The particulars of a built-in ship or a generic kind's file, as its builder takes them.

    Parameters
    ----------
    source : str or TrialSet
        A built-in ship's name (its trial file is trialdata/NAME.yaml) or a loaded trial set
        (a user's file: the particulars it omits take its built-in ship's values, and
        `ShipData.origins` says which came from where).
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
        raise _unknown_name(source)
    ts = source if isinstance(source, TrialSet) else load_trialset(source)
    check_ship(ts)
    _check_case(ts.ship, case)
    if case is not None and not ts.cases:
        raise UserError(f"ship {ts.ship!r} has no cases; do not give --case")
    shipped = is_shipped(ts)
    where = f"trialdata/{ts.ship}.yaml" if shipped else str(ts.file)
    values, origins, model = _values(ts, case), {}, ts.model
    sources = _sources(ts, case)
    if is_generic(ts):  # a generic kind: every particular from the file itself
        origins = dict.fromkeys(values, "file")
    elif not shipped:  # a user's file: what it omits, the built-in ship gives
        base = load_trialset(ts.ship)
        base_case = case if case in base.cases else (min(base.cases) if base.cases else None)
        inherited = {k: v for k, v in _values(base, base_case).items() if k not in values}
        origins = {**dict.fromkeys(values, "file"), **dict.fromkeys(inherited, "built-in")}
        values = {**inherited, **values}
        sources = {**_sources(base, base_case), **sources}
        model = _merged_model(base.model, ts.model)
    # a `model.rudder` component writes the rudder's particulars in the model: section
    kind = model.get("kind", ts.ship) if model else ts.ship
    from_model = component_particulars(kind, model)
    values.update(from_model)
    rudder_source = ((model or {}).get("rudder") or {}).get("source") or f"{where} model.rudder"
    sources.update(dict.fromkeys(from_model, rudder_source))
    origins.update(dict.fromkeys(from_model, "file") if origins else {})
    changed = dict(changes or {})
    unknown = sorted(set(changed) - set(values))
    if unknown:
        raise UserError(f"{where}: no particulars {unknown} to replace")
    values.update(changed)
    title = ts.title + ("" if not changed else f" (particulars changed: {changed})")
    return ShipData(name=ts.ship, title=title, particulars=values, where=where, case=case,
                    cases={n: c.title for n, c in ts.cases.items()}, origins=origins,
                    model=model, sources=sources)


def _merged_model(base: Mapping, own: Mapping) -> dict:
    """A built-in ship's `model:` section with a user's file's: its choices and values replace
    the built-in ship's, parameter by parameter."""
    if not own:
        return dict(base)
    values = {**dict(base.get("values") or {}), **dict(own.get("values") or {})}
    return {**dict(base), **dict(own), "values": values}


def _values(ts: TrialSet, case: int | None) -> dict:
    """The particulars of `ts` with the changes of `case` (default the first case) applied."""
    effective = case if case is not None or not ts.cases else min(ts.cases)
    names = list(ts.particulars)
    if effective in ts.cases:
        names += [k for k in ts.cases[effective].changes if k not in ts.particulars]
    return {k: ts.particular(k, effective) for k in names}


def _sources(ts: TrialSet, case: int | None) -> dict:
    """Where each particular of `ts` comes from (its `source`, or "assumed: WHY"), with the
    changes of `case` (default the first case) applied."""
    effective = case if case is not None or not ts.cases else min(ts.cases)
    entries = dict(ts.particulars)
    if effective in ts.cases:
        entries.update(ts.cases[effective].changes)
    return {k: e.source if e.source else f"assumed: {e.assumed}" for k, e in entries.items()}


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
    that file's particulars (a variant file of a sensitivity study, say); those it omits take
    the built-in ship's values. A particular of the file that the build did not read is
    named in a ShipidentWarning (`unread_particulars`)."""
    data = ship_data(ts, case)
    ship = _build(data, **options)
    unread = unread_particulars(ts, data)
    if unread:
        # warn_explicit at the pseudo-location "shipident", line 0: one line on stderr
        # (as shipident.compiled's warnings), silenced by filtering ShipidentWarning
        warnings.warn_explicit(
            f"{data.where}: particulars {', '.join(unread)} are read by no model of "
            f"{'ship kind' if is_generic(ts) else 'ship'} {ts.ship!r}: the ship is built as "
            "if they were not given", ShipidentWarning,
            "shipident", 0, registry=_WARNED)
    return ship


def unread_particulars(ts: TrialSet, data: ShipData) -> list:
    """The particulars a user's file gives that the build of `data` did not read (through
    `ShipData`), leaving out the file's length unit (the loader converts lengths with it) and
    those equal to the built-in ship's own value (an unchanged copy changes nothing)."""
    if not data.origins:  # the shipped file of a built-in ship
        return []
    if is_generic(ts):
        return [k for k in data.origins if k not in data.read and k != ts.length_unit]
    base = load_trialset(ts.ship)
    base_case = data.case if data.case in base.cases else (min(base.cases) if base.cases
                                                            else None)
    own = _values(base, base_case)
    return [k for k, origin in data.origins.items()
            if origin == "file" and k not in data.read and k != ts.length_unit
            and not (k in own and own[k] == data.particulars[k])]


def ship_for(ts: TrialSet, case: int | None = None) -> Ship:
    """The ship of a loaded trial set: the cached built-in ship when `ts` is that ship's
    shipped file, else one built from the file's particulars (the built-in ship's for those
    it omits), cached per file path, modification time and case."""
    check_ship(ts)
    if is_shipped(ts):
        return load_ship(ts.ship, case)
    _check_case(ts.ship, case)
    try:
        st = os.stat(ts.file)
    except (OSError, ValueError):
        return build_ship_from(ts, case)  # not a file (parsed from text): never cached
    key = (os.path.abspath(ts.file), st.st_mtime_ns, st.st_size, case)
    if key not in _FILE_CACHE:
        _FILE_CACHE[key] = build_ship_from(ts, case)
    return _FILE_CACHE[key]


def looks_like_file(text: str) -> bool:
    """Whether a command-line ship argument names a trial file rather than a built-in ship."""
    return text.endswith((".yaml", ".yml")) or "/" in text or "\\" in text


def ship_from(name_or_file: str, case: int | None = None) -> Ship:
    """A ship by built-in name, or from a trial file's path (`ship_for` of that file)."""
    text = str(name_or_file)
    if looks_like_file(text):
        return ship_for(load_trialset(text), case)
    return load_ship(text, case)


def build_ship(name: str, case: int | None = None, changes: Mapping[str, float] | None = None,
               **options) -> Ship:
    """A freshly built ship, never from the cache: for variants (changed particulars,
    builder `options` such as KVLCC2's ``smoothing=``) that must not be shared with the
    nominal ship. Arguments as `ship_data`; `options` go to the builder."""
    return _build(ship_data(name, case, changes), **options)


def _unknown_name(name: str) -> UserError:
    if name in GENERIC_KINDS:
        return UserError(f"{name!r} is a generic ship kind, built from a trial file's "
                         f"particulars: give the file (`shipident ship template {name}` "
                         "prints one)")
    return UserError(f"unknown ship {name!r}; known ships: {', '.join(known_ships())}")


def load_ship(name: str, case: int | None = None) -> Ship:
    """The built-in ship `name` (with the changes of `case`, for ships that have cases).

    The SX right-hand side is built once per (name, case) and shared: ships are cheap to vary
    with `Ship.with_params`. UserError for an unknown name or a case the ship does not have.
    """
    if name not in known_ships():
        raise _unknown_name(name)
    _check_case(name, case)
    key = (name, case)
    if key not in _CACHE:
        _CACHE[key] = build_ship(name, case)
    return _CACHE[key]
