"""The generic kind `ship: waterjet` (hulls: 2; docs/trial-files.md "Your own ship"): the seed-000
catamaran model family from a file's own particulars, by the builder of the built-in catamaran
(hulls: 1, the monohull: tests/test_waterjet_monohull.py)."""

import numpy as np
import pytest

from shipident.cli import main
from shipident.cli_own import TEMPLATES
from shipident.models.generic_waterjet import WATERJET_REQUIRED
from shipident.ships import load_ship, ship_for
from shipident.simulation import simulate
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration


def _write(tmp_path, stem="my_jet", replace=None):
    text = TEMPLATES["waterjet"].replace("name: my_jet\n", f"name: {stem}\n")
    for old, new in (replace or {}).items():
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / f"{stem}.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_template_ship_is_the_catamaran(tmp_path):
    """The template's numbers are the built-in catamaran's: the generic kind built from them
    is that ship, identical parameters and bit-identical metrics (the same builder)."""
    for name in WATERJET_REQUIRED:
        assert name in TEMPLATES["waterjet"], name
    ship = ship_for(load_trialset(_write(tmp_path)))
    cat = load_ship("catamaran")
    assert ship.params.names == cat.params.names
    assert np.array_equal(ship.params.values, cat.params.values)
    assert simulate(ship, "turn:30").metrics == simulate(cat, "turn:30").metrics  # bit for bit
    given = ship_for(load_trialset(_write(tmp_path, "b", {
        "  values: {}": "  values: {N_r: {value: -0.02, source: a test}}"})))
    assert given.params["N_r"].value == -0.02 and given.params["N_r"].origin == "given"


@pytest.mark.parametrize("what, replace, words", [
    ("three hulls", {"  hulls: 2 ": "  hulls: 3 "}, ["'hulls'", "(1, 2)"]),
    ("missing particular", {"  B_demi_m: {value: 2.8, source: example}": ""},
     ["'B_demi_m'", "'waterjet'"]),
])
def test_bad_waterjet_input_is_one_line_exit_1(capsys, tmp_path, what, replace, words):
    path = _write(tmp_path, replace=replace)
    code = main(["simulate", str(path), "turn:30"])
    lines = capsys.readouterr().err.strip().splitlines()
    assert code == 1 and len(lines) == 1, (what, lines)
    assert str(path) in lines[0] and all(w in lines[0] for w in words), (what, lines[0])
