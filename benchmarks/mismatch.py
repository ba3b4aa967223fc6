"""Mismatch benchmark (issue 15): honest uncertainty when the fitted model is not the ship.

The "ship" is KVLCC2 L7 whose propeller wake in manoeuvring follows the older Kijima-type form
w_P = w_P0 exp(-4 beta_P^2) (OlderWake below) instead of the MMG standard's, which the fitted
model has; optionally (--c-d) a cross-flow drag of the hull sections is added
(CrossflowDrag), a force the MMG polynomial does not have. No value of the fitted parameters
reproduces the truth. Its trial table is four standard manoeuvres (turns to both sides at 35
deg, 10/10 and 20/20 zig-zags) with Gaussian noise, fitted by the MMG standard model with three
free sets: four hull derivatives, those with the cubic yaw term and the sway added mass (both
miss their acceptance), and the four with the two wake-change coefficients C_2 (meets it).
Ten held-out manoeuvres are predicted with each fit and compared with the noise-free truth,
over 20 noise seeds.

    python benchmarks/mismatch.py [--seeds 20] [--c-d 0] [--wake older|mmg] [--json]

Prints, per free set, the fits' chi-square per dof and acceptance, their model error (the
point estimate and the predictive one the bands use), the coverage at 1 and 2 sigma of the
parameter-only band (std_parameters) and of the total band (std, with the model error), per
quantity the mean total sigma against the RMS prediction error, and where the total band
misses: per held-out manoeuvre, and in the fits whose residuals show no model error against
the others.
"""

import argparse
import json
import statistics
import sys
import tempfile
import time

import casadi as ca
import numpy as np

from shipident.errors import ShipidentError
from shipident.identification import modelerror
from shipident.identification.fitting import fit
from shipident.models.mmg import MmgPropeller
from shipident.models.ship import Component, Ship
from shipident.predict import FittedModel
from shipident.ships import load_ship
from shipident.simulation import simulate
from shipident.synth import synth_trialset, write_synth

#: the cross-flow drag coefficient of the truth (assumed: a fraction of the 0.5-1 of a
#: bluff hull section, Hooft 1994, Ocean Eng. 21:329, so that the mismatch is of the size
#: sea trials show, a few per cent of the turning distances)
C_CROSSFLOW = 0.0
#: the fitted table: four standard manoeuvres (IMO MSC.137(76) turn, 10/10 and 20/20 zig-zags)
FITTED = ["turn:35", "turn:-35", "zigzag:10/10", "zigzag:20/20"]
QUANTITIES = ["advance_m", "transfer_m", "tactical_diameter_m", "turning_diameter_m",
              "overshoot_deg"]
#: the table's noise (registry units): about 1 % of KVLCC2 L7's turning distances (7 m ship),
#: 0.3 deg on overshoots (assumed: a careful model test)
NOISE = {"advance_m": 0.2, "transfer_m": 0.1, "tactical_diameter_m": 0.2,
         "turning_diameter_m": 0.2, "overshoot_deg": 0.3}
#: ten held-out manoeuvres: other steering angles and zig-zag pairs, the other side
HELD_OUT = ["turn:15", "turn:20", "turn:-25", "turn:30", "zigzag:5/5", "zigzag:15/15",
            "zigzag:25/25", "zigzag:10/5", "zigzag:20/10", "zigzag:15/15,first=port"]
#: the two free sets: four hull derivatives (misses its acceptance), and those with the
#: cubic yaw term and the sway added mass (meets it)
FREE_SETS = {"four": ["Y_v", "Y_r", "N_v", "N_r"],
             "six": ["Y_v", "Y_r", "N_v", "N_r", "N_rrr", "m_y"],
             "wake": ["Y_v", "Y_r", "N_v", "N_r", "C_2_plus", "C_2_minus"]}


class CrossflowDrag(Component):
    """A lateral force the MMG hull polynomial does not have: the cross-flow drag of the hull
    sections, Y = -(rho/2) C_D d int |v + x r| (v + x r) dx, N = -(rho/2) C_D d int x |v + x r|
    (v + x r) dx over -L/2..L/2 (Hooft 1994, Ocean Eng. 21:329, the cross-flow concept; the
    project's seed-002 hull uses it too), by 8-point Gauss-Legendre, |w| smoothed as
    sqrt(w^2 + eps^2) with eps = 1e-3 m/s."""

    name = "crossflow_drag"
    requires = ()

    def __init__(self, c_d):
        self.c_d = float(c_d)

    def forces(self, ctx):
        c = ctx.const
        L, d, rho = c["L"], c["d"], c["rho"]
        v, r = ctx.vars["v_r"], ctx.x["r"]
        t, wt = np.polynomial.legendre.leggauss(8)
        Y = N = 0
        for ti, wi in zip(t, wt):
            x = 0.5 * L * ti
            w = v + x * r
            f = -0.5 * rho * self.c_d * d * w * ca.sqrt(w ** 2 + 1e-6) * 0.5 * L * wi
            Y, N = Y + f, N + x * f
        return 0, Y, N


class OlderWake(MmgPropeller):
    """The propeller with the older Kijima-type wake in manoeuvring, w_P = w_P0 exp(-4 beta_P^2)
    (the form shipmmg 0.0.11 uses; docs/benchmarks.md), instead of the MMG standard's
    (1 - w_P) / (1 - w_P0) = 1 + (1 - exp(-C_1 |beta_P|)) (C_2 - 1) (Yasukawa & Yoshimura
    2015): in a turn the wake fraction falls, which raises the rudder inflow."""

    def forces(self, ctx):
        p, c, v = ctx.p, ctx.const, ctx.vars
        n = v.get("n", ctx.u["n_cmd"])
        D, rho = p["D_P"], c["rho"]
        beta_P = v["beta"] - p["x_P"] * v["r_nd"]
        one_minus_w = 1 - p["w_P0"] * ca.exp(-4 * beta_P ** 2)
        u_P = v["u_r"] * one_minus_w
        n_abs = ca.sqrt(n**2 + c["n_eps"] ** 2)
        uP_abs = ca.sqrt(u_P**2 + c["U_eps"] ** 2)
        thrust = rho * D**4 * (p["k_0"] * n * n_abs + p["k_1"] * n_abs * u_P / D
                               + p["k_2"] * u_P * uP_abs / D**2)
        J_P = u_P / (n_abs * D)
        K_T = thrust / (rho * D**4 * (n**2 + c["n_eps"] ** 2))
        X_P = (1 - p["t_P"]) * thrust
        ctx.publish(n=n, beta_P=beta_P, w_P=1 - one_minus_w, u_P=u_P, J_P=J_P, K_T=K_T,
                    thrust=thrust, X_P=X_P)
        return X_P, 0, 0


def truth_ship(c_d=C_CROSSFLOW, wake=False):
    """KVLCC2 L7 with the cross-flow drag added to its MMG components (and with wake=True the
    older wake formula)."""
    base = load_ship("kvlcc2_l7")
    comps = [OlderWake() if wake and isinstance(cp, MmgPropeller) else cp
             for cp in base.components]
    return Ship.build(name=base.name, case=base.case, title=base.title + " + cross-flow drag",
                      particulars=base.particulars, params=base.params,
                      components=comps + ([CrossflowDrag(c_d)] if c_d else []),
                      const=base.const, U_service=base.U_service, delta_max=base.delta_max,
                      rudder_rate_default=base.rudder_rate_default,
                      has_astern=base.has_astern, citations=base.citations,
                      operation=base.operation)


def _values(metrics, quantity):
    v = metrics.get(quantity)
    if v is None:
        return []
    return list(v) if isinstance(v, list) else [v]


def run(seeds, c_d=C_CROSSFLOW, wake=True, free_sets=None, quiet=True):
    """The benchmark's rows and per-fit records (see the module docstring)."""
    truth = truth_ship(c_d, wake)
    true = {spec: simulate(truth, spec).metrics for spec in HELD_OUT}
    free_sets = free_sets or FREE_SETS
    tmp = tempfile.mkdtemp(prefix="shipident-mismatch-")
    fits, rows = [], []
    for seed in range(seeds):
        doc = synth_trialset("kvlcc2_l7", FITTED, quantities=QUANTITIES, noise=NOISE,
                             seed=seed, ship=truth)
        path = write_synth(doc, f"{tmp}/mismatch{seed}.yaml")
        for label, free in free_sets.items():
            t0 = time.perf_counter()
            try:
                res = fit(path, free=free, kinds=["simulation"])
            except ShipidentError as exc:
                fits.append({"set": label, "seed": seed, "error": str(exc)})
                continue
            rec = res.to_json()
            fits.append({"set": label, "seed": seed, "success": res.success,
                         "chi2_per_dof": res.chi2 / res.dof_effective,
                         "met": rec["acceptance"]["met"],
                         "model_error": {f: d["std"] for f, d in rec["model_error"].items()
                                         if d["std"] is not None},
                         "model_error_predictive": {
                             f: d["std_predictive"] for f, d in rec["model_error"].items()
                             if d.get("std_predictive") is not None},
                         "wall_s": time.perf_counter() - t0})
            if not quiet:
                f = fits[-1]
                print(f"seed {seed} {label}: chi2/dof {f['chi2_per_dof']:.2f} met {f['met']} "
                      f"model error {f['model_error']}", file=sys.stderr)
            model = FittedModel(rec)
            for spec in HELD_OUT:
                bands, _ = model.bands(spec)
                for q in QUANTITIES:
                    if q not in bands:
                        continue
                    b = bands[q]
                    keys = ("value", "std", "std_parameters", "std_model")
                    cols = [b[k] if isinstance(b[k], list) else [b[k]] for k in keys]
                    for i, (v, sd, sp, sm) in enumerate(zip(*cols)):
                        t = _values(true[spec], q)
                        if i >= len(t):
                            continue
                        rows.append({"set": label, "seed": seed, "spec": spec, "quantity": q,
                                     "index": i + 1, "truth": t[i], "predicted": v, "std": sd,
                                     "std_parameters": sp, "std_model": sm})
    return fits, rows


def summarise(fits, rows, label):
    """Coverage at 1 and 2 sigma of both bands, mean total sigma and RMS error of a set."""
    rs = [r for r in rows if r["set"] == label]
    fs = [f for f in fits if f["set"] == label and "error" not in f]
    err = np.array([r["predicted"] - r["truth"] for r in rs])
    sd = np.array([r["std"] for r in rs])
    sp = np.array([r["std_parameters"] for r in rs])
    # a relative measure of the band: RMS error and mean sigma within each quantity family
    # in its own unit would mix metres and degrees, so both are reported per family too
    out = {"fits": len(fs), "failed_fits": sum(1 for f in fits if f["set"] == label) - len(fs),
           "values": len(rs),
           "chi2_per_dof_median": statistics.median(f["chi2_per_dof"] for f in fs),
           "acceptance_met": sum(f["met"] for f in fs),
           "parameters": {"within_1sigma": float(np.mean(np.abs(err) <= sp)),
                          "within_2sigma": float(np.mean(np.abs(err) <= 2 * sp))},
           "total": {"within_1sigma": float(np.mean(np.abs(err) <= sd)),
                     "within_2sigma": float(np.mean(np.abs(err) <= 2 * sd))}}
    fam = {}
    for q in sorted({r["quantity"] for r in rs}):
        m = np.array([r["quantity"] == q for r in rs])
        fam[q] = {"rms_error": float(np.sqrt(np.mean(err[m] ** 2))),
                  "mean_std": float(np.mean(sd[m])),
                  "mean_std_parameters": float(np.mean(sp[m]))}
        fam[q]["width_ratio"] = fam[q]["mean_std"] / fam[q]["rms_error"]
    out["per_quantity"] = fam
    out["width_ratio_max"] = max(d["width_ratio"] for d in fam.values())
    for key in ("model_error", "model_error_predictive"):
        me = {}
        for f in fs:
            for k, v in f[key].items():
                me.setdefault(k, []).append(v)
        out[key + "_median"] = {k: statistics.median(v) for k, v in me.items()}
    out["misses"] = misses(fs, rs)
    return out


def misses(fits, rows):
    """Where the total band misses (the truth beyond 2 sigma): its coverage within 2 sigma per
    held-out manoeuvre, and split by whether the fit's point estimate of the model error is
    zero in every family (the residuals show none) or not."""
    def within(rs):
        return float(np.mean([abs(r["predicted"] - r["truth"]) <= 2 * r["std"] for r in rs]))

    zero = {f["seed"] for f in fits if not any(f["model_error"].values())}
    out = {"by_manoeuvre": {s: within([r for r in rows if r["spec"] == s]) for s in HELD_OUT
                            if any(r["spec"] == s for r in rows)}}
    for label, sel in (("point_model_error_zero", True), ("point_model_error_positive", False)):
        rs = [r for r in rows if (r["seed"] in zero) == sel]
        out[label] = {"fits": len({r["seed"] for r in rs}), "values": len(rs),
                      "within_2sigma": within(rs) if rs else None,
                      "by_quantity": {q: within([r for r in rs if r["quantity"] == q])
                                      for q in QUANTITIES if any(r["quantity"] == q
                                                                 for r in rs)}}
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--c-d", type=float, default=C_CROSSFLOW, dest="c_d",
                    help="the truth's cross-flow drag coefficient (0: none)")
    ap.add_argument("--wake", choices=("older", "mmg"), default="older",
                    help="the truth's wake in manoeuvring (default the older form)")
    ap.add_argument("--sets", default="four,wake", metavar="NAME,...",
                    help=f"free sets of {', '.join(FREE_SETS)} (default four,wake)")
    ap.add_argument("--lr-keep", type=float, default=None, dest="lr_keep",
                    help="the model error's gate (default modelerror.LR_KEEP), for a study of it")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--verbose", action="store_true")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    sets = {k: FREE_SETS[k] for k in args.sets.split(",")}
    if args.lr_keep is not None:
        modelerror.LR_KEEP = args.lr_keep
    fits, rows = run(args.seeds, args.c_d, args.wake == "older", sets, quiet=not args.verbose)
    report = {"seeds": args.seeds, "c_crossflow": args.c_d, "wake": args.wake,
              "lr_keep": modelerror.LR_KEEP,
              "fitted": FITTED, "held_out": HELD_OUT, "free_sets": sets,
              "sets": {label: summarise(fits, rows, label) for label in sets},
              "wall_s": time.perf_counter() - t0}
    if args.json:
        json.dump(report, sys.stdout, indent=2)
        print()
        return 0
    print(f"KVLCC2 L7 with the {args.wake} wake and cross-flow drag C_D {args.c_d:g} "
          "(not in the fitted MMG model); "
          f"fitted {', '.join(FITTED)}; {len(HELD_OUT)} held-out manoeuvres; "
          f"{args.seeds} noise seeds; {report['wall_s']:.0f} s")
    for label, s in report["sets"].items():
        print(f"free set {label} ({', '.join(sets[label])}): {s['fits']} fits "
              f"({s['failed_fits']} failed), median chi2/dof {s['chi2_per_dof_median']:.2f}, "
              f"acceptance met in {s['acceptance_met']} of {s['fits']}; model error (median) "
              + ", ".join(f"{k} {v:.3g}" for k, v in s["model_error_median"].items())
              + "; predictive (median) "
              + ", ".join(f"{k} {v:.3g}" for k, v in s["model_error_predictive_median"].items()))
        for band in ("parameters", "total"):
            c = s[band]
            print(f"  {band:10s} band: {100 * c['within_1sigma']:5.1f} % within 1 sigma, "
                  f"{100 * c['within_2sigma']:5.1f} % within 2 sigma ({s['values']} values)")
        for q, d in s["per_quantity"].items():
            print(f"  {q:22s} RMS error {d['rms_error']:.3g}, mean total sigma "
                  f"{d['mean_std']:.3g} (ratio {d['width_ratio']:.2f}), mean parameter sigma "
                  f"{d['mean_std_parameters']:.3g}")
        m = s["misses"]
        print("  total band within 2 sigma per held-out manoeuvre: "
              + ", ".join(f"{k} {100 * v:.0f} %" for k, v in m["by_manoeuvre"].items()))
        for key, what in (("point_model_error_zero", "no model error in the residuals"),
                          ("point_model_error_positive", "a model error in the residuals")):
            d = m[key]
            if d["values"]:
                print(f"  fits with {what} ({d['fits']}): {100 * d['within_2sigma']:.1f} % "
                      "within 2 sigma; " + ", ".join(f"{q} {100 * v:.0f} %"
                                                     for q, v in d["by_quantity"].items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
