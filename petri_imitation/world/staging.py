"""Staging a scene in a new world: where each block goes so that the world stands in a given scene.

A person sets the blocks out by hand before a demonstration or a run: a block in its start state
goes to its start x, another block on the table to its location's x, a stacked block centred on
its supports, with a seeded jitter that keeps the blocks apart and each block nearest its
named location (so the scene's meaning is unchanged).
"""

from __future__ import annotations

from typing import Any

from ..states import TABLE
from .errors import WorldError
from .layout import BlockSpec
from .physics import BlockWorld

__all__ = ["stage_positions", "staged_world"]


def stage_positions(scene: dict[str, Any], location_x_mm: dict[str, float],
                    home_x_mm: dict[str, float]) -> list[tuple[str, float, str]]:
    """Where to put each block to stage ``scene``: ``(block, x_mm, support)`` bottom-up.

    A block in its home state (its start state) goes to its home x; another block on the
    table to its location's x; a stacked block centred on its supports.
    """
    order = _bottom_up(scene)
    placed: dict[str, float] = {}
    out = []
    for block in order:
        state = scene[block]
        if state.support == TABLE:
            x = home_x_mm[block] if state.location == _home_location(block, home_x_mm, location_x_mm) \
                else location_x_mm[state.location]
        else:
            supports = state.support.split("+")
            x = sum(placed[s] for s in supports) / len(supports)
        placed[block] = x
        out.append((block, x, state.support))
    return out


def _bottom_up(scene: dict[str, Any]) -> list[str]:
    """Blocks ordered so that each comes after the blocks it rests on."""
    order: list[str] = []
    todo = sorted(scene)
    while todo:
        ready = [b for b in todo if scene[b].support == TABLE or set(scene[b].support.split("+")) <= set(order)]
        if not ready:
            raise WorldError(f"cannot stage the scene: the supports of {todo} form a cycle or are missing")
        order += ready
        todo = [b for b in todo if b not in ready]
    return order


def _home_location(block: str, home_x_mm: dict[str, float], location_x_mm: dict[str, float]) -> str | None:
    return _nearest(home_x_mm[block], location_x_mm) if block in home_x_mm else None


def _nearest(x: float, location_x_mm: dict[str, float]) -> str:
    return min(location_x_mm, key=lambda loc: abs(location_x_mm[loc] - x))


def _jittered(positions: list[tuple[str, float, str]], jitter_mm: float, rng: Any, widths: dict[str, float],
              location_x_mm: dict[str, float], attempts: int = 200) -> dict[str, float]:
    """Table x of each table block shifted by up to ``jitter_mm``, keeping the blocks apart and the
    nearest named location (the state's meaning) unchanged."""
    base = {b: x for b, x, support in positions if support == TABLE}
    for _ in range(attempts):
        xs = {b: x + float(rng.uniform(-jitter_mm, jitter_mm)) for b, x in base.items()}
        ordered = sorted(xs, key=xs.get)  # type: ignore[arg-type]
        pairs = zip(ordered, ordered[1:], strict=False)
        same = all(_nearest(xs[b], location_x_mm) == _nearest(base[b], location_x_mm) for b in xs)
        if same and all(xs[b] - xs[a] >= (widths[a] + widths[b]) / 2 + 3.0 for a, b in pairs):
            return xs
    return base


def staged_world(scene: dict[str, Any], location_x_mm: dict[str, float], home_x_mm: dict[str, float], *,
                 jitter_mm: float = 0.0, random_state: int | None = None, settle_s: float = 2.0,
                 specs: dict[str, BlockSpec] | None = None) -> BlockWorld:
    """A new block world standing in ``scene`` (see :func:`stage_positions`), settled.

    ``jitter_mm``: each block on the table is shifted by a uniform offset in
    [-jitter_mm, jitter_mm] (a person setting the blocks out by hand), seeded by
    ``random_state``; draws that bring two blocks within 3 mm of each other are drawn again.
    ``specs``: block name -> :class:`~petri_imitation.world.layout.BlockSpec` (default the world's blocks).
    """
    import numpy as np

    rng = np.random.default_rng(random_state)
    world = BlockWorld({}) if specs is None else BlockWorld({}, specs=specs)
    positions = stage_positions(scene, location_x_mm, home_x_mm)
    widths = {b: world.specs[b].width_mm for b in scene}
    table_x = _jittered(positions, jitter_mm, rng, widths, location_x_mm) if jitter_mm > 0 else {}
    for block, x, support in positions:
        spec = world.specs[block]
        if support == TABLE:
            world.add_block(block, table_x.get(block, x))
        else:
            names = support.split("+")
            x_on = sum(world.block(s).pose().x_mm for s in names) / len(names)
            top = max(world.top_mm(s) for s in names)
            world.add_block(block, x_on, top + spec.height_mm / 2 + 0.2)
    world.settle(settle_s)
    return world
