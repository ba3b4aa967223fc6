"""The `shipident` command line: ship manoeuvring models from sea-trial tables.

The command-line and JSON contract is docs/cli.md.

Every error a user can cause ends in one line on stderr and the contract's exit code; a
traceback here is a bug.
"""

import argparse
import math
import os
import re
import sys

from . import __version__
from .compare import compare_trialset
from .conditions import KEYS, parse_conditions
from .errors import ManoeuvreError, ShipidentError, SolveError, UserError, VerificationError
from .fitdir import check_consistent, foreign_files, locked, reading, write_fit_record
from .identification.fitting import fit
from .jsonio import dump
from .outputs import check_output_dir, check_output_file, new_fit_id
from .predict import FittedModel, load_fit, predictor_for
from .report import write_fit_dir, write_report
from .ships import (
    check_ship,
    known_ships,
    load_ship,
    looks_like_file,
    ship_data,
    ship_for,
    ship_from,
)
from .simulation import simulate
from .studies import leave_one_out, particulars_sensitivity, write_study
from .synth import synth_trialset, write_synth
from .trials import list_trialsets, load_trialset


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors as UserError (one line, exit 1) instead of exit 2."""

    def error(self, message):
        raise UserError(f"{self.prog}: {message}")


def emit_json(obj, stream=None):
    """Write `obj` as standard JSON (no NaN) to stdout."""
    dump(obj, stream or sys.stdout)


def _table(rows, columns, stream=None):
    stream = stream or sys.stdout
    cells = [[("" if r.get(c) is None else str(r.get(c))) for c in columns] for r in rows]
    widths = [max([len(c)] + [len(row[i]) for row in cells]) for i, c in enumerate(columns)]
    stream.write("  ".join(c.ljust(w) for c, w in zip(columns, widths)).rstrip() + "\n")
    for row in cells:
        stream.write("  ".join(v.ljust(w) for v, w in zip(row, widths)).rstrip() + "\n")


# -- trials -------------------------------------------------------------------------------------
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


def _fmt(x, digits=6):
    if x is None:
        return None
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return x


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


# -- ships, params, simulate ------------------------------------------------------------------
def add_condition_options(p):
    """The contract's operating-condition options, shared by simulate, synth, compare, predict."""
    g = p.add_argument_group("operating conditions")
    g.add_argument("--u0", metavar="M/S", help="approach speed (m/s)")
    g.add_argument("--rps", metavar="N[/N]", help="propeller revolutions per second, per shaft")
    g.add_argument("--rpm", metavar="RPM[/RPM]", help="engine revolutions per minute, per shaft")
    g.add_argument("--pitch", metavar="PCT[/PCT]", help="pitch, percent of design, per shaft")
    g.add_argument("--lever", metavar="PCT", help="lever position, percent")
    g.add_argument("--csp", choices=("on", "off"), help="crash-stop program")
    g.add_argument("--rudder-rate", metavar="DEG/S", dest="rudder_rate", help="steering rate")
    g.add_argument("--case", type=_case_number, metavar="N", help="the ship's case (HERSO 1: 1..5)")
    g.add_argument("--depth", metavar="M", help="water depth (m); deep water if omitted")
    g.add_argument("--current", metavar="SPEED@DIR", help="current (m/s) flowing to DIR (deg)")
    g.add_argument("--wind", metavar="SPEED@DIR", help="wind (m/s) from DIR (deg)")
    g.add_argument("--waves", metavar="HEIGHT/LENGTH@DIR", help="regular waves (m, m) from DIR")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="set a model parameter (units as `shipident params` lists)")


def _case_number(text):
    try:
        n = int(text)
    except ValueError:
        raise UserError(f"--case: {text!r} is not a whole number") from None
    if n < 1:
        raise UserError(f"--case: {n} must be a positive case number")
    return n


def conditions_from_args(args):
    """A Conditions object from the parsed condition options (values as written)."""
    given = {k: getattr(args, k) for k in KEYS if getattr(args, k, None) is not None}
    return parse_conditions(given)


def overrides_from_args(args):
    """{name: float} from repeated --set NAME=VALUE."""
    out = {}
    for item in args.set:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise UserError(f"--set {item!r}: expected NAME=VALUE")
        try:
            x = float(value)
        except ValueError:
            raise UserError(f"--set {name}: {value!r} is not a number") from None
        if not math.isfinite(x):
            raise UserError(f"--set {name}: value must be finite")
        key = name.strip()
        if key.replace("-", "_") in KEYS:
            raise UserError(f"--set {key}: {key} is an operating condition, not a model "
                            f"parameter; give it as --{key.replace('_', '-')}")
        out[key] = x
    return out


def _positive_count(text):
    """A sample count: a whole number of at least 1."""
    try:
        n = int(text)
    except ValueError:
        raise UserError(f"--samples: {text!r} is not a whole number") from None
    if n < 1:
        raise UserError(f"--samples: {n} must be at least 1 (omit --samples for the "
                        "linearised std)")
    return n


_CONDITION_RE = re.compile(r"condition '(\w+)'")


def _as_options(exc):
    """The UserError `exc` with each `condition 'NAME'` named as the option the user wrote,
    `--NAME` (the commands whose conditions come from the command line)."""
    text = _CONDITION_RE.sub(lambda m: "--" + m.group(1).replace("_", "-"), str(exc))
    return UserError(text)


def _with_options(func):
    """Run a command whose conditions come from options; their errors name the options."""
    def run(args):
        try:
            return func(args)
        except UserError as exc:
            raise _as_options(exc) from None
    run.__name__, run.__doc__ = func.__name__, func.__doc__
    return run


def cmd_ships(args):
    rows = []
    for name in known_ships():
        ship = load_ship(name)
        rows.append({"name": name, "title": ship.title, "L_m": ship.L,
                     "cases": sorted(getattr(ship, "cases", ()) or []) or None,
                     "states": len(ship.state_names), "parameters": len(ship.params)})
    if args.json:
        emit_json(rows)
    else:
        _table(rows, ["name", "L_m", "cases", "states", "parameters", "title"])
    return 0


def cmd_params(args):
    ship = ship_from(args.ship, args.case)
    records = ship.params.to_records()
    origins = {}
    if looks_like_file(args.ship):  # which particulars the file gave, which the built-in ship
        data = ship_data(load_trialset(args.ship), args.case)
        origins = {k: {"value": data.particulars[k], "origin": o} for k, o in data.origins.items()}
    if args.json:
        out = {"ship": ship.name, "case": ship.case, "parameters": records}
        if origins:
            out["file"] = args.ship
            out["particulars"] = origins
        emit_json(out)
        return 0
    if origins:
        for origin, label in (("file", f"from {args.ship}"),
                              ("built-in", f"from the built-in ship {ship.name}")):
            names = [k for k, v in origins.items() if v["origin"] == origin]
            print(f"particulars {label}: {', '.join(names) if names else 'none'}")
    rows = [{**r, "value": _fmt(r["value"]), "lo": _fmt(r["lo"]), "hi": _fmt(r["hi"])}
            for r in records]
    _table(rows, ["name", "unit", "value", "lo", "hi", "source"])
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


# -- fit, synth -----------------------------------------------------------------------------------
def _names(text):
    return [t.strip() for t in text.split(",") if t.strip()] if text else None


def split_specs(text):
    """Split "turn:35,zigzag:20/20,n=5,first=port" into specs; option tokens (k=v) belong to
    the spec before them."""
    specs = []
    for tok in (t.strip() for t in text.split(",")):
        if not tok:
            continue
        if "=" in tok and ":" not in tok and specs:
            specs[-1] += "," + tok
        else:
            specs.append(tok)
    return specs


def _command(args):
    """The command line that made an output, for its provenance."""
    return "shipident " + " ".join(args.argv)


def fit_options(args):
    """The keyword arguments of shipident.fit from the shared fit options."""
    if args.prior_weight is not None:
        try:
            weight = float(args.prior_weight)
        except ValueError:
            raise UserError(f"--prior-weight: {args.prior_weight!r} is not a number") from None
        if not (math.isfinite(weight) and weight >= 0):
            raise UserError(f"--prior-weight: {args.prior_weight!r} must be a finite number "
                            "of at least 0")
    else:
        weight = 1.0
    return {"free": _names(args.free), "prior_weight": weight, "only": _names(args.only),
            "exclude": _names(args.exclude), "case": args.case, "kinds": _names(args.kinds)}


def cmd_fit(args):
    command = _command(args)
    if args.out:  # before any work: DIR may be created, its parents must exist
        check_output_dir(args.out, "--out")
    try:
        result = fit(args.trialset, quiet=args.json, **fit_options(args))
    except SolveError as exc:
        if args.out:
            _write_failure(args, exc)
        raise
    result.command = command
    if args.out:
        # fit.json, then the figures, report.html last (shipident.fitdir: the write order)
        path, report, notes = write_fit_dir(result.to_json(), args.out)
        for note in notes:
            print(f"shipident: note: {note}", file=sys.stderr)
        if not args.json:
            print(f"wrote {path}")
            print(f"wrote {report}")
    if args.json:
        emit_json(result.to_json())
    else:
        _print_fit(result)
    if not result.verification["ok"]:
        raise VerificationError(
            f"the fit converged but its re-simulation disagrees with the NLP (max relative "
            f"difference {result.verification['max_rel_diff']:.3g}); it is unverified"
            + (f"; {os.path.join(args.out, 'fit.json')} records success: false"
               if args.out else ""))
    return 0


def _write_failure(args, exc):
    """Replace DIR/fit.json by a record that says the solve failed (never a stale success);
    the previous fit's report and figures are removed first and its studies set aside, so
    nothing in DIR belongs to another fit than fit.json (shipident.fitdir)."""
    rec = {"trialset": args.trialset, "success": False, "error": str(exc),
           "solver": {**getattr(exc, "solver", {}), "success": False},
           "fit_id": new_fit_id(), "command": _command(args)}
    with locked(args.out):
        _, notes = write_fit_record(rec, args.out)
    for note in notes:
        print(f"shipident: note: {note}", file=sys.stderr)


def _print_fit(result):
    s = result.solver
    print(f"fit of {result.trialset} ({result.ship}): {s.status}, {s.iterations} "
          f"iterations, {s.wall_s:.1f} s; chi2 = {result.chi2:.4g}, effective dof = "
          f"{result.dof_effective:.3g}; verification "
          f"{'ok' if result.verification['ok'] else 'FAILED'} "
          f"(max rel diff {result.verification['max_rel_diff']:.2g})")
    rows = []
    for name, d in result.parameters.items():
        rows.append({"parameter": name, "value": _fmt(d.value), "std": _fmt(d.std, 3),
                     "unit": d.unit, "prior": f"{d.prior_mean:.4g} +- {d.prior_std:.3g}",
                     "at_bound": "yes" if d.at_bound else ""})
    _table(rows, ["parameter", "value", "std", "unit", "prior", "at_bound"])
    rows = [{"trial": r["trial"],
             "quantity": r["quantity"] + (f"[{r['index']}]" if r["index"] else ""),
             "measured": _fmt(r["measured"]), "fitted": _fmt(r["fitted"]),
             "sigma": _fmt(r["sigma"], 3), "z": f"{r['z']:+.2f}"} for r in result.residuals]
    _table(rows, ["trial", "quantity", "measured", "fitted", "sigma", "z"])
    und = result.identifiability["unidentifiable"]
    print("identifiability: " + ("all free parameters determined by the data" if not und else
                                 "NOT determined by the data: " + ", ".join(und))
          + f" (undetermined: a singular value below {result.identifiability['threshold']} "
          f"{result.identifiability['units']})")
    for note in result.notes:
        print(f"note: {note}")


def cmd_study(args):
    """Leave-one-trial-out or particulars sensitivity; writes DIR/loo.json or
    DIR/particulars.json and rebuilds DIR/report.html when DIR/fit.json is there. Exit 2 when
    a refit failed (the record says which), after writing the record."""
    check_output_dir(args.out, "--out")  # before any work: DIR may be created, not its parents
    progress = None if args.json else print
    options = fit_options(args)
    if args.study == "loo":
        study = leave_one_out(args.trialset, progress=progress, **options)
        failed = study["summary"]["failed_refits"]
    else:
        try:
            step = float(args.step)
        except ValueError:
            raise UserError(f"--step: {args.step!r} is not a number") from None
        if not (math.isfinite(step) and 0 < step < 100):
            raise UserError(f"--step: {args.step!r} must be a percentage in (0, 100)")
        study = particulars_sensitivity(args.trialset, _names(args.vary), step, args.out,
                                        progress=progress, **options)
        failed = [f"{r['particular'] or 'nominal'} x{r['factor']:.3g}" for r in study["runs"]
                  if not r.get("success")]
    study["command"] = _command(args)
    path = write_study(study, args.out)
    if os.path.exists(os.path.join(args.out, "fit.json")):
        try:
            write_report(load_fit(args.out), args.out)
        except UserError:
            pass  # a failed fit.json: the study stands on its own; `report` says why
    if args.json:
        emit_json(study)
    else:
        print(f"wrote {path}")
        if args.study == "loo":
            s = study["summary"]
            print(f"leave-one-out over {s['trials']} trials: {s['values']} values predicted, "
                  f"rms z {_fmt(s['rms_z'], 3)}, max |z| {_fmt(s['max_abs_z'], 3)}, "
                  f"{s['beyond']} beyond {s['z_fail']:g} sigma")
        else:
            rows = [{"particular": c["particular"], "parameter": c["parameter"],
                     "nominal": _fmt(c["nominal"], 4),
                     f"-{step:g} %": _pct(c["minus_rel"]), f"+{step:g} %": _pct(c["plus_rel"]),
                     "+step / std": _fmt(c["plus_sigmas"], 3)} for c in study["changes"]]
            _table(rows, ["particular", "parameter", "nominal", f"-{step:g} %", f"+{step:g} %",
                          "+step / std"])
    if failed:
        raise SolveError(f"{len(failed)} fit(s) of the study did not succeed: "
                         f"{', '.join(failed)} (recorded in {path})")
    return 0


def _pct(x):
    return None if x is None else f"{100 * x:+.1f} %"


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


def cmd_compare(args):

    ts = load_trialset(args.trialset)
    check_ship(ts)
    predictor = None
    if args.fit:
        predictor = predictor_for(load_fit(args.fit), ts, samples=args.samples)
    ships = {}

    def ship_for_case(case):
        if case not in ships:
            ships[case] = ship_for(ts, case)
        return ships[case]

    records, failed = compare_trialset(ts, ship_for_case, predictor)
    if args.json:
        emit_json(records)
    else:
        rows = []
        for r in records:
            q = r["quantity"] or "(nothing measured)"
            if r["index"]:
                q += f"[{r['index']}]"
            ratio = (r["model"] / r["target"]) if r["model"] is not None and r["target"] else None
            rows.append({"trial": r["trial"], "case": r["case"], "quantity": q,
                         "kind": r["kind"], "target": _fmt(r["target"], 5),
                         "model": _fmt(r["model"], 5), "std": _fmt(r["model_std"], 3),
                         "difference": _fmt(r["difference"], 4),
                         "ratio": None if ratio is None else f"{ratio:.3f}",
                         "error": r.get("error", "")})
        cols = ["trial"] + (["case"] if ts.cases else []) + [
            "quantity", "kind", "target", "model"] + (["std"] if args.fit else []) + [
            "difference", "ratio", "error"]
        _table(rows, cols)
    if failed:
        raise ManoeuvreError(f"{failed} trial(s) of {ts.name} could not be simulated (see the "
                             "'error' column)")
    return 0


def cmd_predict(args):
    where = args.fitdir if os.path.isdir(args.fitdir) else os.path.dirname(
        os.path.abspath(args.fitdir))
    with reading(where):  # a writer of the directory finishes first
        rec = load_fit(args.fitdir)
        # a directory mixing two fits is refused (its report, figures or studies another fit's)
        check_consistent(os.path.dirname(os.path.abspath(rec["_path"])), rec, "predict")
    model = FittedModel(rec, case=args.case)
    cond = conditions_from_args(args)
    overrides = overrides_from_args(args)
    clash = set(overrides) & set(model.free)
    if clash:
        raise UserError(f"--set {', '.join(sorted(clash))}: fitted parameters cannot be set; "
                        "refit instead")
    metrics, nominal = model.predict(args.manoeuvre, cond, overrides, samples=args.samples)
    out = nominal.to_json()
    out["fit"] = rec["_path"]
    out["uncertainty"] = f"sampling ({args.samples} draws)" if args.samples else "linearised"
    out["metrics"] = {k: {"value": v, "std": sd} for k, (v, sd) in metrics.items()}
    if args.json:
        emit_json(out)
        return 0
    print(f"{out['ship']}: {out['manoeuvre']} predicted with {rec['_path']} "
          f"({out['uncertainty']} 1-sigma)")
    for name, (v, sd) in metrics.items():
        if isinstance(v, list):
            shown = ", ".join(f"{a:.4g} +- {b:.2g}" if b is not None else f"{a:.4g}"
                              for a, b in zip(v, sd))
        else:
            shown = f"{v:.6g}" + (f" +- {sd:.3g}" if sd is not None else "")
        print(f"  {name:26s} {shown}")
    for note in nominal.notes:
        print(f"  note: {note}")
    return 0


def cmd_report(args):
    check_output_dir(args.dir, "report", must_exist=True)  # before the report's simulations
    # a fit whose solver did not succeed is reported too: its report says so
    rec = load_fit(args.dir, require_success=False)
    # the old report and figures are being replaced; a study of another fit is left out of
    # the new report (which says so), and named here
    for path, other in foreign_files(args.dir, rec.get("fit_id"), report=False):
        print(f"shipident: note: {path} belongs to fit {other}, not to fit.json's "
              f"{rec.get('fit_id')}: left out of the report", file=sys.stderr)
    print(f"wrote {write_report(rec, args.dir)}")
    return 0


# -- parser -------------------------------------------------------------------------------------
def add_fit_options(p):
    """The options `fit` and `study` share."""
    p.add_argument("trialset", help="trial set name or trial YAML file")
    p.add_argument("--free", metavar="NAME,...",
                   help="free parameters (default: the file's fit.free)")
    p.add_argument("--prior-weight", dest="prior_weight", metavar="W",
                   help="multiplies the prior term; 0 switches it off (default 1)")
    p.add_argument("--only", metavar="TRIAL,...")
    p.add_argument("--exclude", metavar="TRIAL,...")
    p.add_argument("--case", type=_case_number, metavar="N")
    p.add_argument("--kinds", metavar="KIND,...", help="record kinds to fit (default sea_trial)")


def build_parser():
    parser = _Parser(prog="shipident", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"shipident {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)

    trials = sub.add_parser("trials", help="trial sets shipped in trialdata/")
    tsub = trials.add_subparsers(dest="trials_command", parser_class=_Parser)
    tsub.required = True
    p = tsub.add_parser("list", help="list the trial sets")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_trials_list)
    p = tsub.add_parser("show", help="every reported quantity of one trial set")
    p.add_argument("name", help="trial set name or path to a trial YAML file")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_trials_show)

    p = sub.add_parser("ships", help="the built-in ships")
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

    p = sub.add_parser("predict", help="predict a manoeuvre with a fitted model (+- 1 sigma)")
    p.add_argument("fitdir", help="a fit directory (DIR/fit.json) or a fit.json file")
    p.add_argument("manoeuvre")
    add_condition_options(p)
    p.add_argument("--samples", type=_positive_count, default=None, metavar="N",
                   help="std by sampling N parameter sets instead of linearising")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_with_options(cmd_predict))

    p = sub.add_parser("compare", help="every trial of a set beside the model's values")
    p.add_argument("trialset", help="trial set name or trial YAML file")
    p.add_argument("--fit", metavar="DIR", help="use the fitted model in DIR/fit.json (with std)")
    p.add_argument("--samples", type=_positive_count, default=None, metavar="N",
                   help="with --fit: std by sampling N parameter sets instead of linearising")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("fit", help="fit free model parameters to a trial set")
    add_fit_options(p)
    p.add_argument("--out", metavar="DIR", help="write DIR/fit.json (and the report)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_fit)

    p = sub.add_parser("study", help="leave-one-trial-out or particulars sensitivity of a fit")
    ssub = p.add_subparsers(dest="study", parser_class=_Parser)
    ssub.required = True
    for name, text in (("loo", "refit without each trial and predict it (DIR/loo.json)"),
                       ("particulars", ("refit with particulars scaled by 1 -/+ STEP %% "
                                        "(DIR/particulars.json)"))):
        q = ssub.add_parser(name, help=text)
        add_fit_options(q)
        if name == "particulars":
            q.add_argument("--vary", required=True, metavar="NAME,...",
                           help="particulars of the trial file, e.g. Lpp_m,displacement_t")
            q.add_argument("--step", default="10", metavar="PCT", help="percent (default 10)")
        q.add_argument("--out", required=True, metavar="DIR",
                       help="write the study into DIR (a fit directory: its report gains it)")
        q.add_argument("--json", action="store_true")
        q.set_defaults(func=cmd_study)

    p = sub.add_parser("report", help="rebuild DIR/report.html and DIR/figures from DIR/fit.json")
    p.add_argument("dir")
    p.set_defaults(func=cmd_report)

    p = sub.add_parser("synth", help="write a trial file of simulated values from a chosen truth")
    p.add_argument("ship")
    p.add_argument("--manoeuvres", required=True, metavar="SPEC,SPEC,...")
    add_condition_options(p)
    p.add_argument("--out", required=True, metavar="FILE.yaml")
    p.set_defaults(func=_with_options(cmd_synth))
    return parser


def _value_options(parser):
    """Option strings (of every subcommand) that take one value."""
    out = set()
    stack = [parser]
    while stack:
        p = stack.pop()
        for action in p._actions:  # argparse keeps no public list of them
            if isinstance(action, argparse._SubParsersAction):
                stack.extend(action.choices.values())
            elif action.nargs is None and action.option_strings and not isinstance(
                    action, (argparse._StoreConstAction, argparse._VersionAction)):
                out.update(action.option_strings)
    return out


def _join_values(parser, argv):
    """`--opt -1e308` as `--opt=-1e308`: argparse takes a value that starts with '-' and is
    not a plain negative number (-1e308, -inf, -1/2, -0.2@90) for an option, and then says
    "expected one argument" instead of checking the value."""
    options = _value_options(parser)
    out, i = [], 0
    while i < len(argv):
        tok = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else ""
        if (tok in options and nxt.startswith("-") and not nxt.startswith("--")
                and nxt not in ("-", "-h")):
            out.append(f"{tok}={argv[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out


def main(argv=None):
    """Entry point of `shipident`; returns the process exit code."""
    try:
        argv = list(sys.argv[1:] if argv is None else argv)
        parser = build_parser()
        if not argv:  # a bare `shipident` shows what it can do
            parser.print_help()
            return 0
        args = parser.parse_args(_join_values(parser, argv))
        if getattr(args, "func", None) is None:
            parser.error("name a command")
        args.argv = argv
        return args.func(args) or 0
    except ShipidentError as exc:
        print(f"shipident: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("shipident: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
