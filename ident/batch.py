"""Batches of manoeuvres: `simulate_many`.

Each run goes through the same phase chain, integrator and metrics as `shipident.simulation`, so a
batch row equals the single run exactly. Large batches are split over worker processes (one
per core, forked so they inherit the compiled integrator). CasADi's `map(..., "thread")` over
the compiled sweep was measured first and gave no gain on these two-core machines (3.4 us
per step and run serial against 3.7 us threaded for 256 runs; the step itself is about 1 us
once called through its buffers), so the work is divided between processes instead; see
benchmarks/simulate.py for the figures.
"""

import multiprocessing
import os
import warnings

import pandas as pd

from .errors import ShipidentError
from .simulation import _resolve_ship, simulate

#: below this many runs a worker pool costs more than it saves
PARALLEL_MIN_RUNS = 64
#: ranges of runs per worker process (`simulate_batch`)
CHUNKS_PER_WORKER = 8

_JOB = {}  # the ship and runs of the current batch, inherited by forked workers


def _run_one(i):
    ship, runs = _JOB["ship"], _JOB["runs"]
    kw = dict(runs[i])
    manoeuvre = kw.pop("manoeuvre")
    try:
        res = simulate(ship, manoeuvre, **kw)
        return i, res.u0, res.rps, res.metrics, "; ".join(res.notes), ""
    except ShipidentError as exc:
        return i, None, None, {}, "", str(exc)


def _run_range(bounds):
    return [_run_one(i) for i in range(*bounds)]


def simulate_batch(ship, runs, case=None, processes=None):
    """See `shipident.simulation.simulate_many`. `processes`: worker processes (default: one
    per core for batches of at least PARALLEL_MIN_RUNS runs, else none)."""
    ship = _resolve_ship(ship, case)
    runs = [{"manoeuvre": r} if isinstance(r, str) else dict(r) for r in runs]
    for r in runs:
        if "manoeuvre" not in r:
            raise ShipidentError(f"simulate_many: run {r!r} has no 'manoeuvre'")
    if processes is None:
        processes = (os.cpu_count() or 1) if len(runs) >= PARALLEL_MIN_RUNS else 1
    processes = max(1, min(int(processes), len(runs) or 1))
    _JOB.update(ship=ship, runs=runs)
    try:
        if processes == 1 or "fork" not in multiprocessing.get_all_start_methods():
            out = _run_range((0, len(runs)))
        else:
            # Build the integrator before forking, so every worker inherits the compiled code.
            # (Imported here: shipident.simulation imports this module for simulate_many.)
            from .simulation import Integrator

            Integrator.of(ship)
            # CHUNKS_PER_WORKER ranges per worker, handed out as workers free up: runs of one
            # batch differ in length (a turn at 10 deg takes three times the rows of one at
            # 35), and one range per worker left one worker idle while the other finished
            step = -(-len(runs) // (processes * CHUNKS_PER_WORKER))
            chunks = [(a, min(a + step, len(runs))) for a in range(0, len(runs), step)]
            with warnings.catch_warnings():
                # Python >= 3.12 warns that fork in a threaded process may deadlock; the
                # parent runs no threads of its own here (CasADi evaluates serially).
                warnings.simplefilter("ignore", DeprecationWarning)
                ctx = multiprocessing.get_context("fork")
                with ctx.Pool(processes) as pool:
                    out = [row for part in pool.map(_run_range, chunks, chunksize=1)
                           for row in part]
    finally:
        _JOB.clear()
    rows = []
    for i, u0, rps, metrics, notes, err in sorted(out, key=lambda o: o[0]):
        row = {k: v for k, v in runs[i].items() if k != "conditions"}
        row["u0"], row["rps"] = u0, rps
        for name, value in metrics.items():
            if isinstance(value, list):
                for k, v in enumerate(value, 1):
                    row[f"{name}[{k}]"] = v
            else:
                row[name] = value
        row["notes"], row["error"] = notes, err
        rows.append(row)
    return pd.DataFrame(rows)
