"""Stages over the recovery layer: an error recovered through the net, an unknown error taught once.

Both run the learned net with the one executor (:class:`petri_imitation.recovery.RecoveringExecutor`).
With ``context.world == "physics"`` (the default) the world is the pymunk block world
(:class:`petri_imitation.embodiment.physical.PhysicalWorld`: the NAO arms carry the blocks, physics
decides where they end, a scripted person corrects), perceived through the camera by a copy of
the perception learned while watching, and filmed; with ``"symbolic"`` it is the fast symbolic
world of true object states with faults set directly
(:class:`~petri_imitation.embodiment.symbolic.SymbolicWorld`).

- ``recover``: during the robot's first action a person puts the block back where it was.
  The marking perceived is one the net knows, so the robot plans again from it, alone.
- ``teach``: the last action's block is let go off-centre (physics: the release point shifted by
  :data:`RELEASE_OFFSET_MM`, a scripted fault; symbolic: set misaligned), or, in the 3D world, set down
  turned about the vertical by the NAO's own wrist limits (no scripted fault: a rigid grip, the held wrist,
  the camera reading the turn), a state the net has no place for. The
  robot asks; the person corrects it; the correction extends the net (a failure transition and
  a correction transition), which replaces the old net only once verified; the extended net is
  written as PNML beside the first. A second run with the same fault recovers with no help.
"""

from __future__ import annotations

import copy
from dataclasses import replace
from typing import Any

from ..drawing import render_net, render_reachability
from ..report import Image, Paragraph, Summary, SummaryItem, Table
from .context import DemoContext
from .drawing import draw_into
from .pipeline import Stage, StageResult
from .world_stages import STAGING_JITTER_MM, film_blocks, seen_vs_perceived

__all__ = ["RECOVERY_STAGES", "recover_stage", "teach_stage", "RELEASE_OFFSET_MM"]

#: How far off-centre along x the robot lets the last block go in the physical world, in mm.
RELEASE_OFFSET_MM = 14.0


def _events_table(run: Any, caption: str) -> Table:
    rows = []
    for event in run.events:
        detail = {k: v for k, v in event.to_dict().items() if k not in ("action", "kind", "transition")}
        text = ", ".join(f"{k}: {v}" for k, v in detail.items())
        rows.append([event.action, event.kind, event.transition or "", text[:160]])
    return Table.of(["after action", "event", "transition", "detail"], rows, caption=caption)


def _run(context: DemoContext, task: Any, faults: dict[str, Any], attempt: int) -> tuple[Any, Any]:
    """One run of the executor in a fresh world; (result, film) (film None in the symbolic world)."""
    from ..embodiment.physical import PhysicalWorld
    from ..embodiment.symbolic import SymbolicPerception, SymbolicWorld
    from ..experiments.session import physical_world, run_task
    from ..recovery import person_help

    definition = context.definition
    if context.world == "mujoco":  # the 3D world, its faults its own or the physical ones
        from ..embodiment.mujoco.world import mujoco_world

        options = dict(faults.get("mujoco", faults.get("physics", {})))
        seeing = context.require("perception", "recover")
        if options.pop("read_turn", False):  # the 3D-specific step that reads a block's turn about the vertical
            seeing = copy.deepcopy(seeing)
            seeing.learn_turn([f for film in context.require("episodes", "teach") for f in film.frames])
        world3d = mujoco_world(definition.initial_scene(), definition.initial_x_mm,
                               seed=int(context.seed) * 100 + 50 + attempt, jitter_mm=STAGING_JITTER_MM,
                               camera_fault=context.camera_fault, positions_mm=task.positions_mm, **options)
        return run_task(task, world3d, seeing, helper=person_help(world3d), film=True)
    if context.world == "physics":
        world: PhysicalWorld | SymbolicWorld = physical_world(definition.initial_scene(), definition.initial_x_mm,
                                    seed=int(context.seed) * 100 + 50 + attempt, executor="nao",
                                    jitter_mm=STAGING_JITTER_MM, camera_fault=context.camera_fault,
                                    positions_mm=task.positions_mm, **faults.get("physics", {}))
        perception: Any = context.require("perception", "recover")
    else:
        world = SymbolicWorld(task.scene(task.net.initial_marking), faults=faults.get("symbolic", {}))
        perception = SymbolicPerception()
    return run_task(task, world, perception, helper=person_help(world), film=context.world == "physics")


def _where(context: DemoContext) -> str:
    if context.world == "mujoco":
        return "in the 3D MuJoCo world, perceived through its 3D camera (physics decides where the blocks end)"
    if context.world == "physics":
        return "in the pymunk block world, perceived through the camera (physics decides where the blocks end)"
    return "in the fast symbolic world of true object states, with the faults set directly"


def run_recover(context: DemoContext) -> StageResult:
    """A person undoes the robot's first action; the robot notices and recovers by search in the net."""
    task = context.require("task", "recover")
    start = task.scene(task.net.initial_marking)
    first = (task.plan() or ["?"])[0]

    def put_back(before: dict[str, Any], after: dict[str, Any], transition: str) -> dict[str, Any]:
        return dict(before)

    outcome, film = _run(context, task, {"physics": {"arrange": {0: start}}, "symbolic": {0: put_back}}, 0)
    if not outcome.world_at_goal:
        raise RuntimeError(f"the robot did not recover: {outcome.reason}")
    result = StageResult(blocks=[
        Paragraph(f"Run {_where(context)}. During the robot's first action ({first}) a person puts the block back "
                  f"where it was. The robot fired {' '.join(outcome.fired)}, asked for help {outcome.asked} time(s), "
                  "and reached the goal."),
        _events_table(outcome, "What the executor saw and did"),
    ])
    seen_vs_perceived(context, [(f.image, p) for f, p in outcome.looks if f.image is not None], "recovery_perceived",
                      "What the camera showed at each decision, with what the robot perceived", result)
    film_blocks(context, film, "recovery", "The error and its recovery", result)
    result.summary.append(f"Error recovered: fired {' '.join(outcome.fired)}, asked {outcome.asked}; goal reached")
    result.data.update({**outcome.to_dict(), "world": context.world})
    return result


def _last_action_faults(task: Any) -> dict[str, Any]:
    """The plan's last action: its block let go off-centre (physics) or set misaligned (symbolic)."""
    from ..task.targets import moves_of

    plan = task.plan() or []
    moved = sorted(moves_of(task, plan[-1]))

    def misalign(before: dict[str, Any], after: dict[str, Any], transition: str) -> dict[str, Any]:
        return {**after, **{b: replace(after[b], aligned=False) for b in moved}}

    index = len(plan) - 1
    return {"physics": {"offsets_mm": {index: RELEASE_OFFSET_MM}}, "symbolic": {index: misalign},
            "mujoco": {"grip": "full", "wrist": "hold", "read_turn": True}}


def _verification(run: Any) -> Summary:
    extension, report = run.extensions[-1]
    items = [SummaryItem(c.name, c.held, c.detail, "ok" if c.held else ("unknown" if c.held is None else "fail"))
             for c in report.checks.values()]
    return Summary(tuple(items), caption=f"Verification of the extension (failure {extension.failure}, correction "
                   f"{extension.correction}): {'accepted' if report.accepted else 'refused'}")


def _trees(context: DemoContext, first: Any, result: StageResult) -> None:
    """The extended net's reachability tree, and the tree rebuilt from the error marking (thesis figure 6.3)."""
    extension = first.extensions[-1][0]
    from_error = first.net.copy()
    from_error.set_initial_marking(extension.error)
    for net, name, caption in ((first.net, "reachability_tree_extended", "The extended net's reachability tree"),
                               (from_error, "reachability_tree_from_error",
                                "The reachability tree rebuilt from the error marking (thesis figure 6.3)")):
        target = context.path(f"figures/{name}.svg")

        def draw(net: Any = net, target: Any = target) -> Any:
            return render_reachability(net, target, tree=True, named=True, engine=context.engine)

        drawn = draw_into(result, context, draw)
        result.blocks.append(Image(context.relative(drawn.path), caption=caption))


def run_teach(context: DemoContext) -> StageResult:
    """An unknown error: asked once, the correction learned and verified; the second time recovered alone."""
    from ..task.persist import save_task_net

    task = context.require("task", "teach")
    faults = _last_action_faults(task)
    first, _ = _run(context, task, faults, 1)
    if not (first.world_at_goal and first.taught >= 1):
        raise RuntimeError(f"the unknown error was not taught: {first.reason}")
    second, film = _run(context, first.task, faults, 2)
    if not (second.world_at_goal and second.asked == 0):
        raise RuntimeError(f"the taught error was not recovered alone: {second.reason}")
    result = StageResult()
    pnml_path = context.path(f"{context.definition.name}_extended.pnml")
    save_task_net(first.task, pnml_path)
    result.files.append(context.relative(pnml_path))
    drawn = draw_into(result, context, lambda: render_net(first.net, context.path("figures/net_extended.svg"),
                                                          engine=context.engine))
    extension = first.extensions[-1][0]
    fault = (f"the robot lets the last block go {RELEASE_OFFSET_MM:g} mm off-centre"
             if context.world in ("physics", "mujoco") else "the last action leaves its block misaligned")
    if context.world == "mujoco":  # the thesis's error by the NAO's kinematics and physics (docs/world3d.md)
        fault = ("no fault is scripted: the NAO holds the blocks rigidly (grip full) with its wrist held level and "
                 "square, and where its joint ranges allow no such pose (green let go at the centre of red and "
                 "blue) it sets the block down turned about the vertical; the camera reads the turn from the two "
                 "faces it then sees (vision.faces)")
    result.blocks += [
        Paragraph(f"Run {_where(context)}: {fault}, a state the net has no place for. First run: fired "
                  f"{' '.join(first.fired)}, asked {first.asked} time(s), {first.taught} extension(s) accepted "
                  f"(new places {', '.join(extension.new_places)}). Second run with the same fault: fired "
                  f"{' '.join(second.fired)}, asked {second.asked} time(s): recovered alone. The extended net is "
                  f"written as PNML: {context.relative(pnml_path)}."),
        _verification(first),
        Image(context.relative(drawn.path), caption=f"The net after learning the correction: "
              f"{first.net.n_places} places, {first.net.n_transitions} transitions"),
    ]
    _trees(context, first, result)
    result.blocks += [_events_table(first, "First run: what the executor saw and did"),
                      _events_table(second, "Second run: the learned correction used alone")]
    seen_vs_perceived(context, [(f.image, p) for f, p in first.looks if f.image is not None], "teach_perceived",
                      "First run: what the camera showed at each decision, with what the robot perceived", result)
    film_blocks(context, film, "recovered_alone", "Second run, the learned correction used alone", result)
    result.summary.append(f"Unknown error taught once ({extension.failure} + {extension.correction}), "
                          f"then recovered alone: {' '.join(second.fired)}")
    result.data.update({"world": context.world, "first": first.to_dict(), "second": second.to_dict(),
                        "extension": extension.to_dict(), "verification": first.extensions[-1][1].to_dict(),
                        "extended_pnml": context.relative(pnml_path)})
    return result


recover_stage = Stage("recover", "An error, recovered through the net", run_recover,
                      "The learned net carried out with monitoring; a known error marking is recovered by a new "
                      "plan from it.")
teach_stage = Stage("teach", "An unknown error, taught once", run_teach,
                    "A correction shown once extends the net, after verification; then the robot recovers alone.")

#: The recovery stages, in order.
RECOVERY_STAGES = (recover_stage, teach_stage)
