"""Operating conditions and rudder orders outside the ship's physical ranges (issue 17): the
command line refuses them (exit 1) naming the option and the ship's limit; these build and
simulate a ship, so they are integration tests."""

import pytest

from shipident.cli import main
from shipident.limits import REFUSE_BEYOND_RUDDER_LIMIT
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


def test_the_api_clips_unless_told_to_refuse():
    """The Python API keeps clipping (the regression table records the catamaran's turn:35 at
    its 30 deg limit); with the switch the command line sets, it refuses."""
    assert simulate("kvlcc2_l7", "turn:90").metrics == simulate("kvlcc2_l7", "turn:35").metrics
    token = REFUSE_BEYOND_RUDDER_LIMIT.set(True)
    try:
        with pytest.raises(Exception, match="beyond the limit"):
            simulate("kvlcc2_l7", "turn:90")
    finally:
        REFUSE_BEYOND_RUDDER_LIMIT.reset(token)


def test_a_current_within_range_still_runs(capsys):
    assert main(["simulate", "kvlcc2_l7", "turn:35", "--current", "0.2@90", "--json"]) == 0
