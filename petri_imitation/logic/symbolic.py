"""CTL on a symbolic reachable set: every state formula as a decision diagram of markings.

The labels of :mod:`.ctl` computed on sets instead of vectors: an atom is a diagram over
the place variables of the safe encoding (a token sum against a number by one pass over
its places, ``fireable`` by the enabling cubes, ``deadlock`` by removing them), and the
operators are fixpoints of preimages, each intersected with the reachable set:

- ``EX f``: the union of the transitions' preimages of f (a dead state: f itself when
  stuttering, else false); ``E[a U b]``: least fixpoint, chained (each transition's
  preimage added at once); ``EG f``: greatest fixpoint, keeping the states with a
  successor inside or dead ones (a maximal path ends there);
- ``A`` forms by duality, as in :mod:`.ctl`; upper bounds by a weighted fold.

Witnesses: ``EF f`` true and ``AG f`` false at the top get a firing sequence to an f (or
not-f) marking, traced back through replayed rounds; an upper bound a path to a marking
that attains it. Path formulas that are not CTL (LTL, CTL*) are refused with a reason
(:func:`unsupported`): the checker answers them on the explicit engine.
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from .formulas import (
    All,
    And,
    Compare,
    Const,
    Deadlock,
    Exists,
    Finally,
    Fireable,
    Formula,
    Globally,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Tokens,
    Until,
    UpperBound,
    _ctl_shaped,
    is_state_formula,
)

if TYPE_CHECKING:
    from ..analysis.symbolic.space import SymbolicStateSpace

__all__ = ["SymbolicLabels", "unsupported"]

_OPS: dict[str, Callable[[int, int], bool]] = {
    "<": operator.lt, "<=": operator.le, "=": operator.eq, "!=": operator.ne, ">=": operator.ge, ">": operator.gt,
}

#: Seconds a witness search (a path to a marking of a set) may take at most.
WITNESS_SECONDS = 10.0


def unsupported(formula: Formula) -> str | None:
    """Why the symbolic engine cannot answer a bound formula, or None when it can (CTL and upper bounds)."""
    if isinstance(formula, UpperBound):
        return None
    if not is_state_formula(formula):
        return f"{formula} is a path formula (LTL): the symbolic engine answers CTL and upper bounds only"
    stack = [formula]
    while stack:
        node = stack.pop()
        if isinstance(node, (All, Exists)) and not _is_ctl(node):
            return (f"{node} is not a CTL formula (an LTL or CTL* path formula): the symbolic engine answers "
                    f"CTL and upper bounds only")
        if isinstance(node, UpperBound):
            return f"{node} inside a formula: the symbolic engine answers upper bounds at the top only"
        stack.extend(node.children())
    return None


def _is_ctl(q: All | Exists) -> bool:
    """A CTL operator: one temporal operator over state formulas, not read as LTL."""
    return not q.ltl and _ctl_shaped(q.path)


class SymbolicLabels:
    """The reachable markings satisfying each bound state formula, as diagrams (cached by formula).

    Parameters
    ----------
    space : SymbolicStateSpace
        A complete symbolic state space of the net.
    deadlock : {"mcc", "stutter", "maximal"}
        The reading of dead markings (see :mod:`.ctl`): only ``"stutter"`` loops a dead
        marking in CTL.
    poll : callable, optional
        Returns a limit's name (``"max_seconds"``) to stop a fixpoint with
        :class:`~petri_imitation.analysis.symbolic.saturation.Stopped`.
    """

    def __init__(self, space: SymbolicStateSpace, deadlock: str = "mcc",
                 poll: Callable[[], str | None] | None = None) -> None:
        if not space.complete:
            raise ValueError("the symbolic state space is incomplete: no label is exact")
        self.space = space
        self.bdd = space.bdd
        self.encoding = space.encoding
        self.reach = space.reachable
        self.stutter = deadlock == "stutter"
        self.poll = poll or (lambda: None)
        self.events = [e for e in self.encoding.events if e.after is not None]
        self._cache: dict[Formula, Any] = {}
        self._dead: Any = None
        self._cyclic: list[Any] | None = None

    # ------------------------------------------------------------------ answers
    def holds_at_start(self, sat: Any) -> bool:
        """Whether the initial marking is in the set ``sat``."""
        from ..analysis.symbolic import _walk

        values = self.encoding.values_of(self.space.net.initial_marking.tokens)
        return _walk.contains(self.bdd, sat, values, self.encoding.var_index)

    def path_to(self, target: Any, max_seconds: float | None = WITNESS_SECONDS) -> list[str] | None:
        """A firing sequence from the start to a marking of ``target`` (None: empty, or not found in time)."""
        return self.space.paths_to({"t": target}, max_seconds=max_seconds)["t"]

    def upper_bound(self, places: tuple[str, ...]) -> tuple[int, Any]:
        """The most tokens ``places`` (repeats count twice) hold together in a reachable marking,
        and the set of reachable markings that attain it."""
        from ..analysis.symbolic import _walk

        net, enc = self.space.net, self.encoding
        coefficients = self._bits(_coefficients(net, places, 1))
        weights = [0] * enc.n_vars
        for var, c in coefficients.items():
            weights[enc.level[var]] = c
        best = _walk.max_weight(self.bdd, self.reach, weights) or 0
        return best, self._linear(coefficients, ">=", best) & self.reach

    def _bits(self, by_place: dict[int, int]) -> dict[int, int]:
        """Coefficients by place as coefficients by variable: bit ``k`` of a place weighs ``2**k`` times."""
        out: dict[int, int] = {}
        for place, c in by_place.items():
            for k, var in enumerate(self.encoding.place_vars[place]):
                out[var] = c << k
        return out

    # ------------------------------------------------------------------ labels
    def sat(self, f: Formula) -> Any:
        """The reachable markings where the bound state formula ``f`` holds."""
        hit = self._cache.get(f)
        if hit is not None:
            return hit
        from ..analysis.symbolic.space import collector_paused

        with collector_paused():
            self._label_all(f)
        return self._cache[f]

    def _label_all(self, f: Formula) -> None:
        """Label ``f`` and every subformula not labelled yet, post-order."""
        stack: list[tuple[Formula, bool]] = [(f, False)]
        while stack:  # post-order over the subformulas, iteratively
            node, expanded = stack.pop()
            if node in self._cache:
                continue
            if expanded:
                self._cache[node] = self._label(node)
                continue
            stack.append((node, True))
            stack.extend((c, False) for c in _state_children(node) if c not in self._cache)

    def _label(self, f: Formula) -> Any:
        if isinstance(f, (Const, Compare, Fireable, Deadlock)):
            return self._atom(f)
        bdd, reach, s = self.bdd, self.reach, self._cache
        if isinstance(f, Not):
            return reach & ~s[f.operand]
        if isinstance(f, And):
            out = reach
            for g in f.operands:
                out = out & s[g]
            return out
        if isinstance(f, Or):
            out = bdd.false
            for g in f.operands:
                out = out | s[g]
            return out
        if isinstance(f, Implies):
            return (reach & ~s[f.left]) | s[f.right]
        if isinstance(f, Iff):
            left, right = s[f.left], s[f.right]
            return (left & right) | (reach & ~left & ~right)
        if isinstance(f, (All, Exists)) and _is_ctl(f):
            return self._quantified(f)
        raise ValueError(f"the symbolic engine cannot label {f}")

    def _atom(self, f: Const | Compare | Fireable | Deadlock) -> Any:
        """The reachable markings of an atom."""
        bdd, reach = self.bdd, self.reach
        if isinstance(f, Const):
            return reach if f.value else bdd.false
        if isinstance(f, Compare):
            return self._compare(f) & reach
        if isinstance(f, Fireable):
            from ..analysis.symbolic.saturation import dead_markings

            net = self.space.net
            indices = frozenset(net.transition_index(name) for name in f.transitions)
            return reach & ~dead_markings(self.encoding, reach, self.poll, indices)
        return self.dead()

    def _quantified(self, f: All | Exists) -> Any:
        p, s, reach = f.path, self._cache, self.reach
        if isinstance(p, Until):
            a, b = s[p.left], s[p.right]
            if isinstance(f, Exists):
                return self.eu(a, b)
            nb = reach & ~b
            return reach & ~(self.eu(nb, nb & ~a) | self.eg(nb))
        operand = s[p.operand]  # type: ignore[attr-defined]
        negated = reach & ~operand
        if isinstance(p, Next):
            return self.ex(operand) if isinstance(f, Exists) else reach & ~self.ex(negated)
        if isinstance(p, Finally):
            return self.eu(reach, operand) if isinstance(f, Exists) else reach & ~self.eg(negated)
        if isinstance(p, Globally):
            return self.eg(operand) if isinstance(f, Exists) else reach & ~self.eu(reach, negated)
        raise ValueError(f"the symbolic engine cannot label {f}")  # pragma: no cover - _ctl_shaped admits these

    def dead(self) -> Any:
        """The reachable markings that enable no transition."""
        if self._dead is None:
            from ..analysis.symbolic.saturation import dead_markings

            self._dead = dead_markings(self.encoding, self.reach, self.poll)
        return self._dead

    def pre(self, z: Any) -> Any:
        """The reachable markings with a successor in ``z``."""
        bdd = self.bdd
        out = bdd.false
        for event in self.events:
            out = out | event.preimage(bdd, z)
        return out & self.reach

    def ex(self, z: Any) -> Any:
        """``EX z`` (see the module docstring for dead markings)."""
        out = self.pre(z)
        return out | (self.dead() & z) if self.stutter else out

    def eu(self, a: Any, b: Any) -> Any:
        """``E[a U b]``: ``b`` and the markings of ``a`` that reach it through ``a``, by backward saturation
        constrained to ``a`` (:class:`~petri_imitation.analysis.symbolic.saturation._Saturator`)."""
        from ..analysis.symbolic.saturation import _Saturator

        if b == self.bdd.false or a == self.bdd.false:
            return b
        return _Saturator(self.encoding, False, self.poll, backward=True).run(b, within=a)

    def eg(self, a: Any) -> Any:
        """``EG a``: the markings of ``a`` with a path inside ``a`` that ends in a dead marking or never ends.

        ``E[a U (a & dead) | core]``, ``core`` the greatest fixpoint of the markings of ``a``
        with a successor in it by a transition that can fire on a cycle (:func:`cycle_events`):
        an endless path inside ``a`` reaches a cycle inside ``a``, whose transitions are all
        of that kind, and every marking of ``core`` starts an endless path. The least
        fixpoints are saturations; only ``core`` is iterated, with those transitions alone,
        and not at all on a net whose reachability graph has no cycle.
        """
        from ..analysis.symbolic.saturation import Stopped

        bdd = self.bdd
        ends = a & self.dead()
        cyclic = self.cycle_events()
        z = a if cyclic else bdd.false
        while z != bdd.false:
            kept = bdd.false
            for event in cyclic:
                kept = kept | event.preimage(bdd, z)
            kept = kept & z
            reason = self.poll()
            if reason is not None:
                raise Stopped(reason)
            if kept == z:
                break
            z = kept
        return self.eu(a, ends | z)

    def cycle_events(self) -> list[Any]:
        """The events of the transitions that can fire on a cycle (:func:`~petri_imitation.analysis.symbolic.
        cycles.cycle_transitions`, computed once)."""
        if self._cyclic is None:
            from ..analysis.symbolic.cycles import cycle_transitions

            on_cycles = cycle_transitions(self.space.net)
            self._cyclic = [e for e in self.events if e.index in on_cycles]
        return self._cyclic

    # ------------------------------------------------------------------ atoms
    def _compare(self, f: Compare) -> Any:
        net = self.space.net
        left, right = f.left, f.right
        if not (isinstance(left, Tokens) and isinstance(right, Tokens)):
            raise ValueError(f"{f} names a fact: bind the formula to the net first (bind)")
        coefficients = _coefficients(net, left.places, 1)
        for index, c in _coefficients(net, right.places, -1).items():
            coefficients[index] = coefficients.get(index, 0) + c
        return self._linear(self._bits(coefficients), f.op, right.constant - left.constant)

    def _linear(self, coefficients: dict[int, int], op: str, bound: int) -> Any:
        """The assignments where ``sum c_v x_v op bound`` (``coefficients`` by variable index), over all of them.

        Built bottom level first over the places with a coefficient; a partial sum whose
        every completion decides the comparison the same way is a constant, so only the
        undecided window of sums is kept per level.
        """
        bdd, enc = self.bdd, self.encoding
        compare = _OPS[op]
        terms = sorted(((enc.level[v], v, c) for v, c in coefficients.items() if c), reverse=True)  # bottom first
        m = len(terms)
        low_rest = [0] * (m + 1)  # the least and most the terms from k on add (k counted from the top)
        high_rest = [0] * (m + 1)
        top_down = terms[::-1]
        for k in range(m - 1, -1, -1):
            c = top_down[k][2]
            low_rest[k] = low_rest[k + 1] + min(c, 0)
            high_rest[k] = high_rest[k + 1] + max(c, 0)

        def decided(k: int, s: int) -> bool | None:
            lo, hi = s + low_rest[k], s + high_rest[k]
            if lo == hi:
                return compare(lo, bound)
            if op in ("=", "!="):
                return None if lo <= bound <= hi else op == "!="
            a, b = compare(lo, bound), compare(hi, bound)
            return a if a == b else None

        below: dict[int, Any] = {}  # the diagrams of the level under the current one, by partial sum
        for k in range(m, -1, -1):
            lo = sum(min(c, 0) for _, _, c in top_down[:k])
            hi = sum(max(c, 0) for _, _, c in top_down[:k])
            here: dict[int, Any] = {}
            for s in range(lo, hi + 1):
                fixed = decided(k, s)
                if fixed is not None:
                    continue
                _, index, c = top_down[k]
                var = self.bdd.var(enc.var_names[index])
                here[s] = bdd.ite(var, _value(below, decided, k + 1, s + c, bdd),
                                  _value(below, decided, k + 1, s, bdd))
            below = here
            if k == 0:
                return _value(here, decided, 0, 0, bdd)
        return bdd.false  # pragma: no cover - the loop returns at k == 0


def _value(layer: dict[int, Any], decided: Callable[[int, int], bool | None], k: int, s: int, bdd: Any) -> Any:
    fixed = decided(k, s)
    if fixed is not None:
        return bdd.true if fixed else bdd.false
    return layer[s]


def _coefficients(net: Any, places: tuple[str, ...], sign: int) -> dict[int, int]:
    out: dict[int, int] = {}
    for name in places:
        index = net.place_index(name)
        out[index] = out.get(index, 0) + sign
    return out


def _state_children(f: Formula) -> list[Formula]:
    """The state subformulas a label of ``f`` is computed from."""
    if isinstance(f, (All, Exists)):
        p = f.path
        if isinstance(p, Until):
            return [p.left, p.right]
        if isinstance(p, (Next, Finally, Globally)):
            return [p.operand]
        return []
    if isinstance(f, (Not, And, Or, Implies, Iff)):
        return list(f.children())
    return []

