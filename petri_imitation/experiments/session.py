"""The pipeline's steps as the demo and the experiments use them: watch a person, learn, run the robot.

- :func:`new_perception`: the robot's camera perception (:class:`~petri_imitation.vision.perceiver.CameraPerceiver`:
  its own calibration, the blocks, positions and object states learned from frames alone);
- :func:`learn_by_watching`: a person demonstrates a task in the world, filmed; the robot learns
  the task net from the frames alone (:func:`petri_imitation.task.watch.watch`);
- :func:`physical_world`: a fresh pymunk world staged in a scene, as an embodiment with the NAO
  arms (or a plain hand) and a camera;
- :func:`run_task`: the one executor carrying a task net out in a world through a copy of the
  learned perception, scored afterwards, optionally filmed.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..embodiment.mujoco.film import Film
from ..embodiment.physical import PhysicalWorld, frames_of
from ..embodiment.protocols import Embodiment, Perception
from ..recovery.executor import RecoveringExecutor, RunResult
from ..recovery.help import HelpProvider
from ..robot.executor import NaoRobot
from ..rules.runtime import Interrupt
from ..states import ObjectState
from ..task.tasknet import TaskNet
from ..task.watch import Watched, watch
from ..vision.perceiver import CameraPerceiver
from ..world.camera import Camera
from ..world.demonstrator import film_demonstrations
from ..world.episode import Episode, EpisodeRecorder
from ..world.layout import LOCATION_X_MM, BlockSpec, TaskDefinition
from ..world.staging import staged_world
from .base import ExperimentError
from .scoring import score_percepts, score_run

__all__ = ["EXECUTORS", "WORLDS", "Learned", "Scenario", "failure_causes", "failure_source", "intermediate_scenes",
           "learn_by_watching", "make_robot", "new_perception", "physical_world", "run_task"]

#: Who carries the blocks: the NAO arms through IK, or the world's own exact hand.
EXECUTORS = ("nao", "hand")
#: The physical worlds: the 2D pymunk world (default) and the 3D MuJoCo world (the ``[mujoco]`` extra).
WORLDS = ("physics", "mujoco")
#: Strength of the camera's perturbations (0 clean, 1 the full mix) in the demo and the experiments.
PERTURB = 0.5


def make_robot(executor: str, seed: int) -> NaoRobot | None:
    """``"nao"``: the NAO arms (IK seeded by ``seed``); ``"hand"``: None (the world's exact hand)."""
    if executor not in EXECUTORS:
        raise ExperimentError(f"executor must be one of {', '.join(EXECUTORS)}, not {executor!r}")
    return NaoRobot(random_state=seed) if executor == "nao" else None


def new_perception(seed: int) -> CameraPerceiver:
    """The robot's camera perception, not yet learned: it is told no block, colour, position or state."""
    return CameraPerceiver(random_state=seed)


@dataclass(frozen=True)
class Scenario:
    """A task as a person shows it: the start scene, the orders of placements that do it, where the
    blocks in their start state stand (x mm), and the blocks (None: the built-in ones)."""

    name: str
    start: Mapping[str, ObjectState]
    orders: Sequence[Sequence[Any]]
    home_x_mm: Mapping[str, float]
    specs: Mapping[str, BlockSpec] | None = None

    @classmethod
    def of(cls, definition: TaskDefinition) -> Scenario:
        """The scenario of a task definition of the catalogue: every order it allows."""
        return cls(definition.name, definition.initial_scene(), definition.orders(), definition.initial_x_mm)


@dataclass
class Learned:
    """What watching a task gave: the learned task (see :class:`~petri_imitation.task.watch.Watched`), the
    perception that learned it, the filmed episodes and how well the robot read them (scored)."""

    watched: Watched
    perception: CameraPerceiver
    episodes: Sequence[Episode | Film]
    perception_scores: list[dict[str, Any]]

    @property
    def task(self) -> TaskNet:
        return self.watched.task


def learn_by_watching(task: TaskDefinition | Scenario, *, demos: int, seed: int, fps: float = 6.0,
                      jitter_mm: float = 3.0, perturb: float = PERTURB, recognise: bool = True,
                      camera_fault: str | None = None, world: str = "physics") -> Learned:
    """A person demonstrates ``task`` ``demos`` times (cycling through its orders), filmed; the robot
    learns the task net from the frames alone. Scored against the truth afterwards. ``world``: where the
    person demonstrates, ``"physics"`` (2D) or ``"mujoco"`` (3D, filmed by its camera)."""
    scenario = task if isinstance(task, Scenario) else Scenario.of(task)
    if world == "mujoco":
        return _learn_in_3d(scenario, demos=demos, seed=seed, fps=fps, jitter_mm=jitter_mm, perturb=perturb,
                            recognise=recognise, camera_fault=camera_fault)
    if world not in WORLDS:
        raise ExperimentError(f"world must be one of {', '.join(WORLDS)}, not {world!r}")
    episodes = film_demonstrations(scenario.start, scenario.orders, home_x_mm=scenario.home_x_mm, demos=demos,
                                   seed=seed, jitter_mm=jitter_mm, perturb=perturb, fps=fps,
                                   camera_fault=camera_fault, specs=scenario.specs)
    perception = new_perception(seed)
    names = [f"{scenario.name}-demo{k + 1}" for k in range(demos)]
    watched = watch([frames_of(e) for e in episodes], perception, recognise=recognise, random_state=seed,
                    names=names, name=scenario.name)
    scores = [score_percepts(p, e, perception.positions_mm) for p, e in zip(watched.percepts, episodes, strict=True)]
    return Learned(watched, perception, episodes, scores)


def _learn_in_3d(scenario: Scenario, *, demos: int, seed: int, fps: float, jitter_mm: float, perturb: float,
                 recognise: bool, camera_fault: str | None) -> Learned:
    """:func:`learn_by_watching` in the 3D world: the same watch and learn path on the 3D camera's frames."""
    from ..embodiment.mujoco.person import film_demonstrations_3d

    films = film_demonstrations_3d(scenario.start, scenario.orders, home_x_mm=scenario.home_x_mm, demos=demos,
                                   seed=seed, jitter_mm=jitter_mm, perturb=perturb, fps=fps,
                                   camera_fault=camera_fault, specs=scenario.specs)
    perception = new_perception(seed)
    names = [f"{scenario.name}-demo{k + 1}" for k in range(demos)]
    watched = watch([f.frames for f in films], perception, recognise=recognise, random_state=seed, names=names,
                    name=scenario.name)
    scores = [score_percepts(p, f, perception.positions_mm) for p, f in zip(watched.percepts, films, strict=True)]
    return Learned(watched, perception, films, scores)


def physical_world(scene: Mapping[str, ObjectState], home_x_mm: Mapping[str, float], *, seed: int,
                   executor: str = "nao", jitter_mm: float = 3.0, perturb: float = PERTURB,
                   specs: Mapping[str, BlockSpec] | None = None, camera_fault: str | None = None,
                   positions_mm: Mapping[str, float] | None = None, **faults: Any) -> PhysicalWorld:
    """A fresh world standing in ``scene`` (blocks at home stand at ``home_x_mm``), seeded jitter, as an
    embodiment with the robot of ``executor`` and a camera; ``faults`` go to :class:`PhysicalWorld`.

    ``positions_mm``: x of the scene's position names when they are not the built-in layout's (e.g. a
    learned net's ``positions_mm``: the person sets the blocks there).
    """
    own_names = any(s.location not in LOCATION_X_MM for s in scene.values())
    where = dict(positions_mm) if positions_mm and own_names else dict(LOCATION_X_MM)
    world = staged_world(dict(scene), where, dict(home_x_mm), jitter_mm=jitter_mm,
                         random_state=seed, specs=dict(specs) if specs is not None else None)
    camera = Camera(perturb=perturb, random_state=seed, fault=camera_fault)
    names = {**LOCATION_X_MM, **dict(positions_mm or {})}  # the person knows both names of a position
    return PhysicalWorld(world, robot=make_robot(executor, seed), camera=camera, random_state=seed,
                         location_x_mm=names, **faults)


def run_task(task: TaskNet, world: Embodiment, perception: Perception, *, helper: HelpProvider | None = None,
             film: bool = False, max_actions: int | None = None, interrupts: Sequence[Interrupt] = (),
             failed_actions: str = "stop") -> tuple[RunResult, Episode | Film | None]:
    """Carry ``task`` out in ``world`` through a copy of ``perception`` (each run starts from what was
    learned); the result scored; the run filmed by a second camera when ``film`` (physical worlds).
    ``interrupts`` and ``failed_actions`` go to the executor (execution rules; a failed action's recovery)."""
    seen = copy.deepcopy(perception)
    reset = getattr(seen, "reset", None)
    if callable(reset):
        reset()
    recorder = None
    if film and isinstance(world, PhysicalWorld):
        recorder = EpisodeRecorder(world.world, Camera(perturb=0.0, random_state=1), max_frames=20_000).start()
    if film and world.kind == "mujoco":
        return _run_filmed_3d(task, world, seen, helper=helper, max_actions=max_actions, interrupts=interrupts,
                              failed_actions=failed_actions)
    try:
        result = RecoveringExecutor(task, helper=helper, max_actions=max_actions, interrupts=interrupts,
                                    failed_actions=failed_actions).run(world, seen)
    finally:
        episode = recorder.stop() if recorder is not None else None
    return score_run(result, world), episode


def _run_filmed_3d(task: TaskNet, world: Embodiment, perception: Perception, *, helper: HelpProvider | None,
                   max_actions: int | None, interrupts: Sequence[Interrupt] = (),
                   failed_actions: str = "stop") -> tuple[RunResult, Film]:
    """:func:`run_task` in the 3D world, filmed by a second, clean camera (its film instead of an episode)."""
    from ..embodiment.mujoco.world import MujocoWorld

    assert isinstance(world, MujocoWorld)
    with world.film() as recorder:
        result = RecoveringExecutor(task, helper=helper, max_actions=max_actions, interrupts=interrupts,
                                    failed_actions=failed_actions).run(world, perception)
    recorder.camera.close()
    return score_run(result, world), recorder.film


def intermediate_scenes(task: TaskNet) -> list[dict[str, ObjectState]]:
    """The scene of every reachable marking but the initial one and the goal (table 5.8's subset starts)."""
    return [task.scene(m) for m in task.reachable_markings()[1:] if not task.is_goal(m)]


def failure_source(row: Mapping[str, Any]) -> str:
    """Where a failed run went wrong: ``perception`` (the robot saw the goal, the world is not in it),
    ``arm`` (an action could not be carried out), ``planning`` (no plan), ``execution`` (an action
    left the world in a state the net does not know, and nobody was asked)."""
    reason = str(row.get("reason", ""))
    if row.get("reached_goal"):
        return "perception"
    if "grasp" in reason or "carried out" in reason:
        return "arm"
    if "plan" in reason:
        return "planning"
    return "execution"


def failure_causes(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The runs that missed the goal, each with its cause and where it came from (:func:`failure_source`)."""
    out = []
    for row in rows:
        if row.get("world_at_goal"):
            continue
        reason, source = str(row.get("reason", "")), failure_source(row)
        out.append({**{k: row.get(k) for k in ("kind", "seed", "start", "fired")}, "cause": reason, "source": source})
    return out
