"""The demo: a pipeline of named, timed stages whose artefacts make one report.

:func:`run_demo` runs :func:`default_stages` on a :class:`DemoContext` and writes
``report.html``, ``report.md`` and ``demo.json`` into the output folder. Each stage is
a :class:`Stage` (a name, a title and ``run(context) -> StageResult``); a stage that
raises stops the run with :class:`StageFailed` naming it.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from ..drawing.render import Engine
from ..report import Report
from .context import CAMERAS, DEFAULT_TASK, TASKS, WORLDS, DemoContext
from .errors import DemoError, StageFailed
from .pipeline import DemoRun, ProgressCallback, ProgressEvent, Stage, StageResult, StageTiming, run_pipeline

__all__ = [
    "CAMERAS", "DEFAULT_TASK", "DemoContext", "DemoError", "DemoRun", "ProgressCallback", "ProgressEvent", "Stage",
    "StageFailed", "StageResult", "StageTiming", "TASKS", "WORLDS", "default_stages", "run_demo", "run_pipeline",
]


def default_stages(task: str = DEFAULT_TASK) -> tuple[Stage, ...]:
    """The demo's stages, in order, for ``task`` (every task runs the same stages).

    ``engine`` (the thesis example), ``watch`` (demonstrations in the world, filmed),
    ``perceive`` (the frames perceived: positions, object states by the SOM without labels,
    stillness; the demonstrations cut into scenes and motions), ``recognise`` (DMPs and
    affinity propagation; only when the motion layer is installed), ``learn`` (the task net),
    ``net``, ``reachability``, ``properties`` (the learned net drawn, written as PNML,
    verified), ``imitate`` (the robot in the world, through the camera), ``recover`` (an
    error recovered through the net), ``teach`` (an unknown error taught once, then
    recovered alone).
    """
    if task not in TASKS:
        raise DemoError(f"unknown task {task!r}; the demo knows {', '.join(TASKS)}")
    # The stages import the whole pipeline (motion, vision, world): only when a demo runs,
    # so that the command line starts fast.
    from .motion_stages import MOTION_STAGES
    from .net_stages import NET_STAGES, engine_stage
    from .recovery_stages import RECOVERY_STAGES
    from .world_stages import imitate_stage, learn_stage, perceive_stage, watch_stage

    return (engine_stage, watch_stage, perceive_stage, *MOTION_STAGES, learn_stage, *NET_STAGES, imitate_stage,
            *RECOVERY_STAGES)


def run_demo(
    out: str | os.PathLike[str],
    *,
    task: str = DEFAULT_TASK,
    seed: int = 0,
    video: bool = True,
    engine: Engine = "auto",
    world: str = "physics",
    camera: str = "normal",
    stages: Sequence[Stage] | None = None,
    progress: ProgressCallback | None = None,
) -> DemoRun:
    """Run the demo into the folder ``out`` and return the run (results, timings, report files).

    Examples
    --------
    >>> import tempfile
    >>> from petri_imitation.demo.net_stages import NET_STAGES
    >>> run = run_demo(tempfile.mkdtemp(), task="two-blocks", engine="builtin", stages=NET_STAGES)
    >>> [t.name for t in run.timings], run.report.html.name
    (['net', 'reachability', 'properties'], 'report.html')
    """
    context = DemoContext(Path(out), task=task, seed=seed, video=video, engine=engine, world=world, camera=camera)
    chosen = tuple(stages) if stages is not None else default_stages(task)
    report = Report("petri_imitation demo",
                    subtitle=f"task {task}, seed {seed}; stages: {', '.join(s.name for s in chosen)}")
    return run_pipeline(chosen, context, report=report, progress=progress)
