"""Sweeps: one manoeuvre over a grid of operating conditions, spec placeholders or model
parameters (`shipident sweep`, docs/cli.md).

A grid axis is ``NAME=LO:HI:N``: N values evenly spaced from LO to HI (N = 1 needs LO = HI).
NAME is one of

* a condition: `u0` (m/s), `rps` (1/s), `rpm` (1/min), `depth` (m), `rudder_rate` (deg/s),
  `current_speed` (m/s; the direction from ``--current S@DIR``). A single value applies to
  every shaft;
* an upper-case placeholder of the spec, replaced by the value as text (``turn:DELTA`` with
  ``DELTA=10:35:6`` runs turn:10, turn:15, ... turn:35);
* a model parameter of the ship (in the unit `shipident params` lists).

The runs are the Cartesian product of the axes, the first axis varying slowest. Each run is
one row: the axis values, the registry metrics (a list metric as ``overshoot_deg[1]``, ...),
`ok`, `reason` (why a run failed: a failed run is a row, not an abort) and `notes`; with a fit,
each metric column ``M`` has its predicted standard deviation beside it as ``M_std``.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .conditions import parse_conditions
from .errors import ShipidentError, UserError
from .manoeuvres.kinds import parse_spec
from .parallel import worker_cache
from .predict import FittedModel, load_fit
from .ships import looks_like_file, ship_from
from .simulation import simulate

#: the conditions a grid can vary, with their units (for messages)
CONDITIONS = {"u0": "m/s", "rps": "1/s", "rpm": "1/min", "depth": "m", "rudder_rate": "deg/s",
              "current_speed": "m/s"}
_GRID = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*=\s*([^:]+):([^:]+):([^:]+)\s*$")
_PLACEHOLDER = re.compile(r"\b[A-Z][A-Z0-9_]*\b")


@dataclass(frozen=True)
class Axis:
    """One grid axis: its name, kind ("condition", "placeholder" or "parameter") and values."""

    name: str
    kind: str
    values: tuple


@dataclass(frozen=True)
class SweepJob:
    """What every run of a sweep shares (sent to the workers with each task).

    ship: a built-in ship's name or a trial file's absolute path; case: its case; spec: the
    manoeuvre spec with its placeholders; given: the condition options as written; overrides:
    --set values; fit: the fit.json path (None: no fit); kinds: {axis name: kind}.
    """

    ship: str
    case: int | None
    spec: str
    given: dict = field(default_factory=dict)
    overrides: dict = field(default_factory=dict)
    fit: str | None = None
    fit_id: str | None = None
    kinds: dict = field(default_factory=dict)


def parse_grid(text: str) -> tuple[str, tuple]:
    """``NAME=LO:HI:N`` -> (NAME, N values from LO to HI); UserError naming --grid and why."""
    m = _GRID.match(text)
    if not m:
        raise UserError(f"--grid {text!r}: expected NAME=LO:HI:N (e.g. u0=0.8:1.4:4 or "
                        "DELTA=10:35:6)")
    name, lo_t, hi_t, n_t = m.groups()
    try:
        lo, hi = float(lo_t), float(hi_t)
    except ValueError:
        raise UserError(f"--grid {name}: LO and HI must be numbers, got {lo_t.strip()!r} and "
                        f"{hi_t.strip()!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise UserError(f"--grid {name}: LO and HI must be finite")
    try:
        n = int(n_t)
    except ValueError:
        raise UserError(f"--grid {name}: N must be a whole number, got {n_t.strip()!r}") from None
    if n < 1:
        raise UserError(f"--grid {name}: N = {n} must be at least 1")
    if n == 1 and lo != hi:
        raise UserError(f"--grid {name}: N = 1 needs LO = HI (one value), got {lo:g} and "
                        f"{hi:g}")
    if n > 1 and lo == hi:
        raise UserError(f"--grid {name}: LO = HI gives one value; use N = 1")
    values = (lo,) if n == 1 else tuple(float(v) for v in np.linspace(lo, hi, n))
    return name, values


def _text(value: float) -> str:
    """A value as it goes into a spec: no needless digits (10.0 -> "10")."""
    return f"{value:.12g}"


def spec_for(template: str, point: dict) -> str:
    """The spec with each placeholder replaced by its value in `point`."""
    return _PLACEHOLDER.sub(lambda m: _text(point[m.group(0)]) if m.group(0) in point
                            else m.group(0), template)


def conditions_for(given: dict, point: dict, kinds: dict) -> dict:
    """The condition options of one run: those given, with the grid's conditions set."""
    out = dict(given)
    for name, value in point.items():
        if kinds.get(name) != "condition":
            continue
        if name == "current_speed":
            direction = parse_conditions({"current": given["current"]}).current[1]
            out["current"] = f"{_text(value)}@{_text(direction)}"
        else:
            out[name] = value
    return out


def axes_of(grids, spec: str, ship, given: dict, overrides: dict, fitted=()) -> list[Axis]:
    """The grid axes, each checked before any run: its kind, that both ends are valid
    values of it, and that no placeholder of the spec is left without an axis."""
    axes, seen = [], set()
    placeholders = set(_PLACEHOLDER.findall(spec))
    names = set(ship.params.names)
    for text in grids:
        name, values = parse_grid(text)
        if name in seen:
            raise UserError(f"--grid {name}: given twice")
        seen.add(name)
        if name in CONDITIONS:
            kind = "condition"
            option = "current" if name == "current_speed" else name
            if name == "current_speed" and "current" not in given:
                raise UserError("--grid current_speed: give --current SPEED@DIR for the "
                                "current's direction (the grid replaces its speed)")
            if name != "current_speed" and option in given:
                raise UserError(f"--grid {name} and --{name.replace('_', '-')}: give one of "
                                "them")
        elif name in placeholders:
            kind = "placeholder"
        elif name in names:
            kind = "parameter"
            if name in overrides:
                raise UserError(f"--grid {name} and --set {name}: give one of them")
            if name in fitted:
                raise UserError(f"--grid {name}: a fitted parameter of --fit cannot be varied; "
                                "refit instead")
        else:
            raise UserError(
                f"--grid {name}: not a condition ({', '.join(CONDITIONS)}), a placeholder of "
                f"the spec {spec!r} (upper-case, e.g. DELTA in turn:DELTA) or a parameter of "
                f"ship {ship.name!r} (`shipident params {ship.name}` lists them)")
        axes.append(Axis(name, kind, values))
    missing = sorted(placeholders - seen)
    if missing:
        raise UserError(f"spec {spec!r}: placeholder {missing[0]} has no --grid "
                        f"{missing[0]}=LO:HI:N")
    kinds = {a.name: a.kind for a in axes}
    for a in axes:  # both ends: a typo fails here, not in every run
        for v in {a.values[0], a.values[-1]}:
            point = {a.name: v}
            try:
                if a.kind == "condition":
                    parse_conditions(conditions_for(given, point, kinds))
                elif a.kind == "parameter":
                    ship.params.with_values(**{a.name: v})
            except UserError as exc:
                why = re.sub(r"^condition '\w+': ", "", str(exc))
                raise UserError(f"--grid {a.name}={_text(v)}: {why}") from None
    try:
        parse_spec(spec_for(spec, {a.name: a.values[0] for a in axes}))
    except UserError as exc:
        raise UserError(f"spec {spec!r}: {exc}") from None
    return axes


def points(axes: list[Axis]) -> list[dict]:
    """Every run's {axis name: value}, the first axis varying slowest."""
    out = [{}]
    for a in axes:
        out = [{**p, a.name: v} for p in out for v in a.values]
    return out


def _flat(name, value, out, suffix=""):
    if isinstance(value, list):
        for k, v in enumerate(value, 1):
            out[f"{name}[{k}]{suffix}"] = v
    else:
        out[f"{name}{suffix}"] = value


def _ship(job: SweepJob):
    """The ship of `job`, kept in this (worker) process: a trial file is parsed again only when
    its modification time or size changed (its parse costs some 60 ms, a run about 1 ms)."""
    stamp = None
    if looks_like_file(job.ship):
        try:
            st = os.stat(job.ship)
            stamp = (st.st_mtime_ns, st.st_size)
        except OSError:
            return ship_from(job.ship, job.case)  # its error, as the run reports it
    return worker_cache(("ship", job.ship, job.case, stamp),
                        lambda: ship_from(job.ship, job.case))


def warm(job: SweepJob) -> None:
    """Build what every run of `job` needs in this (worker) process: the ship, and the fitted
    model with a fit."""
    _ship(job)
    if job.fit is not None:
        worker_cache(("fit", job.fit, job.fit_id, job.case),
                     lambda: FittedModel(load_fit(job.fit), case=job.case))


def run_point(job: SweepJob, point: dict) -> dict:
    """One run of a sweep (on a worker): its row. A failure a user's grid can cause (an
    event that does not occur, a value out of range) is the row's `reason`."""
    row = dict(point)
    metrics = {}
    try:
        ship = _ship(job)
        spec = spec_for(job.spec, point)
        given = conditions_for(job.given, point, job.kinds)
        overrides = {**job.overrides, **{k: v for k, v in point.items()
                                         if job.kinds.get(k) == "parameter"}}
        if job.fit is None:
            res = simulate(ship, spec, conditions=given, **overrides)
            for k, v in res.metrics.items():
                _flat(k, v, metrics)
            notes = res.notes
        else:
            model = worker_cache(("fit", job.fit, job.fit_id, job.case),
                                 lambda: FittedModel(load_fit(job.fit), case=job.case))
            pred, nominal = model.predict(spec, given, overrides)
            for k, (v, sd) in pred.items():
                _flat(k, v, metrics)
                _flat(k, sd, metrics, "_std")
            notes = nominal.notes
        row.update(metrics)
        row.update(ok=True, reason="", notes="; ".join(notes))
    except ShipidentError as exc:
        row.update(ok=False, reason=str(exc), notes="")
    return row


def frame(rows: list[dict], axes: list[Axis]) -> pd.DataFrame:
    """The rows as a table: axis columns, metric columns (first seen first, each with its
    `_std` beside it), then ok, reason, notes."""
    tail = ["ok", "reason", "notes"]
    lead = [a.name for a in axes]
    cols = []
    for r in rows:
        for k in r:
            if k not in lead and k not in tail and k not in cols:
                cols.append(k)
    df = pd.DataFrame(rows, columns=lead + cols + tail)
    df["ok"] = df["ok"].astype(bool)
    return df


def write_table(df: pd.DataFrame, path: str) -> str:
    """Write the sweep's table to FILE.csv or FILE.parquet (atomically)."""
    from .outputs import write_with

    if path.endswith(".parquet"):
        try:
            import pyarrow  # noqa: F401  (pandas' parquet engine)
        except ImportError:
            raise UserError(f"--out {path}: writing parquet needs pyarrow (pip install "
                            "pyarrow); or write FILE.csv") from None
        return write_with(path, lambda fh: df.to_parquet(fh, index=False), binary=True)
    return write_with(path, lambda fh: df.to_csv(fh, index=False, lineterminator="\n"))


def ship_ref(text: str) -> str:
    """The ship argument as a worker can load it: a trial file as an absolute path."""
    return os.path.abspath(text) if looks_like_file(text) else text


__all__ = ["Axis", "SweepJob", "CONDITIONS", "parse_grid", "axes_of", "points", "warm", "run_point",
           "frame", "write_table", "spec_for"]
