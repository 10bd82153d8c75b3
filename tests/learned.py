"""Tasks learned by watching through the camera, cached per test process (learning takes seconds).

Tests must not change what they get: :func:`petri_imitation.experiments.session.run_task` runs each
task through a copy of the perception.
"""

from __future__ import annotations

from functools import cache

from petri_imitation.experiments.session import Learned, learn_by_watching
from petri_imitation.world.layout import TASKS


@cache
def learned(task_name: str = "three_blocks", demos: int = 2, seed: int = 0) -> Learned:
    """``task_name`` learned from ``demos`` filmed demonstrations (seed ``seed``)."""
    return learn_by_watching(TASKS[task_name], demos=demos, seed=seed)
