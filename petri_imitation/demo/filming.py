"""Camera frames of the block world for the report: a few keyframes on one sheet and an animated GIF.

The frames come from the one recorder (:class:`petri_imitation.world.episode.EpisodeRecorder`).
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np

from ..files import write_bytes_atomic

__all__ = ["write_gif", "write_keyframes"]


def _image(frame: np.ndarray) -> Any:
    from PIL import Image

    return Image.fromarray(np.asarray(frame, dtype=np.uint8))


def write_gif(frames: list[np.ndarray], path: Path, *, fps: float = 6.0) -> Path:
    """An endlessly looping GIF of ``frames`` at ``fps`` frames a second, written atomically."""
    if not frames:
        raise ValueError("no frames to write")
    images = [_image(f).convert("P", palette=1, colors=128) for f in frames]  # 1 = Image.Palette.ADAPTIVE
    buffer = io.BytesIO()
    images[0].save(buffer, format="GIF", save_all=True, append_images=images[1:],
                   duration=int(round(1000 / fps)), loop=0, optimize=False)
    return write_bytes_atomic(path, buffer.getvalue())


def write_keyframes(frames: list[np.ndarray], labels: list[str], path: Path, *, columns: int = 3) -> Path:
    """The ``frames`` side by side (``columns`` to a row), each with its label beneath, as one PNG."""
    if not frames or len(frames) != len(labels):
        raise ValueError("keyframes need one label per frame and at least one frame")
    from matplotlib.figure import Figure

    rows = (len(frames) + columns - 1) // columns
    h, w = frames[0].shape[:2]
    figure = Figure(figsize=(columns * w / 80, rows * (h / 80 + 0.35)), dpi=100)
    for k, (frame, label) in enumerate(zip(frames, labels, strict=True)):
        ax = figure.add_subplot(rows, columns, k + 1)
        ax.imshow(frame)
        ax.set_title(label, fontsize=9)
        ax.set_axis_off()
    figure.tight_layout()
    from ..files import save_figure_atomic

    return save_figure_atomic(figure, path)
