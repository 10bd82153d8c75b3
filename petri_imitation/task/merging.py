"""PN generation over several demonstrations (thesis 5.2.2): merge task nets into one.

Each demonstration may be trained into a net of its own; merging identifies

- equal places: places standing for the same object state (same id, by the naming
  convention; a clash of meanings under one id is an error);
- equal transitions: transitions with the same input and the same output places (the same
  effect on the same conditions), whatever their ids in the separate nets.

Because a transition's arcs name only the moved block's states and its supports, two
demonstrations that order independent steps differently produce the *same* two
transitions, which the merged net then holds side by side: concurrent transitions, not
alternative branches. Transitions keep the ids of the first net they appear in; new ones
are numbered on (``t4``, ``t5``, ...) and places are renamed ``p1, p2, ...`` in order.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

from ..petrinet.compose import union
from ..petrinet.net import PetriNet
from .errors import TaskError
from .events import Observation
from .motions import Recogniser
from .tasknet import TaskNet
from .training import train

__all__ = ["merge_task_nets", "learn_task"]

_Key = tuple[frozenset[str], frozenset[str]]


def _key(net: PetriNet, tid: str) -> _Key:
    return frozenset(net.preset(tid)), frozenset(net.postset(tid))


def _renamed(task: TaskNet, known: dict[_Key, str], metas: dict[str, dict[str, Any]]) -> PetriNet:
    """``task.net`` with its transitions renamed to the ids of equal known transitions."""
    net = PetriNet(task.net.name, id=task.net.id)
    for pid, place in task.net.places.items():
        net.add_place(pid, place.tokens, name=place.name, capacity=place.capacity, meta=place.meta)
    for tid, transition in task.net.transitions.items():
        key = _key(task.net, tid)
        new_id = known.get(key)
        meta = copy.deepcopy(dict(transition.meta))
        if new_id is None:
            new_id = known[key] = f"t{len(known) + 1}"
            metas[new_id] = meta
        else:
            merged = metas[new_id]
            merged["instances"] = int(merged.get("instances", 1)) + int(meta.get("instances", 1))
            for demo in meta.get("demonstrations", []):
                if demo not in merged.setdefault("demonstrations", []):
                    merged["demonstrations"].append(demo)
        net.add_transition(new_id, meta=meta)
        for pid in sorted(key[0]):
            net.add_arc(pid, new_id)
        for pid in sorted(key[1]):
            net.add_arc(new_id, pid)
    return net


def _check_meanings(tasks: Sequence[TaskNet]) -> None:
    seen: dict[str, Any] = {}
    for task in tasks:
        for pid, place in task.net.places.items():
            meaning = place.meta.get("object_state")
            if seen.setdefault(pid, meaning) != meaning:
                raise TaskError(f"place {pid!r} means {seen[pid]} in one net and {meaning} in another")


def merge_task_nets(tasks: Sequence[TaskNet], *, name: str | None = None) -> TaskNet:
    """One task net summarising ``tasks`` (see the module docstring for what is identified).

    The initial marking is the first net's; every net's initial scenes are kept. All nets
    must have the same goal. TaskError otherwise, naming the net that differs.
    """
    if not tasks:
        raise TaskError("no task nets to merge")
    for k, task in enumerate(tasks[1:], start=2):
        if task.goal != tasks[0].goal:
            raise TaskError(f"task net {k} has goal {list(task.goal)}, the first {list(tasks[0].goal)}; "
                            "only nets of one task merge")
    _check_meanings(tasks)
    known: dict[_Key, str] = {}
    metas: dict[str, dict[str, Any]] = {}
    renamed = [_renamed(task, known, metas) for task in tasks]
    merged = union(*renamed, tokens="first", name=name or tasks[0].net.name)
    net = PetriNet(merged.name, id=merged.id)
    for k, (pid, place) in enumerate(merged.places.items(), start=1):
        net.add_place(pid, place.tokens, name=f"p{k}", capacity=place.capacity, meta=place.meta)
    for tid in sorted(merged.transition_ids, key=lambda t: int(t[1:])):
        net.add_transition(tid, meta=metas[tid])
    for arc in merged.arcs:
        net.add_arc(arc.source, arc.target, arc.weight)
    scenes = tuple(s for task in tasks for s in task.initial_scenes)
    return TaskNet(net, tasks[0].goal, scenes)


def learn_task(observations: Sequence[Observation], *, recognise: Recogniser | None = None,
               name: str = "task", positions_mm: Mapping[str, float] | None = None) -> TaskNet:
    """Train one net per demonstration (5.2.1), then merge them (5.2.2).

    ``positions_mm``: each named position's x on the table (mm), as the robot's perception
    learned them; the net keeps them so that the robot can place blocks there.
    """
    if not observations:
        raise TaskError("no observations to learn from")
    task = merge_task_nets([train([obs], recognise=recognise, name=name) for obs in observations], name=name)
    return replace(task, positions_mm=dict(positions_mm or {}))
