"""Options shared by the thesis's recovery experiments (``recovery-known``, ``recovery-unknown``)."""

from __future__ import annotations

from .base import Option

__all__ = ["THESIS_RECOVERY_OPTIONS"]

#: world, hand and perception: where the 3-block task runs and how the robot sees it
THESIS_RECOVERY_OPTIONS: tuple[Option, ...] = (
    Option("world", str, "physics", "physics (pymunk block world seen through the camera) or symbolic (the fast "
           "mode: true states as symbols, faults set outcomes)", choices=("physics", "symbolic")),
    Option("hand", bool, False, "carry with the plain hand instead of the NAO arms (faster)"),
    Option("perception", str, "vision", "vision: the camera (the SOM learned from 2 watched demonstrations, "
           "learning on); the only way the robot knows the physical world", choices=("vision",)),
)
