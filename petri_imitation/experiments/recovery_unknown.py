"""Experiment ``recovery-unknown`` (thesis 6.2.2, figures 6.4 to 6.7): an unknown error learned once.

The green block is set down misaligned on red and blue (and hides blue from the camera);
the robot asks, the person taps it into alignment, the net grows by the error's places,
``t3fail`` beside ``t3`` and the correction ``t4``, the extension is verified; a second run
with the same error recovers alone. The robot perceives the physical world through its
camera (the SOM learned from two watched demonstrations keeps learning, so the misaligned
green block gets a unit of its own at first sight); ``--world symbolic`` is the fast mode.
See :func:`._recovery_study.run_unknown_study`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ._recovery_options import THESIS_RECOVERY_OPTIONS, check_world_options
from .base import CAMERA_HALF_SPAN_MM, Experiment, ExperimentResult, Option

__all__ = ["EXPERIMENT", "run"]


def run(*, seed: int, out: Path, world: str, hand: bool, offset_mm: float, perception: str | None = None,
        **_: Any) -> ExperimentResult:
    """Learn the misaligned green block's correction in a first run; recover alone in a second."""
    from ._recovery_study import run_unknown_study

    data, files = run_unknown_study(seed=seed, out=out, world=world, arm=not hand, offset_mm=offset_mm,
                                    perception=perception)
    first, second = data["runs"]
    summary = (f"net {data['places_before']} -> {data.get('places_after')} places, "
               f"{data['transitions_before']} -> {data.get('transitions_after')} transitions; "
               f"first run asked {first['asked']}x, learned {first['taught']}; second run asked {second['asked']}x, "
               f"fired {' '.join(second['fired'])}, goal {'reached' if second['world_at_goal'] else 'NOT reached'}; "
               f"verification {'accepted' if data.get('verification', {}).get('accepted') else 'refused'}")
    return ExperimentResult("recovery-unknown", data, summary, files)


EXPERIMENT = Experiment(
    name="recovery-unknown",
    description="3-block task: a misaligned green block is learned from a person once, then recovered alone",
    run=run,
    options=(
        *THESIS_RECOVERY_OPTIONS,
        Option("offset_mm", float, 14.0, "how far off-centre (mm) the green block is released at t3 (physics; "
               f"within the camera's view, {-CAMERA_HALF_SPAN_MM:g} to {CAMERA_HALF_SPAN_MM:g})",
               low=-CAMERA_HALF_SPAN_MM, high=CAMERA_HALF_SPAN_MM),
    ),
    default_seed=0,
    check=check_world_options,
)
