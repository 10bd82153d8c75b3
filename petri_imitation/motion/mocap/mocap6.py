"""The mocap6 data set (Fox, Hughes, Sudderth and Jordan 2014): six CMU exercise sequences.

``mocap6.mat`` holds, per sequence, ``X`` (frames, 12 channels, zero-mean, block-averaged to
10 frames per second), ``TrueZ`` (per-frame exercise label 1..12), ``filename`` and the
channel and action names. Labels here are 0-based indices into ``action_names``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import MotionError

__all__ = ["Mocap6", "Mocap6Sequence", "read_mocap6"]


@dataclass
class Mocap6Sequence:
    """One recording: ``name`` like ``"13_29"``, ``X`` shape (T, 12), ``labels`` shape (T,), ``frame_rate`` Hz."""

    name: str
    X: np.ndarray
    labels: np.ndarray
    frame_rate: float


@dataclass
class Mocap6:
    sequences: list[Mocap6Sequence]
    action_names: list[str]
    channel_names: list[str]


def _text(cell: object) -> str:
    array = np.asarray(cell).reshape(-1)
    while array.dtype == object and array.size == 1:
        array = np.asarray(array[0]).reshape(-1)
    return str(array[0]) if array.size else ""


def read_mocap6(path: str | Path) -> Mocap6:
    """Read ``mocap6.mat`` (the file, or the folder holding it)."""
    from scipy.io import loadmat
    from scipy.io.matlab import MatReadError

    path = Path(path)
    if path.is_dir():
        path = path / "mocap6.mat"
    try:
        mat = loadmat(str(path))
    except (OSError, ValueError, MatReadError) as exc:  # MatReadError: not a MATLAB file, or a truncated one
        raise MotionError(f"cannot read mocap6 file {path}: {exc}") from None
    for key in ("DataBySeq", "ActionNames", "ChannelNames"):
        if key not in mat:
            raise MotionError(f"{path}: no {key!r} field; not the mocap6 data set")
    actions = [_text(c) for c in np.asarray(mat["ActionNames"]).reshape(-1)]
    channels = [_text(c) for c in np.asarray(mat["ChannelNames"]).reshape(-1)]
    data = np.asarray(mat["DataBySeq"])
    fields = data.dtype.names or ()
    missing = [f for f in ("X", "TrueZ", "filename") if f not in fields]
    if missing:
        raise MotionError(f"{path}: 'DataBySeq' is not a struct array with fields X, TrueZ and filename "
                          f"(missing {', '.join(missing)}); not the mocap6 data set")
    sequences = [_sequence(path, index, entry, len(actions)) for index, entry in enumerate(data.reshape(-1))]
    for index, sequence in enumerate(sequences):
        if sequence.X.shape[1] != len(channels):
            raise MotionError(f"{path}: sequence {index} has {sequence.X.shape[1]} channels in X but 'ChannelNames' "
                              f"names {len(channels)}")
    return Mocap6(sequences, actions, channels)


def _sequence(path: Path, index: int, entry: np.void, n_actions: int) -> Mocap6Sequence:
    """Sequence ``index`` of ``DataBySeq``, checked: 2-D finite ``X``, one label per frame, labels 1..n_actions."""
    try:
        X = np.asarray(entry["X"], dtype=np.float64)
        labels_raw = np.asarray(entry["TrueZ"], dtype=np.float64).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise MotionError(f"{path}: sequence {index}: X or TrueZ is not numeric: {exc}") from None
    if X.ndim != 2 or X.shape[0] != labels_raw.size:
        raise MotionError(f"{path}: sequence {index} has X of shape {X.shape} and {labels_raw.size} labels")
    if X.shape[0] == 0:
        raise MotionError(f"{path}: sequence {index} is empty (no frames)")
    if not np.isfinite(X).all():
        raise MotionError(f"{path}: sequence {index}: X holds a value that is not finite (nan or inf)")
    if not (np.isfinite(labels_raw).all() and (labels_raw == np.round(labels_raw)).all()):
        raise MotionError(f"{path}: sequence {index}: TrueZ holds a label that is not a whole number")
    labels = labels_raw.astype(np.intp) - 1
    if labels.min() < 0 or labels.max() >= n_actions:
        raise MotionError(f"{path}: sequence {index} has labels outside 1..{n_actions}")
    names = entry.dtype.names or ()
    rate = float(np.asarray(entry["framerate"]).reshape(-1)[0]) if "framerate" in names else 10.0
    if not (np.isfinite(rate) and rate > 0):
        raise MotionError(f"{path}: sequence {index}: framerate {rate} is not a positive number of Hz")
    return Mocap6Sequence(_text(entry["filename"]), X, labels, rate)
