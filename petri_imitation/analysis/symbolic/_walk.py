"""Exact folds over a CUDD decision diagram in Python: counts, extremes, membership, a pick.

CUDD's own ``count`` is a double, wrong past 2**53 markings; these folds visit every node
once (iteratively: diagrams of 25,000 levels are deeper than Python's recursion) and use
Python integers. ``dd.cudd``'s ``low`` and ``high`` are the children of the regular node,
so a complemented ``f`` has the complements as its children (:func:`_children`); a
node's key is ``int(f)``, complement bit included.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, TypeVar

__all__ = ["exact_count", "max_true", "max_weight", "contains", "pick_assignment", "level_values", "stop_if"]

T = TypeVar("T")


def _children(f: Any) -> tuple[Any, Any]:
    """The cofactors of ``f`` (else, then), complemented edges resolved."""
    if f.negated:
        return ~f.low, ~f.high
    return f.low, f.high


#: Nodes a fold visits between two polls of the limits.
POLL_NODES = 4096


def _fold(bdd: Any, root: Any, n_levels: int, on_true: T, on_false: T,
          combine: Callable[[int, int, T, int, T], T], poll: Callable[[], str | None] | None = None) -> tuple[T, int]:
    """Bottom-up value of ``root`` and its level; ``combine(level, low_level, low, high_level, high)``.

    ``poll`` is called every :data:`POLL_NODES` nodes; a limit it names stops the fold with
    :class:`~petri_imitation.analysis.symbolic.encoding.Stopped`.
    """
    true_key, false_key = int(bdd.true), int(bdd.false)
    visits = 0
    memo: dict[int, tuple[T, int]] = {true_key: (on_true, n_levels), false_key: (on_false, n_levels)}
    children: dict[int, tuple[Any, Any]] = {}
    stack = [root]
    while stack:
        f = stack[-1]
        key = int(f)
        if key in memo:
            stack.pop()
            continue
        visits += 1
        _poll_every(poll, visits)
        kids = children.get(key)
        if kids is None:
            kids = children[key] = _children(f)
        low, high = kids
        low_key, high_key = int(low), int(high)
        if low_key in memo and high_key in memo:
            (lv, ll), (hv, hl) = memo[low_key], memo[high_key]
            level = f.level
            memo[key] = (combine(level, ll, lv, hl, hv), level)
            del children[key]
            stack.pop()
            continue
        if low_key not in memo:
            stack.append(low)
        if high_key not in memo:
            stack.append(high)
    return memo[int(root)]


def _poll_every(poll: Callable[[], str | None] | None, visits: int) -> None:
    """Poll ``poll`` at every :data:`POLL_NODES`-th visit (Stopped when it names a limit)."""
    if poll is not None and visits % POLL_NODES == 0:
        stop_if(poll())


def stop_if(reason: str | None) -> None:
    """Raise ``Stopped(reason)`` when a poll named a limit (``reason`` not None)."""
    if reason is not None:
        from .encoding import Stopped

        raise Stopped(reason)


def exact_count(bdd: Any, root: Any, n_levels: int, poll: Callable[[], str | None] | None = None) -> int:
    """Satisfying assignments of ``root`` over the ``n_levels`` variables of the manager, exactly."""

    def combine(level: int, ll: int, lv: int, hl: int, hv: int) -> int:
        return (lv << (ll - level - 1)) + (hv << (hl - level - 1))

    value, level = _fold(bdd, root, n_levels, 1, 0, combine, poll)
    return value << level


_NONE = -(1 << 62)


def max_true(bdd: Any, root: Any, n_levels: int, poll: Callable[[], str | None] | None = None) -> int | None:
    """Most variables true at once in a satisfying assignment (free ones count), None when unsatisfiable."""

    def combine(level: int, ll: int, lv: int, hl: int, hv: int) -> int:
        return max(lv + (ll - level - 1), hv + 1 + (hl - level - 1))

    value, level = _fold(bdd, root, n_levels, 0, _NONE, combine, poll)
    return None if value < 0 else value + level


def max_weight(bdd: Any, root: Any, weights: Sequence[int], poll: Callable[[], str | None] | None = None) -> int | None:
    """Largest sum of ``weights[level]`` over the true variables of a satisfying assignment, None when
    unsatisfiable. Weights are >= 0; a level an edge jumps over is free, so its weight counts."""
    n = len(weights)
    skipped = [0] * (n + 1)  # skipped[k]: the weights of levels k..n-1
    for k in range(n - 1, -1, -1):
        skipped[k] = skipped[k + 1] + weights[k]

    def free(a: int, b: int) -> int:  # the levels a .. b-1
        return skipped[a] - skipped[b] if b > a else 0

    def combine(level: int, ll: int, lv: int, hl: int, hv: int) -> int:
        return max(lv + free(level + 1, ll), hv + weights[level] + free(level + 1, hl))

    value, level = _fold(bdd, root, n, 0, _NONE, combine, poll)
    return None if value < 0 else value + free(0, level)


def contains(bdd: Any, root: Any, values: Sequence[bool], var_index: dict[str, int]) -> bool:
    """Whether the full assignment ``values`` (by variable index) satisfies ``root``: one walk down."""
    true_key, false_key = int(bdd.true), int(bdd.false)
    f = root
    flip = False
    while True:
        key = int(f)
        if key in (true_key, false_key):
            return (key == true_key) != flip
        flip ^= f.negated
        f = f.high if values[var_index[f.var]] else f.low


def pick_assignment(bdd: Any, root: Any, var_index: dict[str, int], n_vars: int) -> list[bool] | None:
    """One satisfying full assignment of ``root`` by variable index (free variables false), or None."""
    false_key, true_key = int(bdd.false), int(bdd.true)
    if int(root) == false_key:
        return None
    values = [False] * n_vars
    f = root
    while int(f) != true_key:
        low, high = _children(f)
        if int(low) != false_key:
            f = low
        else:
            values[var_index[f.var]] = True
            f = high
    return values


def level_values(bdd: Any, root: Any, n_levels: int, poll: Callable[[], str | None] | None = None) -> list[set[bool]]:
    """Per level, the values its variable takes in the satisfying assignments of ``root`` (one pass over the nodes).

    A level an edge jumps over is free: both values. ``poll`` as in :func:`_fold`.
    """
    false_key, true_key = int(bdd.false), int(bdd.true)
    seen_values: list[set[bool]] = [set() for _ in range(n_levels)]
    free = [0] * (n_levels + 1)  # difference array of the levels skipped by an edge
    if int(root) == false_key:
        return seen_values

    def level_of(f: Any) -> int:
        return n_levels if int(f) in (false_key, true_key) else f.level

    top = level_of(root)
    free[0] += 1
    free[top] -= 1
    seen = {int(root)}
    stack = [root]
    visits = 0
    while stack:
        f = stack.pop()
        if int(f) == true_key:
            continue
        visits += 1
        _poll_every(poll, visits)
        level = f.level
        for value, child in zip((False, True), _children(f), strict=True):
            key = int(child)
            if key == false_key:
                continue
            seen_values[level].add(value)
            below = level_of(child)
            free[level + 1] += 1
            free[below] -= 1
            if key not in seen:
                seen.add(key)
                stack.append(child)
    running = 0
    for level in range(n_levels):
        running += free[level]
        if running > 0:
            seen_values[level] = {False, True}
    return seen_values
