"""Grounded STRIPS problems as P/T nets whose places are ground facts.

Each fact ``f`` has a place ``f`` (id :func:`~.grounding.fact_id`, ``meta["state"]`` the fact
as ``on(a, b)``, which :mod:`petri_imitation.logic` reads) and a complement place
``not_f`` (``meta["meaning"]`` ``not on(a, b)``); exactly one of the two holds a token, so
every place is safe and a marking is a state of the problem. A ground action is a
transition (id ``stack_a_b``, name and ``meta["action"]`` ``stack(a, b)``):

- a precondition it keeps: a self-loop on ``f``; one it deletes: ``f`` to ``not_f``;
- an add effect: ``not_f`` to ``f`` (a fact is added only when false: the usual STRIPS
  reading of well-formed domains such as the blocks world; an action that would re-add a
  true fact is blocked instead);
- a negative precondition: a self-loop on ``not_f``.

:func:`domain_net` holds every ground action, so its shortest firing sequence to the goal
is an optimal plan; :func:`plan_net` only the plan's actions (one transition per distinct
action). The goal is ``meta["goal"]`` (``{place id: 1}``), the objects ``meta["objects"]``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ..petrinet.net import PetriNet
from .grounding import Fact, GroundedAction, GroundedProblem, fact_id, fact_text
from .pddl import GroundAction

__all__ = ["domain_net", "plan_net", "complement_id"]


def complement_id(fact: Fact) -> str:
    """The id of a fact's complement place: ``not_on_a_b``."""
    return "not_" + fact_id(fact)


def _arcs(action: GroundedAction) -> tuple[dict[str, int], dict[str, int]]:
    inputs: dict[str, int] = {}
    outputs: dict[str, int] = {}
    for f in action.pre | action.delete:
        inputs[fact_id(f)] = 1
        outputs[fact_id(f) if f not in action.delete else complement_id(f)] = 1
    for f in action.add - action.pre:
        inputs[complement_id(f)] = 1
        outputs[fact_id(f)] = 1
    for f in action.neg_pre - action.add:
        inputs[complement_id(f)] = 1
        outputs[complement_id(f)] = 1
    return inputs, outputs


def _touched(actions: Iterable[GroundedAction]) -> set[Fact]:
    out: set[Fact] = set()
    for a in actions:
        out |= a.pre | a.neg_pre | a.add | a.delete
    return out


def _net(problem: GroundedProblem, actions: Sequence[GroundedAction], name: str) -> PetriNet:
    net = PetriNet(name)
    wanted = _touched(actions) | problem.goal | problem.goal_neg
    for fact in (f for f in problem.facts if f in wanted):
        true = fact in problem.init
        net.add_place(fact_id(fact), int(true), name=fact_text(fact),
                      meta={"state": fact_text(fact), "fact": {"predicate": fact[0], "args": list(fact[1])}})
        net.add_place(complement_id(fact), int(not true), name="not " + fact_text(fact),
                      meta={"meaning": "not " + fact_text(fact), "complement_of": fact_id(fact)})
    for action in actions:
        tid = action.action.pnp_name()
        net.add_transition(tid, name=action.action.label(),
                           meta={"action": action.action.label(), "pddl": action.action.pddl()})
        inputs, outputs = _arcs(action)
        for pid in sorted(inputs):
            net.add_arc(pid, tid)
        for pid in sorted(outputs):
            net.add_arc(tid, pid)
    goal = {fact_id(f): 1 for f in sorted(problem.goal)} | {complement_id(f): 1 for f in sorted(problem.goal_neg)}
    net.meta["goal"] = goal
    net.meta["objects"] = list(problem.objects)
    return net


def domain_net(problem: GroundedProblem) -> PetriNet:
    """The whole grounded problem as a net: every ground action a transition."""
    return _net(problem, problem.actions, f"{problem.name}_domain")


def plan_net(problem: GroundedProblem, plan: Sequence[GroundAction]) -> PetriNet:
    """The plan's actions as a net over the facts they touch (and the goal's)."""
    distinct = list(dict.fromkeys(plan))
    net = _net(problem, [problem.action(a) for a in distinct], f"{problem.name}_plan")
    net.meta["plan"] = [a.label() for a in plan]
    return net
