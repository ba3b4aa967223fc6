# Inland motor cargo vessel MV HERSO 1 (Johann Welker type) of seed 002 (Hargitai,
# Schweighofer, Simongáti 2019), five retrofit cases. Schema: docs/trial-files.md.
# Every trial here is a result of the paper's BME simulator (kind simulation), not a sea
# trial. Calm, infinitely deep water, no wind, no current, constant draught.
schema: 1
name: herso1
ship: herso1
title: "MV HERSO 1 inland vessel (seed 002): simulated 1.5 km straight runs and turning circles, five retrofit cases"
sources:
  seed002: >-
    Hargitai, Cs., Schweighofer, J., Simongáti, Gy. (2019), Simulator Demonstrations of
    Different Retrofit Options of a Self-propelled Inland Vessel, Periodica Polytechnica
    Transportation Engineering 47(2), pp. 111-117, https://doi.org/10.3311/PPtr.10609
    (Budapest University of Technology and Economics, BME). Cited in this file as 'seed 002'
    with the table (Table 1: particulars; Table 3: 1.5 km straight runs; Table 4: turning
    circles) or section.
  brix1992: >-
    Brix, J. (1992), Manoeuvring Technical Manual, Seehafen Verlag, Hamburg (the paper's source
    of the rudder force coefficients).
  moveit2013b: >-
    MoVeIT! project (2013b), Report T2.2-D2.2 Hydrodynamic improvements, Propeller upgrade
    (Tourtelier, A.), Ship Studio, Lorient (the pump propeller of case 5; not available here).
length_unit: Lpp_m
particulars:
  LOA_m:
    value: 84.95
    source: "seed 002 Table 1"
  Lpp_m:
    value: 83.50
    source: "seed 002 Table 1"
  LWL_m:
    value: 84.50
    source: "seed 002 Table 1"
  T_m:
    value: 2.70
    source: "seed 002 Table 1"
    note: >-
      Tmax. The simulations are at 'constant draught' (abstract; Table 2 case 2 'original
      draught'); read as Tmax, fully loaded, at the displacement of Table 1.
  B_m:
    value: 9.5
    source: "seed 002 Table 1"
    note: "breadth moulded"
  displacement_t:
    value: 1977.5
    source: "seed 002 Table 1"
    note: "displacement at Tmax"
  light_ship_t:
    value: 596.0
    source: "seed 002 Table 1"
  cargo_t:
    value: 1381.5
    source: "seed 002 Table 1"
    note: "cargo capacity at Tmax"
  supplies_t:
    value: 130.8
    source: "seed 002 Table 1"
    note: >-
      'weight of supplies & outfitting'. Light ship 596.0 + cargo 1381.5 = 1977.5 t is the whole
      displacement, so the 130.8 t are not additive (read as included in one of them).
  rho_kg_m3:
    value: 1000.0
    assumed: >-
      FRESH water: an inland vessel on the Danube (Fig. 3: Port of Dunaújváros; also the Rhine
      in the MoVe IT! full-mission simulations). The paper does not state the density.
  speed_km_h:
    value: 11
    source: "seed 002 Table 1"
    note: >-
      'Speed of the vessel - with barge fully loaded' (pushing a loaded barge). Not the solo
      vessel's top speed: the paper's own straight runs of the vessel alone reach about 22 km/h
      (Table 3), which the paper says may be slightly overestimated (Holtrop is a seagoing
      method). Not the speed of the model (design_speed_km_h).
  design_speed_km_h:
    value: 18
    source: "seed 002 Sec. 5"
    note: >-
      the design speed named in the conclusions: the service speed of the model (the approach
      speed of a manoeuvre without --u0 and of the turns below) and the speed at which the
      added masses' coefficients are evaluated (ship kind inland)
  power_kW:
    value: 780
    source: "seed 002 Table 1"
    note: "main engine Deutz RBV 8M 545"
  engine:
    value: "Deutz RBV 8M 545, directly driven"
    source: "seed 002 Table 1"
  rpm_max_rpm:
    value: 393
    source: "seed 002 Table 1"
    note: "'Maximum engine RPM 393 1/min'; directly driven, so also the propeller's maximum"
  n_shafts:
    value: 1
    source: "seed 002 Sec. 3 ('one main engine with a propeller in nozzle in a tunnel')"
  Dp_m:
    value: 1.55
    source: "seed 002 Table 1"
  propeller:
    value: "Ka4-70 in nozzle 19A, FPP, in a tunnel"
    source: "seed 002 Sec. 3 Option No. 3 ('the original Ka4-70 19A (P/D=1.175) propeller') and Sec. 3 ('propeller in nozzle in a tunnel')"
    note: "Table 1 says '5 bladed FPP'; see Z_blades"
  propulsor:
    value: "nozzle propeller"
    source: "seed 002 Sec. 3 Option No. 3 ('the original Ka4-70 19A (P/D=1.175) propeller')"
    note: "the propulsor model of ship kind inland: the Ka4-70 in nozzle 19A (models/herso.py)"
  Z_blades:
    value: 4
    assumed: >-
      the seed contradicts itself: Table 1 says '5 bladed FPP', but the KT/KQ data used by the
      simulator are those of the 'original Ka4-70 19A' propeller (Sec. 3 Option No. 3), and a
      Ka4-70 is a four-bladed Kaplan-series propeller. All trials in this file are those
      simulations, so the model follows the propeller the simulator used: 4 blades, Ka4-70
      open-water characteristics. The real ship may well have 5 blades.
  PD:
    value: 1.175
    source: "seed 002 Sec. 3 Option No. 3 ('Ka4-70 19A (P/D=1.175)')"
  AEA0:
    value: 0.70
    source: "seed 002 Sec. 3 Option No. 3 (series designation Ka4-70: expanded area ratio 0.70)"
  nozzle:
    value: "19A"
    source: "seed 002 Sec. 3 Option No. 3"
  Cb:
    value: 0.9233
    assumed: >-
      derived, not given: displacement / (rho Lpp B T) = 1977.5 / (1.000 x 83.50 x 9.5 x 2.70)
      with the Table 1 values and the assumed fresh water.
  AR_m2:
    value: 10.08
    source: "seed 002 Sec. 3 Option 2"
    note: "total area of all rudder blades: '4 rudder blades with conventional profile and 10.08 m2 total rudder area'"
  n_rudders:
    value: 4
    source: "seed 002 Sec. 3 ('conventional rudder system with 4 rudder blades') and Table 2"
  rudder_type:
    value: "conventional profile"
    source: "seed 002 Sec. 3 Option No. 2, Table 2"
  bow_thruster:
    value: "yes"
    source: "seed 002 Sec. 3 ('a bow thruster'), Fig. 1 (Y_BT)"
    note: "not used in the trials of this file"
  HR_m:
    value: 1.8
    assumed: >-
      rudder blade height, not in the seed (no drawing of the ship available): the blades hang
      below the tunnel within the 2.7 m draught; the same 1.8 m as the HERSO 1 instance of
      tests/test_inland.py
  rudder_rate_deg_s:
    value: 4
    assumed: >-
      not in the seed: Lloyd's Register Rules for Inland Waterways Ships Pt 5 Ch 15 2.1.2
      (power-driven steering, an average 4 deg/s through the whole arc at full speed;
      imorules.com/IWW_PT5_CH15_2.html)
  delta_max_deg:
    value: 35
    assumed: >-
      not in the seed: the rudder angle of the turning circles is not stated ('constant control
      parameters'); 35 deg hard over is assumed. Multi-blade inland rudders in a tunnel often
      turn further (45 deg or more), so this is a weak assumption.
cases:
  1:
    title: "as-is: original length (L = 84.95 m), original propulsion, original 4-bladed conventional rudders"
    changes: {}
  2:
    title: "lengthened vessel (L = 101.45 m), original draught, increased payload; original propeller and rudders"
    changes:
      LOA_m:
        value: 101.45
        source: "seed 002 Table 2 ('L = 101.45 m')"
      Lpp_m:
        value: 100.0
        assumed: >-
          Table 2 gives L = 101.45 m against case 1's 84.95 m, which is the LOA: a 16.50 m
          lengthening (parallel midbody). The same 16.50 m is added to Lpp: 83.50 + 16.50.
      LWL_m:
        value: 101.0
        assumed: "LWL 84.50 m + the 16.50 m lengthening"
      displacement_t:
        value: 2368.3
        assumed: >-
          not in the seed. Same block coefficient (0.9233), same B and draught:
          0.9233 x 100.0 x 9.5 x 2.70 x 1.000 = 2368.3 t. A 16.5 m parallel midbody of midship
          coefficient 0.98 would add a little more (about 2392 t, +1 %).
    retrofit:
      - "hull lengthened by a 16.50 m parallel midbody (MoVeIT! D7.1), same draught, increased payload (not quantified in the seed)"
      - "original propeller and 4-bladed conventional rudders"
  3:
    title: "two-bladed fishtail rudders (6.5 m2 in all)"
    changes:
      AR_m2:
        value: 6.5
        source: "seed 002 Sec. 3 Option 2"
        note: "'2 rudder bladed fishtail rudder configuration has 6.5 m2 total rudder area'"
      n_rudders:
        value: 2
        source: "seed 002 Sec. 3 Option No. 2 ('the outermost blades are removed'), Table 2"
      rudder_type:
        value: "fishtail profile"
        source: "seed 002 Sec. 3 Option No. 2, Table 2"
    retrofit:
      - "rudder: outermost two blades removed, remaining two with fishtail profile"
      - "rudder force coefficients changed (Brix 1992; VEB 1973 model tests); greater profile drag"
  4:
    title: "three-bladed Jenckel rudders (7.5 m2 in all)"
    changes:
      AR_m2:
        value: 7.5
        source: "seed 002 Sec. 3 Option 2"
        note: "'3 bladed Jenckel-type rudder system, which has 7.5 m2 total rudder area'"
      n_rudders:
        value: 3
        source: "seed 002 Sec. 3 Option No. 2, Table 2"
      rudder_type:
        value: "Jenckel type"
        source: "seed 002 Sec. 3 Option No. 2, Table 2"
    retrofit:
      - "rudder: 3-bladed Jenckel-type system; rudder force coefficients changed (Brix 1992; VEB 1973), great drag when deflected"
  5:
    title: "pump propeller (Ship Studio solution), original rudders"
    changes:
      propeller:
        value: "Ship Studio pump propeller (rotor-stator)"
        source: "seed 002 Sec. 3 Option No. 3, Table 2"
      propulsor:
        value: "pump propeller"
        source: "seed 002 Sec. 3 Option No. 3, Table 2"
        note: >-
          the propulsor model of ship kind inland: an ASSUMED characteristic, no data in the
          seed (models/openwater.py pump_propeller_scenario)
    retrofit:
      - "propulsor: Ship Studio pump propeller (MoVeIT! D2.2), designed for equal thrust and torque to the original in 15-18 km/h; no geometry and no four-quadrant KT/KQ data in the seed (the paper extrapolated them from KT/KQ(J))"
      - "original 4-bladed conventional rudders"
trials:
  # Table 3: 1.5 km straight run from rest at full throttle, same engine power in all cases.
  - id: straightrun_c1
    case: 1
    manoeuvre: "straightrun:1500"
    title: "1.5 km straight run from rest at full throttle, case 1 (as-is)"
    measured:
      - {quantity: run_time_s, value: 280, unit: s, kind: simulation, source: "seed 002 Table 3"}
      - {quantity: max_speed_m_s, value: 22.15, unit: km/h, kind: simulation, source: "seed 002 Table 3"}
      - {quantity: mean_speed_m_s, value: 19.29, unit: km/h, kind: simulation, source: "seed 002 Table 3",
         note: "= 1500 m / 280 s"}
  - id: straightrun_c2
    case: 2
    manoeuvre: "straightrun:1500"
    title: "1.5 km straight run from rest at full throttle, case 2 (lengthened)"
    measured:
      - {quantity: run_time_s, value: 330, unit: s, kind: simulation, source: "seed 002 Table 3"}
      - {quantity: max_speed_m_s, value: 21.09, unit: km/h, kind: simulation, source: "seed 002 Table 3"}
      - {quantity: mean_speed_m_s, value: 16.39, unit: km/h, kind: simulation, source: "seed 002 Table 3",
         note: "1500 m / 330 s would be 16.36 km/h: the duration is rounded (about 329.5 s)"}
  - id: straightrun_c3
    case: 3
    manoeuvre: "straightrun:1500"
    title: "1.5 km straight run from rest at full throttle, case 3 (fishtail rudders)"
    measured:
      - {quantity: run_time_s, value: 280, unit: s, kind: simulation, source: "seed 002 Table 3"}
      - {quantity: max_speed_m_s, value: 21.98, unit: km/h, kind: simulation, source: "seed 002 Table 3"}
      - {quantity: mean_speed_m_s, value: 19.29, unit: km/h, kind: simulation, source: "seed 002 Table 3"}
  - id: straightrun_c4
    case: 4
    manoeuvre: "straightrun:1500"
    title: "1.5 km straight run from rest at full throttle, case 4 (Jenckel rudders)"
    measured:
      - {quantity: run_time_s, value: 280, unit: s, kind: simulation, source: "seed 002 Table 3"}
      - {quantity: max_speed_m_s, value: 22.21, unit: km/h, kind: simulation, source: "seed 002 Table 3"}
      - {quantity: mean_speed_m_s, value: 19.32, unit: km/h, kind: simulation, source: "seed 002 Table 3",
         note: "1500 m / 280 s would be 19.29 km/h: the duration is rounded (about 279.5 s)"}
  - id: straightrun_c5
    case: 5
    manoeuvre: "straightrun:1500"
    title: "1.5 km straight run from rest at full throttle, case 5 (pump propeller)"
    measured:
      - {quantity: run_time_s, value: 299, unit: s, kind: simulation, source: "seed 002 Table 3"}
      - {quantity: max_speed_m_s, value: 21.45, unit: km/h, kind: simulation, source: "seed 002 Table 3"}
      - {quantity: mean_speed_m_s, value: 18.06, unit: km/h, kind: simulation, source: "seed 002 Table 3"}
  # Table 4: turning circle from a predefined approach speed, equal in all cases.
  - id: turn_c1
    case: 1
    manoeuvre: "turn:35"
    conditions: {u0: "18 km/h"}
    title: "Turning circle, case 1 (as-is)"
    note: &turnnote >-
      Rudder angle and approach speed are not stated ('a predefined speed, which is equal in
      all cases'; 'constant control parameters'). ASSUMED: 35 deg hard over to starboard, and
      an approach at 18 km/h: the paper says the pump propeller's turn is almost identical to
      the original 'while the vessel speed is in or close to' 15-18 km/h and that the turn then
      slows down, so the turn starts near the top of that range; 18 km/h is also the design
      speed named in the conclusions and below the top speed of every case (21.09-22.21 km/h).
      Not 11 km/h: that is the speed pushing a loaded barge. Swept-path width is about 5 B in
      every case (Sec. 4.2, Fig. 13; not a registry quantity). 'Speed decrease' is the start
      speed against the speed the vessel slows down to (speed_loss_pct).
    measured:
      - {quantity: advance_m, value: 250, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: tactical_diameter_m, value: 210, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: turning_radius_m, value: 82, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: speed_loss_pct, value: 52, unit: "%", kind: simulation, source: "seed 002 Table 4"}
  - id: turn_c2
    case: 2
    manoeuvre: "turn:35"
    conditions: {u0: "18 km/h"}
    title: "Turning circle, case 2 (lengthened)"
    note: *turnnote
    measured:
      - {quantity: advance_m, value: 340, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: tactical_diameter_m, value: 351, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: turning_radius_m, value: 165, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: speed_loss_pct, value: 30, unit: "%", kind: simulation, source: "seed 002 Table 4"}
  - id: turn_c3
    case: 3
    manoeuvre: "turn:35"
    conditions: {u0: "18 km/h"}
    title: "Turning circle, case 3 (fishtail rudders)"
    note: *turnnote
    measured:
      - {quantity: advance_m, value: 260, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: tactical_diameter_m, value: 240, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: turning_radius_m, value: 97, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: speed_loss_pct, value: 46, unit: "%", kind: simulation, source: "seed 002 Table 4"}
  - id: turn_c4
    case: 4
    manoeuvre: "turn:35"
    conditions: {u0: "18 km/h"}
    title: "Turning circle, case 4 (Jenckel rudders)"
    note: *turnnote
    measured:
      - {quantity: advance_m, value: 270, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: tactical_diameter_m, value: 223, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: turning_radius_m, value: 87, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: speed_loss_pct, value: 50, unit: "%", kind: simulation, source: "seed 002 Table 4"}
  - id: turn_c5
    case: 5
    manoeuvre: "turn:35"
    conditions: {u0: "18 km/h"}
    title: "Turning circle, case 5 (pump propeller)"
    note: *turnnote
    measured:
      - {quantity: advance_m, value: 270, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: tactical_diameter_m, value: 223, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: turning_radius_m, value: 76, unit: m, kind: simulation, source: "seed 002 Table 4"}
      - {quantity: speed_loss_pct, value: 57, unit: "%", kind: simulation, source: "seed 002 Table 4"}
readings:
  - "Every trial is the paper's simulator result (kind simulation), not a sea trial; environment calm, infinitely deep water, no wind or current (Sec. 2 and 3)."
  - "Water is fresh, 1000 kg/m3 (Danube inland vessel; assumed, the paper does not state it)."
  - "Loading condition 'constant draught' is read as Tmax 2.70 m at the Table 1 displacement 1977.5 t (fully loaded) in every case; case 2 keeps the draught and gains displacement."
  - "Table 2's 'L = 84.95 m' is the LOA, so case 2's 'L = 101.45 m' is LOA: a 16.50 m lengthening, applied also to Lpp (100.0 m) and LWL (101.0 m) (assumed)."
  - "Case 2 displacement 2368.3 t = same Cb 0.9233 x 100.0 x 9.5 x 2.70 x 1.000 (assumed; a parallel midbody with Cm 0.98 would give about 2392 t)."
  - "Propeller blade number: Table 1 says 5-bladed, the simulator used Ka4-70 (4-bladed) data; Z_blades = 4 is chosen because the trials are those simulations."
  - "Ka4-70 gives AE/A0 = 0.70 by the series designation; P/D = 1.175 as written."
  - "Light ship 596.0 + cargo 1381.5 = 1977.5 t already; supplies 130.8 t are read as included, not additive."
  - "Table 1's 11 km/h is the speed pushing a fully loaded barge; the solo vessel reaches about 22 km/h in the paper's straight runs (the paper warns that Holtrop may overestimate speeds). The 11 km/h is not used as an approach speed."
  - "Straight runs: from rest at full throttle (the same engine power in all cases); 'Max. speed reached' = max_speed_m_s, 'Average speed' (1500 m / duration) = mean_speed_m_s, kept in km/h as written. Durations are rounded: 16.39 and 19.32 km/h imply about 329.5 s and 279.5 s."
  - "Turning circles: rudder angle 35 deg to starboard and approach speed 18 km/h are assumed (see the turn notes); both are candidates for fitting or sensitivity checks."
  - "'Turning radius' = steady turning radius (turning_radius_m); 'Speed decrease' = speed_loss_pct."
  - "Swept-path width about 5 B in every case (Sec. 4.2) is recorded in the turn notes only; it is not a registry quantity."
  - "Case 5 (pump propeller): the seed gives no geometry or propeller data; only the retrofit text records it."
fit:
  note: >-
    Case-1 calibration of the seed's own simulator results (every HERSO value is kind
    simulation): `shipident fit herso1 --case 1 --out fit-herso1`. Predictions for cases 2-5
    (`shipident compare herso1 --fit fit-herso1`, and the report) carry each fitted value over
    as its ratio to the case-1 prior. Free: the wave-resistance scale (Holtrop outside its C_P
    range), the cross-flow coefficient, the rudder's flow straightening and slipstream share,
    and the propeller's thrust factor (the prior reaches only 17.7 km/h against the seed's 22
    km/h).

    Result: converges in 7 condensed Gauss-Newton iterations (a few s), verified; chi2 6.33 on 4.10
    effective dof (1.54 per dof), largest |z| 1.29, every free parameter determined by the data.
    C_W_scale 0.77 +- 0.23, c_lat 0.37 +- 0.11, gamma_R 0.41 +- 0.13, k_slip 0.042 +- 0.009,
    kT_factor 1.86 +- 0.19. Run time 296 s (280), top speed 21.6 km/h (22.15), mean 18.2 km/h
    (19.29); advance 243 m (250), tactical diameter 223 m (210), turning radius 81.6 m (82),
    speed loss 58 % (52).

    Target (every change from case 1 in advance, tactical diameter and straight-run time that
    the seed shows as larger than 5 %, predicted with its sign and within +-50 % of its size): 4
    of the 9 scored changes met, MISSED for 5. Met: case 2 advance (seed +36 %, model +20 %) and
    tactical diameter (+67 %, +34 %: 0.51 of it), case 3 tactical diameter (+14 %, +16 %), case
    4 advance (+8.0 %, +7.5 %). Missed: case 5 all three (run time +6.8 % against +2.0 %,
    advance +8.0 % against -0.6 %, tactical diameter +6.2 % against -1.1 %): the pump propeller
    has no data in the seed, and its characteristic is an assumed scenario (data). Case 4
    tactical diameter (+6.2 % against +10.9 %, 1.76 times): the Jenckel rudders' coefficients
    are assumptions as well (data). Case 2 run time (+17.9 % against +6.3 %, 0.35 of it): the
    seed's lengthened ship loses 4.8 % of its top speed and 15 % of its mean speed over the 1.5
    km, so it accelerates far more slowly than its top speed implies; the model loses 4.6 % and
    5.9 %, as its 20 % more mass and its resistance give (what else the seed's simulator changed
    for case 2 is not in its text).
  case: 1  # the case-1 calibration: `shipident fit herso1` fits case 1's trials
  free: [C_W_scale, c_lat, gamma_R, k_slip, kT_factor]
  kinds: [simulation]
# built by the generic kind inland from the particulars above, in every case (docs/trial-files.md,
# "The built-in ships are ship files"): every parameter is the kind's estimate or assumption
model:
  kind: inland
  values: {}
