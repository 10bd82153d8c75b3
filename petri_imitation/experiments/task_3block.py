"""Experiment ``task-3block`` (thesis 5.3, tables 5.6 to 5.8, figures 5.7 to 5.10).

3-block task: learn the concurrent net from both orders, imitate exactly and from every intermediate state.
See :mod:`._imitation_study` for the steps and the files written.
"""

from __future__ import annotations

from ._task_study import task_study_experiment

__all__ = ["EXPERIMENT", "run"]

EXPERIMENT = task_study_experiment(
    "task-3block", "three_blocks",
    "3-block task: learn the concurrent net from both orders, imitate exactly and from every intermediate state",
    demos=2,
)
run = EXPERIMENT.run
