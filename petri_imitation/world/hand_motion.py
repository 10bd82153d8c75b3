"""Human-like hand trajectories: minimum-jerk timing along a smooth path through via points.

A human reach-lift-carry-place is one smooth stroke with a bell-shaped speed profile
(Flash and Hogan 1985, minimum jerk). We build the path as a clamped cubic B-spline whose
control points are the start, a point above the start (the lift), a via point above the
middle of the path (the carry height), a point above the goal (the approach) and the goal,
so the hand leaves and arrives vertically and never dips below the lower of its end points;
the hand runs along the path by arc length with the minimum-jerk profile
``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5``. It rests only at the two ends, so motion
segmentation finds one primitive per carry.

Seeded variation (``random_state``): duration (speed), lift and carry heights, and a small
sideways shift of the via point; ``HumanStyle`` holds the spreads.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import WorldError

__all__ = ["HandTrajectory", "HumanStyle", "minimum_jerk_profile", "carry_trajectory", "reach_trajectory",
           "turn_shares"]


@dataclass(frozen=True)
class HandTrajectory:
    """``times_s`` shape (T,), from 0 in steps of ``dt_s``; ``positions_mm`` shape (T, 2), (x, y)."""

    times_s: NDArray[np.float64]
    positions_mm: NDArray[np.float64]

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1])

    def speeds_mm_s(self) -> NDArray[np.float64]:
        """Hand speed per sample, shape (T,), by finite differences."""
        if len(self.times_s) < 2:
            return np.zeros(len(self.times_s))
        velocity = np.gradient(self.positions_mm, self.times_s, axis=0)
        return np.asarray(np.linalg.norm(velocity, axis=1), dtype=float)


@dataclass(frozen=True)
class HumanStyle:
    """How a demonstrator moves: mean speed and the seeded spreads.

    ``mean_speed_mm_s``: path length over duration on average; ``speed_sd``: relative spread
    (log-normal) of the speed; ``lift_mm`` / ``carry_mm``: mean height of the lift above the
    start and of the via point above the higher end; ``height_sd``: relative spread of both;
    ``via_shift_sd_mm``: spread of the via point along x; ``min_duration_s``: the quickest stroke.
    """

    mean_speed_mm_s: float = 130.0
    speed_sd: float = 0.15
    lift_mm: float = 25.0
    carry_mm: float = 45.0
    height_sd: float = 0.2
    via_shift_sd_mm: float = 10.0
    min_duration_s: float = 0.8


def minimum_jerk_profile(tau: ArrayLike) -> NDArray[np.float64]:
    """The minimum-jerk progress ``10 t^3 - 15 t^4 + 6 t^5`` for ``tau`` in [0, 1] (clipped)."""
    t = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    return np.asarray(t**3 * (10.0 - 15.0 * t + 6.0 * t * t), dtype=float)


def turn_shares(positions_mm: ArrayLike) -> NDArray[np.float64]:
    """How much of a wrist turn is done at each sample of a carry, shape (T,), from 0 to 1.

    A held block is turned as it rises: the share follows the height gained towards the path's
    highest point (never going back), so the turn is done before the block comes down near other
    blocks. A path that never rises turns evenly along its samples.
    """
    path = np.asarray(positions_mm, dtype=float)
    if path.ndim != 2 or path.shape[1] != 2 or len(path) < 1:
        raise WorldError(f"a carry path must have shape (T, 2), got {path.shape}")
    rise = np.maximum.accumulate(path[:, 1]) - path[0, 1]
    top = float(rise[-1])
    if top < 1.0:
        return np.linspace(0.0, 1.0, len(path)) if len(path) > 1 else np.ones(1)
    return np.asarray(minimum_jerk_profile(np.clip(rise / top, 0.0, 1.0)), dtype=float)


def _check_point(name: str, point: ArrayLike) -> NDArray[np.float64]:
    array = np.asarray(point, dtype=float)
    if array.shape != (2,) or not np.all(np.isfinite(array)):
        raise WorldError(f"{name} must be a finite (x_mm, y_mm) pair, got {point!r}")
    return array


def _check_dt(dt_s: float) -> None:
    if not (np.isfinite(dt_s) and 0.0 < dt_s <= 0.1):
        raise WorldError(f"dt_s = {dt_s!r} must be in (0, 0.1] seconds")


def _spline_path(control: NDArray[np.float64], samples: int = 400) -> NDArray[np.float64]:
    """Dense samples shape (samples, 2) of the clamped cubic B-spline over ``control`` shape (K, 2)."""
    from scipy.interpolate import BSpline  # here, not at import: scipy.interpolate costs the CLI 0.5 s to start

    degree = 3
    count = len(control)
    inner = np.linspace(0.0, 1.0, count - degree + 1)
    knots = np.concatenate([np.zeros(degree), inner, np.ones(degree)])
    spline = BSpline(knots, control, degree)
    return np.asarray(spline(np.linspace(0.0, 1.0, samples)), dtype=float)


def _follow(path: NDArray[np.float64], duration_s: float, dt_s: float) -> HandTrajectory:
    """Run along ``path`` by arc length with the minimum-jerk profile, sampled every ``dt_s``."""
    steps = max(1, int(round(duration_s / dt_s)))
    times = np.arange(steps + 1, dtype=np.float64) * dt_s
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    progress = minimum_jerk_profile(times / times[-1]) * arc[-1]
    if arc[-1] == 0.0:
        positions = np.repeat(path[:1], len(times), axis=0)
    else:
        positions = np.column_stack([np.interp(progress, arc, path[:, k]) for k in range(2)])
    positions[-1] = path[-1]
    return HandTrajectory(times, positions)


def _duration(length_mm: float, style: HumanStyle, rng: np.random.Generator) -> float:
    speed = style.mean_speed_mm_s * float(np.exp(rng.normal(0.0, style.speed_sd)))
    return max(style.min_duration_s, length_mm / speed)


def carry_trajectory(
    start_mm: ArrayLike,
    goal_mm: ArrayLike,
    *,
    dt_s: float,
    random_state: int | np.random.Generator | None = None,
    style: HumanStyle | None = None,
    clearance_mm: float = 0.0,
) -> HandTrajectory:
    """A lift-carry-place stroke from ``start_mm`` to ``goal_mm`` (each (x, y) in mm).

    ``clearance_mm``: the least height the via point must have above the higher end, e.g.
    the height of a block standing between start and goal. Returns a :class:`HandTrajectory`
    sampled every ``dt_s`` seconds, resting at both ends.
    """
    start, goal = _check_point("start_mm", start_mm), _check_point("goal_mm", goal_mm)
    _check_dt(dt_s)
    style = style or HumanStyle()
    rng = np.random.default_rng(random_state)
    lift = style.lift_mm * float(np.exp(rng.normal(0.0, style.height_sd)))
    carry = max(clearance_mm, style.carry_mm * float(np.exp(rng.normal(0.0, style.height_sd))))
    top = max(start[1], goal[1]) + carry
    mid_x = 0.5 * (start[0] + goal[0]) + rng.normal(0.0, style.via_shift_sd_mm)
    control = np.array(
        [
            start,
            start + (0.0, lift * 0.5),
            start + (0.0, lift),
            (mid_x, top),
            goal + (0.0, lift),
            goal + (0.0, lift * 0.5),
            goal,
        ]
    )
    path = _spline_path(control)
    length = float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
    return _follow(path, _duration(length, style, rng), dt_s)


def reach_trajectory(
    start_mm: ArrayLike,
    goal_mm: ArrayLike,
    *,
    dt_s: float,
    random_state: int | np.random.Generator | None = None,
    style: HumanStyle | None = None,
    approach_mm: float = 20.0,
) -> HandTrajectory:
    """A reach with the empty hand: an arc from ``start_mm`` that comes down onto ``goal_mm`` from above.

    ``approach_mm``: height above the goal from which the hand descends vertically.
    """
    start, goal = _check_point("start_mm", start_mm), _check_point("goal_mm", goal_mm)
    _check_dt(dt_s)
    style = style or HumanStyle()
    rng = np.random.default_rng(random_state)
    approach = approach_mm * float(np.exp(rng.normal(0.0, style.height_sd)))
    top = max(start[1], goal[1] + approach)
    control = np.array(
        [start, (0.5 * (start[0] + goal[0]), top), goal + (0.0, approach), goal + (0.0, approach * 0.5), goal]
    )
    path = _spline_path(control)
    length = float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
    return _follow(path, _duration(length, style, rng), dt_s)
