"""The rules room's error: a rule file or a rule that cannot be applied, and why."""

from __future__ import annotations

from ..petrinet.errors import PetriNetError

__all__ = ["RuleError"]


class RuleError(PetriNetError, ValueError):
    """A rule cannot be read or applied to the plan; the message names the file, line or action."""
