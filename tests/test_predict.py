"""Prediction with a fitted model and `compare`: the contract's JSON and the uncertainty."""

import json

import pytest

from shipident.cli import main

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def fitted(tmp_path_factory, twin_fit):
    return twin_fit(tmp_path_factory.mktemp("pred"), "pred", ["turn:35", "zigzag:20/20"],
                    {"N_r": -0.04}, ["advance_m", "tactical_diameter_m", "overshoot_deg"],
                    noise={"advance_m": 0.3, "tactical_diameter_m": 0.3, "overshoot_deg": 1.0},
                    seed=3)


def test_predict_json_has_value_and_std(fitted, capsys):
    _, out = fitted
    capsys.readouterr()
    assert main(["predict", str(out), "turn:25", "--u0", "1.0", "--json"]) == 0
    rec = json.loads(capsys.readouterr().out)
    td = rec["metrics"]["tactical_diameter_m"]
    assert td["value"] > 0 and td["std"] > 0
    assert rec["steady_approach"] is True


def test_linearised_and_sampled_std_agree(fitted, capsys):
    _, out = fitted
    capsys.readouterr()
    main(["predict", str(out), "turn:35", "--json"])
    lin = json.loads(capsys.readouterr().out)["metrics"]["advance_m"]
    main(["predict", str(out), "turn:35", "--samples", "60", "--json"])
    smp = json.loads(capsys.readouterr().out)["metrics"]["advance_m"]
    # 60 draws estimate a std to about +-10 % (1/sqrt(2 N)); the map is nearly linear
    assert smp["std"] == pytest.approx(lin["std"], rel=0.35)


def test_compare_with_fit_reports_model_std(fitted, capsys):
    path, out = fitted
    capsys.readouterr()
    assert main(["compare", path, "--fit", str(out), "--json"]) == 0
    recs = json.loads(capsys.readouterr().out)
    adv = next(r for r in recs if r["quantity"] == "advance_m")
    assert adv["model_std"] > 0
    assert adv["difference"] == pytest.approx(adv["model"] - adv["target"])


def test_compare_without_fit_has_null_std(capsys):
    assert main(["compare", "kvlcc2_l7", "--json"]) == 0
    recs = json.loads(capsys.readouterr().out)
    assert all(r["model_std"] is None for r in recs)


def test_predict_refuses_a_failed_fit(tmp_path, capsys):
    (tmp_path / "fit.json").write_text(json.dumps({"free": [], "parameters": {},
                                                   "solver": {"success": False}}))
    assert main(["predict", str(tmp_path), "turn:35"]) == 1
    assert "did not succeed" in capsys.readouterr().err


def test_predict_refuses_setting_a_fitted_parameter(fitted, capsys):
    _, out = fitted
    assert main(["predict", str(out), "turn:35", "--set", "N_r=-0.05"]) == 1
    assert "N_r" in capsys.readouterr().err


def test_fitted_parameters_carry_over_to_another_case_as_ratios():
    """HERSO 1 retrofits: a parameter fitted on case 1 goes to case 2 as its ratio to the
    case-1 prior times the case-2 prior (the estimates carry what the retrofit changes)."""
    from shipident.predict import FittedModel
    from shipident.ships import load_ship

    p1 = load_ship("herso1", case=1).params
    p2 = load_ship("herso1", case=2).params
    name = "m_y"  # an empirical estimate that follows the lengthened hull
    assert p1[name].value != p2[name].value
    rec = {"ship": "herso1", "case": 1, "free": [name],
           "parameters": {name: {"value": 1.5 * p1[name].value,
                                 "prior": {"mean": p1[name].value, "std": 1.0}}},
           "covariance": {"matrix": [[4e-6]]}, "solver": {"success": True}}
    same = FittedModel(rec)
    assert same.values[0] == pytest.approx(1.5 * p1[name].value) and not same.carried_over
    other = FittedModel(rec, case=2)
    assert other.carried_over
    assert other.values[0] == pytest.approx(1.5 * p2[name].value, rel=1e-12)
    assert other.std[0] == pytest.approx(2e-3 * p2[name].value / p1[name].value, rel=1e-12)


def test_prediction_carries_a_fits_sign_change_warning(fitted, tmp_path, capsys):
    """A fit whose speed polynomial changes sign within its trials (fit.json
    verification.speed_dependence) marks every prediction made with it; a fit without one
    does not."""
    _, out = fitted
    capsys.readouterr()
    assert main(["predict", str(out), "turn:25", "--json"]) == 0
    assert not any("change sign" in n for n in json.loads(capsys.readouterr().out)["notes"])
    rec = json.loads((out / "fit.json").read_text())
    rec["verification"]["speed_dependence"] = {
        "N_r": {"froude_range": [0.1, 0.2], "fn_ref": 0.14, "factor_range": [-0.2, 1.1],
                "sign_change": True}}
    flipped = tmp_path / "flipped"
    flipped.mkdir()
    (flipped / "fit.json").write_text(json.dumps(rec))
    assert main(["predict", str(flipped), "turn:25", "--json"]) == 0
    notes = json.loads(capsys.readouterr().out)["notes"]
    assert any("N_r change sign within the Froude numbers" in n for n in notes)
