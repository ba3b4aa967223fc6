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
        "ipopt" or "least_squares".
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
    notes: list = field(default_factory=list, compare=False)

    def to_dict(self) -> dict:
        """The fit.json `solver` record (without `success`, which the FitResult adds)."""
        out = {"method": self.method}
        if self.algorithm is not None:
            out["algorithm"] = self.algorithm
        out.update(status=self.status, ipopt_success=self.success, iterations=self.iterations)
        if self.evaluations is not None:
            out["evaluations"] = self.evaluations
        out.update(wall_s=self.wall_s, objective=self.objective, converged=self.converged)
        if self.polish is not None:
            out["polish"] = self.polish
        return out

    @classmethod
    def from_dict(cls, d: Mapping) -> SolverReport:
        """The report of a fit.json `solver` record."""
        return cls(method=d.get("method", ""), status=d.get("status", ""),
                   success=bool(d.get("ipopt_success", False)),
                   iterations=int(d.get("iterations", 0)), wall_s=float(d.get("wall_s", 0.0)),
                   objective=float(d.get("objective", float("nan"))),
                   converged=bool(d.get("converged", d.get("ipopt_success", False))),
                   algorithm=d.get("algorithm"), evaluations=d.get("evaluations"),
                   polish=d.get("polish"))
