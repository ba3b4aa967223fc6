"""What every solver returns besides the solution: a `SolverReport`, which converts to the
`solver` record of fit.json (`to_dict`) and back (`from_dict`)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field


@dataclass
class SolverReport:
    """The outcome of a solve.

    Attributes
    ----------
    method : str
        The solver: "gauss_newton", "ipopt" or "least_squares" (fit.json: `solver.solver`).
    status : str
        The solver's status ("Solve_Succeeded", "Converged_By_Reduced_Newton_Polish", ...).
    success : bool
        The solver's own verdict (fit.json: ipopt_success; always False for least squares,
        whose convergence the polish decides).
    iterations : int
        Iterations (least squares: Jacobian evaluations), summed over the attempts.
    wall_s : float
        Wall time of the solve (and polish), s.
    objective : float
        The objective at the solution (chi-square units).
    converged : bool
        Whether the fit converged (by the solver, or by the polish after it).
    algorithm : str, optional
        The least-squares algorithm ("dogbox", "trf").
    evaluations : int, optional
        Residual evaluations (least squares).
    polish : dict, optional
        The reduced-space Newton polish's record, where it ran.
    gauss_newton : dict, optional
        The condensed Gauss-Newton solver's record (trust radii, models, rejected steps,
        re-grids, failed evaluations counted by kind), where it ran.
    ipopt : dict, optional
        IPOPT's record (`failed_evaluations`: the trial points whose functions were not
        finite, counted by output), where it ran.
    fallback : str, optional
        Why the condensed Gauss-Newton solver gave way to IPOPT (the constraints could not
        be solved at the start); None when it did not.
    transcription : str, optional
        fit.json's `solver.method`: "multiple_shooting", "forward" or "mixed".
    forward_trials : list of str
        With "mixed": the trials fitted by forward simulation.
    notes : list of str
        What the fit should tell its reader about the solve (not part of the record).
    """

    method: str
    status: str
    success: bool
    iterations: int
    wall_s: float
    objective: float
    converged: bool
    algorithm: str | None = None
    evaluations: int | None = None
    polish: dict | None = None
    gauss_newton: dict | None = None
    ipopt: dict | None = None
    fallback: str | None = None
    transcription: str | None = None
    forward_trials: list = field(default_factory=list)
    notes: list = field(default_factory=list, compare=False)

    def to_dict(self) -> dict:
        """The fit.json `solver` record (without `success`, which the FitResult adds)."""
        out = {"method": self.transcription or self.method, "solver": self.method}
        if self.transcription == "mixed":
            out["forward_trials"] = list(self.forward_trials)
        if self.algorithm is not None:
            out["algorithm"] = self.algorithm
        out.update(status=self.status, ipopt_success=self.success, iterations=self.iterations)
        if self.evaluations is not None:
            out["evaluations"] = self.evaluations
        out.update(wall_s=self.wall_s, objective=self.objective, converged=self.converged)
        if self.polish is not None:
            out["polish"] = self.polish
        if self.gauss_newton is not None:
            out["gauss_newton"] = self.gauss_newton
        if self.ipopt is not None:
            out["ipopt"] = self.ipopt
        if self.fallback is not None:
            out["fallback"] = self.fallback
        return out

    @classmethod
    def from_dict(cls, d: Mapping) -> SolverReport:
        """The report of a fit.json `solver` record."""
        # records before `solver.solver` named the solver in `method`
        solver = d.get("solver", d.get("method", ""))
        return cls(method=solver, status=d.get("status", ""),
                   success=bool(d.get("ipopt_success", False)),
                   iterations=int(d.get("iterations", 0)), wall_s=float(d.get("wall_s", 0.0)),
                   objective=float(d.get("objective", float("nan"))),
                   converged=bool(d.get("converged", d.get("ipopt_success", False))),
                   algorithm=d.get("algorithm"), evaluations=d.get("evaluations"),
                   polish=d.get("polish"), gauss_newton=d.get("gauss_newton"),
                ipopt=d.get("ipopt"), fallback=d.get("fallback"),
                   transcription=d.get("method") if "solver" in d else None,
                   forward_trials=list(d.get("forward_trials") or []))
