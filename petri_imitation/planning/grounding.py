"""A PDDL problem grounded into STRIPS facts and actions (unified-planning's grounder).

A fact is ``(predicate, objects)``, written ``on(a, b)`` (:func:`fact_text`) and named
``on_a_b`` as a place (:func:`fact_id`). Each :class:`GroundedAction` lists its positive
and negative preconditions and its add and delete effects; conditional effects,
numeric fluents and disjunctive conditions are refused with the action's name.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from . import _up
from .errors import PlanningError
from .pddl import GroundAction

__all__ = ["Fact", "GroundedAction", "GroundedProblem", "ground", "fact_text", "fact_id"]

Fact = tuple[str, tuple[str, ...]]


def fact_text(fact: Fact) -> str:
    """``on(a, b)``; a fact without objects is its predicate (``handempty``)."""
    name, args = fact
    return f"{name}({', '.join(args)})" if args else name


def fact_id(fact: Fact) -> str:
    """The place id of a fact: ``on_a_b`` (PNML-safe for PDDL names)."""
    name, args = fact
    return "_".join((name, *args))


@dataclass(frozen=True)
class GroundedAction:
    """A ground STRIPS action: ``pre`` / ``neg_pre`` facts that must hold / not hold, ``add`` / ``delete``."""

    action: GroundAction
    pre: frozenset[Fact]
    neg_pre: frozenset[Fact]
    add: frozenset[Fact]
    delete: frozenset[Fact]


@dataclass(frozen=True)
class GroundedProblem:
    """A grounded problem: its ``objects``, every ``fact`` (sorted), the ``init`` facts, the goal's
    positive and negative facts, and the ground ``actions`` (in the grounder's order)."""

    name: str
    objects: tuple[str, ...]
    facts: tuple[Fact, ...]
    init: frozenset[Fact]
    goal: frozenset[Fact]
    goal_neg: frozenset[Fact]
    actions: tuple[GroundedAction, ...]

    def action(self, ground_action: GroundAction) -> GroundedAction:
        """The grounded action of a plan step; PlanningError when the grounding has none."""
        for a in self.actions:
            if a.action == ground_action:
                return a
        raise PlanningError(f"{self.name}: the plan's action {ground_action.label()} is not a ground action "
                            "of the problem")


def _fact(node: Any, where: str) -> Fact:
    if not node.is_fluent_exp():
        raise PlanningError(f"{where}: {node} is not a fact (only STRIPS conditions are compiled)")
    args = tuple(str(a.object().name) if a.is_object_exp() else str(a) for a in node.args)
    return (node.fluent().name, args)


def _literals(nodes: Iterable[Any], where: str) -> tuple[set[Fact], set[Fact]]:
    pos: set[Fact] = set()
    neg: set[Fact] = set()
    stack = list(nodes)
    while stack:
        node = stack.pop()
        if node.is_and():
            stack.extend(node.args)
        elif node.is_not():
            neg.add(_fact(node.arg(0), where))
        elif node.is_true():
            continue
        else:
            pos.add(_fact(node, where))
    return pos, neg


def _grounded_action(action: Any, lifted: GroundAction) -> GroundedAction:
    where = f"action {lifted.label()}"
    pre, neg = _literals(action.preconditions, where)
    add: set[Fact] = set()
    delete: set[Fact] = set()
    for effect in action.effects:
        if effect.is_conditional() or not (effect.value.is_true() or effect.value.is_false()):
            raise PlanningError(f"{where}: effect {effect} is not a STRIPS add or delete")
        (add if effect.value.is_true() else delete).add(_fact(effect.fluent, where))
    return GroundedAction(lifted, frozenset(pre), frozenset(neg), frozenset(add), frozenset(delete - add))


def ground(problem: Any) -> GroundedProblem:
    """Ground a unified-planning problem (see the module docstring)."""
    made = _up.grounder()  # first: it imports unified-planning's engines with ConfigSpace deferred
    from unified_planning.engines import CompilationKind
    from unified_planning.plans import ActionInstance

    with made as engine:
        result = engine.compile(problem, CompilationKind.GROUNDING)
    grounded = result.problem
    actions = []
    for action in grounded.actions:
        lifted = result.map_back_action_instance(ActionInstance(action))
        ga = GroundAction(lifted.action.name, tuple(str(p) for p in lifted.actual_parameters))
        actions.append(_grounded_action(action, ga))
    init = {_fact(k, "the initial state") for k, v in grounded.initial_values.items() if v.is_true()}
    goal, goal_neg = _literals(grounded.goals, "the goal")
    facts: set[Fact] = set(init) | goal | goal_neg
    for a in actions:
        facts |= a.pre | a.neg_pre | a.add | a.delete
    objects = tuple(sorted(str(o.name) for o in problem.all_objects))
    return GroundedProblem(str(problem.name), objects, tuple(sorted(facts)), frozenset(init), frozenset(goal),
                           frozenset(goal_neg), tuple(actions))
