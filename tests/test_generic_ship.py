"""A ship from its particulars (`ship: mmg`, docs/trial-files.md "Your own ship"): the
estimates, the one builder it shares with the built-in MMG ships, Froude similarity, a
synthetic twin recovered by a fit, the template, and the bad-input messages."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from shipident.cli import main
from shipident.cli_own import TEMPLATES
from shipident.errors import ShipidentWarning
from shipident.identification.fitting import fit
from shipident.models.estimates import (
    BSERIES_FIT_POINTS,
    HOLTROP_PARTICULARS,
    HULL_ESTIMATES,
    PROPELLER_ESTIMATES,
    bseries_quadratic,
    fujii_f_alpha,
)
from shipident.models.generic import BSERIES_PARTICULARS, MMG_REQUIRED, MODEL_KEYS
from shipident.models.openwater import BSeries
from shipident.ships import load_ship, ship_for
from shipident.simulation import simulate
from shipident.synth import synth_trialset, write_synth
from shipident.trials import load_trialset, parse_trialset

pytestmark = pytest.mark.integration

KVLCC2_FILE = load_trialset("kvlcc2_l7").file
#: the built-in parameters that come from particulars (x_G, D_P, eta, A_R) or a formula of them
FROM_PARTICULARS = ("x_G", "D_P", "eta", "A_R", "tau_R")


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


def _doc(model=None, drop=(), extra=None):
    """kvlcc2_l7.yaml made a generic ship (a B4-50 P/D 0.7 propeller unless `model` says)."""
    doc = yaml.safe_load(Path(KVLCC2_FILE).read_text(encoding="utf-8"))
    doc["ship"] = "mmg"
    doc["particulars"].update({k: {"value": v, "assumed": "a test"} for k, v in
                               (("Z_blades", 4), ("PD", 0.7), ("AEA0", 0.5))})
    doc["particulars"].update(extra or {})
    for k in drop:
        del doc["particulars"][k]
    doc.pop("model")  # the built-in ship's parameter values: estimates unless `model` says
    if model is not None:
        doc["model"] = model
    return doc


def _write(tmp_path, doc, stem="own"):
    doc = dict(doc, name=stem)
    path = tmp_path / f"{stem}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    return path


# -- the estimates -----------------------------------------------------------------------------

def test_fujii_formula_and_bseries_quadratic():
    # f_alpha = 6.13 L/(L + 2.25): at L = 2.25 exactly half of 6.13; -> 6.13 as L -> infinity
    assert fujii_f_alpha(1.5, 1.0) == pytest.approx(6.13 / 2, rel=1e-15)
    assert fujii_f_alpha(1e4, 1.0) == pytest.approx(6.13, rel=1e-6)
    k0, k1, k2, rms, jmax = bseries_quadratic(4, 0.5, 0.7)
    prop = BSeries(4, 0.5, 0.7)
    J = np.linspace(0, jmax, BSERIES_FIT_POINTS)
    fit_kt = k0 + k1 * J + k2 * J**2
    exact = np.array([float(prop.K_T(j)) for j in J])
    # the series is nearly quadratic over 0..J_max: the fit stays within 0.005 of K_T (about
    # 2 % of K_T(0) = 0.25) and its rms is what it reports
    assert np.max(np.abs(fit_kt - exact)) < 5e-3
    assert rms == pytest.approx(np.sqrt(np.mean((fit_kt - exact) ** 2)), rel=1e-12)
    assert k0 > 0 and k1 < 0  # thrust at bollard, falling with advance


#: KVLCC2 L7 MMG values (models/ships.py, the public transcriptions of Yasukawa & Yoshimura
#: 2015) against which the estimates from the ship's particulars are checked
KVLCC2 = {p.name: p.value for p in load_ship("kvlcc2_l7").params}


def test_estimates_of_kvlcc2_within_their_priors(tmp_path):
    """Every estimate of the KVLCC2 7 m model whose regression covers it (no validity note)
    lies within 3 prior stds of the published value; those outside their range carry a note
    (KVLCC2's Cb 0.81 is beyond Yoshimura & Masumoto's 0.51-0.65)."""
    ship = ship_for(load_trialset(_write(tmp_path, _doc())))
    inside, noted = [], []
    for p in ship.params:
        if p.origin not in ("estimate", "default") or p.std is None:
            continue
        z = (p.value - KVLCC2[p.name]) / p.std
        (noted if p.validity else inside).append((p.name, z))
    assert len(inside) >= 15 and all(abs(z) < 3 for _, z in inside), inside
    assert {"Y_vvv", "t_R", "a_H"} <= {n for n, _ in noted}
    # the published values this set reproduces closely (documented in docs/trial-files.md)
    p = ship.params
    assert p["epsilon"].value == pytest.approx(1.09, rel=0.01)  # 1.0861
    assert p["kappa"].value == pytest.approx(0.50, rel=0.02)  # 0.5064
    assert p["t_P"].value == pytest.approx(0.220, abs=0.01)  # 0.2238 (Holtrop & Mennen)
    assert p["N_v"].value == pytest.approx(-0.137, rel=0.05)  # -0.1314 (Kijima)
    assert p["R_0"].value == pytest.approx(0.022, rel=0.1)  # 0.0205 (Holtrop & Mennen)


def test_yoshimura_formulas_as_documented(tmp_path):
    """The YM2012 values are the documented formulas of the particulars (a transcription
    guard: L/B = 7/1.27, Cb = 0.81, c = Cb B/L, k = 2d/L)."""
    ship = ship_for(load_trialset(_write(tmp_path, _doc({"hull": "yoshimura"}))))
    LB, Cb, k = 7 / 1.27, 0.81, 2 * 0.46 / 7
    c = Cb / LB
    p = {q.name: q.value for q in ship.params}
    assert p["Y_vrr"] == pytest.approx(-(0.26 * (1 - Cb) * LB + 0.11), rel=1e-12)
    assert p["Y_vvv"] == pytest.approx(-(0.185 * LB + 0.48), rel=1e-12)
    assert p["N_r"] == pytest.approx(-0.54 * k + k**2, rel=1e-12)
    assert p["Y_v"] == pytest.approx(-(0.5 * math.pi * k + 1.4 * c), rel=1e-12)
    assert p["a_H"] == pytest.approx(3.6 * c, rel=1e-12)
    assert p["kappa"] == pytest.approx(0.55 / (2.26 - 1.82 * (1 - p["w_P0"])), rel=1e-12)
    assert p["w_P0"] == pytest.approx(0.5 * Cb - 0.05, rel=1e-12)


def test_given_particulars_replace_the_holtrop_inputs(tmp_path):
    base = ship_for(load_trialset(_write(tmp_path, _doc(), "a")))
    wetted = {"S_m2": {"value": 15.0, "source": "a test"}}
    other = ship_for(load_trialset(_write(tmp_path, _doc(extra=wetted), "b")))
    # R ~ S (friction and correlation parts): a larger wetted surface, a larger R_0
    assert other.params["R_0"].value > base.params["R_0"].value * 1.05
    assert "S_m2 = 15 (given)" in other.params["R_0"].source
    assert "(estimate)" in base.params["R_0"].source


# -- one builder ---------------------------------------------------------------------------------

def test_every_value_given_reproduces_the_builtin_ship(tmp_path):
    """With every MMG value of kvlcc2_l7 in model.values (and its particulars), ship: mmg is
    the built-in ship: identical parameters and bit-identical metrics (the same builder)."""
    values = {n: v for n, v in KVLCC2.items() if n not in FROM_PARTICULARS}
    # no B-series particulars: a quadratic propeller does not read them (they would be warned)
    doc = _doc({"propeller": "quadratic", "values": values}, drop=BSERIES_PARTICULARS)
    # no estimate is made: the particulars only the estimates read are named as unread
    with pytest.warns(ShipidentWarning, match="particulars B_m, Cb are read by no model"):
        ship = ship_for(load_trialset(_write(tmp_path, doc)))
    builtin = load_ship("kvlcc2_l7")
    assert ship.params.names == builtin.params.names
    assert np.array_equal(ship.params.values, builtin.params.values)
    assert all(ship.params[n].origin == "given" for n in values)
    for spec in ("turn:35", "zigzag:20/20"):
        assert simulate(ship, spec).metrics == simulate(builtin, spec).metrics  # bit for bit


def test_froude_scaled_ship_scales_lengths(tmp_path):
    """Every parameter non-dimensional (R_0 given: the Holtrop estimate depends on the Reynolds
    number), a ship scaled by lam run at Froude-scaled speed, revolutions and rudder rate (and
    the servo lag 0.02 L/U that scales with them) turns lam times wider, to 1e-4 (measured:
    2e-15 for the turn, 6e-9 for the zig-zag overshoots)."""
    lam = 40.0
    model = {"values": {"R_0": 0.022}}
    small = _doc(model)
    big = _doc(model)
    scale = {"Lpp_m": lam, "B_m": lam, "T_m": lam, "xG_m": lam, "Dp_m": lam, "HR_m": lam,
             "AR_m2": lam**2, "volume_m3": lam**3, "speed_m_s": math.sqrt(lam),
             "rudder_rate_deg_s": 1 / math.sqrt(lam)}
    for k, f in scale.items():
        big["particulars"][k]["value"] *= f
    s, b = (ship_for(load_trialset(_write(tmp_path, d, n))) for d, n in ((small, "s"),
                                                                          (big, "b")))
    u0, rps = s.U_service, s.self_propulsion_rps(s.U_service)
    turn_s = simulate(s, "turn:35", u0=u0, rps=rps).metrics
    turn_b = simulate(b, "turn:35", u0=u0 * math.sqrt(lam), rps=rps / math.sqrt(lam)).metrics
    for name in ("advance_m", "transfer_m", "tactical_diameter_m", "turning_diameter_m"):
        assert turn_b[name] / (lam * turn_s[name]) == pytest.approx(1, abs=1e-4), name
    assert turn_b["drift_angle_deg"] == pytest.approx(turn_s["drift_angle_deg"], abs=1e-3)
    zz_s = simulate(s, "zigzag:20/20", u0=u0, rps=rps).metrics
    zz_b = simulate(b, "zigzag:20/20", u0=u0 * math.sqrt(lam), rps=rps / math.sqrt(lam)).metrics
    assert np.allclose(zz_b["overshoot_deg"], zz_s["overshoot_deg"], rtol=1e-4)


def test_synthetic_twin_of_a_generic_ship_is_recovered(tmp_path):
    """A synth table of a generic ship (truth: three hull derivatives moved 10-20 % from their
    estimates) is fitted back within 1 % (noise-free, prior weight 0)."""
    src = _write(tmp_path, _doc())
    truth = {"N_r": -0.060, "Y_v": -0.36, "N_v": -0.15}
    doc = synth_trialset(str(src), ["turn:35", "zigzag:20/20"], overrides=truth)
    assert doc["ship"] == "mmg"
    path = write_synth(doc, str(tmp_path / "twin.yaml"))
    res = fit(path, free=list(truth), kinds=["simulation"], prior_weight=0.0)
    assert res.solver.success, res.solver
    for name, value in truth.items():
        assert res.parameters[name].value == pytest.approx(value, rel=0.01), name
    # the fit started from the estimates' own priors
    ship = ship_for(load_trialset(src))
    assert res.parameters["N_r"].prior_std == pytest.approx(ship.params["N_r"].std, rel=1e-12)


# -- the file and the commands --------------------------------------------------------------------

def test_params_file_json_has_the_contract_shape(capsys, tmp_path):
    path = _write(tmp_path, _doc({"values": {"N_r": -0.05, "t_P": {"value": 0.21,
                                                                    "source": "report 123"}}}))
    code, out, err = run(capsys, "params", path, "--json")
    assert code == 0, err
    rec = json.loads(out)
    assert {"ship", "case", "parameters", "particulars", "file", "notes"} <= set(rec)
    assert rec["N_r"]["origin"] == "given" and rec["N_r"]["value"] == -0.05
    assert rec["t_P"]["source"] == "report 123"
    assert rec["Y_v"]["origin"] == "estimate" and rec["Y_v"]["bounds"] == [None, 0.0]
    assert rec["k_zG"]["origin"] == "default"
    assert rec["Y_vvv"]["validity"].startswith("outside the range of Yoshimura")
    for name in (r["name"] for r in rec["parameters"]):
        assert {"value", "unit", "bounds", "source", "origin", "validity"} <= set(rec[name])
    assert any("Cb = 0.81" in n for n in rec["notes"])
    code, text, _ = run(capsys, "params", path)
    assert code == 0 and "note: model validity: outside the range" in text
    code, out, _ = run(capsys, "simulate", path, "turn:35", "--json")
    assert code == 0 and any("model validity" in n for n in json.loads(out)["notes"])


def test_template_loads_and_simulates_as_printed(capsys, tmp_path):
    code, text, _ = run(capsys, "ship", "template", "mmg")
    assert code == 0 and text == TEMPLATES["mmg"]
    for name in (*MMG_REQUIRED, *BSERIES_PARTICULARS, *HOLTROP_PARTICULARS, *MODEL_KEYS,
                 *HULL_ESTIMATES, *PROPELLER_ESTIMATES, "volume_m3", "displacement_t",
                 "speed_kn", "speed_m_s"):
        assert name in text, name
    path = tmp_path / "my_ship.yaml"
    path.write_text(text, encoding="utf-8")
    ts = load_trialset(path)
    code, out, err = run(capsys, "simulate", path, ts.trials[0].manoeuvre, "--json")
    assert code == 0, err
    assert json.loads(out)["metrics"]["tactical_diameter_m"] > 2 * 320  # a 320 m tanker
    code, _, err = run(capsys, "ship", "template", "tanker")
    assert code == 1 and "unknown kind 'tanker'" in err and "mmg" in err


def test_synth_keeps_the_model_section(capsys, tmp_path):
    model = {"hull": "clarke", "values": {"t_P": {"value": 0.21, "source": "report 123"}}}
    src = _write(tmp_path, _doc(model))
    out = tmp_path / "twin.yaml"
    code, _, err = run(capsys, "synth", src, "--manoeuvres", "turn:35", "--set", "N_r=-0.05",
                       "--out", out)
    assert code == 0, err
    doc = yaml.safe_load(out.read_text())
    assert doc["ship"] == "mmg" and doc["model"] == model  # the truth is not in model.values
    assert "N_r=-0.05" in doc["sources"]["synth"]
    assert doc["particulars"] == yaml.safe_load(src.read_text())["particulars"]


BAD = [
    ("missing particular", {"drop": ("Cb",)}, ["'Cb'", "'mmg'"]),
    ("missing b_series particular", {"drop": ("PD",)}, ["PD", "b_series"]),
    ("unknown kind", {"ship": "mmgx"}, ["'mmgx'", "generic kinds: mmg", "kvlcc2_l7"]),
    ("unknown kind with a model", {"ship": "mmgx", "model": {"hull": "kijima"}},
     ["'mmgx'", "generic kinds: mmg"]),
    ("block coefficient", {"Cb": 1.3}, ["Cb = 1.3", "(0, 1)"]),
    ("unknown hull", {"model": {"hull": "holtrop"}}, ["'holtrop'", "kijima, clarke"]),
    ("unknown propeller", {"model": {"propeller": "kaplan"}}, ["'kaplan'", "b_series"]),
    ("unknown model key", {"model": {"engine": "x"}}, ["'engine'", "hull, propeller, values"]),
    ("unknown parameter", {"model": {"values": {"N_rr": 0.1}}}, ["'N_rr'", "N_r, N_vvv"]),
    ("bad value", {"model": {"values": {"N_r": "small"}}}, ["values.N_r", "number"]),
    ("out of bounds", {"model": {"values": {"N_r": 0.05}}}, ["values.N_r", "[-inf, 0]"]),
    ("quadratic without k", {"model": {"propeller": "quadratic", "values": {"k_0": 0.3}}},
     ["quadratic", "k_1, k_2"]),
]


@pytest.mark.parametrize("what, change, words", BAD, ids=[b[0] for b in BAD])
def test_bad_input_is_one_line_exit_1(capsys, tmp_path, what, change, words):
    doc = _doc(change.get("model"), drop=change.get("drop", ()))
    if "Cb" in change:
        doc["particulars"]["Cb"]["value"] = change["Cb"]
    if "ship" in change:
        doc["ship"] = change["ship"]
    path = _write(tmp_path, doc)
    for argv in (("simulate", path, "turn:35"), ("params", path)):
        code, _, err = run(capsys, *argv)
        lines = err.strip().splitlines()
        assert code == 1 and len(lines) == 1, (what, err)
        assert str(path) in lines[0] and all(w in lines[0] for w in words), (what, lines[0])


def test_builtin_ships_carry_the_validity_notes_of_their_kinds():
    """Every built-in ship is built by a generic kind now, so it carries the kind's validity
    notes: herso1's prismatic coefficient is beyond Holtrop & Mennen's 0.85, the KVLCC2
    model (every MMG value given, no estimate made) has none; a second `model:` key in a
    trial file is refused, naming the line."""
    assert load_ship("kvlcc2_l7").validity == []
    (note,) = load_ship("herso1").validity
    assert "Holtrop & Mennen" in note and "0.85" in note
    text = Path(load_trialset("herso1").file).read_text(encoding="utf-8") + "model: {}\n"
    with pytest.raises(Exception, match="duplicate key 'model'"):
        parse_trialset(text)


def test_generic_kind_by_name_points_to_the_template(capsys):
    code, _, err = run(capsys, "simulate", "mmg", "turn:35")
    assert code == 1 and "generic ship kind" in err and "ship template mmg" in err
