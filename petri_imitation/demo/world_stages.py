"""Stages over the world and task layers: demonstrations watched, the task net learned, the task imitated.

- ``watch``: a person (the world's human-like hand) does the task in the pymunk block world
  once per order the task allows; each demonstration is recorded (truth mode: the world's
  true object states with each frame) and cut into motions (:func:`petri_imitation.task.observe`);
- ``learn``: the task net is learned from those observations (:func:`petri_imitation.task.learn_task`);
  later stages draw, verify and write it;
- ``imitate``: the robot carries the learned net out in a freshly staged world (blocks set out
  with a seeded jitter), filmed by the world's camera.
"""

from __future__ import annotations

from typing import Any

from ..report import Image, Paragraph, Table
from .context import DemoContext
from .filming import FrameGrabber, write_gif, write_keyframes
from .pipeline import Stage, StageResult
from .plots import plot_paths, plot_recording

__all__ = ["WORLD_STAGES", "watch_stage", "learn_stage", "imitate_stage", "robot_for", "world_task"]

#: Jitter of the blocks set out by hand before imitation, in mm.
STAGING_JITTER_MM = 4.0


def world_task(context: DemoContext) -> Any:
    """The world layer's task definition for ``context.task`` (``two-blocks`` -> ``two_blocks``)."""
    from ..world.layout import TASKS

    return TASKS[context.task.replace("-", "_")]


def _scene_text(scene: dict[str, Any]) -> str:
    return "; ".join(scene[b].describe() for b in sorted(scene))


def _demonstrate(demonstrate: Any, world: Any, order: list[Any], seed: int, name: str) -> Any:
    """Call the task layer's ``demonstrate``, with the locations' x when its signature still takes them."""
    import inspect

    from ..world.layout import LOCATION_X_MM

    if "location_x_mm" in inspect.signature(demonstrate).parameters:
        return demonstrate(world, order, LOCATION_X_MM, random_state=seed, name=name)
    return demonstrate(world, order, random_state=seed, name=name)


def _film_scenes(context: DemoContext, world: Any, seed: int) -> None:
    """Keep perturbed camera frames and true scenes for the perception stage, when the vision layer is there."""
    from .vision_stages import SceneCamera, vision_layer_present

    if vision_layer_present():
        film = SceneCamera(max(1, int(round(1 / (6.0 * world.dt_s)))), random_state=seed)
        world.observers.append(film)
        context.values.setdefault("films", []).append(film)


def _watch_one(context: DemoContext, definition: Any, order: list[Any], k: int, result: StageResult) -> Any:
    from ..task.demonstration import demonstrate
    from ..task.imitation import staged_world
    from ..task.observe import motion_segments, observe
    from ..world.layout import LOCATION_X_MM

    seed = int(context.seed) * 100 + k
    world = staged_world(definition.initial_scene(), dict(LOCATION_X_MM), dict(definition.initial_x_mm),
                         jitter_mm=STAGING_JITTER_MM, random_state=seed)
    _film_scenes(context, world, seed)
    recording = _demonstrate(demonstrate, world, order, seed, f"demonstration {k + 1}")
    observation = observe(recording)
    segments = motion_segments(recording)
    picture = plot_recording(recording, segments, context.path(f"figures/demonstration_{k + 1}.png"))
    result.files.append(context.relative(picture))
    result.blocks.append(Image(context.relative(picture), caption=f"Demonstration {k + 1} "
                               f"({', '.join(p.block for p in order)} in this order): block positions "
                               "over time; shaded: the motions found"))
    return recording, observation


def run_watch(context: DemoContext) -> StageResult:
    """Record one demonstration per order of the task, cut each into scenes and motions."""
    definition = world_task(context)
    orders = definition.orders()
    result = StageResult(blocks=[Paragraph(f"Task {definition.name}: {definition.description}. "
                                           f"{len(orders)} demonstration(s), one per order the task allows.")])
    observations, rows = [], []
    for k, order in enumerate(orders):
        context.advance(k, len(orders), f"demonstration {k + 1}")
        recording, observation = _watch_one(context, definition, order, k, result)
        observations.append(observation)
        rows.append([recording.name, len(recording.times_s), round(recording.times_s[-1], 1),
                     " then ".join(m.block for m in observation.motions), len(observation.scenes)])
    context.advance(len(orders), len(orders))
    paths = plot_paths(observations, context.path("figures/trajectories.png"))
    result.files.append(context.relative(paths))
    result.blocks += [
        Table.of(["demonstration", "frames", "seconds", "blocks moved", "still scenes"], rows,
                 caption="What was watched (frames at 6 per second)"),
        Image(context.relative(paths), caption="Trajectories of every motion watched"),
        Paragraph(f"Start: {_scene_text(observations[0].scenes[0])}. "
                  f"Goal: {_scene_text(observations[0].scenes[-1])}."),
    ]
    context.values["observations"] = observations
    result.summary.append(f"Watched {len(observations)} demonstration(s) of {definition.name}: "
                          f"{sum(len(o.motions) for o in observations)} motions")
    result.data.update({"task": definition.name, "demonstrations": [
        {"name": r[0], "frames": r[1], "seconds": r[2], "moved": str(r[3]).split(" then ")} for r in rows]})
    return result


def run_learn(context: DemoContext) -> StageResult:
    """Learn the task net from the observations (places: object states; transitions: actions)."""
    from ..task import learn_task

    observations = context.require("observations", "learn")
    task = learn_task(observations)
    net = task.net.copy()
    net.meta["goal"] = {pid: 1 for pid in task.goal}
    plan = task.plan()
    context.values.update({"task": task, "net": net, "sequence": tuple(plan.sequence or ())})
    rows = [[r["place"], r["id"], r["meaning"], r["initial_tokens"], r["goal"]] for r in task.place_rows()]
    result = StageResult(blocks=[
        Paragraph(f"Learned net {net.name!r}: {net.n_places} places (object states), "
                  f"{net.n_transitions} transitions (actions), from {len(observations)} demonstration(s)."),
        Table.of(["place", "id", "meaning", "tokens at the start", "goal"], rows, caption="Places and their meanings"),
    ])
    result.summary.append(f"Learned the task net: {net.n_places} places, {net.n_transitions} transitions; "
                          f"plan {' '.join(plan.sequence or []) or 'none'}")
    result.data.update({"places": list(net.place_ids), "transitions": list(net.transition_ids),
                        "goal": list(task.goal), "plan": list(plan.sequence or [])})
    return result


def _film(context: DemoContext, world: Any) -> FrameGrabber:
    grabber = FrameGrabber(every=max(1, int(round(1 / (6.0 * world.dt_s)))), random_state=int(context.seed))
    grabber.grab(world)
    world.observers.append(grabber)
    return grabber


def _keyframes(context: DemoContext, grabber: FrameGrabber, result: StageResult) -> None:
    frames = grabber.frames
    picks = sorted({round(i * (len(frames) - 1) / 5) for i in range(6)})
    sheet = write_keyframes([frames[i] for i in picks], [f"t = {grabber.times_s[i]:.1f} s" for i in picks],
                            context.path("figures/imitation_keyframes.png"))
    result.files.append(context.relative(sheet))
    result.blocks.append(Image(context.relative(sheet), caption="Keyframes of the robot's run, as the camera saw it"))
    if context.video:
        gif = write_gif(frames, context.path("figures/imitation.gif"))
        result.files.append(context.relative(gif))
        result.blocks.append(Image(context.relative(gif),
                                   caption=f"The whole run ({len(frames)} frames, 6 per second)"))


def robot_for(context: DemoContext) -> tuple[Any, str]:
    """The NAO arms (robot layer's executor) when installed, else None and why."""
    from ..task.errors import TaskError
    from ..task.study import make_robot

    try:
        return make_robot("nao", int(context.seed)), "The NAO robot's arms (inverse kinematics on the arm model)"
    except TaskError as error:
        return None, f"{error}; an exact hand carried the blocks instead of the NAO arm"


def run_imitate(context: DemoContext) -> StageResult:
    """Carry the learned task out with the robot in a freshly staged world, filmed."""
    from ..task.body import WorldBody
    from ..task.imitation import imitate, staged_world
    from ..world.layout import LOCATION_X_MM

    task = context.require("task", "imitate")
    definition = world_task(context)
    world = staged_world(definition.initial_scene(), dict(LOCATION_X_MM), dict(definition.initial_x_mm),
                         jitter_mm=STAGING_JITTER_MM, random_state=int(context.seed) * 100 + 99)
    grabber = _film(context, world)
    robot, arm = robot_for(context)
    body = WorldBody(world, LOCATION_X_MM, robot=robot)
    run = imitate(task, body)
    grabber.grab(world)  # the scene at the end
    if not run.goal_reached:
        raise RuntimeError(f"the robot did not reach the goal: {run.cause or 'goal not reached'}")
    who = arm if robot is not None else "An exact hand"
    result = StageResult(notes=[] if robot is not None else [arm])
    result.blocks.append(Paragraph(
        f"{who} fired {' '.join(run.fired)}: each step perceives the scene as a marking, searches the net for the "
        "shortest firing sequence to the goal, and rolls the first transition's exemplar motion out to the blocks "
        f"as they stand. Goal reached: {'yes' if run.goal_reached else 'no'}; {len(run.deviations)} deviation(s) "
        "from the predicted markings."))
    executions = list(getattr(body, "executions", []))
    if executions:
        result.blocks.append(Table.of(
            ["block", "arm", "largest tracking error (mm)"],
            [[e.get("block"), e.get("side"), round(float(e.get("max_error_mm", 0.0)), 2)] for e in executions],
            caption="How closely the arm followed each planned path"))
    _keyframes(context, grabber, result)
    result.summary.append(f"Imitation ({'NAO arms' if robot is not None else 'exact hand'}): "
                          f"fired {' '.join(run.fired)}; goal reached")
    result.data.update(run.to_dict())
    return result


watch_stage = Stage("watch", "Watching demonstrations", run_watch,
                    "A person does the task in the block world; each demonstration is recorded and cut into motions "
                    "where the blocks rest.")
learn_stage = Stage("learn", "Learning the task net", run_learn,
                    "Each object state seen becomes a place, each action a transition; demonstrations merge into "
                    "one net.")
imitate_stage = Stage("imitate", "Imitation in the world", run_imitate,
                      "The robot carries the learned net out in the block world.")

#: The stages over the world and task layers, in order (``imitate`` runs after the net stages).
WORLD_STAGES = (watch_stage, learn_stage)
