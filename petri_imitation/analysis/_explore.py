"""The breadth-first explorer behind :func:`~petri_imitation.analysis.reachability_graph`.

The first levels (all of them on a small net) are explored by the scalar engine of
:mod:`._explore_scalar`, which hands the explored levels over once the state space turns
out large. From then on every BFS level is handled by whole-array numpy operations;
there is no Python work per state. One level:

1. the frontier's keys are cut in chunks; per chunk the columns of the places that
   some test needs are extracted from the keys (bit fields of the packed code);
2. the enabling matrix (chunk x transitions) is built transition by transition from
   the token-by-token rule ``m(p) >= I[t, p]`` (so a self-loop needs its token) and the
   strict capacity rule ``m(p) + C[t, p] <= cap(p)``; places whose field might overflow
   are checked too, and the codec is widened (every stored key recoded) when one would;
3. the successors' keys are ``key[src] + delta[t]`` for every enabled pair;
4. the level's keys are deduplicated in bulk (a stable argsort) and looked up in a store
   of sorted runs (``searchsorted``, a log-structured merge of runs of doubling size);
   unseen keys become new states, numbered in canonical (key) order, each with the
   parent of its first candidate in transition-major order.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..petrinet.net import PetriNet
from ._dedup import canonical_order, dedup_level, spread_range
from ._explore_scalar import ScalarResult, explore_scalar
from ._memory import release_freed_memory
from ._packing import Codec, known_bounds, make_codec, recode
from ._planes import MAX_BLOCK, PlanePlan, words_of
from ._store import _KeyLog, _Store

#: Enabled-matrix cells per chunk (chunk states x transitions).
CHUNK_CELLS = 1 << 22

#: Freed parts at least this large are given back to the system at once (:mod:`._memory`).
TRIM_BYTES = 1 << 22

#: A level with at least this many bytes of candidate hashes (2M candidates) also gives its freed
#: temporaries back after the dedup and after the lookup, not only at its end: on such levels they
#: are what the peak is made of, on smaller ones the trims would cost more than they free.
LEVEL_TRIM_BYTES = 1 << 24

#: Edges of a level placed at a time into its CSR arrays (bounds the temporaries to a few MB).
SCATTER_BLOCK = 1 << 20

#: States after which the packed fields are resized from the state-equation LP bounds ...
LP_AFTER_STATES = 20_000
#: ... or the frontier size at the hand-over from which they are sized at once (no recoding later).
LP_AT_FRONTIER = 1_000


def concat_consuming(parts: list[np.ndarray], dtype: npt.DTypeLike, total: int | None = None) -> np.ndarray:
    """``np.concatenate(parts)`` that empties ``parts`` as it copies, so the peak stays near one copy.

    ``total`` is the length of the result (the sum of the parts' lengths when None). The
    result's pages are touched as the parts are freed, so resident memory grows by the
    largest part only, not by the whole array.
    """
    n = sum(int(a.shape[0]) for a in parts) if total is None else int(total)
    out = np.empty(n, dtype=dtype)
    at = 0
    while parts:
        part = parts.pop(0)
        out[at:at + part.shape[0]] = part
        at += part.shape[0]
        big = part.nbytes >= TRIM_BYTES
        del part
        if big:  # a freed heap block stays resident until trimmed
            release_freed_memory()
    if at != n:  # pragma: no cover - the engine's own bookkeeping
        raise AssertionError(f"concatenated {at} items, expected {n}")
    return out


@dataclass
class Exploration:
    """Raw arrays of one exploration (the public wrapper is ``ReachabilityGraph``)."""

    codec: Codec | None         # None for a scalar exploration (markings decoded already)
    keys: list[np.ndarray]      # keys of every state in id order, in consecutive parts
    out_degree: np.ndarray      # (n_states,) int32, enabled transitions (0 where unexpanded)
    edge_transition: np.ndarray | None
    edge_target: np.ndarray | None
    n_edges: int
    expanded_upto: int          # states [0, expanded_upto) are expanded
    parent: np.ndarray          # (n_states,) int64, -1 at the start
    parent_transition: np.ndarray  # (n_states,) int32, -1 at the start
    level_offsets: np.ndarray   # state ids where each BFS level starts, plus n_states
    stop_reason: str | None
    found: int | None
    markings: np.ndarray | None = None  # decoded already (scalar explorations: keys empty)


class _ColumnTests:
    """The tests ``m(p) >= w`` and ``m(p) <= limit`` on a block of place columns, each computed once."""

    def __init__(self, cols: dict[int, np.ndarray]) -> None:
        self.cols = cols
        self.memo: dict[tuple[int, int, bool], np.ndarray] = {}

    def ge(self, p: int, w: int) -> np.ndarray:
        key = (p, w, True)
        got = self.memo.get(key)
        if got is None:
            got = self.memo[key] = self.cols[p] >= w
        return got

    def le(self, p: int, limit: int) -> np.ndarray:
        key = (p, limit, False)
        got = self.memo.get(key)
        if got is None:
            got = self.memo[key] = self.cols[p] <= limit
        return got


class _Plan:
    """Per-transition tests, as index lists, for one codec."""

    def __init__(self, net: PetriNet, codec: Codec) -> None:
        i_mat = np.asarray(net.input_matrix)
        c_mat = np.asarray(net.incidence_matrix)
        caps = net.capacities
        self.n_t = net.n_transitions
        self.inputs: list[list[tuple[int, int]]] = []    # per t: [(p, w)]
        self.caps: list[list[tuple[int, int]]] = []      # per t: [(p, limit)]: enabled only if m(p) <= limit
        self.overflow: list[list[tuple[int, int]]] = []  # per t: [(p, limit)]: overflow if m(p) > limit
        needed: set[int] = set()
        for t in range(self.n_t):
            ins = [(int(p), int(i_mat[t, p])) for p in np.flatnonzero(i_mat[t])]
            cap_tests: list[tuple[int, int]] = []
            over_tests: list[tuple[int, int]] = []
            for p in np.flatnonzero(c_mat[t] > 0).tolist():
                d = int(c_mat[t, p])
                cap = caps[p]
                if cap is not None:
                    cap_tests.append((p, cap - d))
                if not codec.guaranteed[p]:
                    over_tests.append((p, codec.fieldmax[p] - d))
            self.inputs.append(ins)
            self.caps.append(cap_tests)
            self.overflow.append(over_tests)
            needed.update(p for p, _ in ins)
            needed.update(p for p, _ in cap_tests)
            needed.update(p for p, _ in over_tests)
        self.needed = sorted(needed)

    def enabled(self, codec: Codec, keys: np.ndarray) -> tuple[np.ndarray, dict[int, int] | None]:
        """Enabled matrix (k x n_t) of the markings ``keys``, or the widening needed."""
        k = keys.shape[0]
        many = getattr(codec, "columns", None)
        cols = many(keys, self.needed) if many is not None else {p: codec.column(keys, p) for p in self.needed}
        tests = _ColumnTests(cols)
        ge, le = tests.ge, tests.le
        enabled = np.ones((self.n_t, k), dtype=bool)
        needs: dict[int, int] = {}
        for t in range(self.n_t):
            row = enabled[t]
            for p, w in self.inputs[t]:
                row &= ge(p, w)
            for p, limit in self.caps[t]:
                row &= le(p, limit)
            for p, limit in self.overflow[t]:
                bad = row & ~le(p, limit)
                if bad.any():
                    top = int(cols[p][bad].max()) + (codec.fieldmax[p] - limit)
                    needs[p] = max(needs.get(p, 0), top)
        if needs:
            return enabled, needs
        return enabled, None


def _edge_positions(local: np.ndarray) -> np.ndarray:
    """Position of each enabled pair of a block in the block's CSR edge list (states in order, each by transition).

    ``local`` (n,) the pairs' states in the block (at most ``MAX_BLOCK`` of them), the pairs
    in transition-major order: a stable sort by state (a radix sort on uint16) puts them
    in CSR order. int64, shape (n,).
    """
    by_state = np.argsort(local.astype(np.uint16), kind="stable")
    pos = np.empty(local.shape[0], dtype=np.int64)
    pos[by_state] = np.arange(local.shape[0])
    return pos


def _append_runs(enabled: np.ndarray, degree: np.ndarray, c0: int, fh: np.ndarray, delta_hash: np.ndarray,
                 t_dtype: type[np.signedinteger], cand: list[np.ndarray], srcs: list[np.ndarray],
                 tts: list[np.ndarray], poss: list[np.ndarray] | None, level_edges: int,
                 pos_dtype: type[np.signedinteger] = np.int64) -> None:
    """Append a block's enabled pairs, one run per transition, from its (n_t, k) matrix ``enabled``.

    The block starts at frontier index ``c0``; ``degree`` (k,) counts each state's pairs.
    Appends each run's successor hashes (``fh[src] + delta_hash[t]``), sources, transitions
    and, unless ``poss`` is None, positions in the level's CSR edge list (from ``level_edges``),
    as ``pos_dtype``.
    """
    k = enabled.shape[1]
    if poss is not None:
        base = np.empty(k, dtype=np.int64)
        base[0] = level_edges
        np.cumsum(degree[:-1], out=base[1:])
        base[1:] += level_edges
        running = np.zeros(k, dtype=np.int64)
    run_t: list[int] = []
    run_len: list[int] = []
    for t in range(enabled.shape[0]):
        idx = np.flatnonzero(enabled[t])
        if idx.shape[0] == 0:
            continue
        src = (idx + c0).astype(np.int32)
        cand.append(fh[src] + delta_hash[t])
        srcs.append(src)
        run_t.append(t)
        run_len.append(idx.shape[0])
        if poss is not None:
            poss.append((base[idx] + running[idx]).astype(pos_dtype))
            running[idx] += 1
    tts.append(np.repeat(np.array(run_t, dtype=t_dtype), run_len))


# One long function on purpose: a BFS level is one pass of whole-array steps sharing their
# arrays (and freeing them early with del); split up, the peak memory and the copies grow.
def explore(  # noqa: C901
    net: PetriNet,
    start: np.ndarray,
    *,
    max_states: int | None,
    max_seconds: float | None,
    store_edges: bool = True,
    stop_when: Callable[[np.ndarray], np.ndarray] | None = None,
    bounds: list[int | None] | None = None,
) -> Exploration:
    """Breadth-first exploration from ``start`` (int64 vector); see the module docstring.

    The states of each level are numbered in increasing key order, so a frontier is
    sorted; the successors by one transition, ``key + delta[t]``, are then sorted too,
    and a level's candidates are ``n_t`` sorted runs per chunk, which the stable
    (run-detecting) argsort merges cheaply.
    """
    t0 = time.perf_counter()
    deadline = None if max_seconds is None else t0 + max_seconds
    # Small state spaces should not pay for scipy's import and the LPs: without given
    # bounds, start from capacities only (widening on demand) and size the fields from
    # the LP bounds once the exploration turns out to be large.
    lp_pending = bounds is None
    if bounds is None:
        bounds = [c if c is None else max(int(c), int(v)) for c, v in zip(net.capacities, start.tolist(), strict=True)]
    n_t = net.n_transitions
    t_dtype = np.int16 if n_t < (1 << 15) else np.int32
    chunk = max(1, CHUNK_CELLS // max(n_t, 1))

    # the first levels (all of them on a small net) in pure Python
    head = explore_scalar(net, start, max_states=max_states, deadline=deadline, store_edges=store_edges,
                          stop_when=stop_when, bounds=bounds, chunk=chunk)
    if isinstance(head, ScalarResult):
        return Exploration(
            codec=None, keys=[], markings=head.markings, out_degree=head.out_degree,
            edge_transition=head.edge_transition, edge_target=head.edge_target, n_edges=head.n_edges,
            expanded_upto=head.expanded_upto, parent=head.parent, parent_transition=head.parent_transition,
            level_offsets=head.level_offsets, stop_reason=head.stop_reason, found=head.found)
    # hand-over: recode the explored states for the numpy engine, keeping their ids
    n_head, wide_front = int(head.level_offsets[-1]), int(head.level_offsets[-1] - head.level_offsets[-2])
    if lp_pending and (n_head >= LP_AFTER_STATES or wide_front >= LP_AT_FRONTIER):  # large: size the fields now
        lp_pending = False
        bounds = known_bounds(net, start)
    codec = make_codec(net, start, bounds)
    if head.rows.shape[0]:
        seen_max = head.rows.max(axis=0).tolist()
        wide = {p: int(v) for p, v in enumerate(seen_max) if v > codec.fieldmax[p]}
        if wide:
            codec = codec.widened(wide)
    plan = _Plan(net, codec)
    planes = PlanePlan(net, codec) if PlanePlan.applies(codec) else None
    plane_chunk = min(MAX_BLOCK, max(64, 8 * CHUNK_CELLS // max(n_t, 1)))
    fh: np.ndarray | None = None  # the frontier's hashes (carried over from the level before)
    id_dtype: type[np.signedinteger] = np.int32  # state ids in the store and the BFS tree (int64 past 2**31)
    offs = head.level_offsets
    log = _KeyLog(codec.key_dtype)
    log.append(codec.encode(head.rows))
    store = _Store(codec.exact_hash)
    store.rebuild(log, codec, id_dtype)
    frontier = log.gather(np.arange(offs[-2], offs[-1]))
    parents: list[np.ndarray] = [head.parent]
    parent_ts: list[np.ndarray] = [head.parent_transition]
    degrees: list[np.ndarray] = [head.degrees]
    edge_ts: list[np.ndarray] = []
    edge_ds: list[np.ndarray] = []
    if store_edges:
        assert head.edge_transition is not None and head.edge_target is not None  # stored with edges
        edge_ts.append(head.edge_transition.astype(t_dtype))
        edge_ds.append(head.edge_target)
    level_offsets = list(offs)
    n_states = int(offs[-1])
    n_edges = int(head.n_edges)
    stop_reason: str | None = None
    found: int | None = None
    expanded_upto = int(head.expanded_upto)
    del head

    def switch(new_codec: Codec) -> None:
        """Recode every stored key (and the frontier) for ``new_codec``; rebuild the store."""
        nonlocal codec, plan, planes, frontier, fh
        frontier = recode(frontier, codec, new_codec)
        log.recode(codec, new_codec)
        codec = new_codec
        store.rebuild(log, codec, id_dtype)
        plan = _Plan(net, codec)
        planes = PlanePlan(net, codec) if PlanePlan.applies(codec) else None
        fh = None

    pace: tuple[float, int] | None = None  # (seconds, frontier size) of the last level
    while stop_reason is None and frontier.shape[0] > 0:
        level_t0 = time.perf_counter()
        if deadline is not None and pace is not None and \
                level_t0 + pace[0] * frontier.shape[0] / max(pace[1], 1) > deadline:
            stop_reason = "max_seconds"  # this level would end past the deadline: stop before it
            break
        if lp_pending and n_states >= LP_AFTER_STATES:
            lp_pending = False
            tight = known_bounds(net, start)
            if any(b is not None for b in tight):
                new_codec = make_codec(net, start, list(tight))
                fits = all(new_codec.guaranteed[p] or new_codec.fieldmax[p] >= codec.fieldmax[p]
                           for p in range(net.n_places))
                if not fits:  # an unknown place keeps at least its present width
                    new_codec = new_codec.widened({p: codec.fieldmax[p] for p in range(net.n_places)
                                                   if not new_codec.guaranteed[p]})
                switch(new_codec)
        if fh is None:
            fh = codec.hash(frontier)
        lo = level_offsets[-2]
        k_total = frontier.shape[0]
        cand: list[np.ndarray] = []      # successor hashes, t-major within each chunk
        srcs: list[np.ndarray] = []      # their source, as index into the frontier
        tts: list[np.ndarray] = []       # their transition
        poss: list[np.ndarray] = []      # their position in the level's CSR edge list
        deg = np.empty(k_total, dtype=np.int32)
        # positions within the level: int32 unless the level could have 2**31 edges
        pos_dtype: type[np.signedinteger] = np.int32 if k_total * max(n_t, 1) < (1 << 31) else np.int64
        level_edges = 0
        c0 = 0
        timed_out = False
        while c0 < k_total:
            if deadline is not None and time.perf_counter() > deadline:
                timed_out = True
                break
            if planes is not None:  # one-bit fields: the test of every transition at once, on bit planes
                block = frontier[c0:c0 + plane_chunk]
                kc = block.shape[0]
                local, t_of = planes.enabled_pairs(words_of(codec, block))
                d = np.bincount(local, minlength=kc).astype(np.int32)
                if store_edges:
                    poss.append((_edge_positions(local) + level_edges).astype(pos_dtype))
                src = (local + c0).astype(np.int32)
                tl = t_of.astype(t_dtype)
                del local, t_of
                cand.append(fh[src] + codec.delta_hash[tl.astype(np.intp, copy=False)])
                srcs.append(src)
                tts.append(tl)
            else:
                block = frontier[c0:c0 + chunk]
                kc = block.shape[0]
                enabled, needs = plan.enabled(codec, block)
                if needs is not None:
                    switch(codec.widened(needs))
                    fh = codec.hash(frontier)
                    cand = [fh[np.concatenate(srcs)] + codec.delta_hash[np.concatenate(tts)]] if srcs else []
                    continue  # redo this chunk with the wider fields
                d = enabled.sum(axis=0, dtype=np.int32)
                _append_runs(enabled, d, c0, fh, codec.delta_hash, t_dtype, cand, srcs, tts,
                             poss if store_edges else None, level_edges, pos_dtype)
            deg[c0:c0 + kc] = d
            level_edges += int(d.sum())
            c0 += kc
        if timed_out:
            stop_reason = "max_seconds"
            break
        hashes = concat_consuming(cand, np.uint64)
        src = concat_consuming(srcs, np.int32)
        tt = concat_consuming(tts, t_dtype)
        dd = dedup_level(codec, frontier, hashes, src, tt)
        big = hashes.nbytes >= LEVEL_TRIM_BYTES
        del hashes
        if big:  # the candidates' hashes and the grouping's temporaries: give them back before the lookup
            release_freed_memory()
        ids = store.lookup(dd.hashes, dd.keys, log)
        new = unseen = np.flatnonzero(ids < 0)  # in group order: by hash where dedup sorted by hash
        if new.shape[0] > 1 and not (codec.canonical and codec.exact_hash):  # canonical numbering
            new = new[canonical_order(codec, dd.keys[new], None if dd.words is None else dd.words[:, new])]
        if big:  # the lookup's and the canonical sort's temporaries
            release_freed_memory()
        truncated = False
        if max_states is not None and n_states + new.shape[0] > max_states:
            new = new[:max(0, max_states - n_states)]
            truncated = True
        if id_dtype is np.int32 and n_states + new.shape[0] >= (1 << 31):  # ids past int32 from here on
            id_dtype = np.int64
            store.widen_ids()
        ids[new] = np.arange(n_states, n_states + new.shape[0])
        frontier = dd.keys[new]
        fh = dd.hashes[new]
        log.append(frontier)
        if new.shape[0]:
            unseen_h = dd.hashes[unseen]
            if truncated or not bool(np.all(unseen_h[1:] >= unseen_h[:-1])):
                by_hash = new[np.argsort(dd.hashes[new], kind="stable")]
            else:  # the unseen groups came sorted by hash already
                by_hash = unseen
            del unseen_h
            store.add(dd.hashes[by_hash], ids[by_hash].astype(id_dtype))
            parents.append(src[dd.first[new]].astype(id_dtype) + id_dtype(lo))
            parent_ts.append(tt[dd.first[new]])
            del by_hash
        n_new = int(new.shape[0])
        target_dtype = np.int32 if n_states + n_new < (1 << 31) else np.int64
        order, starts = dd.order, dd.starts
        group_ids = ids.astype(target_dtype)  # each group's state, -1 where truncation dropped it
        del new, unseen, ids
        keep_states = k_total
        if truncated:
            # frontier states with a successor left out are not expanded; the edges of
            # the leading, fully expanded ones are kept (a CSR prefix)
            missing = order[dd.spread(group_ids) < 0]
            keep_states = int(src[missing].min()) if missing.size else k_total
            del missing
            deg[keep_states:] = 0
            stop_reason = "max_states"
        del src, dd
        expanded_upto = lo + keep_states
        kept_edges = int(deg.sum(dtype=np.int64))
        if store_edges:
            # every candidate is an edge: place them in CSR order, freeing what is placed
            pos = concat_consuming(poss, pos_dtype, level_edges)
            trans = np.empty(level_edges, dtype=t_dtype)
            trans[pos] = tt
            del tt
            targets = np.empty(level_edges, dtype=target_dtype)
            for a in range(0, level_edges, SCATTER_BLOCK):  # the sorted positions a block at a time
                b = min(level_edges, a + SCATTER_BLOCK)
                targets[pos[order[a:b]]] = spread_range(starts, group_ids, a, b)
            edge_ds.append(targets[:kept_edges].copy() if kept_edges < level_edges else targets)
            edge_ts.append(trans[:kept_edges].copy() if kept_edges < level_edges else trans)
            del pos, targets, trans
        del order, starts, group_ids, poss
        if not store_edges:
            del tt
        degrees.append(deg)
        n_edges += kept_edges
        n_states += n_new
        level_offsets.append(n_states)
        release_freed_memory()
        pace = (time.perf_counter() - level_t0, k_total)
        if stop_when is not None and n_new:
            rows = codec.decode(frontier, np.int64)
            hit = np.flatnonzero(np.asarray(stop_when(rows), dtype=bool))
            if hit.size:
                found = int(level_offsets[-2] + hit[0])
                stop_reason = "found"
        if stop_reason is None and deadline is not None and time.perf_counter() > deadline \
                and frontier.shape[0] > 0:
            stop_reason = "max_seconds"

    store.clear()  # the lookup runs are not needed past the exploration
    release_freed_memory()
    out_degree = np.zeros(n_states, dtype=np.int32)
    at = 0
    while degrees:  # in place, freeing each level's part
        part = degrees.pop(0)
        out_degree[at:at + part.shape[0]] = part
        at += part.shape[0]
        del part
    offsets = np.array(sorted(set(level_offsets)), dtype=np.int64)
    target_dtype = np.int32 if n_states < (1 << 31) else np.int64
    edge_transition: np.ndarray | None
    edge_target: np.ndarray | None
    if store_edges:
        edge_transition = concat_consuming(edge_ts, t_dtype)
        edge_target = concat_consuming(edge_ds, target_dtype)
    else:
        edge_transition = edge_target = None
    del edge_ts, edge_ds
    return Exploration(
        codec=codec,
        keys=log.take(),
        out_degree=out_degree,
        edge_transition=edge_transition,
        edge_target=edge_target,
        n_edges=n_edges,
        expanded_upto=expanded_upto,
        parent=concat_consuming(parents, id_dtype),
        parent_transition=concat_consuming(parent_ts, t_dtype),
        level_offsets=offsets,
        stop_reason=stop_reason,
        found=found,
    )
