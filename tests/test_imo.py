"""IMO MSC.137(76) limits, criteria rows and applicability (shipident.imo).

Lengths and speeds are chosen so that L/V is an exact binary number where a boundary is tested
(300/30 = 10, 300/10 = 30, 200/10 = 20), so "exactly at the boundary" means exactly.
"""

import pytest

from shipident.errors import UserError
from shipident.imo import applicability, imo_criteria, imo_limits

# --------------------------------------------------------------------------- limits

@pytest.mark.parametrize("L, V, first, second", [
    (300.0, 30.003, 10.0, 25.0),                        # L/V = 9.999 s: below 10, fixed
    (300.0, 30.0, 10.0, 25.0),                          # L/V = 10 s exactly: formula, = 10/25
    (300.0, 29.997, 5 + 0.5 * 300 / 29.997, 17.5 + 0.75 * 300 / 29.997),  # just above 10 s
    (200.0, 10.0, 15.0, 32.5),                          # L/V = 20 s
    (300.0, 10.001, 5 + 0.5 * 300 / 10.001, 17.5 + 0.75 * 300 / 10.001),  # just below 30 s
    (300.0, 10.0, 20.0, 40.0),                          # L/V = 30 s exactly: fixed
    (300.0, 9.999, 20.0, 40.0),                         # above 30 s
    (100.0, 1.0, 20.0, 40.0),                           # L/V = 100 s
])
def test_overshoot_limits(L, V, first, second):
    lim = imo_limits(L, V)
    assert lim["L_over_V_s"] == pytest.approx(L / V, rel=1e-15)
    assert lim["overshoot_10_first_deg"] == pytest.approx(first, rel=1e-14)
    assert lim["overshoot_10_second_deg"] == pytest.approx(second, rel=1e-14)
    assert lim["overshoot_20_first_deg"] == 25.0


def test_overshoot_limits_just_inside_outside_differ_from_clamps():
    # the tests above would pass with the formula used everywhere were it not for these
    assert imo_limits(300.0, 30.003)["overshoot_10_first_deg"] == 10.0  # formula: 9.9995
    assert imo_limits(300.0, 29.997)["overshoot_10_first_deg"] > 10.0
    assert imo_limits(300.0, 9.999)["overshoot_10_second_deg"] == 40.0  # formula: 40.0025
    assert imo_limits(300.0, 10.001)["overshoot_10_second_deg"] < 40.0


def test_length_limits():
    lim = imo_limits(200.0, 8.0)
    assert lim["advance_m"] == 900.0
    assert lim["tactical_diameter_m"] == 1000.0
    assert lim["initial_turning_track_m"] == 500.0
    assert lim["stopping_track_reach_m"] == 3000.0
    assert lim["stopping_track_reach_max_m"] == 4000.0


@pytest.mark.parametrize("L, V", [(0.0, 8.0), (-5.0, 8.0), (200.0, 0.0), (float("nan"), 8.0),
                                  (200.0, float("inf")), ("long", 8.0)])
def test_bad_length_or_speed(L, V):
    with pytest.raises(UserError):
        imo_limits(L, V)


# --------------------------------------------------------------------------- criteria rows

def rows_by(rows):
    return {(r["criterion"], r["spec"]): r for r in rows}


def test_exactly_at_limit_passes_with_zero_margin():
    L, V = 200.0, 10.0  # L/V = 20 s: 10/10 limits 15 and 32.5 deg
    rows = rows_by(imo_criteria(L, V, {
        "turn:35": {"advance_m": 900.0, "tactical_diameter_m": 1000.0},
        "zigzag:10/10": {"initial_turning_track_m": 500.0, "overshoot_deg": [15.0, 32.5, 3.0]},
        "zigzag:20/20": {"overshoot_deg": [25.0]},
        "crashstop": {"track_reach_m": 3000.0},
    }))
    assert len(rows) == 7
    for r in rows.values():
        assert r["passed"] is True, r
        assert r["margin"] == 0.0, r
        assert r["value"] == r["limit"]


def test_just_above_limit_fails():
    L, V = 200.0, 10.0
    eps = 1e-9
    rows = rows_by(imo_criteria(L, V, {
        "turn:35": {"advance_m": 900.0 + eps, "tactical_diameter_m": 1000.0 + eps},
        "zigzag:10/10": {"initial_turning_track_m": 500.0 + eps,
                         "overshoot_deg": [15.0 + eps, 32.5 + eps]},
        "zigzag:20/20": {"overshoot_deg": [25.0 + eps]},
        "crashstop": {"track_reach_m": 3000.0 + eps},
    }))
    assert len(rows) == 7
    for r in rows.values():
        assert r["passed"] is False, r
        assert r["margin"] < 0, r
        assert r["margin"] == pytest.approx(-eps, abs=1e-11)


def test_row_fields_and_units():
    rows = rows_by(imo_criteria(250.0, 12.5, {  # L/V = 20 s
        "turn:35": {"advance_m": 800.0, "tactical_diameter_m": 900.0},
        "zigzag:10/10": {"initial_turning_track_m": 400.0, "overshoot_deg": [6.0, 12.0]},
        "crashstop": {"track_reach_m": 3000.0},
    }))
    for r in rows.values():
        assert set(r) >= {"criterion", "spec", "value", "unit", "limit", "margin", "passed",
                          "note"}
        assert r["margin"] == pytest.approx(r["limit"] - r["value"])
        assert r["applies"] is True
    adv = rows[("advance", "turn:35")]
    assert (adv["unit"], adv["limit"], adv["margin"], adv["passed"]) == ("m", 1125.0, 325.0, True)
    first = rows[("overshoot_10_first", "zigzag:10/10")]
    assert first["unit"] == "deg"
    assert first["limit"] == 15.0
    stop = rows[("stopping_track_reach", "crashstop")]
    assert stop["limit"] == 3750.0 and "20 L" in stop["note"]


def test_which_specs_are_assessed():
    turn = {"advance_m": 500.0, "tactical_diameter_m": 600.0}
    rows = imo_criteria(200.0, 8.0, {
        "turn:35": turn,
        "turn:-35": turn,                  # both sides, each checked
        "turn:40": turn,                   # more than 35 deg also counts
        "turn:20": turn,                   # below 35 deg: not assessed
        "zigzag:10/10,first=port": {"overshoot_deg": [5.0]},
        "zigzag:10/20": {"overshoot_deg": [5.0], "initial_turning_track_m": 1.0},  # not 10/10
        "zigzag:20/20,n=3": {"overshoot_deg": [9.0, 10.0]},
        "stop:idle,reverse@1600": {"track_reach_m": 1.0},  # not full astern
        "crashstop": {},                   # metric absent: no row
        "accel": {"max_speed_m_s": 10.0},
    })
    got = [(r["criterion"], r["spec"]) for r in rows]
    assert got == [
        ("advance", "turn:35"), ("tactical_diameter", "turn:35"),
        ("advance", "turn:-35"), ("tactical_diameter", "turn:-35"),
        ("advance", "turn:40"), ("tactical_diameter", "turn:40"),
        ("overshoot_10_first", "zigzag:10/10,first=port"),
        ("overshoot_20_first", "zigzag:20/20,n=3"),
    ]
    assert "port" in rows[2]["note"] and "35 deg or max rudder" in rows[2]["note"]


def test_missing_metrics_give_no_rows():
    assert imo_criteria(200.0, 8.0, {"turn:35": {"transfer_m": 300.0},
                                     "zigzag:10/10": {"execute_time_s": [5.0]}}) == []


def test_bad_spec_is_a_user_error():
    with pytest.raises(UserError):
        imo_criteria(200.0, 8.0, {"turning:35": {"advance_m": 1.0}})


# --------------------------------------------------------------------------- applicability

@pytest.mark.parametrize("L, hsc, applies", [
    (99.9, False, False), (100.0, False, True), (320.0, False, True),
    (100.0, True, False), (99.9, True, False),
])
def test_applicability(L, hsc, applies):
    a = applicability(L, hsc)
    assert a["applies"] is applies
    assert "1.2" in a["reason"]
    if not applies:
        assert ("high-speed" in a["reason"]) == hsc
        assert hsc or "100 m" in a["reason"]


def test_rows_outside_scope_are_flagged():
    rows = imo_criteria(60.0, 12.0, {"turn:35": {"advance_m": 100.0}}, high_speed_craft=True)
    assert len(rows) == 1
    assert rows[0]["applies"] is False and rows[0]["note"].startswith("not applicable")
    assert rows[0]["passed"] is True  # the numbers are still checked, for information


def test_a_ship_whose_rudder_stops_short_of_35_deg_is_assessed_at_its_limit():
    """MSC.137(76): 35 deg or the maximum rudder angle permissible; a 30-degree turn counts for
    a ship whose limit is 30 deg, and not for one that could turn at 35."""
    metrics = {"turn:30": {"advance_m": 100.0, "tactical_diameter_m": 120.0}}
    assessed = imo_criteria(60.0, 10.0, metrics, max_rudder_deg=30.0)
    assert {r["criterion"] for r in assessed} == {"advance", "tactical_diameter"}
    assert imo_criteria(60.0, 10.0, metrics) == []


def test_imo_band_takes_the_rows_element_and_its_gaussian_chance():
    """imo_band picks a list metric's element by the row's index, and P(value <= limit) is
    Phi(margin / std): 84.13 % one std inside the limit, 15.87 % one std beyond it, None
    without a std."""
    from shipident.report_data import imo_band

    bands = {"overshoot_deg": {"value": [8.0, 12.0], "std": [1.0, 2.0],
                               "std_parameters": [0.5, 1.0], "std_model": [None, 1.5]}}
    inside = imo_band(bands, {"metric": "overshoot_deg[1]", "margin": 2.0})
    assert inside["std"] == 2.0 and inside["std_parameters"] == 1.0
    assert inside["std_model"] == 1.5
    assert inside["p_within"] == pytest.approx(0.841344746, abs=1e-9)
    beyond = imo_band(bands, {"metric": "overshoot_deg[0]", "margin": -1.0})
    assert beyond["std_model"] is None
    assert beyond["p_within"] == pytest.approx(0.158655254, abs=1e-9)
    assert imo_band({}, {"metric": "advance_m", "margin": 1.0})["p_within"] is None
