"""The crash stop, `crashstop` (IMO MSC/Circ.1053): full astern from a steady approach, as the
ship's operation orders it (`ship.operation.stop_phases`), until the forward speed is zero."""

from dataclasses import dataclass

from .stop import Stopping

__all__ = ["CrashStop"]


@dataclass(frozen=True)
class CrashStop(Stopping):
    """`crashstop`: no arguments; the ship's operation decides what full astern is."""

    kind = "crashstop"
