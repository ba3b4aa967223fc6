"""Simulation benchmark: shipident against the peer package shipmmg (PyPI, MIT) on the KVLCC2
L7 35-degree turn and 20/20 zig-zag with the same parameters, in the same run and interleaved;
then a batch of 1000 turning circles over a grid of rudder angles and approach speeds; then the
README's main job (`shipident fit herso1 --case 1`) cold (an empty compiled-code cache) and
warm.

    python benchmarks/simulate.py [--json] [--repeat N] [--batch N] [--no-main-job]

Prints wall times (median of N repeats), the speed-up, each manoeuvre's largest metric error
against RK4 at 160 steps per L/U (the converged reference of tests/test_regression.py), the
metric differences from shipmmg with their causes, the batch's wall time per manoeuvre beyond
its set-up (the worker pool started and its first runs collected) on two worker processes and
in one, and the machine's load average. Needs
`pip install '.[bench]'` for shipmmg.
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import pandas as pd

from shipident import simulation
from shipident.manoeuvres import compute_metrics, parse_spec
from shipident.ships import load_ship
from shipident.simulation import prepare, run_setup, simulate, simulate_many

DEG = math.pi / 180

# Why the two implementations differ (shipmmg 0.0.11 mmg_3dof.simulate against Yasukawa &
# Yoshimura 2015). Printed beside any metric difference above 1 %.
CAUSES = [
    "integration: at solve_ivp's default rtol 1e-3 shipmmg's 35-degree tactical diameter is 3.3 % "
    "below its own converged value, so the turn is run at rtol 1e-6 (PEER_RTOL); its zig-zag "
    "cannot be: zigzag_test_mmg_3dof passes no tolerance to the integrator (a TODO in its code) "
    "and switches the rudder at the first output sample past the threshold (every 0.05 s here), "
    "so its execute times and overshoots carry that error",
    "wake at the propeller: shipmmg uses w_P = w_P0 exp(-4 beta_P^2) (an older Kijima-type "
    "form) instead of the standard's (1 - w_P)/(1 - w_P0) = 1 + (1 - exp(-C_1 |beta_P|))(C_2 - 1) "
    "with C_1 = 2, C_2 = 1.6 / 1.1; in the steady 35-degree turn shipmmg's wake fraction is 0.03 "
    "against the standard's 0.12, which raises thrust and the rudder inflow u_R",
    "drift angle: shipmmg takes U and beta from v - x_G r (a velocity at the centre of gravity) "
    "while the hull forces of the standard use the midship sway velocity v_m (beta 0.371 against "
    "0.342 rad at the same state)",
]


def _kvlcc2_l7_shipmmg(ship):
    """shipmmg's parameter objects filled from shipident's kvlcc2_l7 parameter set."""
    from shipmmg.mmg_3dof import (  # optional (the bench extra): only when it runs
        Mmg3DofBasicParams,
        Mmg3DofManeuveringParams,
    )

    P = {p.name: p.value for p in ship.params}
    L, d, rho = ship.L, ship.particulars["T_m"], ship.rho
    m = ship.mass
    nd2, nd4 = 0.5 * rho * L**2 * d, 0.5 * rho * L**4 * d
    basic = Mmg3DofBasicParams(
        L_pp=L, B=ship.particulars["B_m"], d=d, x_G=P["x_G"], D_p=P["D_P"], m=m,
        I_zG=P["I_zG"] if "I_zG" in P else m * (0.25 * L) ** 2, A_R=P["A_R"], η=P["eta"],
        m_x=P["m_x"] * nd2, m_y=P["m_y"] * nd2, J_z=P["J_z"] * nd4, f_α=P["f_alpha"],
        ϵ=P["epsilon"], t_R=P["t_R"], x_R=P["x_R"] * L, a_H=P["a_H"], x_H=P["x_H"] * L,
        γ_R_minus=P["gamma_R_minus"], γ_R_plus=P["gamma_R_plus"], l_R=P["l_R"],
        κ=P["kappa"], t_P=P["t_P"], w_P0=P["w_P0"], x_P=P["x_P"])
    man = Mmg3DofManeuveringParams(
        k_0=P["k_0"], k_1=P["k_1"], k_2=P["k_2"], R_0_dash=P["R_0"], X_vv_dash=P["X_vv"],
        X_vr_dash=P["X_vr"], X_rr_dash=P["X_rr"], X_vvvv_dash=P["X_vvvv"], Y_v_dash=P["Y_v"],
        Y_r_dash=P["Y_r"], Y_vvv_dash=P["Y_vvv"], Y_vvr_dash=P["Y_vvr"], Y_vrr_dash=P["Y_vrr"],
        Y_rrr_dash=P["Y_rrr"], N_v_dash=P["N_v"], N_r_dash=P["N_r"], N_vvv_dash=P["N_vvv"],
        N_vvr_dash=P["N_vvr"], N_vrr_dash=P["N_vrr"], N_rrr_dash=P["N_rrr"])
    return basic, man


#: shipmmg's integration tolerance. Its default (solve_ivp RK45, rtol 1e-3) is loose: the 35 deg
#: tactical diameter then differs by 3.3 % from its own converged value (rtol 1e-8), more
#: than the model differences. 1e-6 converges its metrics to about 1e-5, comparable to
#: shipident's fixed-step RK4 (3e-4 against 160 steps per L/U).
PEER_RTOL, PEER_ATOL = 1e-6, 1e-9


def _shipmmg_run(ship, spec_text, u0, n, rate, t_end, dt):
    """The same manoeuvre in shipmmg; returns a trajectory frame in shipident's columns."""
    from shipmmg.mmg_3dof import (  # optional (the bench extra): only when it runs
        simulate_mmg_3dof,
        zigzag_test_mmg_3dof,
    )

    basic, man = _kvlcc2_l7_shipmmg(ship)
    spec = parse_spec(spec_text)
    t = np.arange(0.0, t_end, dt)
    nps = np.full(len(t), n)
    if spec.kind == "turn":
        delta = np.clip(rate * t, 0, spec.delta_deg * DEG)  # same steering rate as shipident
        sol = simulate_mmg_3dof(basic, man, list(t), list(delta), list(nps), u0=u0, ρ=ship.rho,
                                rtol=PEER_RTOL, atol=PEER_ATOL)
        y = sol.sol(t)
        u, v, r, x, yy, psi, dl = y[0], y[1], y[2], y[3], y[4], y[5], y[6]
    else:
        out = zigzag_test_mmg_3dof(basic, man, spec.delta_deg * DEG, spec.psi_deg * DEG,
                                   list(t), list(nps), δ_rad_rate=rate, u0=u0, ρ=ship.rho,
                                   rtol=PEER_RTOL, atol=PEER_ATOL)
        dl, u, v, r, x, yy, psi = (np.asarray(a) for a in out)
    return pd.DataFrame({"t": t, "u": u, "v": v, "r": r, "x0": x, "y0": yy, "psi": psi,
                         "delta": dl, "U": np.hypot(u, v), "event": ""})


def _median_time(fn, repeat):
    times = []
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def _interleaved(fns, repeat, inner=(1,)):
    """Median wall and CPU times (s) of each function, the functions called in turn `repeat`
    times, each turn `inner[k]` calls of function k (its median counted: a run of 1 ms is at
    the mercy of one time slice of a loaded machine, a run of 100 ms is not), and the outputs
    of the last turn (None for a function that raises ImportError: shipmmg absent). The CPU
    time (this process's) is what a loaded machine distorts least: preemption does not count."""
    inner = list(inner) + [1] * (len(fns) - len(inner))
    wall, cpu = [[] for _ in fns], [[] for _ in fns]
    outs = [None] * len(fns)
    live = [True] * len(fns)
    for _ in range(repeat):
        for k, fn in enumerate(fns):
            if not live[k]:
                continue
            w, c = [], []
            for _ in range(inner[k]):
                t0, c0 = time.perf_counter(), time.process_time()
                try:
                    outs[k] = fn()
                except ImportError:
                    live[k] = False
                    break
                w.append(time.perf_counter() - t0)
                c.append(time.process_time() - c0)
            if w:
                wall[k].append(statistics.median(w))
                cpu[k].append(statistics.median(c))
    med = [statistics.median(t) if t else None for t in wall]
    return med, [statistics.median(t) if t else None for t in cpu], outs


def _reference(ship, spec, u0, n, steps=160):
    """The run by RK4 at `steps` per L/U: the converged reference."""
    old = simulation.STEPS_PER_LENGTH
    try:
        simulation.STEPS_PER_LENGTH = steps
        return run_setup(prepare(ship, spec, u0=u0, rps=n), "rk4")
    finally:
        simulation.STEPS_PER_LENGTH = old


def _worst_error(metrics, ref):
    worst = 0.0
    for name, value in ref.items():
        a = np.atleast_1d(metrics[name]).astype(float)
        b = np.atleast_1d(value).astype(float)
        worst = max(worst, float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-9))))
    return worst


def _main_job(cache, src=None):
    """Wall time (s) of the README's main job in a child process with SHIPIDENT_CACHE=cache
    (and PYTHONPATH=src: another source tree's shipident, if given)."""
    with tempfile.TemporaryDirectory() as out:
        env = dict(os.environ, SHIPIDENT_CACHE=cache)
        if src:
            env["PYTHONPATH"] = src
        t0, c0 = time.perf_counter(), os.times()
        proc = subprocess.run([sys.executable, "-m", "shipident", "fit", "herso1", "--case", "1",
                               "--out", os.path.join(out, "fit")],
                              capture_output=True, text=True, env=env)
        wall, c1 = time.perf_counter() - t0, os.times()
    if proc.returncode != 0:
        raise RuntimeError(f"main job failed: {proc.stderr.strip()[-300:]}")
    # the child's CPU time and its children's (gcc, the libraries' load tests)
    return wall, (c1.children_user + c1.children_system) - (c0.children_user + c0.children_system)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--batch", type=int, default=1000)
    ap.add_argument("--no-main-job", dest="main_job", action="store_false",
                    help="skip timing the README's main job cold and warm")
    ap.add_argument("--baseline-src", metavar="DIR",
                    help="also time the main job with the shipident package found in DIR "
                         "(PYTHONPATH), e.g. an older checkout's import tree")
    args = ap.parse_args(argv)

    ship = load_ship("kvlcc2_l7")
    u0 = ship.U_service
    n = ship.self_propulsion_rps(u0)
    rate = ship.rudder_rate_default
    report = {"ship": ship.name, "u0_m_s": u0, "rps": n, "rudder_rate_deg_s": rate / DEG,
              "manoeuvres": [], "causes": CAUSES}
    for spec in ("turn:35", "zigzag:20/20"):
        simulate(ship, spec, u0=u0, rps=n)  # warm-up: builds and caches the integrator
        res = simulate(ship, spec, u0=u0, rps=n)
        t_end = float(res.trajectory["t"].iloc[-1])
        (t_ours, t_peer), (c_ours, c_peer), (res, traj) = _interleaved(
            [lambda spec=spec: simulate(ship, spec, u0=u0, rps=n),
             lambda spec=spec, t_end=t_end: _shipmmg_run(ship, spec, u0, n, rate, t_end, 0.05)],
            args.repeat, inner=(20, 1))
        peer = compute_metrics(parse_spec(spec), traj, ship.L, u0) if traj is not None else {}
        diffs = {}
        for name, ours in res.metrics.items():
            if name in peer:
                a = np.atleast_1d(ours).astype(float)
                b = np.atleast_1d(peer[name]).astype(float)
                k = min(len(a), len(b))
                rel = np.abs(a[:k] - b[:k]) / np.maximum(np.abs(b[:k]), 1e-9)
                diffs[name] = {"shipident": ours, "shipmmg": peer[name],
                               "max_rel_diff": float(rel.max()) if k else None}
        error = _worst_error(res.metrics, _reference(ship, spec, u0, n).metrics)
        report["manoeuvres"].append({
            "spec": spec, "shipident_s": t_ours, "shipmmg_s": t_peer,
            "speedup": (t_peer / t_ours) if t_peer else None,
            "shipident_cpu_s": c_ours, "shipmmg_cpu_s": c_peer,
            "speedup_cpu": (c_peer / c_ours) if c_peer else None,
            "max_rel_error_vs_converged": error, "metrics": diffs})

    # Batch: a grid of rudder angles and approach speeds.
    k = int(round(math.sqrt(args.batch)))
    angles = np.linspace(10, 35, k)
    speeds = np.linspace(0.7, 1.3, int(math.ceil(args.batch / k))) * u0
    runs = [{"manoeuvre": f"turn:{a:.3f}", "u0": s} for a in angles for s in speeds][: args.batch]
    workers = min(2, os.cpu_count() or 1)
    simulate_many(ship, runs[:4])  # warm-up
    # the set-up of a batch: the worker pool started, two runs done and collected
    t_setup, _ = _median_time(lambda: simulate_many(ship, runs[:workers], processes=workers), 3)
    before = os.times()
    t_batch, df = _median_time(lambda: simulate_many(ship, runs, processes=workers), 1)
    after = os.times()
    cpu_batch = sum(getattr(after, f) - getattr(before, f)
                    for f in ("user", "system", "children_user", "children_system"))
    report["batch"] = {"runs": len(runs), "workers": workers, "wall_s": t_batch,
                       "setup_s": t_setup, "ms_per_manoeuvre": 1e3 * t_batch / len(runs),
                       "ms_per_manoeuvre_beyond_setup":
                           1e3 * (t_batch - t_setup) / (len(runs) - workers),
                       "cpu_ms_per_manoeuvre": 1e3 * cpu_batch / len(runs),
                       "failed": int((df["error"] != "").sum())}
    # the same batch in this process alone (no pool): its set-up is one run done and collected
    t_setup1, _ = _median_time(lambda: simulate_many(ship, runs[:1], processes=1), 3)
    before = os.times()
    t_batch1, df1 = _median_time(lambda: simulate_many(ship, runs, processes=1), 1)
    after = os.times()
    report["batch_1_worker"] = {
        "runs": len(runs), "workers": 1, "wall_s": t_batch1, "setup_s": t_setup1,
        "ms_per_manoeuvre": 1e3 * t_batch1 / len(runs),
        "ms_per_manoeuvre_beyond_setup": 1e3 * (t_batch1 - t_setup1) / (len(runs) - 1),
        "cpu_ms_per_manoeuvre": 1e3 * sum(getattr(after, f) - getattr(before, f)
                                          for f in ("user", "system")) / len(runs),
        "failed": int((df1["error"] != "").sum())}
    t_loop, _ = _median_time(
        lambda: [simulate(ship, r["manoeuvre"], u0=r["u0"]) for r in runs[:50]], 1)
    report["batch"]["single_loop_ms_per_manoeuvre"] = 1e3 * t_loop / 50
    if args.main_job:
        report["main_job"] = {"command": "shipident fit herso1 --case 1"}
        trees = [("shipident", None)] + ([("baseline", args.baseline_src)]
                                         if args.baseline_src else [])
        for label, src in trees:  # cold then warm, each tree with its own empty cache
            with tempfile.TemporaryDirectory() as cache:
                cold, cold_cpu = _main_job(cache, src)
                warm, warm_cpu = _main_job(cache, src)
            report["main_job"][label] = {"cold_s": cold, "warm_s": warm, "cold_cpu_s": cold_cpu,
                                         "warm_cpu_s": warm_cpu, "src": src}
    report["load_average"] = os.getloadavg() if hasattr(os, "getloadavg") else None

    if args.json:
        json.dump(report, sys.stdout, indent=2, default=float)
        print()
        return 0
    print(f"KVLCC2 L7, u0 = {u0:.4f} m/s, n = {n:.3f} 1/s, rudder rate {rate / DEG:.2f} deg/s")
    for m in report["manoeuvres"]:
        peer = f"{m['shipmmg_s'] * 1e3:9.1f} ms" if m["shipmmg_s"] else "   (shipmmg not installed)"
        sp = f"{m['speedup']:.1f}x" if m["speedup"] else "-"
        print(f"{m['spec']:14s} shipident {m['shipident_s'] * 1e3:8.3f} ms   shipmmg {peer}   "
              f"speed-up {sp}   largest error vs converged {m['max_rel_error_vs_converged']:.1e}")
        if m["shipmmg_cpu_s"]:
            print(f"{'':14s} CPU time: shipident {m['shipident_cpu_s'] * 1e3:.3f} ms, shipmmg "
                  f"{m['shipmmg_cpu_s'] * 1e3:.1f} ms, speed-up {m['speedup_cpu']:.1f}x")
        for name, d in m["metrics"].items():
            flag = "  > 1 %" if d["max_rel_diff"] and d["max_rel_diff"] > 0.01 else ""
            print(f"    {name:24s} shipident {d['shipident']}  shipmmg {d['shipmmg']}  "
                  f"max rel diff {d['max_rel_diff']:.3%}{flag}")
    b = report["batch"]
    print(f"batch of {b['runs']} turning circles on {b['workers']} workers: {b['wall_s']:.2f} s, "
          f"{b['ms_per_manoeuvre']:.3f} ms per manoeuvre, "
          f"{b['ms_per_manoeuvre_beyond_setup']:.3f} ms beyond the set-up of "
          f"{b['setup_s'] * 1e3:.0f} ms (one at a time: "
          f"{b['single_loop_ms_per_manoeuvre']:.2f} ms), {b['failed']} failed; CPU time "
          f"{b['cpu_ms_per_manoeuvre']:.3f} ms per manoeuvre (all processes)")
    b1 = report["batch_1_worker"]
    print(f"the same batch in one process: {b1['wall_s']:.2f} s, "
          f"{b1['ms_per_manoeuvre_beyond_setup']:.3f} ms per manoeuvre beyond the set-up of "
          f"{b1['setup_s'] * 1e3:.1f} ms, {b1['failed']} failed; CPU time "
          f"{b1['cpu_ms_per_manoeuvre']:.3f} ms per manoeuvre")
    if "main_job" in report:
        mj = report["main_job"]
        for label in ("shipident", "baseline"):
            if label in mj:
                r = mj[label]
                where = f" ({r['src']})" if r["src"] else ""
                print(f"main job ({mj['command']}), {label}{where}: cold {r['cold_s']:.1f} s "
                      f"(empty compiled-code cache; CPU {r['cold_cpu_s']:.1f} s), warm "
                      f"{r['warm_s']:.1f} s (CPU {r['warm_cpu_s']:.1f} s)")
    if report["load_average"]:
        print("load average (1, 5, 15 min): " + ", ".join(f"{x:.1f}"
                                                          for x in report["load_average"]))
    print("causes of differences above 1 %:")
    for c in CAUSES:
        print(f"  - {c}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
