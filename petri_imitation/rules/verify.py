"""Execution rules verified before they are accepted.

:func:`add_rules` adds the rules one after the other; each new plan must pass the shared
checks of :func:`petri_imitation.verification.verify_extension` against the plan before it:

- ``bounded_safe``: the net stays bounded (and safe, as PNP plans are);
- ``language``: when the condition never holds, the plan behaves as before;
- ``goal_reachable``: the goal stays reachable from every reachable marking
  (``goal_from="all"``), and from the markings the rule names;
- ``no_new_deadlocks``: no new dead marking other than the goal;
- ``semiflows``: the plan's P-semiflows (one token of control) still hold.

Every transition counts as possible (interrupts and sensing are the world's choice, so none
is left out). A rule that breaks a check is refused: :class:`RuleVerdict` names the check,
its detail and a witness firing sequence (ids and PNP names, from the initial marking).
The goal is the plan's final marking: the one reachable dead marking of the plan with the
``goal`` place marked.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..analysis import reachability_graph
from ..petrinet.marking import Marking
from ..petrinet.net import PetriNet
from ..verification import Check, VerificationReport, verify_extension
from .apply import apply_rule
from .errors import RuleError
from .syntax import Rule, RuleLike

__all__ = ["RuleVerdict", "RulesResult", "add_rules", "plan_goal"]


@dataclass
class RuleVerdict:
    """One rule and the report on the plan it made; ``refused_by`` the first check that failed."""

    rule: RuleLike
    report: VerificationReport
    net: PetriNet

    @property
    def accepted(self) -> bool:
        return self.report.accepted

    @property
    def refused_by(self) -> Check | None:
        return self.report.refused_by

    def describe(self) -> str:
        """``Rule``'s text (or the Python callable's name)."""
        return self.rule.text() if isinstance(self.rule, Rule) else getattr(self.rule, "__name__", repr(self.rule))

    def witness_names(self) -> list[str]:
        """The refusing check's witness sequence as PNP names (empty when accepted or without one)."""
        check = self.refused_by
        if check is None or not check.sequence:
            return []
        return [self.net.transition(t).label if t in self.net.transitions else t for t in check.sequence]

    def to_dict(self) -> dict[str, Any]:
        check = self.refused_by
        where = self.rule.where if isinstance(self.rule, Rule) else "python"
        return {"rule": self.describe(), "where": where, "accepted": self.accepted,
                "refused_by": None if check is None else check.name,
                "detail": None if check is None else check.detail,
                "witness_sequence": None if check is None else check.sequence,
                "witness_names": self.witness_names(), "report": self.report.to_dict()}


@dataclass
class RulesResult:
    """The plan with every accepted rule, and one verdict per rule (in order)."""

    net: PetriNet
    verdicts: list[RuleVerdict] = field(default_factory=list)

    @property
    def accepted(self) -> bool:
        return all(v.accepted for v in self.verdicts)


def plan_goal(net: PetriNet, *, max_states: int = 100_000) -> Marking:
    """The plan's goal marking: its one reachable dead marking with the ``goal`` place marked."""
    goal_places = [p for p, place in net.places.items() if place.label == "goal"]
    if len(goal_places) != 1:
        raise RuleError(f"plan {net.id!r} needs exactly one place named 'goal', has {len(goal_places)}: rules "
                        "apply to PNP plans (places init, goal, X.exec; 'plan --pnp' writes one)")
    graph = reachability_graph(net, max_states=max_states)
    if not graph.complete:
        raise RuleError(f"plan {net.id!r} has more than {max_states} reachable markings")
    column = graph.place_column(goal_places[0])
    found = sorted({tuple(graph.markings[int(i)].tolist()) for i in graph.dead_states() if column[int(i)] > 0})
    if len(found) != 1:
        raise RuleError(f"plan {net.id!r} ends in {len(found)} goal markings; rules need one")
    return net.marking(dict(zip(net.place_ids, found[0], strict=True)))


def _apply(net: PetriNet, rule: RuleLike, number: int) -> PetriNet:
    if isinstance(rule, Rule):
        return apply_rule(net, rule, number)
    made = rule(net.copy())
    if not isinstance(made, PetriNet):
        raise RuleError(f"Python rule {getattr(rule, '__name__', rule)!r} returned {type(made).__name__}, "
                        "not a PetriNet")
    return made


def add_rules(net: PetriNet, rules: Sequence[RuleLike], *, max_states: int = 100_000,
              max_seconds: float | None = 30.0, goal_from: str = "all",
              from_markings: Callable[[PetriNet], Sequence[Marking]] | None = None) -> RulesResult:
    """Add ``rules`` to the PNP plan ``net``, each verified first (see the module docstring).

    A refused rule is not added; the next rules are tried on the plan without it.
    ``from_markings(new_net)`` may name markings the goal must also be reachable from.
    """
    goal = plan_goal(net, max_states=max_states)
    result = RulesResult(net)
    for number, rule in enumerate(rules, 1):
        new = _apply(result.net, rule, number)
        report = verify_extension(result.net, new, goal, max_states=max_states, max_seconds=max_seconds,
                                  goal_from=goal_from, from_markings=from_markings(new) if from_markings else ())
        result.verdicts.append(RuleVerdict(rule, report, new))
        if report.accepted:
            result.net = new
    return result
