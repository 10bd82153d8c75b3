"""Watching demonstrations through the camera: frames -> percepts -> observations -> the task net.

The robot learns a task from what it sees only (thesis 5.2.1). For each demonstration it has the
camera's frames; its perception first learns the object states from the still frames of all
of them, with no labels, then perceives every frame again; each demonstration's percepts become
a :class:`~.observe.Recording` (positions and states per frame), cut into scenes and motions by
:func:`~.observe.observe`; the motions are recognised (DMPs and affinity propagation,
:func:`~.recognition.recognise_actions`), and the observations are trained into one net and
merged (:func:`~.merging.learn_task`). The net keeps the positions the perception names states by, so
the robot can place blocks there.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from ..embodiment.protocols import Frame, Percept
from .errors import TaskError
from .events import Observation
from .merging import learn_task
from .observe import Recording, observe
from .tasknet import TaskNet

__all__ = ["LearningPerception", "Watched", "model_correction", "perceive_all", "perceive_demonstrations", "watch"]


class LearningPerception(Protocol):
    """A perception that learns object states from recordings of frames before it perceives them."""

    def learn_frames(self, recordings: Sequence[Sequence[Frame]]) -> object:
        """Learn from the still frames of each recording (no labels)."""
        ...

    def reset(self) -> object:
        """Forget the recent frames (a new recording starts)."""
        ...

    def perceive(self, frame: Frame) -> Percept:
        ...

    @property
    def positions_mm(self) -> Mapping[str, float]:
        """x (mm) of each named position the perceived states use."""
        ...


@dataclass
class Watched:
    """What watching gave: the task net, each demonstration's (labelled) observation, recording and
    percepts, and the action clusters (None when the motions were not recognised)."""

    task: TaskNet
    observations: list[Observation]
    recordings: list[Recording]
    percepts: list[list[Percept]]
    clusters: Any = None


def perceive_all(perception: LearningPerception, frames: Sequence[Frame]) -> list[Percept]:
    """Every frame of one recording perceived in order (the perception's history reset first)."""
    perception.reset()
    return [perception.perceive(frame) for frame in frames]


def perceive_demonstrations(recordings: Sequence[Sequence[Frame]], perception: LearningPerception, *,
                            names: Sequence[str] | None = None
                            ) -> tuple[list[list[Percept]], list[Recording], list[Observation]]:
    """The perception learns from the still frames of all ``recordings`` (no labels), then perceives
    each recording; its percepts, its :class:`~.observe.Recording` and its observation.

    TaskError when the frames show nothing to learn from (a blank or frozen camera).
    """
    if not recordings:
        raise TaskError("no demonstrations to watch")
    labels = list(names) if names is not None else [f"demonstration {k + 1}" for k in range(len(recordings))]
    perception.learn_frames(recordings)
    percepts = [perceive_all(perception, frames) for frames in recordings]
    recs = [Recording.from_percepts(p, name=label) for p, label in zip(percepts, labels, strict=True)]
    observations = [observe(r) for r in recs]
    if not any(o.motions for o in observations):
        raise TaskError("the camera saw no block move in any demonstration: is it frozen?")
    return percepts, recs, observations


def watch(recordings: Sequence[Sequence[Frame]], perception: LearningPerception, *, recognise: bool = True,
          random_state: int = 0, names: Sequence[str] | None = None, name: str = "task") -> Watched:
    """Learn the task net from the frames of ``recordings`` (one sequence per demonstration).

    ``recognise``: label the motions by DMPs and affinity propagation (else by their effect,
    with the demonstrated path as exemplar); ``names`` name the demonstrations. TaskError when
    the frames show nothing to learn from (a blank or frozen camera).
    """
    percepts, recs, observations = perceive_demonstrations(recordings, perception, names=names)
    clusters = None
    if recognise:
        from .recognition import recognise_actions

        observations, clusters = recognise_actions(observations, random_state=random_state)
    task = learn_task(observations, name=name, positions_mm=perception.positions_mm)
    return Watched(task, observations, recs, percepts, clusters)


def model_correction(frames: Sequence[Frame], perception: LearningPerception) -> dict[str, Any]:
    """The motion of a person's correction, watched through the camera: the block that moved most
    over the frames, its perceived path cut at rest (:func:`~.observe.motion_segments`) and modelled
    by a DMP (:func:`~.motions.dmp_exemplar`); the exemplar dict, with ``block`` and, when the
    camera saw it, the block's tilt before and after (``start_tilt_deg``, ``end_tilt_deg``: a
    person who sets a tilted block right turns it as they carry it).

    TaskError when the frames show no block moving.
    """
    import numpy as np

    from .motions import dmp_exemplar
    from .observe import motion_segments

    percepts = perceive_all(perception, frames)
    recording = Recording.from_percepts(percepts, name="correction")
    segments = motion_segments(recording)
    if not segments:
        raise TaskError("the camera saw no block move in the correction")
    best: tuple[float, str, int, int] | None = None
    for first, last in segments:
        for block in recording.blocks:
            path = recording.positions_mm(block)[first:last + 1]
            moved = float(np.linalg.norm(path[-1] - path[0]))
            if best is None or moved > best[0]:
                best = (moved, block, first, last)
    assert best is not None
    _, block, first, last = best
    trajectory = recording.positions_mm(block)[first:last + 1]
    exemplar = {**dmp_exemplar(trajectory, recording.dt_s, n_basis=5), "block": block, "watched": True}
    before, after = recording.tilt_deg(block, first), recording.tilt_deg(block, last)
    if before is not None and after is not None:
        exemplar.update(start_tilt_deg=round(before, 2), end_tilt_deg=round(after, 2))
    return exemplar
