"""A loaded task net checked before use: its stored task and every transition's motion.

:func:`validate_task_net` is what :func:`~petri_imitation.task.persist.load_task_net` runs, so
that a file edited by hand or by another tool fails at once, naming the file and the element,
instead of deep inside imitation with a raw ``OverflowError``, ``KeyError`` or ``TypeError``.

Checked: ``meta["task"]`` (``goal`` a non-empty list of distinct place ids, one per block;
``blocks`` and ``initial_scenes`` lists of names; ``positions_mm`` a mapping of names to finite
x), and per action ``meta["block"]`` and, when present, ``meta["motion"]``: a known ``kind``,
every number finite, a duration of at most :data:`MAX_DURATION_S` and at most
:data:`MAX_SAMPLES` samples, and a trial roll-out from its own start to its own goal that stays
finite and within :data:`MAX_COORDINATE_MM` of the origin. An action with no motion model (a net
written from a plan) is carried along a straight lift-carry-place stroke. Failure outcomes are
not actions; a learned correction may carry the record of the person's correction instead of a
motion model.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..petrinet.net import PetriNet
from .errors import TaskError
from .motions import rollout
from .planning import CORRECTION, FAILURE_OUTCOME
from .tasknet import state_from_meta

__all__ = ["validate_task_net", "MAX_DURATION_S", "MAX_SAMPLES", "MAX_COORDINATE_MM"]

#: Longest motion a task net may store, in seconds.
MAX_DURATION_S = 3600.0
#: Most samples a stored DMP may roll out to (``duration / dt``).
MAX_SAMPLES = 1_000_000
#: Farthest a stored motion may go from the world's origin, in mm (1 km: far beyond any arm's reach).
MAX_COORDINATE_MM = 1e6


def validate_task_net(net: PetriNet, source: str) -> None:
    """Raise TaskError (``"{source}: ..."``, naming the field or transition) unless the task can be executed."""
    _check_task(net, source)
    for tid, transition in net.transitions.items():
        kind = transition.meta.get("kind")
        if kind == FAILURE_OUTCOME or (kind == CORRECTION and not _replayable(transition.meta.get("motion"))):
            continue
        _check_transition(tid, transition.meta, source)


def _check_positions(positions: object, source: str) -> None:
    if not isinstance(positions, Mapping) or not all(
            isinstance(k, str) and isinstance(v, int | float) and np.isfinite(v) for k, v in positions.items()):
        raise TaskError(f"{source}: the task's positions_mm must map position names to finite x in mm, "
                        f"got {positions!r}")


def _trial_rollout(model: Mapping[str, Any]) -> None:
    """Roll ``model`` out from its own start to its own goal; TaskError when that is not sane."""
    start, goal, duration, samples = _extent(model)
    if not (0.0 < duration <= MAX_DURATION_S):
        raise TaskError(f"duration {duration} s is not in (0, {MAX_DURATION_S:g}]")
    if samples > MAX_SAMPLES:
        raise TaskError(f"a roll-out would take {samples:.3g} samples (limit {MAX_SAMPLES:,})")
    with np.errstate(over="raise", invalid="raise"):
        path = rollout(model, start, goal, samples=8)
    if not np.isfinite(path).all():
        raise TaskError("its trial roll-out is not finite")
    if np.abs(path).max() > MAX_COORDINATE_MM:
        raise TaskError(f"its trial roll-out reaches {np.abs(path).max():.3g} mm from the origin "
                        f"(limit {MAX_COORDINATE_MM:g} mm)")


def _replayable(model: object) -> bool:
    return isinstance(model, Mapping) and model.get("kind") in ("path", "dmp")


def _check_task(net: PetriNet, source: str) -> None:
    task = net.meta.get("task")
    if not isinstance(task, Mapping):
        return  # TaskNet.from_net says the net carries no task
    goal = task.get("goal")
    if not isinstance(goal, list) or not goal or not all(isinstance(p, str) for p in goal):
        raise TaskError(f"{source}: the task's goal must be a non-empty list of place ids, got {goal!r}")
    unknown = [p for p in goal if not net.is_place(p)]
    if unknown:
        raise TaskError(f"{source}: goal place(s) {unknown} are not places of net {net.id!r}")
    if len(set(goal)) != len(goal):
        raise TaskError(f"{source}: the goal lists a place twice: {goal}")
    blocks = [state_from_meta(p, net.place(p).meta).block for p in goal]
    if len(set(blocks)) != len(blocks):
        raise TaskError(f"{source}: the goal puts a block in two states: {dict(zip(goal, blocks, strict=True))}")
    for key in ("blocks", "initial_scenes"):
        value = task.get(key, [])
        if not isinstance(value, list):
            raise TaskError(f"{source}: the task's {key} must be a list, got {value!r}")
    _check_positions(task.get("positions_mm", {}), source)
    for scene in task.get("initial_scenes", []):
        if not isinstance(scene, list) or not all(isinstance(p, str) and net.is_place(p) for p in scene):
            raise TaskError(f"{source}: an initial scene must be a list of place ids, got {scene!r}")


def _check_transition(tid: str, meta: Mapping[str, Any], source: str) -> None:
    where = f"{source}: transition {tid!r}"
    if not isinstance(meta.get("block"), str):
        raise TaskError(f"{where} names no block it moves (meta 'block': {meta.get('block')!r})")
    model = meta.get("motion")
    if model is None:
        return  # carried along a straight stroke
    if not isinstance(model, Mapping):
        raise TaskError(f"{where}: its motion model is not a mapping (meta 'motion': {model!r})")
    bad = _non_finite(model, "motion")
    if bad is not None:
        raise TaskError(f"{where}: {bad} is not a finite number")
    try:
        _trial_rollout(model)
    except TaskError as exc:
        raise TaskError(f"{where}: motion cannot be replayed: {exc}") from None
    except (FloatingPointError, OverflowError, KeyError, TypeError, ValueError, IndexError) as exc:  # MotionError too
        raise TaskError(f"{where}: motion cannot be replayed: {type(exc).__name__}: {exc}") from None


def _extent(model: Mapping[str, Any]) -> tuple[np.ndarray, np.ndarray, float, float]:
    """A motion's own start and goal (x, y mm), its duration (s) and how many samples a DMP roll-out takes."""
    kind = model.get("kind")
    if kind == "path":
        points = np.asarray(model["points_mm"], dtype=float)
        if points.ndim != 2 or points.shape[1] != 2 or len(points) < 2:
            raise TaskError(f"points_mm must have shape (S >= 2, 2), got {points.shape}")
        if np.abs(points).max() > MAX_COORDINATE_MM:
            raise TaskError(f"points_mm reach {np.abs(points).max():.3g} mm from the origin "
                            f"(limit {MAX_COORDINATE_MM:g} mm)")
        return points[0], points[-1], float(model.get("duration_s", 1.5)), float(len(points))
    if kind == "dmp":
        dmp = model["dmp"]
        y0, goal = np.asarray(dmp["y0"], dtype=float), np.asarray(dmp["goal"], dtype=float)
        duration, dt = float(dmp["duration"]), float(dmp["dt"])
        if not dt > 0:
            raise TaskError(f"dt {dt} s is not positive")
        return y0[:2], goal[:2], duration, duration / dt
    raise TaskError(f"unknown exemplar kind {kind!r}; expected 'path' or 'dmp'")


def _non_finite(value: Any, where: str) -> str | None:
    """The path (``motion.dmp.weights[0][3]``) of the first number in ``value`` that is not finite, or None."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return None if np.isfinite(value) else f"{where} = {value!r}"
    if isinstance(value, Mapping):
        items: Any = ((f"{where}.{k}", v) for k, v in value.items())
    elif isinstance(value, (list, tuple)):
        items = ((f"{where}[{i}]", v) for i, v in enumerate(value))
    else:
        return None
    for path, item in items:
        found = _non_finite(item, path)
        if found is not None:
            return found
    return None
