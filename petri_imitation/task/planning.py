"""The one planner: a shortest sequence of the robot's actions from a marking to the goal.

Failure-outcome transitions (``meta["kind"] == "failure_outcome"``, e.g. the thesis's
``t3fail``) describe what the world may do, not actions the robot can take: they make error
markings reachable, but plans never use them. Among the shortest plans, one that does a
learned correction (``meta["kind"] == "correction"``) first is preferred: an error is put
right, as the person showed, before the task goes on.
"""

from __future__ import annotations

from ..analysis import all_shortest_firing_sequences
from ..petrinet.marking import Marking
from ..petrinet.net import MarkingLike, PetriNet

__all__ = ["CORRECTION", "FAILURE_OUTCOME", "is_failure_outcome", "plan_to_goal", "planning_net"]

FAILURE_OUTCOME = "failure_outcome"
CORRECTION = "correction"


def is_failure_outcome(net: PetriNet, transition: str) -> bool:
    """True for transitions that stand for a failing outcome of an action, not for an action."""
    return net.transition(transition).meta.get("kind") == FAILURE_OUTCOME


def planning_net(net: PetriNet) -> PetriNet:
    """A copy of ``net`` without its failure-outcome transitions: the actions the robot can plan with."""
    plan = net.copy()
    for t in net.transition_ids:
        if is_failure_outcome(net, t):
            plan.remove_transition(t)
    return plan


def plan_to_goal(net: PetriNet, start: MarkingLike, goal: Marking, *, max_states: int = 100_000,
                 max_seconds: float | None = 10.0) -> list[str] | None:
    """A shortest sequence of actions from ``start`` to ``goal`` that does learned corrections first.

    Among the shortest firing sequences of :func:`planning_net` (up to 200 of them), the one
    whose first correction comes earliest. None when the goal cannot be reached.

    >>> from petri_imitation.petrinet.examples import thesis_example_net
    >>> net = thesis_example_net()
    >>> plan_to_goal(net, net.initial_marking, net.marking({"p5": 1}))
    ['t1', 't2', 't3']
    """
    plan = planning_net(net)
    found = all_shortest_firing_sequences(plan, goal, net.marking(start), max_states=max_states,
                                          max_seconds=max_seconds, max_sequences=200)
    if not found.reachable:
        return None
    corrections = {t for t in plan.transition_ids if plan.transition(t).meta.get("kind") == CORRECTION}

    def first_correction(seq: list[str]) -> int:
        return next((i for i, t in enumerate(seq) if t in corrections), len(seq))

    candidates: list[list[str]] = [list(seq) for seq in found.sequences] or [list(found.sequence or [])]
    return min(candidates, key=first_correction)
