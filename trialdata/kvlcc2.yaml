# KVLCC2 tanker at full scale (Lpp 320 m). Schema: docs/trial-files.md.
# The hydrodynamic parameters (models/ships.py) are the model-scale values of the MMG standard
# method applied at full scale without scale-effect corrections (an assumption stated there).
schema: 1
name: kvlcc2
ship: kvlcc2
title: "KVLCC2 tanker, full scale (MMG standard method parameters, Yasukawa & Yoshimura 2015)"
sources:
  YY2015: >-
    Yasukawa, H., Yoshimura, Y. (2015), Introduction of MMG standard method for ship maneuvering
    predictions, J. Mar. Sci. Technol. 20:37-52, doi:10.1007/s00773-014-0293-y (the paper's
    tables were not available here; values reach this file through the public codes below).
  S3: >-
    nikpau/mmgdynamics, src/mmgdynamics/calibrated_vessels.py (kvlcc2_full), citing YY2015.
  S4: MarWaltz/TUD_RL, tud_rl/envs/_envs/MMG_KVLCC2.py (copy of the S3 full-scale dict).
  S5: >-
    unattributed public code file with KVLCC2 full- and model-scale particulars (its origin
    could not be traced; it is cited beside the attributed sources, and alone only where a
    particular says so).
  SIMMAN2020: >-
    SIMMAN 2020 workshop, "Case 1.2: KVLCC2 Deep water, trajectories",
    http://simman2020.kr/contents/test_case_1.2.php (draught 20.8 m full scale, scale 45.714 to
    the 7 m model, 15.5 kn, rudder rate 2.32 deg/s full scale).
length_unit: Lpp_m
particulars:
  Lpp_m:
    value: 320.0
    source: "S3, S4, S5; SIMMAN2020 (7.000 m model at scale 45.714)"
  B_m:
    value: 58.0
    source: "S3, S4, S5"
  T_m:
    value: 20.8
    source: "S3, S4, S5; SIMMAN2020 case 1.2 (even keel 20.8 m)"
  volume_m3:
    value: 312600.0
    source: "S3 (mass 312600 t at its rho), S4, S5"
  rho_kg_m3:
    value: 1025.0
    assumed: "sea water. The motion does not depend on it while the mass is rho * volume."
  xG_m:
    value: 11.2
    source: "S3, S4, S5 (forward of midship)"
  Cb:
    value: 0.810
    source: "S3, S4, S5"
  Dp_m:
    value: 9.86
    source: "S3, S4, S5 (propeller diameter)"
  HR_m:
    value: 15.80
    source: "S5 only (rudder span); 0.345 m x 45.714 = 15.77 m agrees"
  AR_m2:
    value: 112.5
    source: "S3, S4, S5 (movable rudder area)"
  speed_kn:
    value: 15.5
    source: "SIMMAN2020 case 1.2 (design speed 15.5 kn, Fn 0.142)"
  rudder_rate_deg_s:
    value: 2.32
    source: "SIMMAN2020 case 1.2: 2.32 deg/s full scale"
  rudder_max_deg:
    value: 35.0
    assumed: "hard-over rudder angle; the 35 deg turning test of SIMMAN2020 case 1.2 uses it"
trials: []
