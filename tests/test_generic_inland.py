"""The generic kind `ship: inland` (docs/trial-files.md "Your own ship"): the HERSO 1 model
family from a file's own particulars, by the one assembly it shares with the built-in herso1."""

import json

import numpy as np
import pytest
import yaml

from shipident.cli import main
from shipident.cli_own import TEMPLATES
from shipident.models.generic_inland import INLAND_OPTIONAL, INLAND_REQUIRED
from shipident.ships import load_ship, ship_for
from shipident.simulation import simulate
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def _write(tmp_path, stem="my_inland", replace=None, drop=()):
    text = TEMPLATES["inland"].replace("name: my_inland\n", f"name: {stem}\n")
    for old, new in (replace or {}).items():
        assert old in text, old
        text = text.replace(old, new)
    lines = [ln for ln in text.splitlines() if not any(ln.startswith(f"  {k}:") for k in drop)]
    path = tmp_path / f"{stem}.yaml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_template_ship_is_herso1_case_1(capsys, tmp_path):
    """The template's numbers are HERSO 1 case 1 (with the built-in ship's 18 km/h, 1.8 m
    blade height and 4 deg/s): the generic kind built from them is herso1 case 1, identical
    parameters and bit-identical metrics (the same assembly)."""
    text = TEMPLATES["inland"]
    for name in (*INLAND_REQUIRED, *INLAND_OPTIONAL, "speed_km_h", "speed_kn", "speed_m_s"):
        assert name in text, name
    ship = ship_for(load_trialset(_write(tmp_path)))
    herso = load_ship("herso1", 1)
    assert ship.params.names == herso.params.names
    assert np.array_equal(ship.params.values, herso.params.values)
    for spec in ("turn:35", "straightrun:1500"):
        assert simulate(ship, spec).metrics == simulate(herso, spec).metrics  # bit for bit
    origin = {p.name: p.origin for p in ship.params}
    assert origin["D_P"] == origin["P_max"] == origin["A_R"] == "given"
    assert origin["m_y"] == "estimate" and origin["k_zG"] == "default"
    assert any("C_P = 0.922" in n for n in ship.validity)


def test_values_and_particulars_change_the_inland_ship(capsys, tmp_path):
    base = ship_for(load_trialset(_write(tmp_path, "a")))
    given = ship_for(load_trialset(_write(tmp_path, "b", {
        "  values: {}": "  values: {c_lat: {value: 0.9, source: a test}}",
        "  # xG_m: {value: 0.845, source: ...}": "  xG_m: {value: -2.0, source: a test}"})))
    assert given.params["c_lat"].value == 0.9 and given.params["c_lat"].origin == "given"
    assert given.params["x_G"].value == -2.0 and given.params["x_G"].origin == "given"
    a = simulate(base, "turn:35").metrics["tactical_diameter_m"]
    b = simulate(given, "turn:35").metrics["tactical_diameter_m"]
    assert abs(b / a - 1) > 0.01  # more lateral drag, another centre of gravity: another turn


BAD = [
    ("missing particular", {}, ("HR_m",), ["'HR_m'", "'inland'"]),
    ("unknown rudder type", {'"conventional profile", source': '"spade", source'}, (),
     ["'spade'", "fishtail profile"]),
    ("unknown propulsor", {"  # propulsor: {value: \"nozzle propeller\", source: ...}":
                           "  propulsor: {value: \"voith schneider\", source: a test}"}, (),
     ["'voith schneider'", "pump propeller"]),
    ("mmg key", {"  values: {}": "  hull: kijima"}, (), ["'hull'", "values"]),
    ("unknown parameter", {"  values: {}": "  values: {N_r: -0.05}"}, (),
     ["'N_r'", "c_lat"]),
    ("out of bounds", {"  values: {}": "  values: {m_y: -1.0}"}, (), ["m_y", "bounds"]),
]


@pytest.mark.parametrize("what, replace, drop, words", BAD, ids=[b[0] for b in BAD])
def test_bad_inland_input_is_one_line_exit_1(capsys, tmp_path, what, replace, drop, words):
    path = _write(tmp_path, replace=replace, drop=drop)
    code, _, err = run(capsys, "simulate", path, "turn:35")
    lines = err.strip().splitlines()
    assert code == 1 and len(lines) == 1, (what, err)
    assert str(path) in lines[0] and all(w in lines[0] for w in words), (what, lines[0])


def test_params_of_an_inland_file(capsys, tmp_path):
    code, out, err = run(capsys, "params", _write(tmp_path), "--json")
    assert code == 0, err
    rec = json.loads(out)
    assert rec["ship"] == "inland" and rec["P_max"]["origin"] == "given"
    assert rec["P_max"]["value"] == 780e3


def test_cases_of_an_inland_file_are_built_by_the_kind(tmp_path):
    """A file of the kind with cases: each case's changes are particulars (here case 2 the
    pump propeller of HERSO 1's case 5), the sources name the case, and the case is HERSO 1's
    case 5 (the template's numbers are case 1's): the same parameter values and metrics."""
    doc = yaml.safe_load(TEMPLATES["inland"])
    doc["name"] = "cased"
    # a case changes particulars the file has (trials.py)
    doc["particulars"]["propulsor"] = {"value": "nozzle propeller", "source": "a test"}
    doc["cases"] = {1: {"title": "as built", "changes": {}},
                    2: {"title": "pump propeller", "changes": {
                        "propulsor": {"value": "pump propeller", "source": "a test"}}}}
    for k, trial in enumerate(doc["trials"]):
        trial["case"] = 1 + k % 2
    path = tmp_path / "cased.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    ts = load_trialset(path)
    one, two = ship_for(ts, 1), ship_for(ts, 2)
    assert (one.case, two.case) == (1, 2) and "case 2: pump propeller" in two.title
    assert f"{path} case 2 particular AR_m2" in two.params["A_R"].source
    herso = load_ship("herso1", 5)
    assert np.array_equal(two.params.values, herso.params.values)
    assert np.array_equal(one.params.values, two.params.values)  # the characteristic differs
    run1500 = "straightrun:1500"
    assert simulate(two, run1500).metrics == simulate(herso, run1500).metrics  # bit for bit
    assert simulate(one, run1500).metrics != simulate(two, run1500).metrics
