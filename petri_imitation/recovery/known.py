"""Unexpected but known states: find the observed marking in the net, plan from it to the goal, name the recovery.

A marking is *known* when it is a state of the reachability graph of the net as it stands
(explored from the initial marking each time it is asked, since the net may have grown)
and the goal can be reached from it. The robot then plans a shortest firing sequence to
the goal and goes on. Failure-outcome transitions (``meta["kind"] == "failure_outcome"``,
e.g. the thesis's ``t3fail``) describe what the world may do, not actions the robot can
take: they make error markings reachable, but plans never use them.

The kind of recovery is defined against the *nominal run* ``m_0 .. m_k`` (the markings
the robot's plan went through, start to goal) when the action fired at step ``i`` (from
``m_i``, expecting ``m_{i+1}``) produced the observed marking ``m``:

- ``nominal``: ``m == m_{i+1}`` (no error);
- ``input_conditioning``: ``m == m_i`` (the action left things as they were: the same
  state again, its input conditions hold, retry);
- ``forward``: ``m == m_j`` with ``j > i + 1`` (a later state of the run: skip steps, e.g.
  a person helped);
- ``backward``: ``m == m_j`` with ``j < i`` (an earlier state of the run: redo steps);
- ``alternate_path``: ``m`` is not on the run but is known (a new plan from it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..analysis import reachability_graph
from ..petrinet.marking import Marking
from ..petrinet.net import PetriNet
from ..task.planning import FAILURE_OUTCOME, is_failure_outcome, plan_to_goal, planning_net

__all__ = [
    "FAILURE_OUTCOME", "KnownRecovery", "RECOVERY_KINDS", "classify_recovery", "is_failure_outcome",
    "plan_to_goal", "planning_net", "recover_known",
]

RECOVERY_KINDS = ("nominal", "input_conditioning", "forward", "backward", "alternate_path")


def classify_recovery(nominal: Sequence[Marking], step: int, observed: Marking) -> str:
    """The recovery kind of ``observed`` after the action of step ``step`` of the nominal run (module docstring)."""
    tokens = [tuple(m.tokens) for m in nominal]
    seen = tuple(observed.tokens)
    if step + 1 < len(tokens) and seen == tokens[step + 1]:
        return "nominal"
    if seen == tokens[step]:
        return "input_conditioning"
    if seen in tokens[step + 2:]:
        return "forward"
    if seen in tokens[:step]:
        return "backward"
    return "alternate_path"


@dataclass(frozen=True)
class KnownRecovery:
    """Answer for one observed marking.

    ``known``: a reachable marking of the net from which the goal can be reached;
    ``kind``: one of :data:`RECOVERY_KINDS` (None when not known); ``plan``: a shortest
    firing sequence from the observed marking to the goal (None when not known);
    ``reason``: why the marking is not known; ``states``: markings in the reachability graph.
    """

    known: bool
    kind: str | None
    plan: list[str] | None
    reason: str = ""
    states: int = 0

    def to_dict(self) -> dict:
        return {"known": self.known, "kind": self.kind, "plan": self.plan, "reason": self.reason,
                "states": self.states}


def recover_known(
    net: PetriNet,
    observed: Marking,
    goal: Marking,
    *,
    nominal: Sequence[Marking] = (),
    step: int = 0,
    max_states: int = 100_000,
    max_seconds: float | None = 10.0,
) -> KnownRecovery:
    """Is ``observed`` a known marking of ``net``, and how does the robot get from it to ``goal``?

    The reachability graph is explored from the net's initial marking on every call.
    ``nominal`` and ``step`` (see the module docstring) name the kind of recovery; without
    ``nominal`` a known marking is an ``alternate_path``.
    """
    graph = reachability_graph(net, max_states=max_states, max_seconds=max_seconds)
    if graph.index_of(observed) is None:
        why = "not a reachable marking of the net" + ("" if graph.complete else " (exploration stopped early)")
        return KnownRecovery(False, None, None, why, graph.n_states)
    plan = plan_to_goal(net, observed, goal, max_states=max_states, max_seconds=max_seconds)
    if plan is None:
        return KnownRecovery(False, None, None, "reachable, but the goal cannot be reached from it", graph.n_states)
    kind = classify_recovery(nominal, step, observed) if nominal else "alternate_path"
    return KnownRecovery(True, kind, plan, "", graph.n_states)
