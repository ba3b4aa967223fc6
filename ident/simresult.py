"""The result of a simulated manoeuvre (`shipident.simulation.simulate`): its metrics, events and
notes, the trajectory as columns (a DataFrame made only when asked), the contract's JSON record
and the figure."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import pandas as pd

from .conditions import Conditions, conditions_to_json
from .manoeuvres import Manoeuvre
from .plots import plot_simulation

if TYPE_CHECKING:  # annotations only: matplotlib is imported where a figure is drawn
    from matplotlib.figure import Figure

#: units of the trajectory's columns (SimulationResult.to_pandas)
COLUMN_UNITS = {"t": "s", "u": "m/s", "v": "m/s", "r": "rad/s", "x0": "m", "y0": "m",
                "psi": "rad", "delta": "rad", "U": "m/s", "event": "", "phase": ""}


@dataclass
class SimulationResult:
    """A simulated manoeuvre. `metrics` is keyed by registry names (registry units);
    `trajectory` (a DataFrame, made on first use from `columns`, a dict of arrays) has one row
    per step plus one per event; `events` lists (name, t, phase)."""

    ship: str
    case: int | None
    spec: Manoeuvre
    conditions: Conditions
    steady_approach: bool
    L: float
    u0: float
    rps: float
    metrics: dict
    columns: dict
    events: list
    notes: list = field(default_factory=list)
    operation: object = None

    @property
    def trajectory(self):
        if getattr(self, "_frame", None) is None:
            self._frame = pd.DataFrame(self.columns)
        return self._frame

    def __iter__(self):  # unpacks like a tuple: metrics, trajectory = simulate(...)
        return iter((self.metrics, self.trajectory))

    def to_json(self) -> dict:
        """The contract's `shipident simulate --json` record.

        Returns
        -------
        dict
            ship, case, manoeuvre, conditions, steady_approach, L_m (m), u0_m_s (m/s), rps
            (1/s), metrics (registry names and units), events (name, t_s, phase), notes.
        """
        return {"ship": self.ship, "case": self.case, "manoeuvre": self.spec.text,
                "conditions": conditions_to_json(self.conditions),
                "steady_approach": self.steady_approach, "L_m": self.L,
                "u0_m_s": self.u0, "rps": self.rps, "metrics": self.metrics,
                "events": [{"name": n, "t_s": t, "phase": ph} for n, t, ph in self.events],
                "notes": self.notes}

    def to_pandas(self) -> pd.DataFrame:
        """The trajectory as a DataFrame.

        Returns
        -------
        pandas.DataFrame
            One row per step plus one per event; the unit of each column is in
            ``frame.attrs["units"]`` (SI: m, s, rad, m/s, rad/s; plant states as their models
            define them).
        """
        frame = self.trajectory.copy()
        frame.attrs["units"] = {c: COLUMN_UNITS.get(c, "") for c in frame.columns}
        return frame

    def plot(self, path: str | os.PathLike | None = None) -> Figure:
        """Track and time histories; saved to `path` (PNG) if given.

        Parameters
        ----------
        path : str, optional
            Where to save the figure (PNG).

        Returns
        -------
        matplotlib.figure.Figure
        """
        return plot_simulation(self, path)
