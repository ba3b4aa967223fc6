"""The spiral test, `spiral`: not implemented yet (its protocol raises UserError and its
metrics are empty); the reverse spiral's r'(delta) curve will be defined with its own
protocol."""

from dataclasses import dataclass

from .base import Manoeuvre

__all__ = ["Spiral"]


@dataclass(frozen=True)
class Spiral(Manoeuvre):
    """`spiral`: no arguments."""

    kind = "spiral"
    produces = ("yaw_rate_nd", "drift_angle_deg")
