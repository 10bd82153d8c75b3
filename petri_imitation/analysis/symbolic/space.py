"""The reachable set of a safe net as a binary decision diagram (CUDD through ``dd``).

:func:`symbolic_state_space` computes the reachable markings by saturation
(:mod:`.saturation`) on a FORCE order (:mod:`.order`); the count is exact (Python
integers). :meth:`SymbolicStateSpace.paths_to` finds firing sequences to given sets by
chained rounds from the start (each applies every transition in turn to the set grown
so far), stopped as soon as every target is hit, and traced back (:mod:`.witness`).
"""

from __future__ import annotations

import gc
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Union

from ...petrinet.net import PetriNet
from . import _walk
from .encoding import SafeEncoding, Stopped, UnsafeFiring
from .order import force_order

if TYPE_CHECKING:
    from .bounded import BoundedEncoding

#: Either encoding: one variable per place of a safe net, or each place's bits within its bound.
Encoding = Union[SafeEncoding, "BoundedEncoding"]

__all__ = ["SymbolicStateSpace", "symbolic_state_space", "UnsafeWitness", "new_manager", "process_memory",
           "SymbolicExplorer", "collector_paused"]


@contextmanager
def collector_paused() -> Iterator[None]:
    """Python's cyclic garbage collector off inside (restored after).

    A full collection walks every Python object of the process: 0.5-0.8 s at a time on a
    net of 20,000 places under load, between two polls of a time limit, so that a 10 s
    limit ended past 10 s. The diagrams are CUDD's and freed by reference counts; the
    saturation, the folds and the labels make no reference cycles of their own. On the way
    out the objects made inside are moved to the oldest generation (``freeze`` then
    ``unfreeze``, no scan): else the first young collection after would walk them all at
    once (0.2-0.4 s on that net), right after a stopped engine returns.
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        gc.freeze()
        gc.unfreeze()
        if enabled:
            gc.enable()


def _cudd() -> Any:
    """The module ``dd.cudd``, imported without ``networkx``.

    ``dd`` imports ``networkx`` (0.3 s, a third of a small net's whole report) only to
    export diagrams as graphs, which this package never does; when ``networkx`` is not
    loaded yet, it is hidden while ``dd`` loads (``dd`` then keeps its graph export
    disabled) and importable again afterwards.
    """
    import sys

    if "dd.cudd" in sys.modules:
        return sys.modules["dd.cudd"]
    hide = "networkx" not in sys.modules
    if hide:
        sys.modules["networkx"] = None  # type: ignore[assignment]  # an import of it raises ImportError
    try:
        import dd.cudd
    finally:
        if hide and sys.modules.get("networkx", 0) is None:
            del sys.modules["networkx"]
    return dd.cudd


def new_manager(max_bytes: int | None = None) -> Any:
    """A CUDD manager without dynamic reordering (the static order is chosen for the net)."""
    bdd = _cudd().BDD(memory_estimate=min(max_bytes or 2**30, 2**30))
    bdd.configure(reordering=False)
    if max_bytes is not None:
        bdd.configure(max_memory=int(max_bytes))
    return bdd


def process_memory() -> int:
    """Resident bytes of this process now (``/proc/self/statm``; 0 where it is missing)."""
    try:
        with open("/proc/self/statm", "rb") as f:
            pages = int(f.read().split()[1])
    except (OSError, ValueError, IndexError):
        return 0
    import os

    return pages * os.sysconf("SC_PAGE_SIZE")


@dataclass(frozen=True)
class UnsafeWitness:
    """A firing sequence from the start whose last transition puts a second token in ``place``."""

    path: list[str]
    place: str


@dataclass
class SymbolicStateSpace:
    """The reachable markings of a safe net as a diagram, with what is needed to replay paths.

    ``reachable`` is the set found (all of it when ``complete``; the start alone when a
    limit stopped the saturation). ``stop_reason`` is None, ``"max_seconds"``,
    ``"max_memory"`` or ``"not_safe"`` (then ``unsafe`` holds a witness, or None when
    its search was stopped). ``peak_bytes`` is the process's largest resident size seen;
    ``fired`` the indices of the transitions that fired during the fixpoint (on a
    complete space: exactly those enabled in some reachable marking).
    """

    net: PetriNet
    encoding: Encoding
    reachable: Any
    complete: bool
    stop_reason: str | None
    check_safe: bool
    seconds: float
    unsafe: UnsafeWitness | None = None
    peak_bytes: int = 0
    fired: frozenset[int] = frozenset()
    _count: int | None = field(default=None, repr=False)

    @property
    def bdd(self) -> Any:
        """The CUDD manager holding the diagrams."""
        return self.encoding.bdd

    @property
    def n_states(self) -> int:
        """The exact number of markings in ``reachable``."""
        if self._count is None:
            self._count = _walk.exact_count(self.bdd, self.reachable, self.encoding.n_vars)
        return self._count

    def count_states(self, poll: Callable[[], str | None] | None = None) -> int:
        """:attr:`n_states`, the fold polling ``poll`` (:class:`Stopped` when it names a limit)."""
        if self._count is None:
            self._count = _walk.exact_count(self.bdd, self.reachable, self.encoding.n_vars, poll)
        return self._count

    def count(self, subset: Any, poll: Callable[[], str | None] | None = None) -> int:
        """The exact number of markings in a diagram ``subset`` over the same variables."""
        return _walk.exact_count(self.bdd, subset, self.encoding.n_vars, poll)

    def contains(self, tokens: Sequence[int]) -> bool:
        """Whether the marking ``tokens`` (by place index) is in ``reachable``."""
        return _walk.contains(self.bdd, self.reachable, self.encoding.values_of(tuple(tokens)), self.encoding.var_index)

    def pick(self, subset: Any) -> tuple[int, ...] | None:
        """One marking of ``subset`` (places set by no constraint are empty), or None."""
        values = _walk.pick_assignment(self.bdd, subset, self.encoding.var_index, self.encoding.n_vars)
        return None if values is None else self.encoding.tokens_of(values)

    def markings(self, limit: int = 1_000_000) -> list[tuple[int, ...]]:
        """Every reachable marking, sorted (at most ``limit``; ValueError past it). For tests and small nets."""
        if self.n_states > limit:
            raise ValueError(f"{self.n_states} markings, more than the limit {limit}")
        names = self.encoding.var_names
        out = []
        for assignment in self.bdd.pick_iter(self.reachable, care_vars=set(names)):
            out.append(self.encoding.tokens_of([bool(assignment[name]) for name in names]))
        return sorted(out)

    def paths_to(self, targets: dict[str, Any], *, max_seconds: float | None = None,
                 poll: Callable[[], str | None] | None = None) -> dict[str, list[str] | None]:
        """A firing sequence from the start to some marking of each target set.

        None for a target no marking of ``reachable`` is in, or that the search did not
        reach within ``max_seconds`` or before ``poll()`` named a limit.
        """
        limits = _Limits(max_seconds, None)

        def stop() -> str | None:
            return limits.exceeded() or (poll() if poll is not None else None)

        return _replay_paths(self, {k: v & self.reachable for k, v in targets.items()}, stop)


def _chain_order(encoding: Encoding) -> list[Any]:
    """Transitions in the order the rounds apply them: deepest bottom level first, then by top level."""
    return sorted(encoding.events, key=lambda e: (-e.bottom, -e.top, e.index))


#: Seconds between two reads of the resident size by :class:`_Limits` (a read opens ``/proc``: 0.5 ms under load).
MEMORY_POLL_SECONDS = 0.02


class _Limits:
    """Time and memory limits polled between images."""

    def __init__(self, max_seconds: float | None, max_bytes: int | None) -> None:
        self.start = time.perf_counter()
        self.deadline = None if max_seconds is None else self.start + max_seconds
        self.max_bytes = max_bytes
        self.peak = process_memory()
        self._next_memory = self.start + MEMORY_POLL_SECONDS

    def exceeded(self) -> str | None:
        """``"max_seconds"``, ``"max_memory"`` or None (the resident size read every :data:`MEMORY_POLL_SECONDS`)."""
        now = time.perf_counter()
        if self.deadline is not None and now > self.deadline:
            return "max_seconds"
        if now >= self._next_memory:
            self._next_memory = now + MEMORY_POLL_SECONDS
            self.peak = max(self.peak, process_memory())
        if self.max_bytes is not None and self.peak > self.max_bytes:
            return "max_memory"
        return None


class SymbolicExplorer:
    """Saturation of one net that can be stopped by a limit and resumed where it stopped.

    The saturated sub-diagrams are kept between calls of :meth:`explore`, so a second call
    redoes only what the first left unfinished.
    """

    def __init__(self, net: PetriNet, *, max_bytes: int | None = None, proven_safe: bool = False,
                 order: list[int] | None = None, bdd: Any = None, bounds: Sequence[int] | None = None,
                 max_seconds: float | None = None) -> None:
        """``max_seconds``: the time the encoding's build may take (seconds on 20,000 transitions); past it
        the build is left to :meth:`explore`, which answers ``"max_seconds"`` when its own limit stops it too."""
        self.net = net
        self.max_bytes = max_bytes
        self._manager = bdd if bdd is not None else new_manager(max_bytes)
        self._order = order
        self._bounds = list(bounds) if bounds is not None and max(bounds, default=0) > 1 else None
        if self._bounds is None and any(v > 1 for v in net.initial_marking.tokens):
            raise ValueError(f"net {net.id!r} starts with more than one token in a place: not a safe net "
                             f"(give its proven place bounds for the binary encoding)")
        # proven bounds: the binary encoding, no check
        self.check = self._bounds is None and not (proven_safe or bounds is not None)
        self._encoding: Encoding | None = None
        self.seconds = 0.0
        self.peak = 0
        limits = _Limits(max_seconds, max_bytes)
        with collector_paused():
            self.build_stop = self._build(limits)
        self.seconds += time.perf_counter() - limits.start

    @property
    def encoding(self) -> Encoding:
        """The net's encoding (ValueError while a limit has kept it from being built)."""
        if self._encoding is None:
            raise ValueError(f"the encoding of {self.net.id!r} is not built: {self.build_stop}")
        return self._encoding

    def _build(self, limits: _Limits) -> str | None:
        """Build the encoding and the saturator within ``limits``; the limit that stopped it, or None."""
        from .saturation import _Saturator

        order = self._order or force_order(self.net)
        try:
            if self._bounds is not None:
                from .bounded import BoundedEncoding

                encoding: Encoding = BoundedEncoding(self.net, self._manager, order, self._bounds, limits.exceeded)
            else:
                encoding = SafeEncoding(self.net, self._manager, order, limits.exceeded)
        except Stopped as stopped:
            return stopped.reason
        self._encoding = encoding
        self.start = encoding.marking_cube(self.net.initial_marking.tokens)
        self._limits = _Limits(None, self.max_bytes)
        self._saturator = _Saturator(encoding, self.check, lambda: self._limits.exceeded())
        return None

    def explore(self, max_seconds: float | None = None) -> SymbolicStateSpace:
        """Saturate for at most ``max_seconds`` more; the state space, complete or stopped.

        An encoding the constructor's limit left unbuilt is built first, within this limit; when
        it stops there too, the space has no encoding (``encoding`` and ``reachable`` None:
        only ``complete``, ``stop_reason``, ``seconds`` and ``peak_bytes`` are read).
        """
        with collector_paused():
            return self._explore(max_seconds)

    def _explore(self, max_seconds: float | None) -> SymbolicStateSpace:
        self._limits = limits = _Limits(max_seconds, self.max_bytes)
        if self._encoding is None:
            self.build_stop = self._build(limits)
            if self._encoding is None:
                self.seconds += time.perf_counter() - limits.start
                self.peak = max(self.peak, limits.peak, process_memory())
                unbuilt: Any = None
                return SymbolicStateSpace(self.net, unbuilt, None, False, self.build_stop, self.check,
                                          self.seconds, None, self.peak)
            self._limits = limits
        stop: str | None = None
        unsafe: UnsafeWitness | None = None
        reach = self.start
        try:
            reach = self._saturator.run(self.start)
        except Stopped as stopped:
            stop = stopped.reason
        except UnsafeFiring as over:
            stop = "not_safe"
            unsafe = _unsafe_witness(self.encoding, over, limits)
        except (MemoryError, RuntimeError) as error:  # CUDD out of memory under the process limit
            if "memory" not in str(error).lower() and not isinstance(error, MemoryError):
                raise
            stop = "max_memory"
        self.seconds += time.perf_counter() - limits.start
        self.peak = max(self.peak, limits.peak, process_memory())
        return SymbolicStateSpace(self.net, self.encoding, reach, stop is None, stop, self.check,
                                  self.seconds, unsafe, self.peak, fired=frozenset(self._saturator.fired))


def symbolic_state_space(net: PetriNet, *, max_seconds: float | None = None, max_bytes: int | None = None,
                         proven_safe: bool = False, order: list[int] | None = None,
                         bdd: Any = None, bounds: Sequence[int] | None = None) -> SymbolicStateSpace:
    """The reachable markings of ``net`` read as a safe net, by saturation on a FORCE order.

    ``bounds``: proven place bounds (every reachable marking within them); past 1 token the
    places are binary-encoded within them (:mod:`.bounded`), and no safeness is checked.

    ``proven_safe`` skips the overflow check (give it only when every place bound <= 1
    is proven). A net that turns out unsafe stops with ``stop_reason="not_safe"`` and a
    witness; the time and memory limits (resident bytes of the process) stop it with
    ``"max_seconds"`` / ``"max_memory"``. Raises ValueError when the start is not 0/1.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> symbolic_state_space(thesis_example_net()).n_states
    5
    """
    explorer = SymbolicExplorer(net, max_bytes=max_bytes, proven_safe=proven_safe, order=order, bdd=bdd,
                                bounds=bounds)
    return explorer.explore(max_seconds)


def _unsafe_witness(encoding: Encoding, over: UnsafeFiring, limits: _Limits) -> UnsafeWitness | None:
    """The path to a marking that enables the overflowing transition, then that transition (None past the limits)."""
    assert isinstance(encoding, SafeEncoding)  # only the safe encoding checks safeness
    start = encoding.marking_cube(encoding.net.initial_marking.tokens)
    space = SymbolicStateSpace(encoding.net, encoding, start, False, "not_safe", True, 0.0)
    event = encoding.events[over.transition]
    path = _replay_paths(space, {"over": encoding.cube(over.literals)}, limits.exceeded).get("over")
    if path is None:
        return None
    marking = path_marking(space, path)
    changes = encoding.net.firing_table()[over.transition][1]
    place = next((encoding.net.place_ids[i] for i, d in changes if marking[i] + d >= 2),
                 encoding.net.place_ids[changes[0][0]] if changes else encoding.net.place_ids[0])
    return UnsafeWitness([*path, event.name], place)


def path_marking(space: SymbolicStateSpace, path: list[str]) -> tuple[int, ...]:
    """The marking reached by firing ``path`` from the start (by the net's firing rule)."""
    return space.net.fire_sequence(None, path)[-1].tokens if path else space.net.initial_marking.tokens


def _replay_paths(space: SymbolicStateSpace, targets: dict[str, Any],
                  poll: Callable[[], str | None] | None = None) -> dict[str, list[str] | None]:
    """Chained rounds from the start until every target is hit, then each is traced back to the start."""
    from .witness import chain_until, trace_back

    chain = _chain_order(space.encoding)
    rounds, last = chain_until(space, targets, chain, poll or (lambda: None))
    return trace_back(space, rounds, targets, chain, last)
