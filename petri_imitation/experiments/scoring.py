"""Scoring: the one place that reads the simulator's true state, to judge what the robot did and saw.

The robot's modules (perception, learning, execution, monitoring) never read the truth; the
experiments and the demo score their results here, after the fact:

- :func:`score_run`: did the world really end in the goal scene (``RunResult.world_at_goal``);
- :func:`score_percepts`: how often the states the robot read in the frames it judged still
  match the world's true states at those frames.

The robot names the positions it learned its own way (``C``, ``L1``, ``R2`` ...); the world's
truth uses the layout's names (``L``, ``CL``, ``C`` ...). :func:`in_world_terms` translates a
scene of the robot's into the world's: each named position to the layout's position nearest
its x.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

from ..embodiment.protocols import Embodiment, Percept
from ..recovery.executor import RunResult
from ..states import ObjectState
from ..world.episode import Episode
from ..world.layout import nearest_location

__all__ = ["in_world_terms", "score_percepts", "score_run", "true_scenes"]


def in_world_terms(scene: Mapping[str, ObjectState], positions_mm: Mapping[str, float]) -> dict[str, ObjectState]:
    """``scene`` with each location named as the world's layout names the position nearest its x
    (``positions_mm``: x of the scene's position names; a name it lacks is kept)."""
    out = {}
    for block, state in scene.items():
        x = positions_mm.get(state.location)
        location = nearest_location(x) if x is not None else state.location
        out[block] = replace(state, location=location)
    return out


def score_run(result: RunResult, world: Embodiment) -> RunResult:
    """Set ``result.world_at_goal`` from the world's true scene; returns ``result``."""
    where = result.task.positions_mm
    result.world_at_goal = in_world_terms(world.truth(), where) == in_world_terms(result.task.scene(result.goal), where)
    return result


def true_scenes(record: Episode | Any) -> list[dict[str, ObjectState]]:
    """The true scene of each frame of ``record``: a 2D :class:`~.world.episode.Episode` (its truth holds
    each block's state and pose) or a 3D film (its ``truth`` holds the scenes)."""
    if isinstance(record, Episode):
        return [{b: t.state for b, t in truth.items()} for truth in record.truth]
    return [dict(scene) for scene in record.truth]


def score_percepts(percepts: Sequence[Percept], record: Episode | Any,
                   positions_mm: Mapping[str, float] | None = None) -> dict[str, Any]:
    """The perceived states of the still frames against the truth of the same frames of ``record``
    (a 2D episode or a 3D film, see :func:`true_scenes`).

    Returns JSON: ``frames`` (all), ``still_frames`` (judged still by the robot), ``correct``
    (still frames whose every block was read in its true state), ``accuracy`` (None without
    still frames), ``blocks_seen`` and ``blocks_true`` (sorted names).
    """
    truths = true_scenes(record)
    if len(percepts) != len(truths):
        raise ValueError(f"{len(percepts)} percepts for a recording of {len(truths)} frames")
    still = [k for k, p in enumerate(percepts) if p.still]
    where = dict(positions_mm or {})
    correct = sum(in_world_terms(percepts[k].scene, where) == truths[k] for k in still)
    seen = sorted({b for p in percepts for b in p.blocks})
    true_blocks = sorted(truths[0]) if truths else []
    return {"frames": len(percepts), "still_frames": len(still), "correct": int(correct),
            "accuracy": round(correct / len(still), 4) if still else None,
            "blocks_seen": seen, "blocks_true": true_blocks}
