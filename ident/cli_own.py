"""The `shipident ship` commands about own ships: `ship template KIND` prints a commented
trial file of a generic kind (docs/trial-files.md, "Your own ship") that loads and simulates
as printed."""

from .errors import UserError
from .models.generic import GENERIC_KINDS

#: KIND -> the commented trial file `ship template KIND` prints. Its numbers are an example
#: (the KVLCC2 7 m model of trialdata/kvlcc2_l7.yaml scaled by 45.714, Froude similarity), to
#: be replaced by the user's own.
TEMPLATES = {"mmg": """\
# A generic single-screw, single-rudder ship (ship: mmg), built from the particulars below:
# every hydrodynamic parameter the MMG model needs is estimated from them (each estimate with
# its source, prior std and range: `shipident params my_ship.yaml`), unless model.values
# gives it. Schema: docs/trial-files.md, "Your own ship".
# Save as my_ship.yaml (name: must equal the file name), replace the example numbers (the
# KVLCC2 7 m model scaled by 45.714) with your ship's, then e.g.
#   shipident params my_ship.yaml
#   shipident simulate my_ship.yaml turn:35
schema: 1
name: my_ship
ship: mmg
title: "My ship (example numbers: KVLCC2 7 m model scaled by 45.714)"
sources:
  example: >-
    trialdata/kvlcc2_l7.yaml particulars scaled by 45.714 (lengths x 45.714, areas x 45.714^2,
    volume x 45.714^3, speed x sqrt(45.714), rudder rate / sqrt(45.714)).
length_unit: Lpp_m
particulars:
  # -- needed by ship: mmg --------------------------------------------------------------
  Lpp_m: {value: 320.0, source: example}          # length between perpendiculars
  B_m: {value: 58.06, source: example}            # beam
  T_m: {value: 21.03, source: example}            # mean draught
  volume_m3: {value: 312389.0, source: example}   # displaced volume (or displacement_t)
  rho_kg_m3: {value: 1025.0, source: example}     # water density
  Cb: {value: 0.81, source: example}              # block coefficient
  xG_m: {value: 11.43, source: example}           # centre of gravity, forward of midship
  Dp_m: {value: 9.874, source: example}           # propeller diameter
  HR_m: {value: 15.77, source: example}           # rudder span
  AR_m2: {value: 112.6, source: example}          # movable rudder area
  speed_kn: {value: 15.5, source: example}        # service speed (or speed_m_s)
  rudder_rate_deg_s: {value: 2.319, source: example}
  rudder_max_deg: {value: 35.0, assumed: "hard over"}
  # -- needed by model.propeller: b_series (Wageningen B-series open water) ------------------
  Z_blades: {value: 4, assumed: "example: a four-bladed propeller"}
  PD: {value: 0.72, assumed: "example: pitch ratio at 0.7 R"}
  AEA0: {value: 0.43, assumed: "example: expanded area ratio"}
  # -- optional: each is estimated when not given (the resistance R_0 and thrust deduction
  #    t_P of Holtrop & Mennen 1982 read them) ------------------------------------------
  # Lwl_m: {value: 325.5, source: ...}     # waterline length (default Lpp_m)
  # S_m2: {value: 27194.0, source: ...}    # wetted surface (default Holtrop's estimate)
  # lcb_pct: {value: 3.48, source: ...}    # centre of buoyancy, % of L forward of midship
  # CM: {value: 0.998, source: ...}        # midship-section coefficient
  # CWP: {value: 0.90, source: ...}        # waterplane coefficient
  # ABT_m2: {value: 0.0, source: ...}      # transverse bulb area (default 0: no bulb)
  # hB_m: {value: 0.0, source: ...}        # height of the bulb's centre above the keel
  # AT_m2: {value: 0.0, source: ...}       # immersed transom area (default 0)
  # C_stern: {value: 0.0, source: ...}     # stern shape: -25 pram .. 0 normal .. 10 U-shaped
model:
  hull: kijima          # linear hull derivatives: kijima | clarke | yoshimura
                        # (the nonlinear ones: Yoshimura & Masumoto 2012 in every case)
  propeller: b_series   # b_series (from Z_blades, PD, AEA0) | quadratic (k_0, k_1, k_2 below)
  values: {}            # any parameter outright, by the names `shipident params` lists:
  # values:
  #   N_r: -0.05
  #   t_P: {value: 0.22, source: "model test report 123"}
  # components, each with its particulars:
  # bow_thruster: {force_kN: 300.0, x_m: 150.0, source: "maker's data"}
  #                     # tunnel thruster: bollard side force (kN), position forward of
  #                     # midship (m); control bow_thruster in [-1, 1]; its loss of
  #                     # effectiveness with speed is assumed (models/propulsors.py)
  # rudder: {area_m2: 112.6, span_m: 15.77, rate_deg_s: 2.319, max_deg: 35.0}
  #                     # in place of the particulars AR_m2, HR_m, rudder_rate_deg_s,
  #                     # rudder_max_deg (give them in one place)
  # plant: {engine: 2-stroke, power_kW: 25000.0, rpm: 76.0, crash_stop_program: fitted}
  #                     # seed 001's propulsion plant: governor, 2-stroke | 4-stroke engine
  #                     # envelope, rated power per shaft (kW) and shaft rpm, CPP pitch
  #                     # actuator, optional control combinator (default) | constant_rev,
  #                     # crash_stop_program fitted | none (default); the propeller becomes a
  #                     # controllable-pitch B-series blade (Z_blades, PD, AEA0) on the plant,
  #                     # set by its lever (--lever PCT, --csp on|off; a crashstop trial
  #                     # applies); the plant's parameters (Kp_gov, blade_rate, comb_P_p100,
  #                     # ...) may be given in values; with a plant, hull: seed001 takes the
  #                     # seed-001 RoRo family's estimates (the built-in roro1)
trials:
  - id: turn35
    manoeuvre: "turn:35"
  - id: zigzag20
    manoeuvre: "zigzag:20/20"
""",
    "twin_screw": """\
# A generic twin-screw, twin-rudder ship (ship: twin_screw) with controllable-pitch propellers
# on diesels at constant revolutions: the seed-001 RoRo model family of the built-in roro2 (MMG
# hull with Kijima's derivatives, Holtrop & Mennen's resistance and propulsion factors, seed
# 001's propulsion plant, blade-element CPPs, MMG rudders), built from the particulars below;
# every parameter not in model.values is estimated or assumed, each with its source
# (`shipident params my_twin.yaml`). Schema: docs/trial-files.md, "Your own ship".
# Save as my_twin.yaml (name: must equal the file name), replace the example numbers (RoRo
# ship 2 of seed 001, trialdata/roro2.yaml, mostly assumed there) with your ship's.
schema: 1
name: my_twin
ship: twin_screw
title: "My twin-screw ship (example numbers: RoRo ship 2 of seed 001)"
sources:
  example: trialdata/roro2.yaml (seed 001 Ship 2; propulsion particulars assumed there).
length_unit: Lpp_m
particulars:
  # -- needed by ship: twin_screw -------------------------------------------------------
  Lpp_m: {value: 182.39, source: example}
  B_m: {value: 26.0, source: example}
  T_m: {value: 5.7, source: example}
  volume_m3: {value: 15000.0, source: example}
  rho_kg_m3: {value: 1025.0, source: example}
  speed_kn: {value: 21.5, source: example}           # service speed
  propulsion: {value: "4-stroke diesels + CPP, constant revolutions", source: example}
  #   (a text starting "2-stroke" gives the slow-speed engine model, else 4-stroke)
  crash_stop_program: {value: "none", source: example}   # "fitted" or not
  power_kW: {value: 6500.0, source: example}         # per shaft
  rpm_max_rpm: {value: 160.0, source: example}       # shaft revolutions
  Dp_m: {value: 4.3, source: example}
  PD: {value: 1.17, source: example}                 # design pitch ratio
  Z_blades: {value: 4, source: example}
  AEA0: {value: 0.6, source: example}
  shaft_separation_m: {value: 9.0, source: example}
  AR_m2: {value: 26.0, source: example}              # both rudders together
  n_rudders: {value: 2, source: example}
  delta_max_deg: {value: 35.0, source: example}
  # -- optional ---------------------------------------------------------------------------
  # rudder_rate_deg_s: {value: 2.32, source: ...}   # default 65/28 deg/s (SOLAS minimum)
  # n_shafts: {value: 2, source: ...}               # must be 2
model:
  values: {}            # any parameter outright, by the names `shipident params` lists
  # bow_thruster: {force_kN: 150.0, x_m: 80.0, source: "maker's data"}
  # plant: {engine: 4-stroke, power_kW: 6500.0, rpm: 160.0, crash_stop_program: none}
  #                     # seed 001's plant as a component, in place of the particulars
  #                     # propulsion, power_kW, rpm_max_rpm, crash_stop_program (give them in
  #                     # one place); optional control constant_rev (default) | combinator
trials:
  - id: turn35
    manoeuvre: "turn:35"
  - id: crashstop
    manoeuvre: "crashstop"
""",
    "waterjet": """\
# A generic waterjet catamaran (ship: waterjet, model.hulls: 2): two demihulls (Kijima's and
# Clarke's derivatives per demihull, amended with speed; shallow-water corrections), two
# steerable waterjets with reversing buckets, wind and wave drift: the seed-000 model family of
# the built-in catamaran, built from the particulars below; every parameter not in
# model.values is estimated or assumed, each with its source (`shipident params
# my_jet.yaml`). A waterjet monohull (hulls: 1): `shipident ship template waterjet --hulls 1`.
# Schema: docs/trial-files.md, "Your own ship".
# Save as my_jet.yaml (name: must equal the file name), replace the example numbers (the seed
# 000 catamaran, trialdata/catamaran.yaml, mostly assumed there) with your ship's.
schema: 1
name: my_jet
ship: waterjet
title: "My waterjet catamaran (example numbers: the seed 000 catamaran)"
sources:
  example: trialdata/catamaran.yaml (seed 000; most particulars assumed there).
length_unit: Lpp_m
particulars:
  # -- needed by ship: waterjet ---------------------------------------------------------
  Lpp_m: {value: 36.0, source: example}
  LOA_m: {value: 40.0, source: example}              # length over all (windage)
  B_m: {value: 11.0, source: example}                # overall beam
  B_demi_m: {value: 2.8, source: example}            # beam of one demihull
  demihull_separation_m: {value: 8.2, source: example}   # centreline to centreline
  T_m: {value: 1.4, source: example}
  displacement_t: {value: 140.0, source: example}
  rho_kg_m3: {value: 1025.0, source: example}
  speed_kn: {value: 22.0, source: example}           # service speed
  n_jets: {value: 2, source: example}
  rpm_max_rpm: {value: 1940, source: example}        # engine revolutions at full power
  jet_nozzle_diameter_m: {value: 0.40, source: example}
  jet_deflection_max_deg: {value: 30, source: example}
model:
  hulls: 2              # 2: a catamaran (1: a monohull, `ship template waterjet --hulls 1`)
  # bow_thruster: {force_kN: 10.0, x_m: 14.0, source: "maker's data"}
  values: {}            # any parameter outright, by the names `shipident params` lists
trials:
  - id: turn30
    manoeuvre: "turn:30"
  - id: zigzag30
    manoeuvre: "zigzag:30/30"
""",
    "inland": """\
# A generic inland motor cargo vessel (ship: inland): one ducted propeller (Ka4-70 in nozzle
# 19A) on a directly driven, power-limited diesel, rudder blades of one of three types, the
# seed-002 cross-flow hull on Holtrop & Mennen's resistance (the model family of the built-in
# herso1), built from the particulars below; every parameter not in model.values is estimated
# or assumed, each with its source (`shipident params my_inland.yaml`). Schema:
# docs/trial-files.md, "Your own ship".
# Save as my_inland.yaml (name: must equal the file name), replace the example numbers (HERSO 1,
# seed 002 Table 1, case 1) with your ship's, then e.g.
#   shipident simulate my_inland.yaml turn:35
schema: 1
name: my_inland
ship: inland
title: "My inland vessel (example numbers: HERSO 1 of seed 002, case 1)"
sources:
  example: >-
    trialdata/herso1.yaml case 1 (seed 002 Table 1), design speed 18 km/h (seed 002 Sec. 5).
length_unit: Lpp_m
particulars:
  # -- needed by ship: inland ------------------------------------------------------------
  Lpp_m: {value: 83.5, source: example}
  B_m: {value: 9.5, source: example}
  T_m: {value: 2.7, source: example}
  displacement_t: {value: 1977.5, source: example}
  rho_kg_m3: {value: 1000.0, source: example}        # fresh water
  Cb: {value: 0.9233, source: example}
  Dp_m: {value: 1.55, source: example}               # propeller diameter (in its nozzle)
  PD: {value: 1.175, source: example}                # pitch ratio of the Ka4-70
  Z_blades: {value: 4, source: example}
  rpm_max_rpm: {value: 393.0, source: example}       # directly driven: engine = shaft rpm
  power_kW: {value: 780.0, source: example}          # rated engine power
  AR_m2: {value: 10.08, source: example}             # all rudder blades together
  n_rudders: {value: 4, source: example}             # rudder blades
  rudder_type: {value: "conventional profile", source: example}
  #   (conventional profile | fishtail profile | Jenckel type)
  HR_m: {value: 1.8, assumed: "example: blade height below the tunnel"}
  delta_max_deg: {value: 35.0, assumed: "hard over"}
  rudder_rate_deg_s: {value: 4.0, assumed: "Lloyd's Register inland rules, 4 deg/s average"}
  speed_km_h: {value: 18.0, source: example}         # service speed (or speed_kn, speed_m_s)
  # -- optional (the HERSO 1 assumptions when not given) --------------------------------
  LWL_m: {value: 84.5, source: example}              # waterline length (default Lpp_m)
  # xG_m: {value: 0.845, source: ...}     # centre of gravity (default 1 % of L_WL forward)
  # CM: {value: 0.99, source: ...}        # midship-section coefficient (default 0.99)
  # CWP: {value: 0.93, source: ...}       # waterplane coefficient (default 0.93)
  # lcb_pct: {value: 1.0, source: ...}    # centre of buoyancy, % of L fwd (default 1.0)
  # propulsor: {value: "nozzle propeller", source: ...}
  #   (nozzle propeller: the Ka4-70 in nozzle 19A, the default | pump propeller: HERSO 1
  #   case 5's assumed pump-propeller scenario)
  # design_speed_km_h: {value: 18.0, source: ...}   # read before speed_km_h, speed_kn,
  #   speed_m_s where the design speed is not the service speed (HERSO 1: 18 against 11)
model:
  values: {}            # any parameter outright, by the names `shipident params` lists:
  # values:
  #   c_lat: {value: 0.6, source: "captive test"}
  # the rudder as a component, in place of the particulars AR_m2, n_rudders, rudder_type,
  # HR_m, rudder_rate_deg_s, delta_max_deg (give them in one place):
  # rudder: {type: "fishtail profile", blades: 4, area_m2: 10.08, height_m: 1.8,
  #          rate_deg_s: 4.0, max_deg: 35.0, source: "retrofit drawing"}
  # a bow thruster of your own, in place of the assumed one (24 kN at 0.45 L forward):
  # bow_thruster: {force_kN: 40.0, x_m: 38.0, source: "maker's data"}
trials:
  - id: turn35
    manoeuvre: "turn:35"
  - id: run1500
    manoeuvre: "straightrun:1500"
""",
}


#: `ship template waterjet --hulls 1`: a waterjet monohull
MONOHULL_TEMPLATE = """\
# A generic waterjet monohull (ship: waterjet, model.hulls: 1): the seed-000 catamaran model
# family with one hull (Clarke's derivatives for the hull, amended with speed; the cross-flow
# drag of its sections; shallow-water corrections), steerable waterjets with reversing buckets
# on the centreline (n_jets: 1) or a symmetric pair (n_jets: 2, jet_separation_m apart), wind
# and wave drift, built from the particulars below; every parameter not in model.values is
# estimated or assumed, each with its source (`shipident params my_jet1.yaml`). Schema:
# docs/trial-files.md, "Your own ship".
# Save as my_jet1.yaml (name: must equal the file name), replace the example numbers (made up
# for a 30 m fast patrol craft) with your ship's.
schema: 1
name: my_jet1
ship: waterjet
title: "My waterjet monohull (example numbers: a made-up 30 m fast craft)"
sources:
  example: made-up numbers of a 30 m waterjet craft (an example, not a real ship).
length_unit: Lpp_m
particulars:
  # -- needed by ship: waterjet with hulls: 1 ---------------------------------------------
  Lpp_m: {value: 30.0, source: example}
  LOA_m: {value: 33.0, source: example}              # length over all (windage)
  B_m: {value: 6.5, source: example}                 # beam of the hull
  T_m: {value: 1.3, source: example}
  displacement_t: {value: 100.0, source: example}
  rho_kg_m3: {value: 1025.0, source: example}
  speed_kn: {value: 25.0, source: example}           # service speed
  n_jets: {value: 2, source: example}                # 1: on the centreline, 2: a pair
  jet_separation_m: {value: 2.4, source: example}    # with 2 jets: nozzle to nozzle
  rpm_max_rpm: {value: 2100, source: example}        # engine revolutions at full power
  jet_nozzle_diameter_m: {value: 0.35, source: example}
  jet_deflection_max_deg: {value: 30, source: example}
model:
  hulls: 1              # a monohull (2, the default: a catamaran, `ship template waterjet`)
  values: {}            # any parameter outright, by the names `shipident params` lists
  # bow_thruster: {force_kN: 10.0, x_m: 12.0, source: "maker's data"}
trials:
  - id: turn30
    manoeuvre: "turn:30"
  - id: zigzag20
    manoeuvre: "zigzag:20/20"
"""


def register(sub, parser_class):
    """Add this module's subcommands to the subparsers `sub`."""
    ship = sub.add_parser("ship", help="own ships: a generic kind's trial-file template")
    ssub = ship.add_subparsers(dest="ship_command", parser_class=parser_class)
    ssub.required = True
    p = ssub.add_parser("template", help="print a commented trial file of a generic ship kind")
    p.add_argument("kind", help=f"the generic kind: {', '.join(GENERIC_KINDS)}")
    p.add_argument("--hulls", type=int, choices=(1, 2), default=None,
                   help="waterjet only: 2 a catamaran (the default), 1 a monohull")
    p.set_defaults(func=cmd_ship_template)


def cmd_ship_template(args):
    if args.kind not in TEMPLATES:
        raise UserError(f"ship template: unknown kind {args.kind!r} (known kinds: "
                        f"{', '.join(sorted(TEMPLATES))})")
    if args.hulls is not None and args.kind != "waterjet":
        raise UserError(f"ship template: --hulls is for the kind 'waterjet', not {args.kind!r}")
    print(MONOHULL_TEMPLATE if args.hulls == 1 else TEMPLATES[args.kind], end="")
    return 0
