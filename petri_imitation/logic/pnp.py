"""The checks robot programmers ask of a Petri Net Plans (PNP) plan.

PNP names a plan's places ``init``, ``goal``, ``ACTION.start``, ``ACTION.exec``
and ``ACTION.end`` (by their ``<name>``, or their id when they have none), and
writes conditions and interrupts into transition names (``[doorOpen]``,
``goTo.interrupt [obstacle]``). :func:`pnp_checks` answers, on one exploration:

``goal_on_every_path``
    ``A F goal``: every run from ``init`` reaches ``goal``. When not, the
    witness is a run that never does (a run into a dead marking, or a cycle
    that avoids ``goal``, e.g. an interrupt retried forever).
``goal_always_reachable``
    ``AG EF goal``: whatever happened, ``goal`` can still be reached.
``deadlock_before_goal``
    ``EF (deadlock and not goal)``: True is a defect; the witness is the run
    that gets stuck.
``safe``
    No place ever holds more than one token; the witness reaches a marking
    where one does.
``concurrent_actions``
    True when some actions run at the same time: their ``.exec`` places are
    marked together in a reachable marking. The witness lists the pairs
    (``details["pairs"]``, sorted) with one such marking each.

``goal`` holds when the goal place holds a token.
"""

from __future__ import annotations

import itertools
import re
import time
from dataclasses import dataclass, field

import numpy as np

from ..petrinet.net import PetriNet, Place, Transition
from .checker import Checker, CheckResult, Witness
from .errors import LogicError
from .formulas import TRUE, All, And, Compare, Deadlock, Exists, Finally, Formula, Globally, Not, Tokens

__all__ = ["PNP_CHECKS", "PlanParts", "plan_parts", "is_pnp_plan", "pnp_checks"]

PNP_CHECKS = ("goal_on_every_path", "goal_always_reachable", "deadlock_before_goal", "safe", "concurrent_actions")

_ACTION_PLACE = re.compile(r"^(?P<action>.+)\.(?P<phase>start|exec|end)$")
_CONDITION = re.compile(r"\[(?P<cond>[^\]]+)\]")


@dataclass
class PlanParts:
    """What the PNP names say: the init and goal places, the actions, conditions, interrupts.

    ``actions`` maps an action to ``{"start" | "exec" | "end": place id}``;
    ``conditions`` maps a transition id to its condition text (``"not doorOpen"``);
    ``interrupts`` lists the transitions named ``ACTION.interrupt ...``.
    """

    init: str
    goal: str
    actions: dict[str, dict[str, str]] = field(default_factory=dict)
    conditions: dict[str, str] = field(default_factory=dict)
    interrupts: list[str] = field(default_factory=list)


def _label(node: Place | Transition) -> str:
    return node.label.strip()


def is_pnp_plan(net: PetriNet) -> bool:
    """True when the net has places named ``init`` and ``goal``."""
    labels = {_label(net.place(p)) for p in net.place_ids}
    return {"init", "goal"} <= labels


def plan_parts(net: PetriNet) -> PlanParts:
    """The PNP parts of ``net``; a :class:`LogicError` when ``init`` or ``goal`` is missing or repeated."""
    by_label: dict[str, list[str]] = {}
    for p in net.place_ids:
        by_label.setdefault(_label(net.place(p)), []).append(p)
    ends = {}
    for key in ("init", "goal"):
        found = by_label.get(key, [])
        if len(found) != 1:
            how = "no place" if not found else f"{len(found)} places ({', '.join(found)})"
            raise LogicError(f"a PNP plan needs exactly one place named {key!r}; this net has {how}")
        ends[key] = found[0]
    parts = PlanParts(ends["init"], ends["goal"])
    for label, places in by_label.items():
        match = _ACTION_PLACE.match(label)
        if match:
            parts.actions.setdefault(match["action"], {})[match["phase"]] = places[0]
    for t in net.transition_ids:
        label = _label(net.transition(t))
        condition = _CONDITION.search(label)
        if condition:
            parts.conditions[t] = condition["cond"].strip()
        if ".interrupt" in label:
            parts.interrupts.append(t)
    return parts


def pnp_checks(
    net: PetriNet,
    *,
    max_states: int | None = 1_000_000,
    max_seconds: float | None = None,
    checker: Checker | None = None,
) -> dict[str, CheckResult]:
    """Answer the PNP checks (see the module text) in :data:`PNP_CHECKS` order.

    Examples
    --------
    >>> net = PetriNet("plan")
    >>> for p, n in (("init", 1), ("go.exec", 0), ("goal", 0)): _ = net.add_place(p, n)
    >>> for t in ("go.start", "go.end"): _ = net.add_transition(t)
    >>> for a, b in (("init", "go.start"), ("go.start", "go.exec"), ("go.exec", "go.end"), ("go.end", "goal")):
    ...     _ = net.add_arc(a, b)
    >>> out = pnp_checks(net)
    >>> out["goal_on_every_path"].verdict, out["deadlock_before_goal"].verdict, out["safe"].verdict
    (True, False, True)
    """
    parts = plan_parts(net)
    if net.initial_marking.named().get(parts.init, 0) < 1:
        raise LogicError(f"the plan's init place {parts.init!r} holds no token in the initial marking")
    c = checker or Checker(net, max_states=max_states, max_seconds=max_seconds, on_the_fly=False)
    goal: Formula = Compare(">=", Tokens((parts.goal,)), Tokens((), 1))
    safe_parts = [Compare("<=", Tokens((p,)), Tokens((), 1)) for p in net.place_ids]
    safe: Formula = safe_parts[0] if len(safe_parts) == 1 else And(tuple(safe_parts))
    out = {
        "goal_on_every_path": c.check(All(Finally(goal))),
        "goal_always_reachable": c.check(All(Globally(Exists(Finally(goal))))),
        "deadlock_before_goal": c.check(Exists(Finally(And((Deadlock(), Not(goal)))))),
        "safe": c.check(All(Globally(safe))),
        "concurrent_actions": concurrent_actions(c, parts),
    }
    for result in out.values():
        _name_runs(net, result.witness)
    return out


def _name_runs(net: PetriNet, witness: Witness | None) -> None:
    """Add the plan's transition names of a witness run (``run_names``, ``cycle_names``) to its details."""
    if witness is None:
        return
    if witness.transitions:
        witness.details["run_names"] = [_label(net.transition(t)) for t in witness.transitions]
    if witness.cycle_transitions:
        witness.details["cycle_names"] = [_label(net.transition(t)) for t in witness.cycle_transitions]
        witness.note = (witness.note + "; " if witness.note else "") + \
            "forever: " + " -> ".join(witness.details["cycle_names"])
    elif witness.transitions:
        run = " -> ".join(witness.details["run_names"])
        witness.note = (witness.note + "; " if witness.note else "") + "run: " + run


def concurrent_actions(checker: Checker, parts: PlanParts) -> CheckResult:
    """Whether some actions run at the same time; the witness lists the pairs.

    Two actions run at the same time when their ``.exec`` places are marked
    together in some reachable marking. ``witness.details["pairs"]`` holds the
    sorted pairs, and ``witness.markings`` one such marking per pair.
    """
    start = time.perf_counter()
    graph = checker.graph
    net = checker.net
    execs = {a: net.place_index(ph["exec"]) for a, ph in sorted(parts.actions.items()) if "exec" in ph}
    columns = checker.evaluator.columns  # the exec columns only, not the whole marking matrix
    columns.fetch(execs.values())
    marked = [columns.column(p) > 0 for p in execs.values()]
    names = list(execs)
    pairs: list[list[str]] = []
    examples: list[list[int]] = []
    for i, j in itertools.combinations(range(len(names)), 2):
        both = np.flatnonzero(marked[i] & marked[j])
        if both.size:
            pairs.append([names[i], names[j]])
            examples.append(list(graph.marking(int(both[0])).tokens))
    note = ("; ".join(f"{a} and {b} run at the same time" for a, b in pairs)
            if pairs else "no two actions run at the same time")
    witness = Witness("marking", markings=examples, note=note, details={"pairs": pairs})
    formula = Exists(Finally(And(tuple(Compare(">=", Tokens((parts.actions[a]["exec"],)), Tokens((), 1))
                                       for a in names[:2])))) if len(names) >= 2 else TRUE
    return CheckResult(formula, bool(pairs), graph.complete, witness, "state", graph.n_states,
                       time.perf_counter() - start, graph.stop_reason)
