"""The Place/Transition net: places, transitions, weighted arcs and the firing rule.

The net is a plain data object in the networkx manner: analyses live in
:mod:`petri_imitation.analysis` and take the net as their first argument.
"""

from __future__ import annotations

import copy as _copy
import operator
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any, NoReturn, SupportsIndex, TypeVar, cast

import numpy as np

from .errors import (
    DuplicateIdError,
    InvalidArcError,
    InvalidMarkingError,
    NetStructureError,
    NotEnabledError,
    UnknownNodeError,
)
from .marking import MAX_COUNT, Marking, _checked_entry

__all__ = ["Place", "Transition", "Arc", "PetriNet", "MarkingLike"]

MarkingLike = Marking | Sequence[int] | Mapping[str, int]


@dataclass(frozen=True)
class Place:
    """A place: a condition or object state (immutable; change it through the net).

    ``tokens`` is its initial marking, ``capacity`` an optional upper bound
    (None = unbounded), ``meta`` free data (a task net stores the object-state
    meaning here; the PNML reader stores graphics and toolspecific elements).
    """

    id: str
    name: str | None = None
    tokens: int = 0
    capacity: int | None = None
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def label(self) -> str:
        """The human name, or the id when the place has none."""
        return self.name if self.name else self.id


@dataclass(frozen=True)
class Transition:
    """A transition: an action or event. ``meta`` holds e.g. an action label or motion model."""

    id: str
    name: str | None = None
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def label(self) -> str:
        """The human name, or the id when the transition has none."""
        return self.name if self.name else self.id


@dataclass(frozen=True)
class Arc:
    """A weighted arc, place to transition or transition to place."""

    source: str
    target: str
    weight: int = 1
    id: str | None = None
    meta: dict[str, Any] = field(default_factory=dict)


def _check_id(node_id: object, kind: str) -> str:
    if not isinstance(node_id, str) or not node_id:
        raise NetStructureError(f"{kind} id must be a non-empty string, got {node_id!r}")
    return node_id


def _count(value: object, what: Callable[[], str], minimum: int) -> int:
    """``value`` checked as a count of at least ``minimum``; ``what()`` names it in the error (built only then)."""
    if type(value) is int and minimum <= value <= MAX_COUNT:  # the common case, without building the name
        return value
    return _check_count(value, what(), minimum)


def _check_count(value: object, what: str, minimum: int) -> int:
    if isinstance(value, bool):
        raise NetStructureError(f"{what} must be an integer, got {value!r}")
    try:
        number = operator.index(cast(SupportsIndex, value))  # the check: int, numpy integers; no floats, strings
    except TypeError:
        raise NetStructureError(f"{what} must be an integer, got {value!r}") from None
    if number < minimum:
        raise NetStructureError(f"{what} must be at least {minimum}, got {number}")
    if number > MAX_COUNT:
        raise NetStructureError(f"{what} is {number}, more than the engine's largest count 2**62")
    return number


class PetriNet:
    """A Place/Transition net ``N = (P, T, I, O)`` with an initial marking.

    Places and transitions keep the order in which they were added; that order
    indexes markings and the rows/columns of the matrices. ``I`` and ``O`` are
    shape (n_transitions, n_places), as in thesis section 3.4.1, and the
    incidence matrix is ``O - I``.

    Examples
    --------
    >>> net = PetriNet("example")
    >>> _ = net.add_place("p1", tokens=1); _ = net.add_place("p2")
    >>> _ = net.add_transition("t1")
    >>> _ = net.add_arc("p1", "t1"); _ = net.add_arc("t1", "p2", weight=2)
    >>> print(net.fire(net.initial_marking, "t1"))
    (0, 2)
    """

    def __init__(self, name: str | None = None, *, id: str | None = None) -> None:
        self.id: str = id or name or "net"
        self.name: str | None = name
        self.meta: dict[str, Any] = {}
        self._places: dict[str, Place] = {}
        self._transitions: dict[str, Transition] = {}
        self._arcs: dict[tuple[str, str], Arc] = {}
        self._cache: dict[str, Any] = {}

    # ------------------------------------------------------------------ building
    def add_place(
        self,
        id: str,
        tokens: int = 0,
        *,
        name: str | None = None,
        capacity: int | None = None,
        meta: Mapping[str, Any] | None = None,
    ) -> Place:
        """Add a place with ``tokens`` initial tokens; returns it."""
        _check_id(id, "place")
        self._refuse_duplicate(id)
        tokens = _count(tokens, lambda: f"initial tokens of place {id!r}", 0)
        if capacity is not None:
            capacity = _check_count(capacity, f"capacity of place {id!r}", 0)
            if tokens > capacity:
                raise NetStructureError(
                    f"place {id!r} holds {tokens} tokens over its capacity {capacity}"
                )
        place = Place(id, name, tokens, capacity, dict(meta) if meta else {})
        self._places[id] = place
        self._changed()
        return place

    def add_transition(
        self, id: str, *, name: str | None = None, meta: Mapping[str, Any] | None = None
    ) -> Transition:
        """Add a transition; returns it."""
        _check_id(id, "transition")
        self._refuse_duplicate(id)
        transition = Transition(id, name, dict(meta) if meta else {})
        self._transitions[id] = transition
        self._changed()
        return transition

    def add_arc(
        self,
        source: str,
        target: str,
        weight: int = 1,
        *,
        id: str | None = None,
        meta: Mapping[str, Any] | None = None,
    ) -> Arc:
        """Add an arc place->transition or transition->place of ``weight`` >= 1.

        Constant time: the arc and its id are looked up in dicts, never by a scan of the arcs.
        """
        places = self._places
        if source in places:
            wrong = target in places or target not in self._transitions
        else:
            wrong = source not in self._transitions or target not in places
        if wrong:
            self._refuse_arc(source, target)
        weight = _count(weight, lambda: f"weight of arc {source!r} -> {target!r}", 1)
        key = (source, target)
        if key in self._arcs:
            raise DuplicateIdError(f"{source} -> {target}", "arc")
        if id is not None:
            _check_id(id, "arc")
            if id in self._arc_ids():
                raise DuplicateIdError(id, "arc")
        arc = Arc(source, target, weight, id, dict(meta) if meta else {})
        self._arcs[key] = arc
        if id is not None:
            self._arc_ids().add(id)
        self._changed()
        return arc

    def _refuse_arc(self, source: str, target: str) -> NoReturn:
        """The error for an arc whose ends are unknown (UnknownNodeError) or of one kind (InvalidArcError)."""
        kind = "place" if self._kind_of(source) else "transition"
        self._kind_of(target)
        raise InvalidArcError(f"arc {source!r} -> {target!r} joins two {kind}s; arcs join a place and a transition")

    def _arc_ids(self) -> set[str]:
        """The ids of the arcs that have one (built once, kept up to date by ``add_arc``)."""
        ids: set[str] | None = self.__dict__.get("_arc_id_set")
        if ids is None:
            ids = self.__dict__["_arc_id_set"] = {a.id for a in self._arcs.values() if a.id is not None}
        return ids

    def remove_arc(self, source: str, target: str) -> None:
        """Remove the arc ``source -> target``."""
        if self._arcs.pop((source, target), None) is None:
            raise UnknownNodeError(f"{source} -> {target}", "arc")
        self.__dict__.pop("_arc_id_set", None)
        self._changed()

    def remove_place(self, id: str) -> None:
        """Remove a place and its arcs."""
        self.place(id)
        del self._places[id]
        self._drop_arcs_of(id)

    def remove_transition(self, id: str) -> None:
        """Remove a transition and its arcs."""
        self.transition(id)
        del self._transitions[id]
        self._drop_arcs_of(id)

    def set_tokens(self, place_id: str, tokens: int) -> None:
        """Set the initial marking of one place."""
        place = self.place(place_id)
        tokens = _check_count(tokens, f"initial tokens of place {place_id!r}", 0)
        if place.capacity is not None and tokens > place.capacity:
            raise NetStructureError(
                f"place {place_id!r} holds {tokens} tokens over its capacity {place.capacity}"
            )
        self._places[place_id] = replace(place, tokens=tokens)
        self._changed()

    def set_initial_marking(self, marking: MarkingLike) -> None:
        """Replace the initial marking (a vector or ``{place_id: tokens}``)."""
        m = self.marking(marking)  # validates length, entries and capacities
        for place, tokens in zip(list(self._places.values()), m, strict=True):
            self._places[place.id] = replace(place, tokens=tokens)
        self._changed()

    def _drop_arcs_of(self, node_id: str) -> None:
        for key in [k for k in self._arcs if node_id in k]:
            del self._arcs[key]
        self.__dict__.pop("_arc_id_set", None)
        self._changed()

    def _refuse_duplicate(self, node_id: str) -> None:
        if node_id in self._places or node_id in self._transitions:
            raise DuplicateIdError(node_id)

    def _kind_of(self, node_id: str) -> bool:
        """True for a place, False for a transition; UnknownNodeError otherwise."""
        if node_id in self._places:
            return True
        if node_id in self._transitions:
            return False
        raise UnknownNodeError(node_id)

    def _changed(self) -> None:
        if self._cache:  # most adds while a net is built find it empty
            self._cache.clear()

    # ------------------------------------------------------------------ access
    @property
    def places(self) -> Mapping[str, Place]:
        """Places by id, in index order (read-only view)."""
        return _ReadOnly(self._places)

    @property
    def transitions(self) -> Mapping[str, Transition]:
        """Transitions by id, in index order (read-only view)."""
        return _ReadOnly(self._transitions)

    @property
    def arcs(self) -> list[Arc]:
        """All arcs, in insertion order."""
        return list(self._arcs.values())

    @property
    def place_ids(self) -> tuple[str, ...]:
        """Place ids in index order."""
        ids = self._cache.get("place_ids")
        if ids is None:
            ids = self._cache["place_ids"] = tuple(self._places)
        return ids

    @property
    def transition_ids(self) -> tuple[str, ...]:
        """Transition ids in index order."""
        ids = self._cache.get("transition_ids")
        if ids is None:
            ids = self._cache["transition_ids"] = tuple(self._transitions)
        return ids

    def place(self, id: str) -> Place:
        """The place with this id."""
        try:
            return self._places[id]
        except KeyError:
            raise UnknownNodeError(id, "place") from None

    def transition(self, id: str) -> Transition:
        """The transition with this id."""
        try:
            return self._transitions[id]
        except KeyError:
            raise UnknownNodeError(id, "transition") from None

    def arc(self, source: str, target: str) -> Arc:
        """The arc from ``source`` to ``target``."""
        try:
            return self._arcs[(source, target)]
        except KeyError:
            raise UnknownNodeError(f"{source} -> {target}", "arc") from None

    def has_arc(self, source: str, target: str) -> bool:
        """True when an arc joins ``source`` to ``target``."""
        return (source, target) in self._arcs

    def weight(self, source: str, target: str) -> int:
        """Weight of the arc ``source -> target``, 0 when there is none."""
        arc = self._arcs.get((source, target))
        return arc.weight if arc else 0

    def place_index(self, id: str) -> int:
        """Column of place ``id`` in markings and matrices."""
        index = self._indices("place_index", self.place_ids)
        try:
            return index[id]
        except KeyError:
            raise UnknownNodeError(id, "place") from None

    def transition_index(self, id: str) -> int:
        """Row of transition ``id`` in the matrices."""
        index = self._indices("transition_index", self.transition_ids)
        try:
            return index[id]
        except KeyError:
            raise UnknownNodeError(id, "transition") from None

    def _indices(self, key: str, ids: tuple[str, ...]) -> dict[str, int]:
        index = self._cache.get(key)
        if index is None:
            index = self._cache[key] = {x: i for i, x in enumerate(ids)}
        return index

    def __contains__(self, node_id: object) -> bool:
        return node_id in self._places or node_id in self._transitions

    def __len__(self) -> int:
        return len(self._places) + len(self._transitions)

    @property
    def n_places(self) -> int:
        return len(self._places)

    @property
    def n_transitions(self) -> int:
        return len(self._transitions)

    def is_place(self, node_id: str) -> bool:
        """True when ``node_id`` names a place."""
        return node_id in self._places

    def is_transition(self, node_id: str) -> bool:
        """True when ``node_id`` names a transition."""
        return node_id in self._transitions

    # ------------------------------------------------------------------ matrices
    @property
    def input_matrix(self) -> np.ndarray:
        """``I``: shape (n_transitions, n_places), ``I[t, p]`` = weight of arc p -> t."""
        return self._matrices()[0]

    @property
    def output_matrix(self) -> np.ndarray:
        """``O``: shape (n_transitions, n_places), ``O[t, p]`` = weight of arc t -> p."""
        return self._matrices()[1]

    @property
    def incidence_matrix(self) -> np.ndarray:
        """``C = O - I``: shape (n_transitions, n_places), the marking change of each transition."""
        c = self._cache.get("incidence")
        if c is None:
            i, o = self._matrices()
            c = self._cache["incidence"] = o - i
            c.setflags(write=False)
        return c

    def _matrices(self) -> tuple[np.ndarray, np.ndarray]:
        mats = self._cache.get("matrices")
        if mats is None:
            n_t, n_p = len(self._transitions), len(self._places)
            i = np.zeros((n_t, n_p), dtype=np.int64)
            o = np.zeros((n_t, n_p), dtype=np.int64)
            for (src, tgt), arc in self._arcs.items():
                if src in self._places:
                    i[self.transition_index(tgt), self.place_index(src)] = arc.weight
                else:
                    o[self.transition_index(src), self.place_index(tgt)] = arc.weight
            i.setflags(write=False)
            o.setflags(write=False)
            mats = self._cache["matrices"] = (i, o)
        return mats

    @property
    def capacities(self) -> tuple[int | None, ...]:
        """Capacity of each place in index order (None = unbounded)."""
        return tuple(p.capacity for p in self._places.values())

    # ------------------------------------------------------------------ structure
    def preset(self, node_id: str) -> dict[str, int]:
        """Input nodes of ``node_id`` with arc weights: ``{source_id: weight}``."""
        self._kind_of(node_id)
        return dict(self._adjacency()[0][node_id])

    def postset(self, node_id: str) -> dict[str, int]:
        """Output nodes of ``node_id`` with arc weights: ``{target_id: weight}``."""
        self._kind_of(node_id)
        return dict(self._adjacency()[1][node_id])

    def _adjacency(self) -> tuple[dict[str, dict[str, int]], dict[str, dict[str, int]]]:
        adj = self._cache.get("adjacency")
        if adj is None:
            pre: dict[str, dict[str, int]] = {n: {} for n in (*self._places, *self._transitions)}
            post: dict[str, dict[str, int]] = {n: {} for n in pre}
            for (src, tgt), arc in self._arcs.items():
                post[src][tgt] = arc.weight
                pre[tgt][src] = arc.weight
            adj = self._cache["adjacency"] = (pre, post)
        return adj

    # ------------------------------------------------------------------ markings
    @property
    def initial_marking(self) -> Marking:
        """The initial marking ``mu0`` from the places' tokens."""
        m = self._cache.get("initial_marking")
        if m is None:
            m = self._cache["initial_marking"] = Marking._trusted(
                tuple(p.tokens for p in self._places.values()), self.place_ids
            )
        return m

    def marking(self, value: MarkingLike | None = None) -> Marking:
        """A :class:`Marking` of this net from a vector, a ``{place_id: tokens}`` map, or None (= mu0)."""
        if value is None:
            return self.initial_marking
        marking = self._as_marking(value)
        caps = self.finite_capacities
        if caps is not None:
            for place_id, tokens, cap in zip(self.place_ids, marking.tokens, caps, strict=True):
                if cap is not None and tokens > cap:
                    raise InvalidMarkingError(
                        f"marking puts {tokens} tokens in place {place_id!r} over its capacity {cap}"
                    )
        return marking

    def _as_marking(self, value: MarkingLike) -> Marking:
        if isinstance(value, Marking):
            if len(value) != self.n_places:
                raise InvalidMarkingError(
                    f"marking has {len(value)} entries but the net has {self.n_places} places"
                )
            if value.place_ids == self.place_ids:
                return value
            return Marking._trusted(value.tokens, self.place_ids)
        if isinstance(value, Mapping):
            tokens = [0] * self.n_places
            for place_id, count in value.items():
                tokens[self.place_index(place_id)] = _checked_entry(count, place_id)
            return Marking._trusted(tuple(tokens), self.place_ids)
        if isinstance(value, np.ndarray):
            value = value.tolist()
        return Marking(value, self.place_ids)

    def firing_table(self) -> list[tuple[tuple[tuple[int, int], ...], tuple[tuple[int, int], ...]]]:
        """The firing rule as index data, one entry per transition in index order.

        Entry ``t`` is ``(inputs, changes)``: ``inputs`` lists ``(place_index, weight)``
        of every arc into ``t`` (the token-by-token enabling test), ``changes`` lists
        ``(place_index, delta)`` for each place whose marking firing ``t`` changes
        (``delta != 0``; a self-loop of equal weights changes nothing but still
        appears in ``inputs``). Explorers above the engine build on this table.
        Cached; do not modify.

        Examples
        --------
        >>> from petri_imitation.petrinet import thesis_example_net
        >>> thesis_example_net().firing_table()[2]
        (((2, 1), (3, 1)), ((2, -1), (3, -1), (4, 1)))
        """
        data = self._cache.get("firing")
        if data is None:
            pre, post = self._adjacency()
            pidx = self._indices("place_index", self.place_ids)
            data = []
            for t in self._transitions:
                inputs = tuple((pidx[p], w) for p, w in pre[t].items())
                delta: dict[int, int] = {}
                for p, w in pre[t].items():
                    delta[pidx[p]] = delta.get(pidx[p], 0) - w
                for p, w in post[t].items():
                    delta[pidx[p]] = delta.get(pidx[p], 0) + w
                data.append((inputs, tuple((i, d) for i, d in delta.items() if d)))
            self._cache["firing"] = data
        return data

    @property
    def finite_capacities(self) -> tuple[int | None, ...] | None:
        """The capacities when some place has one, else None (the common, fast case)."""
        if "bounded_capacities" not in self._cache:
            caps = self.capacities
            self._cache["bounded_capacities"] = caps if any(c is not None for c in caps) else None
        return self._cache["bounded_capacities"]

    def _capacity_violations(self, tokens: Sequence[int], t_index: int) -> dict[str, tuple[int, int]]:
        caps = self.capacities
        over: dict[str, tuple[int, int]] = {}
        for i, d in self.firing_table()[t_index][1]:
            cap = caps[i]
            if cap is not None and tokens[i] + d > cap:
                over[self.place_ids[i]] = (tokens[i] + d, cap)
        return over

    def is_enabled(self, marking: MarkingLike | None, transition: str) -> bool:
        """True when ``transition`` may fire in ``marking``.

        Every input place is checked token by token to hold at least its arc
        weight, and no capacity may be exceeded after firing. A self-loop with
        an empty place is therefore *not* enabled, although ``m - I + O`` is
        non-negative there (thesis 3.4.1).
        """
        m = self.marking(marking)
        t = self.transition_index(transition)
        return self._enabled_index(m.tokens, t)

    def _enabled_index(self, tokens: Sequence[int], t: int) -> bool:
        inputs, changes = self.firing_table()[t]
        for i, w in inputs:
            if tokens[i] < w:
                return False
        caps = self.finite_capacities
        if caps is not None:
            for i, d in changes:
                cap = caps[i]
                if cap is not None and tokens[i] + d > cap:
                    return False
        return True

    def enabled_transitions(self, marking: MarkingLike | None = None) -> list[str]:
        """Ids of the transitions enabled in ``marking`` (default mu0), in index order."""
        tokens = self.marking(marking).tokens
        ids = self.transition_ids
        return [ids[t] for t in range(len(ids)) if self._enabled_index(tokens, t)]

    def fire(self, marking: MarkingLike | None, transition: str) -> Marking:
        """The marking reached by firing ``transition`` in ``marking``.

        Raises
        ------
        NotEnabledError
            Naming the transition and each input place that lacks tokens.
        """
        m = self.marking(marking)
        t = self.transition_index(transition)
        tokens = m.tokens
        if not self._enabled_index(tokens, t):
            inputs, _ = self.firing_table()[t]
            missing = {
                self.place_ids[i]: (tokens[i], w) for i, w in inputs if tokens[i] < w
            }
            raise NotEnabledError(transition, missing, self._capacity_violations(tokens, t))
        new = list(tokens)
        for i, d in self.firing_table()[t][1]:
            new[i] += d
        return Marking._trusted(tuple(new), self.place_ids)

    def fire_sequence(
        self, marking: MarkingLike | None, sequence: Iterable[str]
    ) -> list[Marking]:
        """Fire ``sequence`` from ``marking``; returns every marking, the start included.

        Raises :class:`NotEnabledError` at the first transition that is not enabled.
        """
        markings = [self.marking(marking)]
        for transition in sequence:
            markings.append(self.fire(markings[-1], transition))
        return markings

    # ------------------------------------------------------------------ copying, equality
    def copy(self) -> PetriNet:
        """A deep copy: changing it leaves this net untouched."""
        other = PetriNet(self.name, id=self.id)
        other.meta = _copy.deepcopy(self.meta)
        other._places = {k: _copy.deepcopy(v) for k, v in self._places.items()}
        other._transitions = {k: _copy.deepcopy(v) for k, v in self._transitions.items()}
        other._arcs = {k: _copy.deepcopy(v) for k, v in self._arcs.items()}
        return other

    def __copy__(self) -> PetriNet:
        return self.copy()

    def __deepcopy__(self, memo: dict) -> PetriNet:
        return self.copy()

    def signature(self) -> tuple:
        """The structure as comparable data: node ids, arcs with weights, mu0, capacities.

        Names and metadata are left out; two nets with equal signatures have
        the same behaviour node for node.
        """
        return (
            frozenset((p.id, p.tokens, p.capacity) for p in self._places.values()),
            frozenset(self._transitions),
            frozenset((a.source, a.target, a.weight) for a in self._arcs.values()),
        )

    def structurally_equal(self, other: PetriNet) -> bool:
        """True when both nets have the same places, transitions, arcs, weights, mu0 and capacities.

        Order of insertion, names and metadata do not matter.
        """
        return self.signature() == other.signature()

    def __eq__(self, other: object) -> bool:
        """Structural equality plus equal ids, names and metadata of the net, its nodes and arcs."""
        if not isinstance(other, PetriNet):
            return NotImplemented
        if not self.structurally_equal(other):
            return False
        if (self.id, self.name, self.meta) != (other.id, other.name, other.meta):
            return False
        return (
            all(self._places[k] == other._places[k] for k in self._places)
            and all(self._transitions[k] == other._transitions[k] for k in self._transitions)
            and all(
                (a.id, a.meta) == (other._arcs[k].id, other._arcs[k].meta)
                for k, a in self._arcs.items()
            )
        )

    __hash__ = None  # type: ignore[assignment]  # mutable

    def __repr__(self) -> str:
        return (
            f"<PetriNet {self.id!r}: {self.n_places} places, "
            f"{self.n_transitions} transitions, {len(self._arcs)} arcs>"
        )


_V = TypeVar("_V")


class _ReadOnly(Mapping[str, _V]):
    """A read-only view of a dict."""

    __slots__ = ("_d",)

    def __init__(self, d: dict[str, _V]) -> None:
        self._d = d

    def __getitem__(self, key: str) -> _V:
        return self._d[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._d)

    def __len__(self) -> int:
        return len(self._d)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({list(self._d)})"
