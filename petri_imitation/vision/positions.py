"""The named positions on the table, learned from where resting blocks are seen.

A position is a place along the table where blocks come to rest. :func:`learn_positions`
takes the x of every block seen resting (on the table or on other blocks) in still frames,
smooths them into a density (a Gaussian of ``bandwidth_mm``, on a grid of ``step_mm``), and
takes each local maximum holding at least ``min_count`` observations within
``separation_mm / 2`` as a position; maxima closer than ``separation_mm`` merge into the
stronger. A position's x is the mean of the observations within ``separation_mm / 2`` of it.

Names say where a position is, so they read left to right and a position learned later
never renames one learned before: the side of the table's centre (``L`` left, ``R`` right,
``C`` within ``centre_mm`` of x = 0) followed by the distance from the centre in mm, rounded
to ``round_mm`` (e.g. ``L100``, ``L20``, ``C``, ``R20``, ``R165``). Two positions whose names
would clash get names rounded to the millimetre; if those clash too, a letter is appended.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .errors import VisionError

__all__ = ["PositionSettings", "learn_positions", "position_name", "nearest_position", "add_position"]


@dataclass(frozen=True)
class PositionSettings:
    """How positions are learned and named (see the module docstring); ``radius_mm``: a block
    farther than this from every position is at no known position."""

    bandwidth_mm: float = 3.0
    step_mm: float = 0.5
    separation_mm: float = 12.0
    min_count: int = 2
    radius_mm: float = 11.0
    centre_mm: float = 2.5
    round_mm: float = 5.0


def position_name(x_mm: float, settings: PositionSettings = PositionSettings(), round_mm: float | None = None) -> str:
    """The name of a position at ``x_mm`` (see the module docstring)."""
    if not np.isfinite(x_mm):
        raise VisionError(f"a position at x = {x_mm!r} mm is not finite")
    if abs(x_mm) <= settings.centre_mm:
        return "C"
    step = settings.round_mm if round_mm is None else round_mm
    distance = max(int(round(abs(x_mm) / step) * step), 1)
    return ("L" if x_mm < 0 else "R") + str(distance)


def _unique_names(xs: Sequence[float], settings: PositionSettings) -> list[str]:
    names = [position_name(x, settings) for x in xs]
    for k, name in enumerate(names):
        if names.count(name) > 1:
            names[k] = position_name(xs[k], settings, round_mm=1.0)
    seen: dict[str, int] = {}
    for k, name in enumerate(names):
        seen[name] = seen.get(name, 0) + 1
        if seen[name] > 1:
            names[k] = name + "abcdefghijklmnopqrstuvwxyz"[seen[name] - 2]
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
    return dict(zip(_unique_names(centres, settings), centres, strict=True))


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
    name = position_name(x_mm, settings)
    if name in positions:
        name = position_name(x_mm, settings, round_mm=1.0)
    suffix = iter("abcdefghijklmnopqrstuvwxyz")
    base = name
    while name in positions:
        name = base + next(suffix)
    merged = dict(positions) | {name: float(x_mm)}
    return dict(sorted(merged.items(), key=lambda item: item[1]))
