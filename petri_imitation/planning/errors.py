"""The planning room's error: a PDDL file, a plan file or a planner that cannot be used, and why."""

from __future__ import annotations

from ..petrinet.errors import PetriNetError

__all__ = ["PlanningError"]


class PlanningError(PetriNetError, ValueError):
    """A domain, problem or plan cannot be read, grounded or solved; the message names where."""
