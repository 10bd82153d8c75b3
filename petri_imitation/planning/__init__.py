"""Plans as task nets: PDDL problems solved by unified-planning, PNPgen plan files, PNP plan nets.

See ``docs/planning.md``. The room sits above the net layers and the task layer; nothing below
imports it.
"""

from .errors import PlanningError

__all__ = ["PlanningError"]
