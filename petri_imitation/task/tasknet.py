"""A learned task net: the Petri net, its place meanings, initial scenes and goal.

Conventions (``docs/task-learning.md``):

- one place per :class:`~petri_imitation.states.ObjectState`, id ``state.place_id()``
  (``red_CL_table``), name ``p1``, ``p2``, ... in order of discovery, ``meta["state"]`` its
  readable meaning and ``meta["object_state"]`` the state as a dict;
- one transition per distinct action effect, id ``t1``, ``t2``, ... in order of discovery,
  ``meta["action"]`` the action label (motion cluster), ``meta["block"]`` the block moved,
  ``meta["motion"]`` the exemplar motion model (JSON dict, see :mod:`.motions`),
  ``meta["instances"]`` how many demonstrated action instances it stands for;
- one token per block: a marking marks the place of each block's current state;
- the net's ``meta["task"]`` holds ``goal`` (list of goal place ids: the final scene),
  ``blocks``, ``initial_scenes`` (lists of place ids, one per demonstration) and
  ``positions_mm`` (each named position's x on the table, in mm, as the robot learned it).

The task net owns the one scene/marking codec of the package: :meth:`TaskNet.read` turns a
perceived scene into a marking and says which states it could not place; :meth:`TaskNet.scene`
turns a marking back into a scene.

Everything lives in the PetriNet's meta, so :func:`petri_imitation.pnml.dump` writes it and
:meth:`TaskNet.from_net` rebuilds the task from a loaded file.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from ..analysis import reachability_graph
from ..petrinet.marking import Marking
from ..petrinet.net import MarkingLike, PetriNet
from ..states import ObjectState, Scene, parse_place_id
from .errors import TaskError
from .planning import plan_to_goal

__all__ = ["SceneReading", "TaskNet", "state_meta", "state_from_meta"]


@dataclass(frozen=True)
class SceneReading:
    """A perceived scene read against a task net.

    ``marking``: one token in the place of each block's state the net has a place for;
    ``unplaced``: the states with no place in the net (unknown states), sorted by block;
    ``missing``: the task's blocks the scene does not hold (not seen, or unreadable).
    """

    marking: Marking
    unplaced: tuple[ObjectState, ...] = ()
    missing: tuple[str, ...] = ()

    @property
    def known(self) -> bool:
        """Every block of the task is in a state the net has a place for."""
        return not self.unplaced and not self.missing


def state_meta(state: ObjectState) -> dict[str, Any]:
    """The place meta of an object state: its meaning and the state as a dict."""
    return {
        "state": state.describe(),
        "object_state": {"block": state.block, "location": state.location, "support": state.support,
                         "aligned": state.aligned},
    }


def state_from_meta(place_id: str, meta: Mapping[str, Any]) -> ObjectState:
    """The object state a place stands for, from its meta (or, failing that, its id)."""
    data = meta.get("object_state")
    if isinstance(data, Mapping):
        try:
            return ObjectState(str(data["block"]), str(data["location"]), str(data["support"]),
                               aligned=bool(data["aligned"]))
        except (KeyError, ValueError) as exc:
            raise TaskError(f"place {place_id!r}: meta object_state {dict(data)!r} is not an object state: {exc}")\
                from None
    try:
        return parse_place_id(place_id)
    except ValueError as exc:
        raise TaskError(f"place {place_id!r} has no object_state meta and its id is not a state id") from exc


@dataclass
class TaskNet:
    """A task as a Petri net (see the module docstring for the conventions).

    ``net``: the PetriNet, initial marking = the first demonstration's initial scene;
    ``goal``: the goal place ids (one per block); ``initial_scenes``: each demonstration's
    initial scene as place ids.
    """

    net: PetriNet
    goal: tuple[str, ...]
    initial_scenes: tuple[tuple[str, ...], ...] = ()
    positions_mm: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for place_id in self.goal:
            if place_id not in self.net.places:
                raise TaskError(f"goal place {place_id!r} is not a place of net {self.net.id!r}")
        self.goal = tuple(sorted(self.goal))
        self.initial_scenes = tuple(tuple(sorted(s)) for s in self.initial_scenes)
        self.positions_mm = {str(k): float(v) for k, v in self.positions_mm.items()}
        self._states = {pid: state_from_meta(pid, p.meta) for pid, p in self.net.places.items()}
        self._by_state = {state: pid for pid, state in self._states.items()}

    # ------------------------------------------------------------------ meanings
    @property
    def blocks(self) -> tuple[str, ...]:
        """The blocks of the task, sorted."""
        return tuple(sorted({s.block for s in self._states.values()}))

    def state_of(self, place_id: str) -> ObjectState:
        """The object state place ``place_id`` stands for."""
        if place_id not in self._states:
            raise TaskError(f"{place_id!r} is not a place of the task net")
        return self._states[place_id]

    def place_of(self, state: ObjectState) -> str | None:
        """The place standing for ``state``, None when the net has none (an unknown state)."""
        return self._by_state.get(state)

    def meaning(self, place_id: str) -> str:
        """The readable meaning of a place."""
        return str(self.net.place(place_id).meta.get("state", self.state_of(place_id).describe()))

    # ------------------------------------------------------------------ markings
    def read(self, scene: Scene) -> SceneReading:
        """The marking of a perceived ``scene`` and what it could not place (the one codec).

        Raises TaskError when a scene entry is not its block's :class:`ObjectState`.
        """
        tokens = dict.fromkeys(self.net.place_ids, 0)
        unplaced = []
        for block in sorted(scene):
            state = scene[block]
            if not isinstance(state, ObjectState) or state.block != block:
                raise TaskError(f"scene entry {block!r} is {state!r}, not an ObjectState of block {block!r}")
            pid = self._by_state.get(state)
            if pid is None:
                unplaced.append(state)
            else:
                tokens[pid] += 1
        missing = tuple(b for b in self.blocks if b not in scene)
        return SceneReading(self.net.marking(tokens), tuple(unplaced), missing)

    def scene(self, marking: MarkingLike) -> dict[str, ObjectState]:
        """The scene a marking stands for; TaskError when a block has no token or several.

        A marking that names its places (of this net, or of an earlier, smaller net of the same
        task) is read by place id.
        """
        if isinstance(marking, Marking) and marking.place_ids is not None:
            marking = dict(marking.named())
        m = self.net.marking(marking)
        scene: dict[str, ObjectState] = {}
        for pid, count in m.named().items():
            state = self._states[pid]
            if count != 1 or state.block in scene:
                raise TaskError(f"marking {m.named()} does not hold exactly one token per block")
            scene[state.block] = state
        if set(scene) != set(self.blocks):
            missing = sorted(set(self.blocks) - set(scene))
            raise TaskError(f"marking {m.named()} leaves blocks {missing} without a state")
        return scene

    def with_net(self, net: PetriNet) -> TaskNet:
        """The same task over a grown net (e.g. extended by a learned correction)."""
        return replace(self, net=net)

    @property
    def goal_marking(self) -> Marking:
        """The goal as a full marking: one token in each goal place."""
        return self.net.marking(dict.fromkeys(self.goal, 1))

    def is_goal(self, marking: MarkingLike) -> bool:
        """True when ``marking`` is the goal marking."""
        return self.net.marking(marking) == self.goal_marking

    def plan(self, start: MarkingLike | None = None, *, max_states: int = 100_000) -> list[str] | None:
        """A shortest plan from ``start`` (default the initial marking) to the goal (see :mod:`.planning`)."""
        begin = self.net.initial_marking if start is None else start
        return plan_to_goal(self.net, begin, self.goal_marking, max_states=max_states)

    # ------------------------------------------------------------------ analysis
    def reachable_markings(self, *, max_states: int = 1_000_000) -> list[Marking]:
        """Every marking reachable from the initial marking (breadth-first order)."""
        g = reachability_graph(self.net, max_states=max_states)
        if not g.complete:
            raise TaskError(f"the task net has more than {max_states} reachable markings")
        return [g.marking(i) for i in range(g.n_states)]

    def dead_markings(self, *, max_states: int = 1_000_000) -> list[Marking]:
        """The reachable markings where no transition is enabled."""
        g = reachability_graph(self.net, max_states=max_states)
        if not g.complete:
            raise TaskError(f"the task net has more than {max_states} reachable markings")
        return [g.marking(int(i)) for i in g.dead_states()]

    # ------------------------------------------------------------------ tables
    def structure_rows(self) -> list[dict[str, Any]]:
        """One row per transition: id, action, block, input and output place sets (tables 5.3, 5.5, 5.6)."""
        rows = []
        for tid, transition in self.net.transitions.items():
            rows.append({
                "transition": tid,
                "action": transition.meta.get("action"),
                "effect": transition.meta.get("effect"),
                "block": transition.meta.get("block"),
                "inputs": sorted(self.net.preset(tid)),
                "outputs": sorted(self.net.postset(tid)),
                "self_loops": sorted(set(self.net.preset(tid)) & set(self.net.postset(tid))),
                "instances": transition.meta.get("instances", 1),
            })
        return rows

    def place_rows(self) -> list[dict[str, Any]]:
        """One row per place: name (p1, ...), id and meaning (tables 5.4, 5.7)."""
        return [{"place": p.label, "id": pid, "meaning": self.meaning(pid), "initial_tokens": p.tokens,
                 "goal": pid in self.goal} for pid, p in self.net.places.items()]

    # ------------------------------------------------------------------ persistence
    def to_net(self) -> PetriNet:
        """The PetriNet with the task stored in ``meta["task"]`` (what PNML writes)."""
        net = self.net.copy()
        net.meta["task"] = {"goal": list(self.goal), "blocks": list(self.blocks),
                            "initial_scenes": [list(s) for s in self.initial_scenes],
                            "positions_mm": dict(self.positions_mm)}
        return net

    @classmethod
    def from_net(cls, net: PetriNet) -> TaskNet:
        """The task of a net written by :meth:`to_net` (e.g. loaded from PNML)."""
        task = net.meta.get("task")
        if not isinstance(task, Mapping) or "goal" not in task:
            raise TaskError(f"net {net.id!r} carries no task (meta['task'] with a goal); was it written by "
                            "TaskNet.to_net?")
        clean = net.copy()
        clean.meta.pop("task", None)
        clean.meta.pop("pnml_report", None)
        scenes = tuple(tuple(s) for s in task.get("initial_scenes", ()))
        positions = task.get("positions_mm", {})
        if not isinstance(positions, Mapping):
            raise TaskError(f"net {net.id!r}: meta['task']['positions_mm'] is not a mapping of position to x mm")
        return cls(clean, tuple(task["goal"]), scenes, positions)
