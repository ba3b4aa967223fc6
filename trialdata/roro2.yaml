# RoRo ferry "Ship 2" of seed 001 (Krüger & Haack 2004). Schema: docs/trial-files.md.
# Twin screw, 4-stroke diesels, controllable-pitch propellers at constant revolutions.
schema: 1
name: roro2
ship: roro2
title: "RoRo Ship 2 (seed 001): twin-screw 4-stroke + CPP at constant revs; turning circle and crash stop"
sources:
  seed001: >-
    Krüger, S., Haack, T. (2004), Design of propulsion control systems based on the simulation
    of nautical manoeuvres, 9th Symposium on Practical Design of Ships and Other Floating
    Structures (PRADS 2004), Lübeck-Travemünde, Germany, Schiffbautechnische Gesellschaft
    (TU Hamburg-Harburg, Ship Design and Information Technology). Cited in this file as
    'seed 001' with the table (Table 3: Ship 2 particulars; Table 4: turning circle; Table 6: crash stop) or section.
  imo_msc137: >-
    IMO Resolution MSC.137(76) (2002), Standards for ship manoeuvrability, and MSC/Circ.1053
    (2002), Explanatory notes (35 deg standard turn; stopping criterion on track reach).
length_unit: Lpp_m
particulars:
  Lpp_m:
    value: 182.390
    source: "seed 001 Table 3"
  B_m:
    value: 26.00
    source: "seed 001 Table 3"
  T_m:
    value: 5.7
    source: "seed 001 Table 3"
    note: "'TD', read as the design draught; the trial draught is not stated"
  volume_m3:
    value: 15000
    source: "seed 001 Table 3"
    note: "'Approx. 15,000 m3'"
  rho_kg_m3:
    value: 1025.0
    assumed: "sea water: the sea trials of a RoRo ferry; the trial site is not stated"
  speed_kn:
    value: 21.5
    source: "seed 001 Table 3"
    note: "service speed 'approx. 21.5 Knots'"
  propulsion:
    value: "4-stroke diesels + CPP, constant revolutions"
    source: "seed 001 Table 3 ('4-stroke / CPP') and Sec. Examples ('Controllable Pitch Propellers in constant rev. mode')"
  n_shafts:
    value: 2
    source: "seed 001 Sec. Examples ('Ship 2 is a twin screw vessel')"
  crash_stop_program:
    value: "none"
    source: "seed 001 Sec. Crash-Stop Manoeuvre Simulation ('Such a program is not implemented in the power plant of Ship 2')"
  Cb:
    value: 0.5549
    assumed: >-
      derived, not given: volume / (Lpp B T) = 15000 / (182.390 x 26.00 x 5.7) with the seed
      001 Table 3 values; the volume is approximate, so Cb is too.
  power_kW:
    value: 6500
    assumed: >-
      not in the seed. Installed power PER SHAFT (2 shafts, 13,000 kW in all) of medium-speed
      4-stroke engines geared to each CPP: Admiralty estimate P = Delta^(2/3) V^3 / C with
      Delta about 15,400 t, V 21.5 kn and C about 450-500 gives 12,300-13,700 kW.
  rpm_max_rpm:
    value: 160
    assumed: >-
      not in the seed. Constant PROPELLER shaft speed of a geared medium-speed plant on a twin-
      screw ferry (140-180 rpm is usual); the engines run at constant speed (constant-rev mode).
  Dp_m:
    value: 4.3
    assumed: >-
      not in the seed. Propeller diameter limited by the 5.7 m draught: D/T = 0.75, usual for
      twin-screw RoRo ferries.
  PD:
    value: 1.17
    assumed: >-
      Revised after the first prior check (2026-12-14): with P/D 1.0 the modelled ship reached only 19.3 kn at full ahead, below the seed's service speed (Table 3, about 21.5 kn) and the 20.3 kn of its crash stop; P/D 1.17 absorbs the rated power at 21.7 kn.
      not in the seed. Design pitch ratio of a twin-screw ferry CPP (0.9-1.2 usual); the seed
      gives pitch only as % of design pitch (73 % / 82 % in the turn).
  Z_blades:
    value: 4
    assumed: "not in the seed. Four blades, the usual number for ferry CPPs."
  AEA0:
    value: 0.60
    assumed: "not in the seed. Expanded area ratio of a twin-screw ferry CPP (0.55-0.7 usual)."
  shaft_separation_m:
    value: 9.0
    assumed: >-
      not in the seed. Transverse distance between the two shafts, about 0.35 B (B = 26.00 m),
      usual for twin-screw RoRo ferries with room for the propellers under the flat stern.
  AR_m2:
    value: 26.0
    assumed: >-
      not in the seed. TOTAL rudder area of the two rudders (2 x 13.0 m2), about 2.5 % of
      Lpp T (26.0 / (182.390 x 5.7)); the DNV minimum T L / 100 (1 + 25 (B/L)^2) would be
      15.7 m2, ferries carry more.
  n_rudders:
    value: 2
    assumed: "not in the seed: twin rudders, one behind each screw"
  delta_max_deg:
    value: 35
    assumed: "not in the seed: the usual hard-over angle, and the IMO standard turning angle"
trials:
  - id: turn35
    manoeuvre: "turn:35"
    conditions: {u0: "21.5 kn"}
    title: "Turning circle, Ship 2: measured and simulated (Table 4); simulated pitch per shaft"
    note: >-
      Neither the steering angle nor the approach speed is in the seed: 35 deg (the IMO
      MSC.137 standard turn, hard over) and the service speed of about 21.5 kn (Table 3) are
      ASSUMED. The side of the turn is not stated; starboard assumed. In the turn the CPP
      governor reduces pitch (constant revolutions): outer propeller to 73 %, inner to 82 % of
      design pitch (paper's simulation, Fig. 11). In a turn to starboard the outer shaft is the
      PORT one, so the per-shaft list (port first) is [73, 82].
    measured:
      - {quantity: tactical_diameter_m, value: 537, unit: m, kind: sea_trial, source: "seed 001 Table 4"}
      - {quantity: tactical_diameter_m, value: 472, unit: m, kind: simulation, source: "seed 001 Table 4"}
      - {quantity: advance_m, value: 444, unit: m, kind: sea_trial, source: "seed 001 Table 4"}
      - {quantity: advance_m, value: 504, unit: m, kind: simulation, source: "seed 001 Table 4"}
      - {quantity: pitch_ratio_pct, value: [73, 82], unit: "%", kind: simulation,
         source: "seed 001 Sec. Turning Circle Simulation (Fig. 11)",
         note: "port (outer in a starboard turn) 73 %, starboard (inner) 82 % of design pitch"}
  - id: crashstop
    manoeuvre: "crashstop"
    conditions: {u0: "20.3 kn", csp: "off"}
    title: "Crash stop from full ahead (20.3 kn), no crash-stop program: simulated and measured (Table 6)"
    note: >-
      Ship 2's plant has no crash-stop program, so both columns are csp off; wind-milling
      between 15 and 40 s in the simulation (Fig. 20). 'Stopping Distance' read as track reach,
      as for Ship 1. Table 6 flattened: 'Zero Pitch at 40 s' has one value, read as the
      simulated column (the measured one is not given).
    measured:
      - {quantity: track_reach_m, value: 775, unit: m, kind: simulation, source: "seed 001 Table 6"}
      - {quantity: stop_time_s, value: 146, unit: s, kind: simulation, source: "seed 001 Table 6"}
      - {quantity: zero_pitch_time_s, value: 40, unit: s, kind: simulation, source: "seed 001 Table 6"}
      - {quantity: track_reach_m, value: 887, unit: m, kind: sea_trial, source: "seed 001 Table 6"}
      - {quantity: stop_time_s, value: 188, unit: s, kind: sea_trial, source: "seed 001 Table 6"}
  - id: crashstop_csp_on
    manoeuvre: "crashstop"
    conditions: {u0: "20.3 kn", csp: "on"}
    title: "Crash stop from 20.3 kn with a hypothetical crash-stop program (paper's what-if simulation)"
    note: >-
      'A Crash Stop Program would reduce the stopping distance to 742 m (775m without CSP)':
      a simulation of a plant Ship 2 does not have. Only the distance is given.
    measured:
      - {quantity: track_reach_m, value: 742, unit: m, kind: simulation,
         source: "seed 001 Sec. Crash-Stop Manoeuvre Simulation (text after Table 6 reference)"}
readings:
  - "T 5.7 m ('TD') is the design draught; the trial loading condition is not stated, so the trials are taken at T_m and volume_m3."
  - "Cb 0.5549 = volume/(Lpp B T) from the approximate Table 3 volume (assumed)."
  - "Propeller, engine, shaft and rudder particulars are not in the seed: assumed typical values for a 182 m, 21.5 kn twin-screw RoRo (each 'assumed' says why); power_kW is per shaft, AR_m2 is the total of both rudders."
  - "Turning circle: steering angle 35 deg (IMO standard turn) and approach at the service speed 21.5 kn are assumed; the turn is taken to starboard."
  - "Pitch 73 % (outer) / 82 % (inner): in a starboard turn the outer shaft is port, so pitch_ratio_pct = [73, 82] port first; kind simulation (Fig. 11 is the simulated power plant)."
  - "'Stopping Distance' = track reach (IMO MSC.137 criterion), as for Ship 1."
  - "Table 6's single 'Zero Pitch at 40 s' belongs to the simulated column; the measured zero-pitch time is not given."
  - "Both Table 6 columns are without a crash-stop program (Ship 2 has none); the 742 m with a program is a separate what-if simulation (csp on)."
  - "Crash-stop approach 20.3 kn is written in the figure captions ('from full ahead (20.3 kn)') and kept as written."
fit:
  note: >-
    Fits the sea-trial values of Tables 4 and 6 (tactical diameter, advance, crash-stop track
    reach and stopping time: 4 values) with 2 free parameters, so 2 degrees of freedom before
    the priors, as for Ship 1: N_r for the turn, the thrust deduction astern for the stop (prior
    0 +- 0.15, assumed as for Ship 1). Both trials are fitted by multiple shooting with the
    condensed Gauss-Newton solver. The plant holds the engine on a limit through smooth but
    steep switches for much of both trials: in the turn (constant revolutions) the load control
    keeps the pitch where the engine just carries the load (its switch 0.2 % rack wide, the
    rack limits' 1 %); in the stop without a crash-stop program the propeller drives the shaft
    to the overspeed cut (1 % of rated speed wide) with the turbine protection slowing the
    reversal (16-40 s), then the 4-stroke's torque limit with the load control taking pitch
    off (from 55 s to the stop). There the continuity defects are strongly nonlinear in the
    node states, and Newton's method from the forward run's nodes can stall (the turn's: defects
    up to 3.5e-3 in the pitch, 2.6e-5 after 20 steps); the constraints are then solved from the
    intervals chained forward (docs/method.md, the solver's condensing step).

    Result: converges in 10 Gauss-Newton iterations (12 evaluations, 1 re-grid, 2 of them
    solved from the chained intervals; 30 s of solver time, about 1 min in all on the loaded
    2-core machine), verified (the re-simulation within 1.4e-4 relative); objective 18.15645,
    the all-forward fit's 18.15302 (docs/benchmarks.md; the two transcriptions'
    discretisations apart). The former fit (the crash stop forward-simulated, IPOPT, 20
    iterations) gave the values below to the digits given, the turn's pitch 0.1 % of design
    lower. chi2 4.47 on 2.45
    effective dof; N_r -0.0013 +- 0.0043 (prior -0.0299 +- 0.0100: 2.8 sigma away, almost no
    linear yaw damping, which says the prior turn is too wide for another reason than N_r),
    t_P_astern 0.35 +- 0.08. Tactical diameter 551 m (measured 537, +2.6 %), advance 475 m
    (444, +6.9 %), track reach 850 m (887, -4.1 %), stopping time 161 s (188, -14.5 %). The
    fitted model with a crash-stop program stops in 839 m, 1.3 % shorter (the seed's
    simulation: 775 and 742 m, 4.3 %). Pitch in the turn: outer 77.7 %, inner 77.4 % of design
    (seed 73 and 82 %).

    Target, every value within 5 %: MISSED for the advance (+6.9 %) and the stopping time (-14.5
    %). The advance is the turn's initial response and the tactical diameter its steady part;
    the trial's advance is short for its diameter (444 / 537 = 0.83, the model's 0.86), and one
    yaw derivative moves both together (model: the parameters that set the first 90 deg apart
    from the steady turn, the rudder's force at the start and the yaw inertia, are held at their
    priors to keep 2 degrees of freedom). The stop: the trial's mean speed from the order to
    rest is 887 m / 188 s = 4.7 m/s, the model's 5.3 m/s at about the same reach, so the trial
    ends with a longer slow tail; the one parameter of the stop, the thrust deduction astern,
    moves reach and time together (model, or data: when a ship is 'stopped' is read at sea from
    a small residual speed).
  free: [N_r, t_P_astern]
  targets: {within_pct: 5}  # the case study's acceptance
  priors:
    t_P_astern: {mean: 0.0, std: 0.15}

# The ship is built by the generic kind 'twin_screw' (shipident.models.generic_twin,
# docs/trial-files.md) from its particulars above: every parameter is the kind's estimate
# from them (seed 001's formulas and Holtrop & Mennen's, models/roro.py names each source),
# so no value is given here.
model:
  kind: twin_screw
  values: {}
