"""The task-learning experiments (thesis 5.3): watch through the camera, learn, imitate, report.

:func:`run_task_study` does, for a task of the catalogue (:data:`petri_imitation.world.layout.TASKS`):

1. ``demos`` demonstrations in the world, cycling through the task's orders (the person sets
   the blocks out by hand, seeded jitter ``jitter_mm``; seeded human motion), filmed by the
   camera at ``fps`` frames a second;
2. the robot learns from the frames alone: its perception learns the object states without
   labels, perceives every frame, cuts scenes and motions, recognises the motions (DMP +
   affinity propagation), trains the net from the first demonstration alone and from all of
   them (merged);
3. ``runs`` rounds of imitation in the world with the merged net, executed by ``executor``
   (``"nao"``: the NAO arms through IK; ``"hand"``: an exact hand) and perceived through the
   camera: one *exact* run from the demonstrations' initial state, one *subset* run from each
   intermediate marking of the net (table 5.8), each in a freshly staged world; plus one
   *other-start* run with the blocks set out up to ``other_jitter_mm`` away (8 mm: within the
   11 mm radius of a position the perception learned; farther is a new position);
4. tables (structure, place meanings, subset results, perception scores) as markdown and JSON,
   the nets and the reachability tree as PNG, the nets as PNML, into ``out``.

Every success is scored against the world's truth afterwards (``world_at_goal``); the robot
itself knows only what it perceived.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from ..embodiment.mujoco.world import MujocoWorld
from ..embodiment.physical import PhysicalWorld
from ..files import write_json_atomic, write_text_atomic
from ..task.errors import TaskError
from ..task.tasknet import TaskNet
from ..task.training import train
from ..world.layout import TASKS
from .session import (
    Learned,
    Scenario,
    failure_causes,
    intermediate_scenes,
    learn_by_watching,
    make_robot,
    physical_world,
    run_task,
)

__all__ = ["SHIPPED", "markdown_table", "run_task_study", "shipped_task_net", "summary_line", "write_net_files"]


def markdown_table(rows: list[dict[str, Any]], columns: list[str], headers: list[str] | None = None) -> str:
    """A markdown table of ``rows`` (lists are written as ``{a, b}``)."""
    def cell(value: Any) -> str:
        if isinstance(value, (list, tuple)):
            return "{" + ", ".join(map(str, value)) + "}"
        return "" if value is None else str(value)

    head = headers or columns
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(cell(row.get(c)) for c in columns) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def _episode(kind: str, learned: Learned, scenario: Scenario, scene: dict[str, Any], *, seed: int,
             jitter_mm: float, executor: str, world_kind: str = "physics", wrist: str = "hold",
             grip: str = "plane") -> dict[str, Any]:
    world: PhysicalWorld | MujocoWorld
    if world_kind == "mujoco":  # the 3D world (issue 24): the NAO in MuJoCo, seen by its fixed camera
        from ..embodiment.mujoco.world import mujoco_world

        world = mujoco_world(scene, scenario.home_x_mm, seed=seed, jitter_mm=jitter_mm, specs=scenario.specs,
                             positions_mm=learned.task.positions_mm, wrist=wrist, grip=grip)
        start_xy = {b: round(world.sim.pose_mm(b)[0], 2) for b in sorted(world.sim.block_names)}
    else:
        world = physical_world(scene, scenario.home_x_mm, seed=seed, executor=executor, jitter_mm=jitter_mm,
                               specs=scenario.specs, positions_mm=learned.task.positions_mm)
        start_xy = {b: round(world.world.block(b).pose().x_mm, 2) for b in sorted(world.world.blocks)}
    result, _ = run_task(learned.task, world, learned.perception)
    arm = [{"block": e["block"], "side": e["side"], "max_error_mm": round(e["max_error_mm"], 2),
            "final_error_mm": [round(v, 2) for v in e["final_error_mm"]],
            **{k: e[k] for k in ("placed_error_mm", "placed_angle_deg", "placed_yaw_deg", "released_yaw_deg")
               if k in e}} for e in world.executions]
    if isinstance(world, MujocoWorld):
        world.close()
    row = result.to_dict()
    row.pop("events")
    return {"kind": kind, **row, "goal_reached": bool(result.world_at_goal), "seed": seed, "start_x_mm": start_xy,
            "arm": arm}


def _imitation(learned: Learned, scenario: Scenario, *, runs: int, seed: int, jitter_mm: float,
               other_jitter_mm: float, executor: str, progress: Callable[[int, int], None] | None,
               world: str = "physics", wrist: str = "hold",
               grip: str = "plane") -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    task = learned.task
    intermediates = intermediate_scenes(task)
    initial = task.scene(task.net.initial_marking)
    total = runs * (2 + len(intermediates))
    episodes, others = [], []
    done = 0
    for r in range(runs):
        base = seed * 100_000 + r * 100
        how = {"executor": executor, "world_kind": world, "wrist": wrist, "grip": grip}
        episodes.append(_episode("exact", learned, scenario, initial, seed=base, jitter_mm=jitter_mm, **how))
        for k, scene in enumerate(intermediates):
            episodes.append(_episode("subset", learned, scenario, scene, seed=base + 1 + k, jitter_mm=jitter_mm,
                                     **how))
        others.append(_episode("other_start", learned, scenario, initial, seed=base + 99,
                               jitter_mm=other_jitter_mm, **how))
        done += 2 + len(intermediates)
        if progress is not None:
            progress(done, total)
    return episodes, others


def _rate(episodes: list[dict[str, Any]], kind: str) -> float | None:
    chosen = [e for e in episodes if e["kind"] == kind]
    return sum(e["goal_reached"] for e in chosen) / len(chosen) if chosen else None


def _subset_table(episodes: list[dict[str, Any]]) -> list[dict[str, Any]]:
    rows = []
    for kind, start in sorted({(e["kind"], tuple(sorted(e["start"]))) for e in episodes}):
        chosen = [e for e in episodes if e["kind"] == kind and tuple(sorted(e["start"])) == start]
        fired = sorted({" ".join(e["fired"]) for e in chosen})
        rows.append({"kind": kind, "start": list(start), "fired": fired, "runs": len(chosen),
                     "successes": sum(e["goal_reached"] for e in chosen),
                     "success_rate": sum(e["goal_reached"] for e in chosen) / len(chosen)})
    return rows


def write_net_files(task: TaskNet, out: Path, stem: str) -> list[Path]:
    """The net as PNML, drawn, its reachability tree drawn, its structure and place tables."""
    import warnings

    from ..drawing import GraphvizMissingWarning, render_net, render_reachability
    from ..task.persist import save_task_net

    files = []
    path = out / f"{stem}.pnml"
    save_task_net(task, path)
    files.append(path)
    with warnings.catch_warnings():  # the built-in layout stands in for Graphviz; the .dot is written beside
        warnings.simplefilter("ignore", GraphvizMissingWarning)
        files.append(render_net(task.net, out / f"{stem}_net.png").path)
        files.append(render_reachability(task.net, out / f"{stem}_reachability_tree.png", tree=True, named=True).path)
    for kind, rows, cols in (
        ("structure", task.structure_rows(), ["transition", "action", "effect", "block", "inputs", "outputs",
                                              "self_loops"]),
        ("places", task.place_rows(), ["place", "id", "meaning"]),
    ):
        headers = {"structure": ["transition", "action", "effect", "block", "I(t)", "O(t)", "self-loops"],
                   "places": ["place", "id", "meaning"]}[kind]
        files.append(write_text_atomic(out / f"{stem}_{kind}.md", markdown_table(rows, cols, headers)))
        files.append(write_json_atomic(out / f"{stem}_{kind}.json", rows))
    return files


def _perception_data(learned: Learned) -> dict[str, Any]:
    """What the robot saw of the demonstrations, scored against the truth."""
    scores = learned.perception_scores
    still = sum(s["still_frames"] for s in scores)
    correct = sum(s["correct"] for s in scores)
    return {"source": "camera", "frames": sum(s["frames"] for s in scores), "still_frames": still,
            "correct_still_frames": correct, "accuracy": round(correct / still, 4) if still else None,
            "blocks_seen": sorted({b for s in scores for b in s["blocks_seen"]}),
            "blocks_true": sorted({b for s in scores for b in s["blocks_true"]}),
            "units": int((learned.perception.states_.n_won_ > 0).sum()),
            "positions_mm": dict(learned.perception.positions_mm),
            "demonstrations": scores}


def run_task_study(task_name: str, *, seed: int, out: Path, runs: int, demos: int, fps: float = 6.0,
                   jitter_mm: float = 3.0, other_jitter_mm: float = 8.0, executor: str = "nao",
                   perception: str = "vision", progress: Callable[[int, int], None] | None = None,
                   scenario: Scenario | None = None, world: str = "physics",
                   wrist: str = "hold", grip: str = "plane") -> tuple[dict[str, Any], list[Path]]:
    """Run the study (see the module docstring); returns the JSON data and the files written.

    ``scenario`` runs a task that is not in the catalogue (e.g. a random one) under ``task_name``; ``wrist``:
    the 3D world's NAO wrist, ``"hold"`` or ``"free"``; ``grip``: what of the hand's rotation a held block follows
    there, ``"plane"`` or ``"full"`` (:class:`~petri_imitation.embodiment.mujoco.world.MujocoWorld`).
    """
    if runs < 1 or demos < 1:
        raise TaskError(f"runs ({runs}) and demos ({demos}) must be at least 1")
    if perception != "vision":
        raise TaskError(f"perception must be 'vision' (the camera): the robot knows only what it sees, "
                        f"not {perception!r}")
    if scenario is None:
        if task_name not in TASKS:
            raise TaskError(f"unknown task {task_name!r}; known: {', '.join(TASKS)}")
        scenario = Scenario.of(TASKS[task_name])
    make_robot(executor, seed)  # fail early on a bad executor
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    learned = learn_by_watching(scenario, demos=demos, seed=seed, fps=fps, jitter_mm=jitter_mm, world=world)
    task = learned.task
    first = train(learned.watched.observations[:1], name=f"{task_name}_one_demo")
    learn_s = time.perf_counter() - t0
    files = write_net_files(task, out, task_name) + write_net_files(first, out, f"{task_name}_one_demo")
    t1 = time.perf_counter()
    episodes, others = _imitation(learned, scenario, runs=runs, seed=seed, jitter_mm=jitter_mm,
                                  other_jitter_mm=other_jitter_mm, executor=executor, progress=progress,
                                  world=world, wrist=wrist, grip=grip)
    imitate_s = time.perf_counter() - t1
    subset_rows = _subset_table(episodes + others)
    files.append(write_text_atomic(out / f"{task_name}_imitation.md", markdown_table(
        subset_rows, ["kind", "start", "fired", "runs", "successes", "success_rate"])))
    files.append(write_json_atomic(out / f"{task_name}_episodes.json", episodes + others))
    reachable = task.reachable_markings()
    clusters = learned.watched.clusters
    data = {
        "task": task_name, "seed": seed, "runs": runs, "demonstrations": demos, "fps": fps, "executor": executor,
        "world": ("mujoco: the NAO at a table in MuJoCo, seen through the fixed 3D camera" if world == "mujoco"
                  else "physical: pymunk block world seen through the camera"),
        **({"wrist": wrist, "grip": grip} if world == "mujoco" else {}),
        "perception": _perception_data(learned),
        "places": task.place_rows(), "transitions": task.structure_rows(),
        "n_places": task.net.n_places, "n_transitions": task.net.n_transitions,
        "reachable_markings": [dict(m.named()) for m in reachable],
        "dead_markings": [dict(m.named()) for m in task.dead_markings()],
        "goal": list(task.goal), "positions_mm": dict(task.positions_mm),
        "one_demo_net": {"n_places": first.net.n_places, "n_transitions": first.net.n_transitions,
                         "same_structure_as_merged": first.net.structurally_equal(task.net)},
        "action_clusters": {"labels": clusters.labels,
                            "exemplars": {k: list(v) for k, v in clusters.exemplar_of.items()},
                            "converged": clusters.converged} if clusters is not None else None,
        "exact_success_rate": _rate(episodes, "exact"), "subset_success_rate": _rate(episodes, "subset"),
        "other_start_success_rate": _rate(others, "other_start"),
        "subset_table": subset_rows, "failures": failure_causes(episodes + others),
        "episodes": episodes, "other_start_episodes": others,
        "seconds": {"learn": round(learn_s, 3), "imitate": round(imitate_s, 3)},
    }
    files.append(write_json_atomic(out / f"{task_name}_perception.json", data["perception"]))
    return data, files


def summary_line(data: dict[str, Any]) -> str:
    """One line of text for a study's result."""
    def pct(value: float | None) -> str:
        return "n/a" if value is None else f"{value:.0%}"

    seen = data["perception"]
    return (f"{data['task']}: learned through the camera ({pct(seen['accuracy'])} of still frames read right); "
            f"{data['n_places']} places, {data['n_transitions']} transitions, "
            f"{len(data['reachable_markings'])} reachable markings, {len(data['dead_markings'])} dead; "
            f"exact imitation {pct(data['exact_success_rate'])}, subset {pct(data['subset_success_rate'])}, "
            f"other start {pct(data['other_start_success_rate'])} over {data['runs']} runs")


#: The shipped nets of ``pnml_models/``: task name -> (file name, demonstrations, seed).
SHIPPED = {"two_blocks": ("two_blocks.pnml", 3, 0), "three_blocks": ("three_blocks.pnml", 2, 0)}


def shipped_task_net(task_name: str) -> TaskNet:
    """The merged net of ``task_name`` as shipped in ``pnml_models/`` (learned through the camera, fixed seed)."""
    if task_name not in SHIPPED:
        raise TaskError(f"no shipped net for {task_name!r}; known: {', '.join(SHIPPED)}")
    _, demos, seed = SHIPPED[task_name]
    return learn_by_watching(TASKS[task_name], demos=demos, seed=seed).task
