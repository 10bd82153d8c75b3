"""The named positions on the table, learned from where resting blocks are seen.

A position is a place along the table where blocks come to rest. :func:`learn_positions`
takes the x of every block seen resting (on the table or on other blocks) in still frames,
smooths them into a density (a Gaussian of ``bandwidth_mm``, on a grid of ``step_mm``), and
takes each local maximum holding at least ``min_count`` observations within
``separation_mm / 2`` as a position; maxima closer than ``separation_mm`` merge into the
stronger. A position's x is the mean of the observations within ``separation_mm / 2`` of it.

Names say on which side of the table's centre a position lies and how far out it ranks, so
they are the same for every demonstration of a task whatever the person's small errors, and
a position learned later never renames one learned before: ``C`` for the position within
``centre_mm`` of x = 0; ``L1``, ``L2``, ... on the left and ``R1``, ``R2``, ... on the right,
counted outwards from the centre among the positions learned together (e.g. the 3-block task:
``L2`` = -100, ``L1`` = -22, ``C``, ``R1`` = 22, ``R2`` = 100, ``R3`` = 165). A position learned
later takes the next rank on its side (``R4``), or ``C`` if that is free and it lies there.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .errors import VisionError

__all__ = ["PositionSettings", "learn_positions", "nearest_position", "add_position"]


@dataclass(frozen=True)
class PositionSettings:
    """How positions are learned and named (see the module docstring); ``radius_mm``: a block
    farther than this from every position is at no known position."""

    bandwidth_mm: float = 3.0
    step_mm: float = 0.5
    separation_mm: float = 12.0
    min_count: int = 2
    radius_mm: float = 11.0
    centre_mm: float = 6.0


def _side(x_mm: float, settings: PositionSettings) -> str:
    if not np.isfinite(x_mm):
        raise VisionError(f"a position at x = {x_mm!r} mm is not finite")
    return "C" if abs(x_mm) <= settings.centre_mm else ("L" if x_mm < 0 else "R")


def _names(xs: Sequence[float], settings: PositionSettings) -> list[str]:
    """Names of positions learned together (see the module docstring)."""
    names = [""] * len(xs)
    centre = [k for k, x in enumerate(xs) if _side(x, settings) == "C"]
    if centre:
        names[min(centre, key=lambda k: abs(xs[k]))] = "C"
    for side in ("L", "R"):
        outward = sorted(
            (k for k, x in enumerate(xs) if not names[k] and (x < 0) == (side == "L")), key=lambda k: abs(xs[k])
        )
        for rank, k in enumerate(outward, start=1):
            names[k] = f"{side}{rank}"
    return names


def learn_positions(xs_mm: ArrayLike, settings: PositionSettings = PositionSettings()) -> dict[str, float]:
    """Position name -> x in mm, left to right, from the x of resting blocks (shape (N,))."""
    xs = np.asarray(xs_mm, dtype=float).ravel()
    xs = xs[np.isfinite(xs)]
    if xs.size == 0:
        return {}
    grid = np.arange(xs.min() - 3 * settings.bandwidth_mm, xs.max() + 3 * settings.bandwidth_mm, settings.step_mm)
    density = np.zeros_like(grid)
    values, counts = np.unique(np.round(xs / settings.step_mm) * settings.step_mm, return_counts=True)
    for value, count in zip(values, counts, strict=True):
        density += count * np.exp(-0.5 * ((grid - value) / settings.bandwidth_mm) ** 2)
    maxima = [k for k in range(1, len(grid) - 1) if density[k] >= density[k - 1] and density[k] > density[k + 1]]
    half = settings.separation_mm / 2
    centres: list[float] = []
    for k in sorted(maxima, key=lambda k: -density[k]):
        near = xs[np.abs(xs - grid[k]) <= half]
        if len(near) < settings.min_count or any(abs(grid[k] - c) < settings.separation_mm for c in centres):
            continue
        centres.append(float(near.mean()))
    centres.sort()
    return dict(zip(_names(centres, settings), centres, strict=True))


def nearest_position(
    positions: Mapping[str, float], x_mm: float, settings: PositionSettings = PositionSettings()
) -> str | None:
    """The position nearest to ``x_mm`` within ``radius_mm``, or None."""
    if not positions:
        return None
    name = min(positions, key=lambda n: abs(positions[n] - x_mm))
    return name if abs(positions[name] - x_mm) <= settings.radius_mm else None


def add_position(
    positions: Mapping[str, float], x_mm: float, settings: PositionSettings = PositionSettings()
) -> dict[str, float]:
    """``positions`` with a new one at ``x_mm`` (named as in the module docstring), sorted left to right."""
    side = _side(x_mm, settings)
    if side == "C" and "C" in positions:
        side = "L" if x_mm < 0 else "R"
    if side == "C":
        name = "C"
    else:
        ranks = [int(n[1:]) for n in positions if n[:1] == side and n[1:].isdigit()]
        name = f"{side}{max(ranks, default=0) + 1}"
    merged = dict(positions) | {name: float(x_mm)}
    return dict(sorted(merged.items(), key=lambda item: item[1]))
