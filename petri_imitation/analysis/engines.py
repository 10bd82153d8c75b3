"""Which engine answers ``analyze``: explicit (every marking stored) or symbolic (decision diagrams).

``auto`` decides from the structure and bounded trials, never by running both to the
end:

1. a net the safe encoding cannot take (a start with more than one token in a place)
   goes to the explicit engine, and so does a net the symbolic engine finds unsafe;
2. the explicit engine first explores at most :data:`TRIAL_STATES` markings for at most
   :data:`TRIAL_EXPLICIT_SECONDS`: a small state space is answered there, at the cost of
   that trial only;
3. a trial that went :data:`DEEP_LEVELS` breadth-first levels deep or more met a narrow
   state space (mutual exclusion protocols: LamportFastMutEx, Peterson), where the
   explicit engine is the faster: it runs for :data:`EXPLICIT_SECONDS`, then the symbolic
   engine takes the time left;
4. a shallower trial met a wide state space (Philosophers: 20,000 markings at depth 2),
   the symbolic engine's kind: it saturates for :data:`TRIAL_SECONDS`, then the explicit
   engine gets :data:`EXPLICIT_SECONDS`, then the symbolic engine resumes where it stopped;
5. nets past :data:`TRIAL_MAX_CELLS` place x transition cells go to the symbolic engine.

Every report says which engine answered (``engine``) and why (``engine_reason``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..petrinet.net import PetriNet

if TYPE_CHECKING:
    from .reachability import ReachabilityGraph
    from .symbolic.space import SymbolicExplorer, SymbolicStateSpace

__all__ = ["ENGINES", "TRIAL_STATES", "TRIAL_SECONDS", "EXPLICIT_SECONDS", "symbolic_refusal", "symbolic_first",
           "QueryEngine", "query_engine"]

#: The values of ``--engine``.
ENGINES = ("auto", "explicit", "symbolic")

#: Markings the explicit trial of ``auto`` explores at most.
TRIAL_STATES = 20_000

#: Seconds the explicit trial of ``auto`` takes at most (wall clock). Its 20,000 markings take 0.35 s on
#: LamportFastMutEx-PT-4 alone, 1-1.5 s at a load of 8 on 2 cores: a 1 s cap then cut the trial at a
#: shallow depth, and ``auto`` took a narrow state space for a wide one (the symbolic engine, 2.5x slower).
TRIAL_EXPLICIT_SECONDS = 3.0

#: Breadth-first depth of the explicit trial from which ``auto`` calls a state space narrow.
DEEP_LEVELS = 10

#: Seconds of the symbolic trial of ``auto`` on a wide state space.
TRIAL_SECONDS = 10.0

#: Seconds the explicit engine gets in ``auto`` on a narrow state space, or after the symbolic trial.
EXPLICIT_SECONDS = 10.0


def symbolic_refusal(start: tuple[int, ...], bounds: list[int | None]) -> str | None:
    """Why the symbolic engine cannot take a net, or None when it can try.

    ``bounds`` are the proven place bounds (None where none is known; ``[]``: not
    computed). A 0/1 start takes the safe encoding, which may still find the net unsafe
    while it runs (with a witness); another start needs a proven bound for every place
    (the binary encoding).
    """
    over = next((i for i, v in enumerate(start) if v > 1), None)
    if over is not None and (not bounds or any(b is None for b in bounds)):
        return (f"the start puts {start[over]} tokens in a place and not every place bound is proven: the "
                f"symbolic engine takes safe nets and nets of proven bounds only")
    return None


def proven_bounds(net: PetriNet) -> list[int] | None:
    """Every place's proven bound (capacity or state-equation LP), or None when one is unknown."""
    import numpy as np

    from ._packing import tight_bounds

    bounds = tight_bounds(net, np.asarray(net.initial_marking.tokens, dtype=np.int64))
    return None if any(b is None for b in bounds) else [int(b) for b in bounds if b is not None]


def _encoding_bounds(net: PetriNet) -> tuple[list[int] | None, str | None]:
    """(the bounds of the binary encoding, or None for the safe one; why neither can be used, or None)."""
    if all(v <= 1 for v in net.initial_marking.tokens):
        return None, None
    bounds = proven_bounds(net)
    refusal = symbolic_refusal(net.initial_marking.tokens, list(bounds) if bounds is not None else [])
    return bounds, refusal


def _binary_retry(net: PetriNet, space: SymbolicStateSpace, max_bytes: int | None,
                  deadline: float | None) -> tuple[SymbolicStateSpace | None, str]:
    """A net the safe encoding found unsafe, again on the binary encoding when every bound is proven."""
    from .symbolic.space import SymbolicExplorer

    bounds = proven_bounds(net)
    if bounds is None:
        return None, f"{_unsafe_reason(space)}, and not every place bound is proven"
    retry = SymbolicExplorer(net, max_bytes=max_bytes, bounds=bounds, max_seconds=_left(deadline)).explore(
        _left(deadline))
    return retry, (f"{_unsafe_reason(space).split(':')[0]}: binary-encoded within its proven bounds "
                   f"(at most {max(bounds)} tokens a place)")


#: Place x transition cells past which ``auto`` skips the explicit trial (its matrices are dense).
TRIAL_MAX_CELLS = 4_000_000


def _left(deadline: float | None) -> float | None:
    import time

    return None if deadline is None else max(0.0, deadline - time.perf_counter())


def _explicit(net: PetriNet, max_states: int | None, seconds: float | None, clock: Any, stage: str,
              reason: str) -> tuple[dict | None, int, int]:
    """The explicit engine's figures when it finishes within ``max_states`` and ``seconds``, else None;
    the breadth-first depth it reached, and the markings it found."""
    from .properties import graph_figures
    from .reachability import reachability_graph

    try:
        g = reachability_graph(net, max_states=max_states, max_seconds=seconds)
    except MemoryError:
        clock.done(stage)
        return None, 0, 0
    clock.done(stage)
    depth = g.depth(g.n_states - 1) if g.n_states else 0
    if not g.complete:
        return None, depth, g.n_states
    figures = graph_figures(g, True, clock)
    figures.update(engine="explicit", engine_reason=reason.format(states=g.n_states))
    return figures, depth, g.n_states


def _incomplete(space: SymbolicStateSpace, reason: str) -> dict:
    from .properties import out_of_memory_figures

    figures = out_of_memory_figures()
    figures.update(stop_reason=space.stop_reason, engine="symbolic", engine_reason=reason,
                   symbolic_peak_bytes=space.peak_bytes)
    return figures


def _explicit_then_resume(net: PetriNet, explorer: SymbolicExplorer, max_states: int | None,
                          deadline: float | None, clock: Any) -> tuple[dict | None, SymbolicStateSpace | None, str]:
    """After a symbolic trial that did not finish: the explicit engine for :data:`EXPLICIT_SECONDS`,
    then the symbolic engine resumed with the time left. (explicit figures or None, space, reason)."""
    left = _left(deadline)
    seconds = EXPLICIT_SECONDS if left is None else min(left, EXPLICIT_SECONDS)
    done, _, _ = _explicit(net, max_states, seconds, clock, "explicit run",
                     f"auto: the symbolic trial did not finish in {TRIAL_SECONDS:g} s; the explicit "
                     f"engine did within {seconds:g} s ({{states:,}} markings)")
    why = (f"auto: neither the symbolic trial ({TRIAL_SECONDS:g} s) nor the explicit engine "
           f"({seconds:g} s) finished; the symbolic engine resumed")
    if done is not None:
        return done, None, why
    space = explorer.explore(_left(deadline))
    clock.done("exploration", stopped=space.stop_reason == "max_seconds")
    return None, space, why


def _wide(depth: int, found: int) -> str:
    """Why ``auto`` calls a state space wide: the explicit trial's depth and the markings it found."""
    return f"auto: the explicit trial reached depth {depth} only, with {found:,} markings: a wide state space"


def _cap(deadline: float | None, seconds: float) -> float:
    left = _left(deadline)
    return seconds if left is None else min(left, seconds)


def _unsafe_reason(space: SymbolicStateSpace) -> str:
    witness = space.unsafe
    where = f" (firing {' '.join(witness.path)} puts 2 tokens in {witness.place})" if witness else ""
    return f"the net is not safe{where}: the symbolic engine takes safe nets only"


def _auto_trials(net: PetriNet, make: Callable[[], SymbolicExplorer], max_states: int | None,
                 deadline: float | None, clock: Any) -> tuple[dict | None, SymbolicStateSpace | None, str]:
    """``auto`` on a net small enough for the explicit engine: (explicit figures, or the symbolic space, reason)."""
    trial = TRIAL_STATES if max_states is None else min(max_states, TRIAL_STATES)
    done, depth, found = _explicit(net, trial, _cap(deadline, TRIAL_EXPLICIT_SECONDS), clock, "explicit trial",
                            f"auto: the explicit trial ({trial:,} markings at most) finished with {{states:,}}")
    if done is not None:
        return done, None, ""
    if depth >= DEEP_LEVELS:  # a deep, narrow state space: the explicit engine's kind
        done, _, _ = _explicit(net, max_states, _cap(deadline, EXPLICIT_SECONDS), clock, "explicit run",
                            f"auto: the explicit trial reached depth {depth} (a narrow state space); the explicit "
                            f"engine finished with {{states:,}} markings")
        if done is not None:
            return done, None, ""
        explorer = make()
        space = explorer.explore(_left(deadline))
        clock.done("exploration", stopped=space.stop_reason == "max_seconds")
        return None, space, (f"auto: the explicit trial reached depth {depth}, but the explicit engine did not "
                             f"finish in {EXPLICIT_SECONDS:g} s")
    why = _wide(depth, found)
    explorer = make()
    space = explorer.explore(_cap(deadline, TRIAL_SECONDS))
    clock.done("symbolic trial", stopped=space.stop_reason == "max_seconds")
    left = _left(deadline)
    if space.stop_reason == "max_seconds" and (left is None or left > 0):
        done, resumed, why = _explicit_then_resume(net, explorer, max_states, deadline, clock)
        return done, resumed, why
    return None, space, why


def symbolic_first(net: PetriNet, engine: str, *, max_states: int | None, deadline: float | None,
                   max_bytes: int | None, clock: Any) -> tuple[dict | None, str]:
    """``(figures, "")`` when the symbolic engine, or the explicit engine within ``auto``, answered;
    ``(None, why)`` when the explicit engine's full analysis is left to answer."""
    from .symbolic.report import symbolic_figures
    from .symbolic.space import SymbolicExplorer

    bounds, refusal = _encoding_bounds(net)
    if refusal is not None:
        return None, refusal

    def make() -> SymbolicExplorer:
        explorer = SymbolicExplorer(net, max_bytes=max_bytes, bounds=bounds, max_seconds=_left(deadline))
        clock.done("symbolic order", stopped=explorer.build_stop == "max_seconds")
        return explorer

    space: SymbolicStateSpace | None
    if engine == "auto" and net.n_places * net.n_transitions <= TRIAL_MAX_CELLS:
        done, space, why = _auto_trials(net, make, max_states, deadline, clock)
        if done is not None or space is None:
            return done, ""
    else:
        space = make().explore(_left(deadline))
        clock.done("exploration", stopped=space.stop_reason == "max_seconds")
        why = "asked for (--engine symbolic)" if engine == "symbolic" else (
            f"auto: {net.n_places:,} places x {net.n_transitions:,} transitions is past the explicit "
            f"engine's {TRIAL_MAX_CELLS:,} cells")
    if space.stop_reason == "not_safe":
        retry, unsafe = _binary_retry(net, space, max_bytes, deadline)
        clock.done("binary encoding")
        if retry is None:
            return None, unsafe
        space, why = retry, f"{why}; {unsafe}"
    if not space.complete:
        return _incomplete(space, why), ""
    figures = symbolic_figures(space, deadline=deadline, max_bytes=max_bytes, clock=clock)
    figures.update(engine="symbolic", engine_reason=why, symbolic_peak_bytes=space.peak_bytes,
                   symbolic_seconds=round(space.seconds, 6))
    return figures, ""


@dataclass
class QueryEngine:
    """The engine that answers ``check``'s queries on one net, chosen once (:func:`query_engine`).

    ``engine`` is ``"explicit"`` or ``"symbolic"``; ``graph`` an explicit graph already
    explored (the ``auto`` trial that finished), ``space`` the complete symbolic state
    space, or a stopped one (``space.complete`` false: the limits stopped it, and the
    queries are unknown); ``reason`` says why, in words.
    """

    engine: str
    reason: str
    graph: ReachabilityGraph | None = None
    space: SymbolicStateSpace | None = None


def query_engine(net: PetriNet, engine: str, *, max_states: int | None, max_seconds: float | None,
                 max_bytes: int | None = None) -> QueryEngine:
    """Which engine answers the queries of ``check`` on ``net`` (``engine``: auto, explicit or symbolic).

    ``symbolic`` saturates within the limits; a start the safe encoding cannot take, or a
    net it finds unsafe, goes to the explicit engine. ``auto`` first explores at most
    :data:`TRIAL_STATES` markings for at most :data:`TRIAL_EXPLICIT_SECONDS` explicitly (a
    small state space is answered from that graph); a trial that went :data:`DEEP_LEVELS`
    levels deep met a narrow state space, the explicit engine's kind; a shallow one
    saturates symbolically for :data:`TRIAL_SECONDS` (the whole limit when that is
    shorter), and the explicit engine takes what the symbolic one did not finish.
    """
    import time

    from .symbolic.space import SymbolicExplorer

    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {', '.join(ENGINES)}, got {engine!r}")
    if engine == "explicit":
        return QueryEngine("explicit", "asked for (--engine explicit)")
    t0 = time.perf_counter()
    deadline = None if max_seconds is None else t0 + max_seconds
    bounds, refusal = _encoding_bounds(net)
    if refusal is not None:
        return QueryEngine("explicit", f"{refusal}; the explicit engine answers")
    seconds = _left(deadline)
    if engine == "auto":
        trial = _query_trial(net, max_states, deadline)
        if isinstance(trial, QueryEngine):
            return trial
        why, seconds = trial, _cap(deadline, TRIAL_SECONDS)
    else:
        why = "asked for (--engine symbolic)"
    end = None if seconds is None else time.perf_counter() + seconds
    explorer = SymbolicExplorer(net, max_bytes=max_bytes, bounds=bounds, max_seconds=seconds)
    space = explorer.explore(_left(end))
    if space.stop_reason == "not_safe":
        retry, unsafe = _binary_retry(net, space, max_bytes, deadline)
        if retry is None:
            return QueryEngine("explicit", f"{unsafe}; the explicit engine answers")
        space, why = retry, f"{why}; {unsafe}"
    if not space.complete and engine == "auto" and space.stop_reason == "max_seconds":
        left = _left(deadline)
        if left is None or left > 0:
            return QueryEngine("explicit", f"{why}, but the symbolic trial did not finish in {TRIAL_SECONDS:g} s; "
                                           f"the explicit engine answers")
    return QueryEngine("symbolic", why, space=space)


def _query_trial(net: PetriNet, max_states: int | None, deadline: float | None) -> QueryEngine | str:
    """The explicit trial of ``auto`` for ``check``: the explicit engine's answer, or why the symbolic one tries."""
    from .reachability import reachability_graph

    if net.n_places * net.n_transitions > TRIAL_MAX_CELLS:
        return (f"auto: {net.n_places:,} places x {net.n_transitions:,} transitions is past the explicit "
                f"engine's {TRIAL_MAX_CELLS:,} cells")
    trial = TRIAL_STATES if max_states is None else min(max_states, TRIAL_STATES)
    try:
        g = reachability_graph(net, max_states=trial, max_seconds=_cap(deadline, TRIAL_EXPLICIT_SECONDS))
    except MemoryError:
        g = None
    if g is not None and g.complete:
        return QueryEngine("explicit", f"auto: the explicit trial ({trial:,} markings at most) finished "
                                       f"with {g.n_states:,}", graph=g)
    depth = g.depth(g.n_states - 1) if g is not None and g.n_states else 0
    if depth >= DEEP_LEVELS:
        return QueryEngine("explicit", f"auto: the explicit trial reached depth {depth} (a narrow state "
                                       f"space, the explicit engine's kind)")
    return _wide(depth, g.n_states if g is not None else 0)
