"""The binary encoding of a bounded net: each place a little binary number within its proven bound.

A place whose bound ``k`` the analysis proved (state-equation LP, capacities) takes
``ceil(log2(k + 1))`` variables, its bits, lowest first, next to each other in the
order (the most significant on top). A P/T transition acts on each place it touches
independently (enabled when every such place holds at least its input weight and stays
within its capacity; the place then moves by its own change), so its image is applied
place by place: for each value ``v`` the place may have before firing, the markings
with ``v`` there (a cofactor on its bits) get the value after firing (a cube). Values
past the bound are never reachable, so no overflow check is needed. The interface is
the safe encoding's (:class:`~petri_imitation.analysis.symbolic.encoding.SafeEncoding`):
the saturation, the witnesses and the report work on either.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ...petrinet.net import PetriNet
from .encoding import _cofactor, _Cubes, build_events

__all__ = ["BoundedEncoding", "BoundedEvent", "bits_for"]


def bits_for(bound: int) -> int:
    """Variables needed for the values 0..``bound`` (at least one)."""
    return max(1, int(bound).bit_length())


@dataclass
class _PlaceStep:
    """What a transition does to one place: its bits and the (before, after) value pairs that can fire."""

    bits: list[str]
    pairs: list[tuple[int, int]]
    before: list[Any] = field(default_factory=list)  # per pair: the cofactor substitutions of the value before
    after_subs: list[Any] = field(default_factory=list)  # per pair: the substitutions of the value after
    before_cubes: list[Any] = field(default_factory=list)
    after_cubes: list[Any] = field(default_factory=list)


@dataclass
class BoundedEvent:
    """One transition on the binary encoding (the attributes the saturation and the witnesses read)."""

    index: int
    name: str
    steps: list[_PlaceStep]
    after: Any  # None: the transition never fires within the bounds
    guard_cube: Any  # the markings that enable it
    top: int
    bottom: int
    unsafe_all: bool = False
    unsafe_if_true: tuple[str, ...] = ()
    forward: dict[str, Any] | None = None  # each changed bit as a function of the bits after firing (x - d)
    backward: dict[str, Any] | None = None  # ... of the bits before firing (x + d)

    def image(self, bdd: Any, markings: Any, check: bool) -> Any:
        """Successors of ``markings`` by this transition (``check`` is moot: bounds are proven)."""
        if self.forward is not None and self.after is not None:
            enabled = markings & self.guard_cube
            return bdd._compose(enabled, self.forward) if self.forward and enabled != bdd.false else enabled
        return self._through(bdd, markings, forward=True)

    def preimage(self, bdd: Any, markings: Any) -> Any:
        """Predecessors of ``markings`` by this transition."""
        if self.backward is not None and self.after is not None:
            shifted = bdd._compose(markings, self.backward) if self.backward else markings
            return shifted & self.guard_cube
        return self._through(bdd, markings, forward=False)

    def _through(self, bdd: Any, markings: Any, *, forward: bool) -> Any:
        """``markings`` carried step by step (place by place) forwards or backwards through the transition."""
        if self.after is None:
            return bdd.false
        current = markings
        for step in self.steps:
            pairs = (zip(step.before, step.after_cubes, strict=True) if forward
                     else zip(step.after_subs, step.before_cubes, strict=True))
            out = bdd.false
            for subs, cube in pairs:
                part = _cofactor(bdd, current, subs)
                if part != bdd.false:
                    out = out | (part & cube)
            current = out
            if current == bdd.false:
                break
        return current

    def preimage_marking(self, values: list[bool], var_index: dict[str, int]) -> list[bool]:
        """The unique assignment this transition maps to ``values`` (by variable index)."""
        before = list(values)
        for step in self.steps:
            idx = [var_index[b] for b in step.bits]
            now = sum(1 << k for k, i in enumerate(idx) if values[i])
            old = next(v for v, w in step.pairs if w == now)
            for k, i in enumerate(idx):
                before[i] = bool(old >> k & 1)
        return before


def _adder(bdd: Any, bits: list[Any], d: int) -> list[Any]:
    """The bits (lowest first) of ``x + d`` modulo ``2**len(bits)``, as functions of the bits of ``x``."""
    out, carry = [], bdd.false
    for k, x in enumerate(bits):
        if d >> k & 1:
            out.append(bdd.ite(x, carry, ~carry))  # x xnor carry
            carry = x | carry
        else:
            out.append(bdd.ite(x, ~carry, carry))  # x xor carry
            carry = x & carry
    return out


#: Variables up to which an image is one simultaneous composition (``dd`` passes an array of every
#: variable per call); past it, the value-by-value cofactors of :meth:`BoundedEvent._through`.
MAX_VECTOR_VARS = 4096


class BoundedEncoding(_Cubes):
    """Variables ``x<place>_<bit>``; the bits of each place adjacent, places in ``order`` (top first).

    ``bounds`` are proven place bounds (every reachable marking stays within them).
    """

    def __init__(self, net: PetriNet, bdd: Any, order: list[int], bounds: list[int],
                 poll: Callable[[], str | None] | None = None) -> None:
        if len(bounds) != net.n_places or any(b is None or b < 0 for b in bounds):
            raise ValueError("the binary encoding needs a proven bound >= 0 for every place")
        self.net = net
        self.bdd = bdd
        self.bounds = [int(b) for b in bounds]
        self.place_vars: list[list[int]] = []
        self.var_names: list[str] = []
        for p in range(net.n_places):
            width = bits_for(self.bounds[p])
            self.place_vars.append(list(range(len(self.var_names), len(self.var_names) + width)))
            self.var_names.extend(f"x{p}_{k}" for k in range(width))
        self.n_vars = len(self.var_names)
        self.order = [v for p in order for v in reversed(self.place_vars[p])]  # the high bit on top
        bdd.declare(*(self.var_names[v] for v in self.order))
        self.var_index = {name: i for i, name in enumerate(self.var_names)}
        self.level = [0] * self.n_vars
        for level, v in enumerate(self.order):
            self.level[v] = level
        self._vars = [bdd.var(name) for name in self.var_names]
        caps = net.capacities
        table = net.firing_table()
        self.events = build_events(net.n_transitions, lambda t: self._event(t, table[t], caps), poll)

    def _event(self, t: int, row: Any, caps: Sequence[int | None]) -> BoundedEvent:
        inputs, changes = row
        pre, delta = dict(inputs), dict(changes)
        steps: list[_PlaceStep] = []
        dead = False
        for place in sorted(set(pre) | set(delta)):
            a, d = pre.get(place, 0), delta.get(place, 0)
            top = self.bounds[place] if caps[place] is None else min(self.bounds[place], caps[place])
            pairs = [(v, v + d) for v in range(a, self.bounds[place] + 1) if 0 <= v + d <= top]
            if not pairs:
                dead = True
                break
            bits = [self.var_names[v] for v in self.place_vars[place]]
            step = _PlaceStep(bits, pairs)
            for v, w in pairs:
                step.before.append(self._subs(place, v))
                step.after_subs.append(self._subs(place, w))
                step.before_cubes.append(self.value_cube(place, v))
                step.after_cubes.append(self.value_cube(place, w))
            steps.append(step)
        levels = [self.level[v] for p in (set(pre) | set(delta)) for v in self.place_vars[p]] or [0]
        guard = self.bdd.false if dead else self.bdd.true
        if not dead:
            for step in steps:
                options = self.bdd.false
                for cube in step.before_cubes:
                    options = options | cube
                guard = guard & options
        event = BoundedEvent(t, self.net.transition_ids[t], steps, None if dead else True, guard,
                             min(levels), max(levels))
        if not dead and self.n_vars <= MAX_VECTOR_VARS:
            event.forward, event.backward = self._shifts(delta)
        return event

    def _shifts(self, delta: dict[int, int]) -> tuple[dict[str, Any], dict[str, Any]]:
        """The substitutions ``x := x - d`` (image) and ``x := x + d`` (preimage) of each changed place's bits.

        Adding a constant modulo ``2**bits`` is a bijection; within the guard no value wraps
        (every value before and after firing lies within the place's bound), so the image of
        the enabled markings is their composition with ``x - d``, the preimage of a set the
        composition with ``x + d``, cut to the guard.
        """
        forward: dict[str, Any] = {}
        backward: dict[str, Any] = {}
        for place, d in delta.items():
            if d == 0:
                continue
            vars_ = self.place_vars[place]
            width = len(vars_)
            bits = [self._vars[v] for v in vars_]
            for name, f in zip((self.var_names[v] for v in vars_), _adder(self.bdd, bits, -d % (1 << width)),
                               strict=True):
                forward[name] = f
            for name, f in zip((self.var_names[v] for v in vars_), _adder(self.bdd, bits, d % (1 << width)),
                               strict=True):
                backward[name] = f
        return forward, backward

    def _subs(self, place: int, value: int) -> tuple[dict[str, Any], ...]:
        b = self.bdd
        return tuple({self.var_names[v]: (b.true if value >> k & 1 else b.false)}
                     for k, v in enumerate(self.place_vars[place]))

    def literals(self, place: int, value: int) -> dict[str, bool]:
        """``{bit variable: value}`` of ``place`` holding ``value`` tokens."""
        return {self.var_names[v]: bool(value >> k & 1) for k, v in enumerate(self.place_vars[place])}

    def value_cube(self, place: int, value: int) -> Any:
        """The markings with ``value`` tokens in ``place`` (its bits fixed, the rest free)."""
        return self.cube(self.literals(place, value))

    def marking_cube(self, tokens: tuple[int, ...]) -> Any:
        """The singleton set of a marking within the bounds."""
        literals: dict[str, bool] = {}
        for p, v in enumerate(tokens):
            literals.update(self.literals(p, int(v)))
        return self.cube(literals)

    def values_of(self, tokens: tuple[int, ...] | list[int]) -> list[bool]:
        """A marking as an assignment of the variables (by variable index)."""
        out = [False] * self.n_vars
        for p, v in enumerate(tokens):
            for k, i in enumerate(self.place_vars[p]):
                out[i] = bool(int(v) >> k & 1)
        return out

    def tokens_of(self, values: list[bool]) -> tuple[int, ...]:
        """The marking of an assignment of the variables."""
        return tuple(sum(1 << k for k, i in enumerate(bits) if values[i]) for bits in self.place_vars)

    def enabled(self, event: Any) -> Any:
        """The markings within the bounds that enable ``event``."""
        return event.guard_cube
