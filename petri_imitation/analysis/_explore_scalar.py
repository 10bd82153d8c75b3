"""Scalar breadth-first exploration for small state spaces (pure Python, packed ints).

The numpy engine (:mod:`._explore`) pays tens of numpy calls per BFS level, which
dominates on nets of a few thousand states. This explorer handles such nets, and the
first levels of large ones, with plain Python integers:

* a marking is one Python int with a field of ``W`` bits per place (``W`` in 2, 4, 8,
  16, 32, 64; place ``p`` at bit ``W * p``), whose top bit is a *guard* bit, always 0 in
  a stored code. With ``G`` the sum of the guard bits and ``NEED_t`` the input weights packed the
  same way, ``t`` has its input tokens iff ``(code + G - NEED_t) & G == G`` (a field's
  sum is at least ``2**(W-1)`` iff its count covers the weight, and no carry or borrow
  crosses a field because counts and weights are below ``2**(W-1)``). The capacity side
  is the mirrored test ``(U_t - code) & G == G`` with ``U_t`` holding
  ``2**(W-1) + limit`` per field. The successor is ``code + delta_t``; a count that
  overflows its field sets that field's guard bit in the successor.
* the enabled set of a state is a bit mask kept with the state; the successor by ``t``
  re-tests only the transitions that test a place ``t`` changes (incremental enabling);
* visited codes are a dict ``{code: id}``. Ids are handed out in discovery order while a
  level is explored and renumbered at its end so that, as in the numpy engine, each
  level's states are in increasing code order (the *canonical order*: markings compared
  lexicographically from the last place to the first), and a new state's BFS parent is
  the predecessor with the smallest transition index, then the smallest source id.

Up to 32 places the fields are whole bytes, so that decoding a block of codes is one
``bytes.join`` and one ``numpy.frombuffer``; past that they are 2 or 4 bits wide when the
counts allow (big-int arithmetic costs grow with the length) and decoded through a byte
lookup table. When a count would overflow its field, every code is recoded with twice
the width and the level is redone.

When the state space turns out to be large (``HANDOVER_STATES`` states, or a frontier
of ``HANDOVER_FRONTIER``), the explored levels and the frontier are handed to the numpy
engine, which continues with the same numbering.

The expansion of a level's frontier (the per-edge loop, most of the time) has two
implementations with identical results: :func:`_expand_block` in pure Python, the reference,
and the optional C extension ``_scalar_kernel`` (built at install when a C compiler is
there), which does the same on 64-bit words with its own hash table of visited codes, 2-3x
faster overall on small nets. :data:`KERNEL` is the loaded extension, or None where it was
not built or ``PETRI_IMITATION_NO_KERNEL=1`` is set; the level loop, limits, widening and
renumbering around it are this module's in both cases.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType
from typing import TYPE_CHECKING

import numpy as np

from ..petrinet.net import PetriNet
from .errors import AnalysisError, CountOverflowError

if TYPE_CHECKING:
    from ._scalar_kernel import Expander


def _load_kernel() -> ModuleType | None:
    """The compiled frontier expansion, or None: not built, or ``PETRI_IMITATION_NO_KERNEL=1``."""
    if os.environ.get("PETRI_IMITATION_NO_KERNEL", "") not in ("", "0"):
        return None
    try:
        from . import _scalar_kernel
    except ImportError:  # built without a compiler: the pure-Python loop serves
        return None
    return _scalar_kernel


#: The compiled loop (module ``_scalar_kernel``) when built and not switched off, else None:
#: the pure-Python :func:`_expand_block` runs. The two give identical results.
KERNEL = _load_kernel()

#: Hand over to the numpy engine once this many states are known ...
HANDOVER_STATES = 40_000
#: ... or before expanding a frontier of this many states.
HANDOVER_FRONTIER = 1_000
#: Frontier states between two clock checks within a level.
_CLOCK_EVERY = 2048

#: Up to this many bits per code, fields are whole bytes (decoding is cheapest); past
#: it they are as narrow as the counts allow (big-int arithmetic grows with the length).
_BYTE_FIELDS_UP_TO = 256


def _first_width(need: int, n_places: int) -> int:
    """Field width (guard bit included) holding counts up to ``need``: 2, 4, 8, ... 64."""
    for w in (2, 4, 8, 16, 32, 64):
        if (1 << (w - 1)) - 1 >= need and (w >= 8 or 8 * n_places > _BYTE_FIELDS_UP_TO):
            return w
    return 64


#: One successor rule of a live transition t: (t, delta, keep mask, input-only re-tests
#: (add, bit), re-tests with a capacity side (add, upper, bit)).
_Item = tuple[int, int, int, tuple[tuple[int, int], ...], tuple[tuple[int, int, int], ...]]


@dataclass
class Handover:
    """The explored levels and the frontier, handed to the numpy engine (final ids)."""

    rows: np.ndarray            # (n_states, n_places) unsigned, markings in id order
    level_offsets: list[int]    # start id of each level, plus n_states
    parent: np.ndarray          # (n_states,) int64
    parent_transition: np.ndarray  # (n_states,) int32
    degrees: np.ndarray         # (expanded states,) int32
    edge_transition: np.ndarray | None
    edge_target: np.ndarray | None
    n_edges: int
    expanded_upto: int


@dataclass
class ScalarResult:
    """A finished scalar exploration (same fields as ``_explore.Exploration``)."""

    markings: np.ndarray
    out_degree: np.ndarray
    edge_transition: np.ndarray | None
    edge_target: np.ndarray | None
    n_edges: int
    expanded_upto: int
    parent: np.ndarray
    parent_transition: np.ndarray
    level_offsets: np.ndarray
    stop_reason: str | None
    found: int | None


def row_dtype(max_value: int) -> np.dtype:
    """The smallest of int8 ... int64 holding ``max_value``."""
    for dt in (np.int8, np.int16, np.int32, np.int64):
        if max_value <= np.iinfo(dt).max:
            return np.dtype(dt)
    raise AnalysisError(f"token count {max_value} does not fit 64 bits")  # pragma: no cover


class _Tables:
    """Per-transition constants of the SWAR tests for one field width ``W``."""

    def __init__(self, net: PetriNet, width: int, bounds: list[int | None]) -> None:
        n_p, n_t = net.n_places, net.n_transitions
        self.width = width
        self.fmax = fmax = (1 << (width - 1)) - 1
        self.n_p = n_p
        self.aligned = width in (8, 16, 32, 64)  # fields are whole machine integers
        # 2- and 4-bit fields: 8 // width fields per byte, decoded by a byte lookup table
        self.per_byte = max(1, 8 // width)
        self.nbytes = width // 8 * n_p if self.aligned else -(-n_p // self.per_byte)
        if not self.aligned:
            byte = np.arange(256, dtype=np.uint16)[:, None]
            lut = ((byte >> (np.arange(self.per_byte, dtype=np.uint16) * width)) & fmax * 2 + 1
                   ).astype(np.uint8)
            # one scalar per byte (a uint32 holds the four 2-bit fields, a uint16 the two 4-bit ones)
            self.lut = np.ascontiguousarray(lut).view(np.uint32 if self.per_byte == 4 else np.uint16).ravel()
        self.dtype = np.dtype(f"<u{width // 8}") if self.aligned else np.dtype(np.uint8)
        self.guard = sum(1 << (width * p + width - 1) for p in range(n_p))
        # Overflow: counts and arc weights are at most fmax, so a successor's field is
        # below 2**W (no carry) and has its guard bit set iff the count exceeds fmax.
        needs, changes = _sparse_rows(net.input_matrix), _sparse_rows(net.incidence_matrix)
        caps = net.capacities
        top = 1 << (width - 1)
        add_all = top * sum(1 << (width * p) for p in range(n_p))       # G
        upper_all = (top + fmax) * sum(1 << (width * p) for p in range(n_p))
        self.live = 0               # bit mask of transitions that can be enabled at all
        self.add = [0] * n_t        # G - NEED_t
        self.upper: list[int | None] = [None] * n_t   # U_t, None without capacity limits
        self.delta = [0] * n_t
        for t in range(n_t):
            need, change = needs[t], changes[t]
            if any(w > fmax for _, w in need):
                continue  # counts stay <= fmax at this width: never enabled
            dead = False
            add, upper, delta = add_all, upper_all, 0
            capped = False
            for p, w in need:
                add -= w << (width * p)
            for p, d in change:
                sh = width * p
                delta += d << sh
                cap = caps[p]
                if d > 0 and cap is not None:  # the width is chosen so that cap <= fmax
                    capped = True
                    if cap - d < 0:
                        dead = True
                    upper -= (fmax - max(cap - d, 0)) << sh
            if dead:
                continue
            self.live |= 1 << t
            self.add[t], self.delta[t] = add, delta
            self.upper[t] = upper if capped else None

    def encode_rows(self, rows: np.ndarray) -> list[int]:
        nb = self.nbytes
        if nb == 0:
            return [0] * rows.shape[0]
        if self.aligned:
            buf = np.ascontiguousarray(rows, dtype=self.dtype).tobytes()
        else:
            k = rows.shape[0]
            vals = np.zeros((k, nb * self.per_byte), dtype=np.uint8)
            vals[:, :self.n_p] = rows
            shifts = (np.arange(self.per_byte) * self.width).astype(np.uint8)
            packed = np.bitwise_or.reduce(vals.reshape(k, nb, self.per_byte) << shifts, axis=2)
            buf = np.ascontiguousarray(packed, dtype=np.uint8).tobytes()
        frm = int.from_bytes
        return [frm(buf[i:i + nb], "little") for i in range(0, len(buf), nb)]

    def decode(self, codes: list[int]) -> np.ndarray:
        """Markings of ``codes``, shape (len(codes), n_places), unsigned."""
        nb, n_p = self.nbytes, self.n_p
        if nb == 0:
            return np.zeros((len(codes), n_p), dtype=self.dtype)
        raw = np.frombuffer(_joined(codes, nb), dtype=self.dtype)
        if self.aligned:
            return raw.reshape(len(codes), n_p)
        fields = self.lut[raw].view(np.uint8).reshape(len(codes), nb * self.per_byte)
        return fields[:, :n_p]


def _ints(values: list[int], dtype: type[np.signedinteger]) -> np.ndarray:
    """``np.asarray(values, dtype)``, through the kernel when built (numpy's scan of a list is ~10x slower)."""
    if KERNEL is None:
        return np.asarray(values, dtype=dtype)
    return np.frombuffer(KERNEL.ints(values), dtype=np.int64).astype(dtype, copy=False)


def _joined(codes: list[int], nbytes: int) -> bytes:
    """The codes as ``nbytes`` little-endian bytes each, concatenated (through the kernel when built)."""
    if KERNEL is None:
        return b"".join([c.to_bytes(nbytes, "little") for c in codes])
    joined: bytes = KERNEL.join_codes(codes, nbytes)
    return joined


def _sparse_rows(matrix: np.ndarray) -> list[list[tuple[int, int]]]:
    """The nonzero ``(column, value)`` pairs of each row of a small integer matrix."""
    m = np.asarray(matrix)
    rows, cols = np.nonzero(m)
    out: list[list[tuple[int, int]]] = [[] for _ in range(m.shape[0])]
    for r, c, v in zip(rows.tolist(), cols.tolist(), m[rows, cols].tolist(), strict=True):
        out[r].append((c, v))
    return out


def _affected(net: PetriNet) -> list[int]:
    """Per transition t: bit mask of the transitions whose enabling depends on a place t changes."""
    i_mat = np.asarray(net.input_matrix)
    c_mat = np.asarray(net.incidence_matrix)
    capped = np.array([c is not None for c in net.capacities], dtype=bool)
    tests = (i_mat > 0) | ((c_mat > 0) & capped[None, :])       # (n_t, n_p): u depends on p
    changed = c_mat != 0
    n_t = net.n_transitions
    if n_t == 0:
        return []
    out: list[int] = []
    step = max(1, (1 << 22) // max(n_t, 1))
    product = None
    if n_t > 256:  # a dense integer product is cubic and not BLAS: go sparse on large nets
        from scipy.sparse import csr_matrix

        product = (csr_matrix(changed.astype(np.float32)) @ csr_matrix(tests.T.astype(np.float32))).tocsr()
    for lo in range(0, n_t, step):  # (t, u) blocks: t changes a place u depends on
        if product is not None:
            block = product[lo:lo + step].toarray() > 0
        else:
            block = (changed[lo:lo + step].astype(np.int32) @ tests.T.astype(np.int32)) > 0
        packed = np.packbits(block, axis=1, bitorder="little")
        nb = packed.shape[1]
        raw = packed.tobytes()
        out.extend(int.from_bytes(raw[i:i + nb], "little") for i in range(0, len(raw), nb))
    return out


def _bits(mask: int) -> list[int]:
    out: list[int] = []
    while mask:
        low = mask & -mask
        out.append(low.bit_length() - 1)
        mask ^= low
    return out


def _rules(e: int, cache: dict[int, list[_Item]], items: dict[int, _Item]) -> list[_Item]:
    """The successor rules of enabled set ``e``, lowest transition first (memoised in ``cache``)."""
    succ = cache.get(e)
    if succ is None:
        succ = []
        m = e
        while m:
            low = m & -m
            m ^= low
            succ.append(items[low])
        cache[e] = succ
    return succ


def _expander(tab: _Tables, affected: list[int]) -> Expander | None:
    """The compiled kernel's tables for ``tab`` (``_scalar_kernel.Expander``), None without the kernel."""
    if KERNEL is None or tab.nbytes == 0:
        return None
    n_t = len(affected)
    nb = -(-tab.nbytes // 8) * 8                  # whole 64-bit words per code
    ne = max(1, -(-n_t // 64)) * 8
    all_bits = (1 << n_t) - 1

    def words(values: list[int], size: int) -> bytes:
        return b"".join((v % (1 << 8 * size)).to_bytes(size, "little") for v in values)

    live = tab.live
    retests = [_bits(affected[t] & live) if live >> t & 1 else [] for t in range(n_t)]
    ptr = np.cumsum([0] + [len(r) for r in retests], dtype=np.int64)
    flat = np.asarray([u for r in retests for u in r], dtype=np.int32)
    expander: Expander = KERNEL.Expander(
        tab.nbytes, n_t, words([tab.guard], nb), words(tab.delta, nb), words(tab.add, nb),
        words([u or 0 for u in tab.upper], nb), bytes(u is not None for u in tab.upper),
        words([all_bits & ~a for a in affected], ne), ptr.tobytes(), flat.tobytes())
    return expander


# One long function on purpose: the per-edge loop keeps its tables in locals (no attribute or
# call overhead per successor), which is most of this engine's speed.
def _expand_block(  # noqa: C901
    frontier: list[int], frontier_en: list[int], b0: int, b1: int, lo: int, base: int, nxt: int, g: int,
    cache: dict[int, list[_Item]], items: dict[int, _Item], index: dict[int, int], codes: list[int],
    prov_parent: list[int], prov_pt: list[int], nen: list[int], degrees: list[int], tg: list[int],
    tt: list[int], store_edges: bool,
) -> int:
    """Expand ``frontier[b0:b1]`` (ids ``lo + b0`` on) in place; the next provisional id, -1 on overflow.

    The reference of the compiled ``_scalar_kernel.Expander.expand``, which holds ``g``, the
    rules and the visited set itself and has the same effects on the lists. Per state: its
    out-degree to ``degrees`` and its successor rules (``cache``, built from ``items`` per
    enabled set); per edge: the target's provisional id (a new state gets ``nxt``, its code,
    parent, transition and enabled set appended), the BFS-parent rule for states of this level
    (ids from ``base``), and the edge to ``tg``/``tt``. On a successor with a guard bit set,
    returns -1 at once (the caller recodes wider and redoes the level).
    """
    get = index.get
    add_code, add_parent, add_pt, add_en = codes.append, prov_parent.append, prov_pt.append, nen.append
    add_deg, add_tg, add_tt = degrees.append, tg.append, tt.append
    for src, c, e in zip(range(lo + b0, lo + b1), frontier[b0:b1], frontier_en[b0:b1], strict=True):
        succ = cache.get(e)
        if succ is None:
            succ = _rules(e, cache, items)
        add_deg(len(succ))
        for t, dl, keep, t_in, t_cap in succ:
            c2 = c + dl
            j = get(c2)
            if j is None:
                if c2 & g:
                    return -1
                j = nxt
                nxt += 1
                index[c2] = j
                add_code(c2)
                add_parent(src)
                add_pt(t)
                e2 = e & keep
                for add, bit in t_in:
                    if (c2 + add) & g == g:
                        e2 |= bit
                for add, upper, bit in t_cap:
                    if (c2 + add) & g == g and (upper - c2) & g == g:
                        e2 |= bit
                add_en(e2)
            elif j >= base and t < prov_pt[j]:
                prov_parent[j] = src
                prov_pt[j] = t
            if store_edges:
                add_tg(j)
                add_tt(t)
    return nxt


# One long function on purpose: the level loop with its limits, widening, truncation and renumbering.
def explore_scalar(  # noqa: C901
    net: PetriNet,
    start: np.ndarray,
    *,
    max_states: int | None,
    deadline: float | None,
    store_edges: bool,
    stop_when: Callable[[np.ndarray], np.ndarray] | None,
    bounds: list[int | None],
    chunk: int,
    handover_states: int | None = None,
    handover_frontier: int | None = None,
) -> ScalarResult | Handover:
    """Explore from ``start``; a :class:`Handover` when the space turns out large."""
    h_states = HANDOVER_STATES if handover_states is None else handover_states
    h_front = min(HANDOVER_FRONTIER if handover_frontier is None else handover_frontier, chunk)
    n_t = net.n_transitions
    start_list = [int(v) for v in start.tolist()]
    i_max = int(np.asarray(net.input_matrix).max(initial=0))
    o_max = int(np.asarray(net.output_matrix).max(initial=0))
    caps = [c for c in net.capacities if c is not None]
    need = max([i_max, o_max, *start_list, *caps, 0])
    tab = _Tables(net, _first_width(need, net.n_places), bounds)
    affected = _affected(net)
    all_bits = (1 << n_t) - 1

    codes: list[int] = tab.encode_rows(np.asarray(start_list, dtype=np.int64)[None, :])
    index: dict[int, int] = {codes[0]: 0}
    kern = _expander(tab, affected)         # the compiled loop's tables and visited set, or None
    if kern is not None:
        kern.rebuild(codes)
    prov_parent: list[int] = [-1]           # final id of the parent, per provisional id
    prov_pt: list[int] = [-1]
    order_of_final: list[int] = [0]         # provisional id of each final id
    level_offsets = [0, 1]
    tg: list[int] = []                      # edge targets (provisional ids)
    stop_reason: str | None = None
    found: int | None = None
    expanded_upto = 0

    def full_mask(c: int) -> int:
        e = 0
        g = tab.guard
        for t in _bits(tab.live):
            up = tab.upper[t]
            if (c + tab.add[t]) & g == g and (up is None or (up - c) & g == g):
                e |= 1 << t
        return e

    def build_items() -> dict[int, _Item]:
        """Per live transition, keyed by its bit: (t, delta, keep mask, input-only re-tests,
        re-tests with a capacity side)."""
        live = tab.live
        out: dict[int, _Item] = {}
        for t in _bits(live):
            us = _bits(affected[t] & live)
            t_in = tuple((tab.add[u], 1 << u) for u in us if tab.upper[u] is None)
            t_cap = tuple((tab.add[u], up, 1 << u) for u in us if (up := tab.upper[u]) is not None)
            out[1 << t] = (t, tab.delta[t], all_bits & ~affected[t], t_in, t_cap)
        return out

    frontier: list[int] = [codes[0]]

    def widen() -> None:
        nonlocal tab, codes, index, frontier, kern
        nw = tab.width * 2
        if nw > 64:
            raise CountOverflowError("a reachable marking holds more than 2**63 - 1 tokens in a place, past the "
                                     "explorer's 64-bit counts (the engine takes counts up to 2**62)")
        old = tab
        tab = _Tables(net, nw, bounds)
        codes = tab.encode_rows(old.decode(codes))
        frontier = tab.encode_rows(old.decode(frontier))
        cache.clear()
        items.clear()
        items.update(build_items())
        kern = _expander(tab, affected)
        if kern is None:
            index = {c: i for i, c in enumerate(codes)}
        else:
            kern.rebuild(codes)

    cache: dict[int, list[_Item]] = {}
    items = build_items()
    frontier_en = [full_mask(codes[0])]

    if stop_when is not None:
        hit = np.flatnonzero(np.asarray(stop_when(start[None, :].astype(np.int64)), dtype=bool))
        if hit.size:
            found, stop_reason = 0, "found"

    handover = False
    degrees: list[int] = []                 # out-degree of each expanded state, by final id
    tt: list[int] = []                      # edge transitions
    while stop_reason is None and frontier:
        n_states = len(codes)
        if n_states >= h_states or len(frontier) > h_front:
            handover = True
            break
        lo = level_offsets[-2]
        base = n_states                      # provisional ids of this level start here
        mark, dmark = len(tg), len(degrees)
        nen: list[int] = []                  # enabled masks of this level's new states
        timed_out = False
        nxt = base
        for b0 in range(0, len(frontier), _CLOCK_EVERY):
            if deadline is not None and time.perf_counter() > deadline:
                timed_out = True
                break
            b1 = min(b0 + _CLOCK_EVERY, len(frontier))
            if kern is None:
                nxt = _expand_block(frontier, frontier_en, b0, b1, lo, base, nxt, tab.guard, cache, items, index,
                                    codes, prov_parent, prov_pt, nen, degrees, tg, tt, store_edges)
            else:
                nxt = kern.expand(frontier, frontier_en, b0, b1, lo, base, nxt, codes, prov_parent, prov_pt, nen,
                                  degrees, tg, tt, store_edges)
            if nxt < 0:  # a count overflows its field: recode wider (index and kernel too), redo the level
                del codes[base:], prov_parent[base:], prov_pt[base:]
                del tg[mark:], tt[mark:], degrees[dmark:]
                widen()
                break
        if nxt < 0:
            continue
        if timed_out:
            del codes[base:], prov_parent[base:], prov_pt[base:]
            del tg[mark:], tt[mark:], degrees[dmark:]
            stop_reason = "max_seconds"
            break
        ncodes = codes[base:]
        k = len(ncodes)
        order = sorted(range(k), key=ncodes.__getitem__)
        if max_states is not None and n_states + k > max_states:
            # keep the first states in canonical order; frontier states from the first
            # one reaching a dropped state on are not expanded
            r = max(0, max_states - n_states)
            dropped = {ncodes[i] for i in order[r:]}
            keep_states = next(pos for pos, (c, e) in enumerate(zip(frontier, frontier_en, strict=True))
                               if any(c + it[1] in dropped for it in _rules(e, cache, items)))
            kept_edges = sum(degrees[dmark:dmark + keep_states])
            degrees[dmark + keep_states:] = [0] * (len(frontier) - keep_states)
            del tg[mark + kept_edges:], tt[mark + kept_edges:]
            stop_reason = "max_states"
            keep_sorted = sorted(order[:r])  # provisional indices kept, made dense again
            dense = {base + i: base + n for n, i in enumerate(keep_sorted)}
            tg[mark:] = [dense.get(x, x) for x in tg[mark:]]
            pos_of = {i: n for n, i in enumerate(keep_sorted)}
            order = [pos_of[i] for i in order[:r]]
            ncodes = [ncodes[i] for i in keep_sorted]
            kept_par = [prov_parent[base + i] for i in keep_sorted]
            kept_pt = [prov_pt[base + i] for i in keep_sorted]
            nen = [nen[i] for i in keep_sorted]
            codes[base:], prov_parent[base:], prov_pt[base:] = ncodes, kept_par, kept_pt
            k = r
            expanded_upto = lo + keep_states
        else:
            expanded_upto = lo + len(frontier)
        order_of_final.extend([base + i for i in order])
        level_offsets.append(base + k)
        frontier = [ncodes[i] for i in order]
        frontier_en = [nen[i] for i in order]
        if stop_when is not None and k:
            rows = tab.decode(frontier).astype(np.int64)
            hit = np.flatnonzero(np.asarray(stop_when(rows), dtype=bool))
            if hit.size:
                found = int(base + hit[0])
                stop_reason = "found"
        if stop_reason is None and deadline is not None and frontier and time.perf_counter() > deadline:
            stop_reason = "max_seconds"

    n_states = len(codes)
    prov_of_final = _ints(order_of_final, np.int64)
    final_of_prov = np.empty(n_states, dtype=np.int64)
    final_of_prov[prov_of_final] = np.arange(n_states, dtype=np.int64)
    rows = tab.decode([codes[i] for i in order_of_final])
    parent = _ints(prov_parent, np.int64)[prov_of_final]
    parent_t = _ints(prov_pt, np.int32)[prov_of_final]
    t_dtype = np.int16 if n_t < (1 << 15) else np.int32
    deg = _ints(degrees, np.int32)
    edge_src_t = _ints(tt, np.int64)
    n_edges = int(deg.sum(dtype=np.int64))
    edge_target: np.ndarray | None
    edge_transition: np.ndarray | None
    if store_edges:
        edge_target = final_of_prov[_ints(tg, np.int64)].astype(np.int32) if tg \
            else np.zeros(0, dtype=np.int32)
        edge_transition = edge_src_t.astype(t_dtype)
    else:
        edge_target = edge_transition = None
    if handover:
        return Handover(rows=rows, level_offsets=level_offsets, parent=parent, parent_transition=parent_t,
                        degrees=deg, edge_transition=edge_transition, edge_target=edge_target,
                        n_edges=n_edges, expanded_upto=expanded_upto)
    out_degree = np.zeros(n_states, dtype=np.int32)
    out_degree[:deg.shape[0]] = deg
    top = int(rows.max(initial=0)) if rows.size else 0
    return ScalarResult(
        markings=rows.astype(row_dtype(top)),
        out_degree=out_degree,
        edge_transition=edge_transition,
        edge_target=edge_target,
        n_edges=n_edges,
        expanded_upto=expanded_upto,
        parent=parent,
        parent_transition=parent_t,
        level_offsets=np.array(sorted(set(level_offsets)), dtype=np.int64),
        stop_reason=stop_reason,
        found=found,
    )
