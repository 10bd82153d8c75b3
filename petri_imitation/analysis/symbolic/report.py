"""The figures of ``analyze`` read off a symbolic reachable set (exact integers, witnesses by replay).

:func:`symbolic_figures` gives the keys of the explicit engine's report for a safe net:
state and edge counts, deadlocks with a witness path, bounds, quasi-liveness with a
witness per transition, reversibility and liveness by backward saturation, stable places.
A figure the time left does not allow is None with a ``<key>_reason``.
"""

from __future__ import annotations

import time
from typing import Any

from . import _walk
from .saturation import Stopped, _Saturator
from .space import SymbolicStateSpace, _Limits

__all__ = ["symbolic_figures", "MAX_WITNESS_TRANSITIONS", "EXACT_EDGE_WORK"]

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


def _edges(space: SymbolicStateSpace, enabled: list[Any]) -> int | None:
    """Reachable (marking, transition) pairs, exactly: CUDD's double below 2**53, else Python folds."""
    bdd, n = space.bdd, space.encoding.n_vars
    reach = space.reachable
    if space.n_states < 2**53 and n <= 1000:  # CUDD's count is a double: exact below 2**53, and 2**n must not overflow
        return sum(int(bdd.count(reach & e, n)) for e in enabled if e != bdd.false)
    if len(enabled) * reach.dag_size > EXACT_EDGE_WORK:
        return None
    start = time.perf_counter()
    terms = [e for e in enabled if e != bdd.false]
    total = 0
    for done, e in enumerate(terms, 1):
        total += space.count(reach & e)
        spent = time.perf_counter() - start
        if spent / done * len(terms) > EDGE_SECONDS:  # the folds so far, extrapolated, say it would not finish
            return None
    return total


def _dead_set(space: SymbolicStateSpace, enabled: list[Any]) -> Any:
    """The reachable markings that enable no transition, removed level by level
    (:func:`~petri_imitation.analysis.symbolic.saturation.dead_markings`; the union of the
    enabling cubes first can be far larger than the set: a DNF over places far apart)."""
    from .saturation import dead_markings

    return dead_markings(space.encoding, space.reachable, lambda: None)


def _stable(space: SymbolicStateSpace) -> dict[str, int]:
    """Places with the same count in every reachable marking, with that count (one pass over the diagram):
    those whose every bit takes one value only."""
    enc = space.encoding
    by_level = _walk.level_values(space.bdd, space.reachable, enc.n_vars)
    out = {}
    for i, pid in enumerate(space.net.place_ids):
        values = [by_level[enc.level[v]] for v in enc.place_vars[i]]
        if all(len(v) == 1 for v in values):
            out[pid] = sum(int(next(iter(v))) << k for k, v in enumerate(values))
    return out


def _bounds(space: SymbolicStateSpace, stable: dict[str, int]) -> tuple[dict[str, int], int]:
    """The most tokens each place holds in a reachable marking, and the most in a marking (weighted folds)."""
    enc, bdd, reach = space.encoding, space.bdd, space.reachable
    if max(enc.bounds, default=0) <= 1:  # one variable a place
        bounds = {pid: (0 if stable.get(pid) == 0 else 1) for pid in space.net.place_ids}
        return bounds, _walk.max_true(bdd, reach, enc.n_vars) or 0
    every = [0] * enc.n_vars
    bounds = {}
    for i, pid in enumerate(space.net.place_ids):
        if pid in stable:
            bounds[pid] = stable[pid]
        else:
            weights = [0] * enc.n_vars
            for k, v in enumerate(enc.place_vars[i]):
                weights[enc.level[v]] = 1 << k
            bounds[pid] = _walk.max_weight(bdd, reach, weights) or 0
        for k, v in enumerate(enc.place_vars[i]):
            every[enc.level[v]] = 1 << k
    return bounds, _walk.max_weight(bdd, reach, every) or 0


def _backward(space: SymbolicStateSpace, limits: _Limits) -> _Saturator:
    return _Saturator(space.encoding, False, limits.exceeded, backward=True)


def _liveness(space: SymbolicStateSpace, enabled: list[Any], dead_found: bool, dead_transitions: list[str],
              deadline: float | None) -> tuple[bool | None, bool | None, str | None]:
    """(live, reversible, reason when one is None) by backward saturation within the reachable set.

    Each backward fixpoint is constrained to the reachable markings (it never builds the
    markings that reach a set from outside them). A reversible net (the start reachable
    from every reachable marking) is live exactly when it is quasi-live: from any marking
    the start comes back, and from there each transition fires; only a net that is not
    reversible takes one fixpoint per transition.
    """
    reach = space.reachable
    left = LIVENESS_SECONDS if deadline is None else max(0.0, min(LIVENESS_SECONDS, deadline - time.perf_counter()))
    limits = _Limits(left, None)
    sat = _backward(space, limits)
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
        reason = "the time limit stopped the backward fixpoints of liveness and reversibility"
    return live, reversible, reason


def symbolic_figures(space: SymbolicStateSpace, *, deadline: float | None = None) -> dict:
    """The report keys of a complete safe state space (``space.complete``), within ``deadline``."""
    bdd, enc, net = space.bdd, space.encoding, space.net
    enabled = [enc.enabled(e) for e in enc.events]
    reach = space.reachable
    dead = _dead_set(space, enabled)
    deadlock = dead != bdd.false
    dead_transitions = [t for i, t in enumerate(net.transition_ids) if i not in space.fired]
    remaining = WITNESS_SECONDS if deadline is None else max(0.0, min(WITNESS_SECONDS,
                                                                      deadline - time.perf_counter()))
    targets: dict[str, Any] = {"deadlock": dead} if deadlock else {}
    if net.n_transitions <= MAX_WITNESS_TRANSITIONS:
        targets.update({f"t:{t}": enabled[i] for i, t in enumerate(net.transition_ids) if t not in dead_transitions})
    paths = space.paths_to(targets, max_seconds=remaining) if targets else {}
    stable = _stable(space)
    bounds, most = _bounds(space, stable)
    live, reversible, live_reason = _liveness(space, enabled, deadlock, dead_transitions, deadline)
    edges = _edges(space, enabled)
    figures: dict[str, Any] = {
        "states": space.n_states, "edges": edges, "complete": True, "stop_reason": None,
        "states_found": space.n_states, "edges_found": edges, "bounded": True,
        "safe": max(bounds.values(), default=0) <= 1,
        "max_tokens_in_place": max(bounds.values(), default=0), "max_tokens_in_marking": most,
        "deadlock_reachable": deadlock, "dead_markings": space.count(dead) if deadlock else 0,
        "deadlock_witness": paths.get("deadlock") if deadlock else None,
        "quasi_live": not dead_transitions, "dead_transitions": dead_transitions,
        "live": live, "non_live_transitions": None, "reversible": reversible, "home_markings": None,
        "stable_marking": bool(stable), "stable_places": stable, "place_bounds": bounds,
        "bdd_nodes": reach.dag_size,
    }
    if edges is None:
        figures["edges_reason"] = (f"the exact edge count (past 2**53 states or 1,000 variables) would visit "
                                   f"more than {EXACT_EDGE_WORK:,} diagram nodes or take more than "
                                   f"{EDGE_SECONDS:g} s")
    if deadlock and figures["deadlock_witness"] is None:
        figures["deadlock_witness_reason"] = (f"the witness search stopped at its time limit "
                                              f"({WITNESS_SECONDS:g} s at most)")
    if live_reason:
        figures["live_reason"] = live_reason
    if net.n_transitions <= MAX_WITNESS_TRANSITIONS:
        witnesses: dict[str, list[str] | None] = {}
        for t in net.transition_ids:
            if t not in dead_transitions:
                path = paths.get(f"t:{t}")
                witnesses[t] = None if path is None else [*path, t]
        figures["transition_witnesses"] = witnesses
    return figures
