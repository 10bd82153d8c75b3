"""The recovery experiments' steps and files: known errors (6.2.1), the unknown error (6.2.2), sweeps.

The task is the 3-block task. In the physical world (``world="physics"``, the default) the robot
first learns it by watching a person twice through the camera (:func:`.session.learn_by_watching`),
then runs it in the pymunk block world, perceived through the camera by a copy of the perception
it learned (which keeps learning from the still frames it sees), carried by the NAO arms through
IK (``arm=False``: the plain hand); faults are physical (a release point shifted along x that
physics turns into a misalignment; a scripted person who rearranges blocks or taps one into
line; a camera glitch). In the fast symbolic world (``world="symbolic"``) the net is learned from
the task's symbolic demonstrations and faults set the outcome directly. Every run is scored
against the world's truth afterwards (``world_at_goal``).
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..analysis import reachability_graph
from ..embodiment.physical import PhysicalWorld
from ..embodiment.protocols import Perception
from ..embodiment.symbolic import SymbolicPerception, SymbolicWorld
from ..files import write_json_atomic, write_text_atomic
from ..petrinet.marking import Marking
from ..petrinet.net import PetriNet
from ..recovery.executor import RunResult
from ..recovery.help import person_help
from ..states import ObjectState
from ..task.plans import definition_task_net
from ..task.tasknet import TaskNet
from ..world.layout import TASKS
from ._recovery_faults import FaultSpec, draw_faults, parse_mix, physical_world_for, world_for
from ._recovery_options import check_world_options
from .base import ExperimentError
from .session import learn_by_watching, run_task

__all__ = ["Setting", "setting", "run_known_study", "run_unknown_study", "run_sweep_study"]

WORLDS = ("physics", "symbolic")


@dataclass
class Setting:
    """The 3-block task as the robot knows it in one world: the task net, the perception, the nominal
    plan and its markings, how it was learned."""

    world: str
    arm: bool
    task: TaskNet
    perception: Perception
    plan: list[str]
    run: list[Marking]
    learned: dict[str, Any]

    @property
    def executor(self) -> str:
        return "nao" if self.arm else "hand"

    def label(self) -> str:
        if self.world == "symbolic":
            return "symbolic (fast mode): true object states as symbols, faults set outcomes directly"
        return ("physics: pymunk block world, " + ("the NAO arms through IK" if self.arm else "the plain hand")
                + ", perceived through the camera (SOM learned from 2 watched demonstrations, learning on)")

    def world_for(self, spec: FaultSpec, seed: int) -> PhysicalWorld | SymbolicWorld:
        if self.world == "physics":
            return physical_world_for(spec, self.task, self.run, seed=seed, executor=self.executor)
        return world_for(spec, self.task, self.run)


def setting(world: str, *, arm: bool, seed: int, perception: str | None = None) -> Setting:
    """The 3-block task in ``world``: learned by watching through the camera (physics) or from the
    catalogue's symbolic demonstrations (symbolic)."""
    if world not in WORLDS:
        raise ExperimentError(f"world must be one of {', '.join(WORLDS)}, not {world!r}")
    check_world_options({"world": world, "perception": perception})  # None: the world's own
    definition = TASKS["three_blocks"]
    t0 = time.perf_counter()
    seen: Perception
    if world == "physics":
        learned = learn_by_watching(definition, demos=2, seed=seed)
        task, seen = learned.task, learned.perception
        how: dict[str, Any] = {"learned_from": "2 demonstrations watched through the camera",
                               "perception_accuracy": [s["accuracy"] for s in learned.perception_scores]}
    else:
        task, seen = definition_task_net(definition), SymbolicPerception()
        how = {"learned_from": "the catalogue's symbolic demonstrations (fast mode)"}
    how["learn_seconds"] = round(time.perf_counter() - t0, 3)
    plan = task.plan() or []
    return Setting(world, arm, task, seen, plan, task.net.fire_sequence(task.net.initial_marking, plan), how)


def _named(m: Marking) -> dict[str, int]:
    return dict(m.named())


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
                    perception: str | None = None) -> tuple[dict[str, Any], list[Path]]:
    """A person disturbs the outcome of the first action into each other valid marking; the robot finishes."""
    s = setting(world, arm=arm, seed=seed, perception=perception)
    graph = reachability_graph(s.task.net)
    valid = [graph.marking(i) for i in range(graph.n_states)]
    expected = s.run[1]
    cases = []
    for k, target in enumerate(m for m in valid if m != expected):
        t0 = time.perf_counter()
        place = s.world_for(FaultSpec("interference", 0, "interference", tuple(_named(target))), seed)
        result, _ = run_task(s.task, place, s.perception, helper=person_help(place))
        known = [e for e in result.events if e.kind == "known_error"]
        cases.append({
            "case": k + 1, "disturbed_to": sorted(_named(target)), "detected": bool(known),
            "recovery": known[0].detail["recovery"] if known else None,
            "plan_after": known[0].detail["plan"] if known else None, "fired": result.fired,
            "asked": result.asked, "reached_goal": result.reached_goal,
            "world_at_goal": result.world_at_goal, "seconds": round(time.perf_counter() - t0, 4),
        })
    data = {
        "seed": seed, "places": len(s.task.net.place_ids), "transitions": len(s.task.net.transition_ids),
        "valid_markings": len(valid), "nominal_plan": s.plan, "expected_after_t1": sorted(_named(expected)),
        "cases": cases, "all_finished": all(c["reached_goal"] and c["world_at_goal"] for c in cases),
        "world": s.label(), "perception": "camera" if world == "physics" else "symbolic", **s.learned,
    }
    files = _draw(s.task.net, out, "task")
    cols = ["case", "disturbed_to", "recovery", "plan_after", "fired", "asked", "reached_goal"]
    files.append(write_text_atomic(out / "known_errors.md", _table(cases, cols)))
    files.append(write_json_atomic(out / "known_errors.json", data))
    return data, files


# ---------------------------------------------------------------------------- 6.2.2 unknown error
def _misalign(before: dict, after: dict, transition: str) -> dict:
    green = after["green"]
    return {**after, "green": ObjectState("green", green.location, green.support, aligned=False)}


def _misaligned_run(s: Setting, task: TaskNet, step: int, *, seed: int, offset_mm: float) -> RunResult:
    spec = FaultSpec("misalign_medium", step, "misalign")
    place: PhysicalWorld | SymbolicWorld
    if s.world == "physics":
        place = physical_world_for(spec, task, s.run, seed=seed, executor=s.executor, offset_mm=offset_mm)
    else:
        place = world_for(spec, task, s.run)
    return run_task(task, place, s.perception, helper=person_help(place))[0]


def _run_row(name: str, result: RunResult) -> dict[str, Any]:
    return {"run": name, "fired": result.fired, "asked": result.asked, "taught": result.taught,
            "reached_goal": result.reached_goal, "world_at_goal": result.world_at_goal,
            "recoveries": [e.detail.get("recovery") for e in result.events if e.kind == "known_error"],
            "places": len(result.net.place_ids), "transitions": len(result.net.transition_ids),
            "events": [e.to_dict() for e in result.events if e.kind != "fired"]}


def run_unknown_study(*, seed: int, out: Path, world: str = "physics", arm: bool = True,
                      offset_mm: float = 14.0, perception: str | None = None) -> tuple[dict[str, Any], list[Path]]:
    """Green set down misaligned at t3: the robot asks, learns t3fail and t4, verifies; a second run recovers alone.

    ``offset_mm``: in the physical world, how far off-centre along x the arm lets the green block go.
    """
    from .. import pnml

    s = setting(world, arm=arm, seed=seed, perception=perception)
    step = s.plan.index("t3")
    first = _misaligned_run(s, s.task, step, seed=seed, offset_mm=offset_mm)
    second = _misaligned_run(s, first.task, step, seed=seed, offset_mm=offset_mm)
    accepted = [(ext, rep) for ext, rep in first.extensions if rep.accepted]
    net = s.task.net
    files = _draw(net, out, "task")
    data: dict[str, Any] = {
        "seed": seed, "places_before": len(net.place_ids), "transitions_before": len(net.transition_ids),
        "runs": [_run_row("first", first), _run_row("second", second)],
        "learned_once_then_alone": first.taught == 1 and second.asked == 0 and bool(second.world_at_goal),
        "world": s.label(), "perception": "camera" if world == "physics" else "symbolic", **s.learned,
        "disturbance": (f"green released {offset_mm} mm off-centre at {s.plan[step]}" if world == "physics"
                        else f"green set down misaligned at {s.plan[step]} (outcome set directly)"),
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
                    blunder_rate: float, world: str = "physics", arm: bool = True, progress: Any = None,
                    perception: str | None = None) -> tuple[dict[str, Any], list[Path]]:
    """``trials`` seeded episodes with faults from ``mix``; the summary and every episode as files."""
    from ._recovery_sweep import connected

    with connected(dask or None) as client:  # --dask: a scheduler that does not answer stops the study at once
        return _sweep_study(seed=seed, out=out, trials=trials, workers=workers, dask=client, mix=mix,
                            blunder_rate=blunder_rate, world=world, arm=arm, progress=progress,
                            perception=perception)


def _sweep_study(*, seed: int, out: Path, trials: int, workers: int, dask: Any, mix: str, blunder_rate: float,
                 world: str, arm: bool, progress: Any, perception: str | None) -> tuple[dict[str, Any], list[Path]]:
    from ._recovery_sweep import recovery_sweep

    s = setting(world, arm=arm, seed=seed, perception=perception)
    graph = reachability_graph(s.task.net)
    valid = [graph.marking(i) for i in range(graph.n_states)]
    specs = draw_faults(s.run, s.plan, valid, trials, seed, parse_mix(mix), blunder_rate=blunder_rate,
                        slide_steps=[0] if world == "physics" else None)
    result = recovery_sweep(s.task, specs, s.run, s.plan, workers=workers, dask=dask, world=world,
                            progress=progress, perception=s.perception if world == "physics" else None,
                            executor=s.executor)
    summary = {"seed": seed, "mix": parse_mix(mix), "blunder_rate": blunder_rate, **result.summary(),
               "taught_variants": result.taught_variants, "world": s.label(),
               "perception": "camera" if world == "physics" else "symbolic", **s.learned}
    rows = [{"kind": k, **v} for k, v in summary["by_fault"].items()]
    cols = ["kind", "injected", "detected", "recovered_alone", "taught", "recovered_after_teaching", "tolerated",
            "failed", "unrecoverable"]
    files = [write_json_atomic(out / "recovery_summary.json", summary),
             write_text_atomic(out / "recovery_by_fault.md", _table(rows, cols)),
             write_json_atomic(out / "recovery_episodes.json", result.episodes)]
    files += _draw(result.task.net, out, "learned")
    return summary, files
