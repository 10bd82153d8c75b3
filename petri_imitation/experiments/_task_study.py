"""The shared declaration of the task-learning experiments (``task-2block``, ``task-3block``).

Both run :func:`._imitation_study.run_task_study` on one task of the world's
layout; only the name, the task, the description and the default number of
demonstrations differ.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from .base import CAMERA_MAX_FPS, Experiment, ExperimentResult, Option

__all__ = ["task_study_experiment"]


def _runner(name: str, task: str) -> Callable[..., ExperimentResult]:
    def run(*, seed: int, out: Path, runs: int, demos: int, fps: float, executor: str, perception: str,
            world: str = "physics", wrist: str = "hold", grip: str = "plane", **_: Any) -> ExperimentResult:
        from ._imitation_study import run_task_study, summary_line

        data, files = run_task_study(task, seed=seed, out=out, runs=runs, demos=demos, fps=fps,
                                     executor=executor, perception=perception, world=world, wrist=wrist,
                                     grip=grip)
        return ExperimentResult(name, data, summary_line(data), files)

    run.__doc__ = f"Learn the {task} task net in the world and imitate it (see ``run_task_study``)."
    return run


def task_study_experiment(name: str, task: str, description: str, *, demos: int) -> Experiment:
    """The experiment ``name``: learn ``task`` from ``demos`` demonstrations, then imitate it."""
    return Experiment(
        name=name,
        description=description,
        run=_runner(name, task),
        options=(
            Option("runs", int, 20, "imitation rounds (each: one exact run, one run from each intermediate state)",
                   low=1),
            Option("demos", int, demos, "demonstrations in the world (cycling through the task's orders)", low=1),
            Option("fps", float, 6.0, "camera frames a second when recording the demonstrations", above=0,
                   high=CAMERA_MAX_FPS),
            Option("executor", str, "nao", "who executes: the NAO arms through IK, or an exact hand",
                   ("nao", "hand")),
            Option("world", str, "physics", "where: the 2D pymunk world, or the 3D MuJoCo world (the [mujoco] "
                   "extra)", ("physics", "mujoco")),
            Option("wrist", str, "hold", "3D world only: the NAO's wrist keeps a held block's turn, or is left "
                   "free (the fingertips aimed alone, the block turned by the arm's pose)", ("hold", "free")),
            Option("grip", str, "plane", "3D world only: a held block follows the NAO hand's turn in the camera's "
                   "plane, or its whole rotation (a rigid grip: turns about the vertical too)", ("plane", "full")),
            Option("perception", str, "vision", "how the robot sees: through the camera (the only way it knows "
                   "the world)", ("vision",)),
        ),
        default_seed=0,
    )
