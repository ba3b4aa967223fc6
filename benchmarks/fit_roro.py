"""RoRo benchmark: the fit of RoRo Ship 1 (`fit roro1`: turn and crash stop with the
crash-stop program, 2 free parameters) with every trial by multiple shooting, beside the
baseline that fits its crash stop by forward simulation (single shooting, central
differences), in the same run.

    python benchmarks/fit_roro.py [--json] [--ship roro1|roro2]

Prints each method's solver status, iterations, objective, solver and total wall time
and the fitted parameters with their std. `--ship roro2` runs RoRo Ship 2 the same way (its
forward fit of the crash stop takes about 5 min on an idle machine).
"""

import argparse
import json
import sys
import time

from shipident import fit
from shipident.errors import ShipidentError
from shipident.trials import load_trialset


def run(name, forward):
    """One fit of trial set `name` with `forward` trial ids: its figures (a dict)."""
    t0 = time.perf_counter()
    try:
        res = fit(name, forward=forward)
    except ShipidentError as exc:
        rep = getattr(exc, "solver", None) or {}
        return {"forward": list(forward), "success": False, "error": str(exc),
                "iterations": rep.get("iterations"), "objective": rep.get("objective"),
                "wall_s": time.perf_counter() - t0}
    s = res.solver
    return {"forward": list(forward), "success": res.success, "status": s.status,
            "iterations": s.iterations, "objective": s.objective, "solver_wall_s": s.wall_s,
            "wall_s": time.perf_counter() - t0, "chi2": res.chi2,
            "parameters": {n: [p.value, p.std] for n, p in res.parameters.items()}}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--ship", default="roro1", choices=("roro1", "roro2"))
    args = ap.parse_args(argv)
    stops = [t.id for t in load_trialset(args.ship).trials if t.spec.kind == "crashstop"]
    rows = {"multiple_shooting": run(args.ship, []),
            "crash stop forward (baseline)": run(args.ship, stops)}
    if args.json:
        json.dump(rows, sys.stdout, indent=1)
        print()
        return 0
    for label, r in rows.items():
        obj = "-" if r.get("objective") is None else f"{r['objective']:.6g}"
        print(f"{label}: {r.get('status', r.get('error'))}, {r.get('iterations')} iterations, "
              f"objective {obj}, wall {r['wall_s']:.1f} s"
              + (f" (solver {r['solver_wall_s']:.1f} s)" if "solver_wall_s" in r else ""))
        for n, (v, sd) in (r.get("parameters") or {}).items():
            print(f"    {n} = {v:.6g} +- {sd:.3g}" if sd is not None else f"    {n} = {v:.6g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
