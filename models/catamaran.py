"""The built-in ship `catamaran`: the twin-waterjet catamaran of seed 000 (Mou, Zou & Zhang),
particulars from trialdata/catamaran.yaml (all assumed there except the engine rpm, the number
of jets and the 30 deg deflection).

What the seed says about its model (Sec. 6): an MMG-type 3-DOF model, the waterjets replaced
by rotatable propellers, hydrodynamic derivatives estimated after Kijima et al. (1990, its
ref. [8]) "and amended in term of the speed", wind, waves, current and water depth "in the
conventional way". Its equations were lost with the first half of the paper, so the model here
is assembled from the project's components, each with its own source:

* hull: `CatamaranHull`, a hull model for two slender demihulls with a large separation
  (see the class): linear slender-body terms of both demihulls; nonlinear terms from the
  cross-flow drag of the demihull sections (strip theory, Hoerner's section coefficient;
  Fossen 2021 Sec. 6.4); each demihull's resistance at its own speed (the yaw damping of the
  separation). Not Kijima et al. (1990), the seed's ref. [8]: its nonlinear terms are a
  merchant-ship regression that the demihulls (Cb B/L = 0.037 against the database's
  0.1-0.18) lie far outside (its N'_rr = -0.14 for the two demihulls against -C_cf/16 = -0.05
  from the cross-flow integral), and with them the prior turned 3.3 and 3.6 times too wide.
  The linear derivatives and the sway/yaw added masses are a pooled prior of two sources
  (`catamaran_lateral_parameters`): Clarke et al. (1983) per demihull (slender-body theory with
  merchant-ship corrections, low Froude number) and the Delft catamaran 372 (DC372; CFD
  captive tests at Fn 0.45, a high-speed catamaran of nearly these proportions, bare hull),
  which disagree by factors 1.7 (Y'_v) to 4.9 (N'_r). Surge terms X'_vv, X'_vr, X'_rr, which
  neither gives: the regressions of Yoshimura & Masumoto (2012, see YOSHIMURA) per demihull,
  summed (with the pooled m'_y). The linear derivatives Y_v, Y_r, N_v, N_r are functions of
  the Froude number (`shipident.models.empirical.speed_dependent`, nominal coefficients 0, reference
  Fn at the assumed 22 kn), the seed's "amended as functions of speed", for a fit to adjust; in
  the exponential form (SPEED_FORM), so that a fit cannot reverse a derivative's sign.
  The hull is wrapped in `shipident.models.shallow_water.ShallowWaterHull` (demihull B and Cb) so
  that `--depth` works; `depth_validity` flags depths and speeds outside the corrections' range.
* propulsion: `CatamaranWaterjets` = `shipident.models.waterjet.Waterjets(2, helm=True)`
  (momentum-flux jets with reversing buckets, `catamaran_waterjet_parameters`), whose steady initial
  state follows the ordered rpm (see the class).
* environment: `IsherwoodWind` and `WaveDrift` (shipident.models.wind, .waves) on the overall beam;
  the uniform current is handled by shipident.models.ship.flow.
* added masses: Soding's m_x for two demihulls; m_y, J_z pooled from Clarke et al. (1983) for
  two demihulls (J_z with the demihulls' surge added mass at their lateral offsets,
  `clarke_added_masses`) and the DC372 acceleration derivatives (see the hull).

`WaterjetOperation` turns the contract's conditions into jet controls: `--rpm P/S` per engine,
port first; full ahead is both engines at rpm_max_rpm; `stop:idle,reverse@1600` throttles back
to idle with the buckets going down, then runs the engines up to 1600 rpm with the buckets down
(seed 000 Table 4); `crashstop` the same at the maximum rpm.

Prior against the trial file (no fit; `shipident compare catamaran`, model/measured; the
Kijima hull of before in brackets): 30 deg turn at 1940/1940 rpm, steady diameter 1.22 of the
2.5 L (3.25); differential-thrust turn 1940/600 rpm 1.08 of the 8 L (3.60); 30/30 zig-zag at
1000 rpm, overshoots 17.6-17.8 deg, 0.99-1.60 of 11-18 deg (0.28-0.46); at 1940 rpm 24.8 deg
each, 1.91 of the first (13 deg) but 3.5-5.0 of the later ones (5-7 deg) (0.61-1.57); stop
unchanged, track reach 1.54 and time 1.17 of Table 4 (its hull terms vanish on a straight
course). The paper's own simulation of the 30 deg turn (not trial data): speed loss 36 % (40),
r' 0.66 (0.6; 2.5 L means 0.8), lateral speed 8.9 % (25). tests/test_catamaran.py holds the
turns, the 1000 rpm zig-zag and the stop within a factor 2.
What the prior cannot give is the trials' speed trend: with speed-independent derivatives
every force scales with rpm^2, so the two zig-zags differ only through the nozzle slew rate
(15 deg/s, fixed in time), which makes the 1940 rpm overshoots the larger ones, while the
trials' are smaller at 1940 rpm and, there, smaller after the first (the ship slows in the
zig-zag). That is a yaw stability that changes with the Froude number, non-monotonically
(least overshoot near the 1940 rpm zig-zag's later speeds): the speed-dependent derivatives
(`_fn1`, `_fn2`) are where a fit can put it, and the nozzle slew rate, an assumption, moves
the 1940 rpm overshoots most (60 deg/s: 13.6-13.9 deg there, 11.7-12.0 at 1000 rpm).
The jets are not the cause of the old misfit: at 30 deg and the 22 kn approach each jet gives
a side force of J sin 30 = 44 kN (Y' = -0.013 each, J = 88 kN the jet's momentum flux) and,
from the transom, a yaw moment of 0.80 MN m (N' = 0.0067 each, 0.013 together); in the steady
30 deg turn of this prior (7.2 m/s) the jets' N' = 0.024 is balanced by the hull's, while the
Kijima hull needed N'_r r' + N'_rr r'|r'| = -0.15 at the trials' r' = 0.8, six to eleven
times what the jets give. By differential thrust the yaw moment is the half-separation times
the hull resistance the one jet overcomes (N' = (s/2L) R'_0 = 0.0037), so that turn measures
the hull's yaw stability: Clarke's demihulls alone turn it in 39 L (their sway-yaw
eigenvalues at the 1940 rpm approach, jets included, -0.89 and -2.19 in units of U/L), the
bare DC372 hull in 3.3 L (course-unstable: -3.39, +1.04); the pooled prior, 8.7 L, is
slightly unstable (-2.55, +0.15), and its turns are held by the cross-flow drag.

Not modelled: the shallow-water factors of the added masses (ShallowWaterHull leaves
shallow_m_y, shallow_J_z in ctx.vars, but shipident.models.ship.rigid_body reads m_y, J_z directly);
hydrodynamic interference of the demihulls beyond their resistance at their own speeds (see
CatamaranHull); the running trim and sinkage at speed; roll (the seed asks for 4 DOF).
`--rudder-rate` changes only the helm record (the core state delta); the nozzles slew at
jet_slew_rate.

Units: SI inside (m, s, kg, rad), rpm for engine speeds (the trial file's unit).
"""

import dataclasses
import math

import casadi as ca

from shipident.errors import UserError

from . import empirical as E
from .empirical import SPEED_FORMS, speed_dependent, speed_dependent_parameters
from .mmg import smoothing_widths
from .operation import Event, Operation
from .parameters import Parameter, ParameterSet
from .shallow_water import ShallowWaterHull, shallow_water_validity
from .ship import Component, Ship
from .shipdata import ShipData
from .waterjet import (
    ALLISON,
    CAT_C_R,
    CAT_FORM_FACTOR,
    RPM_FLOOR_WIDTH,
    Waterjets,
    catamaran_prior,
    catamaran_waterjet_parameters,
)
from .waves import WaveDrift, wave_parameters
from .wind import IsherwoodWind, wind_parameters

KNOT = 1852.0 / 3600.0
DEG = math.pi / 180.0
TRIAL_FILE = "trialdata/catamaran.yaml"

#: Hull derivatives made functions of the Froude number (seed 000 Sec. 6).
SPEED_DEPENDENT = ("Y_v", "Y_r", "N_v", "N_r")
#: The form of their speed dependence (shipident.models.empirical.speed_factor): exponential, so
#: that no derivative changes sign with speed. With the polynomial form the case-study fit
#: (trialdata/catamaran.yaml) reached 2.58 chi2 per dof only with Y_v and N_r changing sign
#: within the trials' Froude numbers, and its nine-parameter predecessor with N_v and N_r
#: reversed over the whole range: derivatives no hull has.
SPEED_FORM = "exponential"

#: Bucket position (0 up, 1 down) at which a 'buckets down' phase of a stop ends. The bucket
#: servo (rate-limited tanh servo of shipident.models.waterjet) approaches 1 exponentially, with
#: time constant jet_tau, over its last rate * jet_tau = 4 % of stroke; 99 % is reached jet_tau ln 4
#: = 0.14 s into that tail. The last 1 % changes the jets' axial force by 1 % of
#: (1 + eta_rev) J, which the next phase (buckets still ordered down) then adds.
BUCKET_DOWN = 0.99

YOSHIMURA = ("Yoshimura, Y., Masumoto, Y. (2012) Hydrodynamic database and manoeuvring "
             "prediction method with medium high-speed merchant ships and fishing vessels, "
             "MARSIM 2012; paper not available here: surge regressions X'_vv = 1.15 Cb B/L - "
             "0.18, X'_vr = m'_y - 1.91 Cb B/L + 0.08, X'_rr = -0.085 Cb B/L + 0.008 - x'_G m'_y "
             "as transcribed by public code citing it via Sukas, Kinaci & Bal 2019 (Ocean Eng. "
             "106239, the MANSIM overview); X'_vv and X'_vr also in a second, independent public "
             "transcription")

CITATIONS = (
    ("Mou, J., Zou, Z.-J., Zhang, X.: mathematical model of manoeuvring motion for a waterjet "
     "propelled catamaran (seed 000; title and venue lost), sea-trial Tables 2-4"),
    ("Clarke, D., Gedling, P., Hine, G. (1983) The application of manoeuvring criteria in hull "
     "design using linear theory. Trans. RINA 125:45-68"),
    ("Duman, S., Bal, S. (2022) Turn and zigzag manoeuvres of Delft catamaran 372 using "
     "CFD-based system simulation method. Ocean Engineering, doi:10.1016/j.oceaneng.2022.112265"),
    ("Hoerner, S.F. (1965) Fluid-dynamic drag; Fossen, T.I. (2021) Handbook of marine craft "
     "hydrodynamics and motion control, 2nd ed., Wiley, Sec. 6.4 (cross-flow drag)"),
    ("Yoshimura, Y., Masumoto, Y. (2012) Hydrodynamic database and manoeuvring prediction "
     "method with medium high-speed merchant ships and fishing vessels. MARSIM 2012"),
    ALLISON,
    "Isherwood, R.M. (1972) Wind resistance of merchant ships. Trans. RINA 115:327-338",
)


# -- the jets ---------------------------------------------------------------------------------

def steady_engine_rpm(order, idle):
    """The engine rpm a `Waterjets` engine settles at for an rpm order: the order floored
    smoothly at idle, idle + soft_floor(order - idle, RPM_FLOOR_WIDTH) (the target of its
    first-order lag; shipident.models.waterjet). Plain floats, rpm."""
    x = order - idle
    return idle + 0.5 * (x + math.sqrt(x * x + RPM_FLOOR_WIDTH**2))


class CatamaranWaterjets(Waterjets):
    """`shipident.models.waterjet.Waterjets` whose steady straight-run state follows the controls.

    `Waterjets.initial_values(ship, u0)` puts every engine at the self-propulsion rpm of u0,
    whatever rpm is ordered. `Ship.initial_state(u0, controls)` passes the control vector to a
    component that accepts it, and `Ship.steady_speed` / `steady_throttle` find the steady
    straight run by the surge balance of that state: with the base class the engines would
    always be at the balance, the surge acceleration zero at every speed, and an ordered
    1940/600 rpm approach would start with both engines alike. Here, with controls, each engine
    starts at the rpm its order settles at (`steady_engine_rpm`), each nozzle at its command
    (the helm delta_cmd plus deflection_cmd_k) and each bucket at its command; without controls
    the base class's self-propulsion point is kept. Nothing else differs (same states,
    controls, parameters, forces and dynamics).
    """

    def initial_values(self, ship, u0, controls=None):
        if controls is None:
            return super().initial_values(ship, u0)
        ctl = dict(zip(ship.control_names, [float(c) for c in controls]))
        idle = ship.params["rpm_idle"].value
        ks = range(1, self.n_jets + 1)
        helm = ctl["delta_cmd"] if self.helm else 0.0
        return ([steady_engine_rpm(ctl[f"rpm_{k}"], idle) for k in ks]
                + [helm + ctl[f"deflection_cmd_{k}"] for k in ks]
                + [ctl[f"bucket_cmd_{k}"] for k in ks])


class WaterjetOperation(Operation):
    """How a ship with `n_jets` engine-driven waterjets is operated (shipident.models.operation).

    throttle: the engine rpm orders rpm_1 .. rpm_n (rpm; set together to find a steady run).
    conditions: `rpm` only, per engine, port first (`--rpm 1940/600`: rpm_1 = 1940 port,
    rpm_2 = 600 starboard; one value applies to every engine). Orders below idle give idle (the
    engines' governor floor); negative orders and orders above rpm_max are user errors (the
    jets reverse by their buckets, not by the engine).
    full_ahead: every engine at rpm_max (rpm), the maximum engine speed of the trial file.
    throttle_value (for reports labelled 1/s): the port engine's rpm / 60.
    stop_phases: `stop:SEQUENCE` and `crashstop`, see `stop_phases`.
    The nozzles follow the helm (Waterjets(helm=True)): turns and zig-zags order delta_cmd.
    """

    conditions = ("rpm",)

    def __init__(self, n_jets, rpm_max, source=""):
        self.n_jets = int(n_jets)
        self.rpm_max = float(rpm_max)
        self.source = source
        self.throttle = tuple(f"rpm_{k}" for k in range(1, self.n_jets + 1))

    def _check_rpm(self, ship, value, what):
        if not value >= 0:
            raise UserError(f"{what}: engine rpm {value:g} must not be negative; ship "
                            f"{ship.name!r} reverses by its waterjet buckets "
                            "(stop:idle,reverse@RPM)")
        if value > self.rpm_max:
            raise UserError(f"{what}: engine rpm {value:g} exceeds the maximum "
                            f"{self.rpm_max:g} rpm of ship {ship.name!r} ({self.source})")
        return float(value)

    def controls(self, ship, cond):
        super().controls(ship, cond)
        if cond.rpm is None:
            return {}
        vals = tuple(cond.rpm)
        if len(vals) == 1:
            vals = vals * self.n_jets
        if len(vals) != self.n_jets:
            raise UserError(f"condition 'rpm': ship {ship.name!r} has {self.n_jets} engines "
                            f"(port first); got {len(vals)} values {list(vals)}")
        return {name: self._check_rpm(ship, v, "condition 'rpm'")
                for name, v in zip(self.throttle, vals)}

    def throttle_value(self, values):
        """The port engine's revolutions per SECOND (rpm_1 / 60): reports print this number
        as `n` in 1/s and store it as `rps` (shipident.simulate, shipident.cli)."""
        rpm = values.get(self.throttle[0])
        return None if rpm is None else rpm / 60.0

    def full_ahead(self, ship):
        return dict.fromkeys(self.throttle, self.rpm_max)

    def _orders(self, rpm, bucket):
        out = {} if rpm is None else dict.fromkeys(self.throttle, rpm)
        out.update({f"bucket_cmd_{k}": bucket for k in range(1, self.n_jets + 1)})
        return out

    def stop_phases(self, ship, spec, cond, t_ref):
        """Phases of `crashstop` and `stop:SEQUENCE` for a waterjet ship.

        Orders: `idle` (engines to idle: the rpm order 0, which the governor floors at idle),
        `buckets` (reversing buckets down at the current rpm order), `reverse@RPM` /
        `astern@RPM` (buckets down, engines at RPM). When a later order reverses, the buckets
        go down during `idle` already (seed 000 Table 4, 'throttle back to idle and into
        reverse at 1600': buckets are lowered at idle, then the engines run up). Every phase but
        the last ends when the buckets are BUCKET_DOWN down (an Event on bucket_1; the jets are
        alike) and must move them; the last one lasts until the ship is stopped (u = 0).
        `crashstop` is `idle,reverse@rpm_max`. A sequence that never lowers the buckets cannot
        stop a waterjet ship (the jets push ahead even at idle): UserError.
        """
        if spec.kind == "crashstop":
            seq = (("idle", None), ("reverse", self.rpm_max))
        else:
            seq = tuple(spec.sequence)
        reversing = ("buckets", "reverse", "astern")
        if not any(order in reversing for order, _ in seq):
            raise UserError(f"{spec}: ship {ship.name!r} is driven by waterjets, which push ahead "
                            "even at idle; a stop needs the reversing buckets, e.g. "
                            "stop:idle,reverse@1600 or stop:idle,buckets")
        bucket_time = ship.params["jet_bucket_time"].value
        # the orders in force: rpm None = the approach's (the phase keeps the base controls)
        phases, bucket, rpm = [], 0.0, None
        for i, (order, value) in enumerate(seq):
            last = i == len(seq) - 1
            before = bucket
            if order == "idle":
                if value is not None:
                    raise UserError(f"{spec}: 'idle' takes no value")
                rpm = 0.0
                if any(o in reversing for o, _ in seq[i + 1:]):
                    bucket = 1.0
                name = "idle, buckets down" if bucket > before else "idle"
            elif order == "buckets":
                if value is not None:
                    raise UserError(f"{spec}: 'buckets' takes no value")
                bucket, name = 1.0, "buckets down"
            elif order in ("reverse", "astern"):
                if value is None:
                    raise UserError(f"{spec}: '{order}' needs the engine rpm, e.g. {order}@1600")
                rpm = self._check_rpm(ship, value, f"{spec}")
                bucket, name = 1.0, f"{order} at {value:g} rpm"
            else:
                raise UserError(f"{spec}: order {order!r} does not apply to ship {ship.name!r}")
            if last:
                phases.append((name, self._orders(rpm, bucket), None, 400 * t_ref))
                continue
            if bucket == before:
                raise UserError(f"{spec}: order {order!r} (step {i + 1}) changes nothing before "
                                "the next one; spell the stop as e.g. idle,reverse@1600")
            ev = Event("buckets_down", "bucket_1", BUCKET_DOWN, 1)
            phases.append((name, self._orders(rpm, bucket), ev,
                           max(20 * t_ref, 10 * bucket_time)))
        return phases


# -- the hull ---------------------------------------------------------------------------------

#: Parameters of CatamaranHull (the speed-dependent ones add NAME_fn1, NAME_fn2).
HULL_PARAMS = ("R_0", "X_vv", "X_vr", "X_rr", "Y_v", "Y_r", "N_v", "N_r", "C_cf")

#: Strips of the cross-flow drag integral (shipident.models.empirical.cross_flow_integrals): 20, as
#: Fossen's crossFlowDrag; the pure-yaw moment is then 0.5 % below the exact integral.
CF_STRIPS = 20


class CatamaranHull(Component):
    """Hull forces of a catamaran of two identical demihulls at y = -s/2, +s/2 (s the
    centreline-to-centreline separation, m), about midship in ship axes:

        X_H = -sum_k R_k + (rho/2) L d (X'_vv v^2 + X'_vr v rL + X'_rr (rL)^2)
        Y_H = (rho/2) L d (Y'_v v U + Y'_r rL U) - 2 (rho/2) d C_cf I_Y(v, r)
        N_H = (rho/2) L^2 d (N'_v v U + N'_r rL U) - 2 (rho/2) d C_cf I_N(v, r) + sum_k y_k R_k

    * Linear terms: the low-aspect-ratio lifting-surface forces of the two demihulls, with
      derivatives for both together (the prior, `catamaran_lateral_parameters`, pools Clarke
      et al. 1983 per demihull with the Delft catamaran 372). No hull-to-hull interference:
      each demihull is a vertical lifting surface of mirrored span 2d, the other one s away
      normal to its plane, and at s/(2d) near 3 (the trial file's particulars) the mutual
      induction of two such surfaces (biplane interference at a gap of three spans) is a few
      per cent, inside the regressions' scatter (an assumption, not a measured value).
    * Nonlinear terms: the cross-flow drag of the demihulls' sections, strip theory
      (Fossen 2021 Sec. 6.4; shipident.models.empirical.cross_flow_integrals), with Hoerner's 2-D
      drag coefficient C_cf of a demihull section (shipident.models.empirical.hoerner_cross_flow_cd
      at B_demi/(2d)). The local lateral velocity v + x r is the same at both demihulls, so the
      two hulls give twice one hull's integral; the lee hull's shielding by the weather hull
      is neglected (at the drift angles of these trials, below 15 deg, the weather hull's
      wake passes the lee hull: L tan(beta) < s). This replaces Kijima's (1990) |v|v, |r|r
      and cubic cross terms, a merchant-ship regression that the demihulls (Cb B/L = 0.037
      against the database's 0.1-0.18) lie far outside: for pure yaw it gives
      N'_rr = -0.14 for the two demihulls, the cross-flow integral -C_cf/16 = -0.05.
    * Resistance: each demihull carries half of R'_0 at its own speed through the water,
      R_k = (R'_0/2) (rho/2) L d ((u - y_k r)^2 + v^2) sgn(u - y_k r), so that in a turn the
      outer hull's larger resistance adds the yaw damping sum_k y_k R_k (-s^2 R'_0 / (2 L^2)
      r' at small r', -0.00085 r' here, 3 % of the prior's N'_r); in a straight run this is
      the MMG resistance
      R'_0 (rho/2) L d U^2 exactly.
    * Surge cross terms X'_vv, X'_vr, X'_rr: as given by the parameter set (see there).

    U is the regularised speed of shipident.models.ship.flow, v, u relative to the water; sgn(u) is
    u / sqrt(u^2 + U_eps^2) and |.| in the cross-flow integral is smoothed with width U_eps
    (shipident.models.mmg.smooth_abs), so the forces are finite and smooth at rest and going astern.
    `speed_dependent`: names among Y_v, Y_r, N_v, N_r made functions of the Froude number by
    shipident.models.empirical.speed_dependent (reference fn_ref, `speed_form` "polynomial" or
    "exponential"; the built-in catamaran uses SPEED_FORM). Publishes X_H, Y_H, N_H, Fn and the
    cross-flow parts Y_cf, N_cf.
    """

    name = "hull"

    def __init__(self, hull_spacing, speed_dependent=(), fn_ref=None, speed_form="polynomial",
                 n_hulls=2):
        if speed_form not in SPEED_FORMS:
            raise ValueError(f"CatamaranHull: speed_form must be one of {SPEED_FORMS}")
        self.speed_form = speed_form
        unknown = sorted(set(speed_dependent) - {"Y_v", "Y_r", "N_v", "N_r"})
        if unknown:
            raise ValueError(f"CatamaranHull: cannot make these speed dependent: {unknown}")
        if speed_dependent and fn_ref is None:
            raise ValueError("CatamaranHull: speed-dependent parameters need fn_ref")
        if n_hulls not in (1, 2):
            raise ValueError(f"CatamaranHull: n_hulls must be 1 or 2, got {n_hulls}")
        if not (hull_spacing > 0 if n_hulls == 2 else hull_spacing == 0):
            raise ValueError(f"CatamaranHull: hull_spacing must be positive for two hulls and 0 "
                             f"for one, got {hull_spacing}")
        self.s, self.n_hulls = float(hull_spacing), int(n_hulls)
        # one hull on the centreline, or two at -s/2, +s/2 (port first)
        self.offsets = (0.0,) if n_hulls == 1 else (-0.5 * self.s, 0.5 * self.s)
        self.speed_dependent, self.fn_ref = tuple(speed_dependent), fn_ref
        self.requires = HULL_PARAMS + tuple(f"{n}_fn{i}" for n in self.speed_dependent
                                            for i in (1, 2))

    def _coef(self, ctx, name):
        if name in self.speed_dependent:
            return speed_dependent(ctx, name, self.fn_ref, form=self.speed_form)
        return ctx.p[name]

    def forces(self, ctx):
        c, v, p = ctx.const, ctx.vars, ctx.p
        L, d, rho, eps = c["L"], c["d"], c["rho"], c["U_eps"]
        u, w, U, r = v["u_r"], v["v_r"], v["U"], ctx.x["r"]
        rL = r * L
        q = 0.5 * rho * L * d

        def k(name):
            return self._coef(ctx, name)

        X_R = N_R = 0
        share = 1.0 / self.n_hulls  # each hull's part of R'_0 (0.5 for two: exact)
        for y in self.offsets:
            u_k = u - y * r
            R_k = share * p["R_0"] * q * (u_k**2 + w**2) * u_k / ca.sqrt(u_k**2 + eps**2)
            X_R, N_R = X_R - R_k, N_R + y * R_k
        I_Y, I_N = E.cross_flow_integrals(w, r, L, eps, CF_STRIPS)
        cf = 0.5 * self.n_hulls * rho  # n hulls x (rho/2) d C_cf (rho itself for two: exact)
        Y_cf = -cf * d * p["C_cf"] * I_Y
        N_cf = -cf * d * p["C_cf"] * I_N
        X_H = X_R + q * (p["X_vv"] * w**2 + p["X_vr"] * w * rL + p["X_rr"] * rL**2)
        Y_H = q * (k("Y_v") * w * U + k("Y_r") * rL * U) + Y_cf
        N_H = q * L * (k("N_v") * w * U + k("N_r") * rL * U) + N_cf + N_R
        ctx.publish(X_H=X_H, Y_H=Y_H, N_H=N_H, Y_cf=Y_cf, N_cf=N_cf,
                    Fn=U / math.sqrt(E.G * L))
        return X_H, Y_H, N_H


DC372 = ("Duman, S., Bal, S. (2022) Turn and zigzag manoeuvres of Delft catamaran 372 using "
         "CFD-based system simulation method, Ocean Engineering, doi:10.1016/j.oceaneng.2022."
         "112265, Table 6 (URANS computerised PMM at Fn 0.45; the static-drift v-terms and the "
         "pure-yaw r-terms, as the paper's own simulator uses them; its TC20 and ZZ20 "
         "simulations with waterjets agree with the free-running model tests of Milanov, "
         "Chotukova & Stern 2012 within 15 %). DC372: L/B_demi 12.5, B_demi/T 1.6, Cb 0.40, "
         "hull separation 0.23 L")

#: Delft catamaran 372 (bare hull, both demihulls) in the MMG prime system ((rho/2) L d U^2,
#: d the demihull draught), DC372 Table 6: velocity derivatives Y'_v, N'_v (static drift),
#: Y'_r, N'_r (pure yaw) and the acceleration derivatives as added masses, m'_y = -Y'_vdot
#: (pure sway) and J'_z = -N'_rdot (pure yaw). Y'_r is Abkowitz's (m'_x u r not on the left
#: side): catamaran_lateral_parameters adds the ship's m'_x for the MMG form.
DC372_MMG = {"Y_v": -0.5833, "N_v": -0.2647, "Y_r": -0.0877, "N_r": -0.0143,
             "m_y": 0.1249, "J_z": 0.0387}


def pooled(a, b):
    """One prior value from two independent estimates a, b of a coefficient: their geometric
    mean when they have the same sign (their ratio is what they disagree by), else their mean.
    """
    if a * b > 0:
        return math.copysign(math.sqrt(a * b), a)
    return 0.5 * (a + b)


def catamaran_lateral_parameters(L, b, d, Cb, mx_prime, clarke_masses, C_cf, where):
    """The lateral hull parameters Y_v, Y_r, N_v, N_r, m_y, J_z, C_cf of a catamaran of two
    demihulls of beam b (m), draught d (m), block coefficient Cb, length L (m), in the MMG
    prime system on the ship's (rho/2) L d U^2.

    Two estimates of the linear terms are pooled (`pooled`), because they disagree by more
    than either's own scatter and neither is clearly the better for the trial ship:
    * Clarke et al. (1983) for one demihull, summed over both (clarke_derivatives with half the
      ship's m'_x each; clarke_masses = shipident.models.empirical.clarke_added_masses for two
      hulls): its leading terms, pi (d/L)^2 (1, -1/2, 1/2, 1/4), are the slender-body lift of a
      plate of span 2d, which the slender demihull (L/B 13) is, but the regression comes from
      merchant monohulls at low Froude number (rigid free surface);
    * the Delft catamaran 372 (DC372, DC372_MMG): a high-speed catamaran of nearly the trial
      ship's proportions, at Fn 0.45, but a bare hull (no skegs) and one CFD study. Its
      linear derivatives make the bare hull course-unstable (Y'_v N'_r - N'_v (Y'_r - m') < 0),
      as its free-running zig-zags show (ZZ20 overshoots 59 and 50 deg).
    C_cf (Hoerner's section coefficient, CatamaranHull) is not pooled: as v'|v'| term it is
    -2 C_cf = -1.65, which at v' = 0.2 gives the DC372 static-drift cubic Y'_vvv v'^3 = -8.1
    v'^3 within 2 %.
    Bounds keep Y'_v, N'_r <= 0 and m'_y, J'_z, C_cf >= 0.
    """
    c = E.clarke_derivatives(L, b, d, Cb, mx_prime / 2.0)
    clarke = {k: 2.0 * float(c[k]) for k in ("Y_v", "Y_r", "N_v", "N_r")}
    clarke.update(m_y=float(clarke_masses["m_y"]), J_z=float(clarke_masses["J_z"]))
    dc = dict(DC372_MMG, Y_r=DC372_MMG["Y_r"] + mx_prime)
    desc = {"Y_v": "hull derivative Y'_v (linear, both demihulls)",
            "Y_r": "hull derivative Y'_r (linear, both demihulls)",
            "N_v": "hull derivative N'_v (linear, both demihulls)",
            "N_r": "hull derivative N'_r (linear, both demihulls)",
            "m_y": "added mass m'_y = m_y / ((rho/2) L^2 d)",
            "J_z": "added moment of inertia J'_z = J_z / ((rho/2) L^4 d)"}
    bounds = {"Y_v": (None, 0.0), "N_r": (None, 0.0), "m_y": (0.0, None), "J_z": (0.0, None)}
    rule = {True: "geometric mean", False: "mean (the signs differ)"}
    out = []
    extra = {"J_z": ", J_z with the demihulls' surge added mass at their offsets",
             "Y_r": ""}
    for key in ("Y_v", "Y_r", "N_v", "N_r", "m_y", "J_z"):
        a, bb = clarke[key], dc[key]
        mmg = " (plus this ship's m'_x for the MMG form)" if key == "Y_r" else ""
        src = (f"pooled prior ({rule[a * bb > 0]}, shipident.models.catamaran.pooled) of two "
               f"estimates: {a:.4g} from {E.CLARKE}, one demihull of {where}, times 2 (no "
               f"interference: shipident.models.catamaran.CatamaranHull){extra.get(key, '')}; and "
               f"{bb:.4g}{mmg} for the Delft catamaran 372 from {DC372}")
        out.append(Parameter(key, pooled(a, bb), "-", *bounds.get(key, (None, None)), src,
                             desc[key]))
    out.append(Parameter(
        "C_cf", float(C_cf), "-", 0.0, None,
        f"{E.HOERNER}; 2-D coefficient of a demihull section of B/(2T) = {b / (2 * d):.2f} "
        f"({where}); as a v'|v'| term -2 C_cf it matches the DC372 static-drift cubic term at "
        "v' = 0.2 (shipident.models.catamaran.catamaran_lateral_parameters)",
        "cross-flow drag coefficient of a demihull section (on its draught)"))
    return out


# -- parameters -------------------------------------------------------------------------------

def _dims(particular, hulls=2):
    """Masses and hull-form numbers from the trial file (SI); `hulls` 1: a monohull, its own
    beam B_m and block coefficient, no separation."""
    L, d, rho = particular("Lpp_m"), particular("T_m"), particular("rho_kg_m3")
    mass = particular("displacement_t") * 1000.0
    vol = mass / rho
    if hulls == 1:
        b, sep = particular("B_m"), 0.0
        Cb = vol / (L * b * d)
    else:
        b, sep = particular("B_demi_m"), particular("demihull_separation_m")
        Cb = vol / 2 / (L * b * d)  # demihull block coefficient (the trial file's 0.48)
    return {"L": L, "d": d, "rho": rho, "mass": mass, "vol": vol, "b": b, "sep": sep, "Cb": Cb,
            "B": particular("B_m"), "L_oa": particular("LOA_m")}


def yoshimura_surge(L, B, Cb, m_y_prime, x_G_prime=0.0, n_hulls=1):
    """Surge hull derivatives X'_vv, X'_vr, X'_rr of Yoshimura & Masumoto (2012) (YOSHIMURA)
    in the MMG prime system, for n identical hulls of beam B (m) each, summed (no hull
    interference, as CatamaranHull's lateral terms); m_y_prime is the ship's (all hulls')
    m'_y, so each hull gets m'_y/n. L in m, Cb of one hull.

    Check (KVLCC2, Cb 0.81, L/B 5.52, m'_y 0.223): X'_vv -0.011, X'_vr 0.023, X'_rr -0.0045
    against the MMG standard's tank values -0.040, 0.002, 0.011 (Yasukawa & Yoshimura 2015):
    X'_vr is near the tank value only with the m'_y term, which is why it is read as part of
    the regression in the MMG motion equation of shipident.models.ship.rigid_body.
    """
    c = Cb * B / L
    n = n_hulls
    my_h = m_y_prime / n
    return {"X_vv": n * (1.15 * c - 0.18), "X_vr": n * (my_h - 1.91 * c + 0.08),
            "X_rr": n * (-0.085 * c + 0.008 - x_G_prime * my_h)}


def catamaran_parameters(particular, where=TRIAL_FILE):
    """The catamaran's ParameterSet from its trial file (`particular(name)` reads it)."""
    g = _dims(particular)
    L, d, rho, vol, b, sep, Cb = (g[k] for k in ("L", "d", "rho", "vol", "b", "sep", "Cb"))
    P = Parameter
    parts = f"{where} Lpp_m, B_demi_m, T_m, displacement_t, rho_kg_m3"
    am = E.clarke_added_masses(L, b, d, Cb, vol, rho, n_hulls=2, hull_spacing=sep)
    twin = ("; 2 demihulls summed without interaction "
            "(shipident.models.empirical.clarke_added_masses; assumed treatment)")
    masses = [
        P("m_x", float(am["m_x"]), "-", 0.0, None, f"{E.SODING}; from {parts}{twin}",
          "added mass m'_x = m_x / ((rho/2) L^2 d)"),
        P("x_G", 0.0, "m", -0.5 * L, 0.5 * L,
          "assumed: centre of gravity at midship (not in the seed; fast ferries trim their "
          "LCG near the centre of buoyancy, a little aft of midship)",
          "longitudinal centre of gravity, forward of midship"),
        P("k_zG", math.sqrt(0.25**2 + (0.5 * sep / L) ** 2), "-", 0.01, 0.5,
          f"assumed: sqrt(0.25^2 + (s/2L)^2) with s = {sep:g} m ({where} "
          "demihull_separation_m): each demihull's mass with the usual 0.25 L radius of a "
          "monohull, at its lateral offset s/2 (the mass of a catamaran sits in its hulls)",
          "yaw radius of gyration about G as a fraction of L: I_zG = m (k_zG L)^2"),
    ]
    lateral = catamaran_lateral_parameters(
        L, b, d, Cb, float(am["m_x"]), am, E.hoerner_cross_flow_cd(b, d),
        where=f"{where} Lpp_m, B_demi_m, T_m, displacement_t, demihull_separation_m")
    hull = [q for q in lateral if q.name not in ("m_y", "J_z")]
    masses += [q for q in lateral if q.name in ("m_y", "J_z")]
    m_y = next(q.value for q in lateral if q.name == "m_y")
    sur = yoshimura_surge(L, b, Cb, m_y, 0.0, n_hulls=2)
    sur_src = (f"{YOSHIMURA}; 2 demihulls of {where} B_demi_m summed, with the pooled m'_y "
               "(assumed, no interference; slender demihulls are outside the regression's "
               "database)")
    prior = catamaran_prior(particular)
    surge = [
        P("R_0", prior["R_0"], "-", 0.0, None,
          f"assumed prior (shipident.models.waterjet.catamaran_prior): ITTC-1957 friction with "
          f"1 + k = {1 + CAT_FORM_FACTOR:g} and C_R = {CAT_C_R:g} for two demihulls at the assumed "
          f"{particular('speed_kn'):g} kn ({where} speed_kn), R = {prior['R'] / 1e3:.1f} kN "
          "made R'_0 = R / ((rho/2) L d U^2); the same estimate sets the jets' flow, so the "
          "prior runs at that speed at rpm_max",
          "resistance coefficient R'_0 in straight motion (quadratic in speed)"),
        P("X_vv", sur["X_vv"], "-", None, None, sur_src, "hull surge derivative X'_vv"),
        P("X_vr", sur["X_vr"], "-", None, None, sur_src, "hull surge derivative X'_vr"),
        P("X_rr", sur["X_rr"], "-", None, None, sur_src, "hull surge derivative X'_rr"),
    ]
    U = particular("speed_kn") * KNOT
    speed = [q for n in SPEED_DEPENDENT for q in speed_dependent_parameters(n)]
    speed = [dataclasses.replace(q, description=q.description + f", Fn_ref = "
                                 f"{U / math.sqrt(E.G * L):.3f} (the assumed "
                                 f"{particular('speed_kn'):g} kn)") for q in speed]
    servo = [
        P("tau_R", 0.1, "s", 1e-3, None,
          "assumed: 0.1 s, the jets' servo lag jet_tau: with Waterjets(helm=True) the core "
          "rudder state only records the helm order (no force reads it), and this keeps it "
          "beside the nozzles'; 2 tau_R bounds the simulator's step like jet_tau",
          "time constant of the helm record (shipident.models.ship.rudder_servo) for small errors"),
    ]
    jets = catamaran_waterjet_parameters(particular, where)
    wind = wind_parameters(
        g["L_oa"], g["B"], A_L=0.115 * g["L_oa"] ** 2,
        source=(f"assumed: lateral windage 2 A_L/L_oa^2 = 0.23 ({0.115 * g['L_oa'] ** 2:.0f} "
                f"m2 for L_oa = {g['L_oa']:g} m, {where} LOA_m), a passenger ferry's profile: "
                "about 2.6 m of hull side over the whole length plus a 2.8 m high deckhouse "
                "over 0.7 of it; Isherwood's regression is for merchant ships, a catamaran is "
                "outside it"))
    waves = wave_parameters()
    wave_src = {
        "wave_bow": (0.45, ("assumed: 0.45 L, the catamaran's waterline envelope (overall "
                            "beam) tapered over most of its length, so that its head-sea drift "
                            "equals that of two demihull bows of about 27 deg half-angle "
                            "(B sin^2(atan(B/0.9L)) = 2 B_demi sin^2(27 deg)); the monohull "
                            "default 0.15 L would put a 45 deg wedge across the tunnel")),
        "wave_transom": (0.5, (f"assumed: the two demihull transoms, 2 B_demi_m / B_m = "
                               f"{2 * b / g['B']:.2f} ({where})")),
    }
    waves = [dataclasses.replace(q, value=wave_src[q.name][0], source=wave_src[q.name][1])
             if q.name in wave_src else q for q in waves]
    return ParameterSet(masses + hull + surge + speed + servo + jets + wind + waves)


# -- the ship ---------------------------------------------------------------------------------

def depth_validity(ship, U, depth):
    """`shipident.models.shallow_water.shallow_water_validity` for this ship: whether a run at U
    (m/s) in water `depth` (m) deep (<= 0 deep water) is inside the shallow-water corrections' range
    (h/T >= 1.2 and depth Froude number below 0.7). At the assumed 22 kn (Fn_h = 2.5 at
    h/T = 1.5, 1.8 at h/T = 3) the catamaran is supercritical in any depth the corrections
    are meant for: its shallow-water runs are flagged, not trusted."""
    return shallow_water_validity(U, depth, ship.const["d"], ship.L)


def build_catamaran(data: ShipData, speed_form: str = SPEED_FORM, params=None,
                    citations=CITATIONS, hulls=2, extra_components=()) -> Ship:
    """The seed 000 catamaran (see the module docstring) from its particulars. No cases.

    Parameters
    ----------
    data : ShipData
        The particulars of trialdata/catamaran.yaml: Lpp_m, LOA_m, B_m, B_demi_m, T_m,
        demihull_separation_m, jet_nozzle_diameter_m (m), displacement_t (t), rho_kg_m3
        (kg/m3), speed_kn (kn), n_jets, rpm_max_rpm (rpm), jet_deflection_max_deg (deg).
    speed_form : str, optional
        The form of the hull derivatives' speed dependence, one of
        `shipident.models.empirical.SPEED_FORMS` (see
        `shipident.models.empirical.speed_factor`); default SPEED_FORM, exponential.
    params : ParameterSet, optional
        The parameters (default `catamaran_parameters` of the particulars); the generic
        `ship: waterjet` (shipident.models.generic_waterjet) passes its own, with the file's
        `model.values`.
    citations : sequence of str, optional
        The model's references, for reports.
    hulls : int, optional
        2 (the catamaran) or 1: a waterjet monohull of beam B_m (no B_demi_m,
        demihull_separation_m), with `params` of shipident.models.generic_waterjet.
    extra_components : sequence of Component, optional
        Added after the wave drift (a bow thruster of `model.bow_thruster`); their
        parameters must be in `params`.

    Returns
    -------
    Ship
        Two demihulls (or one hull) in shallow water, steerable waterjets with reversing
        buckets, wind and wave drift; valid astern.
    """
    name, case = data.name, data.case
    particular = data.__getitem__
    g = _dims(particular, hulls)
    if params is None:
        params = catamaran_parameters(particular, data.where or TRIAL_FILE)
    U_service = particular("speed_kn") * KNOT
    Fn_ref = U_service / math.sqrt(E.G * g["L"])
    n_jets = int(particular("n_jets"))
    const = {"L": g["L"], "d": g["d"], "rho": g["rho"], "mass": g["mass"], "Fn_ref": Fn_ref,
             **smoothing_widths(g["L"], particular("jet_nozzle_diameter_m"))}
    hull = ShallowWaterHull(CatamaranHull(g["sep"], speed_dependent=SPEED_DEPENDENT,
                                          fn_ref=Fn_ref, speed_form=speed_form, n_hulls=hulls),
                            B=g["b"], Cb=g["Cb"])
    components = [hull, CatamaranWaterjets(n_jets, helm=True),
                  IsherwoodWind(B=g["B"], L_oa=g["L_oa"]), WaveDrift(B=g["B"]),
                  *extra_components]
    operation = WaterjetOperation(n_jets, particular("rpm_max_rpm"),
                                  source=f"{data.where or TRIAL_FILE} rpm_max_rpm")
    slew = params["jet_slew_rate"].value
    return Ship.build(
        name=name, case=case, title=data.title, particulars=dict(data.particulars),
        params=params, components=components, const=const, U_service=U_service,
        delta_max=particular("jet_deflection_max_deg") * DEG,
        # the helm record turns with the nozzles (jet_slew_rate); --rudder-rate changes only it
        rudder_rate_default=slew, has_astern=True, citations=citations, operation=operation)


#: name -> builder(ShipData) -> Ship, for shipident.models.ships._BUILDERS
BUILDERS = {"catamaran": build_catamaran}
