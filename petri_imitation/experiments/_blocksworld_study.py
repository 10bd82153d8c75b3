"""Beyond the thesis: learn and imitate block-stacking plans of PDDL blocks-world problems.

For each problem: plan with the package's goal search (:func:`petri_imitation.task.blocksworld.plan`),
have the world's demonstrator do the plan, filmed; the robot learns the net from the frames
alone (its perception, the motions recognised, the net trained from the one demonstration),
then imitates it in the world ``runs`` times from the start and from every intermediate
marking, perceiving through the camera. Times to plan and to learn are reported against the
number of blocks. (The blocks' colours are given to the perception from the problem's block
specs.)
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from ..embodiment.physical import frames_of
from ..files import write_json_atomic, write_text_atomic
from ..task.blocksworld import Problem, block_specs, coloured, initial_scene, placements, plan, read_problem
from ..task.errors import TaskError
from ..task.tasknet import TaskNet
from ..task.watch import watch
from ..vision.perceiver import CameraPerceiver
from ..world.camera import Camera
from ..world.demonstrator import film_demonstration
from ..world.physics import BlockWorld
from ..world.staging import staged_world
from .session import PERTURB, new_perception, physical_world, run_task

__all__ = ["learn_problem", "run_blocksworld_study"]


def _location_x() -> dict[str, float]:
    from ..world.layout import LOCATION_X_MM

    return dict(LOCATION_X_MM)


def _world(problem: Problem, scene: dict[str, Any], *, seed: int, jitter_mm: float) -> BlockWorld:
    home = {b: _location_x()[s.location] for b, s in initial_scene(problem).items() if s.support == "table"}
    return staged_world(scene, _location_x(), home, jitter_mm=jitter_mm, random_state=seed,
                        specs=block_specs(problem))


def learn_problem(problem: Problem, *, seed: int, fps: float = 6.0) -> tuple[TaskNet, CameraPerceiver, dict[str, Any]]:
    """Plan, demonstrate (filmed) and learn one problem from the frames; the net, the perception, the timings (s)."""
    t0 = time.perf_counter()
    moves = plan(problem)
    plan_s = time.perf_counter() - t0
    if not moves:
        raise TaskError(f"{problem.name}: the goal holds at the start; nothing to demonstrate")
    world = _world(problem, initial_scene(problem), seed=seed, jitter_mm=2.0)
    episode = film_demonstration(world, placements(problem, moves), Camera(fps=fps, perturb=PERTURB,
                                                                           random_state=seed), random_state=seed)
    t1 = time.perf_counter()
    perception = new_perception(seed)
    task = watch([frames_of(episode)], perception, random_state=seed, names=[problem.name], name=problem.name).task
    learn_s = time.perf_counter() - t1
    return task, perception, {"plan_s": round(plan_s, 4), "learn_s": round(learn_s, 4), "plan_length": len(moves),
                              "demonstration_s": round(float(episode.times_s[-1]), 2)}


def _episodes(problem: Problem, task: TaskNet, perception: CameraPerceiver, *, runs: int, seed: int,
              executor: str) -> list[dict[str, Any]]:
    markings = task.reachable_markings()
    starts = [("exact", markings[0])] + [("subset", m) for m in markings[1:] if not task.is_goal(m)]
    out = []
    for r in range(runs):
        for k, (kind, marking) in enumerate(starts):
            s = seed * 100_000 + r * 1000 + k
            home = {b: _location_x()[st.location] for b, st in initial_scene(problem).items() if st.on_table}
            world = physical_world(task.scene(marking), home, seed=s, executor=executor, jitter_mm=2.0,
                                   specs=block_specs(problem), positions_mm=task.positions_mm)
            result, _ = run_task(task, world, perception)
            row = result.to_dict()
            row.pop("events")
            out.append({"kind": kind, **row, "goal_reached": bool(result.world_at_goal), "seed": s,
                        "cause": None if result.world_at_goal else result.reason})
    return out


def _rate(episodes: list[dict[str, Any]], kind: str) -> float | None:
    chosen = [e for e in episodes if e["kind"] == kind]
    return sum(e["goal_reached"] for e in chosen) / len(chosen) if chosen else None


def _times_figure(rows: list[dict[str, Any]], path: Path) -> Path:
    from matplotlib.figure import Figure

    from ..files import save_figure_atomic

    fig = Figure(figsize=(5.5, 3.6))
    ax = fig.add_subplot(1, 1, 1)
    for key, label in (("plan_s", "plan (goal search on the planning net)"), ("learn_s", "learn (recognise + train)")):
        ax.semilogy([r["blocks"] for r in rows], [max(r[key], 1e-4) for r in rows], "o", label=label)
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("number of blocks")
    ax.set_ylabel("time (s)")
    ax.set_title("Block-stacking tasks: time to plan and to learn")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return save_figure_atomic(fig, path, dpi=120)


def run_blocksworld_study(paths: list[Path], *, seed: int, out: Path, runs: int, executor: str = "hand",
                          generated: tuple[int, ...] = ()) -> tuple[dict[str, Any], list[Path]]:
    """Run the study over the PDDL problems ``paths`` and the generated problems of ``generated``
    blocks (:func:`petri_imitation.task.blocksworld.generated_problem`); the JSON data and the files written."""
    import warnings

    from ..drawing import GraphvizMissingWarning, render_net
    from ..task.blocksworld import generated_problem
    from ..task.persist import save_task_net
    from ._imitation_study import markdown_table

    out.mkdir(parents=True, exist_ok=True)
    rows, files, failures = [], [], []
    problems = [(coloured(read_problem(p)), str(p)) for p in paths] + [(coloured(generated_problem(n)), "generated")
                                                                  for n in generated]  # named by their colours
    for problem, source in problems:
        task, perception, times = learn_problem(problem, seed=seed)
        episodes = _episodes(problem, task, perception, runs=runs, seed=seed, executor=executor)
        where = problem.name if source == "generated" else f"{Path(source).parent.name}_{Path(source).stem}"
        stem = f"blocksworld_{where}"
        save_task_net(task, out / f"{stem}.pnml")
        files.append(out / f"{stem}.pnml")
        with warnings.catch_warnings():  # the built-in layout stands in for Graphviz
            warnings.simplefilter("ignore", GraphvizMissingWarning)
            files.append(render_net(task.net, out / f"{stem}_net.png").path)
        failures += [{"problem": problem.name, "kind": e["kind"], "seed": e["seed"], "cause": e["cause"]}
                     for e in episodes if not e["goal_reached"]]
        rows.append({"problem": problem.name, "file": source, "blocks": len(problem.blocks), **times,
                     "places": task.net.n_places, "transitions": task.net.n_transitions,
                     "reachable_markings": len(task.reachable_markings()),
                     "dead_markings": len(task.dead_markings()),
                     "exact_success_rate": _rate(episodes, "exact"), "subset_success_rate": _rate(episodes, "subset"),
                     "episodes": len(episodes)})
    columns = ["problem", "blocks", "plan_length", "plan_s", "learn_s", "places", "transitions",
               "reachable_markings", "exact_success_rate", "subset_success_rate", "episodes"]
    files.append(write_text_atomic(out / "blocksworld.md", markdown_table(rows, columns)))
    files.append(write_json_atomic(out / "blocksworld.json", rows))
    files.append(_times_figure(rows, out / "blocksworld_times.png"))
    return {"problems": rows, "failures": failures, "runs": runs, "executor": executor, "seed": seed}, files
