"""The trial loader's contract: every shipped file loads; every kind of bad input ends in one
TrialDataError naming the file, the entry and the field; nothing else ever escapes."""

import copy
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from shipident.cli import main
from shipident.errors import TrialDataError, UserError
from shipident.trials import list_trialsets, load_trialset, parse_trialset

GOOD = {
    "schema": 1,
    "name": "demo",
    "ship": "demo",
    "title": "a demonstration set",
    "sources": {"seed": "a paper"},
    "particulars": {
        "Lpp_m": {"value": 100.0, "source": "seed Table 1"},
        "B_m": {"value": 16.0, "source": "seed Table 1"},
        "T_m": {"value": 5.0, "source": "seed Table 1"},
        "volume_m3": {"value": 5000.0, "source": "seed Table 1"},
        "rho_kg_m3": {"value": 1025.0, "assumed": "sea water"},
    },
    "trials": [
        {"id": "zz", "manoeuvre": "zigzag:20/20,n=3", "conditions": {"rpm": "1200/1200"},
         "measured": [{"quantity": "overshoot_deg", "value": [9, 11, 10], "unit": "deg",
                       "kind": "sea_trial", "source": "seed Table 2", "sigma": 2}]},
        {"id": "tc", "manoeuvre": "turn:35", "conditions": {"u0": "15 kn"},
         "measured": [{"quantity": "tactical_diameter_m", "value": 3.2, "unit": "L",
                       "kind": "sea_trial", "source": "seed Table 3", "sigma_pct": 5}]},
        {"id": "offdesign", "manoeuvre": "turn:35", "conditions": {"current": "1.5@60"}},
    ],
}


def load(doc, tmp_path, name="demo"):
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(doc) if not isinstance(doc, str) else doc)
    return load_trialset(str(path))


def expect_error(doc, tmp_path, *fragments):
    with pytest.raises(TrialDataError) as info:
        load(doc, tmp_path)
    message = str(info.value)
    assert "demo.yaml" in message, message  # names the file
    for fragment in fragments:
        assert fragment in message, message
    return message


def test_good_document_loads_and_converts_units(tmp_path):
    ts = load(GOOD, tmp_path)
    recs = ts.records()
    assert [r["index"] for r in recs if r["quantity"] == "overshoot_deg"] == [1, 2, 3]
    td = next(r for r in recs if r["quantity"] == "tactical_diameter_m")
    assert td["value"] == 3.2 and td["unit"] == "L"
    assert td["target"] == pytest.approx(320.0)  # 3.2 L of Lpp 100 m
    assert td["sigma"] == pytest.approx(16.0)  # 5 % of the target
    assert ts.trial("tc").conditions.u0 == pytest.approx(15 * 1852 / 3600)
    offd = [r for r in recs if r["trial"] == "offdesign"]
    # a trial with nothing measured appears once
    assert len(offd) == 1 and offd[0]["quantity"] is None
    json.dumps(recs, allow_nan=False)


def test_every_shipped_file_loads():
    names = list_trialsets()
    assert {"catamaran", "roro1", "roro2", "herso1"} <= set(names)
    for name in names:
        ts = load_trialset(name)
        assert ts.name == name
        assert ts.particular("Lpp_m") > 0


def mutate(path, value):
    """A copy of GOOD with the item at `path` (a tuple of keys) set to `value` (None deletes)."""
    doc = copy.deepcopy(GOOD)
    node = doc
    for key in path[:-1]:
        node = node[key]
    if value is None:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return doc


def test_missing_field(tmp_path):
    doc = mutate(("trials", 0, "manoeuvre"), None)
    expect_error(doc, tmp_path, "trial zz", "manoeuvre", "required")


def test_unknown_unit(tmp_path):
    doc = mutate(("trials", 1, "measured", 0, "unit"), "furlong")
    expect_error(doc, tmp_path, "trial tc", "unit", "furlong")


def test_wrong_dimension_unit(tmp_path):
    doc = mutate(("trials", 1, "measured", 0, "unit"), "s")
    expect_error(doc, tmp_path, "tactical_diameter_m", "unit")


def test_unknown_quantity_name(tmp_path):
    doc = mutate(("trials", 1, "measured", 0, "quantity"), "tactical_diam")
    expect_error(doc, tmp_path, "trial tc", "quantity", "tactical_diam")


def test_quantity_the_manoeuvre_does_not_produce(tmp_path):
    doc = mutate(("trials", 1, "measured", 0, "quantity"), "stop_time_s")
    expect_error(doc, tmp_path, "trial tc", "quantity", "not produced")


def test_nan_value(tmp_path):
    doc = mutate(("trials", 1, "measured", 0, "value"), float("nan"))
    expect_error(doc, tmp_path, "trial tc", "value", "finite")


def test_nan_in_list_value(tmp_path):
    doc = mutate(("trials", 0, "measured", 0, "value"), [9, float("nan"), 10])
    expect_error(doc, tmp_path, "trial zz", "value[2]")


def test_negative_length(tmp_path):
    doc = mutate(("particulars", "Lpp_m", "value"), -100.0)
    expect_error(doc, tmp_path, "particulars", "Lpp_m", "positive")


def test_negative_measured_length(tmp_path):
    doc = mutate(("trials", 1, "measured", 0, "value"), -3.2)
    expect_error(doc, tmp_path, "trial tc", "value", "outside")


def test_out_of_range_angle(tmp_path):
    doc = mutate(("trials", 0, "measured", 0, "value"), [9, 400, 10])
    expect_error(doc, tmp_path, "trial zz", "value[2]", "outside")


def test_out_of_range_steering_angle_in_spec(tmp_path):
    doc = mutate(("trials", 1, "manoeuvre"), "turn:135")
    expect_error(doc, tmp_path, "trial tc", "manoeuvre", "outside")


def test_duplicated_trial_id(tmp_path):
    doc = mutate(("trials", 1, "id"), "zz")
    expect_error(doc, tmp_path, "trial zz", "id", "duplicated")


def test_not_a_mapping(tmp_path):
    expect_error("- just\n- a list\n", tmp_path, "mapping")


def test_not_yaml(tmp_path):
    expect_error("schema: [1\nname: {", tmp_path, "YAML")


def test_ship_without_particulars(tmp_path):
    doc = mutate(("particulars",), None)
    expect_error(doc, tmp_path, "particulars", "no particulars")


def test_particular_without_source(tmp_path):
    doc = mutate(("particulars", "B_m", "source"), None)
    expect_error(doc, tmp_path, "B_m", "source")


def test_overshoot_index_beyond_n(tmp_path):
    doc = mutate(("trials", 0, "measured", 0, "value"), [9, 11, 10, 12])
    expect_error(doc, tmp_path, "trial zz", "index", "n=3")


def test_unknown_condition(tmp_path):
    doc = mutate(("trials", 0, "conditions"), {"rpms": 1200})
    expect_error(doc, tmp_path, "trial zz", "conditions", "rpms")


def test_unknown_kind(tmp_path):
    doc = mutate(("trials", 1, "measured", 0, "kind"), "guess")
    expect_error(doc, tmp_path, "trial tc", "kind")


def test_name_must_match_file(tmp_path):
    doc = mutate(("name",), "other")
    expect_error(doc, tmp_path, "name", "file name")


def test_unknown_trialset_name_lists_known():
    with pytest.raises(UserError) as info:
        load_trialset("no_such_ship")
    assert "catamaran" in str(info.value)


def test_cli_bad_file_exits_1_with_one_line(tmp_path, capsys):
    path = tmp_path / "demo.yaml"
    path.write_text(yaml.safe_dump(mutate(("trials", 1, "measured", 0, "unit"), "furlong")))
    before = path.read_bytes()
    assert main(["trials", "show", str(path)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "demo.yaml" in err[0] and "unit" in err[0]
    assert path.read_bytes() == before  # nothing written


def test_cli_unknown_option_is_a_user_error(capsys):
    assert main(["trials", "show", "catamaran", "--bogus"]) == 1
    assert "--bogus" in capsys.readouterr().err


def test_console_script_runs_without_traceback():
    out = subprocess.run([sys.executable, "-m", "shipident", "trials", "show", "nope"],
                         capture_output=True, text=True, check=False)
    assert out.returncode == 1
    assert "Traceback" not in out.stderr and "nope" in out.stderr


# -- fuzzing: random and mutated documents raise nothing but the project's own error ----------
yaml_scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6),
                         st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=12))
yaml_values = st.recursive(yaml_scalars, lambda kids: st.one_of(
    st.lists(kids, max_size=4), st.dictionaries(st.text(max_size=8), kids, max_size=4)),
    max_leaves=20)


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


ALL_PATHS = [p for p in _paths(GOOD) if p]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(path=st.sampled_from(ALL_PATHS), value=yaml_values)
def test_mutated_documents_raise_only_trialdata_error(path, value):
    _parse_mutated(GOOD, path, value, "demo.yaml")


def _parse_mutated(original, path, value, filename):
    """Set the item at `path` of a copy of `original` to `value` and parse it: nothing but a
    TrialDataError may come out."""
    doc = copy.deepcopy(original)
    node = doc
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    try:
        text = yaml.safe_dump(doc)
    except yaml.YAMLError:
        return
    try:
        parse_trialset(text, filename)
    except TrialDataError:
        pass


@settings(max_examples=100, deadline=None)
@given(doc=yaml_values)
def test_random_documents_raise_only_trialdata_error(doc):
    try:
        text = yaml.safe_dump(doc)
    except yaml.YAMLError:
        return
    with pytest.raises(TrialDataError):
        parse_trialset(text, "demo.yaml")


@settings(max_examples=100, deadline=None)
@given(text=st.text(max_size=200))
def test_random_text_raises_only_trialdata_error(text):
    try:
        parse_trialset(text, "demo.yaml")
    except TrialDataError:
        pass


def test_nan_never_reaches_json(tmp_path):
    ts = load(GOOD, tmp_path)
    for rec in ts.records():
        for value in rec.values():
            assert not (isinstance(value, float) and math.isnan(value))


SHIPPED = {name: yaml.safe_load(Path(load_trialset(name).file).read_text())
           for name in list_trialsets()}
SHIPPED_PATHS = [(name, p) for name, d in SHIPPED.items() for p in _paths(d) if p]


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(where=st.sampled_from(SHIPPED_PATHS), value=yaml_values)
def test_mutated_shipped_files_raise_only_trialdata_error(where, value):
    name, path = where
    _parse_mutated(SHIPPED[name], path, value, f"{name}.yaml")


@pytest.mark.parametrize("fit, fragments", [
    ({"soft": ["tc"]}, ("fit", "soft", "'tc' is not TRIAL:QUANTITY")),
    ({"soft": ["tc:furlongs"]}, ("fit", "soft", "registry quantity")),
    ({"forward": "tc"}, ("fit", "forward", "list of names")),
    ({"targets": {"within": 5}}, ("fit", "targets", "unknown keys ['within']")),
    ({"targets": {"within_pct": -5}}, ("fit", "targets.within_pct", "must be positive")),
    ({"targets": {"chi2_per_dof": "two"}}, ("fit", "targets.chi2_per_dof")),
])
def test_bad_fit_soft_or_forward(tmp_path, fit, fragments):
    doc = copy.deepcopy(GOOD)
    doc["fit"] = fit
    expect_error(doc, tmp_path, *fragments)


def test_fit_soft_and_forward_select_their_trials(tmp_path):
    """A soft target joins a sea-trial fit with its record's own sigma; an unknown trial named
    in fit.soft or fit.forward is one UserError naming the key."""
    from shipident.identification.data import fit_selection

    doc = copy.deepcopy(GOOD)
    doc["trials"][1]["measured"].append(
        {"quantity": "advance_m", "value": 3.0, "unit": "L", "kind": "simulation",
         "source": "a simulation", "sigma_pct": 30})
    doc["fit"] = {"soft": ["tc:advance_m"]}
    trials, data, _ = fit_selection(load(doc, tmp_path))
    soft = [d for d in data if d.kind == "simulation"]
    assert [(d.trial, d.quantity) for d in soft] == [("tc", "advance_m")]
    assert soft[0].sigma == pytest.approx(0.3 * 300.0)  # 3 L of the 100 m ship, 30 %
    for key in ("soft", "forward"):
        doc["fit"] = {key: ["nope:advance_m" if key == "soft" else "nope"]}
        with pytest.raises(UserError, match=f"fit: field '{key}': .*no trial 'nope'"):
            fit_selection(load(doc, tmp_path))
