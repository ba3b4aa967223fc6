"""Input that once gave a traceback, a hang or a silent wrong answer (issue 17): each is now
refused with one line naming the file, field or option, and the contract's exit code."""

import json
import time

import pytest
import yaml

from shipident.cli import main
from shipident.errors import ManoeuvreError, TrialDataError, UserError
from shipident.fitrecord import check_fit_record
from shipident.limits import check_metrics
from shipident.trials import load_trialset, parse_trialset
from shipident.yamlload import MAX_DEPTH, LimitedLoader, PyLimitedLoader, YamlLimitError, load_yaml

KVLCC2_L7 = "kvlcc2_l7"


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return code, out, err


def shipped_doc(name=KVLCC2_L7):
    """The shipped trial file of the KVLCC2 L7, with one measured overshoot added."""
    with open(load_trialset(name).file, encoding="utf-8") as fh:
        doc = yaml.safe_load(fh)
    doc["trials"][0]["measured"] = [
        {"quantity": "overshoot_deg", "index": 1, "value": 10.0, "unit": "deg",
         "kind": "simulation", "source": "S1", "sigma": 1.0}]
    return doc


def write(tmp_path, doc, name=KVLCC2_L7):
    path = tmp_path / f"{name}.yaml"
    path.write_text(doc if isinstance(doc, str) else yaml.safe_dump(doc, sort_keys=False))
    return str(path)


# -- YAML limits --------------------------------------------------------------------------------
def test_alias_bomb_is_refused_quickly_naming_the_limit():
    lines = ["a0: &a0 [1, 2, 3, 4, 5, 6, 7, 8, 9]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 10)]
    start = time.process_time()
    with pytest.raises(TrialDataError, match="expands .* to more than .* nodes"):
        parse_trialset("\n".join(lines) + "\nconditions: *a9\n", "bomb.yaml")
    assert time.process_time() - start < 5.0  # CPU seconds; it took 150 s and 1.5 GB before


def test_duplicate_key_is_refused_with_its_line():
    with pytest.raises(TrialDataError, match=r"at line 2: duplicate key 'schema'"):
        parse_trialset("schema: 1\nschema: 2\n", "dup.yaml")


@pytest.mark.parametrize("loader", [LimitedLoader, PyLimitedLoader])
def test_c_and_python_loaders_get_the_same_limits(loader):
    bomb = "a0: &a0 [1, 2]\n" + "".join(
        f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]\n" for i in range(1, 10))
    for text, error in ((bomb, YamlLimitError), ("[" * 3000 + "]" * 3000, yaml.YAMLError),
                        ("a: 1\na: 2\n", yaml.YAMLError), ("x: " + "7" * 500, yaml.YAMLError)):
        with pytest.raises(error):
            load_yaml(text, loader)
    assert load_yaml("a: [1, {b: 2}]", loader) == {"a": [1, {"b": 2}]}


def test_merge_keys_still_work():
    assert load_yaml("base: &b {a: 1}\nx: {<<: *b, a: 2}\n")["x"] == {"a": 2}


@pytest.mark.parametrize("text, fragment", [
    ("[" * 200 + "]" * 200, f"nests deeper than {MAX_DEPTH} levels"),
    ("a: " + "1" * 5000, "an integer of 5000 digits"),
    ("&a [*a]", "an alias that contains itself"),
])
def test_hostile_documents_are_refused(text, fragment):
    with pytest.raises(TrialDataError, match=fragment):
        parse_trialset(text, "hostile.yaml")


def test_a_long_value_is_cut_in_the_message(tmp_path):
    doc = shipped_doc()
    doc["trials"][0]["conditions"] = {"u0": ["x" * 10_000] * 100}
    path = write(tmp_path, doc)
    with pytest.raises(UserError) as info:
        load_trialset(path)
    assert len(str(info.value)) - len(path) < 500  # the value itself has a million characters


# -- the fit section --------------------------------------------------------------------------
@pytest.mark.parametrize("fit, fragment", [
    ({"priors": {"No_such": {"std": 0.1}}}, "field 'priors.No_such': ship 'kvlcc2_l7' has no "
                                            "parameter 'No_such'"),
    ({"free": ["N_r", "Nope"]}, "field 'free': ship 'kvlcc2_l7' has no parameter 'Nope'"),
    ({"priors": {"N_r": {"mean": "big", "std": 0.1}}}, "priors.N_r.mean': must be a number"),
    ({"priors": {"N_r": {"std": "0.1"}}}, "priors.N_r.std': must be a number"),
    ({"priors": {"u0:nope": {"mean": 1.0, "std": 0.1}}}, "priors.u0:nope': names no trial"),
    ({"priors": {"u0:T1": {"mean": "fast", "std": 0.1}}}, "priors.u0:T1.mean'"),
    ({"forward": ["nope"]}, "field 'forward': no trial 'nope'"),
    ({"soft": ["T1:stop_time_s"]}, "field 'soft': 'T1:stop_time_s'"),
])
def test_fit_section_is_validated(tmp_path, fit, fragment):
    doc = shipped_doc()
    doc["trials"][0]["id"] = "T1"
    doc["fit"] = fit
    with pytest.raises(TrialDataError) as info:
        load_trialset(write(tmp_path, doc))
    assert fragment in str(info.value)


def test_unknown_top_level_key_is_refused_but_x_keys_hold_anchors(tmp_path):
    doc = shipped_doc()
    doc["trails"] = []
    with pytest.raises(TrialDataError, match=r"top level: unknown keys \['trails'\]"):
        load_trialset(write(tmp_path, doc))
    del doc["trails"]
    doc["x-approach"] = {"u0": "1.179 m/s"}
    assert load_trialset(write(tmp_path, doc)).ship == KVLCC2_L7


def test_tiny_default_sigma_of_the_fit_section_is_refused(tmp_path):
    doc = shipped_doc()
    del doc["trials"][0]["measured"][0]["sigma"]
    doc["fit"] = {"sigma": {"overshoot_deg": 1e-300}}
    with pytest.raises(TrialDataError, match="field 'sigma.overshoot_deg': 1e-300 is below"):
        load_trialset(write(tmp_path, doc))


def test_tiny_sigma_is_refused_naming_trial_and_field(tmp_path):
    doc = shipped_doc()
    doc["trials"][0]["measured"][0]["sigma"] = 1e-300
    with pytest.raises(TrialDataError) as info:
        load_trialset(write(tmp_path, doc))
    tid = doc["trials"][0]["id"]
    assert f"trial {tid}" in str(info.value) and "field 'sigma'" in str(info.value)


# -- fit.json ---------------------------------------------------------------------------------
@pytest.mark.parametrize("rec, field", [
    ({"parameters": {}, "free": []}, "ship"),
    ({"ship": KVLCC2_L7, "parameters": {"N_r": 1}, "free": ["N_r"]}, "parameters.N_r"),
    ({"ship": KVLCC2_L7, "parameters": {}, "free": ["N_r"]}, "parameters"),
    ({"ship": KVLCC2_L7, "parameters": 3, "free": 5}, "free"),
    ({"ship": KVLCC2_L7, "parameters": {}, "free": [], "solver": 1}, "solver"),
    ({"ship": KVLCC2_L7, "parameters": {"N_r": {"value": 1}}, "free": ["N_r"]},
     "parameters.N_r.prior"),
    ({"ship": KVLCC2_L7, "parameters": {"N_r": {"value": 1, "prior": {"mean": 1, "std": 1}}},
      "free": ["N_r"], "covariance": {"matrix": [[1, 2]]}}, "covariance.matrix"),
    ({"ship": KVLCC2_L7, "parameters": {}, "free": [], "residuals": [{"trial": 1}]},
     "residuals[0]"),
])
def test_malformed_fit_record_names_the_field(rec, field):
    with pytest.raises(UserError, match=f"fit.json: field '{field}'".replace("[", r"\[")):
        check_fit_record(rec, "fit.json")


def test_report_and_predict_refuse_a_malformed_fit_json(tmp_path, capsys):
    (tmp_path / "fit.json").write_text(json.dumps(
        {"parameters": {"N_r": 1}, "free": ["N_r"], "solver": {"success": True},
         "ship": KVLCC2_L7}))
    for argv in (["report", str(tmp_path)], ["predict", str(tmp_path), "turn:35"]):
        code, _, err = run(capsys, *argv)
        assert code == 1 and "parameters.N_r" in err and err.count("\n") == 1


# -- the command line's options (refused before anything is simulated) -------------------------
@pytest.mark.parametrize("argv, fragment", [
    (["simulate", KVLCC2_L7, "turn:35", "--set", "u0=3"], "give it as --u0"),
    (["simulate", KVLCC2_L7, "turn:35", "--set", "rudder_rate=3"], "--rudder-rate"),
    (["synth", KVLCC2_L7, "--manoeuvres", "", "--out", "x.yaml"], "--manoeuvres"),
    (["synth", KVLCC2_L7, "--manoeuvres", " , ", "--out", "x.yaml"], "at least one manoeuvre"),
    (["predict", "nowhere", "turn:35", "--samples", "0"], "--samples: 0 must be at least 1"),
    (["predict", "nowhere", "turn:35", "--samples", "-3"], "--samples"),
    (["compare", KVLCC2_L7, "--samples", "0"], "--samples"),
    (["simulate", KVLCC2_L7, "turn:35", "--rudder-rate", "-1e308"], "--rudder-rate: -1e+308"),
    (["simulate", KVLCC2_L7, "turn:35", "--u0", "-inf"], "--u0: value must be finite"),
    (["simulate", KVLCC2_L7, "turn:35", "--rpm", "1940/600"],
     "--rpm: ship 'kvlcc2_l7' has one shaft, got 2 values (1940/600)"),
    (["fit", KVLCC2_L7, "--prior-weight", "nan"], "--prior-weight"),
    (["study", "particulars", KVLCC2_L7, "--vary", "Lpp_m", "--step", "-5", "--out", "d"],
     "--step"),
])
def test_bad_options_exit_1_naming_the_option(capsys, argv, fragment):
    code, _, err = run(capsys, *argv)
    assert code == 1, err
    assert fragment in err and err.count("\n") == 1, err


# -- physical ranges relative to the ship ----------------------------------------------------
def test_metrics_outside_physical_ranges_end_the_run(kvlcc2_l7):
    for metrics in ({"speed_loss_pct": -1.7e20}, {"speed_loss_pct": 130.0},
                    {"advance_m": float("nan")}, {"tactical_diameter_m": 1e6},
                    {"overshoot_deg": [3.0, float("inf")]}):
        with pytest.raises(ManoeuvreError, match="physical ranges"):
            check_metrics(kvlcc2_l7, "turn:35", metrics)
    check_metrics(kvlcc2_l7, "turn:35", {"speed_loss_pct": 40.0, "advance_m": 22.0})
