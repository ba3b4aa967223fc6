"""A ship: particulars, parameters, and ONE CasADi right-hand side built from force components.

The right-hand side `rhs(x, u, p, e) -> xdot` is assembled once, in SX, from

* the flow seen by the hull (velocities relative to the water, optional uniform current),
* a list of force components (hull, propeller, rudder, ... each returning X, Y, N about
  midship in ship axes; later: waterjets, wind, waves),
* components' own extra states (a propulsion plant, say) appended after the core states,
* the rigid-body equations with added masses of Yasukawa & Yoshimura 2015 (eq. 4), whose
  3x3 mass matrix is inverted symbolically (it couples v' and r' through x_G),
* the earth-fixed kinematics and a rate-limited rudder servo.

Everything a component derives (thrust, rudder inflow, ...) can be published as a named output
of the `aux` Function, so plots and metrics read the same expressions the dynamics use.

Conventions (those of the command line, docs/cli.md): x0 along the initial heading, y0 to starboard;
u forward and v to starboard at midship; r and psi positive to starboard; positive rudder turns the
ship to starboard.
"""

import copy
import math
from collections.abc import Mapping, Sequence

import casadi as ca
import numpy as np
from scipy.optimize import brentq

from shipident.errors import UserError

from .operation import ShaftOperation
from .parameters import ParameterSet

CORE_STATES = ("u", "v", "r", "x0", "y0", "psi", "delta")
CONTROLS = ("delta_cmd", "n_cmd", "rudder_rate")
ENV = ("current_speed", "current_dir", "wind_speed", "wind_dir", "wave_height", "wave_length",
       "wave_dir", "depth")


class Context:
    """What a component sees while the right-hand side is being built.

    `x`, `u`, `p`, `e`: SX symbols by name (states, controls, parameters, environment).
    `const`: plain floats fixed at build time (L, d, rho, mass, smoothing widths, ...).
    `vars`: quantities derived so far and shared between components (the flow, the propeller's
    thrust for the rudder's slipstream, ...): components run in list order, so a component may
    read what an earlier one wrote.
    `aux`: named scalar SX expressions that become outputs of the ship's `aux` Function.
    """

    def __init__(self, x, u, p, e, const):
        self.x, self.u, self.p, self.e, self.const = x, u, p, e, const
        self.vars = {}
        self.aux = {}

    def publish(self, **exprs):
        """Make expressions available to later components and as `aux` outputs."""
        for name, expr in exprs.items():
            self.vars[name] = expr
            self.aux[name] = expr


class Component:
    """A force model contributing (X, Y, N) about midship in ship axes.

    Subclasses set `requires` (the parameter names they read) and implement `forces`. A
    component with dynamics of its own lists `states` and implements `derivatives` (the time
    derivatives of those states, in the same order) and `initial_values` (their values in a
    steady straight run, used by `Ship.initial_state`).
    """

    name = "component"
    requires = ()
    states = ()
    controls = ()  # extra control inputs this component reads (appended after CONTROLS)
    env_inputs = ()  # environment inputs (ENV names) this component models

    def forces(self, ctx):
        raise NotImplementedError

    def derivatives(self, ctx):
        return []

    def initial_values(self, ship, u0):
        return [0.0] * len(self.states)


def flow(ctx):
    """Water-relative velocities, speed and drift angle, shared by every hydrodynamic component.

    A uniform current (speed, direction it flows to, clockwise from the initial heading) seen
    in ship axes is (u_c, v_c) = V_c (cos(dir - psi), sin(dir - psi)); forces use u - u_c and
    v - v_c, kinematics the ground velocity. With zero current speed every expression reduces
    exactly (bit for bit) to the model without current.

    The speed is regularised, U = sqrt(u_r^2 + v_r^2 + U_eps^2), so that the MMG terms that
    divide by U (the cubic hull terms, v' = v/U, r' = rL/U) stay finite at rest; U_eps is
    documented where the ship is built (shipident.models.mmg.smoothing_widths).
    """
    x, e, c = ctx.x, ctx.e, ctx.const
    vc, dirc = e["current_speed"], e["current_dir"]
    u_c = vc * ca.cos(dirc - x["psi"])
    v_c = vc * ca.sin(dirc - x["psi"])
    u_r = x["u"] - u_c
    v_r = x["v"] - v_c
    U2 = u_r**2 + v_r**2  # unregularised square, for terms that must vanish at rest
    U = ca.sqrt(U2 + c["U_eps"] ** 2)
    # beta = atan(-v/u) for u > 0 (paper's definition); asin(-v/U) equals it there, stays
    # within (-pi/2, pi/2) going astern and is smooth through rest thanks to U_eps.
    beta = ca.asin(-v_r / U)
    ctx.vars.update(u_c=u_c, v_c=v_c, U2=U2)
    ctx.publish(u_r=u_r, v_r=v_r, U=U, beta=beta, r_nd=x["r"] * c["L"] / U)


def rigid_body(ctx, X, Y, N):
    """Surge, sway and yaw accelerations from Yasukawa & Yoshimura 2015 eq. (4):

        (m + m_x) u' - (m + m_y) v r - x_G m r^2 = X
        (m + m_y) v' + (m + m_x) u r + x_G m r' = Y
        (I_zG + x_G^2 m + J_z) r' + x_G m (v' + u r) = N_m

    with m_x, m_y = m'_x, m'_y (rho/2) L^2 d and J_z = J'_z (rho/2) L^4 d (the paper's
    non-dimensionalisation), I_zG = m (k_zG L)^2. The added-mass terms act on the velocity
    relative to the water; for a uniform current that adds only the terms in u_c, v_c below,
    which vanish with it. The 3x3 mass matrix is solved in closed form: u' decouples, and the
    v'-r' block is a 2x2 inverse.
    """
    x, p, c, v = ctx.x, ctx.p, ctx.const, ctx.vars
    m, L, d, rho = c["mass"], c["L"], c["d"], c["rho"]
    half = 0.5 * rho * L**2 * d
    m_x, m_y, J_z = p["m_x"] * half, p["m_y"] * half, p["J_z"] * half * L**2
    x_G = p["x_G"]
    I_zG = m * (p["k_zG"] * L) ** 2
    uu, vv, r = x["u"], x["v"], x["r"]
    u_r, v_r, u_c, v_c = v["u_r"], v["v_r"], v["u_c"], v["v_c"]
    # d/dt of the current seen in ship axes is (v_c r, -u_c r): m_x d(u_r)/dt = m_x (u' - v_c r)
    F_u = X + m * vv * r + m_x * v_c * r + m_y * v_r * r + x_G * m * r**2
    F_v = Y - m * uu * r - m_y * u_c * r - m_x * u_r * r
    F_r = N - x_G * m * uu * r
    M11 = m + m_x
    M22, M23 = m + m_y, x_G * m
    M33 = I_zG + x_G**2 * m + J_z
    det = M22 * M33 - M23**2
    du = F_u / M11
    dv = (M33 * F_v - M23 * F_r) / det
    dr = (M22 * F_r - M23 * F_v) / det
    return du, dv, dr


def rudder_servo(ctx):
    """Steering gear: delta' = rate tanh((delta_cmd - delta) / (rate tau_R)).

    A rate-limited servo with smooth saturation: for a small error it is a first-order lag of
    time constant tau_R, for a large one it turns at the commanded rate. The command is clamped
    to +-delta_max by the caller. The rate is floored at a tiny positive value only so that a
    zero rate cannot divide by zero.
    """
    rate = ca.fmax(ctx.u["rudder_rate"], 1e-9)
    return rate * ca.tanh((ctx.u["delta_cmd"] - ctx.x["delta"]) / (rate * ctx.p["tau_R"]))


class Ship:
    """A ship model. Build with `Ship.build(...)`; see shipident.models.ships for the built-in
    ones."""

    def __init__(self, *, name, case, title, particulars, L, rho, mass, U_service, params,
                 state_names, control_names, env_names, rhs, aux, has_astern, delta_max,
                 rudder_rate_default, components, const, citations=(), operation=None):
        self.name, self.case, self.title = name, case, title
        self.particulars = dict(particulars)
        self.L, self.rho, self.mass = float(L), float(rho), float(mass)
        self.U_service = float(U_service)
        self.params = params
        self.state_names, self.control_names, self.env_names = (tuple(state_names),
                                                                tuple(control_names),
                                                                tuple(env_names))
        self.rhs, self.aux = rhs, aux
        self.has_astern = bool(has_astern)
        self.delta_max, self.rudder_rate_default = float(delta_max), float(rudder_rate_default)
        self.components = tuple(components)
        self.const = dict(const)
        if operation is None:
            operation = ShaftOperation()
        self.operation = operation
        # flow() handles a uniform current for every ship; components add what they model.
        modelled = ["current_speed", "current_dir"]
        for comp in self.components:
            modelled += [n for n in comp.env_inputs if n not in modelled]
        self.env_modelled = tuple(modelled)
        # steady-point solutions by (kind, value, parameter bytes); shared by with_params copies
        # (the key holds the parameter values, so a copy never reads another's answer)
        self._memo = {}
        self.citations = tuple(citations)
        #: notes on estimates used outside their regressions' ranges (a generic ship's)
        self.validity = []

    def __repr__(self):
        case = "" if self.case is None else f", case {self.case}"
        return (f"Ship({self.name!r}{case}: {len(self.state_names)} states, "
                f"{len(self.params)} parameters)")

    @property
    def nx(self):
        """Number of states."""
        return len(self.state_names)

    @property
    def nu(self):
        """Number of controls."""
        return len(self.control_names)

    @property
    def np(self):
        """Number of parameters."""
        return len(self.params)

    @property
    def ne(self):
        """Number of environment inputs."""
        return len(self.env_names)

    # -- building -------------------------------------------------------------------------
    @classmethod
    def build(cls, *, name: str, case: int | None, title: str, particulars: Mapping,
              params: ParameterSet | Sequence, components: Sequence, const: Mapping[str, float],
              U_service: float, delta_max: float, rudder_rate_default: float, has_astern: bool,
              citations: Sequence[str] = (), operation=None) -> "Ship":
        """Assemble the SX right-hand side from `components` and wrap it in a Ship.

        Parameters
        ----------
        name, case, title : str, int or None, str
            The ship's name, its case (None for a ship without cases) and a one-line title.
        particulars : mapping
            Particular name -> value (units in the names), kept for reports.
        params : ParameterSet or sequence of Parameter
            Every parameter the components and the rigid body need (m_x, m_y, J_z, x_G, k_zG,
            tau_R and each component's `requires`).
        components : sequence of Component
            The force components, in the order their forces are evaluated.
        const : mapping of str to float
            Must hold L (m), d (m), rho (kg/m3), mass (kg) and U_eps (m/s); components may
            read further constants they document.
        U_service : float
            Service speed (m/s).
        delta_max : float
            Largest rudder (helm) angle (rad).
        rudder_rate_default : float
            Rudder (helm) rate used when a manoeuvre gives none (rad/s).
        has_astern : bool
            Whether the propulsor model is valid astern (crash stops, reversing).
        citations : sequence of str, optional
            The references of the model, for reports.
        operation : Operation, optional
            How manoeuvres order the ship's propulsion; default a `ShaftOperation` (the
            throttle is n_cmd).

        Returns
        -------
        Ship
            The ship, with its CasADi Functions `rhs` (x, u, p, e) -> xdot and `aux`.

        Raises
        ------
        ValueError
            For a parameter the components need and `params` lacks, a state defined twice, or
            a component whose derivatives do not match its states.
        """
        params = params if isinstance(params, ParameterSet) else ParameterSet(params)
        needed = {"m_x", "m_y", "J_z", "x_G", "k_zG", "tau_R"}
        for comp in components:
            needed.update(comp.requires)
        missing = sorted(n for n in needed if n not in params)
        if missing:
            raise ValueError(f"ship {name!r}: parameters missing for its components: {missing}")
        state_names = list(CORE_STATES)
        for comp in components:
            clash = set(comp.states) & set(state_names)
            if clash:
                raise ValueError(f"ship {name!r}: component {comp.name} redefines states {clash}")
            state_names += comp.states
        control_names = list(CONTROLS)
        for comp in components:
            control_names += [c for c in comp.controls if c not in control_names]
        xs = ca.SX.sym("x", len(state_names))
        us = ca.SX.sym("u", len(control_names))
        ps = ca.SX.sym("p", len(params))
        es = ca.SX.sym("e", len(ENV))
        ctx = Context(dict(zip(state_names, ca.vertsplit(xs))),
                      dict(zip(control_names, ca.vertsplit(us))),
                      dict(zip(params.names, ca.vertsplit(ps))), dict(zip(ENV, ca.vertsplit(es))),
                      dict(const))
        flow(ctx)
        X = Y = N = 0
        for comp in components:
            fx, fy, fn = comp.forces(ctx)
            X, Y, N = X + fx, Y + fy, N + fn
        du, dv, dr = rigid_body(ctx, X, Y, N)
        psi, uu, vv = ctx.x["psi"], ctx.x["u"], ctx.x["v"]
        xdot = [du, dv, dr,
                uu * ca.cos(psi) - vv * ca.sin(psi),
                uu * ca.sin(psi) + vv * ca.cos(psi),
                ctx.x["r"],
                rudder_servo(ctx)]
        for comp in components:
            ders = list(comp.derivatives(ctx))
            if len(ders) != len(comp.states):
                raise ValueError(f"component {comp.name}: {len(ders)} derivatives for "
                                 f"{len(comp.states)} states")
            xdot += ders
        ctx.aux.update(X=X, Y=Y, N=N, du=du, dv=dv, dr=dr, delta_dot=xdot[6])
        args, names_in = [xs, us, ps, es], ["x", "u", "p", "e"]
        rhs = ca.Function("rhs", args, [ca.vertcat(*xdot)], names_in, ["xdot"])
        aux_names = list(ctx.aux)
        aux = ca.Function("aux", args, [ca.SX(ctx.aux[k]) for k in aux_names], names_in,
                          aux_names)
        U = float(U_service)
        return cls(name=name, case=case, title=title, particulars=particulars, L=const["L"],
                   rho=const["rho"], mass=const["mass"], U_service=U, params=params,
                   state_names=state_names, control_names=control_names, env_names=ENV, rhs=rhs,
                   aux=aux, has_astern=has_astern, delta_max=delta_max,
                   rudder_rate_default=rudder_rate_default, components=components, const=const,
                   citations=citations, operation=operation)

    # -- cheap variants ---------------------------------------------------------------------
    def with_params(self, **values):
        """The same ship (same compiled rhs) with some parameter values changed.

        Parameters
        ----------
        **values : float
            Parameter name -> new value, in the parameter's unit.

        Returns
        -------
        Ship
            A shallow copy with a new ParameterSet; the SX functions are shared.
        """
        new = copy.copy(self)
        new.params = self.params.with_values(**values)
        return new

    # -- helpers for numeric evaluation -----------------------------------------------------
    def _p(self, p):
        if p is None:
            return self.params.values
        if isinstance(p, ParameterSet):
            return p.values
        arr = np.asarray(p, dtype=float).reshape(-1)
        if arr.size != len(self.params):
            raise UserError(f"ship {self.name!r}: expected {len(self.params)} parameter values, "
                            f"got {arr.size}")
        return arr

    def initial_state(self, u0, controls=None):
        """State of a straight run with the rudder amidships.

        Parameters
        ----------
        u0 : float
            Surge speed (m/s).
        controls : numpy.ndarray, optional
            A control vector: components with states of their own (engines, jets) start at
            the operating point those controls set; without it they start at the steady point
            for u0.

        Returns
        -------
        numpy.ndarray
            The state vector, in state_names order (SI units, angles in rad).
        """
        x = np.zeros(self.nx)
        x[0] = float(u0)
        i = len(CORE_STATES)
        for comp in self.components:
            if not comp.states:
                continue
            try:
                vals = comp.initial_values(self, u0, controls)
            except TypeError:
                vals = comp.initial_values(self, u0)
            x[i:i + len(comp.states)] = vals
            i += len(comp.states)
        return x

    def controls(self, delta_cmd=0.0, n_cmd=0.0, rudder_rate=None, **extra):
        """A control vector in control_names order.

        Parameters
        ----------
        delta_cmd : float, optional
            Ordered rudder (helm) angle (rad).
        n_cmd : float, optional
            Ordered propeller revolutions (1/s), for ships whose throttle is n_cmd.
        rudder_rate : float, optional
            Rudder rate (rad/s); default the ship's `rudder_rate_default`.
        **extra : float
            Further controls of components by name (in their units), zero if not given.

        Returns
        -------
        numpy.ndarray
            The control vector.

        Raises
        ------
        UserError
            For a control the ship does not have.
        """
        rate = self.rudder_rate_default if rudder_rate is None else rudder_rate
        values = dict.fromkeys(self.control_names, 0.0)
        values.update(delta_cmd=delta_cmd, n_cmd=n_cmd, rudder_rate=rate)
        for k, v in extra.items():
            if k not in values:
                raise UserError(f"ship {self.name!r} has no control {k!r}; controls: "
                                f"{', '.join(self.control_names)}")
            values[k] = v
        return np.array([values[k] for k in self.control_names], dtype=float)

    def environment(self, **values):
        """An environment vector (env_names order), zero except the given entries.

        Parameters
        ----------
        **values : float
            Environment input name -> value (speeds m/s, directions rad, depth m, wave height
            and length m).

        Returns
        -------
        numpy.ndarray
            The environment vector.

        Raises
        ------
        UserError
            For an unknown environment input.
        """
        e = np.zeros(self.ne)
        for k, v in values.items():
            if k not in self.env_names:
                raise UserError(f"unknown environment input {k!r}; known: "
                                f"{', '.join(self.env_names)}")
            e[self.env_names.index(k)] = v
        return e

    def xdot(self, x, u, p=None, e=None):
        """The numeric right-hand side.

        Parameters
        ----------
        x, u : array_like
            State and control vectors (state_names, control_names order).
        p : array_like or ParameterSet, optional
            Parameter values; default the ship's own.
        e : array_like, optional
            Environment vector; default calm deep water (zeros).

        Returns
        -------
        numpy.ndarray
            dx/dt, in state_names order (per second).
        """
        e = np.zeros(self.ne) if e is None else e
        return self.rhs(x, u, self._p(p), e).full().ravel()

    def aux_values(self, x, u, p=None, e=None):
        """The numeric auxiliary outputs (forces, accelerations, what components publish).

        Parameters
        ----------
        x, u, p, e
            As for `xdot`.

        Returns
        -------
        dict of str to float
            Output name -> value (SI units: N, N m, m/s2, ...).
        """
        e = np.zeros(self.ne) if e is None else e
        out = self.aux.call({"x": x, "u": u, "p": self._p(p), "e": e})
        return {k: float(v) for k, v in out.items()}

    def _throttled(self, values, level):
        """A control vector from `values` with every throttle control set to `level`."""
        vals = dict(values or {})
        for name in self.operation.throttle:
            vals[name] = level
        return self.controls(**{k: v for k, v in vals.items()
                                if k not in ("delta_cmd", "n_cmd", "rudder_rate")},
                             delta_cmd=0.0, n_cmd=vals.get("n_cmd", 0.0))

    def _surge(self, u0, u, p):
        return self.xdot(self.initial_state(u0, u), u, p)[0]

    def steady_throttle(self, u0, values=None, p=None):
        """The throttle level at which a straight run is steady (surge acceleration zero).

        Parameters
        ----------
        u0 : float
            Approach speed (m/s), positive.
        values : dict of str to float, optional
            The other controls by name (in their units).
        p : array_like or ParameterSet, optional
            Parameter values; default the ship's own.

        Returns
        -------
        float
            The level of the operation's throttle controls, in their unit (1/s for n_cmd).

        Raises
        ------
        UserError
            When u0 is not a positive number or no throttle level holds u0.
        """
        u0 = _positive(u0, "approach speed u0", "m/s")
        p = self._p(p)
        key = ("throttle", u0, p.tobytes(), tuple(sorted((values or {}).items())))
        if key in self._memo:
            return self._memo[key]

        def f(level):
            return self._surge(u0, self._throttled(values, level), p)

        if f(0.0) >= 0:
            raise UserError(f"ship {self.name!r}: at u0 = {u0:g} m/s the ship still "
                            "accelerates at the lowest throttle (below its idle speed), so no "
                            "throttle setting holds that speed")
        hi = 1.0
        while f(hi) <= 0:
            hi *= 2.0
            if hi > 1e7:
                raise UserError(f"ship {self.name!r}: no throttle setting reaches "
                                f"u0 = {u0:g} m/s")
        self._memo[key] = float(brentq(f, 0.0, hi, xtol=1e-12, rtol=1e-12))
        return self._memo[key]

    def steady_speed(self, values, p=None):
        """Steady straight-run speed with given controls.

        Parameters
        ----------
        values : dict of str to float
            Controls by name (in their units; rudder amidships).
        p : array_like or ParameterSet, optional
            Parameter values; default the ship's own.

        Returns
        -------
        float
            The speed (m/s) at which the surge acceleration is zero.

        Raises
        ------
        UserError
            When the controls give no thrust from rest or no steady speed.
        """
        key, f = self._speed_search(values, p)
        if f is None:
            return self._memo[key]
        hi = max(self.U_service, 1e-3)
        while f(hi) >= 0:
            hi *= 2.0
            if hi > 1e4:
                raise UserError(f"ship {self.name!r}: no steady speed with {values}")
        self._memo[key] = float(brentq(f, 0.0, hi, xtol=1e-12, rtol=1e-12))
        return self._memo[key]

    def _speed_search(self, values, p):
        """The set-up a steady-speed search (`steady_speed`, and the subclasses' own) shares:
        (memo key, f) with f(s) the surge acceleration (m/s2) of a straight run at speed s (m/s)
        with the controls `values`, or (key, None) when the speed is memoised.

        Raises
        ------
        UserError
            When the controls give no thrust from rest.
        """
        p = self._p(p)
        key = ("speed", p.tobytes(), tuple(sorted(values.items())))
        if key in self._memo:
            return key, None
        u = self.controls(**{k: v for k, v in values.items()
                             if k not in ("delta_cmd", "n_cmd", "rudder_rate")},
                          n_cmd=values.get("n_cmd", 0.0))

        def f(s):
            return self._surge(s, u, p)

        if f(0.0) <= 0:
            raise UserError(f"ship {self.name!r}: no thrust from rest with {values}")
        return key, f

    def self_propulsion_rps(self, u0, p=None):
        """Propeller revolutions at which a straight run is steady (X = 0), for a ship whose
        throttle is `n_cmd`.

        Parameters
        ----------
        u0 : float
            Approach speed (m/s).
        p : array_like or ParameterSet, optional
            Parameter values; default the ship's own.

        Returns
        -------
        float
            Revolutions (1/s).
        """
        return self.steady_throttle(u0, None, p)

    def self_propulsion_speed(self, rps, p=None):
        """Steady straight-run speed at given propeller revolutions.

        Parameters
        ----------
        rps : float
            Propeller revolutions (1/s), positive.
        p : array_like or ParameterSet, optional
            Parameter values; default the ship's own.

        Returns
        -------
        float
            Speed (m/s).
        """
        rps = _positive(rps, "propeller revolutions", "1/s")
        return self.steady_speed({"n_cmd": rps}, p)


def _positive(value, what, unit):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise UserError(f"{what} must be a number, got {value!r}") from None
    if not math.isfinite(x) or x <= 0:
        raise UserError(f"{what} must be positive and finite, got {value!r} {unit}")
    return x
