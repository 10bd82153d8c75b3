"""Experiment ``task-2block`` (thesis 5.3, tables 5.3 to 5.5, figures 5.2 to 5.6).

2-block task: learn from demonstrations in the world, imitate exactly and from every intermediate state.
See :mod:`._imitation_study` for the steps and the files written.
"""

from __future__ import annotations

from ._task_study import task_study_experiment

__all__ = ["EXPERIMENT", "run"]

EXPERIMENT = task_study_experiment(
    "task-2block", "two_blocks",
    "2-block task: learn from demonstrations in the world, imitate exactly and from every intermediate state",
    demos=3,
)
run = EXPERIMENT.run
