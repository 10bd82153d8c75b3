"""Firing sequences to markings of a symbolic reachable set, traced back through replayed rounds.

Round ``j`` of the chained fixpoint grows ``rounds[j-1]`` by applying each transition in
turn, so a marking first found in round ``j`` was made by one of them from the set
grown so far. Replaying that round keeps each intermediate set; a binary search finds
the first one holding the marking, whose transition made it, and the unique
predecessor by that transition is traced on. Every round is replayed at most once for
all targets together. Markings are full assignments by place index.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from . import _walk
from .encoding import Event

if TYPE_CHECKING:
    from .space import SymbolicStateSpace

__all__ = ["trace_back"]


def _first_round(space: SymbolicStateSpace, rounds: list[Any], values: list[bool], upto: int) -> int:
    """The first round ``<= upto`` whose set holds ``values`` (rounds only grow)."""
    low, high = 0, upto
    bdd, index = space.bdd, space.encoding.var_index
    while low < high:
        mid = (low + high) // 2
        if _walk.contains(bdd, rounds[mid], values, index):
            high = mid
        else:
            low = mid + 1
    return low


def _replay(space: SymbolicStateSpace, rounds: list[Any], j: int,
            chain: list[Event]) -> tuple[list[Any], list[Event]]:
    """The sets of round ``j`` after each transition that grew it, and those transitions."""
    bdd = space.bdd
    current = rounds[j - 1]
    sets, makers = [current], []
    for event in chain:
        new = event.image(bdd, current, False)
        if new != bdd.false:
            grown = current | new
            if grown != current:
                current = grown
                sets.append(current)
                makers.append(event)
    return sets, makers


def _walk_round(space: SymbolicStateSpace, values: list[bool], sets: list[Any], makers: list[Event],
                suffix: list[str]) -> list[bool]:
    """Trace ``values`` back to ``sets[0]``, appending transitions (last first) to ``suffix``."""
    bdd, index = space.bdd, space.encoding.var_index
    high = len(sets) - 1
    while not _walk.contains(bdd, sets[0], values, index):
        low = 1
        while low < high:
            mid = (low + high) // 2
            if _walk.contains(bdd, sets[mid], values, index):
                high = mid
            else:
                low = mid + 1
        event = makers[low - 1]
        suffix.append(event.name)
        values = event.preimage_marking(values, index)
        high = low - 1
    return values


#: Transitions up to which :func:`chain_until` keeps the sets of the round in progress (the last
#: round then needs no replay); past it a round's sets could hold too many diagrams.
KEEP_ROUND_TRANSITIONS = 5_000

#: The sets of one round after each transition that grew it, and those transitions (as :func:`_replay` gives).
Round = tuple[list[Any], list[Event]]


def chain_until(space: SymbolicStateSpace, targets: dict[str, Any], chain: list[Event],
                poll: Callable[[], str | None]) -> tuple[list[Any], Round | None]:
    """Chained rounds from the start (each the set after a round; the last may be cut short) until every
    non-empty target holds a marking of the last, no round adds anything, or ``poll()`` names a limit.

    Also the last round's sets and transitions (None when the chain is too long to keep them),
    so that :func:`trace_back` does not replay it.
    """
    bdd = space.bdd
    current = space.encoding.marking_cube(space.net.initial_marking.tokens)
    rounds = [current]
    keep = len(chain) <= KEEP_ROUND_TRANSITIONS
    last: Round | None = None
    open_targets = [t for t in targets.values() if t != bdd.false and (t & current) == bdd.false]
    while open_targets:
        before = current
        sets, makers = [current], []
        for event in chain:
            new = event.image(bdd, current, False)
            if new == bdd.false:
                continue
            grown = current | new
            if grown == current:
                continue
            current = grown
            if keep:
                sets.append(current)
                makers.append(event)
            open_targets = [t for t in open_targets if (t & new) == bdd.false]
            if not open_targets or poll() is not None:
                rounds.append(current)
                return rounds, ((sets, makers) if keep else None)
        if current == before:
            break
        rounds.append(current)
        last = (sets, makers) if keep else None
    return rounds, (last if len(rounds) > 1 else None)


def trace_back(space: SymbolicStateSpace, rounds: list[Any], targets: dict[str, Any],
               chain: list[Event], last_round: Round | None = None) -> dict[str, list[str] | None]:
    """A firing sequence from the start to one marking of each target (None when no round holds one).

    ``last_round``: the sets of the last round as :func:`chain_until` kept them (else it is replayed).
    """
    bdd = space.bdd
    last = len(rounds) - 1
    out: dict[str, list[str] | None] = dict.fromkeys(targets)
    pending: dict[int, list[tuple[str, list[bool], list[str]]]] = {}
    for name, target in targets.items():
        hit = target & rounds[last]
        values = _walk.pick_assignment(bdd, hit, space.encoding.var_index, space.encoding.n_vars)
        if values is not None:
            pending.setdefault(_first_round(space, rounds, values, last), []).append((name, values, []))
    for j in range(last, 0, -1):
        items = pending.pop(j, [])
        if not items:
            continue
        sets, makers = last_round if (j == last and last_round is not None) else _replay(space, rounds, j, chain)
        for name, values, suffix in items:
            before = _walk_round(space, values, sets, makers, suffix)
            pending.setdefault(_first_round(space, rounds, before, j - 1), []).append((name, before, suffix))
    for name, _, suffix in pending.pop(0, []):
        out[name] = suffix[::-1]
    return out
