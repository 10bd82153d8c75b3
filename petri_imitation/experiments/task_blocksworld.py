"""Experiment ``task-blocksworld`` (beyond the thesis): PDDL block-stacking plans learned and imitated.

See :mod:`._blocksworld_study`. The problems are read from
``../shared/data/blocksworld`` (or ``--data DIR``); every ``*.pddl`` there but the domains;
generated towers of 6 to ``--max-blocks`` blocks are added for the scaling of the times.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .base import Experiment, ExperimentError, ExperimentResult, Option

__all__ = ["EXPERIMENT", "run"]


def _problems(data: str) -> list[Path]:
    folder = Path(data) if data else Path(__file__).resolve().parents[3] / "shared" / "data" / "blocksworld"
    if not folder.is_dir():
        raise ExperimentError(f"no blocks-world data folder {folder}; pass --data DIR")
    found = sorted(p for p in folder.rglob("*.pddl") if "domain" not in p.name)
    if not found:
        raise ExperimentError(f"no PDDL problems under {folder}")
    return found


def run(*, seed: int, out: Path, runs: int, data: str, executor: str, max_blocks: int, **_: Any) -> ExperimentResult:
    """Plan, demonstrate, learn and imitate every problem found."""
    from ..task.errors import TaskError
    from ._blocksworld_study import run_blocksworld_study

    paths = []
    for path in _problems(data):
        try:
            from ..task.blocksworld import plan, read_problem

            if plan(read_problem(path)):
                paths.append(path)
        except TaskError:
            continue
    generated = tuple(range(6, max_blocks + 1))
    result, files = run_blocksworld_study(paths, seed=seed, out=out, runs=runs, executor=executor, generated=generated)
    lines = [f"{r['problem']}: {r['blocks']} blocks, plan {r['plan_length']} moves ({r['plan_s']:.3f} s), "
             f"learn {r['learn_s']:.3f} s, exact {r['exact_success_rate']:.0%}, subset {r['subset_success_rate']:.0%}"
             for r in result["problems"]]
    return ExperimentResult("task-blocksworld", result, "\n".join(lines), files)


EXPERIMENT = Experiment(
    name="task-blocksworld",
    description="beyond the thesis: block-stacking plans of PDDL problems learned as nets and imitated in the world",
    run=run,
    options=(
        Option("runs", int, 2, "imitation rounds per problem (each: exact, and from every intermediate state)",
               low=1),
        Option("data", str, "", "folder of PDDL problems (default ../shared/data/blocksworld)"),
        Option("executor", str, "hand", "who executes: an exact hand, or the NAO arms", ("hand", "nao")),
        Option("max_blocks", int, 6, "also generated towers of 6 .. max_blocks blocks (one colour each: at most 6)",
               low=0, high=6),
    ),
    default_seed=0,
)
