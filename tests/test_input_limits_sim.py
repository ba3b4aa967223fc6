"""Operating conditions and rudder orders outside the ship's physical ranges (issue 17): the
command line refuses them (exit 1) naming the option and the ship's limit; these build and
simulate a ship, so they are integration tests."""

import pytest

from shipident.cli import main
from shipident.errors import UserError
from shipident.simulation import simulate

pytestmark = pytest.mark.integration


@pytest.mark.parametrize("argv, fragment", [
    (["turn:90"], "turn:90: a rudder angle of 90 deg is beyond the limit of ship 'kvlcc2_l7' "
                  "(35 deg)"),
    (["zigzag:40/10"], "beyond the limit of ship 'kvlcc2_l7' (35 deg)"),
    (["turn:35", "--current", "100@90"], "--current: 100 m/s is above 1 times the service "
                                         "speed"),
    (["turn:35", "--u0", "30"], "--u0: 30 m/s is above 2 times the service speed"),
    (["turn:35", "--rps", "-1"], "--rps: ship 'kvlcc2_l7' makes no steady headway at rps = -1"),
])
def test_out_of_range_runs_are_refused(capsys, argv, fragment):
    code = main(["simulate", "kvlcc2_l7", *argv])
    _, err = capsys.readouterr()
    assert code == 1 and fragment in err and "n_cmd" not in err, err


def test_the_api_refuses_a_rudder_angle_beyond_the_limit_too():
    """The Python API refuses like the command line: a clipped run would carry the spec's
    label (turn:90 run at 35 deg); at the limit itself the run goes ahead."""
    with pytest.raises(UserError, match=r"beyond the limit of ship 'kvlcc2_l7' \(35 deg\)"):
        simulate("kvlcc2_l7", "turn:90")
    with pytest.raises(UserError, match=r"\(30 deg\)"):
        simulate("catamaran", "turn:35")
    assert simulate("kvlcc2_l7", "turn:35").metrics["tactical_diameter_m"] > 0


def test_a_current_within_range_still_runs(capsys):
    assert main(["simulate", "kvlcc2_l7", "turn:35", "--current", "0.2@90", "--json"]) == 0
