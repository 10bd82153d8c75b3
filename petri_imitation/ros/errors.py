"""The ROS room's error: ROS 2 absent, a server that does not answer, a message that does not fit."""

from __future__ import annotations

from ..petrinet.errors import PetriNetError

__all__ = ["RosError"]


class RosError(PetriNetError, RuntimeError):
    """ROS 2 cannot be used as asked; the message names the action, topic or field."""
