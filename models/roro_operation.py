"""How the seed 001 RoRo ferries (`shipident.models.roro`) are operated: the levers, the
crash-stop program switch and the stop phases (`RoroOperation`), and the throttle and speed
searches that know where the plant has a steady point (`RoroShip`)."""

import math

from scipy.optimize import brentq

from shipident.errors import UserError

from .operation import Event, Operation
from .plant import Plant
from .ship import Ship


class RoroOperation(Operation):
    """How the seed 001 ferries are operated: levers (percent, -100 full astern .. 100 full
    ahead) on the combinator (Ship 1) or the pitch lever at constant revolutions (Ship 2), and
    the crash-stop program switch.

    Conditions: `lever` (sets every shaft's lever), `csp` (on/off; default `csp_default`).
    `rps`, `rpm` and `pitch` are not controls of this plant (the combinator or the constant-
    revolution governor sets them) and are refused with a message.

    Throttle: the levers, set together (`throttle`), so `Ship.steady_throttle` finds the lever
    of a steady straight run at u0. The combinator saturates at full ahead: for a u0 above the
    full-ahead speed (`reachable` False) `controls` returns lever 100 %, so the run starts from
    u0 at full ahead and decelerates (steady_approach False), the same as `--u0` with
    `--lever 100`; a refusal would make any trial faster than the assumed plant's full-ahead
    speed impossible (module docstring, "Speed").

    Stops: `crashstop` is lever -100 % (full astern) until the ship stops; `stop:SEQUENCE`
    accepts `idle` (lever 0: zero pitch) and `reverse@PCT` / `astern@PCT` (lever -PCT, default
    -100), the last order of the sequence holding until the ship stops.
    """

    throttle_label, throttle_unit = "lever", "%"

    conditions = ("lever", "csp")

    def __init__(self, shafts, csp_default):
        self.shafts = int(shafts)
        self.throttle = tuple(f"lever_{k}" for k in range(1, self.shafts + 1))
        self.csp_default = bool(csp_default)

    def _levers(self, value):
        return dict.fromkeys(self.throttle, float(value))

    def controls(self, ship, cond):
        super().controls(ship, cond)
        values = {"csp": 1.0 if (self.csp_default if cond.csp is None else cond.csp) else 0.0}
        if cond.lever is not None:
            values.update(self._levers(cond.lever))
        elif cond.u0 is not None and cond.u0 > 0 and not self.reachable(ship, cond.u0,
                                                                        values["csp"]):
            # Above the full-ahead speed the combinator saturates and no steady approach
            # exists: start from u0 at full ahead (the run then says the approach is not
            # steady), as --u0 with --lever 100 would.
            values.update(self.full_ahead(ship))
        return values

    def reachable(self, ship, u0, csp=0.0, p=None):
        """True when full ahead (lever 100 %) can hold a straight run at u0 (m/s): the surge
        acceleration with the plant in equilibrium at u0 and lever 100 is >= 0."""
        plant = _plant(ship)
        sp = plant.steady_point(ship, u0, 100.0, p, csp=csp)
        u = ship.controls(**self._levers(100.0), csp=csp)
        return bool(ship.xdot(sp["x"], u, p)[0] >= 0.0)

    def full_ahead(self, ship):
        return self._levers(100.0)

    def stop_phases(self, ship, spec, cond, t_ref):
        """The stop's phases: the astern lever held until the ship is stopped, split where the
        plant's logic switches, so that each phase has one smooth right-hand side and the
        multiple-shooting transcription finds every switch on a phase boundary:

        * where the pitch is ordered astern, a phase ends when the pitch passes zero (the
          event `zero_pitch`; its time is the metric zero_pitch_time_s);
        * with the crash-stop program on and the lever below `csp_lever`, the program holds
          the engine at idle (csp = 1) until the pitch passes `csp_release` (the event
          `csp_release`), and the rest of the stop runs with the set-point back on the
          combinator (csp = 0): the program's latched release as a phase boundary (see
          `shipident.models.plant`).

        The events read shaft 1 (port): every shaft gets the same lever, and the shafts of a
        straight stop are mirror images, so their pitches pass the levels together."""
        lim = 400 * t_ref
        if spec.kind == "crashstop":
            # the seed: lever 'full astern' from 'full ahead', the CPP reverses its blades
            levers, name = -100.0, "full astern"
        else:
            levers, name = None, "stopping"
            for order, value in spec.sequence:
                if order == "idle":
                    levers = 0.0
                elif order in ("reverse", "astern"):
                    levers = -100.0 if value is None else -abs(float(value))
                    if abs(levers) > 100:
                        raise UserError(f"{spec}: lever {value:g} % is outside 0-100 %")
                else:
                    raise UserError(f"{spec}: order {order!r} does not apply to ship "
                                    f"{ship.name!r} (CPP levers: idle = lever 0, "
                                    "reverse@PCT = lever -PCT)")
        orders = self._levers(levers)
        plant = _plant(ship)
        par = dict(zip(ship.params.names, ship.params.values))
        P_end = plant.pitch_command(par, levers)
        if P_end >= 0:  # no reversal: one phase
            return [(name, orders, None, lim)]
        # the approach's pitch: ahead unless the conditions give a lever (an approach already
        # astern has no zero crossing, one past the release level releases at once)
        lever0 = None if cond is None else cond.lever
        P0 = 100.0 if lever0 is None else plant.pitch_command(par, lever0)
        csp = self.csp_default if cond is None or cond.csp is None else bool(cond.csp)
        program = csp and levers < par["csp_lever"]
        release = par["csp_release"]
        released = program and P_end < release
        held = {**orders, "csp": 1.0} if program else orders
        idle = ", engine at idle" if program else ""
        chain = []
        if P0 > 0:
            chain.append((f"{name}{idle}, to zero pitch", held,
                          Event("zero_pitch", "pitch_pct_1", 0.0, -1), lim))
        if released and P0 > release:
            chain.append((f"{name}{idle}, to the program's release", held,
                          Event("csp_release", "pitch_pct_1", release, -1), lim))
        if released:
            chain.append((f"{name}, program released", {**orders, "csp": 0.0}, None, lim))
        else:
            chain.append((f"{name}{idle}", held, None, lim))
        return chain


class RoroShip(Ship):
    """A Ship whose throttle search knows where the plant has a steady point.

    `Ship.steady_throttle` brackets the level from 1 upwards by doubling (1, 2, 4, 8, ...), and
    `Plant.self_propulsion_lever` starts from lever 0; at the approach speeds of these ferries a
    lever of a few percent sets a pitch at which the propeller wind-mills harder than the
    engine's friction can hold, the plant has no steady point there and `Plant.steady_point`
    refuses it (UserError). This search starts at full ahead (a UserError there means u0 is
    above the full-ahead speed), brackets the root downwards (50, 25, ... %), stepping back
    up half-way whenever the plant has no steady point at a trial lever, and then solves by
    Brent's method inside the bracket. Results are memoised like the base class's.
    """

    def steady_throttle(self, u0, values=None, p=None):
        u0 = float(u0)
        if not (math.isfinite(u0) and u0 > 0):
            raise UserError(f"approach speed u0 must be positive and finite, got {u0!r} m/s")
        pv = self._p(p)
        values = dict(values or {})
        key = ("throttle", u0, pv.tobytes(), tuple(sorted(values.items())))
        if key in self._memo:
            return self._memo[key]
        plant, csp = _plant(self), float(values.get("csp", 0.0))
        throttle = self.operation.throttle

        def du(lever):
            sp = plant.steady_point(self, u0, lever, pv, csp=csp)
            u = self.controls(**dict.fromkeys(throttle, lever), csp=csp)
            return float(self.xdot(sp["x"], u, pv)[0])

        hi, f_hi = 100.0, du(100.0)
        if f_hi < 0:
            raise UserError(f"ship {self.name!r}: full ahead (lever 100 %) cannot hold u0 = "
                            f"{u0:g} m/s (surge acceleration {f_hi:.3g} m/s2 there)")
        lo, f_lo = 50.0, None
        for _ in range(60):
            try:
                f_lo = du(lo)
            except UserError:  # no plant equilibrium (wind-milling): move towards hi
                lo, f_lo = 0.5 * (lo + hi), None
                continue
            if f_lo < 0:
                break
            hi, f_hi, lo, f_lo = lo, f_lo, 0.5 * lo, None
            if hi < 1e-9:
                break
        if f_lo is None or f_lo >= 0:
            if hi < 1e-9:
                self._memo[key] = 0.0  # the ship exceeds u0 even at lever 0
                return 0.0
            raise UserError(f"ship {self.name!r}: no steady lever found for u0 = {u0:g} m/s")
        self._memo[key] = float(brentq(du, lo, hi, xtol=1e-10, rtol=1e-12))
        return self._memo[key]

    def steady_speed(self, values, p=None):
        """`Ship.steady_speed` (the steady straight-run speed, m/s, at the controls
        `values`), with a bracket that steps back where the plant has no steady point:
        doubling from the service speed can reach a speed (twice the full-ahead speed) at
        which the propeller wind-mills the shaft past its overspeed cut and
        `Plant.steady_point` refuses it (UserError); the bracket's upper end then moves half
        way back towards the highest speed known to accelerate, where the plant has a point."""
        key, f = self._speed_search(values, p)
        if f is None:
            return self._memo[key]
        lo, hi = 0.0, max(self.U_service, 1e-3)
        for _ in range(200):
            try:
                f_hi = f(hi)
            except UserError:  # no plant point this fast: not yet a bracket
                hi = 0.5 * (lo + hi)
                continue
            if f_hi < 0:
                break
            lo, hi = hi, 2.0 * hi
            if hi > 1e4:
                break
        else:
            f_hi = 0.0
        if not f_hi < 0:
            raise UserError(f"ship {self.name!r}: no steady speed with {values}")
        self._memo[key] = float(brentq(f, lo, hi, xtol=1e-12, rtol=1e-12))
        return self._memo[key]


def _plant(ship):
    for comp in ship.components:
        if isinstance(comp, Plant):
            return comp
    raise UserError(f"ship {ship.name!r} has no propulsion plant")
