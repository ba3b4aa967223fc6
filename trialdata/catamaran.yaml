# Twin-waterjet catamaran of seed 000 (Mou, Zou, Zhang). Schema: docs/trial-files.md.
#
# Only the end of the paper survived (from Fig. 10 on): the vessel's particulars are NOT in the
# seed. Every particular below except the engine rpm and the number of jets is an assumption
# for a representative twin-waterjet catamaran ferry that is consistent with what the text
# gives; a fit must not depend on these values being exact.
schema: 1
name: catamaran
ship: catamaran
title: "Twin-waterjet catamaran (seed 000): sea-trial zig-zag, turning and stopping, simulated turn/acceleration"
sources:
  seed000: >-
    Mou, J., Zou, Z.-J., Zhang, X. (Wuhan University of Technology; Dalian University of
    Technology): paper on a mathematical model of manoeuvring motion for a waterjet propelled
    catamaran, in which rotatable propellers are substituted for the waterjets (NSFC grant
    10272085). Only the end (from Fig. 10, Sec. 5.2 Sea Trial Data, 5.3 Analyze and Discussion,
    6 Conclusions, references) survived; title, venue and year are not in the surviving
    text. The same text is on the Nippon Foundation library site,
    http://nippon.zaidan.info/seikabutsu/2003/00574/contents/0428.htm. Cited in this file as
    'seed 000' with the table (Tables 2-4: sea-trial zig-zag overshoots, turning diameters,
    stopping trial), section or figure.
  austal: >-
    Austal, "Catamaran Manual, Appendix C: Sea Trial Manoeuvring Data" (reference [2] of seed
    000; not available here). Cited as the origin of the sea-trial data, which is why an
    Austal-type aluminium fast-ferry catamaran is assumed.
  kijima1990: >-
    Kijima, K., Nakiri, Y., Tsutsui, Y. (1990), Prediction Method of Ship Manoeuvrability in
    Deep and Shallow Waters, Proc. MARSIM & ICSM'90, Tokyo, pp. 311-318 (reference [8] of seed
    000: the hydrodynamic derivatives of the paper's model).
length_unit: Lpp_m
particulars:
  LOA_m:
    value: 40.0
    assumed: >-
      not in the seed. Waves of 15 m length are the paper's seaway test case (Fig. 13) and an
      Austal-type fast ferry is cited (refs [2], [4]): a vessel of roughly 30-45 m; 40 m LOA is
      taken as the middle of that range.
  Lpp_m:
    value: 36.0
    assumed: >-
      not in the seed. Waterline length of a 40 m LOA transom-stern catamaran (about 0.9 LOA);
      this is the length the unit L of Tables 3 and 4 means in this file. Consistency check with
      Table 4: 1.5 L = 54 m in 14 s is a mean speed of 3.9 m/s during the stop; with idle plus
      reverse thrust and a resistance that rises steeply with speed, the deceleration is largest
      at first and the mean speed is 1/3 to 1/2 of the approach speed, i.e. an approach of
      7.7-11.6 m/s (15-22.5 kn), a plausible full speed for a ferry of this length.
    note: "2.5 L = 90 m (Table 3 turning diameter), 8 L = 288 m, 1.5 L = 54 m (Table 4)."
  B_m:
    value: 11.0
    assumed: >-
      not in the seed. Overall beam of a 36-40 m passenger catamaran (B/L about 0.3, typical of
      Austal-type fast ferries).
  B_demi_m:
    value: 2.8
    assumed: >-
      not in the seed. Demihull waterline beam; demihull L/b of about 13, typical of slender
      fast-ferry demihulls.
  demihull_separation_m:
    value: 8.2
    assumed: >-
      not in the seed. Centreline-to-centreline distance of the demihulls, B_m - B_demi_m
      (11.0 - 2.8 m); separation/L = 0.23, within the 0.2-0.4 usual for fast catamarans.
  T_m:
    value: 1.4
    assumed: >-
      not in the seed. Demihull draught of a lightweight aluminium catamaran of this size
      (waterjet craft have no propeller below the keel).
  displacement_t:
    value: 140.0
    assumed: >-
      not in the seed. Loaded displacement of a 40 m aluminium passenger catamaran; with the
      assumed demihull dimensions it gives a demihull block coefficient of 0.48
      (140 / 1.025 / 2 / (36.0 x 2.8 x 1.4)), a usual value for round-bilge fast demihulls.
  rho_kg_m3:
    value: 1025.0
    assumed: >-
      sea water. The trial site is not stated; an Austal-type ferry is tested at sea. If the
      vessel was an inland catamaran (ref. [7] is about inland catamarans) fresh water 1000
      kg/m3 would apply; the difference (2.5 %) is well inside the other assumptions.
  n_jets:
    value: 2
    source: "seed 000 Sec. 5.3 item 3 ('the differences between the thrust of two jets'), Tables 2-4 (RPM per engine, port/starboard)"
  n_shafts:
    value: 2
    source: "seed 000 Tables 2-4 (engine RPM given per engine as port/starboard, e.g. 1940/600)"
    note: "one engine per waterjet"
  propulsion:
    value: "2 high-speed diesel engines, each driving a steerable waterjet with reversing bucket"
    source: "seed 000 Sec. 5.2 Tables 2-4 and Sec. 6 (waterjet propelled catamaran, two jets, reverse at 1600 RPM)"
  rpm_max_rpm:
    value: 1940
    source: "seed 000 Tables 2, 3, 4 (engine RPM 1940/1940, the full-speed trials)"
    note: >-
      reading: 1940 RPM is the highest engine speed of every trial ('at full speed', Sec. 5.3
      item 4) and is taken as the maximum engine speed.
  rpm_reverse_rpm:
    value: 1600
    source: "seed 000 Table 4 caption ('throttle back to idle and into reverse at 1600')"
  jet_nozzle_diameter_m:
    value: 0.40
    assumed: >-
      not in the seed. Nozzle diameter of a waterjet of the size used on 35-45 m fast ferries
      (inlet about 0.6-0.7 m, nozzle about 0.6 of the inlet); ref. [5] names KaMeWa jets.
    note: "nozzle area pi/4 x 0.40^2 = 0.126 m2 per jet"
  jet_deflection_max_deg:
    value: 30
    source: "seed 000 Table 3 (steering angle 30 deg/30 deg) and Table 2 (30 deg zig-zag)"
    note: "reading: 30 deg is the largest deflection used, taken as the maximum"
  power_kW:
    value: 1200
    assumed: >-
      not in the seed. Rated power PER ENGINE (2 engines, 2400 kW in all) of a high-speed
      diesel rated near 1940 RPM, as fitted to 35-45 m ferries; 2400 kW for 140 t (17 kW/t)
      gives roughly the assumed 22 kn with a waterjet propulsive efficiency of about 0.55-0.6.
  speed_kn:
    value: 22.0
    assumed: >-
      not in the seed; the approach (full) speed at 1940/1940 RPM is unknown. 22 kn is at the
      top of the 15-22.5 kn that Table 4 implies (see Lpp_m). It is best treated in the fit as
      a FITTED quantity with a prior (mean 22 kn, standard deviation about 4 kn), not as data.
trials:
  - id: zigzag30_rpm1940
    manoeuvre: "zigzag:30/30,n=5"
    conditions: {rpm: "1940/1940"}
    title: "30 deg zig-zag at engine RPM 1940/1940 (sea trial)"
    note: >-
      '30 deg zig-zag' read as 30/30: jet deflection 30 deg, execute at 30 deg heading
      deviation, the usual naming of zig-zags (10/10, 20/20). The slash in Table 3's
      '30 deg/30 deg' is a different thing: the deflection of the port and starboard jets.
      First deflection to starboard assumed (not stated). Approach speed: the unknown full
      speed at 1940 RPM (fitted, see speed_kn).
    measured:
      - {quantity: overshoot_deg, value: [13, 5, 5, 7, 6], unit: deg, kind: sea_trial,
         source: "seed 000 Table 2", sigma: 2, note: "assumed measurement uncertainty"}
  - id: zigzag30_rpm1000
    manoeuvre: "zigzag:30/30,n=5"
    conditions: {rpm: "1000/1000"}
    title: "30 deg zig-zag at engine RPM 1000/1000 (sea trial)"
    note: "as zigzag30_rpm1940, from the steady speed at 1000/1000 RPM"
    measured:
      - {quantity: overshoot_deg, value: [11, 17, 17, 18, 16], unit: deg, kind: sea_trial,
         source: "seed 000 Table 2", sigma: 2, note: "assumed measurement uncertainty"}
  - id: turn30_rpm1940
    manoeuvre: "turn:30"
    conditions: {rpm: "1940/1940"}
    title: "Turn with both jets deflected 30 deg at engine RPM 1940/1940 (sea trial; paper's simulation)"
    note: >-
      Table 3 'Steering Angle 30 deg/30 deg' = port/starboard jet deflection, both 30 deg;
      turn to starboard assumed (the side is not stated). 'Turning Diameter' read as the steady
      turning-circle diameter (turning_diameter_m), not the tactical diameter, because the
      authors themselves relate the 2.5 L to the steady yaw rate (Sec. 5.3 item 4: r' = 2 L / D
      = 0.8 for D = 2.5 L). The speed loss, lateral speed and r' entries are the paper's own
      simulation of this turn (Fig. 8, 'full speed', discussed in Sec. 5.3 item 4), not trial
      data. The text says r' = 0.6 and then, garbled, 'r = 6.0'; read as r' = 0.6 (the same
      paragraph, and the authors' remark that it is smaller than the 0.8 that 2.5 L implies).
    measured:
      - {quantity: turning_diameter_m, value: 2.5, unit: L, kind: sea_trial,
         source: "seed 000 Table 3", sigma_pct: 5, note: "assumed measurement uncertainty"}
      - {quantity: speed_loss_pct, value: 40, unit: "%", kind: simulation,
         source: "seed 000 Sec. 5.3 item 4 (Fig. 8)", sigma_pct: 25,
         note: "'reaches up to 40 % of the approaching speed'; read as the loss in the settled turn, where the speed is lowest; sigma 25 % assumed wide: a soft target of the fit"}
      - {quantity: lateral_speed_pct, value: 25, unit: "%", kind: simulation,
         source: "seed 000 Sec. 5.3 item 4 (Fig. 8)",
         note: "'lateral speed increase amounts to 25 % of the speed'; read as of the approach speed (registry definition)"}
      - {quantity: yaw_rate_nd, value: 0.6, unit: "-", kind: simulation,
         source: "seed 000 Sec. 5.3 item 4 (Fig. 8)",
         note: "the garbled 'r = 6.0' in the same paragraph read as this 0.6; authors: 2.5 L means r' = 0.8"}
  - id: turn0_rpm1940_600
    manoeuvre: "turn:0"
    conditions: {rpm: "1940/600"}
    title: "Turn by differential thrust, port engine 1940 RPM, starboard 600 RPM, no jet deflection (sea trial)"
    note: >-
      Port jet at 1940 RPM, starboard at 600 RPM (Fig. 10 caption), deflection 0/0: the larger
      port thrust turns the ship to starboard. 'Turning Diameter' read as the steady diameter,
      as in turn30_rpm1940.
    measured:
      - {quantity: turning_diameter_m, value: 8, unit: L, kind: sea_trial,
         source: "seed 000 Table 3", sigma_pct: 5, note: "assumed measurement uncertainty"}
  - id: stop_rpm1940
    manoeuvre: "stop:idle,reverse@1600"
    conditions: {rpm: "1940/1940"}
    title: "Stopping from engine RPM 1940/1940: throttle to idle, then reverse at 1600 RPM"
    note: >-
      'Distance to Stop' read as track reach (distance along the path, IMO MSC/Circ.1053; the
      IMO stopping criterion MSC.137(76) is on track reach). With undeflected jets the stop is
      straight and in 14 s the ship hardly sheers, so track and head reach differ little.
      Time column 'Time (Sec.)' = seconds until stopped.
    measured:
      - {quantity: track_reach_m, value: 1.5, unit: L, kind: sea_trial,
         source: "seed 000 Table 4", sigma_pct: 10, note: "assumed measurement uncertainty"}
      - {quantity: stop_time_s, value: 14, unit: s, kind: sea_trial,
         source: "seed 000 Table 4", sigma_pct: 10, note: "assumed measurement uncertainty"}
      - {quantity: track_reach_m, value: 1.59, unit: L, kind: simulation, source: "seed 000 Table 4"}
      - {quantity: stop_time_s, value: 11, unit: s, kind: simulation, source: "seed 000 Table 4"}
  - id: accel_rpm1940
    manoeuvre: "accel"
    conditions: {rpm: "1940/1940"}
    title: "Acceleration from rest to full speed (paper's simulation, Fig. 11)"
    note: >-
      'only takes about 50 seconds to get full speed' read as the registry's time_to_speed_s,
      time to 95 % of the final speed; engines at 1940/1940 RPM assumed ('full speed').
    measured:
      - {quantity: time_to_speed_s, value: 50, unit: s, kind: simulation,
         source: "seed 000 Sec. 5.3 item 5 (Fig. 11)", sigma_pct: 30,
         note: "assumed wide sigma: a soft target of the fit ('about 50 seconds', the paper's own simulation)"}
  - id: turn30_current
    manoeuvre: "turn:30"
    conditions: {rpm: "1940/1940", current: "1.5@60"}
    title: "30 deg turn in a uniform current 1.5 m/s, direction 60 deg (off-design, nothing measured)"
    note: >-
      Fig. 12; simulated by the paper without trial data (Sec. 5.3 item 6). Direction read with
      the contract's convention (current flows TO 60 deg clockwise from the initial heading);
      the paper does not say. Engine RPM not stated: 1940/1940 assumed, as in the calm-water
      30 deg turn. '30 deg' read as both jets deflected 30 deg to starboard.
  - id: turn30_waves
    manoeuvre: "turn:30"
    conditions: {rpm: "1940/1940", waves: "1/15@90"}
    title: "30 deg turn in waves, height 1 m, length 15 m, direction 90 deg (off-design, nothing measured)"
    note: >-
      Fig. 13; simulated by the paper without trial data. Direction read with the contract's
      convention (waves come FROM 90 deg, i.e. from starboard). Engine RPM 1940/1940 assumed.
  - id: zigzag30_rpm1500
    manoeuvre: "zigzag:30/30,n=5"
    conditions: {rpm: "1500/1500"}
    title: "30 deg zig-zag at engine RPM 1500/1500 (off-design prediction, nothing measured)"
    note: >-
      An off-design case between the two measured zig-zags (1000 and 1940 RPM): the speed
      dependence of the fitted derivatives decides it. Not in the seed.
  - id: turn30_depth_hT3
    manoeuvre: "turn:30"
    conditions: {rpm: "1940/1940", depth: 4.2}
    title: "30 deg turn in shallow water, h/T = 3 (off-design prediction, nothing measured)"
    note: >-
      A shallow-water case: depth 3 x the assumed draught T_m = 1.4 m. At full speed
      the catamaran is supercritical in this depth (depth Froude number above 1), outside the
      shallow-water corrections' range: the prediction carries a note that says so.
  - id: turn30_depth_hT1.5
    manoeuvre: "turn:30"
    conditions: {rpm: "1940/1940", depth: 2.1}
    title: "30 deg turn in shallow water, h/T = 1.5 (off-design prediction, nothing measured)"
    note: "as turn30_depth_hT3, depth 1.5 x T_m"
readings:
  - "Particulars: the seed lost them; every dimension, mass, power and speed is an assumption for a representative 40 m twin-waterjet catamaran (see each 'assumed'); only rpm_max_rpm, rpm_reverse_rpm, jet_deflection_max_deg and the number of jets come from the seed."
  - "L (unit of Tables 3 and 4) is read as the waterline length, stored as Lpp_m = 36.0 m (assumed)."
  - "Engine RPM 1940 is read as the maximum (full-speed) engine speed; RPM lists are port/starboard as in the contract (Fig. 10: port 1940, starboard 600)."
  - "Approach speed of every trial is unknown; it is to be fitted with a prior (about 22 kn +- 4 kn), not treated as data."
  - "'30 deg zig-zag' is a 30/30 zig-zag (steering 30 deg, heading 30 deg): the usual naming; Table 3's '30/30' is per-jet deflection."
  - "'Turning Diameter' is read as the steady turning diameter (turning_diameter_m), because the authors relate 2.5 L to the steady r' (r' = 2L/D = 0.8)."
  - "Turns and zig-zags are taken to starboard first; the seed does not say."
  - "'Distance to Stop' is read as track reach (IMO MSC/Circ.1053 / MSC.137 stopping criterion); for this short straight stop head reach would be nearly the same."
  - "Speed loss 40 %, lateral speed 25 % and r' = 0.6 are the paper's simulation of the full-speed 30 deg turn (Fig. 8), kind simulation; 'r = 6.0' in the text is a garbled 0.6."
  - "Acceleration 'to full speed' in about 50 s is read as time to 95 % of the final speed (registry time_to_speed_s) at 1940/1940 RPM."
  - "Current direction 60 deg = flowing to; wave direction 90 deg = coming from (contract convention); both off-design turns assumed at 1940/1940 RPM with 30 deg deflection."
  - "Sea-trial sigmas (overshoot 2 deg, turning 5 %, stopping 10 %) are assumed measurement uncertainties, the fit's defaults."
fit:
  note: >-
    Set-up. Hull shipident.models.catamaran.CatamaranHull, its speed dependence in the
    exponential form NAME exp(fn1 dFn + fn2 dFn^2) (shipident.models.catamaran.SPEED_FORM),
    which cannot change sign. Free: the yaw derivatives and their Froude-number dependence, and
    that of the sway derivative Y_v (the seed's derivatives are 'amended in term of the speed';
    the trials' overshoots fall with rpm at 1940 and after the first overshoot there, and rise
    at 1000 rpm, which speed-independent derivatives cannot give: tests/test_catamaran.py shows
    the prior's two zig-zags Froude-similar), the cross-flow coefficient, the nozzle slew rate
    (assumed 15 deg/s), the jets' flow per rpm (with the approach-speed prior below: the full
    speed at 1940 rpm is not in the seed), the buckets' astern effectiveness (the stop) and the
    added masses m_x, m_y, J_z. Prior widths: the spread of the two sources pooled for the hull
    prior (Clarke per demihull against the Delft catamaran 372: N'_r -0.070 against -0.014, so
    0.8 of the pooled value; N'_v -0.145 against -0.265, 0.35), 0.5 on the cross-flow
    coefficient and 0.6 on the slew rate (both assumptions), 0.5 on the jets' flow per rpm (it
    balances an assumed resistance at an assumed speed), the parameter files' own elsewhere, 0
    +- 2 and 0 +- 20 on the Froude-number coefficients (a twentieth of their range). The trials
    are all fitted by multiple shooting with the condensed Gauss-Newton solver, the
    acceleration too (its time to speed is the boundary of a phase that ends where the speed
    reaches its fraction of the final speed). Until 2026-12-18 every trial was forward-
    simulated (scipy's bounded least squares), because IPOPT on the multiple-shooting NLP did
    not converge (0 of 3); benchmarks/fit_engine.py compares the two methods from the same
    starts (docs/benchmarks.md). The paper's simulated speed loss (40 %, sigma 25 %) and
    acceleration time (50 s, sigma 30 %) are in the fit as soft targets (`soft`): 16 values.

    Result: converges (20 condensed Gauss-Newton iterations, the NL2SOL correction in 8 of
    them, 34 evaluations, 6 re-grids; objective 60.64655; the fit with the acceleration
    forward-simulated reached 60.6466, with the fitted values below to the digits given),
    verified (the re-simulation within 1.6e-4 relative). The all-forward fit (`--method
    forward`) from the same start does not converge: scipy's least squares (dogbox, then
    trust-region reflective, 136 iterations) and the polish stop at objective 60.63897 with
    a Newton decrement of 0.0013 (2026-12-18, benchmarks/fit_engine.py, one start; the two
    transcriptions' discretisations differ by about that). chi2 36.7 on 10.6 effective dof = 3.48
    per dof: the target of 2 is MISSED; largest |z| 2.88, no residual beyond 3 sigma: met. Overshoots at 1940 rpm 7.3, 9.0, 9.3,
    9.3, 9.3 deg (measured 13, 5, 5, 7, 6), at 1000 rpm 15.5, 15.6, 15.3, 15.2, 15.2 (11, 17,
    17, 18, 16); turning diameters 91.7 m (90) and 294 m (288); stop 64.6 m and 14.5 s (54 m, 14
    s); speed loss 39.7 % (40, soft) and acceleration 23.6 s (50, soft). Approach 9.2 m/s at
    1940 rpm (17.9 kn; prior 22 +- 4 kn) and 4.74 m/s at 1000 rpm; steady r' in the 30 deg turn
    0.785 (the 0.8 the paper says a 2.5 L circle needs). Speed factors over the fitted runs' Fn
    0.12-0.49 (Fn_ref 0.60): Y_v 0.85-0.96, N_r 0.46-1.10, N_v 1.45-4.9 (the destabilising Munk
    moment five times its high-speed value at the 1000 rpm zig-zag's speeds: what makes that
    zig-zag wild and the 1940 rpm one tame; large, but of one sign). Two added masses end on
    their bound 0: m_x (0.2 prior std below its estimate; it barely matters) and J_z (2.6 std
    below the pooled 0.026). The fitted yaw inertia is then the rigid body's alone, 0.0114
    against the prior's 0.0379 (with J_z), which lets the later 1940 rpm swings check sooner: a
    sign of what the model lacks rather than a measurement of J_z (with the added masses held at
    their priors the fit reaches chi2 51.3, 4.75 per dof, with two residuals beyond 3 sigma).
    Identifiability: N_r, N_r_fn1, N_v and m_y are not determined by the data (held by their
    priors).

    Why the chi-square target is missed (data against the model's speed law): each zig-zag alone
    is reproduced. The 1940 rpm zig-zag alone (`--only zigzag30_rpm1940`): chi2 1.25 on 3.2,
    overshoots 12.3 then 6.4 deg (13, 5, 5, 7, 6), its runs at Fn 0.37-0.52 and N_r's factor
    rising from 1.26 to 4.65 as the ship slows (N_r_fn2 25): the first swing, at the highest
    speed, has the least yaw damping. The 1000 rpm zig-zag alone: chi2 2.35 on 3.4, 13.6 then
    16.4-16.6 deg (11, 17, 17, 18, 16), at Fn 0.19-0.29 with N_r's factor 0.64-0.83. Together
    they need yaw damping that rises about fourfold as the ship slows from Fn 0.52 to 0.37 and
    falls about sixfold again by Fn 0.29 (the 1940 rpm law extrapolates to 28-74 times at the
    1000 rpm speeds): a narrow hump near Fn 0.3-0.37, which exp(fn1 dFn + fn2 dFn^2) with fn2 0
    +- 20 cannot make. The joint fit compromises (7.3 then 9.3 deg at 1940 rpm), and the added
    yaw inertia going to 0 is the part of that compromise the speed law leaves over. With N_r's
    speed-law priors ten times wider (fn1 0 +- 20, fn2 0 +- 200, in a variant file) the joint
    fit reaches 25.3 on 9.95 (2.54 per dof, still above 2): fn1 on its bound -20, fn2 -33, a
    wide hump peaking at Fn 0.30 with N_r 21 times its Fn_ref value there and N_r itself 0.0038
    (a tenth of the prior), the later 1940 rpm overshoots still 9.0 deg (5-7): a law no hull
    data support, so this file keeps the narrower priors. Whether a semi-displacement hull has
    such a hump (the hump speed of its resistance is near Fn 0.4-0.5, where running trim changes
    fastest) or the two zig-zags were run in different conditions cannot be told from the seed.

    Other forms and free sets. The polynomial form (build_catamaran(speed_form="polynomial"),
    NAME (1 + fn1 dFn + fn2 dFn^2)) with ten parameters, the added masses not free, fits the
    same data to chi2 24.6 on 9.55 (2.58 per dof, largest |z| 2.17), but NOT PHYSICALLY, as the
    fit's report then says: over the trials' Fn 0.09-0.43 Y_v's factor runs from -1.41 to 0.19
    and N_r's from -1.61 to 0.81 (both change sign). None of these variants of it is both
    physical and better: N_v_fn2 added (chi2 41.0, a worse local minimum); N_v_fn2 and Y_r_fn1
    (23.2 on 9.33); Y_v_fn2 (27.7); the bucket stroke time and the engine's time constant (23.2
    on 9.4; bucket 1.7 +- 0.7 s against the assumed 2.5); X_vr (no change); m_x and J_z (19.2 on
    9.6, 2.0 per dof, m_x and J_z to 0 as here). The exponential form with N_v_fn2 and Y_v_fn2
    added reaches 3.68 per dof, with Y_v's factor 4e-4 at Fn 0.09.

    The two studies below were run with the former all-forward fit (the same minimum).
    Leave-one-out (`shipident study loo catamaran`, about 5 min): all 6 refits converge; of the
    16 left-out values, 6 are predicted beyond 3 sigma. Without the 1000 rpm zig-zag its
    overshoots come out at 2.9-3.6 deg (11-18 measured, z 3.4 to 6.9: the speed laws fitted at
    1940 rpm speeds extrapolate to a far too stable ship at 1000 rpm); without the
    differential-thrust turn 1274 +- 309 m (288, z -3.2). Within 3 sigma: without the 1940 rpm
    zig-zag 21.8-22.3 deg (5-13, z -1.3 to -2.8), without the 30 deg turn 142 m (90, z -2.4) and
    25 % speed loss (40, z 1.3), without the stop 82.9 m and 18.5 s (z -2.4, -1.1), without the
    acceleration 23.1 s (50, z 1.8). Each trial type carries parameters the others do not
    determine.

    Particulars +-10 % (`shipident study particulars catamaran --vary Lpp_m,displacement_t`,
    about 9 min): all 4 refits converge (at displacement -10 % dogbox stops at negative
    curvature and the trust-region-reflective fallback converges). Length -/+10 %: the largest
    moves are the buckets' astern effectiveness (+10.4 / -12.1 %, 0.91 / 1.07 nominal std) and
    the jets' flow per rpm (-9.6 / +7.9 %, 0.96 / 0.78 std: it scales with the speed the length
    sets through the Froude number), every other value within 0.4 std (N_v +17.8 / -12.1 %, 0.40
    / 0.27 std). Displacement -/+10 %: every value within 0.6 std (jet_eta_rev -7.5 / +6.8 %,
    the jets' flow -2.2 / +2.1 %). m_x and J_z stay on their bound 0 in every variant; chi2 41.4
    / 34.7 (length), 36.2 / 37.5 (displacement) against 36.8. The fit does not depend on the
    assumed particulars being exact beyond about one posterior std.
  free: [N_r, N_r_fn1, N_r_fn2, N_v, N_v_fn1, Y_v_fn1, C_cf, jet_slew_rate, jet_flow_coef,
         jet_eta_rev, m_x, m_y, J_z]
  targets: {chi2_per_dof: 2, max_abs_z: 3}  # the case study's acceptance
  soft: ["turn30_rpm1940:speed_loss_pct", "accel_rpm1940:time_to_speed_s"]
  priors:
    N_r: {rel: 0.8}
    N_v: {rel: 0.35}
    C_cf: {rel: 0.5}
    jet_slew_rate: {rel: 0.6}
    jet_flow_coef: {rel: 0.5}
    "u0:zigzag30_rpm1940": {mean: "22 kn", std: "4 kn"}

# The ship is built by the generic kind 'waterjet' with two hulls
# (shipident.models.generic_waterjet, docs/trial-files.md) from its particulars above: every
# parameter is the kind's estimate from them (seed 000's, models/catamaran.py names each
# source), so no value is given here.
model:
  kind: waterjet
  hulls: 2
  values: {}
