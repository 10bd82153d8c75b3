"""Ready-made checks for task nets (places meaning object states, transitions actions).

``task_checks(net)`` answers four questions on one exploration:

``goal_always_reachable``
    ``AG EF goal``: from every reachable marking the goal can still be reached.
    The goal is ``net.meta["goal"]`` (a ``{place id or fact: tokens}`` dict, see
    :func:`~.atoms.goal_formula`, set by ``check --goal``) or, without one, a learned
    task's goal ``net.meta["task"]["goal"]`` as ``save_task_net`` writes it (exactly
    that marking). A net naming no goal has nothing to check: verdict None, and the
    witness says so.
``no_dead_but_goal``
    ``AG (deadlock -> goal)``: the only markings where nothing can fire are goal
    markings. The counterexample's note names the dead marking.
``one_token_per_block``
    Conservation: for each block, the places whose fact is about it (its
    *first* argument: ``on(green, red)`` is about green; in a learned task net the
    block of its ``meta["object_state"]``) hold exactly one token together in every
    reachable marking. The blocks are ``net.meta["blocks"]`` when given, else the
    task's ``meta["task"]["blocks"]``, else every first argument of the places'
    facts. A net naming no block has nothing to check (verdict None).
``all_places_markable``
    Every place holds a token in some reachable marking; the witness lists the
    places that never do (``never_marked``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..petrinet.net import PetriNet
from .atoms import net_goal, place_facts
from .checker import Checker, CheckResult, Witness
from .formulas import All, And, Compare, Formula, Globally, Tokens
from .parser import parse

__all__ = ["task_checks", "blocks_of", "TASK_CHECKS"]

TASK_CHECKS = ("goal_always_reachable", "no_dead_but_goal", "one_token_per_block", "all_places_markable")


def blocks_of(net: PetriNet) -> dict[str, tuple[str, ...]]:
    """``{block: place ids about it}``, from ``meta["blocks"]``, the task's blocks or the facts' first arguments."""
    task = net.meta.get("task")
    listed: Sequence[str] | None = net.meta.get("blocks")
    if listed is None and isinstance(task, Mapping) and isinstance(task.get("blocks"), (list, tuple)):
        listed = [str(b) for b in task["blocks"]]
    about: dict[str, list[str]] = {}
    for pid, place in net.places.items():
        state = place.meta.get("object_state")
        if isinstance(state, Mapping) and "block" in state:
            about.setdefault(str(state["block"]), []).append(pid)
    if not about:
        for (_pred, args), places in place_facts(net).items():
            if args:
                about.setdefault(args[0], []).extend(places)
    if listed is not None:
        return {b: tuple(about.get(b, ())) for b in listed}
    return {b: tuple(ps) for b, ps in sorted(about.items())}


def task_checks(
    net: PetriNet,
    *,
    max_states: int | None = 10_000_000,
    max_seconds: float | None = None,
    checker: Checker | None = None,
) -> dict[str, CheckResult]:
    """Run the ready-made task-net checks (see the module text).

    Returns
    -------
    dict
        ``{check name: CheckResult}`` in :data:`TASK_CHECKS` order; each verdict is
        True/False (None on an incomplete graph, or when the net names no goal or no
        block: nothing to check, the witness says so), with a counterexample witness.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> net = thesis_example_net()
    >>> task_checks(net)["goal_always_reachable"].verdict is None  # no goal: nothing to check
    True
    >>> net.meta["goal"] = {"p5": 1}
    >>> out = task_checks(net)
    >>> out["goal_always_reachable"].verdict, out["all_places_markable"].verdict
    (True, True)
    """
    c = checker or Checker(net, max_states=max_states, max_seconds=max_seconds, on_the_fly=False)
    out: dict[str, CheckResult] = {}
    if net_goal(net) is None:
        for name, query in (("goal_always_reachable", "AG EF goal"), ("no_dead_but_goal", "AG (deadlock -> goal)")):
            out[name] = _nothing_to_check(c, query, "the net names no goal (meta['goal'], a learned task's "
                                                    "meta['task']['goal'], or check --goal)")
    else:
        out["goal_always_reachable"] = _noted(net, c.check(parse("AG EF goal")),
                                              "from this marking the goal can no longer be reached")
        out["no_dead_but_goal"] = _noted(net, c.check(parse("AG (deadlock -> goal)")),
                                         "this dead marking is not the goal")
    out["one_token_per_block"] = _one_token_per_block(net, c)
    g = c.graph
    marked = (g.markings > 0).any(axis=0)
    never = [p for p, m in zip(net.place_ids, np.asarray(marked).tolist(), strict=True) if not m]
    # a place marked in an explored marking is markable even on a partial graph
    verdict: bool | None = True if not never else (False if g.complete else None)
    w = Witness("places", note="places no reachable marking marks" if never else "every place is marked somewhere",
                details={"never_marked": never})
    out["all_places_markable"] = CheckResult(
        parse("true"), verdict, verdict is not None, w, "state", g.n_states, stop_reason=g.stop_reason
    )
    return out


def _nothing_to_check(c: Checker, query: str, why: str) -> CheckResult:
    """A check whose subject the net does not name: no verdict, and a witness saying why."""
    return CheckResult(parse(query), None, True, Witness("state", note=f"nothing to check: {why}"), "state",
                       c.graph.n_states, stop_reason=f"nothing to check: {why}")


def _noted(net: PetriNet, result: CheckResult, what: str) -> CheckResult:
    """``result`` with a counterexample's note naming the marking it ends in (``{place: tokens}``)."""
    if result.verdict is False and result.witness is not None and result.witness.markings:
        end = dict(net.marking(result.witness.markings[-1]).named())
        result.witness.note = f"{what}: {end}" + (f"; {result.witness.note}" if result.witness.note else "")
        result.witness.details["marking"] = end
    return result


def _one_token_per_block(net: PetriNet, c: Checker) -> CheckResult:
    """Conservation per block (module text); the counterexample names the blocks that break it."""
    blocks = blocks_of(net)
    if not blocks:
        return _nothing_to_check(c, "AG true", "the net names no block (meta['blocks'], a learned task's "
                                               "meta['task']['blocks'], or facts about blocks)")
    parts: list[Formula] = [Compare("=", Tokens(places), Tokens((), 1)) for places in blocks.values()]
    result = c.check(All(Globally(parts[0] if len(parts) == 1 else And(tuple(parts)))))
    if result.verdict is False and result.witness is not None:
        end = np.asarray(result.witness.markings[-1])
        broken = [b for b, ps in blocks.items() if int(sum(end[net.place_index(p)] for p in ps)) != 1]
        result.witness.details["blocks"] = broken
        result.witness.note = f"a reachable marking where block(s) {', '.join(broken)} do not hold one token"
    return result
