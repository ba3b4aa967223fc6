"""The generic kind `ship: waterjet` with `model.hulls: 1` (docs/trial-files.md "Your own
ship"): a waterjet monohull by the seed-000 catamaran model family with one hull. The template
loads and simulates as printed, the single-hull model is port/starboard symmetric and runs
straight with the helm amidships, a synthetic twin is recovered by `synth` and `fit`, and bad
input is one line."""

import json
import math

import numpy as np
import pytest

from shipident.cli import main
from shipident.cli_own import MONOHULL_TEMPLATE
from shipident.models.generic_waterjet import MONOHULL_REQUIRED
from shipident.ships import ship_for
from shipident.simulation import simulate
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def _write(tmp_path, text, stem="my_jet1", replace=None):
    text = text.replace("name: my_jet1\n", f"name: {stem}\n")
    for old, new in (replace or {}).items():
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / f"{stem}.yaml"
    path.write_text(text, encoding="utf-8")
    return path


#: one jet on the centreline instead of the template's pair
ONE_JET = {"  n_jets: {value: 2, source: example}": "  n_jets: {value: 1, source: example}",
           "  jet_separation_m: {value: 2.4, source: example}    # with 2 jets: nozzle to nozzle\n":
           ""}


def test_template_loads_and_simulates_as_printed(capsys, tmp_path):
    code, text, err = run(capsys, "ship", "template", "waterjet", "--hulls", "1")
    assert code == 0, err
    assert text == MONOHULL_TEMPLATE and "hulls: 1" in text
    for name in MONOHULL_REQUIRED:
        assert name in text, name
    assert "B_demi_m" not in text and "demihull_separation_m" not in text
    path = _write(tmp_path, text)
    for spec in ("turn:30", "zigzag:20/20", "crashstop"):
        code, out, err = run(capsys, "simulate", path, spec, "--json")
        assert code == 0, (spec, err)
        metrics = json.loads(out)["metrics"]
        assert metrics and all(np.all(np.isfinite(v)) for v in metrics.values()), (spec, metrics)
    ship = ship_for(load_trialset(path))
    # one hull: no separation, the whole displacement's Clarke estimates, jets a symmetric pair
    assert ship.params["jet_y_1"].value == -ship.params["jet_y_2"].value == -1.2
    assert ship.params["k_zG"].value == 0.25
    assert any("Clarke" in note for note in ship.validity)  # B/T 5, Cb 0.39: outside its range


@pytest.mark.parametrize("jets", ["pair", "one"])
def test_port_and_starboard_turns_mirror(tmp_path, jets):
    path = _write(tmp_path, MONOHULL_TEMPLATE, replace=ONE_JET if jets == "one" else None)
    ship = ship_for(load_trialset(path))
    assert ship.params.names.count("jet_x_2") == (1 if jets == "pair" else 0)
    stb, port = simulate(ship, "turn:30"), simulate(ship, "turn:-30")
    for name, value in stb.metrics.items():
        assert port.metrics[name] == pytest.approx(value, rel=1e-9, abs=1e-9), name
    # the heading turns the way the helm says (positive to starboard), the track mirrors
    assert stb.columns["psi"][-1] > math.radians(90) and port.columns["psi"][-1] < -math.radians(90)
    assert np.allclose(stb.columns["y0"], -np.asarray(port.columns["y0"]), rtol=1e-9, atol=1e-9)
    zz_s = simulate(ship, "zigzag:20/20")
    zz_p = simulate(ship, "zigzag:20/20,first=port")
    assert np.allclose(zz_s.metrics["overshoot_deg"], zz_p.metrics["overshoot_deg"], rtol=1e-9)


def test_zero_helm_runs_straight(tmp_path):
    ship = ship_for(load_trialset(_write(tmp_path, MONOHULL_TEMPLATE)))
    res = simulate(ship, "straightrun:1500")
    for state in ("v", "r", "psi", "y0"):
        assert np.max(np.abs(res.columns[state])) < 1e-12, state
    assert res.columns["x0"][-1] >= 1500.0 - 1e-6


def test_synthetic_twin_is_recovered_by_synth_and_fit(capsys, tmp_path):
    """`synth FILE --set` moves two hull derivatives 15-20 % from their estimates; `fit` of the
    table (noise-free, prior weight 0) gives them back within 1 %."""
    src = _write(tmp_path, MONOHULL_TEMPLATE)
    ship = ship_for(load_trialset(src))
    truth = {"N_r": 1.2 * ship.params["N_r"].value, "Y_v": 0.85 * ship.params["Y_v"].value}
    twin = tmp_path / "twin.yaml"
    code, _, err = run(capsys, "synth", src, "--manoeuvres", "turn:30,zigzag:20/20",
                       *[a for k, v in truth.items() for a in ("--set", f"{k}={v!r}")],
                       "--out", twin)
    assert code == 0, err
    code, out, err = run(capsys, "fit", twin, "--free", ",".join(truth), "--kinds", "simulation",
                         "--prior-weight", "0", "--out", tmp_path / "fit", "--json", "--quiet")
    assert code == 0, err
    rec = json.loads(out)
    for name, value in truth.items():
        assert rec["parameters"][name]["value"] == pytest.approx(value, rel=0.01), name


@pytest.mark.parametrize("what, replace, words", [
    ("three jets", {"  n_jets: {value: 2, source: example}":
                    "  n_jets: {value: 3, source: example}"}, ["n_jets", "hulls: 1", "(2)"]),
    ("pair without separation",
     {"  jet_separation_m: {value: 2.4, source: example}    # with 2 jets: nozzle to nozzle\n":
      ""}, ["'jet_separation_m'", "'waterjet'"]),
    ("missing particular", {"  LOA_m: {value: 33.0, source: example}": ""},
     ["'LOA_m'", "'waterjet'"]),
    ("unknown component", {"  values: {}": "  stern_thruster: {force_kN: 1.0}\n  values: {}"},
     ["stern_thruster", "bow_thruster"]),
])
def test_bad_monohull_input_is_one_line_exit_1(capsys, tmp_path, what, replace, words):
    path = _write(tmp_path, MONOHULL_TEMPLATE, replace=replace)
    code, _, err = run(capsys, "simulate", path, "turn:30")
    lines = err.strip().splitlines()
    assert code == 1 and len(lines) == 1, (what, lines)
    assert str(path) in lines[0] and all(w in lines[0] for w in words), (what, lines[0])


def test_hulls_option_is_for_waterjet_only(capsys):
    code, _, err = run(capsys, "ship", "template", "inland", "--hulls", "1")
    assert code == 1 and "--hulls" in err and "waterjet" in err and "\n" not in err.strip()
