"""IPOPT on the multiple-shooting NLP, with the hand-assembled constraint Jacobian and a
Gauss-Newton Hessian of the Lagrangian; options as `IpoptOptions`.

A trial point where the NLP's functions are not finite (a simulation that diverged) is an
evaluation error to IPOPT, which cuts its step back. CasADi warns of each such evaluation on
stderr ("NaN detected for output g"); during the solve those warnings are counted instead
(`EvalWarnings`) and summarised in the report, as the condensed solver counts its failed
evaluations: counted and summarised, never streamed.
"""

from __future__ import annotations

import contextlib
import re
import sys
import threading
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ... import progress
from ...errors import UserError
from ..condensed import Failures
from ..multiple_shooting import ShootingNLP
from .report import SolverReport


@dataclass
class IpoptOptions:
    """IPOPT's options for a fit.

    Attributes
    ----------
    max_iter : int
        Iteration limit.
    tol, acceptable_tol : float
        IPOPT's convergence tolerances (scaled NLP error).
    gauss_newton : bool
        The Gauss-Newton Hessian of the Lagrangian instead of the exact one.
    extra : dict
        Further nlpsol options (benchmarks, experiments), applied last.
    """

    max_iter: int = 300
    tol: float = 1e-10
    acceptable_tol: float = 1e-7
    gauss_newton: bool = True
    extra: dict = field(default_factory=dict)

    def validate(self) -> IpoptOptions:
        """UserError unless the options make sense; self."""
        if not isinstance(self.max_iter, int) or self.max_iter < 0:
            raise UserError(f"ipopt max_iter must be a non-negative integer, got {self.max_iter!r}")
        for name in ("tol", "acceptable_tol"):
            if not getattr(self, name) > 0:
                raise UserError(f"ipopt {name} must be positive, got {getattr(self, name)!r}")
        if not isinstance(self.extra, dict):
            raise UserError("ipopt extra options must be a dict of nlpsol options")
        return self


#: The options a fit uses when it is given none.
DEFAULTS = IpoptOptions()


class Progress(ca.Callback):
    """IPOPT's iterations and objective, as updates of the progress reporter
    (`shipident.progress`)."""

    def __init__(self, nx, ng, np_, quiet):
        ca.Callback.__init__(self)
        self.nx, self.ng, self.np_, self.quiet, self.iter = nx, ng, np_, quiet, 0
        self.construct("progress", {})

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "ret"

    def get_sparsity_in(self, i):
        n = ca.nlpsol_out(i)
        if n in ("f",):
            return ca.Sparsity.scalar()
        if n in ("x", "lam_x"):
            return ca.Sparsity.dense(self.nx)
        if n in ("g", "lam_g"):
            return ca.Sparsity.dense(self.ng)
        return ca.Sparsity.dense(self.np_) if n == "lam_p" else ca.Sparsity(0, 0)

    def eval(self, arg):
        self.iter += 1
        if not self.quiet:
            f = float(arg[ca.nlpsol_out().index("f")])
            progress.current().update(f"ipopt iteration {self.iter}, objective {f:.6g}")
        return [0]


#: CasADi's warning of an evaluation that was not finite (its output named in group 1)
_NAN_WARNING = re.compile(r'WARNING\("[^"]*NaN detected for output (\w+)')


class EvalWarnings:
    """sys.stderr during a solve: CasADi's warnings of non-finite evaluations counted in
    `failures`, everything else passed on to `stream` as it comes.

    CasADi writes each warning in pieces ("CasADi - ", the date, ..., "]\n") through
    Python's sys.stderr: from a piece that starts a CasADi line to its newline the pieces
    are held, then the whole line is counted or passed on. Only the solving thread's writes
    are held (another thread's, a progress line, go straight through).
    """

    def __init__(self, stream, failures: Failures):
        self.stream, self.failures = stream, failures
        self._held = ""
        self._thread = threading.get_ident()

    def write(self, text: str) -> int:
        if threading.get_ident() != self._thread or not (
                self._held or text.startswith("CasADi - ")):
            return self.stream.write(text)
        self._held += text
        while "\n" in self._held:
            line, _, self._held = self._held.partition("\n")
            m = _NAN_WARNING.search(line)
            if m:
                self.failures.add(f"non-finite values (NaN) of {m.group(1)}")
            else:
                self.stream.write(line + "\n")
        return len(text)

    def close_held(self) -> None:
        """Pass on a held piece without its newline (CasADi's, cut short)."""
        if self._held:
            self.stream.write(self._held)
            self._held = ""

    def flush(self) -> None:
        self.stream.flush()

    def __getattr__(self, name):  # isatty, fileno, encoding: the stream's
        return getattr(self.stream, name)


@contextlib.contextmanager
def counted_eval_warnings(failures: Failures):
    """Within the block, CasADi's NaN warnings are counted in `failures`, not written."""
    stream = sys.stderr
    sys.stderr = counting = EvalWarnings(stream, failures)
    try:
        yield counting
    finally:
        counting.close_held()
        sys.stderr = stream


def solve_ipopt(nlp: ShootingNLP, w0: np.ndarray, options: IpoptOptions | None = None,
                quiet: bool = False) -> tuple[np.ndarray, SolverReport]:
    """Minimise |r|^2 subject to g = 0 and the bounds from w0.

    Returns
    -------
    w : ndarray
        IPOPT's last point.
    report : SolverReport
        converged is IPOPT's own success; `ipopt` records the evaluations that were not
        finite (`failed_evaluations`, by output), and a note summarises them.
    """
    opt = (options or DEFAULTS).validate()
    f = ca.sumsqr(nlp.r)
    problem = {"x": nlp.w, "f": f, "g": nlp.g}
    cb = Progress(nlp.w.numel(), nlp.g.numel(), 0, quiet)
    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
            "ipopt.max_iter": opt.max_iter, "ipopt.tol": opt.tol,
            "ipopt.acceptable_tol": opt.acceptable_tol, "iteration_callback": cb}
    opts["jac_g"] = nlp.g_function()
    if opt.gauss_newton:
        opts["hess_lag"] = nlp.gauss_newton_hessian()
    opts.update(opt.extra)
    solver = ca.nlpsol("fit", "ipopt", problem, opts)
    t0 = time.perf_counter()
    failures = Failures(consequence="IPOPT cut its step back")
    with counted_eval_warnings(failures):
        sol = solver(x0=w0, lbx=nlp.lbw, ubx=nlp.ubw, lbg=nlp.lbg, ubg=nlp.ubg)
    wall = time.perf_counter() - t0
    st = solver.stats()
    summary = failures.summary()
    return np.asarray(sol["x"]).ravel(), SolverReport(
        method="ipopt", status=st.get("return_status"), success=bool(st.get("success")),
        iterations=int(st.get("iter_count", cb.iter)), wall_s=wall,
        objective=float(sol["f"]), converged=bool(st.get("success")),
        ipopt={"failed_evaluations": dict(failures.counts)},
        notes=[f"IPOPT: {summary}"] if summary else [])
