"""The seed ships' trial files hold the seed papers' numbers, as written, with their units.

Contract checked: `shipident.trials.load_trialset(NAME).records()` (the `shipident trials show
NAME --json` records of docs/cli.md) reports every number of the seed tables with
the unit as written, the right kind (sea trial or the paper's own simulation), and the target
converted to the registry unit (`L` = the set's Lpp_m, knots and km/h to m/s).

The seed numbers are hard-coded below, as text exactly as the seed prints them, each block
naming its seed file and table. Where the seed texts are present (the project's shared seeds
folder, ../shared/seeds from the repository root) a second test checks that those texts
occur, in table order, in the table's part of the seed file; outside CI the check is skipped
when the directory is absent, under CI=true a missing directory fails.
"""

import os
import re
from functools import cache
from pathlib import Path

import pytest

from shipident.trials import list_trialsets, load_trialset

SEEDS = Path(__file__).resolve().parents[2] / "shared" / "seeds"
SEED_FILES = {
    "000": "000_8c7952319df6bebf.txt",  # waterjet catamaran (Mou, Zou, Zhang)
    "001": "001_7b29706de6517052.txt",  # RoRo Ships 1 and 2 (Krüger, Haack 2004)
    "002": "002_fa17b9f124ba349a.txt",  # HERSO 1 inland vessel (Hargitai et al. 2019)
}
RECORD_KEYS = {"ship", "case", "trial", "manoeuvre", "conditions", "quantity", "index", "value",
               "unit", "target", "sigma", "kind", "source"}
KNOT = 1852.0 / 3600.0  # m/s per knot, by definition
KMH = 1.0 / 3.6  # m/s per km/h
REL = 1e-12  # conversions are exact products: only float round-off is allowed

# ---- seed 000 (000_8c7952319df6bebf.txt), waterjet catamaran --------------------------------
# Table 2: overshoot angles (deg) of the 30 deg zig-zag, 1st..5th, per engine RPM port/stbd.
CAT_TABLE2 = {"1940/1940": ("13", "5", "5", "7", "6"),
              "1000/1000": ("11", "17", "17", "18", "16")}
# Table 3: engine RPM, steering angle (each jet, deg), turning diameter (L).
CAT_TABLE3 = (("1940/1940", "30", "2.5"), ("1940/600", "0", "8"))
# Table 4: stopping from 1940/1940, idle then reverse at 1600 RPM: distance (L), time (s).
CAT_TABLE4 = {"sea_trial": ("1.5", "14"), "simulation": ("1.59", "11")}
CAT_TABLE4_RPM = ("1940", "1600")
# Sec. 5.3 items 4-5 (the paper's simulations, Figs. 8-11).
CAT_DISCUSSION = {"speed_loss_pct": "40", "lateral_speed_pct": "25", "yaw_rate_nd": "0.6",
                  "time_to_speed_s": "50"}
# Fig. 12-13 captions: current speed (m/s) @ direction (deg); waves height/length (m) @ dir.
CAT_CURRENT = ("1.5", "60")
CAT_WAVES = ("1", "15", "90")

# ---- seed 001 (001_7b29706de6517052.txt), RoRo Ships 1 and 2 ------------------------------
# Tables 2 and 3: particulars (volume and speed 'approx.').
RORO_PARTICULARS = {
    "roro1": {"Lpp_m": "189.692", "B_m": "26.50", "T_m": "6.95", "volume_m3": "20000",
              "speed_kn": "23"},
    "roro2": {"Lpp_m": "182.390", "B_m": "26.00", "T_m": "5.7", "volume_m3": "15,000",
              "speed_kn": "21.5"},
}
# Table 4: turning circle, (measured, simulated) in m.
RORO_TABLE4 = {"roro1": {"tactical_diameter_m": ("541", "502"), "advance_m": ("579", "524")},
               "roro2": {"tactical_diameter_m": ("537", "472"), "advance_m": ("444", "504")}}
# Sec. Turning Circle Simulation (Fig. 11): Ship 2 pitch, % of design, (outer, inner).
RORO2_PITCH = ("73", "82")
# Table 5: Ship 1 crash stop from 22.5 kn: (distance m, time s, zero pitch s); None: not given.
RORO1_U0_KN = "22.5"
RORO1_TABLE5 = {"csp_on": ("977", "171", "37"), "csp_off": ("1022", "174", "38"),
                "measured": ("955", None, "25")}
# Table 6: Ship 2 crash stop from 20.3 kn, and the text's what-if with a crash-stop program.
RORO2_U0_KN = "20.3"
RORO2_TABLE6 = {"simulated": ("775", "146", "40"), "measured": ("887", "188", None)}
RORO2_WITH_CSP_M = "742"

# ---- seed 002 (002_fa17b9f124ba349a.txt), MV HERSO 1 ---------------------------------------
# Table 1: main particulars, in table order.
HERSO_TABLE1 = (("LOA_m", "84.95"), ("Lpp_m", "83.50"), ("LWL_m", "84.50"), ("T_m", "2.70"),
                ("B_m", "9.5"), ("speed_km_h", "11"), ("displacement_t", "1977.5"),
                ("light_ship_t", "596.0"), ("cargo_t", "1381.5"), ("supplies_t", "130.8"),
                ("power_kW", "780"), ("rpm_max_rpm", "393"), ("Dp_m", "1.55"))
# Sec. 3 Option No. 2 and 3, Table 2: rudder area per case (m2), P/D, case 2 length (m).
HERSO_RUDDER_AREA = {1: "10.08", 3: "6.5", 4: "7.5"}
HERSO_PD = "1.175"
HERSO_CASE2_LOA = "101.45"
# Table 3: 1.5 km straight run: duration (s), max speed (km/h), average speed (km/h).
HERSO_TABLE3 = {1: ("280", "22.15", "19.29"), 2: ("330", "21.09", "16.39"),
                3: ("280", "21.98", "19.29"), 4: ("280", "22.21", "19.32"),
                5: ("299", "21.45", "18.06")}
# Table 4: turning circle: advance (m), tactical diameter (m), turning radius (m),
# speed decrease (%).
HERSO_TABLE4 = {1: ("250", "210", "82", "52"), 2: ("340", "351", "165", "30"),
                3: ("260", "240", "97", "46"), 4: ("270", "223", "87", "50"),
                5: ("270", "223", "76", "57")}


def num(text):
    return float(text.replace(",", ""))


@cache
def trialset(name):
    return load_trialset(name)


def records(name):
    return trialset(name).records()


def one(recs, **match):
    """The single record whose fields equal `match` (conditions compared key by key)."""
    cond = match.pop("conditions", {})
    found = [r for r in recs if all(r[k] == v for k, v in match.items())
             and all(r["conditions"].get(k) == v for k, v in cond.items())]
    assert len(found) == 1, f"{len(found)} records match {match} {cond}"
    return found[0]


def check(rec, text, unit, kind, source, target=None):
    """Value and unit as written, kind, source, and the registry-unit target."""
    assert rec["value"] == num(text), rec
    assert rec["unit"] == unit, rec
    assert rec["kind"] == kind, rec
    assert rec["source"].startswith(source), rec
    expected = num(text) if target is None else target
    assert rec["target"] == pytest.approx(expected, rel=REL), rec


def test_seed_sets_are_shipped_and_records_follow_the_contract():
    names = set(list_trialsets())
    assert {"catamaran", "roro1", "roro2", "herso1"} <= names
    for name, seed in (("catamaran", "000"), ("roro1", "001"), ("roro2", "001"),
                       ("herso1", "002")):
        ts = trialset(name)
        assert ts.name == name and ts.ship == name
        for rec in ts.records():
            assert RECORD_KEYS <= set(rec), rec
            if rec["quantity"] is not None:
                # every reported number names its seed
                assert rec["source"].startswith(f"seed {seed} "), rec


def test_no_shipped_trial_file_fits_a_trial_forward_or_drops_a_record():
    """Every record a shipped trial file fits (soft targets included) is fitted by multiple
    shooting: no `fit.forward` list, and no fitted quantity skipped as not expressible at a
    phase boundary."""
    from shipident.identification.data import fit_selection

    for name in list_trialsets():
        ts = load_trialset(name)
        if not ts.fit:
            continue
        assert not ts.fit.get("forward"), (name, ts.fit.get("forward"))
        for case in sorted(ts.cases) or [ts.fit_case(None)]:
            trials, data, skipped = fit_selection(ts, case)
            assert data and not skipped, (name, case, skipped)
            for key in ts.fit.get("soft") or ():
                tid, quantity = key.split(":", 1)
                if any(t.id == tid for t in trials):
                    assert any(d.trial == tid and d.quantity == quantity for d in data), key


# ---- catamaran ------------------------------------------------------------------------------

def test_catamaran_particulars_are_assumed_except_what_the_seed_gives():
    ts = trialset("catamaran")
    # The seed lost the vessel's particulars (seed README): they must be marked assumed.
    for name in ("Lpp_m", "B_m", "T_m", "displacement_t", "rho_kg_m3", "speed_kn", "power_kW"):
        p = ts.particulars[name]
        assert p.assumed and p.source is None, name
    # Seed 000 Tables 2-4: engines at 1940 RPM, reverse at 1600 RPM; two jets.
    assert ts.particular("rpm_max_rpm") == num(CAT_TABLE4_RPM[0])
    assert ts.particulars["rpm_max_rpm"].source.startswith("seed 000")
    assert ts.particular("rpm_reverse_rpm") == num(CAT_TABLE4_RPM[1])
    assert ts.particular("n_jets") == 2


def test_catamaran_table2_zigzag_overshoots():
    # seed 000 Table 2: sea-trial overshoots of the 30/30 zig-zag, 1st to 5th
    recs = records("catamaran")
    for rpm, overshoots in CAT_TABLE2.items():
        mine = [r for r in recs if r["quantity"] == "overshoot_deg"
                and r["conditions"].get("rpm") == rpm]
        assert len(mine) == len(overshoots)
        for i, text in enumerate(overshoots, start=1):
            rec = one(mine, index=i)
            assert rec["manoeuvre"] == "zigzag:30/30,n=5"
            check(rec, text, "deg", "sea_trial", "seed 000 Table 2")
            assert rec["sigma"] == pytest.approx(2.0)  # assumed measurement uncertainty, deg


def test_catamaran_table3_turning_diameters():
    # seed 000 Table 3: steady turning diameter in ship lengths, sea trial
    ts = trialset("catamaran")
    lpp = ts.particular("Lpp_m")
    for rpm, deflection, diameter in CAT_TABLE3:
        rec = one(ts.records(), quantity="turning_diameter_m", conditions={"rpm": rpm})
        assert rec["manoeuvre"] == f"turn:{deflection}"
        check(rec, diameter, "L", "sea_trial", "seed 000 Table 3", target=num(diameter) * lpp)
        assert rec["sigma"] == pytest.approx(0.05 * num(diameter) * lpp)  # assumed 5 %


def test_catamaran_table4_stopping():
    # seed 000 Table 4: from 1940/1940, idle then reverse at 1600 RPM; L and seconds
    ts = trialset("catamaran")
    lpp = ts.particular("Lpp_m")
    spec = f"stop:idle,reverse@{CAT_TABLE4_RPM[1]}"
    rpm = f"{CAT_TABLE4_RPM[0]}/{CAT_TABLE4_RPM[0]}"
    recs = [r for r in ts.records() if r["manoeuvre"] == spec]
    assert len(recs) == 4
    for kind, (distance, time) in CAT_TABLE4.items():
        rec = one(recs, quantity="track_reach_m", kind=kind, conditions={"rpm": rpm})
        check(rec, distance, "L", kind, "seed 000 Table 4", target=num(distance) * lpp)
        rec = one(recs, quantity="stop_time_s", kind=kind, conditions={"rpm": rpm})
        check(rec, time, "s", kind, "seed 000 Table 4")
    # the sea trial carries the assumed 10 % uncertainty; the paper's simulation none
    assert one(recs, quantity="stop_time_s", kind="sea_trial")["sigma"] == pytest.approx(1.4)
    assert one(recs, quantity="stop_time_s", kind="simulation")["sigma"] is None


def test_catamaran_discussion_and_off_design_cases():
    # seed 000 Sec. 5.3 items 4-5: the paper's own simulations of the full-speed 30 deg turn
    # (Fig. 8) and of the acceleration (Fig. 11); Figs. 12-13: turns with nothing measured.
    ts = trialset("catamaran")
    recs = ts.records()
    units = {"speed_loss_pct": "%", "lateral_speed_pct": "%", "yaw_rate_nd": "-",
             "time_to_speed_s": "s"}
    for quantity, text in CAT_DISCUSSION.items():
        rec = one(recs, quantity=quantity)
        check(rec, text, units[quantity], "simulation", "seed 000 Sec. 5.3")
        expected = "accel" if quantity == "time_to_speed_s" else "turn:30"
        assert rec["manoeuvre"] == expected
        assert rec["conditions"].get("rpm") == "1940/1940"
    speed, direction = CAT_CURRENT
    rec = one(recs, conditions={"current": f"{speed}@{direction}"})
    assert rec["quantity"] is None and rec["manoeuvre"] == "turn:30"
    assert ts.trial(rec["trial"]).conditions.current == (num(speed), num(direction))
    height, length, direction = CAT_WAVES
    rec = one(recs, conditions={"waves": f"{height}/{length}@{direction}"})
    assert rec["quantity"] is None and rec["manoeuvre"] == "turn:30"
    assert ts.trial(rec["trial"]).conditions.waves == (num(height), num(length), num(direction))


# ---- RoRo Ships 1 and 2 ---------------------------------------------------------------------

@pytest.mark.parametrize("name", ["roro1", "roro2"])
def test_roro_tables2_3_particulars(name):
    # seed 001 Table 2 (Ship 1) and Table 3 (Ship 2)
    ts = trialset(name)
    table = "seed 001 Table 2" if name == "roro1" else "seed 001 Table 3"
    for particular, text in RORO_PARTICULARS[name].items():
        assert ts.particular(particular) == num(text), particular
        assert ts.particulars[particular].source.startswith(table), particular
    assert ts.particular("n_shafts") == (1 if name == "roro1" else 2)
    assert ts.particular("rho_kg_m3") == 1025.0


def test_roro_table4_turning_circles():
    # seed 001 Table 4: tactical diameter and advance, measured and simulated, m
    for name, quantities in RORO_TABLE4.items():
        recs = records(name)
        for quantity, (measured, simulated) in quantities.items():
            for kind, text in (("sea_trial", measured), ("simulation", simulated)):
                rec = one(recs, quantity=quantity, kind=kind)
                assert rec["manoeuvre"].startswith("turn:")
                check(rec, text, "m", kind, "seed 001 Table 4")


def test_roro2_turn_pitch_outer_73_inner_82():
    # seed 001 Sec. Turning Circle Simulation (Fig. 11): outer 73 %, inner 82 % of design
    # pitch; the turn is to starboard, so the outer shaft is port: port first, [73, 82].
    recs = records("roro2")
    outer, inner = RORO2_PITCH
    for index, text in ((1, outer), (2, inner)):
        rec = one(recs, quantity="pitch_ratio_pct", index=index)
        assert rec["manoeuvre"].startswith("turn:")
        check(rec, text, "%", "simulation", "seed 001")
    turn = one(recs, quantity="pitch_ratio_pct", index=1)["manoeuvre"]
    assert float(turn.split(":")[1]) > 0  # a starboard turn, which makes port the outer shaft


def test_roro1_table5_crash_stop():
    # seed 001 Table 5: Ship 1 from 22.5 kn with and without the crash-stop program
    ts = trialset("roro1")
    recs = [r for r in ts.records() if r["manoeuvre"] == "crashstop"]
    columns = (("csp_on", "simulation", True), ("csp_off", "simulation", False),
               ("measured", "sea_trial", True))
    for column, kind, csp in columns:
        distance, time, zero_pitch = RORO1_TABLE5[column]
        trial_ids = set()
        for quantity, text, unit in (("track_reach_m", distance, "m"),
                                     ("stop_time_s", time, "s"),
                                     ("zero_pitch_time_s", zero_pitch, "s")):
            mine = [r for r in recs if r["quantity"] == quantity and r["kind"] == kind
                    and ts.trial(r["trial"]).conditions.csp is csp]
            if text is None:  # not given in the seed: must not be invented
                assert mine == []
                continue
            assert len(mine) == 1, (column, quantity)
            check(mine[0], text, unit, kind, "seed 001 Table 5")
            trial_ids.add(mine[0]["trial"])
        for tid in trial_ids:
            assert ts.trial(tid).conditions.given["u0"] == f"{RORO1_U0_KN} kn"
            assert ts.trial(tid).conditions.u0 == pytest.approx(11.575, rel=REL)
            assert ts.trial(tid).conditions.u0 == pytest.approx(num(RORO1_U0_KN) * KNOT, rel=REL)


def test_roro2_table6_crash_stop():
    # seed 001 Table 6: Ship 2 from 20.3 kn, no crash-stop program; the text's 742 m with one
    ts = trialset("roro2")
    recs = [r for r in ts.records() if r["manoeuvre"] == "crashstop"]
    for column, kind in (("simulated", "simulation"), ("measured", "sea_trial")):
        distance, time, zero_pitch = RORO2_TABLE6[column]
        for quantity, text, unit in (("track_reach_m", distance, "m"),
                                     ("stop_time_s", time, "s"),
                                     ("zero_pitch_time_s", zero_pitch, "s")):
            mine = [r for r in recs if r["quantity"] == quantity and r["kind"] == kind
                    and ts.trial(r["trial"]).conditions.csp is False]
            if text is None:
                assert mine == []
                continue
            assert len(mine) == 1, (column, quantity)
            check(mine[0], text, unit, kind, "seed 001 Table 6")
    with_csp = [r for r in recs if ts.trial(r["trial"]).conditions.csp is True]
    assert len(with_csp) == 1
    check(with_csp[0], RORO2_WITH_CSP_M, "m", "simulation", "seed 001")
    assert with_csp[0]["quantity"] == "track_reach_m"
    for rec in recs:
        cond = ts.trial(rec["trial"]).conditions
        assert cond.given["u0"] == f"{RORO2_U0_KN} kn"
        assert cond.u0 == pytest.approx(num(RORO2_U0_KN) * KNOT, rel=REL)


# ---- HERSO 1 --------------------------------------------------------------------------------

def test_herso_table1_particulars_and_fresh_water():
    # seed 002 Table 1; Sec. 3 for rudders and propeller
    ts = trialset("herso1")
    for name, text in HERSO_TABLE1:
        assert ts.particular(name) == num(text), name
        assert ts.particulars[name].source.startswith("seed 002 Table 1"), name
    assert ts.particular("rho_kg_m3") == 1000.0  # fresh water, Danube
    assert ts.particular("PD") == num(HERSO_PD)
    for case, text in HERSO_RUDDER_AREA.items():
        assert ts.particular("AR_m2", case=case) == num(text), case
    assert ts.particular("AR_m2", case=5) == num(HERSO_RUDDER_AREA[1])  # original rudders
    # case 2: lengthened by 101.45 - 84.95 = 16.50 m, same draught
    assert ts.particular("LOA_m", case=2) == num(HERSO_CASE2_LOA)
    assert ts.particular("Lpp_m", case=2) == pytest.approx(
        num("83.50") + num(HERSO_CASE2_LOA) - num("84.95"))
    assert ts.particular("T_m", case=2) == ts.particular("T_m")
    assert ts.particular("displacement_t", case=2) > ts.particular("displacement_t")
    assert ts.cases[2].changes["displacement_t"].assumed
    # the blade-number contradiction is recorded where the choice is made
    z = ts.particulars["Z_blades"]
    assert "5 bladed" in z.assumed and "Ka4-70" in z.assumed


def test_herso_every_case_has_a_straight_run_and_a_turn():
    ts = trialset("herso1")
    assert sorted(ts.cases) == [1, 2, 3, 4, 5]
    for case in ts.cases:
        kinds = {t.spec.kind for t in ts.trials if t.case == case}
        assert {"straightrun", "turn"} <= kinds, case
    assert all(r["kind"] == "simulation" for r in ts.records())  # simulator results only


def test_herso_table3_straight_runs():
    # seed 002 Table 3: 1.5 km from rest at full throttle; seconds and km/h as written
    recs = records("herso1")
    for case, (duration, vmax, vmean) in HERSO_TABLE3.items():
        mine = [r for r in recs if r["case"] == case and r["manoeuvre"] == "straightrun:1500"]
        assert len(mine) == 3, case
        check(one(mine, quantity="run_time_s"), duration, "s", "simulation", "seed 002 Table 3")
        check(one(mine, quantity="max_speed_m_s"), vmax, "km/h", "simulation",
              "seed 002 Table 3", target=num(vmax) * KMH)
        check(one(mine, quantity="mean_speed_m_s"), vmean, "km/h", "simulation",
              "seed 002 Table 3", target=num(vmean) * KMH)
    rec = one(recs, case=1, quantity="max_speed_m_s")
    assert rec["target"] == pytest.approx(6.152778, rel=1e-6)  # 22.15 km/h in m/s


def test_herso_table4_turning_circles():
    # seed 002 Table 4: advance, tactical diameter, turning radius (m), speed decrease (%)
    recs = records("herso1")
    names = (("advance_m", "m"), ("tactical_diameter_m", "m"), ("turning_radius_m", "m"),
             ("speed_loss_pct", "%"))
    approach = set()
    for case, values in HERSO_TABLE4.items():
        mine = [r for r in recs if r["case"] == case and r["manoeuvre"].startswith("turn:")]
        assert len(mine) == len(names), case
        for (quantity, unit), text in zip(names, values):
            check(one(mine, quantity=quantity), text, unit, "simulation", "seed 002 Table 4")
        approach |= {(r["manoeuvre"], r["conditions"].get("u0")) for r in mine}
    # 'a predefined speed, which is equal in all cases', and the same rudder angle
    assert len(approach) == 1


# ---- the hard-coded numbers against the seed texts -------------------------------------------

def _interleave(*columns):
    return [x for row in zip(*columns) for x in row if x is not None]


# (seed, first words of the table's part of the text, first words after it, texts in order)
SEED_CHECKS = {
    "000 Table 2": ("000", "Table 2 Overshoot", "Table 3 Turning",
                    ["30", *CAT_TABLE2, *_interleave(*CAT_TABLE2.values())]),
    "000 Table 3": ("000", "Table 3 Turning", "Table 4 Stopping",
                    [x for rpm, d, diam in CAT_TABLE3 for x in (rpm.split("/")[1], d, d, diam)]),
    "000 Table 4": ("000", "Table 4 Stopping", "5.3 Analyze",
                    [*CAT_TABLE4_RPM, *CAT_TABLE4["sea_trial"], *CAT_TABLE4["simulation"]]),
    "000 Sec. 5.3": ("000", "4) The decrease", "6) Because", list(CAT_DISCUSSION.values())),
    "000 Figs. 12-13": ("000", "Fig.12", "5.2 Sea Trial",
                        ["30", *CAT_CURRENT, "30", CAT_WAVES[1], CAT_WAVES[0], CAT_WAVES[2]]),
    "001 Table 2": ("001", "Table 2: Ship 1", "Table 3: Ship 2",
                    list(RORO_PARTICULARS["roro1"].values())),
    "001 Table 3": ("001", "Table 3: Ship 2", "Propulsion 4-stroke",
                    list(RORO_PARTICULARS["roro2"].values())),
    "001 Table 4": ("001", "Table 4: Turning Circle", "Figs.7~12",
                    [x for q in ("tactical_diameter_m", "advance_m")
                     for ship in ("roro1", "roro2") for x in RORO_TABLE4[ship][q]]),
    "001 pitch": ("001", "The pitch reduction", "Fig.10", list(RORO2_PITCH)),
    "001 Table 5 speed": ("001", "Figs.13~16 and Table 5", "Table 5:", [RORO1_U0_KN]),
    "001 Table 5": ("001", "Table 5: Crash Stop Ship 1", "The plant diagrams",
                    _interleave(*RORO1_TABLE5.values())),
    "001 Table 6 speed": ("001", "Fig.19: Ship 2", "Table 6", [RORO2_U0_KN]),
    "001 Table 6": ("001", "Table 6: Crash Stop Ship 2", "Fig.20",
                    _interleave(*RORO2_TABLE6.values())),
    "001 with CSP": ("001", "A Crash Stop Program would", "Fig.16",
                     [RORO2_WITH_CSP_M, RORO2_TABLE6["simulated"][0]]),
    "002 Table 1": ("002", "Table 1 Main particulars", "In this paper the effects",
                    [text for _, text in HERSO_TABLE1]),
    "002 rudders and propeller": ("002", "Option No. 2", "For each option",
                                  [*HERSO_RUDDER_AREA.values(), HERSO_PD]),
    "002 Table 2": ("002", "Table 2 Description", "4.1 Demonstration",
                    ["84.95", HERSO_CASE2_LOA]),
    "002 Table 3": ("002", "Table 3 Results", "The table shows",
                    [x for row in HERSO_TABLE3.values() for x in row]),
    "002 Table 4": ("002", "Table 4 Results", "According to",
                    [x for row in HERSO_TABLE4.values() for x in row]),
}


@cache
def _seed_file(seed):
    return (SEEDS / SEED_FILES[seed]).read_text(encoding="utf-8")


@pytest.mark.parametrize("table", sorted(SEED_CHECKS))
def test_hard_coded_numbers_occur_in_the_seed_text(table):
    if not SEEDS.is_dir():
        if os.environ.get("CI") == "true":
            pytest.fail(f"CI=true but the seed directory {SEEDS} is missing")
        pytest.skip(f"seed directory {SEEDS} is not present (not under CI)")
    seed, start, end, texts = SEED_CHECKS[table]
    text = _seed_file(seed)
    assert text.count(start) >= 1, f"seed {seed}: {start!r} not found"
    lo = text.index(start)
    hi = text.index(end, lo + len(start))
    part, pos = text[lo:hi], 0
    for number in texts:
        # the number as a whole token: not a piece of a longer number
        m = re.compile(r"(?<![\d.,])" + re.escape(number) + r"(?![\d]|[.,]\d)").search(part, pos)
        assert m, f"seed {seed} {table}: {number!r} not found after {part[:pos][-40:]!r}"
        pos = m.end()
