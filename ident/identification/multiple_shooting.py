"""The multiple-shooting transcription: the NLP of several trials sharing one ship's
parameters (shipident.shooting gives each trial's intervals and boundary quantities), with the
trials listed as forward fitted by single shooting inside it (`ForwardTrial`), and its
linearisation at a point: the residuals' and constraints' Jacobians, the constraints
re-solved at fixed parameters (`restore`) and the reduced Jacobian of the residuals with
respect to z (`reduced_jacobian`), which the covariance and the polish use.

Decision variables w: z (the whitened free parameters), then per trial its phase-duration
factors tau, its scaled node states and, where the trial has them, its approach speed,
revolutions and final speed factors; `kinds` names each entry.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import SolveError, UserError
from ..models.operation import RATE
from ..shooting import (
    M_SUB,
    TAU_MAX,
    TAU_MIN,
    approach_speed_free,
    boundary_function,
    interval_functions,
)
from .forward import APPROACH_ROW, ForwardTrial
from .problem import Problem


class ShootingNLP:
    """The NLP of a `Problem`: w, bounds lbw/ubw, constraints g = 0 (continuity, events,
    steady balances), whitened residuals r (data then prior rows), `model_values` (w -> the
    model's value of every data point). No solving: see shipident.identification.solvers."""

    def __init__(self, problem: Problem):
        self.problem = problem
        ship, shootings, data = problem.ship, problem.shootings, problem.data
        space = self.space = problem.space
        free = self.free = problem.free
        self.ship, self.shoots, self.data = ship, shootings, data
        self.forward_trials = list(problem.forward_trials)
        self.prior_weight = float(problem.prior_weight)
        approach_priors = problem.approach_priors
        nfree = len(free)
        self.mean, self.std = space.mean, space.std
        # the track length is a state only if a fitted quantity needs it
        track = problem.track
        self.phi, self.phi_jac = interval_functions(
            ship.rhs, [ship.params.names.index(n) for n in free], track=track)
        names = list(ship.state_names)
        iu = names.index("u")
        nx = len(names)
        nxa = self.nxa = nx + track
        z = ca.MX.sym("z", nfree)
        theta = ca.DM(self.mean) + ca.DM(self.std) * z
        # The graph is built with few, vectorised MX operations: each costs tens of
        # microseconds in Python, and the solver's set-up (its symbolic constraint Jacobian)
        # grows with the number of nodes.
        base = ca.DM(np.asarray(ship.params.values, dtype=float))
        p = ca.MX(base)
        p[[ship.params.names.index(n) for n in free]] = theta
        w_parts, lbw, ubw, kinds = [z], [], [], []
        lbw += space.z_lo.tolist()
        ubw += space.z_hi.tolist()
        kinds += ["z"] * nfree
        g, shots = [], []  # constraints other than continuity; the trials' intervals
        chains = []  # per trial: what `propagated` chains its intervals from
        idx = {n: k for k, n in enumerate(names)}
        n_idx = list(ship.control_names).index("n_cmd")
        models, layout = [], {}  # boundary quantities per trial; (trial, quantity) -> rows
        self.trial_vars = {}
        for ts in shootings:
            su, tid = ts.setup, ts.trial.id
            T0, N = np.asarray(ts.T0, dtype=float), np.asarray(ts.N, dtype=int)
            nph, K = len(T0), int(N.sum())
            tau = ca.MX.sym(f"tau_{tid}", nph)
            Xs = ca.MX.sym(f"X_{tid}", nxa, K)  # nodes 1..K, scaled
            x_scale = ts.x_scale[:nxa]
            X = Xs * x_scale[:, None]
            x_init = np.concatenate((su.x0, [0.0]))[:nxa]
            extra = []
            u0_var = n_var = uf_var = None
            x_first = ca.DM(x_init)
            approach = su.protocol.start == "approach"
            if approach and not ts.u0_fixed and not ts.n_free:
                u0_var = ca.MX.sym(f"u0_{tid}")
                x_first = ca.vertcat(ca.DM(x_init[:iu]), u0_var * su.U0, ca.DM(x_init[iu + 1:]))
                extra.append((u0_var, 0.05, 5.0, "u0"))
            if approach and ts.n_free:
                n_var = ca.MX.sym(f"n_{tid}")
                extra.append((n_var, 0.05, 10.0, "n"))
            phase = np.repeat(np.arange(nph), N)  # the phase of each interval
            ends = (np.cumsum(N) - 1).tolist()  # the last node of each phase
            Uc = np.asarray(ts.controls, dtype=float)[phase].T
            U = ca.DM(Uc) if n_var is None else ca.vertcat(
                ca.DM(Uc[:n_idx]), ca.repmat(n_var * su.n, 1, K), ca.DM(Uc[n_idx + 1:]))
            # the sub-step of each interval, T0_j tau_j / (N_j M_SUB), as one sparse product
            Hmap = ca.DM(ca.Sparsity.triplet(nph, K, phase.tolist(), list(range(K))),
                         (T0 / (N * M_SUB))[phase])
            H = ca.mtimes(tau.T, Hmap)
            # the intervals of all trials go through one mapped call (below)
            shots.append((ca.horzcat(x_first, X[:, :K - 1]), U, H, X,
                          np.repeat(np.asarray(su.e, dtype=float)[:, None], K, axis=1),
                          np.repeat(x_scale[:, None], K, axis=1)))
            if any(ph.event.of_final is not None for ph in su.protocol.phases):
                # the steady final speed of an acceleration follows the parameters: a variable
                # held by the surge balance of a straight run at that speed
                last = su.protocol.phases[-1].event
                U_final0 = last.level / last.of_final
                uf_var = ca.MX.sym(f"uf_{tid}")
                x_f = ca.vertcat(uf_var * U_final0, ca.DM(x_init[1:nx]))
                xd_f = ship.rhs(x_f, ca.DM(ts.controls[-1]), p, ca.DM(su.e))
                g.append(xd_f[iu] * ship.L / U_final0**2)
                extra.append((uf_var, 0.05, 5.0, "uf"))
            # events at the phase ends: a state at its level (one gather for all of them), or
            # the speed at a level, possibly a fraction of the final speed
            flat, level, scale = [], [], []
            for j, ph in enumerate(su.protocol.phases):
                ev = ph.event
                if ev.expr == "U":
                    xe = X[:, ends[j]]
                    val = ca.sqrt(xe[idx["u"]] ** 2 + xe[idx["v"]] ** 2)
                    lev = ev.level if ev.of_final is None else ev.of_final * uf_var * U_final0
                    if ev.of_end is not None:  # a fraction of the speed at the last end
                        xl = X[:, ends[-1]]
                        lev = ev.of_end * ca.sqrt(xl[idx["u"]] ** 2 + xl[idx["v"]] ** 2)
                    g.append((val - lev) / su.U0)
                elif ev.expr.startswith(RATE):  # an extremum: the state's rate is zero there
                    k = idx[ev.expr[len(RATE):]]
                    xd = ship.rhs(X[:nx, ends[j]], U[:, ends[j]], p, ca.DM(su.e))
                    g.append(xd[k] * ship.L / (su.U0 * x_scale[k]))
                else:
                    flat.append(ends[j] * nxa + idx[ev.expr])
                    level.append(ev.level)
                    scale.append(x_scale[idx[ev.expr]])
            if flat:
                g.append((X[flat] - ca.DM(level)) / ca.DM(scale))
            # steady approach: surge balance at the first node
            if u0_var is not None or n_var is not None:
                u_first = np.asarray(ts.controls[0], dtype=float).copy()
                u_first[0] = 0.0  # rudder amidships and zero rate of turn before the order
                if n_var is not None:
                    u_first = ca.vertcat(ca.DM(u_first[:n_idx]), n_var * su.n,
                                         ca.DM(u_first[n_idx + 1:]))
                xd = ship.rhs(x_first[:nx], u_first, p, ca.DM(su.e))
                g.append(xd[iu] * ship.L / su.U0**2)
            # decision variables of this trial
            chains.append((len(kinds) + nph, K, x_first, U, H, np.asarray(su.e, dtype=float),
                           x_scale))
            w_parts += [tau, ca.vec(Xs)]
            lbw += [TAU_MIN] * nph + [-np.inf] * (nxa * K)
            ubw += [TAU_MAX] * nph + [np.inf] * (nxa * K)
            kinds += ["tau"] * nph + ["x"] * (nxa * K)
            for var, lo_, hi_, kind in extra:
                w_parts.append(var)
                lbw.append(lo_)
                ubw.append(hi_)
                kinds.append(kind)
            bq, rows = boundary_function(ts.trial.spec, ts.side, ship.L, names, nph, track,
                                         [ph.event for ph in su.protocol.phases])
            U0 = (u0_var * su.U0) if u0_var is not None else su.U0
            start = sum(m.numel() for m in models)
            models.append(bq(X[:, ends], ca.cumsum(ca.DM(T0) * tau), U0))
            for q, k in rows.items():
                layout[tid, q] = [start + i for i in k] if isinstance(k, list) else start + k
            self.trial_vars[tid] = (tau, Xs, u0_var, n_var, uf_var)
        self.forwards = []  # the callbacks must outlive the graph that calls them
        forward_u0 = {}  # trial id -> its simulated approach speed (m/s), for its prior
        for t in self.forward_trials:
            pts = problem.points_of(t)
            rows = list(dict.fromkeys((d.quantity, d.index) for d in pts))
            if t.id in approach_priors and approach_speed_free(ship, t):
                rows.append((APPROACH_ROW, None))
            cb = ForwardTrial(f"forward_{len(self.forwards)}", ship, t, space, rows)
            self.forwards.append(cb)
            start = sum(m.numel() for m in models)
            out = cb(z)
            if rows[-1][0] == APPROACH_ROW:
                forward_u0[t.id] = out[len(rows) - 1]
            models.append(out)
            for k, (q, index) in enumerate(rows):
                if index:
                    lst = layout.setdefault((t.id, q), [])
                    lst.extend([None] * (index - len(lst)))
                    lst[index - 1] = start + k
                else:
                    layout[t.id, q] = start + k
        self.w = ca.vertcat(*w_parts)
        self._chains = [(off, K, e, sc) for off, K, _, _, _, e, sc in chains]
        self._chain_inputs = ca.Function("chain_inputs", [self.w], [theta] + [
            v for c in chains for v in c[2:5]])
        self._base = base
        self.kinds = np.array(kinds)
        self.lbw, self.ubw = np.array(lbw, dtype=float), np.array(ubw, dtype=float)
        g_other = ca.vertcat(*g) if g else ca.MX(0, 1)
        if shots:
            # continuity X_{k+1} = Phi(X_k) of every interval of every trial, scaled
            Xprev, U, H, X = (ca.horzcat(*[s[i] for s in shots]) for i in range(4))
            E, S = (ca.DM(np.hstack([s[i] for s in shots])) for i in (4, 5))
            args = (Xprev, U, theta, base, E, H)
            self.g = ca.vertcat(ca.vec((self.phi.map(U.size2())(*args) - X) / S), g_other)
            # the same constraints and their Jacobian from one pass of the interval Jacobians
            Y, J = self._continuity_jacobian(args, X, S)
            self.g_jac = ca.vertcat(ca.vec((Y - X) / S), g_other)
            self.jac_g = ca.vertcat(J, ca.jacobian(g_other, self.w))
        else:  # every trial by forward simulation: no constraints
            self.g = self.g_jac = g_other
            self.jac_g = ca.MX(0, self.w.numel())
        self.lbg = self.ubg = np.zeros(self.g.numel())
        sel = []
        for d in data:
            k = layout.get((d.trial, d.quantity))
            if k is None:  # e.g. a zero-pitch time of a stop whose ship has no CPP
                raise UserError(f"trial {d.trial}: {d.quantity} is not at a phase boundary of "
                                f"its manoeuvre for ship {ship.name!r}, so multiple shooting "
                                "cannot fit it")
            sel.append(k[d.index - 1] if isinstance(k, list) else k)
        model = ca.vertcat(*models)[sel] if data else ca.MX(0, 1)
        self.r_data = problem.data_residuals(model)
        prior_rows = [z]
        self.approach_priors = {}
        for tid, (mean_u, std_u) in approach_priors.items():
            if tid in forward_u0:
                prior_rows.append((forward_u0[tid] - mean_u) / std_u)
                self.approach_priors[tid] = (mean_u, std_u)
                continue
            var = self.trial_vars.get(tid, (None,) * 5)[2]
            if var is None:
                raise UserError(f"fit.priors u0:{tid}: trial {tid} has no free approach speed "
                                "(its u0 is given, or it is not fitted)")
            su = next(t.setup for t in shootings if t.trial.id == tid)
            prior_rows.append((var * su.U0 - mean_u) / std_u)
            self.approach_priors[tid] = (mean_u, std_u)
        self.r_prior = problem.prior_residuals(prior_rows)
        self.r = ca.vertcat(self.r_data, self.r_prior)
        self.z = z
        self.model_values = ca.Function("model", [self.w], [model])

    def _continuity_jacobian(self, args, X, S):
        """(Phi(args), the Jacobian of vec((Phi(args) - X) / S) with respect to w), assembled
        from the mapped interval Jacobians.

        CasADi's own Jacobian of a mapped call costs about 0.2 ms per interval to build
        (60-100 ms for the benchmark's 336 intervals, most of the solver's set-up). Here each
        interval's Jacobian block with respect to its state, controls and sub-step is read as
        one block of a block-diagonal matrix (the mapped outputs, side by side, have the
        nonzeros of that matrix in its order), the blocks with respect to the shared
        parameters are stacked, and the chain rule to w goes through the constant Jacobians
        of the interval inputs, all linear in w. tests/test_fit.py checks the result against
        CasADi's Jacobian."""
        K = int(S.size2())
        nxa = int(S.size1())
        Y, *blocks = self.phi_jac.map(K)(*args)
        diff = [0, 1, 2, 5]  # the blocks' inputs: x, u, q and h (p and e are constants)
        # the interval inputs and X are linear in w: their Jacobians are constants
        lin = [ca.vec(args[i]) for i in diff] + [ca.vec(X)]
        D = ca.evalf(ca.jacobian(ca.vertcat(*lin), self.w))
        rows = np.cumsum([0] + [v.numel() for v in lin]).tolist()
        dY = 0
        for n, i in enumerate(diff):
            b = self.phi_jac.sparsity_out(n + 1)
            r, c = (np.asarray(v) for v in b.get_triplet())
            k = np.repeat(np.arange(K), len(r))
            if i != 2:  # per interval: block diagonal
                sp_i = ca.Sparsity.triplet(nxa * K, b.size2() * K, (np.tile(r, K) + nxa * k)
                                           .tolist(), (np.tile(c, K) + b.size2() * k).tolist())
                d = ca.sparsity_cast(blocks[n], sp_i)
            else:  # shared by all intervals (the parameters): blocks stacked
                sp_i = ca.Sparsity.triplet(nxa * K, b.size2(), (np.tile(r, K) + nxa * k)
                                           .tolist(), np.tile(c, K).tolist())
                colind, nnz = np.asarray(b.colind()), b.nnz()
                perm = np.concatenate([(np.arange(K)[:, None] * nnz + np.arange(
                    colind[j], colind[j + 1])).ravel() for j in range(b.size2())])
                d = ca.sparsity_cast(blocks[n].nz[perm.tolist()], sp_i)
            dY = dY + ca.mtimes(d, D[rows[n]:rows[n + 1], :])
        return Y, ca.mtimes(ca.diag(1 / ca.vec(S)), dY - D[rows[-2]:, :])

    def initial_guess(self, z0: np.ndarray) -> np.ndarray:
        """The decision variables' start: z0, unit phase durations, the forward simulation's
        states at the nodes (`TrialShooting.guess`), unit speed and revolution factors."""
        parts, nxa = [np.asarray(z0, dtype=float)], self.nxa
        for ts in self.shoots:
            parts.append(np.ones(len(ts.T0)))
            parts.append((ts.guess[:nxa, 1:] / ts.x_scale[:nxa, None]).ravel(order="F"))
            tau, Xs, u0_var, n_var = self.trial_vars[ts.trial.id][:4]
            if u0_var is not None:
                parts.append([1.0])
            if n_var is not None:
                parts.append([1.0])
            if self.trial_vars[ts.trial.id][4] is not None:
                parts.append([1.0])
        return np.concatenate(parts)

    def propagated(self, w: np.ndarray) -> np.ndarray | None:
        """w with every trial's node states replaced by its intervals chained from its first
        state at w's parameters, phase durations and approach unknowns: the continuity
        constraints then hold to rounding (the events and steady balances need not). None
        where the chain gives non-finite states.

        A forward simulation on the transcription's own grid and integrator: the start of the
        constraints' Newton iteration where the plant's steep (smooth) switches make the
        continuity defects so nonlinear in the node states that Newton from the nodes stalls
        (`shipident.identification.condensed`)."""
        w = np.array(w, dtype=float)
        vals = [np.asarray(v, dtype=float) for v in self._chain_inputs(w)]
        theta, base = vals[0].ravel(), self._base
        for j, (off, K, e, sc) in enumerate(self._chains):
            x, U, H = vals[1 + 3 * j].ravel(), vals[2 + 3 * j], vals[3 + 3 * j].ravel()
            nodes = np.empty((len(sc), K))
            for k in range(K):
                x = np.asarray(self.phi(x, U[:, k], theta, base, e, H[k]), dtype=float).ravel()
                if not np.all(np.isfinite(x)):
                    return None
                nodes[:, k] = x
            w[off:off + nodes.size] = (nodes / sc[:, None]).ravel(order="F")
        return w

    def restore(self, w: np.ndarray, tol: float = 1e-10, max_it: int = 20):
        """(w with every variable but z re-solved from the constraints by a damped Newton
        method, (c, J_c) there), or None if that fails. The bounds of the phase durations and
        approach speeds are the transcription's safeguards, not physics: only positive
        durations are required."""
        iy = np.flatnonzero(self.kinds != "z")
        w = w.copy()
        c, Jc = self.g_function()(w, [])
        c = np.asarray(c).ravel()
        for _ in range(max_it):
            if not np.all(np.isfinite(c)):
                return None
            norm = np.abs(c).max() if c.size else 0.0
            if norm < tol:
                return (w, (c, Jc)) if np.all(w[self.kinds == "tau"] > 0) else None
            try:
                lu = spla.splu(sparse_csc(Jc)[:, iy].tocsc())
            except RuntimeError:
                return None
            dy = lu.solve(c)
            a = 1.0
            while a > 1e-3:
                w2 = w.copy()
                w2[iy] -= a * dy
                c2, Jc2 = self.g_function()(w2, [])
                c2 = np.asarray(c2).ravel()
                if np.all(np.isfinite(c2)) and np.abs(c2).max() < norm:
                    break
                a *= 0.5
            else:
                return None
            w, c, Jc = w2, c2, Jc2
        return None

    # -- linearisation at a point ------------------------------------------------------------
    def gauss_newton_hessian(self) -> ca.Function:
        """The Gauss-Newton Hessian of the Lagrangian, 2 lam_f J_r^T J_r: the curvature of the
        residuals and of the constraints is dropped (CasADi's sysid example does the same).
        For the small residuals of a good fit it converges about as fast as the exact
        Hessian at a fraction of its cost per iteration."""
        x = self.w
        lam_f = ca.MX.sym("lam_f")
        lam_g = ca.MX.sym("lam_g", self.g.numel())
        p = ca.MX.sym("p", 0)
        Jr = self.r_function()(x)[1]
        H = 2 * lam_f * ca.mtimes(Jr.T, Jr)
        return ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [ca.triu(H)],
                           ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])

    def r_function(self) -> ca.Function:
        """Function w -> (r, J_r), built once."""
        if getattr(self, "_jr", None) is None:
            self._jr = ca.Function("jac_r", [self.w], [self.r, ca.jacobian(self.r, self.w)])
        return self._jr

    def g_function(self) -> ca.Function:
        """The solver's Function (w, []) -> (g, J_g), built once (also for the covariance)."""
        if getattr(self, "_jg", None) is None:
            self._jg = ca.Function("nlp_jac_g", [self.w, ca.MX.sym("p", 0)],
                                   [self.g_jac, self.jac_g], ["x", "p"], ["g", "jac_g_x"])
        return self._jg

    def jacobians(self, w: np.ndarray, cg=None) -> tuple:
        """(r, J_r, c, J_c) at w as numpy / scipy.sparse; `cg`, (c, J_c) already evaluated
        at w, saves evaluating them again."""
        r, Jr = self.r_function()(w)
        c, Jc = self.g_function()(w, []) if cg is None else cg
        return (np.asarray(r).ravel(), sparse_csc(Jr), np.asarray(c).ravel(), sparse_csc(Jc))

    def reduced_jacobian(self, w: np.ndarray, fixed_z=(), cg=None) -> tuple:
        """Whitened residuals and their total derivative with respect to z (the constraints
        eliminating every other variable), z entries in `fixed_z` held (`cg` as for
        `jacobians`)."""
        r, Jr, c, Jc = self.jacobians(w, cg)
        iz = np.flatnonzero(self.kinds == "z")
        iy = np.flatnonzero(self.kinds != "z")
        Gy = Jc[:, iy].tocsc()
        Gz = Jc[:, iz].toarray()
        if Gy.shape[0] != Gy.shape[1]:
            raise SolveError(f"internal: constraint Jacobian is {Gy.shape}, not square")
        try:
            lu = spla.splu(Gy)
        except RuntimeError:
            # some variable no constraint determines (e.g. revolutions that no control reads):
            # the covariance is undefined, and saying so beats a traceback
            raise SolveError("the constraints do not determine every state and phase variable "
                             "at the solution (singular constraint Jacobian), so the fit has "
                             "no covariance") from None
        S = -lu.solve(Gz)  # dy/dz
        J = Jr[:, iz].toarray() + Jr[:, iy] @ S
        keep = [k for k in range(len(iz)) if k not in set(fixed_z)]
        return r, J[:, keep], keep


def sparse_csc(M) -> sp.csc_matrix:
    """A CasADi DM as a scipy CSC matrix (the same compressed-column layout)."""
    M = ca.DM(M)
    s = M.sparsity()
    return sp.csc_matrix((np.asarray(M.nonzeros()), np.asarray(s.row()), np.asarray(s.colind())),
                         shape=M.shape)
