"""Experiment ``recovery``: seeded recovery sweeps with a fault mix, over processes or a Dask cluster.

``petri-imitation experiment recovery --trials N --seed S [--workers K] [--dask ADDRESS]
[--mix "interference=2,slide=1,misalign=3,..."] [--blunder-rate P] [--world physics|symbolic] [--hand]
[--out DIR] [--json]``. By default the robot runs in the physical world with the NAO arms and
perceives it through the camera. See :mod:`._recovery_sweep` and :mod:`._recovery_faults`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ._recovery_options import THESIS_RECOVERY_OPTIONS, check_world_options
from .base import CPU_CORES, Experiment, ExperimentResult, Option

__all__ = ["EXPERIMENT", "run"]

_MIX = "interference=2,help=1,slide=1,misalign=3,fall=0.5,noise=1"


def run(*, seed: int, out: Path, trials: int, workers: int, dask: str, mix: str, blunder_rate: float,
        world: str, hand: bool = False, perception: str | None = None, **_: Any) -> ExperimentResult:
    """Run ``trials`` episodes of the 3-block task with faults drawn from ``mix``."""
    from ._recovery_study import run_sweep_study
    from .base import report_progress

    data, files = run_sweep_study(seed=seed, out=out, trials=trials, workers=workers, dask=dask or None, mix=mix,
                                  blunder_rate=blunder_rate, world=world, arm=not hand,
                                  perception=perception, progress=report_progress)
    taught = data["episodes_teaching_per_variant"]
    summary = (f"{data['trials']} episodes: {data['recoverable_reached_goal']} of {data['recoverable']} recoverable "
               f"ended at the goal; taught {sum(taught.values())}x over {len(taught)} variants; "
               f"extensions proposed {data['extensions_proposed']}, refused {data['extensions_refused']}, "
               f"unsafe accepted {data['unsafe_extensions_accepted']}; "
               f"{data['seconds_per_episode']['mean'] * 1000:.1f} ms per episode ({data['workers']}, {world} world, "
               f"perception {data['perception']})")
    return ExperimentResult("recovery", data, summary, files)


def _check_mix(text: str) -> None:
    from ._recovery_faults import parse_mix

    parse_mix(text)


EXPERIMENT = Experiment(
    name="recovery",
    description="seeded recovery sweeps on the 3-block task with a fault mix (processes or Dask)",
    run=run,
    options=(
        Option("trials", int, 200, "episodes", low=1),
        Option("workers", int, 1, f"worker processes (concurrent.futures; at most the {CPU_CORES} CPU cores)", low=1,
               high=CPU_CORES),
        Option("dask", str, "", "Dask scheduler address (e.g. tcp://host:8786); overrides --workers"),
        Option("mix", str, _MIX, "fault kinds and weights kind=w,...; kinds: interference, help, slide, "
               "misalign (or misalign_small/_medium/_large), fall, noise, none", check=_check_mix),
        Option("blunder_rate", float, 0.5, "chance that a person's first correction is wrong", low=0, high=1),
        *THESIS_RECOVERY_OPTIONS,
    ),
    default_seed=0,
    check=check_world_options,
)
