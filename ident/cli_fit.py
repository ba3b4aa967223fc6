"""The `shipident` commands about fits: fit, study, predict, compare, report."""

import math
import os
import sys
import time

from .acceptance import judge, verdict_line
from .bootstrap import MODES, bootstrap
from .cli_common import (
    _command,
    _count,
    _fmt,
    _names,
    _pct,
    _positive_count,
    _table,
    _with_options,
    add_condition_options,
    add_fit_options,
    add_scale_options,
    cluster_from_args,
    conditions_from_args,
    emit_json,
    fit_options,
    overrides_from_args,
)
from .compare import compare_trialset
from .errors import AcceptanceError, ManoeuvreError, SolveError, UserError, VerificationError
from .fitdir import check_consistent, foreign_files, locked, reading, write_fit_record
from .identification.fitting import fit
from .outputs import check_output_dir, new_fit_id
from .predict import FittedModel, load_fit, predictor_for
from .progress import reporting
from .report import write_fit_dir, write_report
from .ships import check_ship, ship_for
from .studies import leave_one_out, particulars_sensitivity, warm_ship, write_study
from .trials import load_trialset


def register(sub, parser_class):
    """Add this module's subcommands to the subparsers `sub`."""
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
    p.add_argument("--strict", action="store_true",
                   help="exit 4 when the fit misses an acceptance target")
    p.add_argument("--out", metavar="DIR", help="write DIR/fit.json (and the report)")
    add_scale_options(p)  # --workers/--scheduler: where the starts of --starts N run
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_fit)

    p = sub.add_parser("study", help="leave-one-trial-out, particulars sensitivity or "
                                     "bootstrap of a fit")
    ssub = p.add_subparsers(dest="study", parser_class=parser_class)
    ssub.required = True
    for name, text in (("loo", "refit without each trial and predict it (DIR/loo.json)"),
                       ("particulars", ("refit with particulars scaled by 1 -/+ STEP %% "
                                        "(DIR/particulars.json)")),
                       ("bootstrap", "refit resampled or re-noised tables "
                                     "(DIR/bootstrap.json)")):
        q = ssub.add_parser(name, help=text)
        add_fit_options(q)
        if name == "particulars":
            q.add_argument("--vary", required=True, metavar="NAME,...",
                           help="particulars of the trial file, e.g. Lpp_m,displacement_t")
            q.add_argument("--step", default="10", metavar="PCT", help="percent (default 10)")
        if name == "bootstrap":
            q.add_argument("--replicates", required=True, type=_count("--replicates", 2),
                           metavar="N", help="replicate tables (at least 2)")
            q.add_argument("--mode", choices=MODES, default="resample",
                           help="resample the trials, or re-noise the fitted values "
                                "(default resample)")
            if "--seed" not in q._option_string_actions:  # unless the fit options have it
                q.add_argument("--seed", type=_count("--seed", 0), default=0, metavar="S",
                               help="seed of the replicates' random streams (default 0)")
        q.add_argument("--out", required=True, metavar="DIR",
                       help="write the study into DIR (a fit directory: its report gains it)")
        add_scale_options(q)
        q.add_argument("--json", action="store_true")
        q.set_defaults(func=cmd_study)

    p = sub.add_parser("report", help="rebuild DIR/report.html and DIR/figures from DIR/fit.json")
    p.add_argument("dir")
    add_scale_options(p, parallel=False)
    p.set_defaults(func=cmd_report)



def cmd_fit(args):
    command = _command(args)
    t0 = time.perf_counter()
    if args.out:  # before any work: DIR may be created, its parents must exist
        check_output_dir(args.out, "--out")
    options = fit_options(args)
    with reporting("fit", quiet=args.quiet) as rep, _starts_cluster(args) as cluster:
        try:
            result = fit(args.trialset, quiet=False, cluster=cluster, **options)
        except SolveError as exc:
            if args.out:
                _write_failure(args, exc)
            raise
        result.command = command
        if result.solver.fallback:  # once, whatever the output: the solver is not the usual one
            print(f"shipident: note: {result.solver.fallback}", file=sys.stderr)
        written = ()
        if args.out:
            rep.stage("report (fit.json, figures, report.html)")
            # fit.json, then the figures, report.html last (shipident.fitdir: the write order)
            path, report, notes = write_fit_dir(result.to_json(), args.out)
            for note in notes:
                print(f"shipident: note: {note}", file=sys.stderr)
            written = (path, report)
    if args.json:
        emit_json(result.to_json())
    else:
        for path in written:
            print(f"wrote {path}")
        _print_fit(result, time.perf_counter() - t0)
    if not result.verification["ok"]:
        raise VerificationError(
            f"the fit converged but its re-simulation disagrees with the NLP (max relative "
            f"difference {result.verification['max_rel_diff']:.3g}); it is unverified"
            + (f"; {os.path.join(args.out, 'fit.json')} records success: false"
               if args.out else ""))
    if not args.json:
        print(verdict_line(result.acceptance))  # the verdict: the last line on stdout
    if args.strict and not result.acceptance["met"]:
        raise AcceptanceError("--strict: the fit missed its acceptance: " + "; ".join(
            m["text"] for m in result.acceptance["missed"]))
    return 0


def _starts_cluster(args):
    """Where the fit's starts run: the cluster of --workers/--scheduler (a local one of a
    worker per core by default), or this process for a single start or a single local
    worker (the same result, without a cluster's start-up)."""
    from .parallel import Cluster, default_workers

    if args.starts == 1 or (not args.scheduler and (args.workers or default_workers()) == 1):
        return Cluster()
    return cluster_from_args(args)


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


def _print_fit(result, wall_s):
    s = result.solver
    print(f"fit of {result.trialset} ({result.ship}): {s.status}, {s.iterations} "
          f"iterations, {wall_s:.1f} s wall time (fit {result.wall_s:.1f} s, of which the "
          f"solver {s.wall_s:.1f} s); chi2 = {result.chi2:.4g}, effective dof = "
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
    me = result.model_error or {}
    parts = [f"{fam} {_model_error_text(d)} ({d['method']}, {d['n_values']} values)"
             for fam, d in me.items() if d.get("std") is not None]
    if parts:
        print("model error (restricted likelihood; acceptance uses the measurement sigma "
              "alone): " + "; ".join(parts)
              + (f"; chi2 with it {result.chi2_total:.4g}" if result.chi2_total is not None
                 else ""))
    for note in result.notes:
        print(f"note: {note}")


def _model_error_text(d):
    """The estimate and, where the record has it, the predictive std the bands use."""
    def fmt(x):
        return f"{100 * x:.3g} %" if d["unit"] == "rel" else f"{x:.3g} deg"
    pred = d.get("std_predictive")
    return fmt(d["std"]) + (f" (predictive {fmt(pred)})" if pred is not None else "")


def _run_study(args, options, rep):
    """The study's record and the names of its failed fits."""
    if args.study == "particulars":
        try:
            step = float(args.step)
        except ValueError:
            raise UserError(f"--step: {args.step!r} is not a number") from None
        if not (math.isfinite(step) and 0 < step < 100):
            raise UserError(f"--step: {args.step!r} must be a percentage in (0, 100)")
    rep.stage("setup (the ship, its compiled code)")
    ts = load_trialset(args.trialset)
    with cluster_from_args(args) as cluster:
        # started by the study's first fits, after its own checks of the input; the ship is
        # built (its code compiled) here first, then by every worker
        cluster.prepare(warm_ship, os.path.abspath(ts.file), ts.fit_case(options["case"]),
                        here=True)
        if args.study == "loo":
            study = leave_one_out(args.trialset, progress=rep.notice, cluster=cluster,
                                  **options)
            failed = study["summary"]["failed_refits"]
        elif args.study == "bootstrap":
            # --seed seeds the replicates' streams here (the starts' draws follow from it)
            study = bootstrap(args.trialset, args.replicates, args.mode, args.seed or 0,
                              progress=rep.notice, cluster=cluster,
                              **{k: v for k, v in options.items() if k != "seed"})
            failed = [f"replicate {k}" for k in study["summary"]["failed"]]
        else:
            study = particulars_sensitivity(args.trialset, _names(args.vary), step, args.out,
                                            progress=rep.notice, cluster=cluster, **options)
            failed = [f"{r['particular'] or 'nominal'} x{r['factor']:.3g}"
                      for r in study["runs"] if not r.get("success")]
        study.update(cluster.info())
    return study, failed


def cmd_study(args):
    """Leave-one-trial-out, particulars sensitivity or bootstrap; writes DIR/loo.json,
    DIR/particulars.json or DIR/bootstrap.json and rebuilds DIR/report.html when
    DIR/fit.json is there. Exit 2 when a fit failed (the record says which), after writing
    the record."""
    check_output_dir(args.out, "--out")  # before any work: DIR may be created, not its parents
    options = fit_options(args)
    with reporting(f"study {args.study}", quiet=args.quiet) as rep:
        study, failed = _run_study(args, options, rep)
        study["command"] = _command(args)
        path = write_study(study, args.out)
        if os.path.exists(os.path.join(args.out, "fit.json")):
            rep.stage("report")
            try:
                write_report(load_fit(args.out), args.out)
            except UserError:
                pass  # a failed fit.json: the study stands on its own; `report` says why
    if args.json:
        emit_json(study)
    else:
        _print_study(args, study, path)
    if failed:
        raise SolveError(f"{len(failed)} fit(s) of the study did not succeed: "
                         f"{', '.join(failed)} (recorded in {path})")
    return 0


def _print_study(args, study, path):
    print(f"wrote {path}")
    if args.study == "loo":
        s = study["summary"]
        print(f"leave-one-out over {s['trials']} trials: {s['values']} values predicted, "
              f"rms z {_fmt(s['rms_z'], 3)}, max |z| {_fmt(s['max_abs_z'], 3)}, "
              f"{s['beyond']} beyond {s['z_fail']:g} sigma")
        for key, what in (("coverage", "total sigma (parameters and model error)"),
                          ("coverage_parameters", "the parameters' band alone")):
            c = s.get(key) or {}
            if c.get("n"):
                print(f"coverage with {what}: {100 * c['within_1sigma']:.0f} % within 1 "
                      f"sigma, {100 * c['within_2sigma']:.0f} % within 2 sigma (n = {c['n']})")
    elif args.study == "bootstrap":
        rows = [{"parameter": n, "nominal": _fmt(d["nominal"], 5), "mean": _fmt(d["mean"], 5),
                 "std": _fmt(d["std"], 3), "p05": _fmt(d["p05"], 5), "p95": _fmt(d["p95"], 5)}
                for n, d in study["parameters"].items()]
        _table(rows, ["parameter", "nominal", "mean", "std", "p05", "p95"])
        s = study["summary"]
        print(f"bootstrap ({study['mode']}, seed {study['seed']}): {s['succeeded']} of "
              f"{s['requested']} replicates refitted")
    else:
        step = study["step_pct"]
        rows = [{"particular": c["particular"], "parameter": c["parameter"],
                 "nominal": _fmt(c["nominal"], 4),
                 f"-{step:g} %": _pct(c["minus_rel"]), f"+{step:g} %": _pct(c["plus_rel"]),
                 "+step / std": _fmt(c["plus_sigmas"], 3)} for c in study["changes"]]
        _table(rows, ["particular", "parameter", "nominal", f"-{step:g} %", f"+{step:g} %",
                      "+step / std"])


def cmd_compare(args):

    ts = load_trialset(args.trialset)
    check_ship(ts)
    predictor = acceptance = None
    if args.fit:
        rec = load_fit(args.fit)
        predictor = predictor_for(rec, ts, samples=args.samples)
        acceptance = rec.get("acceptance") or judge(rec)
    ships = {}

    def ship_for_case(case):
        if case not in ships:
            ships[case] = ship_for(ts, case)
        return ships[case]

    records, failed = compare_trialset(ts, ship_for_case, predictor)
    if acceptance is not None:  # the fit's verdict travels with every number
        records = [{**r, "acceptance": acceptance} for r in records]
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
                         "sigma": _fmt(r.get("sigma"), 3),
                         "model": _fmt(r["model"], 5), "std": _fmt(r["model_std"], 3),
                         "std_par": _fmt(r["model_std_parameters"], 3),
                         "std_model": _fmt(r["model_std_model"], 3),
                         "difference": _fmt(r["difference"], 4),
                         "z": None if r["z"] is None else f"{r['z']:+.2f}",
                         "ratio": None if ratio is None else f"{ratio:.3f}",
                         "error": r.get("error", "")})
        cols = ["trial"] + (["case"] if ts.cases else []) + [
            "quantity", "kind", "target", "sigma", "model"] + (
            ["std", "std_par", "std_model"] if args.fit else []) + [
            "difference", "z", "ratio", "error"]
        _table(rows, cols)
        notes = []
        for r in records:
            notes += [n for n in r.get("notes", []) if n not in notes]
        for note in notes:
            print(f"note: {note}")
        if acceptance is not None:
            print(verdict_line(acceptance))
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
    bands, nominal = model.bands(args.manoeuvre, cond, overrides, samples=args.samples)
    out = nominal.to_json()
    out["fit"] = rec["_path"]
    out["uncertainty"] = f"sampling ({args.samples} draws)" if args.samples else "linearised"
    out["metrics"] = bands
    out["acceptance"] = model.acceptance
    out["notes"] = list(nominal.notes)
    if args.json:
        emit_json(out)
        return 0
    print(f"{out['ship']}: {out['manoeuvre']} predicted with {rec['_path']} "
          f"({out['uncertainty']} 1-sigma: total = parameters (+) model error)")
    for name, b in bands.items():
        print(f"  {name:26s} {_band_text(b)}")
    for note in nominal.notes:
        print(f"  note: {note}")
    print(verdict_line(model.acceptance))  # the fit's verdict: the last line
    return 0


def _band_text(b):
    """'value +- total (parameters p, model m)' per element, percentiles with sampling."""
    def one(i):
        pick = (lambda k: b.get(k)[i]) if isinstance(b["value"], list) else b.get
        v, sd, sp, sm = (pick(k) for k in ("value", "std", "std_parameters", "std_model"))
        text = f"{v:.5g}"
        if sd is not None:
            text += (f" +- {sd:.3g} (parameters {sp:.2g}, model "
                     + ("unknown" if sm is None else f"{sm:.2g}") + ")")
        if b.get("p05") is not None and pick("p05") is not None:
            text += f" [5/50/95 %: {pick('p05'):.4g} / {pick('p50'):.4g} / {pick('p95'):.4g}]"
        return text

    if isinstance(b["value"], list):
        return "; ".join(one(i) for i in range(len(b["value"])))
    return one(None)


def cmd_report(args):
    check_output_dir(args.dir, "report", must_exist=True)  # before the report's simulations
    # a fit whose solver did not succeed is reported too: its report says so
    rec = load_fit(args.dir, require_success=False)
    # the old report and figures are being replaced; a study of another fit is left out of
    # the new report (which says so), and named here
    for path, other in foreign_files(args.dir, rec.get("fit_id"), report=False):
        print(f"shipident: note: {path} belongs to fit {other}, not to fit.json's "
              f"{rec.get('fit_id')}: left out of the report", file=sys.stderr)
    with reporting("report", quiet=args.quiet) as rep:
        rep.stage("report (runs, predictions, figures, report.html)")
        path = write_report(rec, args.dir)
    print(f"wrote {path}")
    return 0
