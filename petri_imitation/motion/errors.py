"""The motion layer's errors: one class, raised with a message that names the input and the problem."""

from __future__ import annotations

from ..learners import NotFittedError
from ..petrinet.errors import PetriNetError

__all__ = ["MotionError", "NotFittedError"]


class MotionError(PetriNetError, ValueError):
    """Bad input to a motion learner or reader (shape, values, file contents); the message says where."""
