"""A plan's task net in the robot's own words: blocks by the colours it sees, spots by its positions.

A net from ``petri-imitation plan`` names blocks by the problem's letters (``a``, ``b``) and
the table by the world's spots (``L``, ``CL``, ``CR``, ``R``). The robot's camera perception
names blocks by their colour and positions by what it learned (``L2``, ``L1``, ``R1``, ...).
:func:`in_robot_words` renames every object state of the net, its goal and its initial scene
(``blocks``: letter -> colour; ``spots``: spot -> the robot's position name) and gives the net
the positions' x (mm) the robot places blocks at. The net's structure is unchanged: place
``a_CL_table`` becomes ``blue_L1_table``, transition ids and arcs stay.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

from ..petrinet.net import PetriNet
from ..states import TABLE, ObjectState
from ..task.tasknet import TaskNet, state_meta
from .errors import PlanningError

__all__ = ["in_robot_words", "renamed_state"]


def renamed_state(state: ObjectState, blocks: Mapping[str, str], spots: Mapping[str, str]) -> ObjectState:
    """``state`` with its block, its supports and its location in the robot's words."""
    def block(name: str) -> str:
        if name not in blocks:
            raise PlanningError(f"block {name!r} of the plan has no name in the robot's words "
                                f"(named: {', '.join(sorted(blocks)) or 'none'})")
        return blocks[name]

    if state.location not in spots:
        raise PlanningError(f"spot {state.location!r} of the plan has no position in the robot's words "
                            f"(named: {', '.join(sorted(spots)) or 'none'})")
    support = TABLE if state.support == TABLE else "+".join(sorted(block(s) for s in state.support.split("+")))
    return replace(state, block=block(state.block), location=spots[state.location], support=support)


def in_robot_words(task: TaskNet, blocks: Mapping[str, str], spots: Mapping[str, str],
                   positions_mm: Mapping[str, float]) -> TaskNet:
    """The plan ``task`` renamed (see the module docstring); ``positions_mm``: x of the robot's positions, mm.

    Raises PlanningError when a block or spot of the plan has no name, two blocks or two spots
    get one name, or a spot's position has no x.
    """
    if len(set(blocks.values())) != len(blocks):
        raise PlanningError(f"two blocks of the plan get the same name in the robot's words: {dict(blocks)}")
    missing = sorted(s for s in set(spots.values()) if s not in positions_mm)
    if missing:
        raise PlanningError(f"the robot's positions {missing} have no x in positions_mm")
    net = task.net
    states = {pid: renamed_state(task.state_of(pid), blocks, spots) for pid in net.place_ids}
    ids = {pid: state.place_id() for pid, state in states.items()}
    used = {task.state_of(pid).location for pid in net.place_ids}
    merged = sorted(s for s in used if [spots[o] for o in used].count(spots[s]) > 1)
    if merged:
        raise PlanningError(f"spots {merged} of the plan fall on one position of the robot; it could not tell "
                            "them apart")
    new = PetriNet(net.name, id=net.id)
    new.meta = dict(net.meta)
    for pid, place in net.places.items():
        meta = dict(place.meta) | state_meta(states[pid])
        new.add_place(ids[pid], place.tokens, name=place.name, meta=meta)
    for tid, transition in net.transitions.items():
        meta = dict(transition.meta)
        if "block" in meta:
            meta["block"] = blocks.get(str(meta["block"]), meta["block"])
        if isinstance(meta.get("move"), Mapping):
            meta["move"] = {k: blocks.get(str(v), v) for k, v in meta["move"].items()}
        new.add_transition(tid, name=transition.name, meta=meta)
    for arc in net.arcs:
        source = ids.get(arc.source, arc.source)
        target = ids.get(arc.target, arc.target)
        new.add_arc(source, target, arc.weight)
    new.meta["words"] = {"blocks": dict(blocks), "spots": dict(spots)}
    return TaskNet(new, tuple(ids[p] for p in task.goal), tuple(tuple(ids[p] for p in s) for s in task.initial_scenes),
                   {spots[s]: float(positions_mm[spots[s]]) for s in sorted(used)})
