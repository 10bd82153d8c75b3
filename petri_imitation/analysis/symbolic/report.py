"""The figures of ``analyze`` read off a symbolic reachable set (exact integers, witnesses by replay).

:func:`symbolic_figures` gives the keys of the explicit engine's report for a safe net:
state and edge counts, deadlocks with a witness path, bounds, quasi-liveness with a
witness per transition, reversibility and liveness by backward saturation, stable places.
A search past its own cap (witnesses, liveness, edges) leaves its figure None with a
``<key>_reason``; the run's time and memory limits are polled in every phase, and stop the
report as they stop the explicit engine (``complete`` false, ``stop_reason``, ``stopped_in``).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any, TypeVar

from . import _walk
from .saturation import Stopped, _Saturator
from .space import SymbolicStateSpace, _Limits, collector_paused

__all__ = ["symbolic_figures", "MAX_WITNESS_TRANSITIONS", "EXACT_EDGE_WORK", "FIGURE_KEYS"]

T = TypeVar("T")

#: Transitions up to which the report lists a firing witness for each live one.
MAX_WITNESS_TRANSITIONS = 200

#: Seconds the search for witness paths (deadlock, transitions) may take at most.
WITNESS_SECONDS = 10.0

#: Seconds the backward fixpoints of liveness and reversibility may take at most.
LIVENESS_SECONDS = 5.0

#: Node visits (transitions x diagram nodes) the exact edge count may take past 2**53 states or 1,000 variables.
EXACT_EDGE_WORK = 2_000_000

#: Seconds the exact edge count by Python folds may take (Philosophers-PT-000100 on a 2,587-node diagram:
#: 500 folds, 34 s on a loaded machine).
EDGE_SECONDS = 2.0


class _Phases:
    """The phases of the diagram analyses under the run's time and memory limits.

    Each phase polls the limits as it goes (``poll``); the first one a limit stops ends the
    analyses there (:class:`Stopped`). ``inject(phase)`` (tests) names a limit for a phase.
    """

    def __init__(self, deadline: float | None, max_bytes: int | None, clock: Any,
                 inject: Callable[[str], str | None] | None) -> None:
        left = None if deadline is None else max(0.0, deadline - time.perf_counter())
        self.limits = _Limits(left, max_bytes)
        self.clock = clock
        self.inject = inject
        self.phase = ""

    def poll(self) -> str | None:
        """The limit that stops the current phase, or None."""
        if self.inject is not None:
            reason = self.inject(self.phase)
            if reason is not None:
                return reason
        return self.limits.exceeded()

    def run(self, name: str, work: Callable[[], T]) -> T:
        """``work()`` as the phase ``name``, after a poll; CUDD out of memory is ``"max_memory"``."""
        self.phase = name
        _walk.stop_if(self.poll())
        try:
            out = work()
        except MemoryError as error:
            raise Stopped("max_memory") from error
        except RuntimeError as error:  # dd's wrapper of a CUDD failure under the memory limit
            if "memory" not in str(error).lower():
                raise
            raise Stopped("max_memory") from error
        if self.clock is not None:
            self.clock.done(name)
        return out

    def capped(self, seconds: float) -> tuple[Callable[[], str | None], list[str]]:
        """A poll for a search of its own time cap (``seconds``): it names the run's limit (kept in the list
        returned, so that the caller stops the analyses) before the cap."""
        own = _Limits(seconds, None)
        tripped: list[str] = []

        def poll() -> str | None:
            reason = self.poll()
            if reason is not None:
                tripped.append(reason)
                return reason
            return own.exceeded()

        return poll, tripped


def _edges(space: SymbolicStateSpace, enabled: list[Any], poll: Callable[[], str | None]) -> int | None:
    """Reachable (marking, transition) pairs, exactly: CUDD's double below 2**53, else Python folds."""
    bdd, n = space.bdd, space.encoding.n_vars
    reach = space.reachable
    terms = [e for e in enabled if e != bdd.false]
    if space.n_states < 2**53 and n <= 1000:  # CUDD's count is a double: exact below 2**53, and 2**n must not overflow
        total = 0
        for k, e in enumerate(terms):
            if k % 64 == 0:
                _walk.stop_if(poll())
            total += int(bdd.count(reach & e, n))
        return total
    if len(enabled) * reach.dag_size > EXACT_EDGE_WORK:
        return None
    start = time.perf_counter()
    total = 0
    for done, e in enumerate(terms, 1):
        total += space.count(reach & e, poll)
        spent = time.perf_counter() - start
        if spent / done * len(terms) > EDGE_SECONDS:  # the folds so far, extrapolated, say it would not finish
            return None
    return total


def _enabled(space: SymbolicStateSpace, poll: Callable[[], str | None]) -> list[Any]:
    """The markings that enable each transition (by index)."""
    enc = space.encoding
    out = []
    for k, event in enumerate(enc.events):
        if k % 256 == 0:
            _walk.stop_if(poll())
        out.append(enc.enabled(event))
    return out


def _stable(space: SymbolicStateSpace, poll: Callable[[], str | None]) -> dict[str, int]:
    """Places with the same count in every reachable marking, with that count (one pass over the diagram):
    those whose every bit takes one value only."""
    enc = space.encoding
    by_level = _walk.level_values(space.bdd, space.reachable, enc.n_vars, poll)
    out = {}
    for i, pid in enumerate(space.net.place_ids):
        values = [by_level[enc.level[v]] for v in enc.place_vars[i]]
        if all(len(v) == 1 for v in values):
            out[pid] = sum(int(next(iter(v))) << k for k, v in enumerate(values))
    return out


def _bounds(space: SymbolicStateSpace, stable: dict[str, int],
            poll: Callable[[], str | None]) -> tuple[dict[str, int], int]:
    """The most tokens each place holds in a reachable marking, and the most in a marking (weighted folds)."""
    enc, bdd, reach = space.encoding, space.bdd, space.reachable
    if max(enc.bounds, default=0) <= 1:  # one variable a place
        bounds = {pid: (0 if stable.get(pid) == 0 else 1) for pid in space.net.place_ids}
        return bounds, _walk.max_true(bdd, reach, enc.n_vars, poll) or 0
    every = [0] * enc.n_vars
    bounds = {}
    for i, pid in enumerate(space.net.place_ids):
        if pid in stable:
            bounds[pid] = stable[pid]
        else:
            _walk.stop_if(poll())
            weights = [0] * enc.n_vars
            for k, v in enumerate(enc.place_vars[i]):
                weights[enc.level[v]] = 1 << k
            bounds[pid] = _walk.max_weight(bdd, reach, weights, poll) or 0
        for k, v in enumerate(enc.place_vars[i]):
            every[enc.level[v]] = 1 << k
    return bounds, _walk.max_weight(bdd, reach, every, poll) or 0


def _liveness(space: SymbolicStateSpace, enabled: list[Any], dead_found: bool, dead_transitions: list[str],
              phases: _Phases) -> tuple[bool | None, bool | None, str | None]:
    """(live, reversible, reason when one is None) by backward saturation within the reachable set.

    Each backward fixpoint is constrained to the reachable markings (it never builds the
    markings that reach a set from outside them). A reversible net (the start reachable
    from every reachable marking) is live exactly when it is quasi-live: from any marking
    the start comes back, and from there each transition fires; only a net that is not
    reversible takes one fixpoint per transition. Past :data:`LIVENESS_SECONDS` the two
    figures are None with a reason; the run's own limits stop the analyses (:class:`Stopped`).
    """
    reach = space.reachable
    poll, tripped = phases.capped(LIVENESS_SECONDS)
    sat = _Saturator(space.encoding, False, poll, backward=True)
    live: bool | None = False if (space.net.n_transitions and (dead_found or dead_transitions)) else None
    reversible: bool | None = None
    reason = None
    try:
        start = space.encoding.marking_cube(space.net.initial_marking.tokens)
        # a dead marking other than the start never returns to it
        reversible = False if dead_found and space.n_states > 1 else sat.run(start, within=reach) == reach
        if live is None and reversible:
            live = True
        if live is None:
            live = all(sat.run(e & reach, within=reach) == reach for e in enabled)
    except Stopped:
        if tripped:
            raise Stopped(tripped[0]) from None
        reason = "the time limit stopped the backward fixpoints of liveness and reversibility"
    return live, reversible, reason


#: The keys of :func:`symbolic_figures`, each None until its phase has computed it.
FIGURE_KEYS = ("states", "edges", "states_found", "edges_found", "safe", "max_tokens_in_place",
               "max_tokens_in_marking", "deadlock_reachable", "dead_markings", "deadlock_witness", "quasi_live",
               "dead_transitions", "live", "non_live_transitions", "reversible", "home_markings",
               "stable_marking", "stable_places", "place_bounds", "bdd_nodes")


def symbolic_figures(space: SymbolicStateSpace, *, deadline: float | None = None, max_bytes: int | None = None,
                     clock: Any = None, inject: Callable[[str], str | None] | None = None) -> dict:
    """The report keys of a complete safe state space (``space.complete``), within ``deadline`` and ``max_bytes``.

    The analyses run in phases (``count``, ``enabled``, ``dead markings``, ``witnesses``,
    ``stable places``, ``bounds``, ``liveness``, ``edges``), each timed on ``clock`` (a
    stage clock of :func:`~petri_imitation.analysis.properties.analysis_report`) and each
    polling the limits. When one stops a phase, the figures are those of the explicit
    engine stopped by that limit: ``complete`` false, ``stop_reason`` ``"max_seconds"``
    or ``"max_memory"``, ``stopped_in`` the phase, the figures of the phases before it kept
    and every later one None. ``inject(phase)`` names a limit for a phase (tests).
    """
    phases = _Phases(deadline, max_bytes, clock, inject)
    figures: dict[str, Any] = {**dict.fromkeys(FIGURE_KEYS), "complete": True, "stop_reason": None,
                               "bounded": True}
    try:
        with collector_paused():
            _phased_figures(space, phases, figures)
    except Stopped as stopped:
        if clock is not None:
            clock.done(phases.phase, stopped=True)
        figures.update(complete=False, stop_reason=stopped.reason, stopped_in=phases.phase)
    return figures


def _phased_figures(space: SymbolicStateSpace, phases: _Phases, figures: dict[str, Any]) -> None:
    """Fill ``figures`` phase by phase (see :func:`symbolic_figures`)."""
    bdd, net = space.bdd, space.net
    poll = phases.poll
    reach = space.reachable

    def count() -> None:
        figures.update(states=space.count_states(poll), bdd_nodes=reach.dag_size)
        figures["states_found"] = figures["states"]

    phases.run("count", count)
    enabled = phases.run("enabled", lambda: _enabled(space, poll))

    def dead_markings_phase() -> Any:
        from .saturation import dead_markings

        dead = dead_markings(space.encoding, reach, poll)
        found = dead != bdd.false
        figures.update(deadlock_reachable=found, dead_markings=space.count(dead, poll) if found else 0)
        return dead

    dead = phases.run("dead markings", dead_markings_phase)
    deadlock = figures["deadlock_reachable"]
    dead_transitions = [t for i, t in enumerate(net.transition_ids) if i not in space.fired]
    figures.update(quasi_live=not dead_transitions, dead_transitions=dead_transitions)
    phases.run("witnesses", lambda: _witnesses(space, phases, figures, dead, enabled, dead_transitions))
    stable = phases.run("stable places", lambda: _stable(space, poll))
    figures.update(stable_marking=bool(stable), stable_places=stable)
    bounds, most = phases.run("bounds", lambda: _bounds(space, stable, poll))
    figures.update(safe=max(bounds.values(), default=0) <= 1, max_tokens_in_place=max(bounds.values(), default=0),
                   max_tokens_in_marking=most, place_bounds=bounds)
    live, reversible, live_reason = phases.run(
        "liveness", lambda: _liveness(space, enabled, deadlock, dead_transitions, phases))
    figures.update(live=live, reversible=reversible)
    if live_reason:
        figures["live_reason"] = live_reason
    edges = phases.run("edges", lambda: _edges(space, enabled, poll))
    figures.update(edges=edges, edges_found=edges)
    if edges is None:
        figures["edges_reason"] = (f"the exact edge count (past 2**53 states or 1,000 variables) would visit "
                                   f"more than {EXACT_EDGE_WORK:,} diagram nodes or take more than "
                                   f"{EDGE_SECONDS:g} s")


def _witnesses(space: SymbolicStateSpace, phases: _Phases, figures: dict[str, Any], dead: Any,
               enabled: list[Any], dead_transitions: list[str]) -> None:
    """The deadlock witness and, on nets of at most :data:`MAX_WITNESS_TRANSITIONS`, a witness per live
    transition, searched for :data:`WITNESS_SECONDS` at most."""
    net = space.net
    deadlock = figures["deadlock_reachable"]
    targets: dict[str, Any] = {"deadlock": dead} if deadlock else {}
    if net.n_transitions <= MAX_WITNESS_TRANSITIONS:
        targets.update({f"t:{t}": enabled[i] for i, t in enumerate(net.transition_ids) if t not in dead_transitions})
    poll, tripped = phases.capped(WITNESS_SECONDS)
    paths = space.paths_to(targets, poll=poll) if targets else {}
    if tripped:
        raise Stopped(tripped[0])
    if deadlock:
        figures["deadlock_witness"] = paths.get("deadlock")
        if figures["deadlock_witness"] is None:
            figures["deadlock_witness_reason"] = (f"the witness search stopped at its time limit "
                                                  f"({WITNESS_SECONDS:g} s at most)")
    if net.n_transitions <= MAX_WITNESS_TRANSITIONS:
        witnesses: dict[str, list[str] | None] = {}
        for t in net.transition_ids:
            if t not in dead_transitions:
                path = paths.get(f"t:{t}")
                witnesses[t] = None if path is None else [*path, t]
        figures["transition_witnesses"] = witnesses
