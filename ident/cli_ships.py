"""The `shipident` commands about ships and trial sets: trials list|show, ships, params,
simulate, synth."""

from .cli_common import (
    _case_number,
    _fmt,
    _table,
    _with_options,
    add_condition_options,
    conditions_from_args,
    emit_json,
    overrides_from_args,
    split_specs,
)
from .errors import UserError
from .models.generic import GENERIC_KINDS
from .outputs import check_output_file
from .ships import check_ship, known_ships, looks_like_file, ship_data, ship_from
from .simulation import simulate
from .synth import synth_trialset, write_synth
from .trials import list_trialsets, load_trialset


def register(sub, parser_class):
    """Add this module's subcommands to the subparsers `sub`."""
    trials = sub.add_parser("trials", help="trial sets shipped in trialdata/")
    tsub = trials.add_subparsers(dest="trials_command", parser_class=parser_class)
    tsub.required = True
    p = tsub.add_parser("list", help="list the trial sets")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_trials_list)
    p = tsub.add_parser("show", help="every reported quantity of one trial set")
    p.add_argument("name", help="trial set name or path to a trial YAML file")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_trials_show)

    p = sub.add_parser("ships", help="the built-in ships, or the ships of trial files")
    p.add_argument("files", nargs="*", metavar="FILE",
                   help="trial files whose ships to list (default: the built-in ships)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_ships)

    p = sub.add_parser("params", help="every model parameter of a ship")
    p.add_argument("ship")
    p.add_argument("--case", type=_case_number, metavar="N")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_params)

    p = sub.add_parser("simulate", help="simulate one manoeuvre")
    p.add_argument("ship")
    p.add_argument("manoeuvre", help="turn:35, zigzag:20/20, crashstop, straightrun:1500, ...")
    add_condition_options(p)
    p.add_argument("--json", action="store_true")
    p.add_argument("--plot", metavar="FILE.png")
    p.set_defaults(func=_with_options(cmd_simulate))

    p = sub.add_parser("synth", help="write a trial file of simulated values from a chosen truth")
    p.add_argument("ship")
    p.add_argument("--manoeuvres", required=True, metavar="SPEC,SPEC,...")
    add_condition_options(p)
    p.add_argument("--out", required=True, metavar="FILE.yaml")
    p.set_defaults(func=_with_options(cmd_synth))


def cmd_trials_list(args):
    rows = []
    for name in list_trialsets():
        ts = load_trialset(name)
        rows.append({"name": ts.name, "ship": ts.ship, "file": ts.file, "trials": len(ts.trials),
                     "quantities": sum(len(t.measured) for t in ts.trials)})
    if args.json:
        emit_json(rows)
    else:
        _table(rows, ["name", "ship", "trials", "quantities", "file"])
    return 0


def cmd_trials_show(args):
    ts = load_trialset(args.name)
    check_ship(ts)  # a file whose ship: names no built-in ship is refused here, not at fit
    records = ts.records()
    if args.json:
        emit_json(records)
        return 0
    print(f"{ts.name}: {ts.title}  (ship {ts.ship}, {ts.file})")
    rows = []
    for r in records:
        cond = ",".join(f"{k}={v}" for k, v in r["conditions"].items())
        rows.append({"trial": r["trial"], "case": r["case"], "manoeuvre": r["manoeuvre"],
                     "conditions": cond, "quantity": r["quantity"] or "(nothing measured)",
                     "index": r["index"], "value": r["value"], "unit": r["unit"],
                     "target": _fmt(r["target"]), "sigma": _fmt(r["sigma"], 3),
                     "kind": r["kind"], "source": r["source"]})
    cols = ["trial"] + (["case"] if ts.cases else []) + [
        "manoeuvre", "conditions", "quantity", "index", "value", "unit", "target", "sigma",
        "kind", "source"]
    _table(rows, cols)
    return 0


def cmd_ships(args):
    rows = []
    for source in args.files or known_ships():
        ts = load_trialset(source)  # a file's errors name the file and field
        ship = ship_from(source, None)  # a set with cases: its first case
        row = {"name": ts.ship if args.files else source, "title": ship.title, "L_m": ship.L,
               "cases": sorted(ts.cases) or None, "states": len(ship.state_names),
               "parameters": len(ship.params)}
        if args.files:
            row = {"file": str(ts.file), **row}
        rows.append(row)
    if args.json:
        emit_json(rows)
    else:
        _table(rows, (["file"] if args.files else []) + ["name", "L_m", "cases", "states",
                                                          "parameters", "title"])
    return 0


#: the keys of `params --json` that are not parameter names (no parameter is named so)
PARAMS_RESERVED = ("ship", "case", "parameters", "file", "particulars", "notes")


def cmd_params(args):
    ship = ship_from(args.ship, args.case)
    records = ship.params.to_records()
    origins = {}
    if looks_like_file(args.ship):  # which particulars the file gave, which the built-in ship
        data = ship_data(load_trialset(args.ship), args.case)
        origins = {k: {"value": data.particulars[k], "origin": o} for k, o in data.origins.items()}
    notes = [f"model validity: {m}" for m in ship.validity]
    if args.json:
        # the contract's {name: {value, unit, bounds, source, origin, validity}}, beside the
        # earlier {ship, case, parameters: [...]} (PARAMS_RESERVED; docs/cli.md)
        out = {r["name"]: {k: r[k] for k in ("value", "unit", "bounds", "source", "origin",
                                              "validity", "prior_std", "description")}
               for r in records}
        out.update(ship=ship.name, case=ship.case, parameters=records, notes=notes)
        if origins:
            out["file"] = args.ship
            out["particulars"] = origins
        emit_json(out)
        return 0
    if origins:
        labels = [("file", f"from {args.ship}")]
        if ship.name not in GENERIC_KINDS:  # a generic kind has no built-in ship behind it
            labels.append(("built-in", f"from the built-in ship {ship.name}"))
        for origin, label in labels:
            names = [k for k, v in origins.items() if v["origin"] == origin]
            print(f"particulars {label}: {', '.join(names) if names else 'none'}")
    rows = [{**r, "value": _fmt(r["value"]), "lo": _fmt(r["lo"]), "hi": _fmt(r["hi"])}
            for r in records]
    _table(rows, ["name", "unit", "value", "lo", "hi", "origin", "source"])
    for note in notes:
        print(f"note: {note}")
    return 0


def _throttle_text(result):
    op = getattr(result, "operation", None)
    label, unit = (op.throttle_label, op.throttle_unit) if op else ("n", "1/s")
    return f"{label} = {result.rps:.4g} {unit}" if result.rps is not None else f"{label} n/a"


def cmd_simulate(args):
    if args.plot:  # before any work: the figure's directory and format
        check_output_file(args.plot, "--plot", image=True)
    cond = conditions_from_args(args)
    result = simulate(args.ship, args.manoeuvre, case=args.case, conditions=cond,
                      **overrides_from_args(args))
    if args.plot:
        result.plot(args.plot)
    if args.json:
        emit_json(result.to_json())
        return 0
    print(f"{result.ship}{'' if result.case is None else f' case {result.case}'}: "
          f"{result.spec.text}, u0 = {result.u0:.4g} m/s, "
          f"{_throttle_text(result)}, "
          f"L = {result.L:g} m{'' if result.steady_approach else ' (approach not steady)'}")
    for name, value in result.metrics.items():
        shown = ", ".join(f"{v:.4g}" for v in value) if isinstance(value, list) else f"{value:.6g}"
        print(f"  {name:26s} {shown}")
    for note in result.notes:
        print(f"  note: {note}")
    return 0


def cmd_synth(args):
    if not args.out.endswith((".yaml", ".yml")):
        raise UserError(f"--out {args.out!r}: the trial file must end in .yaml")
    check_output_file(args.out, "--out")  # before any work
    specs = split_specs(args.manoeuvres)
    if not specs:
        raise UserError(f"--manoeuvres {args.manoeuvres!r}: name at least one manoeuvre "
                        "(SPEC,SPEC,...)")
    cond = conditions_from_args(args)
    doc = synth_trialset(args.ship, specs, conditions=cond.given or None,
                         overrides=overrides_from_args(args), case=args.case)
    path = write_synth(doc, args.out)
    print(f"wrote {path}: {len(doc['trials'])} trials")
    return 0
