"""Own ships (docs/cli.md, "Own ships"): a user's trial file is accepted wherever a ship name
is, and its particulars are the ones its ship is built with."""

import json
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
import yaml

from shipident.cli import main
from shipident.errors import ShipidentWarning, TrialDataError
from shipident.identification.fitting import fit
from shipident.ships import load_ship, ship_data, ship_for
from shipident.synth import synth_trialset, write_synth
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration

SHIPPED = Path(__file__).resolve().parent.parent / "trialdata"
#: no model of kvlcc2_l7 reads B_m: a file that scales it is warned (test_unread_particulars...)
UNREAD_B = pytest.mark.filterwarnings("ignore:.*particulars B_m are read by no model")


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def _copy(tmp_path, name="kvlcc2_l7", scale=None, drop=(), edit=None, stem=None):
    """A user's copy of a shipped trial file, its Lpp_m and B_m scaled by `scale`."""
    doc = yaml.safe_load((SHIPPED / f"{name}.yaml").read_text(encoding="utf-8"))
    stem = stem or f"my_{name}"
    doc["name"] = stem
    if scale is not None:
        for key in ("Lpp_m", "B_m"):
            doc["particulars"][key]["value"] *= scale
    for key in drop:
        del doc["particulars"][key]
    if edit:
        edit(doc)
    path = tmp_path / f"{stem}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    return path


def _td(capsys, ship):
    code, out, err = run(capsys, "simulate", ship, "turn:35", "--json")
    assert code == 0, err
    return json.loads(out)["metrics"]["tactical_diameter_m"]


@UNREAD_B
def test_simulate_file_honours_its_particulars(capsys, tmp_path):
    builtin = _td(capsys, "kvlcc2_l7")
    same = _td(capsys, _copy(tmp_path, stem="same"))
    scaled = _td(capsys, _copy(tmp_path, scale=1.2, stem="scaled"))
    assert same == builtin  # bit for bit
    assert abs(scaled / builtin - 1) > 0.05  # a 20 % longer and wider hull turns wider


def test_omitted_particulars_take_the_builtin_values(capsys, tmp_path):
    path = _copy(tmp_path, drop=("HR_m", "AR_m2"))
    data = ship_data(load_trialset(path))
    builtin = ship_data("kvlcc2_l7")
    assert data.particulars == builtin.particulars
    assert data.origins["HR_m"] == data.origins["AR_m2"] == "built-in"
    assert data.origins["Lpp_m"] == "file"
    assert _td(capsys, path) == _td(capsys, "kvlcc2_l7")
    code, out, _ = run(capsys, "params", path)
    assert code == 0
    assert "particulars from the built-in ship kvlcc2_l7: HR_m, AR_m2" in out
    code, out, _ = run(capsys, "params", path, "--json")
    rec = json.loads(out)
    assert rec["particulars"]["HR_m"]["origin"] == "built-in"
    assert rec["particulars"]["B_m"]["origin"] == "file"
    assert {"ship", "case", "parameters"} <= set(rec)  # the contract's fields stay


def test_shipped_file_is_the_cached_builtin_ship():
    ts = load_trialset("kvlcc2_l7")
    assert ship_for(ts) is load_ship("kvlcc2_l7")


@pytest.fixture(scope="module")
def synth_files(tmp_path_factory):
    """A synthetic turn of the built-in ship, and the same file with Lpp_m and B_m scaled."""
    d = tmp_path_factory.mktemp("own")
    doc = synth_trialset("kvlcc2_l7", ["turn:35"], quantities=["tactical_diameter_m"],
                         overrides={"N_r": -0.055})
    same = Path(write_synth(doc, str(d / "synth_same.yaml")))
    for key in ("Lpp_m", "B_m"):
        doc["particulars"][key]["value"] *= 1.2
    scaled = Path(write_synth(doc, str(d / "synth_scaled.yaml")))
    return same, scaled


@UNREAD_B
def test_fit_file_honours_its_particulars(synth_files):
    same, scaled = synth_files
    opts = {"free": ["N_r"], "kinds": ["simulation"], "convex_start": False}
    builtin = fit(str(same), ship=load_ship("kvlcc2_l7"), **opts)
    own = fit(str(same), **opts)
    other = fit(str(scaled), **opts)
    assert own.parameters["N_r"].value == builtin.parameters["N_r"].value  # bit for bit
    assert own.residuals[0]["fitted"] == builtin.residuals[0]["fitted"]
    assert other.parameters["N_r"].value != builtin.parameters["N_r"].value
    # the prior's tactical diameter of the larger hull differs: the fit starts elsewhere
    assert abs(other.chi2 - builtin.chi2) > 1e-6


@UNREAD_B
def test_predict_of_a_fit_rebuilds_from_its_file(capsys, synth_files, tmp_path):
    _, scaled = synth_files
    out = tmp_path / "fit"
    code, _, err = run(capsys, "fit", scaled, "--free", "N_r", "--kinds", "simulation",
                       "--out", out, "--json")
    assert code == 0, err
    code, text, err = run(capsys, "predict", out, "turn:35", "--json")
    assert code == 0, err
    predicted = json.loads(text)["metrics"]["tactical_diameter_m"]["value"]
    rec = json.loads((out / "fit.json").read_text())
    assert rec["trialset_file"] == str(scaled)
    fitted = [r["fitted"] for r in rec["residuals"] if r["quantity"] == "tactical_diameter_m"]
    assert predicted == pytest.approx(fitted[0], rel=1e-3)


@UNREAD_B
def test_compare_file_honours_its_particulars(capsys, synth_files):
    same, scaled = synth_files
    code, a, _ = run(capsys, "compare", same, "--json")
    code2, b, _ = run(capsys, "compare", scaled, "--json")
    assert code == code2 == 0
    assert json.loads(a)[0]["model"] != json.loads(b)[0]["model"]


def test_trials_show_refuses_an_unknown_ship(capsys, tmp_path):
    def rename(doc):
        doc["ship"] = "my_tanker"
    path = _copy(tmp_path, edit=rename)
    for argv in (("trials", "show", path), ("fit", path, "--free", "N_r"), ("compare", path),
                 ("params", path), ("simulate", path, "turn:35")):
        code, out, err = run(capsys, *argv)
        assert code == 1, argv
        lines = err.strip().splitlines()
        assert len(lines) == 1, err
        assert str(path) in lines[0] and "field 'ship'" in lines[0] and "my_tanker" in lines[0]
        assert "kvlcc2_l7" in lines[0]  # names the known ships


@UNREAD_B
def test_synth_file_keeps_its_ship_and_particulars(capsys, tmp_path):
    src = _copy(tmp_path, scale=1.2)
    out = tmp_path / "twin.yaml"
    code, _, err = run(capsys, "synth", src, "--manoeuvres", "turn:35", "--set", "N_r=-0.05",
                       "--out", out)
    assert code == 0, err
    doc = yaml.safe_load(out.read_text())
    mine = yaml.safe_load(src.read_text())
    assert doc["ship"] == "kvlcc2_l7" and doc["name"] == "twin"
    assert doc["particulars"] == mine["particulars"]
    assert "N_r=-0.05" in doc["sources"]["synth"]
    assert "N_r" not in json.dumps(doc["particulars"])
    td = [q["value"] for q in doc["trials"][0]["measured"]
          if q["quantity"] == "tactical_diameter_m"]
    code, text, _ = run(capsys, "simulate", src, "turn:35", "--set", "N_r=-0.05", "--json")
    assert td[0] == json.loads(text)["metrics"]["tactical_diameter_m"]


def test_a_fit_of_a_set_with_cases_needs_a_case(capsys, tmp_path):
    def no_case(doc):
        del doc["fit"]["case"]
    path = _copy(tmp_path, name="herso1", edit=no_case)
    for argv in (("fit", path), ("study", "loo", path, "--out", tmp_path / "loo")):
        code, _, err = run(capsys, *argv)
        assert code == 1, argv
        assert "--case" in err and "fit.case" in err and len(err.strip().splitlines()) == 1
    assert load_trialset("herso1").fit["case"] == 1  # the shipped set names its calibration
    assert load_trialset("herso1").fit_case() == 1
    assert load_trialset("herso1").fit_case(3) == 3


@pytest.mark.parametrize("case, problem", [(9, "must be one of the set's cases"),
                                           ("one", "must be one of the set's cases"),
                                           (True, "must be one of the set's cases")])
def test_fit_case_is_validated(tmp_path, case, problem):
    def bad(doc):
        doc["fit"]["case"] = case
    with pytest.raises(TrialDataError) as info:
        load_trialset(_copy(tmp_path, name="herso1", edit=bad))
    assert "field 'case'" in str(info.value) and problem in str(info.value)


def test_fit_case_needs_a_set_with_cases(tmp_path):
    def bad(doc):
        doc["fit"] = {"case": 1, "free": ["N_r"]}
    with pytest.raises(TrialDataError, match="the set has no cases"):
        load_trialset(_copy(tmp_path, edit=bad))


def test_unread_particulars_are_named_in_a_warning(capsys, tmp_path):
    def extra(doc):
        doc["particulars"]["bilge_keel_m"] = {"value": 0.1, "assumed": "a test"}
    path = _copy(tmp_path, scale=1.2, edit=extra)
    with pytest.warns(ShipidentWarning) as record:
        ship_for(load_trialset(path))
    messages = [str(w.message) for w in record]
    assert len(messages) == 1
    assert str(path) in messages[0] and "B_m, bilge_keel_m" in messages[0]
    assert "Lpp_m" not in messages[0]  # read by the builder
    # an unchanged copy (its B_m and Cb are the built-in ship's) is not warned about
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ship_for(load_trialset(_copy(tmp_path, stem="unchanged")))
    # on the command line: one line on stderr, and the command goes on
    cli = _copy(tmp_path, scale=1.1, edit=extra, stem="cli")
    proc = subprocess.run([sys.executable, "-m", "shipident", "simulate", str(cli), "turn:35"],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, proc.stderr
    assert "ShipidentWarning" in lines[0] and "B_m, bilge_keel_m" in lines[0]


def test_the_documented_unread_particulars_are_the_builders(tmp_path):
    """docs/trial-files.md lists, per ship, the particulars of its shipped file no model reads;
    a copy changing every one of them is warned about exactly those."""
    from shipident.models.ships import build
    text = (SHIPPED.parent / "docs" / "trial-files.md").read_text(encoding="utf-8")
    for name in ("kvlcc2_l7", "roro1", "catamaran", "herso1"):
        data = ship_data(name, 1 if name == "herso1" else None)
        build(data)
        unread = sorted(set(data.particulars) - data.read)
        row = next(ln for ln in text.splitlines() if ln.startswith(f"| `{name}`"))
        assert all(f"`{k}`" in row for k in unread), (name, unread, row)
        assert row.count("`") // 2 - row.split("|")[1].count("`") // 2 == len(unread), row


@UNREAD_B
def test_predict_refuses_a_fit_whose_file_is_gone(capsys, tmp_path):
    doc = synth_trialset("kvlcc2_l7", ["turn:35"], quantities=["tactical_diameter_m"])
    for key in ("Lpp_m", "B_m"):
        doc["particulars"][key]["value"] *= 1.2
    path = Path(write_synth(doc, str(tmp_path / "gone.yaml")))
    out = tmp_path / "fit"
    code, _, err = run(capsys, "fit", path, "--free", "N_r", "--kinds", "simulation",
                       "--out", out, "--json")
    assert code == 0, err
    path.unlink()
    code, _, err = run(capsys, "predict", out, "turn:35")
    assert code == 1 and "gone.yaml" in err and "is gone" in err


@UNREAD_B
def test_study_file_honours_its_particulars(synth_files, tmp_path):
    from shipident.studies import particulars_sensitivity
    same, scaled = synth_files
    opts = {"free": ["N_r"], "kinds": ["simulation"]}
    a = particulars_sensitivity(str(same), ["Lpp_m"], 5.0, str(tmp_path / "a"), **opts)
    b = particulars_sensitivity(str(scaled), ["Lpp_m"], 5.0, str(tmp_path / "b"), **opts)
    nominal = [r["runs"][0]["parameters"]["N_r"]["value"] for r in (a, b)]
    assert nominal[0] != nominal[1]
    direct = fit(str(scaled), **opts).parameters["N_r"].value
    assert nominal[1] == direct  # the study's nominal fit is the fit of the file
