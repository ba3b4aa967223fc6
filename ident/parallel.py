"""Where the embarrassingly parallel work runs: a Dask cluster, or this process.

`Cluster(workers=N)` starts a local `dask.distributed` cluster of N worker processes with one
thread each (the compiled CasADi functions and the module caches are not thread-safe);
`Cluster(scheduler=ADDRESS)` uses a running one (``dask scheduler`` / ``dask worker``, or
dask-jobqueue on a batch cluster); `Cluster()` runs everything in this process, in order.
`Cluster.map(func, items)` returns ``[func(*item) for item in items]`` in the items' order
whatever the number of workers, so a result never depends on how the work was divided.

Runs are batched into tasks (a Dask task costs about a millisecond, a forward run a few):
`map` makes about TASKS_PER_WORKER tasks per worker unless told `per_task`. A worker keeps
what is expensive to make (ships built from trial files, their compiled functions, fitted
models) in `worker_cache`, for the tasks that follow on the same worker; the compiled
libraries themselves are built once per machine in the cache folder (`shipident.compiled`).
Workers of an existing cluster must see the same files (trial files, fit directories) at the
same paths.
"""

from __future__ import annotations

import logging
import math
import os
import threading
from collections.abc import Callable, Sequence

from . import progress
from .errors import SolveError, UserError

TASKS_PER_WORKER = 8  # tasks per worker of a batched map: a progress step, little overhead
CONNECT_TIMEOUT = "10s"  # for --scheduler: a scheduler that does not answer is an error

_CACHE: dict = {}
# one task at a time per process, however many threads a worker has (reentrant: a task run in
# this process may map again)
_LOCK = threading.RLock()


def worker_cache(key, make: Callable[[], object]):
    """The value cached under `key` in this (worker) process, made by `make()` the first time.
    Keys must name what the value is made from (a file path and case, a fit's path and id)."""
    if key not in _CACHE:
        _CACHE[key] = make()
    return _CACHE[key]


def _run_batch(func, batch):
    """Run one task: func(*item) for each (index, item) of the batch, serially."""
    with _LOCK:
        return [(i, func(*item)) for i, item in batch]


def _call(func, args):
    with _LOCK:
        func(*args)


def default_workers() -> int:
    """One worker per core (`os.cpu_count`)."""
    return os.cpu_count() or 1


class Cluster:
    """Where a command's tasks run (see the module docstring).

    Parameters
    ----------
    workers : int, optional
        Worker processes of a local Dask cluster (one thread each).
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:8786``); excludes `workers`.

    With neither, tasks run in this process. Use as a context manager: the local cluster is
    started by `start` or the first `map`, and shut down on exit.
    """

    def __init__(self, workers: int | None = None, scheduler: str | None = None):
        if workers is not None and scheduler is not None:
            raise UserError("--workers and --scheduler: give one of them (--workers starts a "
                            "local cluster, --scheduler uses a running one)")
        if workers is not None and (not isinstance(workers, int) or workers < 1):
            raise UserError(f"--workers: {workers!r} must be a whole number of at least 1")
        self.requested, self.address = workers, scheduler
        self.client = self._local = None
        self._started = False
        self._prepare = []

    def __enter__(self) -> Cluster:
        return self

    def start(self) -> Cluster:
        """Start the local cluster or connect to the scheduler (once), then run what
        `prepare` was given. `map` starts the cluster when it has not been started, so that
        input refused before the first task never waits for one."""
        if self._started:
            return self
        self._started = True
        for func, args, here in self._prepare:
            if here:
                func(*args)
        if self.requested is not None or self.address is not None:
            progress.current().stage("workers (" + (
                f"{self.requested} local" if self.address is None else self.address)
                + "; each builds the ship)")
            self._connect()
        if self.client is not None:
            for func, args, _ in self._prepare:
                self.client.run(_call, func, args)
        else:  # in this process: once
            for func, args, here in self._prepare:
                if not here:
                    func(*args)
        return self

    def _connect(self):
        try:
            from distributed import Client, LocalCluster
        except ImportError:  # a dependency; an installation without it says so
            raise UserError("--workers/--scheduler need dask.distributed: pip install "
                            "'dask[distributed]'") from None
        if self.address is not None:
            try:
                self.client = Client(self.address, timeout=CONNECT_TIMEOUT,
                                     set_as_default=False)
            except (OSError, TimeoutError, ValueError, TypeError) as exc:
                why = str(exc).splitlines()[0] if str(exc) else exc.__class__.__name__
                raise UserError(f"--scheduler {self.address}: no Dask scheduler answers there "
                                f"({why[:200]})") from None
            return
        # The workers' log lines are not this command's output (a worker logs an ERROR with a
        # traceback when its scheduler shuts down first); a task that fails raises in this
        # process. The scheduler's HTTP server on a free port: without an address it takes
        # 8787, and warns when another cluster has it.
        self._local = LocalCluster(n_workers=self.requested, threads_per_worker=1,
                                   processes=True, dashboard_address=":0",
                                   silence_logs=logging.CRITICAL)
        self.client = Client(self._local, set_as_default=False)

    def __exit__(self, *exc):
        if self.client is not None:
            self.client.close()
        if self._local is not None:
            self._local.close()
        self.client = self._local = None
        self._started = False
        return False

    @property
    def remote(self) -> bool:
        """Whether the tasks run in worker processes (a local cluster or a scheduler's), not
        in this process."""
        return self.requested is not None or self.address is not None

    @property
    def workers(self) -> int:
        """Worker processes (1 for this process)."""
        if self.client is None:
            return 1
        return max(1, len(self.client.scheduler_info().get("workers", {})))

    @property
    def scheduler(self) -> str:
        """Where the tasks run: "local" (a local cluster), the scheduler's address, or
        "in-process"."""
        if self.address is not None:
            return self.address
        return "local" if self.client is not None else "in-process"

    def info(self) -> dict:
        """{workers, scheduler} for a record (run-dependent fields)."""
        return {"workers": self.workers, "scheduler": self.scheduler}

    def prepare(self, func: Callable, *args, here: bool = False) -> None:
        """Run ``func(*args)`` once in every worker process, all at once, when the cluster
        starts (now, if it has): what every task needs (the ship, built and its compiled code
        loaded) is then made during the set-up rather than by each worker's first task.
        `here`: in this process first (a library compiled here is not compiled again by the
        workers of this machine). The result is dropped."""
        self._prepare.append((func, args, here))
        if self._started:
            self._prepared(func, args, here)

    def _prepared(self, func, args, here):
        if self.client is None or here:
            func(*args)
        if self.client is not None:
            self.client.run(_call, func, args)

    def map(self, func: Callable, items: Sequence[tuple], per_task: int | None = None,
            what: str = "tasks") -> list:
        """``[func(*item) for item in items]``, in the items' order.

        Parameters
        ----------
        func : callable
            A module-level function (it is pickled for the workers); it should return, not
            raise, the failures a user can cause, so that one run never aborts the rest.
        items : sequence of tuple
            The arguments of each call (picklable).
        per_task : int, optional
            Calls per task (default: about TASKS_PER_WORKER tasks per worker).
        what : str
            What the items are, for the progress line ("runs", "refits").

        Progress (items done of the total) goes to `shipident.progress.current()`.
        """
        items = list(items)
        rep = progress.current()
        if not items:
            return []
        self.start()
        rep.stage(f"{what} on {self.workers} worker(s)" if self.client is not None
                  else f"{what}")
        if per_task is None:
            per_task = max(1, math.ceil(len(items) / (self.workers * TASKS_PER_WORKER)))
        indexed = list(enumerate(items))
        batches = [indexed[a:a + per_task] for a in range(0, len(indexed), per_task)]
        out = [None] * len(items)
        done = 0
        rep.update(done=0, total=len(items))
        if self.client is None:
            for batch in batches:
                for i, res in _run_batch(func, batch):
                    out[i] = res
                done += len(batch)
                rep.update(done=done, total=len(items))
            return out
        from distributed import as_completed
        from distributed.client import FutureCancelledError
        from distributed.scheduler import KilledWorker

        futures = [self.client.submit(_run_batch, func, batch, pure=False) for batch in batches]
        try:
            for fut in as_completed(futures, loop=self.client.loop):
                part = fut.result()
                for i, res in part:
                    out[i] = res
                done += len(part)
                rep.update(done=done, total=len(items))
        except (KilledWorker, FutureCancelledError) as exc:
            # the cluster, not the input: a worker died (out of memory, a crash) or the
            # scheduler went away; a task's own error propagates as it is
            raise SolveError(f"the Dask cluster ({self.scheduler}) lost {what} it was running: "
                             f"{exc.__class__.__name__}: {str(exc)[:200]}") from None
        except BaseException:
            self.client.cancel(futures)
            raise
        return out


__all__ = ["Cluster", "worker_cache", "default_workers", "TASKS_PER_WORKER"]
