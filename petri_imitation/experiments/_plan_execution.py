"""Plan nets carried out in the block world, as learned nets are: the one executor, camera and NAO arms.

For a PDDL block-stacking problem:

1. **the plan**: :func:`petri_imitation.planning.build.plan_from_pddl` solves it (unified-planning)
   and writes it as a task net (``form="task"``), and in PNP's form for the rules' checks;
2. **the world**: the blocks, painted in the problem's colours (:func:`~petri_imitation.task.blocksworld.coloured`),
   stand on the table's spots as the problem starts (:func:`~.session.physical_world`, NAO arms);
3. **the robot's eyes**: the robot looks at the start scene (``looks`` frames) and learns its
   perception from those frames alone (:class:`~petri_imitation.vision.perceiver.CameraPerceiver`);
   it is told where the table's spots are (a position for each it does not see a block on);
4. **the plan in the robot's words** (:func:`petri_imitation.planning.words.in_robot_words`): the
   problem's blocks by their colours (:func:`world_plan`), the spots by the robot's positions
   (:func:`robot_plan`);
5. **the run**: :func:`~.session.run_task` (the one executor), with the accepted execution rules
   as interrupts, scored against the world's truth afterwards.

A person may interfere (:func:`interference`): right after plan step ``k`` the person moves the
block that step moved to a free table spot (``displace``: a state the plan net has no place
for) or back where it was (``undo``: a marking the net knows). The rules are verified on the
PNP plan (:func:`petri_imitation.rules.add_rules`) before they act; a refused rule is reported
with its witness and not used. A learned net of the same problem (:func:`~._blocksworld_study.learn_problem`:
the person demonstrates the plan, filmed) runs with the same interference and recovers
through its net, or through the person's help (``helper``).
"""

from __future__ import annotations

import copy
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ..embodiment.physical import PhysicalWorld
from ..petrinet.net import PetriNet
from ..planning.build import Planned, plan_from_pddl
from ..planning.pddl import DEFAULT_PLANNER
from ..planning.words import in_robot_words
from ..recovery.help import person_help
from ..rules import Rule, RulesResult, add_rules
from ..rules.runtime import RuleInterrupts
from ..states import TABLE, ObjectState
from ..task.blocksworld import SPOTS, Problem, block_specs, coloured, initial_scene, read_problem
from ..task.tasknet import TaskNet
from ..vision.perceiver import CameraPerceiver
from ..vision.positions import PositionSettings, add_position, nearest_position
from ..world.layout import LOCATION_X_MM, nearest_location
from .base import ExperimentError
from .session import new_perception, physical_world, run_task

__all__ = ["INTERFERENCES", "PlanSetup", "domain_of", "interference", "prepare", "robot_eyes", "robot_plan",
           "problems_in", "restart_rules", "run_learned", "run_plan", "summary", "verified_rules", "world_plan"]

#: How a person interferes right after a plan step: moves the step's block to a free spot, or back.
INTERFERENCES = ("displace", "undo")


def domain_of(problem: Path) -> Path:
    """The domain file of a PDDL problem: ``domain.pddl`` beside it, else the one under the problem's
    folder (or its subfolders) whose ``(define (domain NAME))`` is the problem's ``(:domain NAME)``."""
    beside = problem.parent / "domain.pddl"
    if beside.is_file():
        return beside
    wanted = re.search(r"\(:domain\s+([^\s)]+)", problem.read_text(encoding="utf-8"), re.IGNORECASE)
    if wanted is None:
        raise ExperimentError(f"{problem}: no (:domain NAME) in the problem")
    for path in sorted(problem.parent.rglob("domain*.pddl")):
        found = re.search(r"\(domain\s+([^\s)]+)", path.read_text(encoding="utf-8"), re.IGNORECASE)
        if found and found[1].lower() == wanted[1].lower():
            return path
    raise ExperimentError(f"{problem}: no domain file for domain {wanted[1]!r} under {problem.parent}")


@dataclass
class PlanSetup:
    """A problem planned for the world: the ``planned`` task net, its ``pnp`` form, the coloured
    ``problem``, ``colours`` (the plan's block letters -> colours), the ``start`` scene (world spots)."""

    name: str
    planned: Planned
    pnp: PetriNet
    problem: Problem
    colours: dict[str, str]
    start: dict[str, ObjectState]

    @property
    def task(self) -> TaskNet:
        assert self.planned.task is not None
        return self.planned.task

    @property
    def home_x_mm(self) -> dict[str, float]:
        return {b: LOCATION_X_MM[s.location] for b, s in self.start.items() if s.on_table}


def prepare(problem_path: Path, domain: Path | None = None, *, planner: str = DEFAULT_PLANNER) -> PlanSetup:
    """Plan ``problem_path`` (domain found by :func:`domain_of` when not given), as a task net and a PNP net."""
    domain = domain or domain_of(problem_path)
    planned = plan_from_pddl(domain, problem_path, planner=planner, form="task")
    pnp = plan_from_pddl(domain, problem_path, planner=planner, form="pnp").net
    if planned.task is None or not planned.task.net.transition_ids:
        raise ExperimentError(f"{problem_path}: the goal holds at the start; there is no plan to carry out")
    letters = read_problem(problem_path)
    painted = coloured(letters)
    colours = dict(zip(letters.blocks, painted.blocks, strict=True))
    start = {colours[b]: replace(s, block=colours[b], support=colours.get(s.support, s.support))
             for b, s in initial_scene(letters).items()}
    name = f"{problem_path.parent.name}/{problem_path.stem}"
    return PlanSetup(name, planned, pnp, painted, colours, start)


def robot_eyes(world: PhysicalWorld, *, seed: int, looks: int = 12, spots: Sequence[str] = SPOTS) -> CameraPerceiver:
    """The robot's perception, learned from ``looks`` frames of the start scene (1/6 s apart), told the
    table's ``spots``: a position at each spot's x where it has none (see the module docstring)."""
    frames = []
    for _ in range(looks):
        frames.append(world.sensor.frame())
        world.wait(1 / 6)
    eyes = new_perception(seed).fit(frames)
    settings = eyes.positions or PositionSettings()
    for spot in spots:
        if nearest_position(eyes.positions_, LOCATION_X_MM[spot], settings) is None:
            eyes.positions_ = add_position(eyes.positions_, LOCATION_X_MM[spot], settings)
    return eyes.reset()


def robot_plan(task: TaskNet, eyes: CameraPerceiver) -> TaskNet:
    """A task net in the world's words (:func:`world_plan`) in the robot's: each spot by the robot's
    position at its x. Raises ExperimentError for a spot the robot has no position for."""
    settings = eyes.positions or PositionSettings()
    spots = {}
    for spot in sorted({task.state_of(p).location for p in task.net.place_ids}):
        name = nearest_position(eyes.positions_, LOCATION_X_MM[spot], settings) if spot in LOCATION_X_MM else None
        if name is None:
            raise ExperimentError(f"the robot has no position for spot {spot!r}")
        spots[spot] = name
    return in_robot_words(task, {b: b for b in task.blocks}, spots, eyes.positions_mm)


def verified_rules(setup: PlanSetup, rules: Sequence[Rule]) -> RulesResult:
    """``rules`` added to the PNP form of the plan, each verified (refused ones are not added)."""
    return add_rules(setup.pnp, list(rules))


def _world_spot(task: TaskNet, state: ObjectState) -> str:
    x = task.positions_mm.get(state.location, LOCATION_X_MM.get(state.location))
    return state.location if x is None else nearest_location(x)


def interference(task: TaskNet, step: int, kind: str) -> tuple[str, dict[str, ObjectState]]:
    """The block plan step ``step`` (0-based) of ``task``'s plan moves, and the scene a person leaves
    right after that step (see the module docstring); the scene in the task's words, a free spot
    by the world's name."""
    if kind not in INTERFERENCES:
        raise ExperimentError(f"interference must be one of {', '.join(INTERFERENCES)}, not {kind!r}")
    plan = task.plan()
    if plan is None or not 0 <= step < len(plan):
        raise ExperimentError(f"plan step {step} does not exist: the plan has {len(plan or [])} steps")
    marking = task.net.initial_marking
    for t in plan[:step]:
        marking = task.net.fire(marking, t)
    before = task.scene(marking)
    after = task.scene(task.net.fire(marking, plan[step]))
    block = next(b for b in sorted(after) if after[b] != before[b])
    scene = dict(after)
    if kind == "undo":
        scene[block] = before[block]
        return block, scene
    towers = {_world_spot(task, s) for b, s in after.items() if s.support == TABLE and b != block}
    known = {_world_spot(task, task.state_of(p)) for p in task.net.place_ids
             if task.state_of(p).block == block and task.state_of(p).support == TABLE}
    free = [s for s in ("R", "L", "CR", "CL") if s not in towers]
    if not free:
        raise ExperimentError(f"no free table spot to put {block!r} on after step {step}")
    unknown = [s for s in free if s not in known]
    scene[block] = ObjectState(block, (unknown or free)[0], TABLE)
    return block, scene


def _row(result: Any, **extra: Any) -> dict[str, Any]:
    row = result.to_dict()
    events = row.pop("events")
    done = bool(result.world_at_goal) and result.reached_goal
    return {**extra, **row, "goal_reached": bool(result.world_at_goal), "cause": None if done else result.reason,
            "events": [e for e in events if e["kind"] not in ("fired", "perception_noise")]}


def _interfering(task: TaskNet, step: int, interfere: str | None) -> tuple[dict[str, Any], dict[str, Any]]:
    """What the row says of the person's interference with ``task`` at plan step ``step`` (nothing when
    ``interfere`` is None), and the world's fault that stages it (the scene the person leaves)."""
    if interfere is None:
        return {}, {}
    block, scene = interference(task, step, interfere)
    person = {"interference": interfere, "step": step, "block": block, "leaves": scene[block].describe()}
    return person, {"arrange": {step: scene}}


def world_plan(setup: PlanSetup) -> TaskNet:
    """The plan's task net in the world's words (colours, the world's spot names): what the person sees."""
    return in_robot_words(setup.task, setup.colours, {s: s for s in SPOTS}, LOCATION_X_MM)


def run_plan(setup: PlanSetup, *, seed: int, executor: str = "nao", interfere: str | None = None, step: int = 0,
             rules: Sequence[Rule] = ()) -> dict[str, Any]:
    """Carry the plan out in a fresh world through the camera (see the module docstring); one JSON row."""
    person, faults = _interfering(world_plan(setup), step, interfere)
    world = physical_world(setup.start, setup.home_x_mm, seed=seed, executor=executor, jitter_mm=2.0,
                           specs=block_specs(setup.problem), **faults)
    eyes = robot_eyes(world, seed=seed)
    task = robot_plan(world_plan(setup), eyes)
    interrupts = RuleInterrupts(list(rules))
    interrupts.check(task.net.place_ids)
    result, _ = run_task(task, world, eyes, interrupts=[interrupts] if rules else ())
    return _row(result, net="plan", problem=setup.name, seed=seed, rules=[r.text() for r in rules], **person)


def run_learned(setup: PlanSetup, *, seed: int, executor: str = "nao", interfere: str | None = None,
                step: int = 0, learned: tuple[TaskNet, CameraPerceiver] | None = None) -> dict[str, Any]:
    """The same problem learned by watching the person do it, carried out with the same interference;
    recovery through the net, the person helping with an error it does not know."""
    from ._blocksworld_study import learn_problem

    task, eyes = learned if learned is not None else learn_problem(setup.problem, seed=seed)[:2]
    person, faults = _interfering(task, step, interfere)
    world = physical_world(task.scene(task.net.initial_marking), setup.home_x_mm, seed=seed, executor=executor,
                           jitter_mm=2.0, specs=block_specs(setup.problem), positions_mm=task.positions_mm, **faults)
    result, _ = run_task(task, world, copy.deepcopy(eyes), helper=person_help(world))
    return _row(result, net="learned", problem=setup.name, seed=seed, **person)


def restart_rules(task: TaskNet, step: int, ending: str = "restart_action") -> list[Rule]:
    """The rule that repairs a block put where the plan has no place for it during plan step ``step``:
    ``*if* unknown_state *during* ACTION *do* ENDING``, ACTION the step's last PNP name."""
    plan = task.plan() or []
    names = [str(n) for n in task.net.transition(plan[step]).meta.get("pnp", ())] if step < len(plan) else []
    if not names:
        raise ExperimentError(f"plan step {step} has no PNP name to write a rule for")
    return [Rule("unknown_state", names[-1], ending, where=f"rule for step {step}")]


def problems_in(folder: Path) -> list[Path]:
    """Every PDDL problem under ``folder`` (files not named ``domain*``), sorted."""
    return sorted(p for p in folder.rglob("*.pddl") if not p.name.startswith("domain"))


def summary(rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """How many runs reached the goal (the world in the goal scene and the robot seeing it), and each
    failure's cause (the robot's reason to stop; ``world_at_goal`` says whether the world got there anyway)."""
    failed = [r for r in rows if not (r["goal_reached"] and r["reached_goal"])]
    return {"runs": len(rows), "reached": len(rows) - len(failed),
            "failures": [{"problem": r["problem"], "net": r["net"], "seed": r["seed"],
                          "interference": r.get("interference"), "cause": r["cause"],
                          "world_at_goal": r["goal_reached"]} for r in failed]}
