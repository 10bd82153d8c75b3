"""Stages over the world, perception and task layers: watched, perceived, learned, imitated.

- ``watch``: a person (the world's human-like hand) does the task in the pymunk block world once
  per order the task allows, filmed by the camera (320 x 240, 6 fps, perturbed);
- ``perceive``: the robot's perception learns object states from the still frames, with no labels,
  then perceives every frame: block positions in mm, object states, stillness and hidden blocks,
  from the images alone; each demonstration is cut into scenes and motions. A camera that shows
  nothing (blank) or nothing moving (frozen) stops the demo here. The perceived states are scored
  against the world's truth afterwards (scoring only);
- ``learn``: the task net is learned from those observations (:func:`petri_imitation.task.learn_task`);
  later stages draw, verify and write it;
- ``imitate``: the robot (the NAO arms) carries the learned net out in a freshly staged world,
  perceiving it through its camera, filmed.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..report import Cell, Image, Paragraph, Table
from .context import DemoContext
from .filming import write_gif, write_keyframes
from .pipeline import Stage, StageResult
from .plots import plot_paths, plot_recording

__all__ = ["WORLD_STAGES", "watch_stage", "perceive_stage", "learn_stage", "imitate_stage", "seen_vs_perceived"]

#: Jitter of the blocks set out by hand, in mm.
STAGING_JITTER_MM = 4.0


def _scene_text(scene: Mapping[str, Any]) -> str:
    return "; ".join("?" if scene[b] is None else scene[b].describe() for b in sorted(scene))


def _short(percept: Any) -> str:
    parts = []
    for block, view in sorted(percept.blocks.items()):
        state = view.state
        parts.append(f"{block}: ?" if state is None else f"{block}: {state.location} on {state.support}"
                     + ("" if state.aligned else " (mis)"))
    return "; ".join(parts) or "no block seen"


def seen_vs_perceived(context: DemoContext, pairs: list[tuple[np.ndarray, Any]], name: str, caption: str,
                      result: StageResult, *, count: int = 4) -> None:
    """A sheet of camera frames, each captioned with what the robot perceived in it."""
    if not pairs:
        return
    picks = sorted({round(i * (len(pairs) - 1) / max(1, count - 1)) for i in range(count)})
    sheet = write_keyframes([pairs[i][0] for i in picks], [_short(pairs[i][1]) for i in picks],
                            context.path(f"figures/{name}.png"), columns=2)
    result.files.append(context.relative(sheet))
    result.blocks.append(Image(context.relative(sheet), caption=caption))


def run_watch(context: DemoContext) -> StageResult:
    """Film one demonstration per order of the task."""
    from ..world.demonstrator import film_task

    definition = context.definition
    orders = definition.orders()
    context.advance(0, len(orders), "filming")
    episodes: Any  # Episodes (2D) or Films (3D): both have frames, times_s and a length
    if context.world == "mujoco":  # the 3D world: the person at the NAO's table, filmed by the fixed 3D camera
        from ..embodiment.mujoco.person import film_demonstrations_3d

        episodes = film_demonstrations_3d(definition.initial_scene(), orders, home_x_mm=definition.initial_x_mm,
                                          demos=len(orders), seed=int(context.seed), jitter_mm=STAGING_JITTER_MM,
                                          camera_fault=context.camera_fault)
    else:
        episodes = film_task(definition, demos=len(orders), seed=int(context.seed), jitter_mm=STAGING_JITTER_MM,
                             camera_fault=context.camera_fault)
    context.advance(len(orders), len(orders))
    context.values["episodes"] = episodes
    result = StageResult(blocks=[Paragraph(f"Task {definition.name}: {definition.description}. "
                                           f"{len(orders)} demonstration(s), one per order the task allows, filmed "
                                           "by the robot's camera (320 x 240 pixels, 6 frames a second, perturbed).")])
    rows: list[list[Cell]] = [[f"demonstration {k + 1}", ", ".join(p.block for p in order), len(ep),
                               round(ep.times_s[-1], 1)] for k, (order, ep) in enumerate(zip(orders, episodes,
                                                                                             strict=True))]
    result.blocks.append(Table.of(["demonstration", "blocks moved (person's order)", "frames", "seconds"], rows,
                                  caption="What the camera filmed"))
    frames = [f.image for f in episodes[0].frames]
    picks = sorted({round(i * (len(frames) - 1) / 5) for i in range(6)})
    sheet = write_keyframes([frames[i] for i in picks], [f"t = {episodes[0].times_s[i]:.1f} s" for i in picks],
                            context.path("figures/demonstration_keyframes.png"))
    result.files.append(context.relative(sheet))
    result.blocks.append(Image(context.relative(sheet), caption="The first demonstration as the camera saw it"))
    if context.video:
        gif = write_gif(frames, context.path("figures/demonstration.gif"))
        result.files.append(context.relative(gif))
        result.blocks.append(Image(context.relative(gif), caption=f"The first demonstration ({len(frames)} frames)"))
    result.summary.append(f"Filmed {len(episodes)} demonstration(s) of {definition.name}: "
                          f"{sum(len(e) for e in episodes)} camera frames")
    result.data.update({"task": definition.name, "camera": context.camera, "demonstrations": [
        {"name": f"demonstration {k + 1}", "moved": [p.block for p in order], "frames": len(ep),
         "seconds": round(ep.times_s[-1], 1)} for k, (order, ep) in enumerate(zip(orders, episodes, strict=True))]})
    return result


def _score_rows(scores: list[dict[str, Any]]) -> list[list[Cell]]:
    return [[f"demonstration {k + 1}", s["frames"], s["still_frames"], s["correct"],
             "n/a" if s["accuracy"] is None else f"{s['accuracy']:.0%}"] for k, s in enumerate(scores)]


def run_perceive(context: DemoContext) -> StageResult:
    """The perception learns from the frames (no labels) and perceives every frame; demonstrations cut."""
    from ..embodiment.mujoco.film import Film
    from ..embodiment.physical import frames_of
    from ..experiments.scoring import score_percepts
    from ..experiments.session import new_perception
    from ..task.observe import motion_segments
    from ..task.watch import perceive_demonstrations

    episodes = context.require("episodes", "perceive")
    perception = new_perception(int(context.seed))
    names = [f"demonstration {k + 1}" for k in range(len(episodes))]
    films = [e.frames if isinstance(e, Film) else frames_of(e) for e in episodes]  # Film: the 3D world's
    percepts, recordings, observations = perceive_demonstrations(films, perception, names=names)
    context.values.update({"perception": perception, "observations": observations})
    scores = [score_percepts(p, e, perception.positions_mm) for p, e in zip(percepts, episodes, strict=True)]
    still = sum(s["still_frames"] for s in scores)
    correct = sum(s["correct"] for s in scores)
    result = StageResult(blocks=[Paragraph(
        f"The robot's perception learned the object states from the still frames of the demonstrations with no "
        f"labels, then perceived every frame from the image alone: each block's position in mm, its object state, "
        f"whether the scene is still and whether a block is hidden. Blocks seen: "
        f"{', '.join(sorted({b for seen in percepts for one in seen for b in one.blocks}))}. Of the {still} frames it "
        f"judged still, {correct} had every block's state right (scored afterwards against the world's truth).")])
    for k, (episode, seen) in enumerate(zip(episodes, percepts, strict=True)):
        pairs = [(f.image, p) for f, p in zip(episode.frames, seen, strict=True) if p.still]
        seen_vs_perceived(context, pairs, f"perceived_demonstration_{k + 1}",
                          f"Demonstration {k + 1}: camera frames the robot judged still, with what it perceived",
                          result)
    for k, recording in enumerate(recordings):
        figure = context.path(f"figures/demonstration_{k + 1}.png")
        picture = plot_recording(recording, motion_segments(recording), figure)
        result.files.append(context.relative(picture))
        result.blocks.append(Image(context.relative(picture), caption=f"Demonstration {k + 1} as perceived: block "
                                   "positions over time; shaded: the motions found"))
    paths = plot_paths(observations, context.path("figures/trajectories.png"))
    result.files.append(context.relative(paths))
    result.blocks += [
        Table.of(["demonstration", "frames", "judged still", "states right", "share"], _score_rows(scores),
                 caption="What the robot perceived, scored against the truth"),
        Image(context.relative(paths), caption="Trajectories of every motion perceived"),
        Paragraph(f"Start: {_scene_text(observations[0].scenes[0])}. Goal: {_scene_text(observations[0].scenes[-1])}."),
    ]
    units = int((perception.states_.n_won_ > 0).sum())
    result.summary.append(f"Perceived through the camera: {sum(len(o.motions) for o in observations)} motions; "
                          f"object states right in {correct} of {still} still frames, learned without labels")
    result.data.update({"source": "camera", "frames": sum(s["frames"] for s in scores), "still_frames": still,
                        "correct": correct, "accuracy": round(correct / still, 4) if still else None, "units": units,
                        "demonstrations": scores})
    return result


def run_learn(context: DemoContext) -> StageResult:
    """Learn the task net from the observations (places: object states; transitions: actions)."""
    from ..task import learn_task

    observations = context.require("observations", "learn")
    perception = context.require("perception", "learn")
    task = learn_task(observations, name=context.definition.name, positions_mm=perception.positions_mm)
    net = task.net.copy()
    net.meta["goal"] = {pid: 1 for pid in task.goal}
    plan = task.plan() or []
    context.values.update({"task": task, "net": net, "sequence": tuple(plan)})
    rows = [[r["place"], r["id"], r["meaning"], r["initial_tokens"], r["goal"]] for r in task.place_rows()]
    result = StageResult(blocks=[
        Paragraph(f"Learned net {net.name!r}: {net.n_places} places (object states), "
                  f"{net.n_transitions} transitions (actions), from {len(observations)} demonstration(s) watched "
                  "through the camera."),
        Table.of(["place", "id", "meaning", "tokens at the start", "goal"], rows, caption="Places and their meanings"),
    ])
    result.summary.append(f"Learned the task net: {net.n_places} places, {net.n_transitions} transitions; "
                          f"plan {' '.join(plan) or 'none'}")
    result.data.update({"places": list(net.place_ids), "transitions": list(net.transition_ids),
                        "goal": list(task.goal), "plan": list(plan), "positions_mm": dict(task.positions_mm)})
    return result


def film_blocks(context: DemoContext, episode: Any, name: str, caption: str, result: StageResult) -> None:
    """Keyframes of a filmed run, and its GIF unless ``--no-video``."""
    if episode is None or not len(episode):
        return
    frames, times = [f.image for f in episode.frames], episode.times_s
    picks = sorted({round(i * (len(frames) - 1) / 5) for i in range(6)})
    sheet = write_keyframes([frames[i] for i in picks], [f"t = {times[i]:.1f} s" for i in picks],
                            context.path(f"figures/{name}_keyframes.png"))
    result.files.append(context.relative(sheet))
    result.blocks.append(Image(context.relative(sheet), caption=f"{caption}: keyframes"))
    if context.video:
        gif = write_gif(frames[::2], context.path(f"figures/{name}.gif"), fps=3.0)
        result.files.append(context.relative(gif))
        result.blocks.append(Image(context.relative(gif), caption=f"{caption} ({len(frames)} frames at 6 a second, "
                                   "every second one shown)"))


def run_imitate(context: DemoContext) -> StageResult:
    """The NAO arms carry the learned task out in a freshly staged world, perceived through the camera, filmed."""
    from ..experiments.session import physical_world, run_task

    task = context.require("task", "imitate")
    perception = context.require("perception", "imitate")
    definition = context.definition
    world: Any
    if context.world == "mujoco":  # the NAO in MuJoCo, seen by the fixed 3D camera
        from ..embodiment.mujoco.world import mujoco_world

        world = mujoco_world(definition.initial_scene(), definition.initial_x_mm, seed=int(context.seed) * 100 + 99,
                             jitter_mm=STAGING_JITTER_MM, camera_fault=context.camera_fault,
                             positions_mm=task.positions_mm)
    else:
        world = physical_world(definition.initial_scene(), definition.initial_x_mm,
                               seed=int(context.seed) * 100 + 99, executor="nao", jitter_mm=STAGING_JITTER_MM,
                               camera_fault=context.camera_fault, positions_mm=task.positions_mm)
    run, film = run_task(task, world, perception, film=True)
    if not run.world_at_goal:
        raise RuntimeError(f"the robot did not reach the goal: {run.reason}")
    result = StageResult()
    result.blocks.append(Paragraph(
        f"The NAO robot's arms fired {' '.join(run.fired)}: each step takes camera frames until the perception "
        "says the scene is still, reads it as a marking, searches the net for the shortest firing sequence to the "
        "goal, and rolls the first transition's exemplar motion out from the block's perceived position to where "
        f"its new state puts it, among the blocks as perceived. {run.deviations} deviation(s) from the predicted "
        "markings."))
    if world.executions:
        result.blocks.append(Table.of(
            ["block", "arm", "largest tracking error (mm)"],
            [[e["block"], e["side"], round(float(e["max_error_mm"]), 2)] for e in world.executions],
            caption="The arm chosen for each carry (the one reaching both ends best) and how closely it followed"))
    seen_vs_perceived(context, [(f.image, p) for f, p in run.looks if f.image is not None], "imitation_perceived",
                      "What the robot's camera showed at each decision, with what it perceived", result)
    film_blocks(context, film, "imitation", "The robot's run, as a second camera filmed it", result)
    result.summary.append(f"Imitation (NAO arms, through the camera): fired {' '.join(run.fired)}; goal reached")
    data = run.to_dict()
    data["goal_reached"] = bool(run.world_at_goal)
    result.data.update(data)
    return result


watch_stage = Stage("watch", "Watching demonstrations", run_watch,
                    "A person does the task in the block world; the robot's camera films each demonstration.")
perceive_stage = Stage("perceive", "Perceiving what was watched", run_perceive,
                       "Colour features per block from the camera frames; a self-organising map learns the object "
                       "states from the still frames without labels; every frame is perceived and each "
                       "demonstration cut into scenes and motions.")
learn_stage = Stage("learn", "Learning the task net", run_learn,
                    "Each object state seen becomes a place, each action a transition; demonstrations merge into "
                    "one net.")
imitate_stage = Stage("imitate", "Imitation in the world", run_imitate,
                      "The robot carries the learned net out in the block world, perceiving it through its camera.")

#: The stages over the world and task layers, in order (``imitate`` runs after the net stages).
WORLD_STAGES = (watch_stage, perceive_stage, learn_stage)

