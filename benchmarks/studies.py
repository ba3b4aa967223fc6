"""Many-run benchmark: a sweep, a leave-one-out study and a multi-start fit on Dask, one
worker against two, in the same run (and the sweep and the fit in this process, and the sweep
with one task per run, as baselines).

    python benchmarks/studies.py [--json] [--repeat N] [--runs N] [--trials N] [--starts N]

The sweep is N turning circles of KVLCC2 L7 over rudder angles and approach speeds; the study
is leave-one-out on a synthetic KVLCC2 L7 table of `--trials` trials (N_r, Y_v free); the fit
is the same table with `--starts` starts. Each cluster is started once and warmed by one
untimed run (its workers build the ship), then the configurations are timed in turn,
`--repeat` times, and the medians and ratios printed. The records of every configuration are
compared: they must be identical (the numbers do not depend on the number of workers).

Beside the wall time each configuration's CPU time is measured: this process's and every
worker process's (`time.process_time`), summed, and their ratio, the cores the configuration
had. A second worker helps only if the machine gives it a core: on a loaded Linux machine with
autogroup scheduling (`/proc/sys/kernel/sched_autogroup_enabled`), CPU is shared fairly among
sessions, not processes, and the workers are in this process's session (the script says
whether they share its autogroup), so they share one session's part of the machine.
"""

import argparse
import json
import logging
import os
import statistics
import sys
import tempfile
import time

from shipident.identification.fitting import fit
from shipident.parallel import Cluster
from shipident.ships import load_ship
from shipident.studies import leave_one_out
from shipident.sweep import SweepJob, axes_of, points, run_point
from shipident.synth import synth_trialset, write_synth

logging.getLogger("distributed").setLevel(logging.CRITICAL)


def sweep_items(n_runs):
    """The sweep's (job, point) items: about n_runs turns over DELTA x u0."""
    ship = load_ship("kvlcc2_l7")
    n_delta = max(2, int(round(n_runs ** 0.5)))
    n_u0 = max(1, n_runs // n_delta)
    axes = axes_of([f"DELTA=10:35:{n_delta}", f"u0=0.8:1.3:{n_u0}"], "turn:DELTA", ship, {}, {})
    job = SweepJob("kvlcc2_l7", None, "turn:DELTA", {}, {}, None, None,
                   {a.name: a.kind for a in axes})
    return [(job, p) for p in points(axes)]


def twin_file(n_trials, folder):
    specs = ["turn:35", "zigzag:20/20", "turn:-25", "zigzag:10/10", "turn:20", "zigzag:-15/15"]
    doc = synth_trialset("kvlcc2_l7", specs[:n_trials], overrides={"N_r": -0.04},
                         quantities=["advance_m", "tactical_diameter_m", "overshoot_deg"],
                         noise={"advance_m": 0.3, "tactical_diameter_m": 0.3,
                                "overshoot_deg": 1.0}, seed=3)
    return write_synth(doc, os.path.join(folder, "twin.yaml"))


def cpu_s(cluster):
    """CPU seconds used so far by this process and the cluster's worker processes."""
    own = time.process_time()
    if cluster is None or cluster.client is None:
        return own
    return own + sum(cluster.client.run(time.process_time).values())


def autogroup():
    """This process's scheduling autogroup (Linux), or None."""
    try:
        with open("/proc/self/autogroup") as fh:
            return fh.read().split()[0]
    except (OSError, IndexError):
        return None


def timed(cluster, func):
    """(wall s, CPU s, result) of func()."""
    c0, t0 = cpu_s(cluster), time.perf_counter()
    out = func()
    wall = time.perf_counter() - t0
    return wall, cpu_s(cluster) - c0, out


RUN_DEPENDENT = {"wall_s", "created", "fit_id", "command"}


def record(out):
    """What must not depend on the configuration: a fit's record without its run-dependent
    fields, another result as it is."""
    if hasattr(out, "to_json"):
        out = out.to_json()

    def strip(rec):
        if isinstance(rec, dict):
            return {k: strip(v) for k, v in rec.items() if k not in RUN_DEPENDENT}
        if isinstance(rec, list):
            return [strip(v) for v in rec]
        return rec
    return json.dumps(strip(out), sort_keys=True, default=str)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--runs", type=int, default=400)
    ap.add_argument("--trials", type=int, default=4)
    ap.add_argument("--starts", type=int, default=4)
    args = ap.parse_args(argv)
    items = sweep_items(args.runs)
    folder = tempfile.mkdtemp(prefix="shipident-bench-")
    twin = twin_file(args.trials, folder)
    loo = {"free": ["N_r", "Y_v"], "kinds": ["simulation"]}
    starts = {**loo, "starts": args.starts, "seed": 1}
    t0 = time.perf_counter()
    with Cluster(workers=1) as one, Cluster(workers=2) as two:
        one.start()
        two.start()
        start_s = time.perf_counter() - t0
        groups = {autogroup()} | set(one.client.run(autogroup).values()) | set(
            two.client.run(autogroup).values())
        here = Cluster()
        configs = {
            "sweep, this process": (None, lambda: here.map(run_point, items)),
            "sweep, 1 worker": (one, lambda: one.map(run_point, items)),
            "sweep, 2 workers": (two, lambda: two.map(run_point, items)),
            "sweep, 2 workers, a task per run": (two, lambda: two.map(run_point, items,
                                                                      per_task=1)),
            "loo, 1 worker": (one, lambda: leave_one_out(twin, cluster=one, **loo)),
            "loo, 2 workers": (two, lambda: leave_one_out(twin, cluster=two, **loo)),
            "fit starts, this process": (None, lambda: fit(twin, **starts)),
            "fit starts, 1 worker": (one, lambda: fit(twin, cluster=one, **starts)),
            "fit starts, 2 workers": (two, lambda: fit(twin, cluster=two, **starts)),
        }
        for _, func in configs.values():  # warm: the workers build the ship, caches fill
            func()
        times = {k: [] for k in configs}
        cpus = {k: [] for k in configs}
        records = {}
        for _ in range(args.repeat):
            for name, (cluster, func) in configs.items():
                dt, cpu, out = timed(cluster, func)
                times[name].append(dt)
                cpus[name].append(cpu)
                records[name] = record(out)
    med = {k: statistics.median(v) for k, v in times.items()}
    med_cpu = {k: statistics.median(v) for k, v in cpus.items()}
    same = {what: len({records[k] for k in records if k.startswith(what)}) == 1
            for what in ("sweep", "loo", "fit starts")}
    result = {
        "sweep_runs": len(items), "loo_trials": args.trials, "fit_starts": args.starts,
        "repeat": args.repeat, "cpu_count": os.cpu_count(), "clusters_start_s": start_s,
        "load_average": os.getloadavg()[0],
        "workers_share_this_autogroup": None if None in groups else len(groups) == 1,
        "median_s": med, "median_cpu_s": med_cpu,
        "cores_used": {k: med_cpu[k] / med[k] for k in med},
        "ratios": {
            "sweep 1 worker / 2 workers": med["sweep, 1 worker"] / med["sweep, 2 workers"],
            "sweep this process / 2 workers": med["sweep, this process"]
            / med["sweep, 2 workers"],
            "sweep a task per run / batched (2 workers)":
                med["sweep, 2 workers, a task per run"] / med["sweep, 2 workers"],
            "loo 1 worker / 2 workers": med["loo, 1 worker"] / med["loo, 2 workers"],
            "fit starts 1 worker / 2 workers": med["fit starts, 1 worker"]
            / med["fit starts, 2 workers"],
            "fit starts this process / 2 workers": med["fit starts, this process"]
            / med["fit starts, 2 workers"],
        },
        "identical_records": same,
    }
    if args.json:
        json.dump(result, sys.stdout, indent=2)
        print()
        return 0
    share = result["workers_share_this_autogroup"]
    print(f"sweep of {len(items)} turns; leave-one-out over {args.trials} trials; a fit with "
          f"{args.starts} starts; medians of {args.repeat} (warm clusters; both started in "
          f"{start_s:.1f} s; {os.cpu_count()} cores; load average {result['load_average']:.1f}"
          + ("" if share is None else
             f"; the workers {'share' if share else 'do not share'} this process's "
             "autogroup") + ")")
    for name, t in med.items():
        per = f"  ({1e3 * t / len(items):.2f} ms per run)" if name.startswith("sweep") else ""
        print(f"  {name:36s} {t:8.2f} s, CPU {med_cpu[name]:6.2f} s = "
              f"{result['cores_used'][name]:.2f} cores{per}")
    for name, r in result["ratios"].items():
        print(f"  {name:44s} {r:5.2f}x")
    print("  records identical across configurations: "
          + ", ".join(f"{k} {v}" for k, v in same.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
