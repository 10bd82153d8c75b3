"""Experiment ``task-custom``: a seeded random task of N blocks, watched, learned and imitated through the camera.

``petri-imitation experiment task-custom --blocks N --seed S --runs R [--demos D] [--executor nao|hand]
--json --out DIR``: N blocks of distinct colours (:data:`petri_imitation.world.layout.PALETTE`) in a
random start and a random goal arrangement of towers on the table's spots
(:func:`petri_imitation.task.blocksworld.random_problem`); the scripted person does a shortest plan
(:func:`~petri_imitation.task.blocksworld.plan`) ``D`` times, filmed; the robot learns the net from
the frames and imitates it with the NAO arms through the camera, as ``task-3block`` does (the same
JSON keys, plus ``perception`` and ``problem``). Its learned net is written as PNML.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .base import CAMERA_MAX_FPS, MAX_COLOURED_BLOCKS, Experiment, ExperimentResult, Option

__all__ = ["EXPERIMENT", "run", "scenario_of"]


def scenario_of(problem: Any) -> Any:
    """The scenario a blocks-world problem stands for: its start, its shortest plan, its blocks."""
    from ..task.blocksworld import block_specs, initial_scene, placements, plan
    from ..world.layout import LOCATION_X_MM
    from .session import Scenario

    start = initial_scene(problem)
    home = {b: LOCATION_X_MM[s.location] for b, s in start.items() if s.on_table}
    return Scenario(problem.name, start, [placements(problem, plan(problem))], home, block_specs(problem))


def run(*, seed: int, out: Path, blocks: int, runs: int, demos: int, executor: str, fps: float,
        **_: Any) -> ExperimentResult:
    """Learn and imitate a random task of ``blocks`` blocks (see the module docstring)."""
    from ..task.blocksworld import random_problem
    from ._imitation_study import run_task_study, summary_line

    problem = random_problem(blocks, seed)
    scenario = scenario_of(problem)
    data, files = run_task_study(problem.name, seed=seed, out=out, runs=runs, demos=demos, fps=fps,
                                 executor=executor, scenario=scenario)
    data["problem"] = {"name": problem.name, "blocks": list(problem.blocks), "start_on": dict(problem.on),
                       "goal_on": dict(problem.goal_on), "plan": [p.block for p in scenario.orders[0]]}
    return ExperimentResult("task-custom", data, summary_line(data), files)


EXPERIMENT = Experiment(
    name="task-custom",
    description="a seeded random task of N blocks of distinct colours, watched, learned and imitated through the "
                "camera",
    run=run,
    options=(
        Option("blocks", int, 4, f"blocks (2 to {MAX_COLOURED_BLOCKS}), each of its own colour", low=2,
               high=MAX_COLOURED_BLOCKS),
        Option("runs", int, 3, "imitation rounds (each: one exact run, one run from each intermediate state)", low=1),
        Option("demos", int, 2, "demonstrations of the plan by the person, filmed", low=1),
        Option("executor", str, "nao", "who executes: the NAO arms through IK, or an exact hand", ("nao", "hand")),
        Option("fps", float, 6.0, "camera frames a second", above=0, high=CAMERA_MAX_FPS),
    ),
    default_seed=0,
)
