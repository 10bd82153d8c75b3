"""Actions from the net and the percept: which block, to which state, along which path (mm).

A transition of the task net moves one block into a new object state (its output place for
that block). The robot turns it into an :class:`~petri_imitation.embodiment.Action` from what
it *perceives* only:

- the start is the block's perceived centre;
- the goal is where the new state puts the block: on the table at the x the task net learned
  for the state's position (``TaskNet.positions_mm``), its perceived height above the table;
  on other blocks, centred on the supports' perceived centres, on the highest perceived top;
- a block perceived turned about the vertical (:attr:`BlockView.turn_deg`, the 3D world's step) that the state
  wants aligned is turned back square on the way (:attr:`Action.turn_vertical_deg`);
- the path is the transition's exemplar motion rolled out from start to goal
  (:func:`~.motions.rollout`); when it would sweep the carried block through another perceived
  block (a low motion replayed past a tall tower), the block is lifted straight up clear of the
  blocks in between, the exemplar replayed at that height, and the block set straight down.

A learned tap (a correction whose motion is a push) becomes a ``push`` action whose path is
the line the hand's contact side must follow (:func:`push_path`): from beside the perceived
block, on the side away from its supports' perceived centre, to where that side of the block is
when centred on them.

So a perception error shows up as an execution error, which the monitor then catches. In a
symbolic world (no geometry) an action carries its target state and no path.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..embodiment.protocols import Action, Percept
from ..states import TABLE, ObjectState
from .errors import TaskError
from .motions import rollout
from .tasknet import TaskNet

__all__ = ["moves_of", "place_target_mm", "plan_actions", "push_path", "righting_turn_deg", "safe_path", "sweeps"]

#: Height above the exact resting height at which a carried block is let go, mm.
RELEASE_GAP_MM = 1.0
#: Straight strokes (lift, set down) at this speed, mm/s.
STROKE_SPEED_MM_S = 150.0


def moves_of(task: TaskNet, transition: str) -> dict[str, ObjectState]:
    """Each block the transition changes, with its state after: the outputs that are not self-loops."""
    net = task.net
    pre = set(net.preset(transition))
    out = {}
    for pid in net.postset(transition):
        if pid not in pre:
            state = task.state_of(pid)
            out[state.block] = state
    return out


def _view_box(percept: Percept, block: str) -> tuple[float, float, float, float]:
    """(left, right, bottom, top) of a perceived block, mm."""
    view = percept.blocks[block]
    if view.centre_mm is None or view.size_mm is None:
        raise TaskError(f"block {block!r} has no perceived geometry")
    (x, y), (w, h) = view.centre_mm, view.size_mm
    top = view.top_mm if view.top_mm is not None else y + h / 2
    return x - w / 2, x + w / 2, y - h / 2, top


def place_target_mm(task: TaskNet, percept: Percept, state: ObjectState, *,
                    release_gap_mm: float = RELEASE_GAP_MM) -> NDArray[np.float64]:
    """Where the centre of ``state.block`` must go to take ``state`` (x, y mm), from the percept."""
    height = _view_box(percept, state.block)
    half = (height[3] - height[2]) / 2
    if state.support == TABLE:
        if state.location not in task.positions_mm:
            raise TaskError(f"the task net knows no position {state.location!r} "
                            f"(known: {', '.join(sorted(task.positions_mm)) or 'none'})")
        x = _clear_of_neighbours(percept, state.block, task.positions_mm[state.location],
                                 height[1] - height[0], 2 * half + release_gap_mm)
        return np.array([x, half + release_gap_mm])
    supports = state.support.split("+")
    unseen = [s for s in supports if s not in percept.blocks]
    if unseen:
        raise TaskError(f"cannot place {state.block!r} on {state.support}: {unseen} not seen")
    boxes = [_view_box(percept, s) for s in supports]
    x = float(np.mean([(left + right) / 2 for left, right, _, _ in boxes]))
    return np.array([x, max(top for *_, top in boxes) + half + release_gap_mm])


def _clear_of_neighbours(percept: Percept, block: str, x_mm: float, width_mm: float, height_mm: float, *,
                         gap_mm: float = 2.0, max_shift_mm: float = 9.0) -> float:
    """``x_mm``, the centre of a table slot ``width_mm`` wide, moved sideways by up to ``max_shift_mm``
    so that ``block`` set down there clears by ``gap_mm`` every other perceived block that stands
    lower than ``height_mm`` and reaches into the slot (a neighbour set out a few mm off its own
    position). Unchanged where nothing reaches in, where blocks reach in from both sides, or where
    the shift needed is larger (the monitor then sees what happened)."""
    left, right = x_mm - width_mm / 2, x_mm + width_mm / 2
    shift_right = shift_left = 0.0
    for o_left, o_right, o_bottom, _ in _others(percept, block):
        if o_bottom >= height_mm or o_right <= left - gap_mm or o_left >= right + gap_mm:
            continue
        if (o_left + o_right) / 2 < x_mm:
            shift_right = max(shift_right, o_right + gap_mm - left)
        else:
            shift_left = max(shift_left, right + gap_mm - o_left)
    if shift_right and shift_left:
        return x_mm
    shift = shift_right or -shift_left
    return x_mm + shift if abs(shift) <= max_shift_mm else x_mm


def push_path(percept: Percept, block: str, support: str, *, dt_s: float, clearance_mm: float = 12.0,
              lift_mm: float = 12.0) -> NDArray[np.float64]:
    """The contact line of a push that centres ``block`` on the perceived blocks of ``support``
    (``"red+blue"``), shape (T, 2) mm, one point per world step: from ``clearance_mm`` beside the
    block's far side, ``lift_mm`` above its bottom, to where that side is once centred.

    TaskError when the block or its supports have no perceived geometry, or it is centred already.
    """
    if support == TABLE:
        raise TaskError(f"a block on the table has no support to centre {block!r} on")
    left, right, bottom, _ = _view_box(percept, block)
    boxes = []
    for name in support.split("+"):
        if name not in percept.blocks:
            raise TaskError(f"cannot centre {block!r} on {support}: {name!r} not seen")
        boxes.append(_view_box(percept, name))
    centre = float(np.mean([(a + b) / 2 for a, b, _, _ in boxes]))
    x, half = (left + right) / 2, (right - left) / 2
    if abs(x - centre) < 0.5:
        raise TaskError(f"{block!r} is centred on {support} already")
    side = 1.0 if x > centre else -1.0
    y = bottom + lift_mm
    return _stroke(np.array([x + side * (half + clearance_mm), y]), np.array([centre + side * half, y]), dt_s)


def _others(percept: Percept, block: str) -> list[tuple[float, float, float, float]]:
    """(left, right, bottom, top) in mm of every perceived block with geometry but ``block``."""
    return [_view_box(percept, name) for name, view in percept.blocks.items()
            if name != block and view.centre_mm is not None and view.size_mm is not None]


def sweeps(percept: Percept, block: str, path_mm: NDArray[np.float64], *, margin_mm: float = 5.0,
           descent_mm: float = 4.0) -> bool:
    """True when ``block`` carried along ``path_mm`` (its centre, shape (T, 2)) would pass through
    another perceived block: lower than that block's top + ``margin_mm`` while overlapping it along x,
    except where it stands on it at the start, and over the last part of the path where it comes
    down onto its goal from (nearly) straight above (within ``descent_mm`` of the goal's x)."""
    path = np.asarray(path_mm, dtype=float)
    left, right, bottom, top = _view_box(percept, block)
    half_w, half_h = (right - left) / 2, (top - bottom) / 2
    final = np.abs(path[:, 0] - path[-1, 0]) <= descent_mm
    descent = np.flip(np.logical_and.accumulate(np.flip(final)))
    for o_left, o_right, _, o_top in _others(percept, block):
        over = (np.minimum(path[:, 0] + half_w, o_right) - np.maximum(path[:, 0] - half_w, o_left)) > 0.5
        low = path[:, 1] - half_h < o_top + margin_mm
        hit = over & low & ~descent
        if over[0] and low[0]:
            hit &= ~np.logical_and.accumulate(over & low)  # still standing on it at the start
        if hit.any():
            return True
    return False


def _stroke(a: NDArray[np.float64], b: NDArray[np.float64], dt_s: float) -> NDArray[np.float64]:
    """A minimum-jerk straight stroke from ``a`` to ``b`` (mm), one point per ``dt_s``."""
    n = max(2, int(np.ceil(np.linalg.norm(b - a) / STROKE_SPEED_MM_S / dt_s)) + 1)
    t = np.linspace(0.0, 1.0, n)
    s = t**3 * (10 - 15 * t + 6 * t * t)
    return np.outer(1 - s, a) + np.outer(s, b)


def safe_path(percept: Percept, block: str, start_mm: NDArray[np.float64], goal_mm: NDArray[np.float64],
              replay: Callable[[NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64]], *, dt_s: float,
              margin_mm: float = 12.0) -> NDArray[np.float64]:
    """Lift ``block`` straight up clear of every perceived block between start and goal, replay the
    motion (``replay(from, to)``) at that height, and come straight down onto the goal."""
    left, right, bottom, top = _view_box(percept, block)
    width, height = right - left, top - bottom
    low, high = sorted((float(start_mm[0]), float(goal_mm[0])))
    tops = [t for o_left, o_right, _, t in _others(percept, block)
            if o_right > low - width / 2 and o_left < high + width / 2]
    lift = max([float(start_mm[1]), float(goal_mm[1])] + [t + margin_mm + height / 2 for t in tops])
    up, down = np.array([start_mm[0], lift]), np.array([goal_mm[0], lift])
    start, goal = np.asarray(start_mm, float), np.asarray(goal_mm, float)
    return np.vstack([_stroke(start, up, dt_s), replay(up, down)[1:], _stroke(down, goal, dt_s)[1:]])


def _carry_path(model: Mapping[str, Any] | None, percept: Percept, block: str, goal: NDArray[np.float64],
                dt_s: float) -> NDArray[np.float64]:
    start = percept.centre_mm(block)

    def replay(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
        if isinstance(model, Mapping) and model.get("kind") in ("path", "dmp"):
            return rollout(model, a, b, dt_s=dt_s)
        return _stroke(np.asarray(a, float), np.asarray(b, float), dt_s)

    path = replay(start, goal)
    if sweeps(percept, block, path):
        path = safe_path(percept, block, start, goal, replay, dt_s=dt_s)
    return path


def plan_actions(task: TaskNet, transition: str, percept: Percept, *, dt_s: float) -> list[Action]:
    """The actions that carry ``transition`` out from what ``percept`` shows (see the module docstring).

    One action per block the transition changes whose perceived state is not already its
    target; a block seen without geometry (a symbolic world) gets an action with no path. A
    learned correction whose motion is a tap becomes a ``push`` action.
    """
    model = task.net.transition(transition).meta.get("motion")
    push = isinstance(model, Mapping) and model.get("kind") == "tap"
    actions = []
    for block, state in sorted(moves_of(task, transition).items()):
        view = percept.blocks.get(block)
        if view is not None and view.state == state:
            continue
        if view is None or view.centre_mm is None:
            actions.append(Action(block, state, None, "push" if push else "carry", transition))
            continue
        if push:
            actions.append(Action(block, state, push_path(percept, block, state.support, dt_s=dt_s), "push",
                                  transition))
            continue
        goal = place_target_mm(task, percept, state)
        turned = view.turn_deg is not None and view.state is not None and not view.state.aligned
        square = -float(view.turn_deg or 0.0) if state.aligned and turned else 0.0  # set a turned block square
        actions.append(Action(block, state, _carry_path(model, percept, block, goal, dt_s), "carry", transition,
                              turn_deg=righting_turn_deg(model, view.tilt_deg), turn_vertical_deg=square))
    return actions


def righting_turn_deg(model: Mapping[str, Any] | None, tilt_deg: float | None) -> float:
    """The turn (degrees, counter-clockwise) that brings a block seen at ``tilt_deg`` to the tilt the
    motion ended with (``end_tilt_deg`` of a watched correction); 0 when either is unknown.

    A block looks the same turned half a turn, so the turn is the nearest, in [-90, 90).
    """
    if not isinstance(model, Mapping) or model.get("end_tilt_deg") is None or tilt_deg is None:
        return 0.0
    turn = float(model["end_tilt_deg"]) - float(tilt_deg)
    return float((turn + 90.0) % 180.0 - 90.0)
