"""The command line as CONTRACT.md specifies it: JSON shapes and exit codes."""

import json

import pytest

from shipident.cli import main
from shipident.registry import METRICS

pytestmark = pytest.mark.integration


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_trials_list_json(capsys):
    code, out, _ = run(capsys, "trials", "list", "--json")
    assert code == 0
    rows = json.loads(out)
    assert {"name", "ship", "file", "trials", "quantities"} <= set(rows[0])
    names = {r["name"] for r in rows}
    assert {"catamaran", "roro1", "roro2", "herso1", "kvlcc2", "kvlcc2_l7"} <= names


def test_trials_show_json_records(capsys):
    code, out, _ = run(capsys, "trials", "show", "herso1", "--json")
    assert code == 0
    recs = json.loads(out)
    keys = {"ship", "case", "trial", "manoeuvre", "conditions", "quantity", "index", "value",
            "unit", "target", "sigma", "kind", "source"}
    assert all(keys <= set(r) for r in recs)
    assert {r["case"] for r in recs} == {1, 2, 3, 4, 5}


def test_ships_and_params(capsys):
    code, out, _ = run(capsys, "ships", "--json")
    assert code == 0
    assert {"kvlcc2", "kvlcc2_l7"} <= {r["name"] for r in json.loads(out)}
    code, out, _ = run(capsys, "params", "kvlcc2_l7", "--json")
    assert code == 0
    params = json.loads(out)["parameters"]
    n_r = next(p for p in params if p["name"] == "N_r")
    assert {"unit", "value", "lo", "hi", "source"} <= set(n_r) and n_r["value"] == -0.049


def test_ships_lists_cases_and_the_ships_of_trial_files(capsys, tmp_path):
    """`ships` gives a ship's cases (herso1's five); `ships FILE` the ship a trial file
    describes, built from its particulars (a longer copy of kvlcc2_l7 is longer); a file that
    does not load is one line naming it, exit 1."""
    import yaml

    from shipident.trials import load_trialset

    code, out, _ = run(capsys, "ships", "--json")
    rows = {r["name"]: r for r in json.loads(out)}
    assert rows["herso1"]["cases"] == [1, 2, 3, 4, 5] and rows["kvlcc2_l7"]["cases"] is None
    with open(load_trialset("kvlcc2_l7").file, encoding="utf-8") as fh:
        doc = yaml.safe_load(fh)
    doc["particulars"]["Lpp_m"] = {"value": 7.7, "source": "a sister ship"}
    doc["name"] = "sister"
    own = tmp_path / "sister.yaml"
    own.write_text(yaml.safe_dump(doc), encoding="utf-8")
    code, out, err = run(capsys, "ships", str(own), "--json")
    assert code == 0, err
    (row,) = json.loads(out)
    assert row["file"] == str(own) and row["name"] == "kvlcc2_l7" and row["L_m"] == 7.7
    code, out, err = run(capsys, "ships", str(tmp_path / "missing.yaml"))
    assert code == 1 and "missing.yaml" in err and len(err.strip().splitlines()) == 1


def test_simulate_json_contract(capsys, tmp_path):
    png = tmp_path / "turn.png"
    code, out, err = run(capsys, "simulate", "kvlcc2_l7", "turn:35", "--u0", "1.179", "--json",
                         "--plot", str(png))
    assert code == 0, err
    rec = json.loads(out)
    keys = {"ship", "case", "manoeuvre", "conditions", "steady_approach", "L_m", "metrics"}
    assert keys <= set(rec)
    assert rec["steady_approach"] is True and rec["L_m"] == 7.0
    assert rec["conditions"] == {"u0": "1.179"}
    assert set(rec["metrics"]) <= set(METRICS)
    assert all(v is not None for v in rec["metrics"].values())
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_simulate_both_u0_and_rps_is_not_steady(capsys):
    code, out, _ = run(capsys, "simulate", "kvlcc2_l7", "zigzag:20/20", "--u0", "1.172",
                       "--rps", "17.95", "--json")
    assert code == 0
    assert json.loads(out)["steady_approach"] is False


def test_simulate_set_changes_the_result(capsys):
    _, a, _ = run(capsys, "simulate", "kvlcc2_l7", "turn:35", "--json")
    _, b, _ = run(capsys, "simulate", "kvlcc2_l7", "turn:35", "--set", "f_alpha=2.0", "--json")
    td_a = json.loads(a)["metrics"]["tactical_diameter_m"]
    assert td_a < json.loads(b)["metrics"]["tactical_diameter_m"]


@pytest.mark.parametrize("argv, fragment", [
    (("simulate", "nosuchship", "turn:35"), "kvlcc2"),  # lists the known ships
    (("simulate", "kvlcc2_l7", "turn:135"), "outside"),
    (("simulate", "kvlcc2_l7", "spin:3"), "unknown manoeuvre"),
    (("simulate", "kvlcc2_l7", "turn:35", "--set", "Y_zz=1"), "Y_zz"),
    (("simulate", "kvlcc2_l7", "turn:35", "--set", "m_x=-3"), "m_x"),
    (("simulate", "kvlcc2_l7", "turn:35", "--u0", "nan"), "u0"),
    (("simulate", "kvlcc2_l7", "crashstop"), "astern"),
    (("params", "nosuchship"), "known"),
])
def test_user_errors_exit_1_with_one_line(capsys, argv, fragment):
    code, out, err = run(capsys, *argv)
    assert code == 1
    lines = err.strip().splitlines()
    assert len(lines) == 1 and fragment in lines[0], err
    assert out == ""


def test_manoeuvre_that_cannot_complete_exits_2(capsys):
    code, out, err = run(capsys, "simulate", "kvlcc2_l7", "stop:idle", "--json")
    assert code == 2
    assert "phase 'stopping'" in err and "time limit" in err
    assert out == ""


def _subcommands(parser, prefix=()):
    """Every command path of the parser, e.g. ("study", "loo")."""
    import argparse

    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield prefix + (name,)
                yield from _subcommands(sub, prefix + (name,))


def test_every_command_has_working_help(capsys):
    # a bare % in a help text makes --help itself a traceback (found in `study --help`)
    from shipident.cli import build_parser

    paths = list(_subcommands(build_parser()))
    assert ("study", "particulars") in paths and ("fit",) in paths
    for path in [()] + paths:
        with pytest.raises(SystemExit) as exc:
            main(list(path) + ["--help"])
        assert exc.value.code == 0, path
        assert "usage: shipident" in capsys.readouterr().out
