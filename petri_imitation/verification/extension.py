"""Is an extended net safe to use in place of the old one?

Five named checks on the engine's analyses (boundedness by coverability, reachability graphs)
and on linear programs (P-semiflows); each says whether it held, with a detail, a witness and, where a run shows the
problem, a witness firing sequence (``Check.sequence``, transition ids from the new net's
initial marking, or from the error marking when ``Check.start`` says so):

- ``bounded_safe``: the new net is bounded, and safe where the old one was safe;
- ``language``: every firing sequence of the old net from its initial marking is one of the
  new net (the old behaviour is kept when nothing new happens). Checked by simulating the old
  reachability graph inside the new one: a breadth-first walk over pairs (old state, new
  state) that follows each old edge by the new edge of the same transition; a missing edge
  is the witness sequence;
- ``goal_reachable``: the goal can be reached, by the controllable transitions (those
  ``uncontrollable`` does not name), from every new marking paired with an old one from
  which it could be reached before (``goal_from="paired"``) or from every reachable marking
  of the new net (``goal_from="all"``), and from the error marking and the extra
  ``from_markings`` when given;
- ``no_new_deadlocks``: no marking reachable in the new net (from the initial or the error
  marking) where no controllable transition is enabled, other than the goal and markings
  already dead in the old net;
- ``semiflows``: each P-semiflow of the old net is the restriction of a P-semiflow of the
  new net, with the same value at the initial marking. Decided on the cones of semiflows by
  linear programs (:func:`.semiflows_extend`), not by listing them: a blocks-world plan has more
  minimal semiflows than any list keeps, an extension only a few new places.

The new net must keep every place and transition of the old one (ids equal); new places
start empty.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..analysis import ReachabilityGraph, Semiflow, is_bounded, is_safe, place_bounds, reachability_graph
from ..petrinet.errors import PetriNetError
from ..petrinet.marking import Marking
from ..petrinet.net import PetriNet
from ._extends import semiflows_extend

__all__ = ["Check", "VerificationReport", "VerificationError", "verify_extension", "CHECKS", "GOAL_FROM"]

CHECKS = ("bounded_safe", "language", "goal_reachable", "no_new_deadlocks", "semiflows")
GOAL_FROM = ("paired", "all")

Uncontrollable = Callable[[PetriNet, str], bool]


class VerificationError(PetriNetError, ValueError):
    """A goal or error marking that does not fit the nets; the message names the places."""


@dataclass(frozen=True)
class Check:
    """One check: ``held`` True / False / None (could not decide: a limit was hit), a detail, a
    witness, and a witness firing ``sequence`` (transition ids) from ``start`` (``"initial"`` or
    ``"error"``) where a run shows the problem."""

    name: str
    held: bool | None
    detail: str
    witness: Any = None
    sequence: list[str] | None = None
    start: str = "initial"

    def to_dict(self) -> dict:
        return {"name": self.name, "held": self.held, "detail": self.detail, "witness": self.witness,
                "sequence": self.sequence, "start": self.start}


@dataclass
class VerificationReport:
    """The checks of an extension; ``accepted`` only when every one of ``names`` held."""

    checks: dict[str, Check] = field(default_factory=dict)
    old_states: int = 0
    new_states: int = 0
    names: tuple[str, ...] = CHECKS

    @property
    def accepted(self) -> bool:
        return len(self.checks) == len(self.names) and all(c.held is True for c in self.checks.values())

    @property
    def reasons(self) -> list[str]:
        """The details of the checks that did not hold."""
        return [f"{c.name}: {c.detail}" for c in self.checks.values() if c.held is not True]

    @property
    def refused_by(self) -> Check | None:
        """The first check that did not hold (None when accepted)."""
        return next((c for c in self.checks.values() if c.held is not True), None)

    def to_dict(self) -> dict:
        return {"accepted": self.accepted, "old_states": self.old_states, "new_states": self.new_states,
                "checks": {k: c.to_dict() for k, c in self.checks.items()}}

    def to_markdown(self) -> str:
        """A table of the checks: name, held, detail, witness."""
        lines = [f"Extension {'accepted' if self.accepted else 'REFUSED'} "
                 f"(old net: {self.old_states} reachable markings, new net: {self.new_states})", "",
                 "| check | held | detail | witness |", "| --- | --- | --- | --- |"]
        for c in self.checks.values():
            mark = {True: "yes", False: "NO", None: "undecided"}[c.held]
            lines.append(f"| {c.name} | {mark} | {c.detail} | {'' if c.witness is None else c.witness} |")
        return "\n".join(lines) + "\n"


def _embed(old: PetriNet, new: PetriNet, marking: Marking) -> Marking:
    """An old net's marking as a marking of the new net (new places empty)."""
    named = dict(zip(old.place_ids, marking.tokens, strict=True))
    return new.marking({p: named.get(p, 0) for p in new.place_ids})


def _by_name(net: PetriNet, marking: Marking, what: str) -> Marking:
    """``marking`` as a marking of ``net``, matched by place id when it carries ids (absent places empty)."""
    if marking.place_ids is None:
        return net.marking(marking)
    named = dict(zip(marking.place_ids, marking.tokens, strict=True))
    stray = [p for p, n in named.items() if n and p not in net.places]
    if stray:
        raise VerificationError(f"the {what} marks places the net {net.id!r} does not have: {', '.join(stray)}")
    return net.marking({p: named.get(p, 0) for p in net.place_ids})


def _structure_problem(old: PetriNet, new: PetriNet) -> str | None:
    lost_p = [p for p in old.place_ids if p not in new.places]
    lost_t = [t for t in old.transition_ids if t not in new.transitions]
    if lost_p or lost_t:
        return "the new net drops " + ", ".join(lost_p + lost_t)
    if _embed(old, new, old.initial_marking) != new.initial_marking:
        return "the new net's initial marking is not the old one with its new places empty"
    return None


def _check_bounded(new: PetriNet, limit: int) -> Check | None:
    """The failing or undecided ``bounded_safe`` check when ``new`` is not known to be bounded, else None."""
    b = is_bounded(new, max_states=limit)
    if b.bounded is True:
        return None
    places = list(b.unbounded_places or ())
    run = getattr(b.witness, "sequence", None)
    if run is None and b.witness is not None:
        run = [*getattr(b.witness, "prefix", ()), *getattr(b.witness, "pump", ())] or None
    return Check("bounded_safe", b.bounded, "unbounded places: " + ", ".join(places) if places
                 else f"boundedness undecided: neither the structural LP nor the coverability graph "
                 f"decided it ({b.stop_reason or 'a limit'}; max_states={limit:,})",
                 getattr(b.witness, "sequence", None), None if run is None else list(run))


def _unsafe_places(net: PetriNet, graph: ReachabilityGraph, limit: int) -> tuple[bool | None, tuple[str, ...],
                                                                                str | None]:
    """(safe, places above 1, why undecided) of a bounded net: read off its complete reachability graph
    (its place bounds are exact), else by the coverability graph within ``limit`` states."""
    if graph.complete:
        bounds = place_bounds(graph)
        return bounds.safe, tuple(p for p, top in bounds.bounds.items() if top > 1), None
    s = is_safe(net, max_states=limit)
    return s.safe, tuple(s.unsafe_places), s.stop_reason


def _check_safe(old: PetriNet, new: PetriNet, old_g: ReachabilityGraph, new_g: ReachabilityGraph,
                limit: int) -> Check:
    """``bounded_safe`` of a bounded new net: safe wherever the old net was safe."""
    old_safe, _, _ = _unsafe_places(old, old_g, limit)
    if not old_safe:
        return Check("bounded_safe", True, "bounded (the old net was not safe either)")
    safe, unsafe, why = _unsafe_places(new, new_g, limit)
    if safe is None:
        return Check("bounded_safe", None, f"bounded, but whether it stays safe, as the old net was, is "
                     f"undecided ({why or 'a limit'}; max_states={limit:,})")
    if safe is not True:
        return Check("bounded_safe", safe, "the old net was safe; the new one is not: places above 1: "
                     + ", ".join(unsafe), list(unsafe))
    return Check("bounded_safe", True, "bounded and safe, as the old net")


def _controllable_edges(graph: ReachabilityGraph, uncontrollable: Uncontrollable | None,
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Sources and targets of the edges of controllable transitions."""
    if uncontrollable is None or not graph.n_edges:
        return graph.edge_source, graph.edge_target
    keep = np.array([not uncontrollable(graph.net, t) for t in graph.net.transition_ids], dtype=bool)
    mask = keep[graph.edge_transition.astype(np.int64)]
    return graph.edge_source[mask], graph.edge_target[mask]


def _coreach(graph: ReachabilityGraph, goal_rows: np.ndarray, uncontrollable: Uncontrollable | None) -> np.ndarray:
    """Bool per state: the goal can be reached from it (backward walk over the controllable edges)."""
    src, dst = _controllable_edges(graph, uncontrollable)
    preds: list[list[int]] = [[] for _ in range(graph.n_states)]
    for s, d in zip(src.tolist(), dst.tolist(), strict=True):
        preds[d].append(s)
    seen = goal_rows.copy()
    queue = deque(np.flatnonzero(goal_rows).tolist())
    while queue:
        for p in preds[queue.popleft()]:
            if not seen[p]:
                seen[p] = True
                queue.append(p)
    return seen


def _is_goal(graph: ReachabilityGraph, goal: Marking) -> np.ndarray:
    return np.all(graph.markings == np.asarray(goal.tokens, dtype=np.int64), axis=1)


def _pair_walk(old_g: ReachabilityGraph, new_g: ReachabilityGraph) -> tuple[list[tuple[int, int]], list[str] | None]:
    """The product walk of ``language``: the pairs reached, and an old sequence the new net cannot fire."""
    start = (0, 0)
    parent: dict[tuple[int, int], tuple[tuple[int, int], str] | None] = {start: None}
    queue = deque([start])
    while queue:
        pair = queue.popleft()
        s, n = pair
        new_moves = dict(new_g.successors(n))
        for t, s2 in old_g.successors(s):
            if t not in new_moves:
                seq = [t]
                node: tuple[int, int] | None = pair
                while node is not None and parent[node] is not None:
                    node, tt = parent[node]  # type: ignore[misc]
                    seq.append(tt)
                return list(parent), seq[::-1]
            nxt = (s2, new_moves[t])
            if nxt not in parent:
                parent[nxt] = (pair, t)
                queue.append(nxt)
    return list(parent), None


def _check_language(old_g: ReachabilityGraph, new_g: ReachabilityGraph) -> tuple[Check, list[tuple[int, int]]]:
    pairs, witness = _pair_walk(old_g, new_g)
    if witness is not None:
        return Check("language", False, "an old firing sequence the new net cannot fire", witness,
                     list(witness)), pairs
    old_cols = [new_g.net.place_index(p) for p in old_g.net.place_ids]
    same = all(np.array_equal(old_g.markings[s], new_g.markings[n][old_cols]) for s, n in pairs)
    detail = (f"all {old_g.n_edges} old edges simulated ({len(pairs)} state pairs)"
              + ("; markings agree on the old places" if same else "; markings differ on old places"))
    return Check("language", True, detail), pairs


def _graph_from(new: PetriNet, new_g: ReachabilityGraph, marking: Marking | None, limit: int,
                seconds: float | None) -> ReachabilityGraph | None:
    if marking is None or new_g.index_of(marking) is not None:
        return None
    return reachability_graph(new, marking, max_states=limit, max_seconds=seconds)


@dataclass
class _Goal:
    """What the goal check needs: the graphs, the goal markings, the pairs and the mode."""

    old_g: ReachabilityGraph
    new_g: ReachabilityGraph
    goal_old: Marking
    goal_new: Marking
    pairs: list[tuple[int, int]]
    uncontrollable: Uncontrollable | None
    goal_from: str


def _check_goal(g: _Goal, starts: Sequence[tuple[str, Marking, ReachabilityGraph | None]]) -> Check:
    can = _coreach(g.new_g, _is_goal(g.new_g, g.goal_new), g.uncontrollable)
    if g.goal_from == "all":
        stuck = np.flatnonzero(~can)
        if stuck.size:
            n = int(stuck[0])
            return Check("goal_reachable", False, "a reachable marking from which the goal cannot be reached",
                         str(g.new_g.marking(n).named()), g.new_g.path_to(n))
    else:
        could = _coreach(g.old_g, _is_goal(g.old_g, g.goal_old), g.uncontrollable)
        for s, n in g.pairs:
            if could[s] and not can[n]:
                return Check("goal_reachable", False, "a marking that could reach the goal no longer can",
                             str(g.new_g.marking(n).named()), g.new_g.path_to(n))
    for what, marking, graph in starts:
        at = g.new_g.index_of(marking)
        ok = bool(can[at]) if graph is None and at is not None else bool(
            graph is not None and _coreach(graph, _is_goal(graph, g.goal_new), g.uncontrollable)[0])
        if not ok:
            return Check("goal_reachable", False, f"the goal cannot be reached from the {what}",
                         str(marking.named()), None if at is None else g.new_g.path_to(at))
    where = {"paired": "from every marking that could reach it before", "all": "from every reachable marking"}
    extra = "".join(f" and from the {what}" for what, _, _ in starts[:1]) + (
        f" (and {len(starts) - 1} more markings)" if len(starts) > 1 else "")
    return Check("goal_reachable", True, where[g.goal_from] + extra)


def _dead(graph: ReachabilityGraph, uncontrollable: Uncontrollable | None) -> np.ndarray:
    src, _ = _controllable_edges(graph, uncontrollable)
    has = np.zeros(graph.n_states, dtype=bool)
    has[src] = True
    return ~has & graph.expanded


def _check_deadlocks(old_g: ReachabilityGraph, graphs: list[tuple[str, ReachabilityGraph]], goal_new: Marking,
                     uncontrollable: Uncontrollable | None) -> Check:
    first = graphs[0][1]
    old_cols = [first.net.place_index(p) for p in old_g.net.place_ids]
    old_dead = {tuple(old_g.markings[i].tolist()) for i in np.flatnonzero(_dead(old_g, uncontrollable))}
    n_old = len(old_g.net.place_ids)
    for start, g in graphs:
        dead = np.flatnonzero(_dead(g, uncontrollable) & ~_is_goal(g, goal_new))
        for i in dead.tolist():
            row = g.markings[i]
            outside = np.delete(row, old_cols).any() if row.shape[0] > n_old else False
            if outside or tuple(row[old_cols].tolist()) not in old_dead:
                what = "no action enabled" if uncontrollable is not None else "nothing enabled"
                return Check("no_new_deadlocks", False, f"a new dead marking ({what}) besides the goal",
                             str(g.marking(i).named()), g.path_to(i), start)
    return Check("no_new_deadlocks", True, "no dead marking added besides the goal")


def _breaking(new: PetriNet, flow: dict[str, int]) -> list[str]:
    """The new net's transitions that change the weighted sum of ``flow`` (new places at weight 0)."""
    y_new = np.array([flow.get(p, 0) for p in new.place_ids], dtype=np.int64)
    return [t for t, row in zip(new.transition_ids, new.incidence_matrix, strict=True) if row @ y_new]


def _check_semiflows(old: PetriNet, new: PetriNet) -> Check:
    """Decided on the semiflow cones, without listing the semiflows (:func:`._extends.semiflows_extend`):
    blocks-world plans have more minimal semiflows than an enumeration can keep."""
    verdict = semiflows_extend(old, new)
    if verdict.held is False and verdict.witness is not None:
        return Check("semiflows", False, f"{verdict.detail}: {Semiflow(verdict.witness, 'P')}; transitions that "
                     "change its weighted sum: " + ", ".join(_breaking(new, verdict.witness)), verdict.witness)
    return Check("semiflows", verdict.held, verdict.detail)


def _undecided(report: VerificationReport, detail: str) -> VerificationReport:
    for name in ("language", "goal_reachable", "no_new_deadlocks"):
        report.checks[name] = Check(name, None, detail)
    report.checks = {name: report.checks[name] for name in CHECKS}
    return report


def verify_extension(
    old: PetriNet,
    new: PetriNet,
    goal: Marking,
    error: Marking | None = None,
    *,
    max_states: int = 100_000,
    max_seconds: float | None = 30.0,
    uncontrollable: Uncontrollable | None = None,
    goal_from: str = "paired",
    from_markings: Sequence[Marking] = (),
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
    uncontrollable : callable (net, transition id) -> bool, optional
        Transitions the robot cannot choose (e.g. failing outcomes): left out of the goal's
        reachability and of what makes a marking live. Default: none.
    goal_from : ``"paired"`` or ``"all"``
        From which markings the goal must stay reachable (see the module docstring).
    from_markings : markings of the new net the goal must also be reachable from.
    """
    if goal_from not in GOAL_FROM:
        raise VerificationError(f"goal_from must be one of {', '.join(GOAL_FROM)}, got {goal_from!r}")
    report = VerificationReport()
    goal = _by_name(old, goal, "goal")
    error = None if error is None else _by_name(new, error, "error marking")
    extra = [_by_name(new, m, "marking to reach the goal from") for m in from_markings]
    problem = _structure_problem(old, new)
    if problem is not None:
        for name in CHECKS:
            report.checks[name] = Check(name, False, problem)
        return report
    report.checks["semiflows"] = _check_semiflows(old, new)
    unbounded = _check_bounded(new, max_states)
    if unbounded is not None:
        report.checks["bounded_safe"] = unbounded
        return _undecided(report, "not explored: the new net is not known to be bounded")
    # each net is explored once: its graph gives the place bounds (safeness) and the other checks
    old_g = reachability_graph(old, max_states=max_states, max_seconds=max_seconds)
    new_g = reachability_graph(new, max_states=max_states, max_seconds=max_seconds)
    report.checks["bounded_safe"] = _check_safe(old, new, old_g, new_g, max_states)
    err_g = _graph_from(new, new_g, error, max_states, max_seconds)
    extra_g = [_graph_from(new, new_g, m, max_states, max_seconds) for m in extra]
    report.old_states, report.new_states = old_g.n_states, new_g.n_states
    if not all(g is None or g.complete for g in (old_g, new_g, err_g, *extra_g)):
        return _undecided(report, f"exploration stopped at max_states={max_states}")
    goal_new = _embed(old, new, goal)
    report.checks["language"], pairs = _check_language(old_g, new_g)
    starts = ([("error marking", error, err_g)] if error is not None else []) + [
        (f"marking {m.named()}", m, g) for m, g in zip(extra, extra_g, strict=True)]
    report.checks["goal_reachable"] = _check_goal(
        _Goal(old_g, new_g, goal, goal_new, pairs, uncontrollable, goal_from), starts)
    graphs = [("initial", new_g)] + ([("error", err_g)] if err_g is not None else [])
    report.checks["no_new_deadlocks"] = _check_deadlocks(old_g, graphs, goal_new, uncontrollable)
    report.checks = {name: report.checks[name] for name in CHECKS}
    return report
