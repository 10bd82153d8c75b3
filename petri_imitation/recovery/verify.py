"""Verified insertion: is an extended task net safe to use in place of the old one?

The five checks (``bounded_safe``, ``language``, ``goal_reachable``, ``no_new_deadlocks``,
``semiflows``) live in :mod:`petri_imitation.verification`, shared with the execution rules
of plans; this module applies them to a learned recovery subnet, where the goal must be
reached by the robot's actions (failure-outcome transitions excluded), from the error
marking and from every new state paired with an old state from which it could be reached
before, and no marking may leave the robot with nothing to do besides the goal and markings
already dead in the old net. A failed check names a witness and, where a run shows it, a
witness firing sequence (``Check.sequence``).

The new net must keep every place and transition of the old one (ids equal); new places
start empty.
"""

from __future__ import annotations

from ..petrinet.marking import Marking
from ..petrinet.net import PetriNet
from ..verification import CHECKS, Check, VerificationError, VerificationReport
from ..verification import verify_extension as _verify
from .errors import RecoveryError
from .known import is_failure_outcome

__all__ = ["Check", "VerificationReport", "verify_extension", "CHECKS"]


def verify_extension(
    old: PetriNet,
    new: PetriNet,
    goal: Marking,
    error: Marking | None = None,
    *,
    max_states: int = 100_000,
    max_seconds: float | None = 30.0,
) -> VerificationReport:
    """Check that ``new`` may replace ``old`` (see the module docstring for the five checks).

    Parameters
    ----------
    old, new : PetriNet
        The net in use and the extended net.
    goal : Marking
        The goal marking, of the old net (new places empty at the goal).
    error : Marking, optional
        The error marking of the new net the extension recovers from.
    max_states, max_seconds : limits of each exploration; a check that hits one is undecided.
    """
    try:
        return _verify(old, new, goal, error, max_states=max_states, max_seconds=max_seconds,
                       uncontrollable=is_failure_outcome, goal_from="paired")
    except VerificationError as exc:
        raise RecoveryError(str(exc)) from None
