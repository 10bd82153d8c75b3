"""Learning from a correction: extend the task net with the error's states, its failing outcome and the fix.

Given the scene of an unknown error and the scene after a person corrected it, the net
grows as in the thesis's figures 6.5 and 6.6:

- a place for each object state of the error (and of the corrected scene) the net has no
  place for (its meaning in ``meta["state"]``);
- a *failure-outcome* transition beside the action that failed (``t3fail`` beside ``t3``,
  which plays the thesis's ``t3success``): it has the failed action's inputs, plus the
  places of any other block the error changed, and leads from the marking before the
  action to the error marking (``meta["kind"] = "failure_outcome"``; it is what the
  world did, never an action the robot plans);
- a *correction* transition (``t4``, the next free ``t<n>``) from the error marking to the
  corrected one: its inputs are the error's places that the correction changes, its
  outputs the corrected places; it carries the demonstrated motion (``meta["motion"]``)
  and the blocks it moves (``meta["moves"]``), which is what the robot replays.

The subnet is fused into the net by :func:`petri_imitation.union` (shared place ids).
When the correction comes as a separate demonstration, outside any run, the failed
action and the marking before it are found from the net: the reachable marking and
enabled action whose expected outcome differs least from the error
(:func:`locate_failure`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from ..analysis import reachability_graph
from ..petrinet.compose import union
from ..petrinet.marking import Marking
from ..petrinet.net import PetriNet
from ..states import ObjectState, Scene
from ..task.planning import FAILURE_OUTCOME, is_failure_outcome, planning_net
from .errors import RecoveryError

__all__ = ["Extension", "extend_with_correction", "locate_failure", "next_transition_id"]


@dataclass
class Extension:
    """A proposed extension: the extended net and what was added.

    ``net``: the extended net (the old one is unchanged); ``subnet``: the part fused in;
    ``failure``: the failure-outcome transition's id (None when the error needed none,
    i.e. it was already reachable); ``correction``: the correction transition's id;
    ``new_places``: ids of the places added; ``error``, ``target``: the error marking and
    the corrected marking, of the extended net; ``failed``: the action that failed.
    """

    net: PetriNet
    subnet: PetriNet
    failure: str | None
    correction: str
    new_places: list[str]
    error: Marking
    target: Marking
    failed: str | None

    def to_dict(self) -> dict:
        return {"failure": self.failure, "correction": self.correction, "failed": self.failed,
                "new_places": self.new_places, "error": dict(self.error.named()), "target": dict(self.target.named()),
                "places": len(self.net.place_ids), "transitions": len(self.net.transition_ids)}


def next_transition_id(net: PetriNet) -> str:
    """The next free ``t<n>``: one above the largest ``n`` among the net's ``t<n>`` transitions."""
    numbers = [int(m[1]) for t in net.transition_ids if (m := re.fullmatch(r"t(\d+)", t))]
    return f"t{max(numbers, default=0) + 1}"


def _failure_id(net: PetriNet, failed: str) -> str:
    candidate, k = f"{failed}fail", 2
    while candidate in net.transitions:
        candidate, k = f"{failed}fail{k}", k + 1
    return candidate


def _places(scene: Scene) -> dict[str, ObjectState]:
    return {scene[b].place_id(): scene[b] for b in sorted(scene)}


def _marked(net: PetriNet, marking: Marking) -> set[str]:
    return {p for p, n in zip(net.place_ids, marking.tokens, strict=True) if n}


def _state_distance(a: ObjectState, b: ObjectState) -> float:
    """How far apart two states of one block are: 1 per differing location or support, 0.5 for alignment."""
    return (a.location != b.location) + (a.support != b.support) + 0.5 * (a.aligned != b.aligned)


def _scene_distance(net: PetriNet, marking: Marking, error: dict[str, ObjectState]) -> float:
    from ..states import parse_place_id

    outcome = {s.block: s for s in (parse_place_id(p) for p in _marked(net, marking))}
    return sum(_state_distance(outcome[s.block], s) if s.block in outcome else 2.0 for s in error.values())


def locate_failure(net: PetriNet, error_scene: Scene, *, max_states: int = 100_000) -> tuple[str, Marking]:
    """Where an error seen outside a run belongs: the action and the marking before it.

    Among the reachable markings ``B`` and the actions ``t`` enabled in them, the pair whose
    expected outcome ``fire(B, t)`` is nearest the error: per block, 1 for a different
    location, 1 for a different support, 0.5 for a different alignment (first in
    breadth-first order on ties). Needs object-state place ids
    (:meth:`~petri_imitation.states.ObjectState.place_id`). Raises :class:`RecoveryError`
    when the net has no action.
    """
    error = _places(error_scene)
    plan = planning_net(net)
    graph = reachability_graph(plan, max_states=max_states)
    best: tuple[float, str, Marking] | None = None
    try:
        for s in range(graph.n_states):
            for t, s2 in graph.successors(s):
                score = _scene_distance(plan, graph.marking(s2), error)
                if best is None or score < best[0]:
                    best = (score, t, net.marking(dict(graph.marking(s).named())))
    except ValueError as exc:
        raise RecoveryError(f"cannot place the correction in net {net.id!r}: {exc}") from None
    if best is None:
        raise RecoveryError(f"net {net.id!r} has no enabled action to attach the error to")
    return best[1], best[2]


def _place_meta(state: ObjectState) -> dict[str, Any]:
    """The task layer's place meta: the meaning, and the state as a dict."""
    return {"state": state.describe(), "block": state.block,
            "object_state": {"block": state.block, "location": state.location, "support": state.support,
                             "aligned": state.aligned}}


def _add_places(sub: PetriNet, net: PetriNet, states: dict[str, ObjectState]) -> list[str]:
    """Places for the states (new ones named ``p<n>`` after the net's, when its places are named so)."""
    added: list[str] = []
    numbered = [int(m[1]) for p in net.places.values() if p.name and (m := re.fullmatch(r"p(\d+)", p.name))]
    for pid, state in states.items():
        if pid in net.places:
            if pid not in sub.places:
                sub.add_place(pid, 0, name=net.place(pid).name, meta=dict(net.place(pid).meta))
            continue
        if pid not in sub.places:
            name = f"p{max(numbered) + 1 + len(added)}" if numbered else None
            sub.add_place(pid, 0, name=name, meta=_place_meta(state))
            added.append(pid)
    return added


def _add_transition(sub: PetriNet, tid: str, inputs: set[str], outputs: set[str], meta: dict[str, Any]) -> None:
    sub.add_transition(tid, meta=meta)
    for p in sorted(inputs):
        sub.add_arc(p, tid)
    for p in sorted(outputs):
        sub.add_arc(tid, p)


def _moves(before: dict[str, ObjectState], after: dict[str, ObjectState]) -> dict[str, str]:
    was = {s.block: s for s in before.values()}
    return {s.block: pid for pid, s in after.items() if was.get(s.block) != s}


def _failure_arcs(net: PetriNet, failed: str, before: set[str], error: set[str]) -> tuple[set[str], set[str]]:
    """Inputs ``I = pre(t) ∪ (B \\ E)`` and outputs ``O = (I ∩ E) ∪ (E \\ B)``, so ``B - I + O = E``."""
    inputs = set(net.preset(failed)) | (before - error)
    return inputs, (inputs & error) | (error - before)


def _check_before(net: PetriNet, failed: str, before: Marking) -> None:
    if failed not in net.transitions:
        raise RecoveryError(f"failed transition {failed!r} is not in net {net.id!r}")
    if is_failure_outcome(net, failed):
        raise RecoveryError(f"{failed!r} is a failure outcome, not an action")
    if not net.is_enabled(before, failed):
        raise RecoveryError(f"failed transition {failed!r} is not enabled in the marking before it, {before}")


def extend_with_correction(
    net: PetriNet,
    error_scene: Scene,
    corrected_scene: Scene,
    *,
    failed: str | None = None,
    before: Marking | None = None,
    motion: Any = None,
    correction_id: str | None = None,
) -> Extension:
    """Extend ``net`` so the error becomes known and its correction an action (module docstring).

    Parameters
    ----------
    net : PetriNet
        The task net in use (not changed).
    error_scene, corrected_scene : Scene
        What the robot saw after the failed action, and after the person's correction.
    failed, before : str and Marking, optional
        The action that failed and the marking it fired from; both found by
        :func:`locate_failure` when not given (a correction shown outside a run).
    motion : any, optional
        The demonstrated correction's motion model, stored in the correction's ``meta["motion"]``.
    correction_id : str, optional
        Id of the correction transition (default: :func:`next_transition_id`).
    """
    if (failed is None) != (before is None):
        raise RecoveryError("give both the failed transition and the marking before it, or neither")
    if failed is None or before is None:
        failed, before = locate_failure(net, error_scene)
    before = net.marking(before)
    _check_before(net, failed, before)
    err_states, fix_states = _places(error_scene), _places(corrected_scene)
    if set(err_states) == set(fix_states):
        raise RecoveryError("the corrected scene is the error scene: the correction changed nothing")
    sub = PetriNet(f"{net.id}_recovery")
    new_places = _add_places(sub, net, {**err_states, **fix_states})
    before_set, err_set = _marked(net, before), set(err_states)
    failure: str | None = None
    if new_places or not _reachable(net, err_set):
        failure = _failure_id(net, failed)
        for p in before_set | set(net.preset(failed)):
            if p not in sub.places:
                sub.add_place(p, 0, name=net.place(p).name, meta=dict(net.place(p).meta))
        inputs, outputs = _failure_arcs(net, failed, before_set, err_set)
        _add_transition(sub, failure, inputs, outputs,
                        {"kind": FAILURE_OUTCOME, "of": failed, "action": f"{failed} fails"})
    cid = correction_id or next_transition_id(net)
    moves = _moves(err_states, fix_states)
    meta: dict[str, Any] = {"action": f"correction of {failure or failed}", "moves": moves, "motion": motion,
                            "kind": "correction", "corrects": failure or failed}
    watched = motion.get("block") if isinstance(motion, dict) else None
    if watched in moves or len(moves) == 1:
        meta["block"] = watched if watched in moves else next(iter(moves))  # the block the correction moves
    _add_transition(sub, cid, err_set - set(fix_states), set(fix_states) - err_set, meta)
    extended = union(net, sub, tokens="first")
    error = extended.marking(dict.fromkeys(err_set, 1))
    target = extended.marking(dict.fromkeys(fix_states, 1))
    return Extension(extended, sub, failure, cid, new_places, error, target, failed)


def _reachable(net: PetriNet, places: set[str]) -> bool:
    if not places <= set(net.place_ids):
        return False
    graph = reachability_graph(net, max_states=100_000)
    return graph.index_of(net.marking(dict.fromkeys(places, 1))) is not None
