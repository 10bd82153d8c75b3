"""The safe encoding of a net: one decision-diagram variable per place, one image per transition.

In a safe net a place holds 0 or 1 token, so a marking is an assignment of one Boolean
per place. A transition's image of a set of markings is then a cofactor and a cube:
fix the places it reads to the values that enable it, forget them, and put in their
values after firing. Markings whose successor would put a second token in a place are
detected on the way (:class:`UnsafeFiring`): the encoding is exact up to the first
unsafe marking, so the engine decides safeness itself. When the net is proven safe
beforehand (every place bound <= 1) that check is skipped.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ...petrinet.net import PetriNet

__all__ = ["Event", "UnsafeFiring", "SafeEncoding", "Stopped", "build_events"]

#: Transitions built between two polls of the limits while an encoding is built.
POLL_EVERY = 256


class Stopped(Exception):
    """A limit (``reason``: ``"max_seconds"`` or ``"max_memory"``) stopped the saturation or the encoding's build."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


def build_events(n: int, make: Callable[[int], Any], poll: Callable[[], str | None] | None) -> list[Any]:
    """``[make(t) for t in range(n)]``, polling ``poll`` every :data:`POLL_EVERY` (Stopped when it names a limit):
    on a net of 20,000 transitions the build takes seconds, which a time limit must cut too."""
    events = []
    for t in range(n):
        if poll is not None and t % POLL_EVERY == 0:
            reason = poll()
            if reason is not None:
                raise Stopped(reason)
        events.append(make(t))
    return events


#: Variables up to which a cofactor on several variables is one CUDD pass over a cube (``dd`` builds the cube
#: from an array of every variable per call); past it, one single-variable compose per variable.
MAX_CUBE_VARS = 4096


def _cofactor(bdd: Any, f: Any, substitutions: tuple[dict[str, Any], ...],
              values: dict[str, bool] | None = None) -> Any:
    """``f`` with each variable of ``substitutions`` (one ``{name: constant}`` each) fixed.

    ``values`` (the same as ``{name: bool}``), on a manager of at most :data:`MAX_CUBE_VARS`
    variables: one cofactor by their cube, a single pass over ``f``. Else one compose at a
    time: ``dd``'s ``let`` with several constants and CUDD's cofactor and restrict all cost
    time linear in the number of variables of the manager per call (an array of every
    variable, a support), quadratic on 20,000 places; a single-variable compose does not.
    """
    if values is not None and len(values) > 1 and len(bdd.vars) <= MAX_CUBE_VARS:
        return bdd._cofactor(f, values)
    for sub in substitutions:
        f = bdd._compose(f, sub)
    return f


class UnsafeFiring(Exception):
    """Firing ``transition`` from a reachable marking that satisfies ``literals`` (``{var: value}``)
    puts two tokens in a place."""

    def __init__(self, transition: int, literals: dict[str, bool]) -> None:
        super().__init__(transition)
        self.transition = transition
        self.literals = literals


@dataclass
class Event:
    """One transition on the safe encoding.

    ``guard`` fixes the variables that enable it safely (``{var: value}``), ``after``
    is the cube of their values after firing (None: the transition never fires on
    safe markings). ``unsafe_all`` are the variables whose enabled values always
    overflow, ``unsafe_if_true`` those that overflow when already true.
    """

    index: int
    name: str
    guard: dict[str, bool]
    after: Any
    wide_guard: dict[str, bool]
    unsafe_all: bool
    unsafe_if_true: tuple[str, ...]
    top: int
    bottom: int
    after_values: dict[str, bool]
    guard_cube: Any
    guard_subs: tuple[dict[str, Any], ...]
    wide_subs: tuple[dict[str, Any], ...]
    after_subs: tuple[dict[str, Any], ...]

    def image(self, bdd: Any, markings: Any, check: bool) -> Any:
        """Successors of ``markings`` by this transition; UnsafeFiring when one would overflow.

        Cofactors are single-variable composes (:func:`_cofactor`).
        """
        if check and (self.unsafe_all or self.unsafe_if_true):
            enabled = _cofactor(bdd, markings, self.wide_subs)
            if enabled != bdd.false:
                if self.unsafe_all:
                    raise UnsafeFiring(self.index, dict(self.wide_guard))
                for var in self.unsafe_if_true:
                    if bdd._compose(enabled, {var: bdd.true}) != bdd.false:
                        raise UnsafeFiring(self.index, {**self.wide_guard, var: True})
        if self.after is None:
            return bdd.false
        return _cofactor(bdd, markings, self.guard_subs, self.guard) & self.after

    def preimage(self, bdd: Any, markings: Any) -> Any:
        """Predecessors of ``markings`` by this transition (safe markings that enable it)."""
        if self.after is None:
            return bdd.false
        return _cofactor(bdd, markings, self.after_subs, self.after_values) & self.guard_cube

    def preimage_marking(self, values: list[bool], var_index: dict[str, int]) -> list[bool]:
        """The unique marking that this transition maps to ``values`` (a full assignment by place)."""
        before = list(values)
        for var, value in self.guard.items():
            before[var_index[var]] = value
        return before


def _place_values(a: int, b: int, cap: int | None) -> tuple[list[int], list[int]]:
    """For a place with input weight ``a``, output weight ``b``: (safe values, overflowing values) before firing."""
    safe: list[int] = []
    over: list[int] = []
    for m in (0, 1):
        after = m - a + b
        if m < a or (cap is not None and after > cap):
            continue
        (over if after >= 2 else safe).append(m)
    return safe, over


class _Cubes:
    """The cube building shared by the encodings: ``bdd``, ``_vars``, ``var_index`` and ``level`` set by each."""

    bdd: Any
    _vars: list[Any]
    var_index: dict[str, int]
    level: list[int]

    def cube(self, literals: dict[str, bool]) -> Any:
        """The conjunction of ``{var: value}`` literals, built bottom level first (time: the literals)."""
        out = self.bdd.true
        for var in sorted(literals, key=lambda v: -self.level[self.var_index[v]]):
            literal = self._vars[self.var_index[var]]
            out = out & (literal if literals[var] else ~literal)
        return out


class SafeEncoding(_Cubes):
    """Variables ``x<place index>`` declared in ``order`` (top level first) and one :class:`Event` per transition."""

    def __init__(self, net: PetriNet, bdd: Any, order: list[int], poll: Callable[[], str | None] | None = None) -> None:
        self.net = net
        self.bdd = bdd
        self.order = order
        self.var_names = [f"x{i}" for i in range(net.n_places)]
        bdd.declare(*(self.var_names[i] for i in order))
        self.var_index = {name: i for i, name in enumerate(self.var_names)}
        self.level = [0] * net.n_places
        for level, place in enumerate(order):
            self.level[place] = level
        self._vars = [bdd.var(name) for name in self.var_names]
        self._true, self._false = bdd.true, bdd.false
        self.n_vars = net.n_places
        self.place_vars = [[i] for i in range(net.n_places)]  # the variables of each place, lowest bit first
        self.bounds = [1] * net.n_places
        self._caps = net.capacities
        self._table = net.firing_table()
        self._names = net.transition_ids
        self.events = build_events(net.n_transitions, self._event, poll)

    def _event(self, t: int) -> Event:
        inputs, changes = self._table[t]
        caps = self._caps
        pre = dict(inputs)
        delta = dict(changes)
        guard: dict[str, bool] = {}
        after: dict[str, bool] = {}
        wide: dict[str, bool] = {}
        unsafe_all, unsafe_if_true, dead = False, [], False
        for place in sorted(set(pre) | set(delta)):
            a = pre.get(place, 0)
            b = a + delta.get(place, 0)
            safe, over = _place_values(a, b, caps[place])
            var = self.var_names[place]
            if not safe and not over:
                dead = True
                continue
            if len(safe) + len(over) == 1:
                wide[var] = bool((safe or over)[0])
                unsafe_all = unsafe_all or not safe
            elif over:
                unsafe_if_true.append(var)
            if safe:
                guard[var] = bool(safe[0])
                after[var] = bool(safe[0] - a + b)
        levels = [self.level[i] for i in (set(pre) | set(delta))] or [0]
        cube = None if dead or unsafe_all else self.cube(after)
        unsafe = tuple(unsafe_if_true) if not dead else ()
        return Event(t, self._names[t], guard, cube, wide, unsafe_all and not dead, unsafe,
                     min(levels), max(levels), after, self.cube(guard), self._subs(guard), self._subs(wide),
                     self._subs(after))

    def _subs(self, literals: dict[str, bool]) -> tuple[dict[str, Any], ...]:
        true, false = self._true, self._false
        return tuple({var: (true if value else false)} for var, value in literals.items())

    def marking_cube(self, tokens: tuple[int, ...]) -> Any:
        """The singleton set of a 0/1 marking."""
        return self.cube({self.var_names[i]: bool(v) for i, v in enumerate(tokens)})

    def values_of(self, tokens: tuple[int, ...] | list[int]) -> list[bool]:
        """A marking (tokens by place) as an assignment of the variables (by variable index)."""
        return [bool(v) for v in tokens]

    def tokens_of(self, values: list[bool]) -> tuple[int, ...]:
        """The marking of an assignment of the variables (by variable index)."""
        return tuple(int(v) for v in values)

    def enabled(self, event: Any) -> Any:
        """The markings (safe ones) that enable ``event``: the cube of its guard, or false."""
        if event.after is None and not event.unsafe_all:
            return self.bdd.false
        return event.guard_cube
