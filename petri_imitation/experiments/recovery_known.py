"""Experiment ``recovery-known`` (thesis 6.2.1): unexpected but known error states on the 3-block task.

A person moves blocks while the robot performs t1, into each other valid marking of the
task; each time the robot finds the marking in the net, plans to the goal and finishes.
The robot learns the task by watching a person twice through the camera and perceives the
physical world through it (the SOM learning on from each still frame); ``--world symbolic``
is the fast mode. See :func:`._recovery_study.run_known_study`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ._recovery_options import THESIS_RECOVERY_OPTIONS, check_world_options
from .base import Experiment, ExperimentResult

__all__ = ["EXPERIMENT", "run"]


def run(*, seed: int, out: Path, world: str, hand: bool, perception: str | None = None, **_: Any) -> ExperimentResult:
    """Disturb the outcome of the first action into each other valid marking; finish every time."""
    from ._recovery_study import run_known_study

    data, files = run_known_study(seed=seed, out=out, world=world, arm=not hand, perception=perception)
    done = sum(c["reached_goal"] and c["world_at_goal"] for c in data["cases"])
    kinds = ", ".join(f"{c['recovery']}" for c in data["cases"])
    summary = f"{done} of {len(data['cases'])} known-error cases finished at the goal (recoveries: {kinds})"
    return ExperimentResult("recovery-known", data, summary, files)


EXPERIMENT = Experiment(
    name="recovery-known",
    description="3-block task: a person disturbs t1's outcome into each other valid marking; the robot finishes",
    run=run,
    options=THESIS_RECOVERY_OPTIONS,
    default_seed=0,
    check=check_world_options,
)
