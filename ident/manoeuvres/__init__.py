"""Manoeuvres, one object each: a parsed spec (`parse_spec`) is a `Manoeuvre` of its kind,
which knows its phase chain (`protocol`), its metrics (`metrics`), the registry quantities it
produces and those the multiple-shooting fit can express at its phase boundaries
(`boundary_quantities`).

Layer: imports only `shipident.models`, errors, units and the metric registry.
"""

from .accel import ACCEL_FINAL_FRACTION, Accel
from .base import DEG, Manoeuvre, Phase, Protocol
from .crashstop import CrashStop
from .geometry import (
    SPEED_FRACTION,
    crossing_time,
    fit_circle,
    pitch_columns,
    track_length,
    value_at,
)
from .kinds import KINDS, compute_metrics, parse_spec, register
from .spiral import Spiral
from .stop import STOP_ORDERS, Stop, Stopping
from .straightrun import StraightRun
from .turn import Turn, geometric_turning_radius
from .williamson import Williamson
from .zigzag import ZigZag

__all__ = ["Manoeuvre", "Phase", "Protocol", "KINDS", "register", "parse_spec",
           "compute_metrics", "DEG", "Turn", "ZigZag", "CrashStop", "Stop", "Stopping",
           "StraightRun", "Accel", "Williamson", "Spiral", "STOP_ORDERS", "SPEED_FRACTION",
           "ACCEL_FINAL_FRACTION", "crossing_time", "value_at", "track_length", "fit_circle",
           "pitch_columns", "geometric_turning_radius"]
