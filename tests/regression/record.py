"""Record the regression table: every built-in ship's every manoeuvre, its registry metrics.

The table (`tests/data/regression_metrics.json`) is the baseline that `test_regression.py`
compares against bit for bit (floats written with repr, so they round-trip exactly). A change
that alters the numerics on purpose re-records it in the same commit and lists every change
against the tolerance it states:

    python tests/regression/record.py            # rewrite the table
    python tests/regression/record.py --check    # compare, print every difference
"""

import argparse
import json
import sys
from pathlib import Path

TABLE = Path(__file__).resolve().parent.parent / "data" / "regression_metrics.json"

# ship (name, case) -> the manoeuvres run for it; conditions as `simulate` takes them
SHIPS = [("kvlcc2", None), ("kvlcc2_l7", None), ("catamaran", None), ("roro1", None),
         ("roro2", None)] + [("herso1", c) for c in range(1, 6)]
SPECS = ["turn:35", "turn:-35", "turn:20", "zigzag:10/10", "zigzag:20/20",
         "zigzag:20/20,first=port", "crashstop", "stop:idle,reverse@1600", "straightrun:1500",
         "accel", "williamson", "spiral"]
VARIANTS = [({"conditions": {"current": "0.5@90"}}, "current 0.5@90"),
            ({"conditions": {"depth": 30.0}}, "depth 30"),
            ({"conditions": {"wind": "15@45"}}, "wind 15@45")]


def _runs():
    for ship, case in SHIPS:
        for spec in SPECS:
            yield ship, case, spec, {}, ""
        for kw, label in VARIANTS:
            yield ship, case, "turn:35", kw, label
    # the catamaran's jets deflect at most 30 deg: its turns beyond are refused, so its turns
    # are also recorded at the limit (the same metrics its turn:35 gave when it was clipped)
    for spec in ("turn:30", "turn:-30", "williamson:30"):
        yield "catamaran", None, spec, {}, ""
    for kw, label in VARIANTS:
        yield "catamaran", None, "turn:30", kw, label
    yield "roro1", None, "crashstop", {"conditions": {"csp": "off"}}, "csp off"
    yield "roro2", None, "crashstop", {"conditions": {"csp": "on"}}, "csp on"
    yield "catamaran", None, "turn:0", {"conditions": {"rpm": "1940/600"}}, "rpm 1940/600"
    yield "kvlcc2_l7", None, "zigzag:20/20", {"u0": 1.172, "rps": 17.95}, "u0 1.172, rps 17.95"


def record():
    """Every run's metrics (or the class and message of its error), keyed by a readable id."""
    from shipident.errors import ShipidentError
    from shipident.simulation import simulate

    table = {}
    for ship, case, spec, kw, label in _runs():
        key = f"{ship}{'' if case is None else f'#{case}'} {spec}{f' [{label}]' if label else ''}"
        try:
            res = simulate(ship, spec, case=case, **kw)
            table[key] = {"metrics": res.metrics, "notes": res.notes}
        except ShipidentError as exc:
            table[key] = {"error": type(exc).__name__, "message": str(exc)}
    return table


def differences(new, old):
    """Human-readable differences between two tables (empty when bit-identical)."""
    out = []
    for key in sorted(set(old) | set(new)):
        if key not in new or key not in old:
            out.append(f"{key}: only in {'the recorded' if key in old else 'the new'} table")
        elif json.dumps(new[key], sort_keys=True) != json.dumps(old[key], sort_keys=True):
            out.append(f"{key}: recorded {old[key]} now {new[key]}")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare against the recorded table")
    args = ap.parse_args(argv)
    new = json.loads(json.dumps(record()))
    if args.check:
        diff = differences(new, json.loads(TABLE.read_text()))
        print("\n".join(diff) or "bit-identical")
        return 1 if diff else 0
    TABLE.write_text(json.dumps(new, indent=1, sort_keys=True) + "\n")
    print(f"wrote {TABLE} ({len(new)} runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
