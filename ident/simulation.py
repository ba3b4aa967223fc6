"""Forward prediction of standard manoeuvres.

A ship's right-hand side `f(x, u, p, e)` (one CasADi SX Function, `models.Ship.rhs`) is
integrated through a manoeuvre's phase chain. `simulate` takes error-controlled steps of
Dormand & Prince's 5(4) pair (`RTOL`, absolute tolerances from the ship's length and speed:
`tolerances`) and writes its rows on the grid t0 + k h of each phase, h = (L / U) /
STEPS_PER_LENGTH, from the continuous extension (`shipident.phasedriver`). Classical RK4 at the
fixed step h (`run_setup`'s default, "rk4") is the step the multiple-shooting fit transcribes,
so a fit's start and the sensitivities agree with it to round-off. Events are located on the
grid and refined by the Illinois method to `EVENT_TOL` seconds, far inside the contract's
0.01 s; the state at an event is a row of its own (column `event`), so the metrics, which
interpolate linearly, are exact there. With a C compiler the whole chain runs in compiled code;
without one, in Python over CasADi's virtual machine, RK4 only: `simulate` then takes RK4 at
h / FALLBACK_REFINE, within 1e-4 of the converged metrics like the compiled method except where
a plant switches inside a step (the RoRo crash stops' latch: up to 5e-4). CVODES with event
detection is not used: casadi's integrator events are experimental (casadi issues 3682, 4393).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from . import compiled, phasedriver
from .conditions import Conditions, parse_conditions
from .errors import ManoeuvreError, UserError
from .limits import check_conditions, check_metrics, check_rudder
from .manoeuvres import DEG, Manoeuvre, Protocol, parse_spec
from .models.shallow_water import shallow_water_validity
from .ships import ship_from
from .simresult import COLUMN_UNITS, SimulationResult  # noqa: F401  (the public names)

#: output rows (and RK4 steps) per L/U: RK4's metrics are within 3e-4 relative of 160 steps
STEPS_PER_LENGTH = 25
#: the relative tolerance of the error-controlled steps (DP54): every metric of the regression
#: table within 1e-4 relative of RK4 at 160 steps per L/U (tests/test_regression.py)
RTOL = 1e-6
#: without a compiler, `simulate` takes RK4 at h / FALLBACK_REFINE (1/16 of RK4's error where
#: the model is smooth)
FALLBACK_REFINE = 2
#: the integration method of `simulate`
METHOD = "dp54"
CHUNK = 64  # steps per call of the sweep (the Python path)
#: gcc flags of the integrator library. -O3 with -fno-math-errno (libm's errno is never read)
#: and -fno-semantic-interposition (the driver's calls of the exported right-hand side are
#: then bound, and inlined, within the library) runs the driver 15-20 % faster than -O1 on
#: the KVLCC2 L7 turn and zig-zag (interleaved), with bitwise the same rows, and compiles in
#: twice the time (0.7 s against 0.35 s of gcc for that ship); -O2 or -O3 alone gain 0-5 %
CC_OPT = "-O3 -fno-math-errno -fno-semantic-interposition"
EVENT_TOL = 1e-5  # s, event time tolerance of the root refinement
#: the absolute tolerance of the decoupled states (the steering gear's rudder angle) as a
#: multiple of their scale's (`tolerances`). Their error term is not their own error (their
#: RK4 substeps give their increment) but DP5's quadrature of their rate against that
#: increment, which flags a rate that is not smooth within the step (the rudder reaching its
#: order). At 1 that flag held a zig-zag's steps to about h / 2 for as long as the rudder
#: moved; at 100 the KVLCC2 L7 20/20 zig-zag takes 31 % fewer right-hand-side evaluations (832
#: against 1198), the 35-degree turn 7 % fewer (298 against 322), and every metric of the
#: regression table stays within 7.4e-5 of the converged reference (the worst, a herso1
#: acceleration's, unchanged; the zig-zags' overshoots 6.3e-5 at most, 1.4e-5 at 1; 30 gave
#: 6.0e-5 for 9 % more evaluations than 100)
DECOUPLED_TOL = 100.0


def rk4_step(rhs):
    """One RK4 step `F(x, u, p, e, h) -> x_next` (SX, so it can be expanded and mapped)."""
    nx, nu, npar, ne = (rhs.size1_in(i) for i in range(4))
    x, u = ca.SX.sym("x", nx), ca.SX.sym("u", nu)
    p, e, h = ca.SX.sym("p", npar), ca.SX.sym("e", ne), ca.SX.sym("h")
    k1 = rhs(x, u, p, e)
    k2 = rhs(x + h / 2 * k1, u, p, e)
    k3 = rhs(x + h / 2 * k2, u, p, e)
    k4 = rhs(x + h * k3, u, p, e)
    return ca.Function("rk4", [x, u, p, e, h], [x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)],
                       ["x", "u", "p", "e", "h"], ["xf"])


class FastCall:
    """Calls a CasADi Function through its preallocated buffers (`Function.buffer`).

    A plain Python call converts every argument to a DM and costs about 50 us; through the
    buffers the same call costs about 1 us, which is what makes per-step event refinement and
    short sweeps cheap. Arguments are broadcast to the input's size column by column, so a
    mapped input (n x CHUNK) accepts one column. Not thread-safe: one instance per thread.
    """

    def __init__(self, f):
        self.f = f
        self.buf, self.trigger = f.buffer()
        self.ins = [np.zeros((f.size2_in(i), f.size1_in(i))) for i in range(f.n_in())]
        self.outs = [np.zeros((f.size2_out(i), f.size1_out(i))) for i in range(f.n_out())]
        for i, a in enumerate(self.ins):
            self.buf.set_arg(i, memoryview(a))
        for i, a in enumerate(self.outs):
            self.buf.set_res(i, memoryview(a))
        self.last = [None] * len(self.ins)

    def __call__(self, *args):
        """Evaluate; returns the first output as an (n_rows x n_cols) array (a fresh copy).

        A read-only numpy argument that is the very object of the previous call is not copied
        again (the parameters and controls of a phase are passed unchanged thousands of
        times; read-only, they cannot have changed in between)."""
        last = self.last
        for i, (a, v) in enumerate(zip(self.ins, args)):
            if v is last[i] and isinstance(v, np.ndarray) and not v.flags.writeable:
                continue
            a[...] = np.asarray(v, dtype=float).reshape(-1)  # column-major DM = row-major .T
            last[i] = v
        self.trigger()
        return self.outs[0].T.copy()


class Integrator:
    """The integration functions of one ship right-hand side.

    `driver` (shipident.phasedriver: the right-hand side split into its parameter part and the
    rest, and the C driver that runs whole phase chains) is built once per machine with the
    system C compiler into the checked cache (SHIPIDENT_CACHE, `shipident.compiled`); without
    a compiler or a good library (a ShipidentWarning says why) it is None, `compiled` False.
    `step(x, u, p, e, h)` (one RK4 step) and `sweep` (CHUNK steps, states nx x CHUNK) are
    FastCall wrappers of CasADi Functions in its virtual machine, for the Python path and the
    zero-rudder probe: leaving them out of the library (the RK4 step holds four copies of the
    right-hand side) halves its compile time. `step_sx` is the SX step (differentiable).
    """

    _cache = {}

    def __init__(self, rhs):
        step = rk4_step(rhs)
        sweep = step.mapaccum("sweep", CHUNK)
        self.compiled = False
        self.step_sx = step  # differentiable (the compiled library holds no derivatives)
        self.driver = None
        split = phasedriver.functions(rhs)
        self.decoupled = tuple(phasedriver.decoupled(rhs))  # the states advanced on their own
        lib = _compile(rhs.name() + "_integrator", split, opt=CC_OPT,
                       extra=phasedriver.source(rhs, split), symbols=("shipident_run",))
        if lib is not None:
            self.compiled = True
            self.driver = phasedriver.PhaseDriver(lib, rhs.size1_in(0), rhs.size1_in(1))
        self.step_function, self.sweep_function = step, sweep
        self.step, self.sweep = FastCall(step), FastCall(sweep)

    @classmethod
    def of(cls, ship):
        key = id(ship.rhs)
        if key not in cls._cache:
            cls._cache[key] = (ship.rhs, cls(ship.rhs))  # keep rhs alive so the id stays unique
        return cls._cache[key][1]


def _cache_dir():
    """The compiled-code cache folder (`shipident.compiled.cache_dir`)."""
    return compiled.cache_dir()


def _compile(name, functions, opt="-O2", extra="", symbols=()):
    """Path of a verified shared library holding `functions` (CasADi), or None: run them in
    CasADi's virtual machine. `opt` is the compiler's optimisation flag (part of the cache key),
    `extra` C source appended to the generated code and `symbols` the further symbols it must
    export. The cache, its checks and how it heals itself: `shipident.compiled.build`."""
    return compiled.build(name, functions, opt=opt, extra=extra, symbols=symbols)


def _resolve_ship(ship, case):
    if isinstance(ship, str):
        return ship_from(ship, case)
    return ship


def _env_vector(ship, cond):
    values = dict.fromkeys(ship.env_names, 0.0)
    unsupported = []
    if cond.current is not None:
        values["current_speed"], values["current_dir"] = cond.current[0], cond.current[1] * DEG
    if cond.wind is not None:
        values["wind_speed"], values["wind_dir"] = cond.wind[0], cond.wind[1] * DEG
    if cond.waves is not None:
        values["wave_height"], values["wave_length"] = cond.waves[0], cond.waves[1]
        values["wave_dir"] = cond.waves[2] * DEG
    if cond.depth is not None:
        values["depth"] = cond.depth
    for key, names in (("current", ("current_speed",)), ("wind", ("wind_speed",)),
                       ("waves", ("wave_height",)), ("depth", ("depth",))):
        if getattr(cond, key) is not None:
            modelled = getattr(ship, "env_modelled", ())
            if not all(n in modelled for n in names):
                unsupported.append(key)
    if unsupported:
        raise UserError(f"ship {ship.name!r} has no model for {', '.join(unsupported)}; "
                        "its right-hand side ignores these conditions")
    return np.array([values[n] for n in ship.env_names], dtype=float)


class _Run:
    """State of one forward simulation through a protocol's phases.

    With a compiled integrator the phases run in C (`Integrator.driver`, one call for a whole
    chain); otherwise in Python, CHUNK steps per call of the sweep (`phase_chunks`). Both
    write rows on the grid t0 + k h from the phase's start, stop at the first row across the
    event, refine it by `illinois` to EVENT_TOL and allow ceil(max_time / h) rows per phase.
    `method` "rk4" steps RK4 at h (the only method of the Python path); "dp54" takes
    error-controlled steps in C (relative tolerance `rtol`, absolute `atol` per state)."""

    def __init__(self, ship, integ, p, e, u_base, h, method="rk4", rtol=RTOL, atol=None,
                 memo=None):
        self.ship, self.integ, self.u_base, self.h = ship, integ, u_base, h
        self.memo = {} if memo is None else memo  # the driver's phase tables, by chain and h
        if method not in ("rk4", "dp54"):
            raise ValueError(f"unknown integration method {method!r}")
        self.method, self.rtol, self.atol = method, rtol, atol
        self.p, self.e = _frozen(p), _frozen(e)
        self.names = ship.state_names
        # the index maps and the phases' control vectors depend on the ship and the base
        # controls only: kept in the memo, for every run of a set-up alike
        maps = self.memo.get(("maps", id(ship), id(u_base)))
        if maps is None or maps[0] is not ship or maps[1] is not u_base:
            maps = self.memo[("maps", id(ship), id(u_base))] = (
                ship, u_base, {n: i for i, n in enumerate(self.names)},
                {n: i for i, n in enumerate(ship.control_names)}, {})
        self.idx, self.ui, self._controls = maps[2:]
        self.chunks = []  # (times, states k x nx, events, phase names)
        self.events = []

    def g(self, X, expr):
        """Event expression on states X (nx x k)."""
        if expr == "U":
            return np.hypot(X[self.idx["u"]], X[self.idx["v"]])
        return X[self.idx[expr]]

    def controls(self, orders):
        """The control vector of a phase: the base controls with `orders` applied, the rudder
        order clipped to the ship's limit (read-only; the same object for equal orders)."""
        key = tuple(orders.items())
        u = self._controls.get(key)
        if u is None:
            u = self.u_base.copy()
            for name, value in key:
                if name not in self.ui:
                    raise UserError(f"ship {self.ship.name!r} has no control {name!r}")
                u[self.ui[name]] = value
            if "delta_cmd" in self.ui:
                i, dmax = self.ui["delta_cmd"], self.ship.delta_max
                u[i] = min(max(float(u[i]), -dmax), dmax)
            u = self._controls[key] = _frozen(u)
        return u

    def _max_steps(self, phase):
        return max(1, math.ceil(phase.max_time / self.h))

    def phase(self, x, t, phase):
        """Run one phase from state x at time t (s) to its event: (x_event, t_event)."""
        return self.phases(x, t, [phase])

    def phases(self, x, t, phases):
        """Run a chain of phases from state x at time t (s): the state and time of the last
        event. Raises ManoeuvreError when an event does not occur within its phase's limit or
        the state becomes non-finite."""
        if not phases:
            return x, t
        if self.integ.driver is None:
            if self.method != "rk4":
                raise ValueError("the error-controlled method needs the compiled driver")
            for phase in phases:
                x, t = self.phase_chunks(x, t, phase)
            return x, t
        key = ("specs", id(phases), self.h)
        hit = self.memo.get(key)
        if hit is not None and hit[0] is phases:
            specs = hit[1]
        else:
            specs = []
            for phase in phases:
                ev = phase.event
                ix = -1 if ev.expr == "U" else self.idx[ev.expr]
                specs.append((self.controls(phase.orders), ev.level, ev.direction,
                              self._max_steps(phase), ix, self.idx.get("u", 0),
                              self.idx.get("v", 0)))
            self.memo[key] = (phases, specs)  # phases kept alive: its id stays unique
        x = np.asarray(x, dtype=float)
        key = ("packed", id(phases), self.h, self.method, self.rtol, id(self.atol),
               x.tobytes(), t)
        hit = self.memo.get(key)
        if hit is not None and hit[0] is phases and hit[1] is self.atol:
            packed = hit[2]
        else:
            dp = self.method == "dp54"
            atol = (self.atol if self.atol is not None
                    else self.rtol * np.maximum(np.abs(x), 1.0))
            packed = self.integ.driver.pack(
                x, self.p, self.e, self.h, t, EVENT_TOL, specs,
                method=phasedriver.DP54 if dp else phasedriver.RK4,
                rtol=self.rtol if dp else 0.0, atol=atol if dp else None)
            self.memo[key] = (phases, self.atol, packed)  # both kept alive: their ids stay unique
        rows, info = self.integ.driver.run_packed(*packed)
        if rows is None:
            phase = phases[int(info[0])]
            self._fail(phase, int(info[1]), float(info[2]))
        events, names = [""] * len(rows), []
        start = 0
        for phase, end in zip(phases, info[3:].astype(int).tolist()):
            ev = phase.event
            events[end - 1] = ev.name
            names += [phase.name] * (end - start)
            self.events.append((ev.name, rows.item(end - 1, 0), phase.name))
            start = end
        self.chunks.append((rows[:, 0], rows[:, 1:], events, names))
        return rows[-1, 1:].copy(), float(rows[-1, 0])

    def _fail(self, phase, code, t):
        ev = phase.event
        if code == 2:
            raise ManoeuvreError(f"phase '{phase.name}': the state became non-finite at "
                                 f"t = {t:.1f} s (the model diverged)")
        if code == 4:
            raise ManoeuvreError(f"phase '{phase.name}': the integration stalled at "
                                 f"t = {t:.1f} s (its step size fell below 1e-9 of the grid's: "
                                 "the model diverged or switches faster than it can follow)")
        raise ManoeuvreError(f"phase '{phase.name}': event '{ev.name}' ({ev.describe()}) did not "
                             f"occur within the time limit of {phase.max_time:.0f} s")

    def phase_chunks(self, x, t, phase):
        """`phase` in Python through the compiled (or virtual-machine) sweep."""
        u = self.controls(phase.orders)
        ev = phase.event
        t0, n_max, done = t, self._max_steps(phase), 0
        g_prev = float(self.g(x[:, None], ev.expr)[0]) - ev.level
        while done < n_max:
            n = min(CHUNK, n_max - done)
            X = np.asarray(self.integ.sweep(x, u, self.p, self.e, self.h))[:, :n]
            bad = np.nonzero(~np.all(np.isfinite(X), axis=0))[0]
            G = self.g(X, ev.expr) - ev.level
            k = first_hit(g_prev, G, ev.direction)
            if bad.size and (k is None or bad[0] <= k):  # diverged before the event
                self._fail(phase, 2, t0 + (done + bad[0]) * self.h)
            if k is not None:
                x_k = x if k == 0 else X[:, k - 1]
                self._append(t0, done, X[:, :k], phase.name)
                t_k = t0 + (done + k) * self.h
                gk = (g_prev if k == 0 else float(G[k - 1])) * ev.direction
                theta = self._refine(x_k, u, ev, gk, float(G[k]) * ev.direction)
                x_ev = np.asarray(self.integ.step(x_k, u, self.p, self.e, theta * self.h)).ravel()
                t_ev = t_k + theta * self.h
                self._append_row(t_ev, x_ev, ev.name, phase.name)
                self.events.append((ev.name, t_ev, phase.name))
                return x_ev, t_ev
            self._append(t0, done, X, phase.name)
            x, done, g_prev = X[:, -1], done + n, float(G[-1])
        self._fail(phase, 1, t0 + n_max * self.h)

    def _refine(self, x_k, u, ev, g0, g1):
        """theta in (0, 1] where the event function crosses zero on the partial step from x_k;
        g0, g1 (event values, times direction) at theta = 0 and 1 bracket it: g0 < 0 <= g1."""
        def g(theta):
            xs = self.integ.step(x_k, u, self.p, self.e, theta * self.h)
            return (float(self.g(xs, ev.expr)[0]) - ev.level) * ev.direction

        return illinois(g, g0, g1, EVENT_TOL / self.h)

    def _append(self, t0, done, X, phase_name=""):
        """States X (nx x k) of steps done + 1 .. done + k of a phase that started at t0."""
        k = X.shape[1]
        if k:
            times = t0 + np.arange(done + 1, done + k + 1) * self.h
            self.chunks.append((times, X.T, [""] * k, [phase_name] * k))

    def _append_row(self, t, x, event, phase_name):
        self.chunks.append((np.array([t]), np.asarray(x, dtype=float).reshape(1, -1), [event],
                            [phase_name]))

    def frame(self):
        times = np.concatenate([c[0] for c in self.chunks])
        states = np.concatenate([c[1] for c in self.chunks])  # every chunk's states are 2-D
        events, phases = [], []
        for c in self.chunks:
            events += c[2]
            phases += c[3]
        return make_frame(times, states, events, phases, self.names)


def illinois(g, g0, g1, xtol):
    """Root of g on [0, 1] with g(0) = g0 < 0 <= g1 = g(1), by regula falsi with the Illinois
    modification (superlinear; 2-4 evaluations for the smooth event functions here). Returns
    a theta with g(theta) >= 0 (the far side of the crossing, within xtol of it), so an event
    row always has reached its level."""
    a, b, ga, gb = 0.0, 1.0, g0, g1
    if gb == 0.0:
        return 1.0
    side = 0
    for _ in range(100):
        if b - a <= xtol:
            break
        c = b - gb * (b - a) / (gb - ga)
        c = min(max(c, a + 0.05 * xtol), b - 0.05 * xtol)
        gc = g(c)
        if gc >= 0:
            b, gb = c, gc
            if side == 1:
                ga /= 2
            side = 1
            if gc == 0 or gc < 1e-15:
                break
        else:
            a, ga = c, gc
            if side == -1:
                gb /= 2
            side = -1
    return b


def _frozen(a):
    """A read-only float copy (FastCall then copies it into its buffer only once); a
    read-only float array is returned as it is."""
    if (isinstance(a, np.ndarray) and a.dtype == float and not a.flags.writeable
            and a.base is None):
        return a
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def first_hit(g_prev, G, direction):
    """Index k of the first step interval in which the event function crosses zero in
    `direction`: g(state k) * direction < 0 <= g(state k+1) * direction, where state 0 has
    value `g_prev` and states 1.. have the values `G`. None if there is no crossing."""
    gs = np.concatenate(([g_prev], G)) * direction
    hits = np.nonzero((gs[:-1] < 0) & (gs[1:] >= 0))[0]
    return int(hits[0]) if hits.size else None


def make_frame(times, states, events, phases, names):
    """The trajectory as a dict of columns: t, the states, U = hypot(u, v), event and phase
    per row (a DataFrame is made from it only when a user asks: pandas costs more than the
    integration here)."""
    states = states if isinstance(states, np.ndarray) else np.vstack(states)
    cols = {"t": np.asarray(times, dtype=float)}
    cols.update({n: states[:, i] for i, n in enumerate(names)})
    cols["U"] = np.hypot(cols["u"], cols["v"])
    cols["event"] = events if isinstance(events, list) else list(events)
    cols["phase"] = phases if isinstance(phases, list) else list(phases)
    return cols


@dataclass
class RunSetup:
    """Everything a forward run needs, resolved from the user's spec and conditions."""

    ship: object
    spec: Manoeuvre
    cond: Conditions
    protocol: Protocol
    x0: np.ndarray
    u_base: np.ndarray
    p: np.ndarray
    e: np.ndarray
    h: float
    U0: float
    n: float
    steady: bool
    notes: list
    #: what every run of this set-up computes alike (`run_setup`: the tolerances, the driver's
    #: phase table); not copied by dataclasses.replace, whose copy may differ
    memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)


def prepare(ship, manoeuvre, u0=None, rps=None, rudder_rate=None, case=None, conditions=None,
            **overrides):
    """Resolve a manoeuvre request into a RunSetup (see `simulate` for the arguments)."""
    spec = manoeuvre if isinstance(manoeuvre, Manoeuvre) else parse_spec(manoeuvre)
    cond = conditions if isinstance(conditions, Conditions) else parse_conditions(conditions)
    direct = {}
    if u0 is not None:
        direct["u0"] = float(u0)
    if rps is not None:
        direct["rps"] = (float(rps),)
    if rudder_rate is not None:
        direct["rudder_rate"] = float(rudder_rate)
    if direct:
        cond = cond.replace(**direct)
    ship = _resolve_ship(ship, case)
    if overrides:
        ship = ship.with_params(**overrides)
    integ = Integrator.of(ship)
    p = ship.params.values
    e = _env_vector(ship, cond)
    check_conditions(ship, cond)

    op = ship.operation
    values = op.controls(ship, cond)
    if spec.starts_at_rest:
        if not op.throttle_given(values):
            values.update(op.full_ahead(ship))
        steady = True
        U0 = cond.u0 if cond.u0 is not None else ship.U_service  # scales the time step only
    else:
        steady = not (cond.u0 is not None and op.throttle_given(values))
        if cond.u0 is not None:
            U0 = cond.u0
            if not op.throttle_given(values):
                level = ship.steady_throttle(U0, values, p)
                values.update(dict.fromkeys(op.throttle, level))
        elif op.throttle_given(values):
            U0 = _steady_speed(ship, values, p, cond)
        else:
            U0 = ship.U_service
            level = ship.steady_throttle(U0, values, p)
            values.update(dict.fromkeys(op.throttle, level))
    if not U0 > 0:
        raise UserError(f"approach speed must be positive for {spec}, got {U0:g} m/s")
    rate = (cond.rudder_rate * DEG) if cond.rudder_rate is not None else ship.rudder_rate_default
    u_base = ship.controls(**{k: v for k, v in values.items()
                              if k not in ("delta_cmd", "n_cmd", "rudder_rate")},
                           n_cmd=values.get("n_cmd", 0.0), rudder_rate=rate)
    n = op.throttle_value(values)
    t_ref = ship.L / U0
    h = t_ref / STEPS_PER_LENGTH
    for par in ship.params:
        # RK4 is stable on a first-order lag's linear range for h < 2.78 tau: keep h <= 2 tau
        if par.unit == "s" and "tau" in par.name and par.value > 0:
            h = min(h, 2.0 * par.value)

    planning = _Planning(ship, t_ref, cond, lambda: ship.steady_speed(values, p),
                         lambda: _turn_side(ship, integ, p, e, u_base, h, U0))
    protocol, notes = spec.plan(planning)
    check_rudder(ship, spec, protocol.phases)
    notes = list(notes) + [f"model validity: {m}" for m in getattr(ship, "validity", ())]
    if not steady:
        notes.append("approach not steady: the approach speed and the throttle were both given")
    if cond.depth is not None:
        check = shallow_water_validity(U0, cond.depth, ship.const["d"], ship.L)
        notes.extend(f"shallow water: {m}" for m in check["messages"])
    x0 = ship.initial_state(U0 if protocol.start == "approach" else 0.0, u_base)
    return RunSetup(ship, spec, cond, protocol, x0, u_base, p, e, h, U0, n, steady, notes)


def _steady_speed(ship, values, p, cond):
    """The steady speed at the throttle the conditions give; a UserError naming the
    condition as written when that throttle makes no headway."""
    try:
        return ship.steady_speed(values, p)
    except UserError:
        given = [f"{k} = {cond.given[k]}" for k in ("rps", "rpm", "pitch", "lever")
                 if k in cond.given]
        key = next((k for k in ("rps", "rpm", "pitch", "lever") if k in cond.given), "rps")
        raise UserError(f"condition {key!r}: ship {ship.name!r} makes no steady headway at "
                        f"{', '.join(given) or 'that throttle'} (no thrust ahead from rest, "
                        "or no steady speed); give a throttle ahead, or the speed as "
                        "condition 'u0'") from None


def finish(setup, traj, events):
    """Metrics and the result object of a completed run."""
    metrics = setup.spec.metrics(traj, setup.ship.L, setup.U0)
    check_metrics(setup.ship, setup.spec, metrics)
    notes = list(setup.notes) + setup.spec.result_notes(traj)
    return SimulationResult(setup.ship.name, setup.ship.case, setup.spec, setup.cond,
                            setup.steady, setup.ship.L, setup.U0, setup.n, metrics, traj,
                            events, notes, setup.ship.operation)


def simulate(ship, manoeuvre, u0=None, rps=None, rudder_rate=None, case=None, conditions=None,
             **overrides):
    """Simulate one standard manoeuvre.

    ship: a ship name (`"kvlcc2_l7"`) or a `models.Ship`; manoeuvre: a spec string
    (`"turn:35"`, `"zigzag:20/20"`) or a Manoeuvre; u0: approach speed (m/s); rps: propeller
    revolutions (1/s); rudder_rate: steering rate (deg/s; default the ship's); case: the ship's
    case; conditions: a mapping of contract condition options as written (or a Conditions);
    overrides: model parameter values by name, in the units `shipident params` lists.

    With u0 and rps both given the run starts from that speed at those revolutions and
    `steady_approach` is False; with one, the other is the self-propulsion point; with neither,
    u0 is the ship's service speed. Raises UserError for bad input and ManoeuvreError (exit 2)
    when a phase's event does not occur within its time limit. A request made again reuses
    its set-up (`_prepared`: the same ship, parameters, manoeuvre, conditions and overrides).
    """
    return run_setup(_prepared(ship, manoeuvre, u0, rps, rudder_rate, case, conditions,
                               overrides), METHOD)


#: how many prepared runs `simulate` keeps (`_prepared`)
PREPARED_MAX = 128
_PREPARED = OrderedDict()  # request key -> (the ship as given, its RunSetup), most recent last


def _prepared(ship, manoeuvre, u0, rps, rudder_rate, case, conditions, overrides):
    """`prepare`'s RunSetup for a request, reused when the same request comes again (the
    set-up is about as costly as the compiled run itself).

    The key holds everything `prepare` reads: the ship object and its ParameterSet (both kept
    alive with the entry, so that their ids are not reused; a ParameterSet is immutable, and
    a ship given other parameters is another key), the manoeuvre, u0, rps, rudder_rate, the
    case, the conditions and the overrides. A request that cannot be keyed (an unhashable
    condition value) is prepared anew."""
    ship = _resolve_ship(ship, case)
    try:
        cond_key = (conditions if conditions is None or isinstance(conditions, Conditions)
                    else tuple(sorted(dict(conditions).items())))
        key = (id(ship), id(ship.params), manoeuvre, u0, rps, rudder_rate, case, cond_key,
               tuple(sorted(overrides.items())))
        hash(key)
    except TypeError:
        return prepare(ship, manoeuvre, u0, rps, rudder_rate, case, conditions, **overrides)
    hit = _PREPARED.get(key)
    if hit is not None and hit[0] is ship and hit[1] is ship.params:
        _PREPARED.move_to_end(key)
        return hit[2]
    setup = prepare(ship, manoeuvre, u0, rps, rudder_rate, case, conditions, **overrides)
    for a in (setup.x0, setup.u_base, setup.p, setup.e):
        a.setflags(write=False)  # shared by every run of this request
    _PREPARED[key] = (ship, ship.params, setup)
    while len(_PREPARED) > PREPARED_MAX:
        _PREPARED.popitem(last=False)
    return setup


def tolerances(ship, U0, x0, rtol=RTOL):
    """Absolute tolerances of the error-controlled steps, per state in its unit: rtol times
    the state's natural scale (speeds U0, yaw rate U0 / L, positions L, angles 1 rad, other
    states the larger of their initial magnitude and 1), DECOUPLED_TOL times that for the
    states the driver advances on their own (`phasedriver.decoupled`)."""
    L = ship.L
    scale = {"u": U0, "v": U0, "r": U0 / L, "x0": L, "y0": L, "psi": 1.0, "delta": 1.0}
    atol = rtol * np.array([scale.get(n, max(abs(float(v)), 1.0))
                            for n, v in zip(ship.state_names, x0)])
    atol[list(Integrator.of(ship).decoupled)] *= DECOUPLED_TOL
    return atol


def run_setup(setup, method="rk4"):
    """Integrate a prepared run (RunSetup) through its phase chain: a SimulationResult.

    method: "rk4" (RK4 at the fixed step setup.h, the transcription's step: the default) or
    "dp54" (error-controlled steps, `simulate`'s; without a compiler RK4 at setup.h /
    FALLBACK_REFINE instead)."""
    integ = Integrator.of(setup.ship)
    h = setup.h
    if method == "dp54" and integ.driver is None:
        method, h = "rk4", h / FALLBACK_REFINE
    atol = setup.memo.get("atol")
    if atol is None:
        atol = setup.memo["atol"] = _frozen(tolerances(setup.ship, setup.U0, setup.x0))
    run = _Run(setup.ship, integ, setup.p, setup.e, setup.u_base, h, method=method,
               atol=atol, memo=setup.memo)
    run._append_row(0.0, setup.x0, "order", "")
    run.phases(setup.x0, 0.0, setup.protocol.phases)
    return finish(setup, run.frame(), run.events)


@dataclass(frozen=True)
class _Planning:
    """What a manoeuvre may ask the simulator while its run is laid out (`Manoeuvre.plan`):
    the ship, the reference time t_ref = L / U0 (s), the conditions, and two probes run only
    when asked: `final_speed()` (m/s, the steady speed at the run's throttle) and
    `turn_side()` (+1 starboard, -1 port, None: the ship keeps its heading)."""

    ship: object
    t_ref: float
    cond: Conditions
    final_speed: Callable[[], float]
    turn_side: Callable[[], int | None]


def _turn_side(ship, integ, p, e, u_base, h, U0):
    """Direction (+1 starboard, -1 port) in which the ship turns from a steady approach with
    the base controls (rudder midships), or None if it has not turned 1 deg after 8 CHUNK
    steps."""
    x = ship.initial_state(U0, u_base)
    for _ in range(8):
        X = np.asarray(integ.sweep(x, u_base, p, e, h))
        x = X[:, -1]
        psi = x[list(ship.state_names).index("psi")]
        if abs(psi) > 1 * DEG:
            return 1 if psi > 0 else -1
    return None


def simulate_many(ship, runs, case=None, processes=None):
    """Simulate a batch. `runs` is a list of spec strings, or of dicts with the key
    `manoeuvre` and optionally
    `u0`, `rps`, `rudder_rate`, `conditions` and parameter overrides (as for `simulate`).
    Returns a DataFrame with one row per run: its inputs, the registry metrics (list metrics
    as `name[k]` columns; NaN where a run does not define one), `notes`, and `error` (the
    message of a run that could not complete, else ""). Large batches use one worker process
    per core (`processes` overrides)."""
    from .batch import simulate_batch  # batch imports this module: a cycle by design

    return simulate_batch(ship, runs, case=case, processes=processes)
