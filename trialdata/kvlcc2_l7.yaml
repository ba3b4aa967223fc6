# KVLCC2 tanker, 7 m model (scale 1:45.714) of the MMG standard method paper.
# Schema: docs/trial-files.md. The hydrodynamic parameters of the model are not particulars:
# they live in models/ships.py with their sources.
#
# The paper's body (tables, figures) was not retrievable here; the particulars below are those
# that several public codes citing the paper hard-code identically (the sources S1, S2 and S5
# below), cross-checked against the SIMMAN 2020 case page.
# No citable published values of turning or zig-zag results were found, so the trials below
# carry the standard SIMMAN test conditions only (no measured quantities).
schema: 1
name: kvlcc2_l7
ship: kvlcc2_l7
title: "KVLCC2 7 m model (MMG standard method, Yasukawa & Yoshimura 2015)"
sources:
  YY2015: >-
    Yasukawa, H., Yoshimura, Y. (2015), Introduction of MMG standard method for ship maneuvering
    predictions, J. Mar. Sci. Technol. 20:37-52, doi:10.1007/s00773-014-0293-y (the paper's
    tables were not available here; values reach this file through the public codes below).
  S1: >-
    ShipMMG/shipmmg (Python, MIT), tests/test_mmg_3dof.py and shipmmg_example.ipynb, HEAD b004dab:
    KVLCC2 L7 particulars and MMG parameters citing YY2015.
  S2: ShipMMG/ShipMMG.jl (Julia), src/data.jl get_KVLCC2_L7_basic_params, commit 17e99f7.
  S5: >-
    unattributed public code file with KVLCC2 full- and model-scale particulars (its origin
    could not be traced; it is cited beside the attributed sources, and alone only where a
    particular says so).
  SIMMAN2020: >-
    SIMMAN 2020 workshop, "Case 1.2: KVLCC2 Deep water, trajectories", instructions to
    participants, http://simman2020.kr/contents/test_case_1.2.php (Lpp 7.000 m, scale 45.714,
    Fn 0.142 = 15.5 kn full scale = 1.18 m/s, rudder rate 15.68 deg/s model scale, yaw radius of
    gyration 0.24 Lpp in air, fresh water rho 1000; free-running tests by MARIN, HSVA, CTO).
length_unit: Lpp_m
particulars:
  Lpp_m:
    value: 7.00
    source: "S1, S2, S5 (KVLCC2 L7); SIMMAN2020 case 1.2: Lpp = 7.000 m"
  B_m:
    value: 1.27
    source: "S1, S2, S5"
  T_m:
    value: 0.46
    source: "S1, S2, S5 (draught d); SIMMAN2020 gives 0.455 m (20.8 m / 45.714)"
  volume_m3:
    value: 3.27
    source: "S1, S2, S5 (displacement volume)"
  rho_kg_m3:
    value: 1025.0
    source: "S1, S2 (rho used with the MMG parameters)"
    note: >-
      SIMMAN2020's free-running tests are in fresh water (rho 1000). The motion does not depend
      on rho as long as the mass is rho * volume: every force and every mass in the model scales
      with rho, so only dimensional outputs (thrust in N) change.
  xG_m:
    value: 0.25
    source: "S1, S2, S5 (longitudinal centre of gravity, forward of midship)"
  Cb:
    value: 0.810
    source: "S1, S2, S5"
  Dp_m:
    value: 0.216
    source: "S1, S2, S5 (propeller diameter)"
  HR_m:
    value: 0.345
    source: "S1, S2, S5 (rudder span)"
  AR_m2:
    value: 0.0539
    source: "S1, S2, S5 (profile area of the movable rudder)"
  speed_m_s:
    value: 1.179
    source: >-
      SIMMAN2020 case 1.2: approach speed Fn 0.142, 15.5 kn full scale at scale 45.714,
      15.5 * 1852/3600 / sqrt(45.714) = 1.179 m/s (the page rounds to 1.18 m/s)
    note: "S1 and S2 run their examples at u = 2.29 * 0.512 = 1.172 m/s with n = 17.95 rps."
  rudder_rate_deg_s:
    value: 15.68
    source: "SIMMAN2020 case 1.2: 15.68 deg/s model scale (2.32 deg/s full scale)"
  rudder_max_deg:
    value: 35.0
    assumed: "hard-over rudder angle; the 35 deg turning test of SIMMAN2020 case 1.2 uses it"
trials:
  - id: simman-zigzag-20-20
    manoeuvre: "zigzag:20/20"
    conditions: {u0: "1.179 m/s", rudder_rate: 15.68}
    title: "SIMMAN 2020 case 1.2.2: 20/20 zig-zag, starting to starboard, self-propelled at Fn 0.142"
    note: >-
      Test definition only (SIMMAN2020 case 1.2). The measured overshoot angles (MARIN free-running
      model tests) were not retrievable here, so nothing is recorded as measured.
  - id: simman-turn-port-35
    manoeuvre: "turn:-35"
    conditions: {u0: "1.179 m/s", rudder_rate: 15.68}
    title: "SIMMAN 2020 case 1.2.3: 35 deg turning circle to port, self-propelled at Fn 0.142"
    note: >-
      Test definition only (SIMMAN2020 case 1.2). The measured advance and tactical diameter
      (MARIN free-running model tests) were not retrievable here, so nothing is recorded as
      measured.
readings:
  - >-
    x'_P (effective propeller position in beta_P): the public codes disagree (-0.48, -0.65,
    -0.69); models/ships.py uses -0.48, see the parameter's source there.
