"""Many runs: `shipident sweep`, the studies on Dask workers and `study bootstrap`
(docs/cli.md). The numbers must not depend on the number of workers: one worker against two
gives the same records apart from the contract's run-dependent fields."""

import json
import re

import pandas as pd
import pytest

from shipident import progress
from shipident.bootstrap import bootstrap, replicate_table
from shipident.cli import main
from shipident.registry import default_sigma
from shipident.synth import synth_trialset, write_synth
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration

#: docs/cli.md: the only fields allowed to differ between two runs of the same command
RUN_DEPENDENT = {"wall_s", "setup_s", "runs_s", "command", "created", "fit_id", "workers",
                 "scheduler"}


def _without_run_dependent(rec):
    if isinstance(rec, dict):
        return {k: _without_run_dependent(v) for k, v in rec.items() if k not in RUN_DEPENDENT}
    if isinstance(rec, list):
        return [_without_run_dependent(v) for v in rec]
    return rec


@pytest.fixture(scope="module")
def schedulers():
    """{1: address, 2: address}: a local Dask cluster of one worker and one of two (one
    thread per worker process, as `--workers N` starts them), shared by the tests of this
    module through `--scheduler ADDRESS`: each starts once and its workers stay warm."""
    import logging

    from distributed import LocalCluster

    log = logging.getLogger("distributed")
    level = log.level
    log.setLevel(logging.CRITICAL)  # the clusters' own lines are not the commands' output
    clusters = {n: LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                dashboard_address=":0", silence_logs=False) for n in (1, 2)}
    yield {n: c.scheduler_address for n, c in clusters.items()}
    for c in clusters.values():
        c.close()
    log.setLevel(level)


def _run(capsys, argv):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="module")
def twin(tmp_path_factory):
    """A small synthetic KVLCC2 L7 table: two trials, N_r and Y_v to fit."""
    doc = synth_trialset("kvlcc2_l7", ["turn:35", "zigzag:20/20"],
                         overrides={"N_r": -0.04},
                         quantities=["advance_m", "tactical_diameter_m", "overshoot_deg"],
                         noise={"advance_m": 0.3, "tactical_diameter_m": 0.3,
                                "overshoot_deg": 1.0}, seed=7)
    return write_synth(doc, str(tmp_path_factory.mktemp("twin") / "twin.yaml"))


SWEEP = ["sweep", "kvlcc2_l7", "turn:DELTA", "--grid", "DELTA=25:40:4", "--grid",
         "u0=0.9:1.1:2"]


def test_a_sweep_is_the_same_on_one_worker_and_on_two(tmp_path, capsys, schedulers):
    outs = {}
    path = tmp_path / "sweep.csv"
    for n in (1, 2):
        code, out, err = _run(capsys, SWEEP + ["--out", str(path), "--scheduler",
                                               schedulers[n], "--json"])
        assert code == 0, err
        outs[n] = (json.loads(out), path.read_bytes())
        assert outs[n][0]["workers"] == n
        assert "\r" not in err and re.search(r"done in \d+\.\d s wall time$", err.strip())
    assert outs[1][1] == outs[2][1]  # the table, byte for byte
    assert _without_run_dependent(outs[1][0]) == _without_run_dependent(outs[2][0])
    summary = outs[1][0]
    assert set(summary) >= {"rows", "ok", "failed", "setup_s", "runs_s", "wall_s"}
    df = pd.read_csv(path)
    # the first axis varies slowest; one row per run
    assert list(df["DELTA"]) == [25, 25, 30, 30, 35, 35, 40, 40]
    assert list(df["u0"]) == [0.9, 1.1] * 4
    assert summary["rows"] == 8 and summary["ok"] == 6 and summary["failed"] == 2
    # DELTA = 40 is beyond the ship's rudder limit (35 deg): a row with its reason, not an abort
    bad = df[df["DELTA"] == 40]
    assert not bad["ok"].any() and bad["reason"].str.contains("beyond the limit").all()
    assert bad["tactical_diameter_m"].isna().all()
    good = df[df["ok"]]
    assert good["tactical_diameter_m"].notna().all()
    # a larger rudder angle turns tighter
    td = good.groupby("DELTA")["tactical_diameter_m"].mean()
    assert td[25] > td[30] > td[35]


def test_a_sweep_over_a_parameter_writes_parquet_with_list_metrics(tmp_path, capsys,
                                                                  monkeypatch):
    import distributed

    started = []
    real = distributed.LocalCluster

    def spy(*args, **kwargs):
        started.append(kwargs)
        return real(*args, **kwargs)

    monkeypatch.setattr(distributed, "LocalCluster", spy)
    path = tmp_path / "zz.parquet"
    code, out, err = _run(capsys, ["sweep", "kvlcc2_l7", "zigzag:10/10", "--grid",
                                   "N_r=-0.06:-0.03:3", "--out", str(path), "--workers", "1",
                                   "--quiet"])
    assert code == 0, err
    # --workers N: a local cluster of N processes, one thread each
    assert [(k["n_workers"], k["threads_per_worker"], k["processes"]) for k in started] == [
        (1, 1, True)]
    assert err == ""  # --quiet: no progress
    assert out.strip().splitlines()[-1].startswith(f"wrote {path}: 3 runs, 3 completed")
    df = pd.read_parquet(path)
    assert list(df["N_r"]) == pytest.approx([-0.06, -0.045, -0.03])
    assert "overshoot_deg[1]" in df.columns and "overshoot_deg[2]" in df.columns
    # less yaw damping, larger overshoot
    assert df["overshoot_deg[1]"].is_monotonic_increasing


def test_a_sweep_with_a_fit_gives_each_metric_its_std(twin, tmp_path, capsys, schedulers):
    from shipident.identification.fitting import fit
    from shipident.predict import FittedModel, load_fit

    fit(twin, free=["N_r", "Y_v"], kinds=["simulation"]).save(tmp_path / "fit")
    path = tmp_path / "pred.csv"
    code, _, err = _run(capsys, ["sweep", twin, "turn:DELTA", "--grid", "DELTA=20:30:3",
                                 "--fit", str(tmp_path / "fit"), "--out", str(path),
                                 "--scheduler", schedulers[2], "--quiet"])
    assert code == 0, err
    df = pd.read_csv(path)
    cols = list(df.columns)
    assert cols.index("tactical_diameter_m_std") == cols.index("tactical_diameter_m") + 1
    assert (df["tactical_diameter_m_std"] > 0).all()
    # each row is the fitted model's prediction, as `predict` makes it
    pred, _ = FittedModel(load_fit(str(tmp_path / "fit"))).predict("turn:25", {})
    row = df[df["DELTA"] == 25].iloc[0]
    assert row["tactical_diameter_m"] == pred["tactical_diameter_m"][0]
    assert row["tactical_diameter_m_std"] == pytest.approx(pred["tactical_diameter_m"][1],
                                                           rel=1e-12)
    code, _, err = _run(capsys, ["sweep", twin, "turn:35", "--grid", "N_r=-0.05:-0.04:2",
                                 "--fit", str(tmp_path / "fit"), "--out", str(path)])
    assert code == 1 and "--grid N_r: a fitted parameter of --fit" in err


@pytest.mark.parametrize("grid, fragment", [
    ("u0=1:2", "expected NAME=LO:HI:N"),
    ("u0=1:2:1", "N = 1 needs LO = HI"),
    ("u0=1:2:0", "must be at least 1"),
    ("u0=a:2:3", "LO and HI must be numbers"),
    ("u0=1:50:3", "--grid u0=50: 50 m/s is outside"),
    ("Q_zz=1:2:3", "not a condition (u0, rps, rpm, depth, rudder_rate, current_speed), a "
                   "placeholder of the spec"),
    ("current_speed=0:1:2", "give --current SPEED@DIR"),
])
def test_a_bad_grid_is_one_line_naming_the_option(tmp_path, capsys, grid, fragment):
    code, out, err = _run(capsys, ["sweep", "kvlcc2_l7", "turn:35", "--grid", grid, "--out",
                                   str(tmp_path / "x.csv")])
    lines = err.strip().splitlines()
    assert code == 1 and fragment in lines[-1] and lines[-1].startswith("shipident: error: ")
    assert "--grid" in lines[-1]
    assert not (tmp_path / "x.csv").exists()


@pytest.mark.parametrize("extra, fragment", [
    (["--workers", "0"], "--workers: 0 must be at least 1"),
    (["--workers", "two"], "--workers: 'two' is not a whole number"),
    (["--workers", "1", "--scheduler", "tcp://127.0.0.1:9"], "not allowed with argument"),
])
def test_bad_cluster_options_are_one_line(tmp_path, capsys, extra, fragment):
    code, _, err = _run(capsys, SWEEP + ["--out", str(tmp_path / "x.csv")] + extra)
    assert code == 1 and err.count("\n") == 1 and fragment in err


def test_a_placeholder_without_its_grid_is_refused(tmp_path, capsys):
    code, _, err = _run(capsys, ["sweep", "kvlcc2_l7", "turn:DELTA", "--grid", "u0=1:1:1",
                                 "--out", str(tmp_path / "x.csv")])
    assert code == 1 and "placeholder DELTA has no --grid" in err


def test_a_scheduler_that_does_not_answer_is_one_line(tmp_path, capsys, monkeypatch):
    import shipident.parallel as P

    monkeypatch.setattr(P, "CONNECT_TIMEOUT", "1s")
    code, _, err = _run(capsys, SWEEP + ["--out", str(tmp_path / "x.csv"), "--scheduler",
                                         "tcp://127.0.0.1:9", "--quiet"])
    assert code == 1
    assert err.strip().splitlines() == [err.strip()] and "--scheduler tcp://127.0.0.1:9" in err


def test_leave_one_out_is_the_same_on_one_worker_and_on_two(twin, tmp_path, capsys,
                                                           schedulers):
    recs = {}
    out = tmp_path / "loo"
    for n in (1, 2):
        code, _, err = _run(capsys, ["study", "loo", twin, "--free", "N_r,Y_v", "--kinds",
                                     "simulation", "--out", str(out), "--scheduler",
                                     schedulers[n]])
        assert code == 0, err
        assert "\r" not in err and "done in" in err.strip().splitlines()[-1]
        recs[n] = json.loads((out / "loo.json").read_text())
        assert recs[n]["workers"] == n and recs[n]["scheduler"] == schedulers[n]
    assert [r["left_out"] for r in recs[1]["refits"]] == ["turn_35_1", "zigzag_20_20_2"]
    assert all(r["success"] for r in recs[1]["refits"])
    assert _without_run_dependent(recs[1]) == _without_run_dependent(recs[2])


def test_bootstrap_replicates_are_reproducible_with_their_seed(twin):
    from shipident.bootstrap import _draw

    opts = {"free": ["N_r", "Y_v"], "kinds": ["simulation"]}
    a = bootstrap(twin, 3, "resample", seed=11, **opts)
    assert a == bootstrap(twin, 3, "resample", seed=11, **opts)
    trials = ["turn_35_1", "zigzag_20_20_2"]
    # replicate k draws from the stream (seed, k): another seed, other tables
    assert ([_draw(k, 11, "resample", trials, []) for k in range(1, 9)]
            != [_draw(k, 12, "resample", trials, []) for k in range(1, 9)])
    for r in a["replicates"]:  # as many trials drawn as there are
        assert sum(r["counts"].values()) == 2
    assert a["summary"]["succeeded"] == 3
    for name in ("N_r", "Y_v"):
        p = a["parameters"][name]
        assert p["n"] == 3 and p["p05"] <= p["p50"] <= p["p95"]
    assert len(a["predictions"]) == len(a["replicates"][0]["predicted"])


def test_renoise_replaces_each_fitted_value_by_the_fit_plus_noise(twin, tmp_path, capsys,
                                                                 schedulers):
    out = tmp_path / "boot"
    code, text, err = _run(capsys, ["study", "bootstrap", twin, "--free", "N_r,Y_v", "--kinds",
                                    "simulation", "--replicates", "3", "--mode", "renoise",
                                    "--seed", "5", "--out", str(out), "--scheduler",
                                    schedulers[2]])
    assert code == 0, err
    rec = json.loads((out / "bootstrap.json").read_text())
    assert rec["mode"] == "renoise" and rec["summary"]["succeeded"] == 3
    assert "bootstrap (renoise, seed 5): 3 of 3 replicates" in text.strip().splitlines()[-1]
    # the same replicates in this process as on the two workers
    same = bootstrap(twin, 3, "renoise", seed=5, free=["N_r", "Y_v"], kinds=["simulation"])
    assert _without_run_dependent(rec) == _without_run_dependent(json.loads(json.dumps(same)))
    ts = load_trialset(twin)
    first = rec["replicates"][0]
    table, left_out = replicate_table(ts, first)
    assert left_out == []
    got = {(t.id, q.quantity, q.index): q.target for t in table.trials for q in t.measured}
    for trial, quantity, index, value in first["targets"]:
        assert got[(trial, quantity, index)] == value
    # the noise is of the values' sigma: no draw beyond 5 sigma of the fitted value
    fitted = {(p["trial"], p["quantity"], p["index"]): (p["nominal"], p["sigma"])
              for p in rec["predictions"]}
    for trial, quantity, index, value in first["targets"]:
        f, s = fitted[(trial, quantity, index)]
        assert value != f and abs(value - f) < 5 * s


def test_a_trial_drawn_twice_weighs_twice(twin):
    ts = load_trialset(twin)
    table, left_out = replicate_table(ts, {"counts": {"turn_35_1": 2, "zigzag_20_20_2": 0}})
    assert left_out == ["zigzag_20_20_2"]
    before = {t.id: t.measured for t in ts.trials}
    for t in table.trials:
        for q, q0 in zip(t.measured, before[t.id]):
            sigma = q0.sigma if q0.sigma is not None else default_sigma(q0.quantity, q0.target)
            assert q.sigma == pytest.approx(sigma / 2 ** 0.5 if t.id == "turn_35_1" else sigma)


def test_the_fit_prints_its_wall_time(twin, capsys, monkeypatch):
    """The time a fit prints is what it took, not the solver's alone: a verification that
    takes 1000 s shows in it. The clock is a fake one that the patched verification moves on
    (no real time is measured, so the machine's load cannot change the outcome)."""
    import time

    import shipident.identification.starts as F

    real, real_clock = F.verify, time.perf_counter
    skipped = [0.0]  # s the fake clock is ahead of the real one

    def slow(*a, **k):
        skipped[0] += 1000.0
        return real(*a, **k)

    monkeypatch.setattr(F, "verify", slow)
    monkeypatch.setattr(time, "perf_counter", lambda: real_clock() + skipped[0])
    monkeypatch.setattr(progress, "STAGE_DELAY", 0.0)
    code, out, err = _run(capsys, ["fit", twin, "--free", "N_r", "--kinds", "simulation"])
    assert code == 0, err
    m = re.search(r"(\d+\.\d) s wall time \(fit (\d+\.\d) s, of which the solver (\d+\.\d) s\)",
                  out)
    wall, fit_s, solver = map(float, m.groups())
    # the fake 1000 s are in the fit's and the command's times, not in the solver's
    assert solver < 1000.0 <= fit_s <= wall
    lines = err.strip().splitlines()
    assert "\r" not in err
    for stage in ("setup", "solve", "verify"):
        assert any(line.startswith(f"shipident: fit: {stage}") for line in lines), lines
    assert re.fullmatch(r"shipident: fit: done in \d+\.\d s wall time", lines[-1])
    code, out, err = _run(capsys, ["fit", twin, "--free", "N_r", "--kinds", "simulation",
                                   "--quiet"])
    assert code == 0 and err == ""


def test_the_starts_of_a_fit_are_the_same_in_this_process_and_on_two_workers(
        twin, capsys, monkeypatch):
    """`fit --starts 3` with --workers 1 (in this process) and --workers 2 (a local cluster):
    the same fit.json record apart from the run-dependent fields."""
    import distributed

    started = []
    real = distributed.LocalCluster

    def spy(*args, **kwargs):
        started.append(kwargs["n_workers"])
        return real(*args, **kwargs)

    monkeypatch.setattr(distributed, "LocalCluster", spy)
    monkeypatch.setattr(progress, "STAGE_DELAY", 0.0)
    recs, errs = {}, {}
    for n in (1, 2):
        code, out, errs[n] = _run(capsys, ["fit", twin, "--free", "N_r,Y_v", "--kinds",
                                           "simulation", "--starts", "3", "--seed", "1",
                                           "--workers", str(n), "--json"])
        assert code == 0, errs[n]
        recs[n] = json.loads(out)
    assert started == [2]  # --workers 1: in this process, no cluster
    assert "starts on 2 worker(s)" in errs[2] and "3 of 3" in errs[2]
    assert "worker" not in errs[1]
    starts = recs[1]["starts"]
    assert len(starts) == 3 and sum(s["kept"] for s in starts) == 1
    assert len({tuple(s["start"]) for s in starts}) == 3  # three different starts
    assert _without_run_dependent(recs[1]) == _without_run_dependent(recs[2])


def test_a_studys_refits_run_their_starts_in_their_own_process(twin, monkeypatch):
    """A study task's refit with several starts runs them in turn where it runs: no cluster
    within a cluster's task."""
    from shipident.parallel import Cluster
    from shipident.studies import leave_one_out

    def no_cluster(self):
        raise AssertionError("a cluster was started inside a study")

    monkeypatch.setattr(Cluster, "_connect", no_cluster)
    rec = leave_one_out(twin, free=["N_r"], kinds=["simulation"], starts=2, seed=3,
                        cluster=Cluster())
    assert all(r["success"] for r in rec["refits"])
