"""The fast symbolic world: true object states with scheduled faults, for sweeps (named so in every output).

:class:`SymbolicWorld` keeps each block's true :class:`~petri_imitation.states.ObjectState`.
Its body applies an action's target state; then the fault scheduled for that action, if any,
changes the outcome (a person interferes, a block slides or falls, a placement lands
misaligned). Its sensor shows the scene as symbols, except that a misaligned block on top
hides the block to its right (the thesis's tilted green block hid the blue one: blue is seen
at an unknown location ``"?"``), and that scheduled noise can corrupt one frame.
:class:`SymbolicPerception` reads those frames. :meth:`SymbolicWorld.correct` is the scripted
person who puts blocks into the states they should be in.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..states import LOCATIONS, ObjectState, Scene
from .protocols import Action, BlockView, Frame, Outcome, Percept

__all__ = ["Fault", "SymbolicBody", "SymbolicPerception", "SymbolicSensor", "SymbolicWorld", "occluded"]

Fault = Callable[[dict[str, ObjectState], dict[str, ObjectState], str], dict[str, ObjectState] | None]
"""A fault's effect: ``(scene_before, scene_after, transition) -> scene`` (None: leave the outcome)."""

Noise = Callable[[dict[str, ObjectState]], dict[str, ObjectState]]


def occluded(scene: Scene) -> dict[str, ObjectState]:
    """What a camera sees: a misaligned block on a support of two hides the right-hand one (location ``"?"``)."""
    seen = dict(scene)
    for state in scene.values():
        if not state.aligned and "+" in state.support:
            below = [scene[b] for b in state.support.split("+") if b in scene]
            if below:
                hidden = max(below, key=lambda s: LOCATIONS.index(s.location) if s.location in LOCATIONS else -1)
                seen[hidden.block] = ObjectState(hidden.block, "?", hidden.support, hidden.aligned)
    return seen


class SymbolicBody:
    """Applies actions to the world's true scene, then the fault scheduled for that action."""

    def __init__(self, world: SymbolicWorld) -> None:
        self.world = world

    def carry(self, action: Action) -> Outcome:
        world = self.world
        before = dict(world.scene)
        after = {**before, action.block: action.target}
        fault = world.faults.get(world.actions)
        world.actions += 1
        if fault is not None:
            changed = fault(before, after, action.transition)
            if changed is not None:
                after = changed
        world.scene = after
        return Outcome(True, detail={"block": action.block, "world": "symbolic"})


class SymbolicSensor:
    """Frames of symbols: the scene as a camera would show it (occlusion), with scheduled noise."""

    def __init__(self, world: SymbolicWorld) -> None:
        self.world = world

    def frame(self) -> Frame:
        world = self.world
        seen = occluded(world.scene)
        corrupt = world.noise.get(world.looks)
        index, world.looks = world.looks, world.looks + 1
        return Frame(index, float(index), symbols=corrupt(seen) if corrupt is not None else seen)


class SymbolicPerception:
    """Reads symbolic frames: each block in the state the frame shows, nothing hidden, all still."""

    def perceive(self, frame: Frame) -> Percept:
        symbols = frame.symbols or {}
        return Percept({b: BlockView(b, s) for b, s in symbols.items()}, (), True, frame.time_s, frame.index,
                       source="symbolic")


@dataclass
class SymbolicWorld:
    """True states of the blocks (see the module docstring).

    ``faults`` maps the index of an executed action to the fault that strikes it; ``noise`` the
    index of a frame to a corruption of that frame; ``person_blunders`` is how many wrong
    corrections the person makes before the right one; ``helps`` whether the person helps.
    """

    scene: dict[str, ObjectState]
    faults: Mapping[int, Fault] = field(default_factory=dict)
    noise: Mapping[int, Noise] = field(default_factory=dict)
    person_blunders: int = 0
    helps: bool = True
    actions: int = 0
    looks: int = 0
    corrections: list[dict[str, Any]] = field(default_factory=list)
    kind: str = "symbolic"

    def __post_init__(self) -> None:
        self.scene = dict(self.scene)
        self.body = SymbolicBody(self)
        self.sensor = SymbolicSensor(self)

    @property
    def time_s(self) -> float:
        return float(self.looks)

    def wait(self, seconds: float) -> None:
        """Nothing moves in a symbolic world by itself."""

    def truth(self) -> dict[str, ObjectState]:
        """The true scene: for scoring code only."""
        return dict(self.scene)

    def correct(self, target: Mapping[str, ObjectState]) -> dict[str, Any]:
        """The person corrects the error: each block not in its ``target`` state is put there.

        Raises LookupError when the person does not help or the blocks differ (one left the
        table). A blunder (``person_blunders`` > 0) knocks the first wrong block onto the table
        at L instead. Returns a record of what the person did.
        """
        if not self.helps or set(self.scene) != set(target):
            raise LookupError("no correction: the person cannot help with this")
        wrong = sorted(b for b in target if self.scene[b] != target[b])
        if self.person_blunders > 0 and wrong:
            self.person_blunders -= 1
            self.scene[wrong[0]] = ObjectState(wrong[0], "L", "table")
            record: dict[str, Any] = {"blocks": wrong[:1], "to": ["L"], "blunder": True}
        else:
            for b in wrong:
                self.scene[b] = target[b]
            record = {"blocks": wrong, "to": [target[b].place_id() for b in wrong], "blunder": False}
        record["path_mm"] = np.linspace(0.0, 1.0, 5).tolist()  # a token motion: the symbolic world has no hand
        self.corrections.append(record)
        return record
