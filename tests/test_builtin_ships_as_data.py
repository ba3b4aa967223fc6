"""The built-in ships as data (docs/trial-files.md, "The built-in ships are ship files"): a
built-in ship built by a generic kind from its own trial file's `model:` section has the
parameter set its Python builder gave (tests/data/builtin_params.json, recorded from those
builders: values, units, bounds, sources, prior stds), and a user's file naming it may change
its parameter values in `model.values`."""

import json
from pathlib import Path

import pytest
import yaml

from shipident.models.ships import BUILTIN_KINDS
from shipident.ships import load_ship, ship_data, ship_for
from shipident.simulation import simulate
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration

RECORDED = json.loads((Path(__file__).parent / "data" / "builtin_params.json").read_text())


def _rows(ship):
    return {p.name: {"value": p.value, "unit": p.unit, "bounds": [p.lo, p.hi],
                     "source": p.source, "prior_std": p.std} for p in ship.params}


@pytest.mark.parametrize("name", sorted(BUILTIN_KINDS))
def test_parameter_set_is_the_python_builders(name):
    cases = sorted(ship_data(name).cases) or [None]
    for case in cases:
        assert _rows(load_ship(name, case)) == RECORDED[f"{name}/{case}"]


@pytest.mark.parametrize("name", sorted(BUILTIN_KINDS))
def test_shipped_file_names_its_kind_and_every_value_has_a_source(name):
    model = load_trialset(name).model
    assert model["kind"] == BUILTIN_KINDS[name]
    # roro2 and catamaran give none: every parameter is their kind's estimate
    assert all(e["source"] for e in model["values"].values())


def _user_file(tmp_path, ship, model):
    """A copy of `ship`'s shipped file with its own `model:` section."""
    doc = yaml.safe_load(Path(load_trialset(ship).file).read_text(encoding="utf-8"))
    path = tmp_path / "own.yaml"
    path.write_text(yaml.safe_dump({**doc, "name": "own", "model": model}))
    return load_trialset(str(path))


def test_user_file_changes_one_value_of_a_built_in_ship(tmp_path):
    base = load_ship("kvlcc2_l7")
    own = ship_for(_user_file(tmp_path, "kvlcc2_l7",
                              {"values": {"N_r": {"value": -0.06, "source": "a test"}}}))
    for p in own.params:
        if p.name == "N_r":
            assert (p.value, p.source, p.origin) == (-0.06, "a test", "given")
        else:
            assert p.value == base.params[p.name].value, p.name


@pytest.mark.parametrize("ship, model, words", [
    ("kvlcc2_l7", {"kind": "twin_screw"}, ["kind", "'mmg'", "twin_screw"]),
    ("herso1", {"kind": "mmg"}, ["kind", "'inland'", "mmg"]),
    ("kvlcc2_l7", {"values": {"N_x": 1.0}}, ["values.N_x", "no parameter"]),
])
def test_bad_model_of_a_built_in_ship_is_one_line(tmp_path, ship, model, words):
    with pytest.raises(Exception) as info:
        _user_file(tmp_path, ship, model)
    text = str(info.value)
    assert "\n" not in text and all(w in text for w in words), text


def test_roro1_is_an_mmg_ship_with_a_plant(tmp_path):
    """roro1's file is of the generic kind `mmg` with seed 001's plant (`plant:`) and the RoRo
    family's estimates (`hull: seed001`): a copy naming `ship: mmg` is the same ship, its
    parameter values and its turn and crash stop bit for bit (the one path), and the shipped
    ship's metrics are the regression table's (tests/regression, to its 1e-9)."""
    model = load_trialset("roro1").model
    assert model["hull"] == "seed001" and model["plant"]["engine"] == "2-stroke"
    assert model["plant"]["crash_stop_program"] == "fitted"
    doc = yaml.safe_load(Path(load_trialset("roro1").file).read_text(encoding="utf-8"))
    path = tmp_path / "own.yaml"
    doc["particulars"].pop("Cb")  # roro1 reads none (its estimates take volume / (L B T))
    path.write_text(yaml.safe_dump({**doc, "name": "own", "ship": "mmg"}))
    own, base = ship_for(load_trialset(str(path))), load_ship("roro1")
    assert own.params.names == base.params.names
    assert list(own.params.values) == list(base.params.values)
    assert own.operation.csp_default and base.operation.csp_default
    for spec in ("turn:35", "crashstop"):
        assert simulate(own, spec).metrics == simulate(base, spec).metrics, spec
