"""Fit-engine benchmark: multiple shooting (the condensed, globalised Gauss-Newton solver, the
default) against the forward least squares (every trial forward-simulated: scipy's dogbox,
the polish) from the same random starts, side by side, on every case study and on a
model-mismatch table:

* catamaran, roro1, roro2, herso1 (case 1): each trial file's own set-up (free parameters,
  priors, records, the catamaran's two soft targets included), every trial by multiple
  shooting (no shipped file lists a trial under fit.forward);
* mismatch: a KVLCC2 L7 table simulated with yaw derivatives that depend on speed (N_r
  (1 + 5 dFn), N_v (1 - 2.5 dFn) about the design Froude number; turns and zig-zags at two
  speeds), fitted by the standard model, which has no speed dependence, with six free
  parameters (Y_v, Y_r, N_v, N_r, N_rrr, m_y) and no prior: a large-residual problem (chi2
  per dof about 5.6) from a structurally different model.

    python benchmarks/fit_engine.py [--json] [--cases catamaran,roro1,...] [--starts N]
                                    [--seed S] [--shard K/N] [--forward-starts M]
    python benchmarks/fit_engine.py --merge SHARD.json ... [--json]

`--shard K/N` runs only every N-th start (from K, 0-based) so that one case's starts can run
in N processes at once (each warms its own cache first); `--merge` prints the record of the
shards' `--json` outputs joined. `--forward-starts M` runs the forward baseline from the
first M starts only (on the RoRo ferries it takes 20 to 60 times as long as multiple
shooting); the comparison of objectives is then over those starts (`compared_starts`).

The starts are drawn as `shipident fit --starts` draws them (start 1 at the prior mean, the
others from the priors' means and stds, clipped to the bounds; `--starts N` overrides every
case's count: 20 on the catamaran and the mismatch table and 5 on the others by default).
Each start runs both methods in turn, so a change of the machine's load affects both alike.
A start succeeds when the fit converged and verified (`FitResult.success`). Printed per case
and method: successes, median wall time, median final objective of the successes (and,
in the JSON, where the failed solves stopped), and per start whether multiple shooting ended
at the forward method's objective or lower (a failed forward solve counts with the objective
where it stopped) (within 1e-3 relative:
the two transcriptions' discretisations differ by up to about that). The compiled-code
cache is warmed by a first fit of each case that is not counted.
"""

import argparse
import json
import math
import statistics
import sys
import tempfile
import time

from shipident.errors import ShipidentError
from shipident.identification.fitting import fit
from shipident.identification.space import ParameterSpace, priors_for
from shipident.identification.starts import draw_starts
from shipident.ships import build_ship, load_ship, ship_for
from shipident.synth import synth_trialset, write_synth
from shipident.trials import load_trialset

DEFAULT_STARTS = {"catamaran": 20, "mismatch": 20, "roro1": 5, "roro2": 5, "herso1": 5}
MISMATCH_FREE = ["Y_v", "Y_r", "N_v", "N_r", "N_rrr", "m_y"]
#: a start's shooting objective counts as at the forward one's or lower within this
OBJ_REL = 1e-3


def mismatch_table(tmp):
    """The mismatch trial file: KVLCC2 L7 with N_r (1 + 5 dFn) and N_v (1 - 2.5 dFn) about the
    design Froude number, turns and zig-zags at 1.179 and 0.7 m/s (model scale)."""
    truth_ship = build_ship("kvlcc2_l7", speed_dependent=("N_r", "N_v"))
    specs = ["turn:35", "zigzag:10/10", "zigzag:20/20"] * 2
    conds = [{"u0": 1.179}] * 3 + [{"u0": 0.7}] * 3
    doc = synth_trialset("kvlcc2_l7", specs, ship=truth_ship, per_manoeuvre=conds,
                         overrides={"N_r_fn1": 5.0, "N_v_fn1": -2.5},
                         quantities=["advance_m", "transfer_m", "tactical_diameter_m",
                                     "turning_diameter_m", "overshoot_deg", "execute_time_s"])
    return write_synth(doc, f"{tmp}/mismatch.yaml")


def cases(tmp):
    """{name: (trial set, fit keywords of both methods)}."""
    return {
        "catamaran": (load_trialset("catamaran"), {}),
        "roro1": (load_trialset("roro1"), {}),
        "roro2": (load_trialset("roro2"), {}),
        "herso1": (load_trialset("herso1"), {"case": 1}),
        "mismatch": (load_trialset(mismatch_table(tmp)),
                     {"free": MISMATCH_FREE, "prior_weight": 0.0, "kinds": ["simulation"],
                      "ship": load_ship("kvlcc2_l7")}),
    }


def space_of(ts, common):
    """The parameter space the fit will use (its free set and priors)."""
    spec = ts.fit or {}
    ship = common.get("ship") or ship_for(ts, common.get("case", ts.fit_case(None)))
    free = common.get("free") or spec.get("free")
    priors = priors_for(ship, free, {k: v for k, v in (spec.get("priors") or {}).items()
                                     if not str(k).startswith("u0:")})
    return ParameterSpace.of(ship, free, priors)


def one(ts, start, kwargs):
    t0 = time.perf_counter()
    try:
        res = fit(ts, start=start, **kwargs)
        rec = {"success": bool(res.success), "objective": float(res.solver.objective),
               "chi2": float(res.chi2), "dof_effective": float(res.dof_effective),
               "n_data": len(res.residuals), "iterations": int(res.solver.iterations),
               "status": res.solver.status, "method": res.to_json()["solver"]["method"]}
    except ShipidentError as exc:
        # a solve that did not converge still has an objective where it stopped
        rep = getattr(exc, "report", None)
        obj = getattr(rep, "objective", None)
        rec = {"success": False,
               "objective": float(obj) if obj is not None and math.isfinite(obj) else None,
               "status": str(exc)[:300]}
    rec["wall_s"] = time.perf_counter() - t0
    return rec


def summary(rows):
    ok = [r for r in rows if r["success"]]
    objs = [r["objective"] for r in ok]
    stopped = [r["objective"] for r in rows if not r["success"] and r["objective"] is not None]
    return {"success": len(ok), "starts": len(rows),
            "median_wall_s": statistics.median(r["wall_s"] for r in rows),
            "median_objective": statistics.median(objs) if objs else None,
            "best_objective": min(objs) if objs else None,
            # where the failed solves stopped (not converged, or not verified)
            "median_objective_failed": statistics.median(stopped) if stopped else None}


def case_record(rows):
    """A case's record from its runs {method: [run, ...]} (in start order)."""
    forward = {r.get("start"): r for r in rows["forward"]}
    pairs = [(a, forward[a.get("start")]) for a in rows["multiple_shooting"]
             if a.get("start") in forward]
    lower = sum(1 for a, b in pairs
                if a["objective"] is not None and (b["objective"] is None or a["objective"]
                                                   <= b["objective"] * (1 + OBJ_REL)))
    rec = {m: summary(r) for m, r in rows.items()}
    rec["shooting_at_or_below_forward"] = lower
    rec["compared_starts"] = len(pairs)
    rec["time_ratio_forward_over_shooting"] = (rec["forward"]["median_wall_s"]
                                               / rec["multiple_shooting"]["median_wall_s"])
    rec["runs"] = rows
    return rec


def merged(paths):
    """The record of several shards' --json outputs (`--shard K/N`), runs back in start
    order."""
    runs = {}
    for path in paths:
        with open(path, encoding="utf-8") as fh:
            for name, rec in json.load(fh).items():
                mine = runs.setdefault(name, {"multiple_shooting": [], "forward": []})
                for m in mine:
                    mine[m].extend(rec["runs"][m])
    for rows in runs.values():
        for m in rows:
            rows[m].sort(key=lambda r: r.get("start", 0))
    return {name: case_record(rows) for name, rows in runs.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--cases", default=",".join(DEFAULT_STARTS))
    ap.add_argument("--starts", type=int, default=None)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--shard", default="0/1",
                    help="K/N: run only the starts k with k %% N == K (0-based), to spread "
                         "one case over processes; --merge joins the shards' --json files")
    ap.add_argument("--forward-starts", type=int, default=None, metavar="M",
                    help="run the forward baseline from the first M starts only (it can "
                         "take 20 times as long as multiple shooting)")
    ap.add_argument("--merge", nargs="+", metavar="JSON",
                    help="print the record of these shards' --json outputs instead of running")
    args = ap.parse_args(argv)
    if args.merge:
        out = merged(args.merge)
    else:
        out = run_cases(args)
    if args.json:
        json.dump(out, sys.stdout, indent=1)
        print()
        return 0
    print(f"{'case':10s} {'method':18s} {'success':>9s} {'median s':>9s} {'median obj':>12s}")
    for name, rec in out.items():
        for m in ("multiple_shooting", "forward"):
            s = rec[m]
            obj = "n/a" if s["median_objective"] is None else f"{s['median_objective']:.6g}"
            print(f"{name:10s} {m:18s} {s['success']:>4d}/{s['starts']:<4d} "
                  f"{s['median_wall_s']:9.1f} {obj:>12s}")
        print(f"{'':10s} forward / shooting time {rec['time_ratio_forward_over_shooting']:.2f}x;"
              f" shooting at or below forward's objective on "
              f"{rec['shooting_at_or_below_forward']}/{rec['compared_starts']}")
    return 0


def run_cases(args):
    """{case: record} of the cases and starts the options ask for."""
    shard, shards = (int(x) for x in args.shard.split("/"))
    tmp = tempfile.mkdtemp(prefix="shipident-engine-")
    all_cases = cases(tmp)
    out = {}
    for name in [c.strip() for c in args.cases.split(",") if c.strip()]:
        ts, common = all_cases[name]
        space = space_of(ts, common)
        n = args.starts or DEFAULT_STARTS[name]
        starts = [space.values(z) for z in draw_starts(space, n, args.seed, space.z_of({}))]
        one(ts, starts[0], common)  # warm the compiled-code cache
        rows = {"multiple_shooting": [], "forward": []}
        for k, start in enumerate(starts):
            if k % shards != shard:
                continue
            rows["multiple_shooting"].append({"start": k + 1, **one(ts, start, common)})
            ms = rows["multiple_shooting"][-1]
            line = (f"  {name} start {k + 1}/{n}: shooting {ms['success']} "
                    f"{ms['wall_s']:.1f} s obj {ms['objective']}")
            if args.forward_starts is None or k < args.forward_starts:
                rows["forward"].append({"start": k + 1,
                                        **one(ts, start, {**common, "method": "forward"})})
                fw = rows["forward"][-1]
                line += (f"; forward {fw['success']} {fw['wall_s']:.1f} s obj "
                         f"{fw['objective']}")
            # progress on stderr, also with --json (stdout holds only the record)
            print(line, file=sys.stderr, flush=True)
        out[name] = case_record(rows)
    return out


if __name__ == "__main__":
    sys.exit(main())
