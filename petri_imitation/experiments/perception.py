"""Perception against the world's ground truth: object states read from camera frames.

Half the stationary test frames come from seeded scenes of the block world (blocks side by
side, stacked, bridged across two, placed off-centre, and dropped so far off-centre that
physics makes them fall), settled in pymunk and watched by the camera while the hand moves
about, sometimes over a block; the other half from episodes of the world's demonstrator
doing the 2- and 3-block tasks in seeded orders, sometimes misplacing a block and tapping it
into line (stationary: the world at rest and no block held). The camera applies its full mix
of perturbations, scaled by ``perturb``. An
:class:`~petri_imitation.vision.states.ObjectStateRecognizer` learns object states without
labels from the frames that its stillness detector calls still (of separate training
scenes and, by default, of the test scenes, as the thesis's robot learned from what it
watched), then reads the states of every stationary test frame. A frame counts as correct
when every block's perceived state equals its true state (``petri_imitation.world.truth``);
frames where the hand hides a block are scored separately. ``som_consistency`` is the share
of block observations whose SOM unit is the unit most often given to their true state.
"""

from __future__ import annotations

import time
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

from .base import Experiment, ExperimentError, ExperimentResult, Option

__all__ = ["EXPERIMENT", "run"]

_FRAMES_PER_SCENE = 4
_LEARN_FROM = ("all", "train", "online")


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
    from ..vision.pipeline import Perception
    from ..world.camera import CameraCalibration
    from . import _perception_scenes as scenes

    perception = Perception(CameraCalibration())
    started = time.perf_counter()
    training = scenes.record(perception, train_frames, seed=seed * 2 + 1, perturb=perturb, frames_per_scene=4)
    settled = scenes.record(
        perception, frames - frames // 2, seed=seed * 2, perturb=perturb, frames_per_scene=_FRAMES_PER_SCENE
    )
    shown = scenes.record_demonstrations(perception, frames // 2, seed=seed * 2, perturb=perturb) if frames > 1 else []
    test = settled + shown
    # The map learns without labels from the frames its own stillness detector calls still.
    learning = training + test if learn_from == "all" else training
    perception.learn([r.features for r in learning if r.still_detected])
    per_frame = []
    for record in test:
        if learn_from == "online" and record.still_detected:
            perception.recognizer.partial_fit([record.features])  # keeps learning as it watches
        if record.stable:
            per_frame.append(_score(perception, record))
    elapsed = time.perf_counter() - started
    data = _summarise(per_frame, perception, elapsed, perturb, len(test))
    data["learn_from"] = learn_from
    data["per_frame"] = per_frame
    files = _write(out, data, perception, test)
    summary = (
        f"perception over {data['frames']} stationary frames (perturb {perturb}): state accuracy "
        f"{data['state_accuracy']:.4f} without occlusion ({data['clean_frames']} frames), "
        f"{data['occluded_state_accuracy']:.4f} with the hand over a block ({data['occluded_frames']} frames); "
        f"SOM consistency {data['som_consistency']:.4f} over {data['true_states']} true states"
    )
    return ExperimentResult("perception", data, summary, files)


def _describe(state: Any) -> str:
    from ..vision.states import UNKNOWN

    return state.describe() if state is not None else UNKNOWN


def _score(perception: Any, record: Any) -> dict[str, Any]:
    perceived = perception.states(record.features)
    units = perception.recognizer.units(record.features)
    true = {b: s.describe() for b, s in sorted(record.truth.items())}
    seen = {b: _describe(perceived[b]) if b in perceived else "not seen" for b in sorted(record.truth)}
    return {
        "scene": record.scene,
        "kind": record.kind,
        "frame": record.index,
        "perturbations": {k: round(float(v), 3) for k, v in record.perturbations.items()},
        "occluded": bool(record.occluded),
        "still_detected": bool(record.still_detected),
        "true": true,
        "perceived": seen,
        "som_unit": {b: int(u) for b, u in sorted(units.items())},
        "correct": true == seen,
    }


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
    per_frame: list[dict[str, Any]], perception: Any, elapsed_s: float, perturb: float, rendered: int
) -> dict[str, Any]:
    clean = [r for r in per_frame if not r["occluded"]]
    hidden = [r for r in per_frame if r["occluded"]]
    consistency, n_states = _consistency(clean)
    blocks_total = sum(len(r["true"]) for r in clean)
    blocks_right = sum(r["true"][b] == r["perceived"][b] for r in clean for b in r["true"])
    learned = sorted({perception.recognizer.describe_unit(u) for r in clean for u in r["som_unit"].values()})
    still_rows = [r for r in clean if r["frame"] > 0]
    return {
        "frames": len(per_frame),
        "rendered_frames": rendered,
        "clean_frames": len(clean),
        "occluded_frames": len(hidden),
        "perturb": perturb,
        "state_accuracy": _share(clean),
        "occluded_state_accuracy": _share(hidden),
        "block_state_accuracy": blocks_right / blocks_total if blocks_total else float("nan"),
        "som_consistency": consistency,
        "true_states": n_states,
        "learned_states_used": learned,
        "som_shape": [perception.recognizer.rows, perception.recognizer.cols],
        "som_topology": perception.recognizer.topology,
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


def _write(out: Path, data: dict[str, Any], perception: Any, test: list[Any]) -> list[Path]:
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
                "clean_frames",
                "occluded_frames",
                "state_accuracy",
                "occluded_state_accuracy",
                "block_state_accuracy",
                "som_consistency",
                "true_states",
                "still_detection_recall",
            )
        ),
    ]
    files.append(write_text_atomic(out / "perception.md", "\n".join(table) + "\n"))
    files.extend(figures.draw(out, data, perception, test))
    return files


EXPERIMENT = Experiment(
    name="perception",
    description="object states perceived from camera frames against the world's ground truth",
    run=run,
    options=(
        Option("frames", int, 1500, "stationary test frames to render and score", low=1),
        Option("perturb", float, 1.0, "scale of the camera's perturbations (1 = the full mix, 0 = clean)", low=0),
        Option("train_frames", int, 400, "frames of separate scenes the SOM learns from, without labels", low=1),
        Option(
            "learn_from",
            str,
            "all",
            "the SOM learns (no labels) from the still frames of the separate scenes and the test scenes "
            "('all'), of the separate scenes only ('train'), or of the separate scenes and then, frame by "
            "frame as it watches, of the test frames it has seen so far ('online', partial_fit)",
            choices=_LEARN_FROM,
        ),
    ),
    default_seed=0,
)
