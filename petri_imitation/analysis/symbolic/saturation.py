"""Saturation (Ciardo, Marmorstein and Siminiceanu, 2001) on CUDD diagrams of a safe net.

A transition touches only the places at and below its top level; so it is fired on the
sub-diagrams rooted at that level, never on the whole set. ``saturate(level, f)``
saturates the children of ``f`` first (every transition below is at its fixpoint
there), rebuilds the node, then fires the transitions whose top is this level until
nothing is added, re-saturating what they add. Results are kept per (level, node), so a
sub-diagram shared by many markings is saturated once. The recursion is run on an
explicit stack of generators: diagrams have as many levels as the net has places.
"""

from __future__ import annotations

from collections.abc import Callable, Generator
from typing import TYPE_CHECKING, Any

from .encoding import Event, SafeEncoding, Stopped

if TYPE_CHECKING:
    from .bounded import BoundedEncoding

__all__ = ["saturate", "dead_markings", "Stopped"]


#: Sub-diagrams entered between two polls of the limits besides those after each firing.
POLL_FRAMES = 512

_Frame = Generator[tuple[int, Any, Any], Any, Any]


class _Saturator:
    def __init__(self, encoding: SafeEncoding | BoundedEncoding, check: bool, poll: Callable[[], str | None],
                 backward: bool = False, dead: bool = False, only: frozenset[int] | None = None) -> None:
        self.bdd = encoding.bdd
        self.check = check
        self.poll = poll
        self.backward = backward
        self.dead = dead  # remove the markings that enable a transition, instead of firing it
        n = encoding.n_vars
        self.n = n
        self.vars = [self.bdd.var(encoding.var_names[v]) for v in encoding.order]  # by level
        self.at: list[list[Any]] = [[] for _ in range(n + 1)]  # Event or BoundedEvent
        for event in encoding.events:
            if only is not None and event.index not in only:
                continue
            if event.after is not None or event.unsafe_all or event.unsafe_if_true:
                self.at[event.top].append(event)
        self.next = [n] * (n + 1)  # the first level >= k that has transitions
        for k in range(n - 1, -1, -1):
            self.next[k] = k if self.at[k] else self.next[k + 1]
        self.memo: dict[tuple[int, int, int], tuple[Any, Any, Any]] = {}
        self.false = self.bdd.false
        self.fired: set[int] = set()  # transitions some saturated sub-diagram enables

    def _fire(self, event: Event, g: Any) -> Any:
        if self.backward:
            return event.preimage(self.bdd, g)
        return event.image(self.bdd, g, self.check)

    def _split(self, f: Any, level: int) -> tuple[Any, Any]:
        """The cofactors of ``f`` on the variable of ``level`` (``f`` twice when it does not test it)."""
        if int(f) in (int(self.bdd.true), int(self.false)) or f.level != level:
            return f, f
        return (~f.low, ~f.high) if f.negated else (f.low, f.high)

    def _level(self, f: Any) -> int:
        return f.level if int(f) not in (int(self.bdd.true), int(self.false)) else self.n

    def frame(self, k: int, f: Any, c: Any) -> _Frame:
        """Saturate ``f`` from level ``k`` down; within ``c`` (the constraint's sub-diagram there) unless None."""
        bdd = self.bdd
        j = self.next[k]
        level = self._level(f) if c is None else min(self._level(f), self._level(c))
        if level < j:  # a level without transitions of its own: only the children
            low, high = self._split(f, level)
            c0, c1 = (None, None) if c is None else self._split(c, level)
            g0 = yield (level + 1, low, c0)
            g1 = yield (level + 1, high, c1)
            return bdd.ite(self.vars[level], g1, g0)
        low, high = self._split(f, j)
        c0, c1 = (None, None) if c is None else self._split(c, j)
        g0 = yield (j + 1, low, c0)
        g1 = g0 if (high == low and c0 == c1) else (yield (j + 1, high, c1))
        g = bdd.ite(self.vars[j], g1, g0) if g0 != g1 else g0
        if self.dead:
            for event in self.at[j]:
                if event.after is not None:
                    g = g & ~event.guard_cube
            return g
        grown = g
        for event in self.at[j]:
            new = self._fire(event, grown)
            if c is not None and new != self.false:
                new = new & c
            if new != self.false:
                self.fired.add(event.index)
                grown = grown | new
            reason = self.poll()
            if reason is not None:
                raise Stopped(reason)
        if grown == g:
            return g
        return (yield (j, grown, c))

    def run(self, root: Any, within: Any = None) -> Any:
        """``root`` saturated: every marking reachable from one of its markings (``backward``: reaching one).

        ``within`` (constrained saturation, Zhao and Ciardo 2009): only through markings of
        that set, each image cut to it at the level its transition starts, so that the
        fixpoint never leaves it: ``root`` and the markings of ``within`` that it reaches (or
        that reach it, ``backward``) through markings of ``within``; ``root`` is kept whole.
        """
        stack: list[tuple[tuple[int, int, int], Any, Any, _Frame]] = []
        result: Any = None
        request: tuple[int, Any, Any] | None = (0, root, within)
        pushed = 0
        while True:
            if request is not None:
                k, f, c = request
                request = None
                key = (self.next[k], int(f), -1 if c is None else int(c))
                if key[0] >= self.n or int(f) == int(self.false):
                    result = f
                else:
                    hit = self.memo.get(key)
                    if hit is not None:
                        result = hit[2]
                    else:
                        stack.append((key, f, c, self.frame(k, f, c)))
                        result = None
                        pushed += 1
                        if pushed % POLL_FRAMES == 0:  # a descent through thousands of levels fires nothing
                            reason = self.poll()
                            if reason is not None:
                                raise Stopped(reason)
            if not stack:
                return result
            key, f, c, gen = stack[-1]
            try:
                request = gen.send(result)
            except StopIteration as done:
                stack.pop()
                result = done.value
                self.memo[key] = (f, c, result)  # f and c kept alive: their node ids stay their own


def dead_markings(encoding: SafeEncoding | BoundedEncoding, markings: Any, poll: Callable[[], str | None],
                  transitions: frozenset[int] | None = None) -> Any:
    """The markings of ``markings`` that enable no transition (of ``transitions``, by index, when given),
    one sub-diagram at a time.

    Each transition's enabling cube depends only on the levels from its top down, so it is
    removed at the nodes of that level, never from the whole diagram (the union of the
    cubes of many transitions over places far apart is a DNF far larger than the set).
    """
    return _Saturator(encoding, False, poll, dead=True, only=transitions).run(markings)


def saturate(encoding: SafeEncoding | BoundedEncoding, start: Any, *, check: bool, poll: Callable[[], str | None],
             backward: bool = False) -> Any:
    """Every marking reachable from ``start`` (``backward``: every marking reaching ``start``).

    Raises :class:`Stopped` when ``poll()`` names a limit, and
    :class:`~petri_imitation.analysis.symbolic.encoding.UnsafeFiring` when ``check`` and a
    firing overflows a place.
    """
    return _Saturator(encoding, check, poll, backward).run(start)
