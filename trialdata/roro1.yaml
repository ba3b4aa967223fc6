# RoRo ferry "Ship 1" of seed 001 (Krüger & Haack 2004). Schema: docs/trial-files.md.
# Single screw, 2-stroke diesel, controllable-pitch propeller on a combinator curve.
schema: 1
name: roro1
ship: roro1
title: "RoRo Ship 1 (seed 001): single-screw 2-stroke + CPP; turning circle and crash stops"
sources:
  seed001: >-
    Krüger, S., Haack, T. (2004), Design of propulsion control systems based on the simulation
    of nautical manoeuvres, 9th Symposium on Practical Design of Ships and Other Floating
    Structures (PRADS 2004), Lübeck-Travemünde, Germany, Schiffbautechnische Gesellschaft
    (TU Hamburg-Harburg, Ship Design and Information Technology). Cited in this file as
    'seed 001' with the table (Table 2: Ship 1 particulars; Table 4: turning circle; Table 5: crash stop) or section.
  imo_msc137: >-
    IMO Resolution MSC.137(76) (2002), Standards for ship manoeuvrability, and MSC/Circ.1053
    (2002), Explanatory notes (35 deg standard turn; stopping criterion on track reach).
length_unit: Lpp_m
particulars:
  Lpp_m:
    value: 189.692
    source: "seed 001 Table 2"
  B_m:
    value: 26.50
    source: "seed 001 Table 2"
  T_m:
    value: 6.95
    source: "seed 001 Table 2"
    note: "'TD', read as the design draught; the trial draught is not stated"
  volume_m3:
    value: 20000
    source: "seed 001 Table 2"
    note: "'Approx. 20000 m3'"
  rho_kg_m3:
    value: 1025.0
    assumed: "sea water: the sea trials of a RoRo ferry; the trial site is not stated"
  speed_kn:
    value: 23
    source: "seed 001 Table 2"
    note: "service speed 'Approx. 23 Knots'"
  n_shafts:
    value: 1
    source: "seed 001 Sec. Examples ('Ship 1 is a single-screw vessel')"
  Cb:
    value: 0.5725
    assumed: >-
      derived, not given: volume / (Lpp B T) = 20000 / (189.692 x 26.50 x 6.95) with the seed
      001 Table 2 values; the volume is approximate, so Cb is too.
  Dp_m:
    value: 5.2
    assumed: >-
      not in the seed. Propeller diameter limited by the 6.95 m draught: D/T = 0.75, usual for
      single-screw RoRo ships with immersion and hull clearance.
  PD:
    value: 1.2
    assumed: >-
      Revised after the first prior check (2026-12-14): with the first assumption (17,000 kW, 127 rpm, P/D 1.0) the modelled ship reached only 17.4 kn at full ahead, below the seed's own service speed (Table 2, about 23 kn) and the 22.5 kn of its crash stop; the assumed plant was made consistent with the seed's speed, not with any trial result.
      not in the seed. Design pitch ratio of a CPP for a fast single-screw RoRo (0.9-1.2 is
      usual at about 127 rpm and 23 kn); the seed only gives pitch as % of design pitch.
  Z_blades:
    value: 4
    assumed: "not in the seed. Four blades, the usual number for CPPs of this size."
  AEA0:
    value: 0.65
    assumed: >-
      not in the seed. Expanded area ratio of a highly loaded single-screw CPP (about 1000 kW
      per m2 of disc area); 0.6-0.75 is usual against cavitation.
  AR_m2:
    value: 29.0
    assumed: >-
      not in the seed. Rudder area about 2.2 % of Lpp T (29.0 / (189.692 x 6.95)); RoRo ferries
      that must manoeuvre in port carry more than the 1.2-1.7 % of ordinary cargo ships; the
      DNV minimum T L / 100 (1 + 25 (B/L)^2) would be 19.6 m2.
  n_rudders:
    value: 1
    assumed: "not in the seed: one rudder behind the single screw"
  delta_max_deg:
    value: 35
    assumed: "not in the seed: the usual hard-over angle, and the IMO standard turning angle"
trials:
  - id: turn35
    manoeuvre: "turn:35"
    conditions: {u0: "23 kn"}
    title: "Turning circle, Ship 1: measured and simulated (Table 4)"
    note: >-
      Neither the steering angle nor the approach speed is in the seed: 35 deg (the IMO
      MSC.137 standard turn, hard over) and the service speed of about 23 kn (Table 2) are
      ASSUMED, on the combinator at full ahead. The side of the turn is not stated; starboard
      assumed.
    measured:
      - {quantity: tactical_diameter_m, value: 541, unit: m, kind: sea_trial, source: "seed 001 Table 4"}
      - {quantity: tactical_diameter_m, value: 502, unit: m, kind: simulation, source: "seed 001 Table 4"}
      - {quantity: advance_m, value: 579, unit: m, kind: sea_trial, source: "seed 001 Table 4"}
      - {quantity: advance_m, value: 524, unit: m, kind: simulation, source: "seed 001 Table 4"}
  - id: crashstop_csp_on
    manoeuvre: "crashstop"
    conditions: {u0: "22.5 kn", csp: "on"}
    title: "Crash stop from full ahead (22.5 kn) with the crash-stop program: simulated and measured (Table 5)"
    note: >-
      Lever 'full astern' from 'full ahead'. 'Stopping Distance' read as track reach (distance
      along the path, the quantity of the IMO MSC.137 stopping criterion; Fig. 13 shows the
      track). The measured column is put on the CSP-on trial: Ship 1's plant has the program
      (Table 5 and the remark that Ship 2 does not), and the text groups the measured plant
      diagram Fig. 16 with the CSP figures ('Fig. 14 and Fig. 16 show the effect of the
      crash-stop program'; 'Figs. 13-16 ... measured', 'Figs. 17-18 ... a different plant
      configuration'). The measured stopping time is not given.
    measured:
      - {quantity: track_reach_m, value: 977, unit: m, kind: simulation, source: "seed 001 Table 5"}
      - {quantity: stop_time_s, value: 171, unit: s, kind: simulation, source: "seed 001 Table 5"}
      - {quantity: zero_pitch_time_s, value: 37, unit: s, kind: simulation, source: "seed 001 Table 5"}
      - {quantity: track_reach_m, value: 955, unit: m, kind: sea_trial, source: "seed 001 Table 5"}
      - {quantity: zero_pitch_time_s, value: 25, unit: s, kind: sea_trial, source: "seed 001 Table 5"}
  - id: crashstop_csp_off
    manoeuvre: "crashstop"
    conditions: {u0: "22.5 kn", csp: "off"}
    title: "Crash stop from full ahead (22.5 kn) without the crash-stop program: simulated (Table 5)"
    note: "The paper's simulation with the program switched off (Figs. 17-18); no sea trial."
    measured:
      - {quantity: track_reach_m, value: 1022, unit: m, kind: simulation, source: "seed 001 Table 5"}
      - {quantity: stop_time_s, value: 174, unit: s, kind: simulation, source: "seed 001 Table 5"}
      - {quantity: zero_pitch_time_s, value: 38, unit: s, kind: simulation, source: "seed 001 Table 5"}
readings:
  - "T 6.95 m ('TD') is the design draught; the trial loading condition is not stated, so the trials are taken at T_m and volume_m3."
  - "Cb 0.5725 = volume/(Lpp B T) from the approximate Table 2 volume (assumed)."
  - "Propeller, engine and rudder particulars are not in the seed: assumed typical values for a 190 m, 23 kn single-screw RoRo (each 'assumed' says why)."
  - "Turning circle: steering angle 35 deg (IMO standard turn) and approach at the service speed 23 kn are assumed; the turn is taken to starboard."
  - "'Stopping Distance' = track reach (IMO MSC.137 criterion; the paper's Fig. 13 shows the track)."
  - "'Stopping Time' = time until the ship is stopped; 'Zero Pitch at' = time until the CPP passes zero pitch (registry zero_pitch_time_s)."
  - "The sea-trial crash stop (955 m, zero pitch 25 s) is read as done WITH the crash-stop program (csp on): Ship 1's plant has the program and the text groups the measured Fig. 16 with the CSP figures."
  - "Crash-stop approach 22.5 kn is written in the figure captions ('from full ahead (22.5 kn)') and kept as written."
fit:
  note: >-
    Fits the sea-trial values of Tables 4 and 5 (tactical diameter, advance, crash-stop track
    reach, time to zero pitch: 4 values) with 2 free parameters, so 2 degrees of freedom before
    the priors. N_r, the yaw damping of the Kijima estimate, carries the turn; the thrust
    deduction astern, which seed 001's conclusions name as unknown in a crash stop, carries the
    stop (prior 0 +- 0.15, assumed, with the ahead thrust deduction t_P = 0.16 as the scale).
    Every trial is fitted by multiple shooting: the crash stop's phases end at zero pitch (the
    time to zero pitch is that phase boundary's time) and at the crash-stop program's release,
    where the set-point goes back from idle to the combinator (docs/method.md, "The propulsion
    plant in the transcription").

    Result: converges in 5 condensed Gauss-Newton iterations (1.4 s of solver time, 12 s in
    all; the forward fit of the crash stop took 10 iterations and 48 s), verified; chi2 4.11 on
    2.82 effective dof; N_r -0.0219 +- 0.0046 (prior -0.0342 +- 0.0103), t_P_astern 0.10 +-
    0.12. Tactical diameter 585 m (measured 541, +8.2 %), advance 556 m (579, -4.0 %), track
    reach 876 m (955, -8.3 %), time to zero pitch 24.3 s (25, -2.9 %). The fitted model's crash
    stop is about 916 m without the crash-stop program and 876 m with it, 4.4 % shorter (the
    seed's simulation: 1022 and 977 m, 4.4 %).

    Target, every value within 5 %: MISSED for the tactical diameter (+8.2 %) and the track
    reach (-8.3 %). One yaw derivative cannot shorten the diameter without shortening the
    advance too (both fall together with N_r), and the reach's 10 % sigma lets the prior hold
    the thrust deduction near 0.1. A third free parameter (4 values, 1 degree of freedom before
    the priors) does not bring the turn within 5 % either (measured with the crash stop fitted
    forward, before its release became a phase boundary; the turn is the same): with m_y the
    tactical diameter is +7.7 % and the advance -3.6 % off, with N_v +6.7 % and -4.2 %, with
    Y_v +8.2 % and -3.9 %, with J_z +6.1 % and -1.5 %. The turn's sigma is 5 %, the target
    itself: with the priors on, the fit stops where the turn's residuals are 1.3-1.6 sigma,
    which is 6.7-8.2 % (data: a 5 % target needs the turn reproduced to a third of its stated
    uncertainty).
  free: [N_r, t_P_astern]
  targets: {within_pct: 5}  # the case study's acceptance
  priors:
    t_P_astern: {mean: 0.0, std: 0.15}

# The ship is built by the generic kind 'mmg' (shipident.models.generic_plant,
# docs/trial-files.md, "The built-in ships are ship files") with seed 001's plant: a single
# screw, so the MMG kind, with `hull: seed001`, the RoRo family's estimates from the
# particulars above (seed 001's formulas and Holtrop & Mennen's, models/roro.py names each
# source; the same as roro2's under `ship: twin_screw`), so no value is given here.
model:
  kind: mmg
  hull: seed001
  plant:
    # seed 001 Table 2 ('2-stroke / CPP') and Sec. Examples ('controlled by a combinator curve')
    engine: 2-stroke
    control: combinator
    # seed 001 Sec. Crash-Stop Manoeuvre Simulation, Table 5 (simulated with and without CSP;
    # 'Such a program is not implemented in the power plant of Ship 2', i.e. Ship 1 has one)
    crash_stop_program: fitted
    # power_kW, per shaft: ASSUMED, not in the seed. MCR of a single 2-stroke engine for about
    # 23 kn at about 20,500 t displacement: the Admiralty estimate P = Delta^(2/3) V^3 / C with
    # C about 500-550 for a fine (Cb 0.57) twin-deck RoRo hull gives 16,500-18,000 kW. Revised
    # after the first prior check (2026-12-14): with the first assumption (17,000 kW, 127 rpm,
    # P/D 1.0) the modelled ship reached only 17.4 kn at full ahead, below the seed's own
    # service speed (Table 2, about 23 kn) and the 22.5 kn of its crash stop; the assumed plant
    # was made consistent with the seed's speed, not with any trial result.
    power_kW: 21000
    # rpm: ASSUMED, not in the seed. Rated speed of a direct-drive 2-stroke of this power
    # (large-bore slow-speed engines of 60-70 cm bore run at about 100-130 rpm); propeller rpm
    # = engine rpm. Revised with power_kW after the first prior check (2026-12-14, above).
    rpm: 150
    source: >-
      seed 001 Table 2 and Sec. Examples (engine, control), Sec. Crash-Stop Manoeuvre
      Simulation (the program); power and rpm assumed (see the comments above)
  values: {}
