"""Perception against the world's ground truth: object states read from camera frames.

Half the stationary test frames come from seeded scenes of the block world (blocks side by
side, stacked, bridged across two, placed off-centre, and dropped so far off-centre that
physics makes them fall), settled in pymunk and filmed with the hand held somewhere above or
over a block; the other half from episodes of the world's demonstrator doing the 2- and
3-block tasks in seeded orders, sometimes misplacing a block and tapping it into line
(stationary: the world at rest and no block held). The camera applies its full mix of
perturbations, scaled by ``perturb``.

The robot's own front end, :class:`~petri_imitation.vision.perceiver.CameraPerceiver`, the one
the loop perceives through, learns everything from the frames without labels: its calibration
from the table's ruler, the blocks' colours, the positions, and the object states (a SOM of
continuous features of the blocks it sees resting in frames it judges still). It learns from
separate training scenes and, by default, the test frames too (as the thesis's robot learned
from what it watched), then reads every test frame in order. A frame counts as correct when
every block's perceived state, its location named as the world names the position nearest the
robot's own, equals its true state (``petri_imitation.world.truth``); frames where the hand
hides a block are scored separately. As in the loop, the robot reads a frame when it judges the
scene still (its own stillness test: the first frames of a scene are not yet still), so
``state_accuracy`` is over the stationary frames it judges still, and
``stationary_state_accuracy`` over every stationary frame. ``som_consistency`` is the share of
block observations whose SOM unit is the unit most often given to their true state;
``units_per_true_state`` how many units read one true state (the perceiver's positions are
finer than the world's names, so one world state may be several of the robot's).

``learn_from``: ``online`` (default, the loop's way) fits on the training scenes, then learns
from each still test frame as it reads it; ``all`` fits on the training scenes and the test
frames, then reads them, still learning; ``train`` fits on the training scenes only and learns
nothing more.
"""

from __future__ import annotations

import time
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

from .base import CAMERA_MAX_PERTURB, Experiment, ExperimentError, ExperimentResult, Option

__all__ = ["EXPERIMENT", "run"]

_FRAMES_PER_SCENE = 5
_LEARN_FROM = ("all", "train", "online")
UNKNOWN = "unknown"
"""What a seen block whose state the perceiver cannot read is scored as."""


def run(*, seed: int, out: Path, frames: int, perturb: float, train_frames: int, learn_from: str) -> ExperimentResult:
    """Measure perception over ``frames`` stationary test frames (see the module docstring)."""
    if frames < 1 or train_frames < _FRAMES_PER_SCENE:
        raise ExperimentError(
            f"frames ({frames}) must be >= 1 and train_frames ({train_frames}) >= {_FRAMES_PER_SCENE}"
        )
    if learn_from not in _LEARN_FROM:
        raise ExperimentError(f"learn_from = {learn_from!r} must be one of {', '.join(_LEARN_FROM)}")
    if not 0 <= perturb <= 3:
        raise ExperimentError(f"perturb = {perturb} must lie in [0, 3]")
    from ..vision.errors import VisionError
    from ..vision.perceiver import CameraPerceiver
    from . import _perception_scenes as scenes

    started = time.perf_counter()
    training = scenes.record(train_frames, seed=seed * 2 + 1, perturb=perturb, frames_per_scene=_FRAMES_PER_SCENE)
    settled = scenes.record(frames - frames // 2, seed=seed * 2, perturb=perturb, frames_per_scene=_FRAMES_PER_SCENE)
    shown = scenes.record_demonstrations(frames // 2, seed=seed * 2, perturb=perturb) if frames > 1 else []
    test = settled + shown
    # The robot learns without labels from the frames alone (what it judges still is its own call).
    perceiver = CameraPerceiver(random_state=seed, learn_online=False)
    try:
        perceiver.fit([r.image for r in (training + test if learn_from == "all" else training)])
    except VisionError as exc:
        raise ExperimentError(f"the perceiver could not learn from the training frames: {exc}") from None
    perceiver.learn_online = learn_from != "train"  # as in the loop, it goes on learning from still frames
    per_frame = read_frames(perceiver, test)
    elapsed = time.perf_counter() - started
    data = _summarise(per_frame, perceiver, elapsed, perturb, len(test))
    data["learn_from"] = learn_from
    data["per_frame"] = per_frame
    files = _write(out, data, test)
    summary = (
        f"perception over {data['frames']} stationary frames (perturb {perturb}), by the robot's camera perceiver: "
        f"state accuracy {data['state_accuracy']:.4f} without occlusion ({data['clean_frames']} frames), "
        f"{data['occluded_state_accuracy']:.4f} with the hand over a block ({data['occluded_frames']} frames); "
        f"SOM consistency {data['som_consistency']:.4f} over {data['true_states']} true states"
    )
    return ExperimentResult("perception", data, summary, files)


def read_frames(perceiver: Any, test: list[Any]) -> list[dict[str, Any]]:
    """Each test frame read in order (stillness starts afresh with each scene or episode); the scored
    rows of the stationary ones (each record gets its ``perceived`` descriptions too)."""
    from .scoring import in_world_terms

    rows: list[dict[str, Any]] = []
    current = None
    for record in test:
        if record.scene != current:
            perceiver.reset()
            current = record.scene
        percept = perceiver.perceive(record.frame())
        if not record.stable:
            continue
        perceived = in_world_terms(percept.scene, perceiver.positions_mm)
        units = perceiver.last_units
        true = {b: s.describe() for b, s in sorted(record.truth.items())}
        seen = {b: perceived[b].describe() if b in perceived else UNKNOWN if b in percept.blocks else "not seen"
                for b in sorted(record.truth)}
        record.perceived, record.judged_still = seen, bool(percept.still)
        rows.append({
            "scene": record.scene,
            "kind": record.kind,
            "frame": record.index,
            "perturbations": {k: round(float(v), 3) for k, v in record.perturbations.items()},
            "occluded": bool(record.occluded),
            "still_detected": bool(percept.still),
            "true": true,
            "perceived": seen,
            "som_unit": {b: int(u) for b, u in sorted(units.items()) if b in record.truth},
            "correct": true == seen,
        })
    return rows


def _consistency(rows: list[dict[str, Any]]) -> tuple[float, int]:
    units: dict[str, Counter[int]] = defaultdict(Counter)
    for row in rows:
        for block, desc in row["true"].items():
            if block in row["som_unit"]:
                units[desc][row["som_unit"][block]] += 1
    total = sum(sum(c.values()) for c in units.values())
    majority = sum(c.most_common(1)[0][1] for c in units.values())
    return (majority / total if total else 0.0), len(units)


def _share(rows: list[dict[str, Any]]) -> float:
    return sum(r["correct"] for r in rows) / len(rows) if rows else float("nan")


def _summarise(
    per_frame: list[dict[str, Any]], perceiver: Any, elapsed_s: float, perturb: float, rendered: int
) -> dict[str, Any]:
    from .scoring import in_world_terms

    judged = [r for r in per_frame if r["still_detected"]]  # what the robot reads and acts on
    clean = [r for r in judged if not r["occluded"]]
    hidden = [r for r in judged if r["occluded"]]
    stationary = [r for r in per_frame if not r["occluded"]]
    consistency, n_states = _consistency(clean)
    blocks_total = sum(len(r["true"]) for r in clean)
    blocks_right = sum(r["true"][b] == r["perceived"][b] for r in clean for b in r["true"])
    learned = set()
    for unit in {u for r in clean for u in r["som_unit"].values()}:
        state = perceiver.states_.state_of(unit, perceiver.hues_, perceiver.positions_, perceiver._position_settings)
        if state is not None:
            learned.add(in_world_terms({state.block: state}, perceiver.positions_mm)[state.block].describe())
    window = perceiver._still_settings.window
    still_rows = [r for r in stationary if r["frame"] >= window - 1]
    units: dict[str, set[int]] = defaultdict(set)
    for r in clean:
        for block, desc in r["true"].items():
            if block in r["som_unit"]:
                units[desc].add(r["som_unit"][block])
    return {
        "frames": len(per_frame),
        "rendered_frames": rendered,
        "judged_still_frames": len(judged),
        "clean_frames": len(clean),
        "occluded_frames": len(hidden),
        "perturb": perturb,
        "perceiver": "CameraPerceiver (calibration, colours, positions and SOM states learned from the frames)",
        "state_accuracy": _share(clean),
        "occluded_state_accuracy": _share(hidden),
        "stationary_frames": len(stationary),
        "stationary_state_accuracy": _share(stationary),
        "units_per_true_state": round(sum(len(u) for u in units.values()) / len(units), 3) if units else None,
        "block_state_accuracy": blocks_right / blocks_total if blocks_total else float("nan"),
        "som_consistency": consistency,
        "true_states": n_states,
        "learned_states_used": sorted(learned),
        "som_shape": [perceiver.som_rows, perceiver.som_cols],
        "blocks_found": list(perceiver.blocks_),
        "positions_mm": {k: round(v, 1) for k, v in perceiver.positions_mm.items()},
        "still_detection_recall": _mean(r["still_detected"] for r in still_rows),
        "seconds": round(elapsed_s, 2),
        "errors": [
            {"frame": r["frame"], "scene": r["scene"], "true": r["true"], "perceived": r["perceived"]}
            for r in clean
            if not r["correct"]
        ][:20],
    }


def _mean(flags: Any) -> float:
    values = [bool(f) for f in flags]
    return sum(values) / len(values) if values else float("nan")


def _write(out: Path, data: dict[str, Any], test: list[Any]) -> list[Path]:
    from ..files import write_json_atomic, write_text_atomic
    from . import _perception_figures as figures

    files = [write_json_atomic(out / "perception.json", data)]
    table = [
        "| measure | value |",
        "| --- | --- |",
        *(
            f"| {key} | {data[key]:.4f} |" if isinstance(data[key], float) else f"| {key} | {data[key]} |"
            for key in (
                "frames",
                "judged_still_frames",
                "clean_frames",
                "occluded_frames",
                "state_accuracy",
                "occluded_state_accuracy",
                "block_state_accuracy",
                "som_consistency",
                "units_per_true_state",
                "true_states",
                "stationary_state_accuracy",
                "still_detection_recall",
            )
        ),
    ]
    files.append(write_text_atomic(out / "perception.md", "\n".join(table) + "\n"))
    files.extend(figures.draw(out, data, test))
    return files


EXPERIMENT = Experiment(
    name="perception",
    description="object states perceived from camera frames against the world's ground truth",
    run=run,
    options=(
        Option("frames", int, 1500, "stationary test frames to render and score", low=1),
        Option("perturb", float, 1.0, "scale of the camera's perturbations (1 = the full mix, 0 = clean)", low=0,
               high=CAMERA_MAX_PERTURB),
        Option("train_frames", int, 400, "frames of separate scenes the perceiver learns from, without labels",
               low=1),
        Option(
            "learn_from",
            str,
            "online",
            "the robot's perceiver learns (no labels) from the frames of the separate scenes, then from each "
            "still test frame as it reads it ('online', the loop's way); from the separate scenes and the "
            "test frames before reading ('all'); or from the separate scenes only ('train')",
            choices=_LEARN_FROM,
        ),
    ),
    default_seed=0,
)
