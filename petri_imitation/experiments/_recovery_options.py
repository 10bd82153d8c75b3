"""Options shared by the thesis's recovery experiments (``recovery``, ``recovery-known``, ``recovery-unknown``)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .base import ExperimentError, Option

__all__ = ["THESIS_RECOVERY_OPTIONS", "WORLD_PERCEPTION", "check_world_options"]

#: The one perception each world has: the physical world is known through the camera only; the symbolic
#: world hands the robot its true states as symbols.
WORLD_PERCEPTION: dict[str, str] = {"physics": "vision", "symbolic": "symbolic"}

#: world, hand and perception: where the 3-block task runs and how the robot sees it
THESIS_RECOVERY_OPTIONS: tuple[Option, ...] = (
    Option("world", str, "physics", "physics (pymunk block world seen through the camera) or symbolic (the fast "
           "mode: true states as symbols, faults set outcomes)", choices=("physics", "symbolic")),
    Option("hand", bool, False, "carry with the plain hand instead of the NAO arms (faster)"),
    Option("perception", str, None, "vision: the camera (the SOM learned from 2 watched demonstrations, "
           "learning on), the only way the robot knows the physical world; symbolic: the symbolic world's true "
           "states (default: the world's own)", choices=tuple(WORLD_PERCEPTION.values())),
)


def check_world_options(values: Mapping[str, Any]) -> None:
    """Refuse a ``--perception`` the chosen ``--world`` does not have, and ``--hand`` in the symbolic world,
    which has no arm (ExperimentError naming both options)."""
    world, perception = values.get("world"), values.get("perception")
    if world == "symbolic" and values.get("hand"):
        raise ExperimentError("--hand does not go with --world symbolic, where faults set the outcomes and no arm "
                              "carries: drop --hand or use --world physics")
    own = WORLD_PERCEPTION.get(str(world))
    if perception is not None and own is not None and perception != own:
        fits = [w for w, p in WORLD_PERCEPTION.items() if p == perception]
        raise ExperimentError(f"--perception {perception} does not go with --world {world}, whose only perception is "
                              f"{own}: drop --perception or use --world {' or '.join(fits)}")
