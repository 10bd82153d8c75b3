"""The recovery experiments' steps and files: known errors (6.2.1), the unknown error (6.2.2), sweeps.

The task is the 3-block task net the task layer learns (``learn_task`` on the world's task
definition). ``world="physics"`` executes it in the pymunk block world (:mod:`.physical`):
the NAO arm through IK carries the blocks (``arm=False``: the plain hand), perception is the
world's true object states (``perception="truth"``) or its camera (``"vision"``: a SOM fitted on
two demonstrations that keeps learning from each still frame, :func:`.physical.perception_camera`),
and faults are physical (a release point shifted along x that
physics turns into a misalignment; a scripted person who rearranges blocks or taps one
into line). ``world="symbolic"`` uses the world of true states (:mod:`.symbolic`), where a
fault sets the outcome directly; the sweeps run there (see ``docs/recovery.md``).
"""

from __future__ import annotations

import time
import warnings
from pathlib import Path
from typing import Any

from ..analysis import reachability_graph
from ..files import write_json_atomic, write_text_atomic
from ..petrinet.marking import Marking
from ..petrinet.net import PetriNet
from ..states import ObjectState
from .errors import RecoveryError
from .executor import RecoveringExecutor, RunResult
from .faults import FaultSpec, draw_faults, parse_mix, world_for
from .symbolic import SymbolicWorld, marking_scene, scripted_help

__all__ = ["three_block", "physical_world", "run_known_study", "run_unknown_study", "run_sweep_study"]


def three_block() -> tuple[PetriNet, Marking, dict[str, ObjectState], list[str], list[Marking]]:
    """The learned 3-block task: net, goal, start scene, nominal plan (``t1 t2 t3``) and its markings."""
    from ..analysis import shortest_firing_sequence
    from ..task import learn_task
    from ..task.plans import task_observations
    from ..world.layout import LOCATION_X_MM, task

    definition = task("three_blocks")
    learned = learn_task(task_observations(definition, LOCATION_X_MM))
    net, goal = learned.net, learned.goal_marking
    plan = list(shortest_firing_sequence(net, goal).sequence or [])
    return net, goal, definition.initial_scene(), plan, net.fire_sequence(net.initial_marking, plan)


def physical_world(arm: bool, seed: int, camera: Any = None, **faults: Any) -> Any:
    """A :class:`~.physical.PhysicalWorld` of the 3-block task at its start (the NAO arm when ``arm``;
    perceived through ``camera`` when given, see :func:`~.physical.perception_camera`)."""
    from ..task.body import WorldBody
    from ..world.demonstrator import task_world
    from ..world.layout import LOCATION_X_MM
    from .physical import PhysicalWorld

    robot = None
    if arm:
        from ..robot.executor import NaoRobot

        robot = NaoRobot(random_state=seed)
    body = WorldBody(task_world("three_blocks"), LOCATION_X_MM, robot=robot)
    return PhysicalWorld(body, random_state=seed, camera=camera, **faults)


def _helper(world: Any) -> Any:
    from .physical import PhysicalWorld, physical_help

    return physical_help(world) if isinstance(world, PhysicalWorld) else scripted_help(world)


def _check_world(world: str) -> None:
    if world not in ("physics", "symbolic"):
        raise RecoveryError(f"world must be 'physics' or 'symbolic', not {world!r}")


def _named(m: Marking) -> dict[str, int]:
    return {p: n for p, n in zip(m.place_ids or (), m.tokens, strict=True) if n}


def _draw(net: PetriNet, out: Path, stem: str, marking: Marking | None = None) -> list[Path]:
    from ..drawing import GraphvizMissingWarning, render_net, render_reachability

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GraphvizMissingWarning)
        files = [render_net(net, out / f"{stem}_net.png").path]
        tree_net = net
        if marking is not None:
            tree_net = net.copy()
            tree_net.set_initial_marking(marking)
        files.append(render_reachability(tree_net, out / f"{stem}_reachability_tree.png", tree=True, named=True).path)
    return files


def _table(rows: list[dict[str, Any]], cols: list[str]) -> str:
    lines = ["| " + " | ".join(cols) + " |", "|" + " --- |" * len(cols)]
    lines += ["| " + " | ".join(str(r.get(c, "")) for c in cols) + " |" for r in rows]
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------- 6.2.1 known errors
def run_known_study(*, seed: int, out: Path, world: str = "physics", arm: bool = True,
                    perception: str = "truth") -> tuple[dict[str, Any], list[Path]]:
    """A person disturbs the outcome of the first action into each other valid marking; the robot finishes.

    ``perception`` (physics only): ``"truth"`` or ``"vision"`` (one camera, fitted on two
    demonstrations, perceives every case and keeps learning from case to case).
    """
    _check_world(world)
    camera, fit_s = _camera_for(world, perception, seed)
    net, goal, start, plan, run = three_block()
    graph = reachability_graph(net)
    valid = [graph.marking(i) for i in range(graph.n_states)]
    expected = run[1]
    cases = []
    for k, target in enumerate(m for m in valid if m != expected):
        t0 = time.perf_counter()
        if world == "physics":
            place = physical_world(arm, seed, camera, arrange={0: marking_scene(target)})
        else:
            place = world_for(FaultSpec("interference", 0, "interference", tuple(_named(target))), start, run, plan)
        result = RecoveringExecutor(net, goal, helper=_helper(place)).run(place)
        known = [e for e in result.events if e.kind == "known_error"]
        cases.append({
            "case": k + 1, "disturbed_to": sorted(_named(target)), "detected": bool(known),
            "recovery": known[0].detail["recovery"] if known else None,
            "plan_after": known[0].detail["plan"] if known else None, "fired": result.fired,
            "asked": result.asked, "reached_goal": result.reached_goal,
            "world_at_goal": place.scene == marking_scene(goal), "seconds": round(time.perf_counter() - t0, 4),
        })
    data = {
        "seed": seed, "places": len(net.place_ids), "transitions": len(net.transition_ids),
        "valid_markings": len(valid), "nominal_plan": plan, "expected_after_t1": sorted(_named(expected)),
        "cases": cases, "all_finished": all(c["reached_goal"] and c["world_at_goal"] for c in cases),
        "world": _world_label(world, arm, perception),
        **_camera_data(camera, fit_s),
    }
    files = _draw(net, out, "task")
    cols = ["case", "disturbed_to", "recovery", "plan_after", "fired", "asked", "reached_goal"]
    files.append(write_text_atomic(out / "known_errors.md", _table(cases, cols)))
    files.append(write_json_atomic(out / "known_errors.json", data))
    return data, files


def _world_label(world: str, arm: bool, perception: str = "truth") -> str:
    if world == "symbolic":
        return "symbolic: true object states, faults set outcomes directly"
    seen = ("the camera (SOM fitted on 2 demonstrations, learning incrementally)" if perception == "vision"
            else "the world's true object states")
    return ("physics: pymunk block world, " + ("the NAO arm through IK" if arm else "the plain hand")
            + ", perception = " + seen)


def _camera_for(world: str, perception: str, seed: int) -> tuple[Any, float]:
    """The camera for ``perception`` (None for the true states) and the seconds its fit took."""
    from .physical import perception_camera

    if world == "symbolic" and perception != "truth":
        raise RecoveryError(f"perception {perception!r} needs the physical world; the symbolic world has true "
                            "states only")
    t0 = time.perf_counter()
    camera = perception_camera(perception, seed) if world == "physics" else None
    return camera, time.perf_counter() - t0


def _camera_data(camera: Any, fit_s: float) -> dict[str, Any]:
    """What the camera learned: perception, fit time, still frames learned from, units recruited."""
    if camera is None:
        return {"perception": "truth"}
    return {"perception": "vision", "camera_fit_seconds": round(fit_s, 3), "camera_frames_learned":
            camera.frames_learned_, "camera_units_recruited": int(camera.recognizer_.n_recruited_)}


# ---------------------------------------------------------------------------- 6.2.2 unknown error
def _misalign(before: dict, after: dict, transition: str) -> dict:
    green = after["green"]
    return {**after, "green": ObjectState("green", green.location, green.support, aligned=False)}


def _run_with_misalignment(net: PetriNet, goal: Marking, start: dict[str, ObjectState], step: int, *,
                           world: str, arm: bool, seed: int, offset_mm: float,
                           camera: Any = None) -> tuple[RunResult, Any]:
    if world == "physics":
        place = physical_world(arm, seed, camera, offsets_mm={step: offset_mm})
    else:
        place = SymbolicWorld(dict(start), outcomes={step: _misalign})
    return RecoveringExecutor(net, goal, helper=_helper(place)).run(place), place


def _run_row(name: str, result: RunResult, world: Any, goal: Marking) -> dict[str, Any]:
    return {"run": name, "fired": result.fired, "asked": result.asked, "taught": result.taught,
            "reached_goal": result.reached_goal, "world_at_goal": world.scene == marking_scene(goal),
            "recoveries": [e.detail.get("recovery") for e in result.events if e.kind == "known_error"],
            "places": len(result.net.place_ids), "transitions": len(result.net.transition_ids),
            "events": [e.to_dict() for e in result.events if e.kind != "fired"]}


def run_unknown_study(*, seed: int, out: Path, world: str = "physics", arm: bool = True,
                      offset_mm: float = 14.0, perception: str = "truth") -> tuple[dict[str, Any], list[Path]]:
    """Green set down misaligned at t3: the robot asks, learns t3fail and t4, verifies; a second run recovers alone.

    ``offset_mm``: in the physical world, how far off-centre along x the arm lets the green block go;
    ``perception`` (physics only): ``"truth"`` or ``"vision"`` (one camera, fitted on two
    demonstrations, perceives both runs and keeps learning).
    """
    from .. import pnml
    _check_world(world)
    camera, fit_s = _camera_for(world, perception, seed)
    net, goal, start, plan, run = three_block()
    step = plan.index("t3")
    options: dict[str, Any] = {"world": world, "arm": arm, "seed": seed, "offset_mm": offset_mm, "camera": camera}
    first, w1 = _run_with_misalignment(net, goal, start, step, **options)
    second, w2 = _run_with_misalignment(first.net, first.goal, start, step, **options)
    accepted = [(ext, rep) for ext, rep in first.extensions if rep.accepted]
    files = _draw(net, out, "task")
    data: dict[str, Any] = {
        "seed": seed, "places_before": len(net.place_ids), "transitions_before": len(net.transition_ids),
        "runs": [_run_row("first", first, w1, goal), _run_row("second", second, w2, goal)],
        "learned_once_then_alone": first.taught == 1 and second.asked == 0 and second.reached_goal,
        "world": _world_label(world, arm, perception), **_camera_data(camera, fit_s),
        "disturbance": (f"green released {offset_mm} mm off-centre at {plan[step]}" if world == "physics"
                        else f"green set down misaligned at {plan[step]} (outcome set directly)"),
    }
    if accepted:
        ext, report = accepted[-1]
        data.update(places_after=len(ext.net.place_ids), transitions_after=len(ext.net.transition_ids),
                    extension=ext.to_dict(), verification=report.to_dict(),
                    new_places={p: ext.net.place(p).meta.get("state") for p in ext.new_places},
                    arcs={t: {"inputs": sorted(ext.net.preset(t)), "outputs": sorted(ext.net.postset(t))}
                          for t in ext.net.transition_ids})
        files += _draw(ext.net, out, "extended")
        files += _draw(ext.net, out, "extended_from_error", marking=ext.error)
        files.append(write_text_atomic(out / "verification.md", report.to_markdown()))
        files.append(write_json_atomic(out / "verification.json", report.to_dict()))
        path = out / "extended.pnml"
        pnml.dump(ext.net, path)
        files.append(path)
    files.append(write_json_atomic(out / "unknown_error.json", data))
    return data, files


# ---------------------------------------------------------------------------- sweeps
def run_sweep_study(*, seed: int, out: Path, trials: int, workers: int, dask: str | None, mix: str,
                    blunder_rate: float, world: str = "symbolic", progress: Any = None,
                    perception: str = "truth") -> tuple[dict[str, Any], list[Path]]:
    """``trials`` seeded episodes with faults from ``mix``; the summary and every episode as files.

    ``perception`` (physics only): ``"vision"`` perceives each episode through a copy of one
    camera fitted on two demonstrations.
    """
    from .sweep import recovery_sweep

    camera, fit_s = _camera_for(world, perception, seed)
    net, goal, start, plan, run = three_block()
    graph = reachability_graph(net)
    valid = [graph.marking(i) for i in range(graph.n_states)]
    specs = draw_faults(run, plan, valid, trials, seed, parse_mix(mix), blunder_rate=blunder_rate,
                        slide_steps=[0] if world == "physics" else None)
    result = recovery_sweep(net, goal, start, specs, run, plan, workers=workers, dask=dask or None, world=world,
                            progress=progress, camera=camera)
    summary = {"seed": seed, "mix": parse_mix(mix), "blunder_rate": blunder_rate, **result.summary(),
               "taught_variants": result.taught_variants,
               "world": _world_label(world, False, perception), **_camera_data(camera, fit_s)}
    rows = [{"kind": k, **v} for k, v in summary["by_fault"].items()]
    cols = ["kind", "injected", "detected", "recovered_alone", "taught", "recovered_after_teaching", "tolerated",
            "failed", "unrecoverable"]
    files = [write_json_atomic(out / "recovery_summary.json", summary),
             write_text_atomic(out / "recovery_by_fault.md", _table(rows, cols)),
             write_json_atomic(out / "recovery_episodes.json", result.episodes)]
    files += _draw(result.net, out, "learned")
    return summary, files
