"""Sensitivities of simulated quantities to model parameters by algorithmic differentiation.

The forward simulation fixes the number of whole RK4 steps before an event; the event itself
sits at a fraction theta of the next step, defined implicitly by g(x(theta, p)) = 0. With the
step count held, the state at the event is a smooth function of the parameters, and the
implicit-function theorem gives d theta/dp = -(dg/dp) / (dg/dtheta). CasADi differentiates the
RK4 chain (SX step, mapped with `mapaccum`) exactly; the result is checked against central
finite differences of the forward simulation in tests/test_simulate.py.
"""

import casadi as ca
import numpy as np

from .errors import UserError
from .simulation import Integrator, _Run, prepare

_EXPR = {"x0": "x0", "y0": "y0", "psi": "psi", "u": "u", "v": "v", "r": "r"}


def first_event_gradient(ship, manoeuvre, quantity, names, u0, rps, **kw):
    """Value and gradient of a state at the first event of `manoeuvre` with respect to the
    parameters `names` (their units, see `shipident params`).

    quantity: a state name (`x0` is the advance at 90 deg of a turn; `t` the event time).
    u0 (m/s) and rps (1/s) are both given so the start does not depend on the parameters.
    Returns (value, gradient array in `names` order).
    """
    setup = prepare(ship, manoeuvre, u0=u0, rps=rps, **kw)
    ship = setup.ship
    integ = Integrator.of(ship)
    phase = setup.protocol.phases[0]
    run = _Run(ship, integ, setup.p, setup.e, setup.u_base, setup.h)
    run.phase(setup.x0.copy(), 0.0, phase)
    t_ev = run.events[0][1]
    k_steps = int(np.floor(t_ev / setup.h + 1e-12))
    theta0 = t_ev / setup.h - k_steps
    idx = {n: i for i, n in enumerate(ship.state_names)}
    unknown = [n for n in names if n not in ship.params]
    if unknown:
        raise UserError(f"ship {ship.name!r} has no parameters {unknown}")
    sel = [ship.params.index(n) for n in names]

    q = ca.MX.sym("q", len(names))
    p = ca.MX(ca.DM(setup.p))
    p = ca.vertcat(*[q[sel.index(i)] if i in sel else p[i] for i in range(len(setup.p))])
    u = ca.DM(run.controls(phase.orders))
    e, h = ca.DM(setup.e), setup.h
    x = ca.DM(setup.x0)
    if k_steps:
        chain = integ.step_sx.mapaccum("chain", k_steps)
        x = chain(x, u, p, e, h)[:, -1]
    theta = ca.MX.sym("theta")
    x_ev = integ.step_sx(x, u, p, e, theta * h)
    ev = phase.event
    speed = ca.hypot(x_ev[idx["u"]], x_ev[idx["v"]])
    g = (speed if ev.expr == "U" else x_ev[idx[ev.expr]]) - ev.level
    target = theta * h + k_steps * h if quantity == "t" else x_ev[idx[_EXPR[quantity]]]
    f = ca.Function("f", [q, theta], [g, target, ca.jacobian(g, q), ca.jacobian(g, theta),
                                      ca.jacobian(target, q), ca.jacobian(target, theta)])
    q0 = np.array([setup.p[i] for i in sel])
    g0, val, g_q, g_th, m_q, m_th = (np.asarray(v) for v in f(q0, theta0))
    dtheta = -g_q.ravel() / g_th.item()
    grad = m_q.ravel() + m_th.item() * dtheta
    return val.item(), grad
