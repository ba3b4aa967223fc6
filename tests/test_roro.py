"""The seed 001 RoRo ferries (models/roro.py): build, operation, every trial of
trialdata/roro1.yaml and trialdata/roro2.yaml end to end, crash stops, load control, symmetry.

Simulations are shared through a module-level cache (each runs once, about 0.1-1 s).
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from shipident import fit
from shipident.conditions import parse_conditions
from shipident.errors import UserError
from shipident.manoeuvres import parse_spec
from shipident.models.roro import (
    KNOT,
    RoroShip,
    holtrop_propulsion_factors,
    kijima_to_mmg,
    roro_prior,
)
from shipident.models.ships import BUILTIN_KINDS
from shipident.ships import build_ship
from shipident.simulation import prepare, simulate
from shipident.trials import load_trialset

pytestmark = pytest.mark.integration

_SIMS = {}


@pytest.fixture(scope="module")
def ships():
    return {name: build_ship(name) for name in ("roro1", "roro2")}


def run(ships, name, spec, **cond):
    key = (name, spec, tuple(sorted(cond.items())))
    if key not in _SIMS:
        _SIMS[key] = simulate(ships[name], spec, conditions=cond)
    return _SIMS[key]


def trial_run(ships, name, trial):
    return run(ships, name, trial.manoeuvre, **trial.conditions.given)


# -- build and parameters -----------------------------------------------------------------
def test_both_ships_build_with_plant_states_and_lever_controls(ships):
    # built from their files by the generic kinds (tests/test_builtin_ships_as_data.py)
    assert (BUILTIN_KINDS["roro1"], BUILTIN_KINDS["roro2"]) == ("mmg", "twin_screw")
    one, two = ships["roro1"], ships["roro2"]
    assert isinstance(one, RoroShip) and one.has_astern and two.has_astern
    assert one.state_names[7:] == ("n_1", "int_1", "pitch_pct_1", "pcharge_1")
    assert two.state_names[7:] == ("n_1", "int_1", "pitch_pct_1", "pcharge_1",
                                   "n_2", "int_2", "pitch_pct_2", "pcharge_2")
    assert {"lever_1", "csp"} <= set(one.control_names)
    assert {"lever_1", "lever_2", "csp"} <= set(two.control_names)
    assert one.operation.throttle == ("lever_1",)
    assert two.operation.throttle == ("lever_1", "lever_2")
    # port shaft first, at -shaft_separation_m / 2 (trialdata/roro2.yaml: 9.0 m)
    assert -two.params["y_P_1"].value == two.params["y_P_2"].value == pytest.approx(4.5)
    for ship in (one, two):
        for p in ship.params:
            assert p.unit and p.source, p.name
        # damping signs of the Kijima estimate
        assert ship.params["Y_v"].value < 0 and ship.params["N_r"].value < 0


def test_kijima_cubic_term_is_the_least_squares_fit_of_the_modulus_term():
    # independent check by quadrature of the normal equation of c x|x| ~ c3 x^3 on [0, a]

    a, c = 0.4, -0.78
    c3 = quad(lambda x: c * x**2 * x**3, 0, a)[0] / quad(lambda x: x**6, 0, a)[0]
    k = dict.fromkeys(("Y_v", "Y_r", "Y_vvr", "Y_vrr", "N_v", "N_r", "N_vvr", "N_vrr",
                       "Y_rr", "N_vv", "N_rr"), 0.1)
    k["Y_vv"] = c
    out = kijima_to_mmg(k, v_range=a, r_range=0.8)
    # quad integrates these polynomials to round-off
    assert out["Y_vvv"] == pytest.approx(c3, rel=1e-12)
    for same in ("Y_v", "Y_r", "Y_vvr", "Y_vrr", "N_v", "N_r", "N_vvr", "N_vrr"):
        assert out[same] == k[same]


def test_holtrop_wake_and_thrust_deduction_agree_with_taylor():
    # Taylor's classic estimates (as quoted in propulsion textbooks; from memory): single screw
    # w = 0.5 C_B - 0.05, twin screw w = 0.55 C_B - 0.20. Holtrop's regression should be
    # within the scatter of those (0.04 in w) for these ordinary fine hulls.
    for name, n_screws in (("roro1", 1), ("roro2", 2)):
        ts = load_trialset(name)
        f = roro_prior(lambda k, ts=ts: ts.particular(k))
        taylor = 0.5 * f["C_B"] - 0.05 if n_screws == 1 else 0.55 * f["C_B"] - 0.20
        assert f["w"] == pytest.approx(taylor, abs=0.04), name
        # usual ranges: single screw t < w (hull efficiency (1-t)/(1-w) > 1), twin screw
        # t of the order of w
        assert 0.05 < f["t"] < (f["w"] if n_screws == 1 else 2 * f["w"])
        w2, _ = holtrop_propulsion_factors(f["hull"], f["D"], 3 - n_screws, f["res"])
        # the same hull with one screw has the stronger wake (centreline wake shadow)
        assert (w2 < f["w"]) == (n_screws == 1)


def test_rhs_finite_at_rest_at_zero_revolutions_and_astern(ships):
    for ship in ships.values():
        idx = {n: i for i, n in enumerate(ship.state_names)}
        for u, n, pitch in ((0.0, 0.0, 0.0), (0.0, 1.0, 50.0), (-2.0, 1.5, -70.0),
                            (5.0, 0.0, 100.0)):
            x = np.zeros(ship.nx)
            x[idx["u"]] = u
            for k in ship.operation.throttle:
                s = k.split("_")[1]
                x[idx[f"n_{s}"]], x[idx[f"pitch_pct_{s}"]] = n, pitch
            uvec = ship.controls(**dict.fromkeys(ship.operation.throttle, -100.0), csp=1.0)
            assert np.all(np.isfinite(ship.xdot(x, uvec)))


# -- operation ------------------------------------------------------------------------------
def test_conditions_become_levers_and_csp(ships):
    one, two = ships["roro1"], ships["roro2"]
    c = parse_conditions({"lever": 80})
    assert one.operation.controls(one, c) == {"csp": 1.0, "lever_1": 80.0}  # Ship 1: CSP on
    assert two.operation.controls(two, c) == {"csp": 0.0, "lever_1": 80.0, "lever_2": 80.0}
    on = parse_conditions({"lever": 80, "csp": "on"})
    off = parse_conditions({"lever": 80, "csp": "off"})
    assert two.operation.controls(two, on)["csp"] == 1.0  # the seed's what-if for Ship 2
    assert one.operation.controls(one, off)["csp"] == 0.0
    for bad in ({"rpm": 120}, {"rps": 2.0}, {"pitch": 80}):
        with pytest.raises(UserError):
            one.operation.controls(one, parse_conditions(bad))
    assert one.operation.full_ahead(one) == {"lever_1": 100.0}


def test_steady_approach_below_full_ahead_and_full_ahead_start_above(ships):
    ship = ships["roro1"]
    idx = list(ship.state_names)
    setup = prepare(ship, "turn:35", conditions={"u0": "15 kn"})
    assert setup.steady
    lever = setup.u_base[list(ship.control_names).index("lever_1")]
    assert 0.0 < lever < 100.0
    xdot = ship.xdot(setup.x0, setup.u_base)
    # steady straight run: surge acceleration and every plant rate vanish (the plant's
    # steady point is solved to 1e-8, the lever by Brent to 1e-10 %)
    assert abs(xdot[0]) < 1e-7
    for s in ("n_1", "int_1", "pitch_pct_1", "pcharge_1"):
        assert abs(xdot[idx.index(s)]) < 1e-6
    # above the full-ahead speed the run starts from u0 at full ahead and says the approach is
    # not steady (the trial file's plant reaches about 23.2 kn; 26 kn is beyond it)
    assert ship.operation.reachable(ship, 23 * KNOT)
    assert not ship.operation.reachable(ship, 26 * KNOT)
    setup = prepare(ship, "turn:35", conditions={"u0": "26 kn"})
    assert not setup.steady
    assert setup.u_base[list(ship.control_names).index("lever_1")] == 100.0


def test_stop_sequences_map_to_levers_and_phases(ships):
    """A stop with the pitch ordered astern ends a phase at zero pitch; with the crash-stop
    program on, the program (csp 1) holds until the pitch passes csp_release and the rest of
    the stop runs released (csp 0): the program's latch as a phase boundary."""
    ship = ships["roro2"]
    cond = parse_conditions({})
    full = {"lever_1": -100.0, "lever_2": -100.0}
    (_, o1, e1, _), (_, o2, e2, _) = ship.operation.stop_phases(
        ship, parse_spec("crashstop"), cond, 10.0)
    assert o1 == o2 == full and e2 is None  # roro2: no program on board
    assert (e1.name, e1.expr, e1.level, e1.direction) == ("zero_pitch", "pitch_pct_1", 0.0, -1)
    phases = ship.operation.stop_phases(ship, parse_spec("crashstop"),
                                        parse_conditions({"csp": "on"}), 10.0)
    assert [p[1] for p in phases] == [{**full, "csp": 1.0}, {**full, "csp": 1.0},
                                      {**full, "csp": 0.0}]
    assert [p[2].name for p in phases[:2]] == ["zero_pitch", "csp_release"]
    assert phases[1][2].level == ship.params["csp_release"].value and phases[2][2] is None
    # an approach already at full astern (pitch -70 %, past the release): no zero crossing,
    # the program released from the start, as its latch would have been
    (_, orders, event, _), = ship.operation.stop_phases(
        ship, parse_spec("crashstop"), parse_conditions({"csp": "on", "lever": -100}), 10.0)
    assert orders == {**full, "csp": 0.0} and event is None
    # lever -50 % is above csp_lever (-80 %): no program, but the pitch reverses
    (_, orders, _, _), (_, _, last, _) = ship.operation.stop_phases(
        ship, parse_spec("stop:reverse@50"), parse_conditions({"csp": "on"}), 10.0)
    assert orders == {"lever_1": -50.0, "lever_2": -50.0} and last is None
    # lever 0: zero pitch is the command itself, never crossed: one phase to rest
    (_, orders, event, _), = ship.operation.stop_phases(ship, parse_spec("stop:idle"), cond,
                                                        10.0)
    assert orders == {"lever_1": 0.0, "lever_2": 0.0} and event is None
    with pytest.raises(UserError):
        ship.operation.stop_phases(ship, parse_spec("stop:buckets"), cond, 10.0)


def test_crash_stop_program_releases_once_at_its_level(ships):
    """Forward run of Ship 1's crash stop with the program: the events come in order, the
    release at exactly csp_release, the set-point at idle before it and back on the combinator
    (full astern: comb_n_m100) after it, for good."""
    ship = ships["roro1"]
    res = trial_run(ships, "roro1", load_trialset("roro1").trial("crashstop_csp_on"))
    names = [e[0] for e in res.events]
    assert names == ["zero_pitch", "csp_release", "stopped"]
    df = res.trajectory
    rel = df[df["event"] == "csp_release"]
    assert float(rel["pitch_pct_1"].iloc[0]) == pytest.approx(
        ship.params["csp_release"].value, abs=1e-3)  # Illinois to 1e-5 s at <= 4 %/s
    t_rel = float(rel["t"].iloc[0])
    a = _aux_along(ship, res, t_release=t_rel, lever_1=-100.0)
    t = df["t"].values
    n_r = ship.params["n_rated"].value
    assert np.all(a["csp_active_1"][t <= t_rel] > 0.99)
    assert np.all(a["csp_active_1"][t > t_rel] == 0.0)
    after = a["n_gov_1"][t > t_rel] / n_r
    assert np.allclose(after, ship.params["comb_n_m100"].value, atol=1e-3)


# -- every trial end to end -------------------------------------------------------------------
TRIALS = [(name, t) for name in ("roro1", "roro2") for t in load_trialset(name).trials]


@pytest.mark.parametrize("name,trial", TRIALS, ids=[f"{n}-{t.id}" for n, t in TRIALS])
def test_every_trial_simulates_and_defines_its_quantities(ships, name, trial):
    res = trial_run(ships, name, trial)
    for q in trial.measured:
        value = res.metrics[q.quantity]
        values = value if isinstance(value, list) else [value]
        assert values and all(math.isfinite(v) for v in values), q.quantity


@pytest.mark.parametrize("name,trial", [(n, t) for n, t in TRIALS if t.spec.kind == "crashstop"],
                         ids=[f"{n}-{t.id}" for n, t in TRIALS if t.spec.kind == "crashstop"])
def test_crash_stop_reaches_rest_and_the_pitch_reverses(ships, name, trial):
    res = trial_run(ships, name, trial)
    df = res.trajectory
    assert df["event"].iloc[-1] == "stopped" and abs(df["u"].iloc[-1]) < 1e-6
    for col in [c for c in df.columns if c.startswith("pitch_pct_")]:
        assert df[col].iloc[0] > 90.0 and df[col].min() < 0.0  # from full ahead to astern
    assert 0.0 < res.metrics["zero_pitch_time_s"] < res.metrics["stop_time_s"]


def test_ship2_pitch_falls_below_design_in_the_turn(ships):
    trial = load_trialset("roro2").trial("turn35")
    pitch = trial_run(ships, "roro2", trial).metrics["pitch_ratio_pct"]
    assert len(pitch) == 2
    # load control at constant revolutions: the approach runs at design pitch (lever 100)
    # and the speed loss of the turn loads the propellers beyond the engines' limit
    assert all(p < 97.0 for p in pitch)


@pytest.mark.xfail(strict=True, reason=(
    "the per-shaft cross flow (ShaftPropellers oblique_inflow: the outer shaft in the full "
    "cross flow, the inner in the hull's lee) loads the outer shaft more, but quasi-steadily "
    "that is a second-order effect (+0.8 % torque for its 2.8 m/s cross flow against a 25 m/s "
    "blade speed, +0.1 % at the inner shaft), smaller than the first-order unloading of the "
    "outer shaft by its 3.3 % larger axial inflow u - r y_P: outer 78.4 % > inner 78.2 %; the "
    "seed's outer 73 % < inner 82 % needs a stronger mechanism than the documented ones here"))
def test_ship2_outer_propeller_pitch_lower_than_inner(ships):
    trial = load_trialset("roro2").trial("turn35")
    port, stbd = trial_run(ships, "roro2", trial).metrics["pitch_ratio_pct"]
    assert port < stbd  # starboard turn: port is the outer shaft


def test_ship2_outer_shaft_sees_the_larger_cross_flow_in_a_turn(ships):
    """Starboard turn: the stern moves to port, so the port (outer) shaft is in the full
    geometric cross flow v + x_P r and the starboard (inner) one in the hull's lee."""
    ship = ships["roro2"]
    res = trial_run(ships, "roro2", load_trialset("roro2").trial("turn35"))
    x = res.trajectory[list(ship.state_names)].iloc[-1].values
    a = ship.aux_values(x, ship.controls(lever_1=100.0, lever_2=100.0, csp=0.0, delta_cmd=0.6))
    assert a["v_c_1"] < 0 and abs(a["v_c_1"]) > 2.5 * abs(a["v_c_2"])
    assert abs(a["v_c_1"]) > 0.4 * a["U"]  # a local drift of about 30 deg at the stern


def _aux_along(ship, res, t_release=None, **controls):
    """Aux outputs (dict of arrays) along a trajectory under constant controls; with
    `t_release` (s), csp = 1 up to that time and 0 after it (the crash-stop program's
    phases)."""
    df = res.trajectory
    X = df[list(ship.state_names)].values
    rows = []
    for t, x in zip(df["t"].values, X):
        csp = controls.get("csp", 0.0) if t_release is None else float(t <= t_release)
        rows.append(ship.aux_values(x, ship.controls(**{**controls, "csp": csp})))
    return {k: np.array([r[k] for r in rows]) for k in ("torque_1", "rack_cmd_1", "turbine_1",
                                                         "n_1", "csp_active_1", "n_gov_1")}


def test_crash_stop_program_shortens_the_stop_of_ship1(ships):
    """Seed 001 Table 5: with the program 977 m, without 1022 m; 'the governor command is set
    to idle speed as the crash-stop command is given. This avoids the wind milling effect, and
    the maximum astern pitch is reached faster'. Without it the propeller drives the engine
    at rated speed while the pitch passes the wind-milling band, the turbine protection slows
    the reversal and zero pitch comes later; with it the engine runs down to idle, the band
    is crossed at the full blade rate and the stop is shorter."""
    trials = {t.id: t for t in load_trialset("roro1").trials}
    on = trial_run(ships, "roro1", trials["crashstop_csp_on"])
    off = trial_run(ships, "roro1", trials["crashstop_csp_off"])
    assert on.metrics["track_reach_m"] < off.metrics["track_reach_m"]
    assert on.metrics["stop_time_s"] < off.metrics["stop_time_s"]
    assert on.metrics["zero_pitch_time_s"] < off.metrics["zero_pitch_time_s"] - 2.0
    ship = ships["roro1"]
    a_off = _aux_along(ship, off, lever_1=-100.0, csp=0.0)
    t_rel = next(t for name, t, _ in on.events if name == "csp_release")
    a_on = _aux_along(ship, on, t_release=t_rel, lever_1=-100.0)
    assert a_off["turbine_1"].max() > 0.02 and a_on["turbine_1"].max() < 1e-3
    n_r = ship.params["n_rated"].value
    assert a_on["n_1"].min() < 0.6 * n_r < 0.95 * n_r < a_off["n_1"].min()


def test_ship2_wind_mills_through_the_reversal_without_the_program(ships):
    """Seed 001 Fig. 20 / Table 6 (Ship 2, no crash-stop program): 'between 15 and 40 second
    ... the wind milling effect is evident', zero pitch at 40 s. Here the propeller drives the
    fuel-cut engine for more than 15 s of the reversal and zero pitch comes at 30-50 s."""
    ship = ships["roro2"]
    res = trial_run(ships, "roro2", load_trialset("roro2").trial("crashstop"))
    a = _aux_along(ship, res, lever_1=-100.0, lever_2=-100.0, csp=0.0)
    t = res.trajectory["t"].values
    wm = (a["torque_1"] < 0) & (a["rack_cmd_1"] < 0)
    assert np.sum(np.diff(t)[wm[:-1]]) > 15.0
    assert 30.0 < res.metrics["zero_pitch_time_s"] < 50.0


# The crash stops as the latch model simulated them (release latch a state with a Schmitt-
# trigger hold; commit 7116435): track reach (m), stopping time (s), time to zero pitch (s)
LATCH_MODEL_STOPS = {
    ("roro1", "crashstop_csp_on"): (828.6610031616138, 142.5438367894792, 24.265058546775723),
    ("roro1", "crashstop_csp_off"): (867.3738625950332, 145.22461364320597, 28.979859093200307),
    ("roro2", "crashstop"): (700.785021329806, 121.90339518523106, 42.13646364705215),
    ("roro2", "crashstop_csp_on"): (689.6944471422883, 122.18385428169302, 40.450084515197),
}


@pytest.mark.parametrize("name,trial_id", list(LATCH_MODEL_STOPS),
                         ids=[f"{n}-{t}" for n, t in LATCH_MODEL_STOPS])
def test_phase_event_form_keeps_the_latch_models_crash_stops(ships, name, trial_id):
    """The program's release as a phase boundary against the latch state it replaced. Without
    the program, and for the time to zero pitch (before any release), only the integration
    changed: the RK4 grid restarts at the new events, and zero pitch is an exact event row
    where the old metric interpolated linearly across the crossing (measured <= 2e-4):
    tolerance 1e-3 relative. With the program, the release moved from where the latch's
    smoothing set it (about -26.7 % pitch on Ship 1) to exactly csp_release (-30 %): the stop
    is 0.2-0.35 % longer here (0.5 % from the service speed); tolerance 6e-3, a twentieth of
    the 10 % sigma of a stopping distance, and the stop lengthens, never shortens."""
    reach0, time0, zero0 = LATCH_MODEL_STOPS[name, trial_id]
    m = trial_run(ships, name, load_trialset(name).trial(trial_id)).metrics
    assert m["zero_pitch_time_s"] == pytest.approx(zero0, rel=1e-3)
    if trial_id.endswith("csp_on"):
        for new, old in ((m["track_reach_m"], reach0), (m["stop_time_s"], time0)):
            assert old < new < old * (1 + 6e-3)
    else:
        assert m["track_reach_m"] == pytest.approx(reach0, rel=1e-3)
        assert m["stop_time_s"] == pytest.approx(time0, rel=1e-3)


# seed 001 Tables 5 and 6, simulated columns: track reach (m) of the paper's own simulation
SEED_STOPS = [("roro1", "crashstop_csp_on", 977.0), ("roro1", "crashstop_csp_off", 1022.0),
              ("roro2", "crashstop", 775.0), ("roro2", "crashstop_csp_on", 742.0)]


@pytest.mark.parametrize("name,trial_id,seed_m", SEED_STOPS,
                         ids=[f"{n}-{t}" for n, t, _ in SEED_STOPS])
def test_crash_stop_prior_within_a_quarter_of_the_seed_simulation(ships, name, trial_id,
                                                                   seed_m):
    """A plausibility check of the prior (no fitting): the crash-stop track reach within 25 %
    of the seed's own simulation (the blade-angle CPP model gave 35-40 % short stops)."""
    res = trial_run(ships, name, load_trialset(name).trial(trial_id))
    assert res.metrics["track_reach_m"] == pytest.approx(seed_m, rel=0.25)


# -- symmetry -----------------------------------------------------------------------------------
KEYS = ("advance_m", "transfer_m", "tactical_diameter_m", "turning_diameter_m",
        "speed_loss_pct", "drift_angle_deg")


def test_ship1_turns_mirror_without_the_single_screw_asymmetry_terms(ships):
    # C_2 and gamma_R differ for the two signs of the local drift angle: the MMG's stand-in
    # for a right-handed single screw. Equal values make the model exactly symmetric.
    sym = ships["roro1"].with_params(C_2_minus=1.6, gamma_R_minus=0.394)
    stbd = simulate(sym, "turn:35", conditions={"u0": "15 kn"}).metrics
    port = simulate(sym, "turn:-35", conditions={"u0": "15 kn"}).metrics
    for k in KEYS:
        # the same arithmetic with mirrored signs: equal to round-off
        assert port[k] == pytest.approx(stbd[k], rel=1e-9), k
    # with the prior's asymmetric values the two sides differ by a few percent
    stbd = run(ships, "roro1", "turn:35", u0="15 kn").metrics
    port = run(ships, "roro1", "turn:-35", u0="15 kn").metrics
    assert 0.01 < abs(port["tactical_diameter_m"] / stbd["tactical_diameter_m"] - 1) < 0.2


def test_ship2_turns_mirror(ships):
    stbd = run(ships, "roro2", "turn:35", u0="15 kn").metrics
    port = run(ships, "roro2", "turn:-35", u0="15 kn").metrics
    for k in KEYS:
        assert port[k] == pytest.approx(stbd[k], rel=1e-9), k
    # the shafts swap roles: port first in both lists
    assert port["pitch_ratio_pct"][::-1] == pytest.approx(stbd["pitch_ratio_pct"], rel=1e-9)


def test_a_propeller_matched_to_the_seed_speeds_gives_steady_trial_approaches():
    # The trial files' assumed propellers (P/D 1.0) cannot hold the trials' speeds (module
    # docstring "Speed"); with a pitch ratio matched to the service speed (Ship 2: P/D 1.17
    # at 160 rpm makes about 21.7 kn at full ahead) the approaches are steady and the
    # throttle search finds a lever inside 0-100 % although the plant has no steady point at
    # small levers at this speed (wind-milling: RoroShip.steady_throttle steps around it).
    ship = build_ship("roro2", changes={"PD": 1.17})
    assert "particulars changed" in ship.title
    trial = load_trialset("roro2").trial("crashstop")
    res = simulate(ship, trial.spec, conditions=trial.conditions)
    assert res.steady_approach
    assert 0.0 < res.metrics["zero_pitch_time_s"] < res.metrics["stop_time_s"]
    with pytest.raises(UserError):
        build_ship("roro2", changes={"no_such_particular": 1.0})


def test_turning_fit_with_the_plant_in_the_loop_converges_and_verifies():
    """A fit of a plant ship (lever-driven approach, shaft, governor and pitch states): the
    approach stays at the plant's steady point (the revolutions are no NLP variable when the
    lever is the throttle; before, a free revolution variable no control read made the
    covariance's constraint Jacobian singular). Ship 1's Table 4 turn with N_r free."""

    res = fit("roro1", free=["N_r"], only=["turn35"])
    assert res.success and res.verification["ok"]
    fitted = {r["quantity"]: r for r in res.residuals}
    td = fitted["tactical_diameter_m"]
    # the prior's 632 m tactical diameter is 17 % above the measured 541 m: the fit must close
    # most of that gap, not just move
    assert abs(td["fitted"] - td["measured"]) < 0.6 * abs(632.7 - td["measured"])
    assert res.std()["N_r"] > 0


def test_roro2_turn_fit_solves_its_constraints_without_the_ipopt_fallback():
    """Ship 2's turn (constant revolutions: the load control holds the pitch on the engine's
    limit, switches 0.2-1 % rack wide) by the condensed Gauss-Newton solver: Newton from the
    forward run's nodes is slow there, from the intervals chained forward it converges
    (`Condensed._restore`); before, the start could not be solved and the fit fell back to
    IPOPT on the full NLP."""
    res = fit("roro2", free=["N_r"], only=["turn35"])
    assert res.success and res.verification["ok"]
    solver = res.solver.to_dict()
    assert (solver["method"], solver["solver"]) == ("multiple_shooting", "gauss_newton")
    assert not any("IPOPT" in n for n in res.notes), res.notes
    assert solver["gauss_newton"]["chained"] >= 1  # the chained solve did the work
    td = {r["quantity"]: r for r in res.residuals}["tactical_diameter_m"]
    assert abs(td["fitted"] - td["measured"]) < 0.1 * td["measured"]
