"""Components a trial file's `model:` adds with their particulars (docs/trial-files.md,
"Components"): a bow thruster on `ship: mmg` and on a built-in ship of that kind."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from shipident.cli import main
from shipident.cli_own import TEMPLATES
from shipident.ships import load_ship, ship_for
from shipident.simulation import simulate
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration


def _file(tmp_path, text):
    path = tmp_path / "own.yaml"
    path.write_text(text)
    return path


def _with_thruster(bt):
    """The mmg template with a bow thruster `bt` in its model: section."""
    doc = yaml.safe_load(TEMPLATES["mmg"])
    doc["model"]["bow_thruster"] = bt
    doc["name"] = "own"
    return yaml.safe_dump(doc)


def _turn_at_rest(ship, b, seconds=60.0, h=0.5):
    """Heading (rad) after `seconds` at rest, rudder amidships, no revolutions, the bow
    thruster at `b` (RK4)."""
    x = np.asarray(ship.initial_state(0.0), dtype=float)
    u = ship.controls(0.0, 0.0, bow_thruster=b)
    f = lambda y: np.asarray(ship.xdot(y, u), dtype=float).ravel()  # noqa: E731
    for _ in range(int(seconds / h)):
        k1 = f(x)
        k2 = f(x + 0.5 * h * k1)
        k3 = f(x + 0.5 * h * k2)
        k4 = f(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x[ship.state_names.index("psi")]


def test_bow_thruster_turns_a_ship_at_rest_to_starboard(tmp_path):
    ship = ship_for(load_trialset(str(_file(tmp_path, _with_thruster(
        {"force_kN": 300.0, "x_m": 150.0, "source": "a test"})))))
    assert ship.params["BT_T_max"].value == 300e3 and ship.params["x_BT"].source == "a test"
    starboard, port = _turn_at_rest(ship, 1.0), _turn_at_rest(ship, -1.0)
    assert starboard > math.radians(0.5) and port == pytest.approx(-starboard, rel=1e-6)


def test_bow_thruster_on_a_built_in_ship(tmp_path):
    """A user's file naming kvlcc2_l7 adds one; the ship is otherwise the built-in one."""
    doc = yaml.safe_load(Path(load_trialset("kvlcc2_l7").file).read_text(encoding="utf-8"))
    doc["name"] = "own"
    doc["model"] = {"bow_thruster": {"force_kN": 0.01, "x_m": 3.2}}
    ship = ship_for(load_trialset(str(_file(tmp_path, yaml.safe_dump(doc)))))
    base = load_ship("kvlcc2_l7")
    assert all(ship.params[p.name].value == p.value for p in base.params)
    assert _turn_at_rest(ship, 1.0) > 0


@pytest.mark.parametrize("bt, words", [
    ({"force_kN": 300.0}, ["bow_thruster", "'x_m'", "force_kN, x_m, source"]),
    ({"force_kN": 300.0, "x_m": 150.0, "power_kW": 1.0}, ["power_kW", "known: force_kN"]),
    ({"force_kN": -1.0, "x_m": 150.0}, ["force_kN", "positive"]),
])
def test_bad_bow_thruster_is_one_line(tmp_path, capsys, bt, words):
    path = _file(tmp_path, _with_thruster(bt))
    assert main(["params", str(path)]) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and str(path) in err and all(w in err for w in words), err


def test_unknown_component_names_the_known_ones(tmp_path, capsys):
    doc = yaml.safe_load(TEMPLATES["mmg"])
    doc["model"]["stern_thruster"] = {"force_kN": 1.0}
    doc["name"] = "own"
    path = _file(tmp_path, yaml.safe_dump(doc))
    assert main(["params", str(path)]) == 1
    err = capsys.readouterr().err.strip()
    assert "stern_thruster" in err and "bow_thruster" in err and "\n" not in err, err


#: the inland template's rudder particulars as a `rudder:` component
INLAND_RUDDER = {"rudder_type": "type", "n_rudders": "blades", "AR_m2": "area_m2",
                 "HR_m": "height_m", "rudder_rate_deg_s": "rate_deg_s",
                 "delta_max_deg": "max_deg"}


def _inland_with_rudder(tmp_path, **change):
    doc = yaml.safe_load(TEMPLATES["inland"])
    rudder = {INLAND_RUDDER[k]: doc["particulars"].pop(k)["value"] for k in INLAND_RUDDER}
    doc["model"]["rudder"] = {**rudder, **change}
    doc["name"] = "own"
    return ship_for(load_trialset(str(_file(tmp_path, yaml.safe_dump(doc)))))


def test_rudder_component_is_the_rudder_particulars_and_its_type_matters(tmp_path):
    """inland: the seed-002 rudder written as a component is the ship of the template (the
    same parameters); a fishtail rudder (models/inland.py: 1.3 x the lift of a conventional
    profile, kept to a larger angle) has the larger rudder side force at hard over, at the
    start of the turn (its larger drag slows the ship in the turn: the tactical diameter is
    not a clean sign)."""
    doc = yaml.safe_load(TEMPLATES["inland"])
    doc["name"] = "own"
    tpl = ship_for(load_trialset(str(_file(tmp_path, yaml.safe_dump(doc)))))
    (tmp_path / "a").mkdir()
    same = _inland_with_rudder(tmp_path / "a")
    assert np.array_equal(same.params.values, tpl.params.values)
    (tmp_path / "b").mkdir()
    fish = _inland_with_rudder(tmp_path / "b", type="fishtail profile")
    assert fish.params["rudder_CL_stall"].value > same.params["rudder_CL_stall"].value

    def yaw_moment_at_hard_over(ship):
        x = np.asarray(ship.initial_state(ship.U_service), dtype=float)
        x[ship.state_names.index("delta")] = math.radians(35.0)
        u = ship.controls(math.radians(35.0), **ship.operation.full_ahead(ship))
        return float(np.asarray(ship.xdot(x, u), dtype=float).ravel()[2])

    r_conv, r_fish = yaw_moment_at_hard_over(same), yaw_moment_at_hard_over(fish)
    assert r_fish / r_conv > 1.1  # the same sign (to port or starboard), larger
    assert simulate(fish, "turn:35").metrics["tactical_diameter_m"] > 0  # simulates


def test_rudder_component_for_mmg_larger_rudder_turns_tighter(tmp_path):
    doc = yaml.safe_load(TEMPLATES["mmg"])
    doc["name"] = "own"
    names = {"AR_m2": "area_m2", "HR_m": "span_m", "rudder_rate_deg_s": "rate_deg_s",
             "rudder_max_deg": "max_deg"}
    rudder = {names[k]: doc["particulars"].pop(k)["value"] for k in names}
    doc["model"]["rudder"] = rudder
    small = ship_for(load_trialset(str(_file(tmp_path, yaml.safe_dump(doc)))))
    doc["model"]["rudder"] = {**rudder, "area_m2": 1.5 * rudder["area_m2"]}
    (tmp_path / "b").mkdir()
    big = ship_for(load_trialset(str(_file(tmp_path / "b", yaml.safe_dump(doc)))))
    assert big.params["A_R"].value == 1.5 * small.params["A_R"].value
    assert (simulate(big, "turn:35").metrics["tactical_diameter_m"]
            < simulate(small, "turn:35").metrics["tactical_diameter_m"])


def test_rudder_given_twice_or_incomplete_is_one_line(tmp_path, capsys):
    doc = yaml.safe_load(TEMPLATES["inland"])
    doc["name"] = "own"
    doc["model"]["rudder"] = {"type": "Jenckel type", "blades": 4, "area_m2": 10.0,
                              "height_m": 1.8, "rate_deg_s": 4.0, "max_deg": 35.0}
    path = _file(tmp_path, yaml.safe_dump(doc))
    assert main(["params", str(path)]) == 1
    err = capsys.readouterr().err.strip()
    assert "rudder" in err and "one place" in err and "\n" not in err, err
    del doc["model"]["rudder"]["height_m"]
    for k in INLAND_RUDDER:
        doc["particulars"].pop(k)
    path.write_text(yaml.safe_dump(doc))
    assert main(["params", str(path)]) == 1
    err = capsys.readouterr().err.strip()
    assert "'height_m'" in err and "\n" not in err, err


def _template_with_thruster(kind, tmp_path, bt=None, hulls=2):
    """The template of `kind` (the waterjet monohull's with hulls=1) with a bow thruster `bt`
    in its model: section (none without)."""
    from shipident.cli_own import MONOHULL_TEMPLATE

    doc = yaml.safe_load(MONOHULL_TEMPLATE if hulls == 1 else TEMPLATES[kind])
    if bt is not None:
        doc["model"]["bow_thruster"] = bt
    doc["name"] = "own"
    tmp_path.mkdir()
    return ship_for(load_trialset(str(_file(tmp_path, yaml.safe_dump(doc)))))


@pytest.mark.parametrize("kind, hulls", [("twin_screw", 2), ("waterjet", 2), ("waterjet", 1),
                                         ("inland", 2)])
def test_bow_thruster_on_every_kind(tmp_path, kind, hulls):
    """The same component (BowThruster, the same particulars) on twin_screw, waterjet (either
    hull count) and inland, where it replaces the assumed one: listed by params, and it turns
    the ship at rest the way it pushes, port and starboard alike."""
    bt = {"force_kN": 50.0, "x_m": 20.0, "source": "a test"}
    base = _template_with_thruster(kind, tmp_path / "a", hulls=hulls)
    ship = _template_with_thruster(kind, tmp_path / "b", bt, hulls=hulls)
    names = ("BT_T_max", "x_BT", "BT_f_inf", "BT_u_ref")
    if kind == "inland":  # the assumed 24 kN thruster is replaced, not doubled
        assert base.params["BT_T_max"].value == 24e3 and ship.params.names == base.params.names
    else:
        assert not set(names) & set(base.params.names)
        assert ship.params.names == base.params.names + names
    assert ship.params["BT_T_max"].value == 50e3 and ship.params["x_BT"].value == 20.0
    assert ship.params["x_BT"].source == "a test" and "bow_thruster" in ship.control_names
    assert all(ship.params[p.name].value == p.value for p in base.params
               if p.name not in names)
    starboard, port = _turn_at_rest(ship, 1.0, 20.0), _turn_at_rest(ship, -1.0, 20.0)
    assert starboard > math.radians(0.1) and port == pytest.approx(-starboard, rel=1e-6)
    # the thruster alone turns it: with the control at 0 the heading stays
    assert abs(_turn_at_rest(ship, 0.0, 20.0)) < 1e-12
