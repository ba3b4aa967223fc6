"""The `plant:` component (docs/trial-files.md, "Components"): seed 001's propulsion plant with
a controllable-pitch propeller on `ship: mmg`, and in place of the plant particulars on
`ship: twin_screw`; bad input in one line."""

import json
import math

import numpy as np
import pytest
import yaml

from shipident.cli import main
from shipident.cli_own import TEMPLATES
from shipident.models.plant import Plant
from shipident.models.propulsors import BowThruster
from shipident.ships import load_ship, ship_for
from shipident.simulation import simulate
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration

PLANT = {"engine": "2-stroke", "power_kW": 25000.0, "rpm": 76.0, "crash_stop_program": "fitted"}


def _mmg(tmp_path, plant=PLANT, model=None, stem="own"):
    """The mmg template with `plant` (and the other `model` keys) in its model: section and a
    crash stop among its trials."""
    doc = yaml.safe_load(TEMPLATES["mmg"])
    doc["name"] = stem
    doc["model"] = {**doc["model"], **(model or {}), "plant": plant}
    doc["trials"].append({"id": "crash", "manoeuvre": "crashstop"})
    path = tmp_path / f"{stem}.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return path


def test_template_prints_the_plant_commented_out(tmp_path):
    """Printed, the plant is a comment (the template loads and simulates as printed:
    tests/test_generic_ship.py); its line uncommented gives the ship a plant."""
    for kind in ("mmg", "twin_screw"):
        text = TEMPLATES[kind]
        assert "  # plant: {engine:" in text and "\n  plant:" not in text, kind
    assert "seed001" in TEMPLATES["mmg"]
    path = tmp_path / "my_ship.yaml"
    path.write_text(TEMPLATES["mmg"].replace("  # plant: {engine:", "  plant: {engine:"))
    ship = ship_for(load_trialset(str(path)))
    assert any(isinstance(c, Plant) for c in ship.components)
    assert ship.params["P_rated"].value == 25e6 and ship.operation.csp_default


def test_mmg_with_a_plant_turns_and_crash_stops(tmp_path):
    """The template's 320 m tanker on seed 001's plant: its propeller runs on the plant (a CPP
    set by the lever), so it turns at the lever of a steady approach and stops by reversing
    its pitch."""
    ship = ship_for(load_trialset(str(_mmg(tmp_path))))
    assert any(isinstance(c, Plant) for c in ship.components) and ship.has_astern
    assert "k_0" not in ship.params.names  # the fixed-pitch K_T(J) is gone
    L = 320.0
    turn = simulate(ship, "turn:35").metrics
    assert 2 * L < turn["tactical_diameter_m"] < 6 * L and turn["advance_m"] < 4.5 * L
    assert 60.0 < turn["pitch_ratio_pct"][0] <= 100.0  # the combinator's pitch, one shaft
    stop = simulate(ship, "crashstop").metrics
    # 100 % to zero pitch at the assumed blade rate of 4 %/s (with the actuator's lag)
    assert 22.0 < stop["zero_pitch_time_s"] < 30.0
    assert 3 * L < stop["track_reach_m"] < 15 * L  # IMO MSC.137: within 15 L
    assert stop["stop_time_s"] > stop["zero_pitch_time_s"]


def test_params_list_the_plant_parameters_with_their_origin(capsys, tmp_path):
    path = _mmg(tmp_path, model={"values": {"I_engine": 5e5, "Kp_gov": 4.0}})
    assert main(["params", str(path), "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    p = rows["P_rated"]
    assert (p["value"], p["unit"], p["origin"]) == (25e6, "W", "given")
    assert "power_kW" in p["source"] and str(path) in p["source"]
    assert rows["n_rated"]["value"] == pytest.approx(76.0 / 60.0, rel=1e-15)
    assert rows["blade_rate"]["origin"] == "default"
    assert rows["blade_rate"]["source"].startswith("assumed")
    assert rows["w_P0"]["origin"] == "estimate" and rows["t_P"]["origin"] == "estimate"
    # a dimensional value given outright no longer follows the particulars; a ratio does
    assert rows["I_engine"]["origin"] == "given" and "not scaled" in rows["I_engine"]["source"]
    assert rows["Kp_gov"]["value"] == 4.0 and "not scaled" not in rows["Kp_gov"]["source"]
    assert "comb_n_p100" in rows and "n_const" not in rows  # the combinator's speed table


def test_control_constant_rev_and_no_crash_stop_program(tmp_path):
    plant = {"engine": "4-stroke", "power_kW": 25000.0, "rpm": 76.0, "control": "constant_rev"}
    ship = ship_for(load_trialset(str(_mmg(tmp_path, plant))))
    assert "n_const" in ship.params.names and "comb_n_p100" not in ship.params.names
    assert ship.params["env_r0"].value == 0.3  # the 4-stroke's falling torque limit
    assert ship.operation.csp_default is False


def test_twin_screw_takes_its_plant_from_the_component(tmp_path):
    """roro2's template with the plant particulars moved into model.plant is roro2."""
    text = TEMPLATES["twin_screw"].replace("name: my_twin\n", "name: own\n")
    for name in ("propulsion", "crash_stop_program", "power_kW", "rpm_max_rpm"):
        text = "\n".join(ln for ln in text.splitlines() if not ln.startswith(f"  {name}:"))
    text = text.replace("  # plant: {engine: 4-stroke", "  plant: {engine: 4-stroke")
    path = tmp_path / "own.yaml"
    path.write_text(text + "\n", encoding="utf-8")
    ship, roro2 = ship_for(load_trialset(str(path))), load_ship("roro2")
    assert ship.params.names == roro2.params.names
    assert np.array_equal(ship.params.values, roro2.params.values)
    assert ship.operation.csp_default is False and ship.params["P_rated"].origin == "given"


@pytest.mark.parametrize("what, plant, model, words", [
    ("missing particular", {"engine": "2-stroke", "rpm": 76.0}, None,
     ["plant", "'power_kW'", "particulars: engine, power_kW, rpm"]),
    ("unknown particular", {**PLANT, "torque_kNm": 1.0}, None,
     ["plant.torque_kNm", "known: engine, power_kW, rpm", "components:"]),
    ("unknown engine", {**PLANT, "engine": "3-stroke"}, None,
     ["plant.engine", "2-stroke, 4-stroke"]),
    ("unknown control", {**PLANT, "control": "manual"}, None, ["plant.control", "combinator"]),
    ("zero power", {**PLANT, "power_kW": 0.0}, None, ["plant.power_kW", "positive"]),
    ("quadratic propeller", PLANT, {"propeller": "quadratic"}, ["plant", "b_series"]),
    ("other control's set-point", PLANT, {"values": {"n_const": 1.0}},
     ["n_const", "'combinator'"]),
    ("unknown parameter", PLANT, {"values": {"k_0": 0.3}}, ["values.k_0", "P_rated"]),
])
def test_bad_plant_is_one_line_exit_1(capsys, tmp_path, what, plant, model, words):
    path = _mmg(tmp_path, plant, model)
    code = main(["simulate", str(path), "turn:35"])
    lines = capsys.readouterr().err.strip().splitlines()
    assert code == 1 and len(lines) == 1, (what, lines)
    assert str(path) in lines[0] and all(w in lines[0] for w in words), (what, lines[0])


def test_seed001_hull_needs_a_plant(capsys, tmp_path):
    doc = yaml.safe_load(TEMPLATES["mmg"])
    doc["name"], doc["model"]["hull"] = "own", "seed001"
    path = tmp_path / "own.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    assert main(["params", str(path)]) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "hull" in err and "model.plant" in err, err


def test_a_plant_particular_in_both_places_is_refused(capsys, tmp_path):
    path = tmp_path / "own.yaml"
    path.write_text(TEMPLATES["twin_screw"].replace("name: my_twin\n", "name: own\n").replace(
        "  # plant: {engine: 4-stroke", "  plant: {engine: 4-stroke"), encoding="utf-8")
    assert main(["params", str(path)]) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "plant" in err and "one place" in err, err


def test_rudder_rate_hard_over_and_bow_thruster_are_the_mmg_ones(tmp_path):
    ship = ship_for(load_trialset(str(_mmg(tmp_path, model={
        "bow_thruster": {"force_kN": 300.0, "x_m": 150.0}}))))
    assert any(isinstance(c, BowThruster) for c in ship.components)
    assert ship.params["BT_T_max"].value == 300e3
    assert ship.rudder_rate_default == pytest.approx(math.radians(2.319), rel=1e-15)
    assert ship.delta_max == pytest.approx(math.radians(35.0), rel=1e-15)
