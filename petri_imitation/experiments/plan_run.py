"""Experiment ``plan-run``: nets from ``petri-imitation plan`` carried out in the block world, a person interfering.

``petri-imitation experiment plan-run [--problem NAME] [--interfere none|displace|undo] [--step K]
[--rules FILE.er] [--ending ENDING] [--learned] [--executor nao|hand] --json --out DIR``

For each PDDL problem under ``--data`` (default ``../shared/data/blocksworld``; ``--problem``
picks one by file stem or ``folder/stem``) the plan's task net runs through the one executor,
the camera and the NAO arms (:mod:`._plan_execution`). With ``--interfere`` a person moves the
block of plan step ``--step`` right after it; the execution rules of ``--rules`` (PNP syntax; by
default one rule, ``*if* unknown_state *during* STEP'S ACTION *do* ENDING``) are verified on the
plan's PNP net first and act as interrupts when accepted. ``--learned`` also learns the problem by
watching the person do it and runs that net with the same interference (recovery through the
net, or the person's help). The JSON: one row per run (the executor's keys, plus ``net``,
``problem``, ``goal_reached``, ``cause``, the interference, the rules and their verdicts),
and a summary (runs, goals reached, each failure's cause). ``--runs R`` runs each problem with
seeds ``--seed`` .. ``--seed + R - 1`` (a fresh world, camera and arm each); the learned net is
learned once per problem.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .base import Experiment, ExperimentError, ExperimentResult, Option, report_progress

__all__ = ["EXPERIMENT", "run"]


def _folder(data: str) -> Path:
    """``--data``, else ``data/blocksworld`` of ``$PETRI_IMITATION_SHARED``, else the first
    ``shared/data/blocksworld`` beside the checkout or a folder above it."""
    import os

    here = Path(__file__).resolve()
    tried = [Path(os.environ["PETRI_IMITATION_SHARED"])] if os.environ.get("PETRI_IMITATION_SHARED") else []
    tried += [p / "shared" for p in here.parents[2:]]
    default = next((p / "data" / "blocksworld" for p in tried if (p / "data" / "blocksworld").is_dir()),
                   here.parents[3] / "shared" / "data" / "blocksworld")
    folder = Path(data) if data else default
    if not folder.is_dir():
        raise ExperimentError(f"no blocks-world data folder {folder}; pass --data DIR")
    return folder


def _chosen(folder: Path, problem: str) -> list[Path]:
    from ._plan_execution import problems_in

    found = problems_in(folder)
    if problem:
        found = [p for p in found if problem in (p.stem, f"{p.parent.name}/{p.stem}", str(p))]
        if not found:
            raise ExperimentError(f"no problem {problem!r} under {folder} (give a file stem or folder/stem)")
    if not found:
        raise ExperimentError(f"no PDDL problems under {folder}")
    return found


def run(*, seed: int, out: Path, data: str, problem: str, interfere: str, step: int, rules: str, ending: str,
        learned: bool, executor: str, runs: int, **_: Any) -> ExperimentResult:
    """Carry each chosen problem's plan out (see the module docstring)."""
    from ..files import write_json_atomic, write_text_atomic
    from ..petrinet.errors import PetriNetError
    from ..rules import read_rules
    from ..rules.syntax import Rule
    from ._blocksworld_study import learn_problem
    from ._imitation_study import markdown_table
    from ._plan_execution import prepare, restart_rules, run_learned, run_plan, summary, verified_rules, world_plan

    paths = _chosen(_folder(data), problem)
    kind = None if interfere == "none" else interfere
    rows: list[dict[str, Any]] = []
    skipped: list[dict[str, str]] = []
    given = read_rules(rules) if rules else None
    if given is not None and not all(isinstance(r, Rule) for r in given):
        raise ExperimentError(f"{rules}: rules written as Python functions change the plan net but cannot act "
                              "while it runs; write them as Rule objects or in the .er syntax")
    chosen_rules = [r for r in given if isinstance(r, Rule)] if given is not None else None
    for k, path in enumerate(paths):
        report_progress(k, len(paths))
        try:
            setup = prepare(path)
        except PetriNetError as exc:  # no plan to carry out, or a start the table cannot hold
            skipped.append({"problem": f"{path.parent.name}/{path.stem}", "reason": str(exc)})
            continue
        plan_length = len(setup.task.plan() or [])
        at = min(step, plan_length - 1)
        chosen = chosen_rules if chosen_rules is not None else \
            (restart_rules(world_plan(setup), at, ending) if kind else [])
        verdicts = verified_rules(setup, chosen) if chosen else None
        accepted = [r for r, v in zip(chosen, verdicts.verdicts, strict=True) if v.accepted] if verdicts else []
        watched = learn_problem(setup.problem, seed=seed)[:2] if learned else None
        for r in range(runs):
            row = run_plan(setup, seed=seed + r, executor=executor, interfere=kind, step=at, rules=accepted)
            row["plan_length"] = plan_length
            row["verdicts"] = [v.to_dict() for v in verdicts.verdicts] if verdicts else []
            rows.append(row)
            if watched is not None:
                rows.append(run_learned(setup, seed=seed + r, executor=executor, interfere=kind, step=at,
                                        learned=watched))
    report_progress(len(paths), len(paths))
    totals = summary(rows)
    data_out = {"runs": rows, "summary": totals, "skipped": skipped, "seed": seed, "executor": executor,
                "interference": kind}
    columns = ["problem", "net", "interference", "step", "goal_reached", "reached_goal", "asked", "taught",
               "deviations", "cause"]
    files = [write_json_atomic(out / "plan_run.json", data_out),
             write_text_atomic(out / "plan_run.md", markdown_table(rows, columns))]
    lines = [f"{r['problem']} ({r['net']} net): {'goal' if r['goal_reached'] else 'missed: ' + str(r['cause'])}"
             for r in rows]
    lines += [f"{s['problem']}: skipped ({s['reason']})" for s in skipped]
    lines.append(f"{totals['reached']} of {totals['runs']} runs reached the goal")
    return ExperimentResult("plan-run", data_out, "\n".join(lines), files)


EXPERIMENT = Experiment(
    name="plan-run",
    description="beyond the thesis: plan nets of PDDL problems carried out through the camera with the NAO arms, "
                "a person interfering, repaired by verified execution rules",
    run=run,
    options=(
        Option("data", str, "", "folder of PDDL problems (default ../shared/data/blocksworld)"),
        Option("problem", str, "", "one problem: its file stem or folder/stem (default: every problem)"),
        Option("interfere", str, "none", "a person moves the block of plan step --step right after it: to a free "
               "spot (displace) or back (undo)", ("none", "displace", "undo")),
        Option("step", int, 0, "the plan step the person interferes with (0-based; the last step when beyond)",
               low=0),
        Option("rules", str, "", "execution rules (.er) verified on the plan and used as interrupts (default with "
               "--interfere: one rule for the step's action)"),
        Option("ending", str, "restart_action", "the default rule's ending",
               ("restart_action", "skip_action", "restart_plan", "fail_plan")),
        Option("learned", bool, False, "also learn each problem by watching and run the learned net likewise"),
        Option("runs", int, 1, "runs per problem (seeds --seed, --seed + 1, ...)", low=1),
        Option("executor", str, "nao", "who executes: the NAO arms through IK, or an exact hand", ("nao", "hand")),
    ),
    default_seed=0,
)
