"""Marking codecs of the explicit state-space engine, and the place bounds they are sized from.

A *codec* turns a block of markings (k x n_places) into a 1-D array of keys that numpy
can sort, search and compare, and back:

* :class:`PackedCodec` packs a marking into one signed 64-bit integer, ``bits[p]`` bits
  for place ``p`` at offset ``shift[p]``. Packing is linear, so firing transition ``t``
  adds the constant ``delta[t] = sum_p C[t, p] << shift[p]`` to the code of every
  marking that enables it (the arithmetic wraps modulo 2**64, and is exact because the
  result has every field in range).
* :class:`PairCodec` packs into two words of up to 52 bits held exactly in one
  complex128 (numpy sorts complex numbers lexicographically), for up to 104 bits;
* :class:`WordsCodec` packs into several 62-bit words, no field across two, kept
  big-endian and most significant word first in a ``numpy.void`` key, so that byte
  order (how numpy sorts and searches void keys) is the canonical order; firing adds a
  constant per word. This is the codec of wide nets: a safe net of 135 places takes
  24 bytes a marking instead of 135;
* :class:`RowCodec` keeps the marking as a row of small integers (int8 ... int64) and
  uses the row's bytes as a ``numpy.void`` key: the fall-back past 62 bits in a field.

Field widths come from place bounds known before exploring (capacities and the state
equation LP bound); places without a known bound start narrow and are widened by the
engine when a value would overflow (:meth:`widened`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from ..petrinet.net import PetriNet
from ._quiet import native_stdout_to_stderr

#: Most bits a packed code may use (the sign bit stays clear).
MAX_PACKED_BITS = 63

_ROW_DTYPES = (np.int8, np.int16, np.int32, np.int64)


@native_stdout_to_stderr()  # HiGHS prints to C stdout: keep it out of the data
def lp_place_bounds(net: PetriNet, start: np.ndarray, max_places: int = 400) -> list[int | None]:
    """Upper bound of every place over markings reachable from ``start``, from the state equation.

    For each place ``p`` maximise ``m(p)`` subject to ``m = start + C^T x``, ``m >= 0``,
    ``x >= 0`` (a linear relaxation: every reachable marking satisfies it), proved by a dual
    checked in exact arithmetic (:func:`~petri_imitation.analysis.invariants.certified_lp_bound`).
    None where the LP is unbounded, could not be solved or its dual did not check. Nets with
    more than ``max_places`` places get None everywhere (the LPs would cost more than they save).
    """
    n_p = net.n_places
    if n_p == 0 or net.n_transitions == 0 or n_p > max_places:
        return [None] * n_p
    try:
        from .lp import linprog
    except ImportError:  # pragma: no cover - scipy is a dependency
        return [None] * n_p
    from .invariants import certified_lp_bound

    c_int = np.asarray(net.incidence_matrix).T  # (n_places, n_transitions)
    c_t = c_int.astype(float)
    bounds: list[int | None] = []
    b_ub = np.asarray(start, dtype=float)
    b_int = [int(v) for v in start]
    for p in range(n_p):
        row = c_t[p]
        if not (row > 0).any():  # no transition adds tokens: the start value bounds it
            bounds.append(int(start[p]))
            continue
        res = linprog(-row, A_ub=-c_t, b_ub=b_ub, bounds=(0, None), method="highs")
        value = None
        if res.status == 0 and res.fun is not None:  # the float optimum is not trusted: a dual checked exactly is
            value = certified_lp_bound(-c_int, b_int, c_int[p], -np.asarray(res.ineqlin.marginals),
                                       target=int(np.floor(-res.fun + 1e-6)))
        bounds.append(None if value is None else int(start[p]) + value)
    return bounds


def known_bounds(net: PetriNet, start: np.ndarray) -> list[int | None]:
    """Proved bounds to size the packed fields from, per place: as wide in bits as :func:`tight_bounds`.

    None where no bound is known (see :func:`field_bounds`).
    """
    return field_bounds(net, start)


def tight_bounds(net: PetriNet, start: np.ndarray) -> list[int | None]:
    """The tightest bound known before exploring, per place: capacity or LP bound (one LP a place), else None."""
    from .invariants import place_bounds_lp  # the structural analyses' LP (capacities included)

    lp: list[int | None] = [None] * net.n_places  # past 400 places: the capacities only, as lp_place_bounds
    if net.n_places <= 400:
        try:
            got = place_bounds_lp(net, tuple(int(v) for v in start))
            lp = [got.get(pid) for pid in net.place_ids]
        except Exception:  # noqa: BLE001 - any failure there: use ours
            lp = lp_place_bounds(net, start)
    out: list[int | None] = []
    for cap, b, s in zip(net.capacities, lp, start.tolist(), strict=True):
        candidates = [v for v in (cap, b) if v is not None]
        out.append(max(min(candidates), int(s)) if candidates else None)
    return out


def field_width(bound: int) -> int:
    """Bits of a field holding ``0 .. bound`` (at least 1)."""
    return max(int(bound).bit_length(), 1)


def field_bounds(net: PetriNet, start: np.ndarray, max_places: int = 400) -> list[int | None]:
    """Per place, a proved bound with the field width of :func:`tight_bounds`' bound, from few LPs or none.

    A sub-invariant ``z`` (integers, firing never increases ``z . m``) bounds every place
    of its support: ``m(q) <= floor(z . m0 / z_q)``. The certificates come, cheapest first,
    from the net's minimal P-semiflows (exact Farkas, no scipy), two-place sub-invariants
    ``m(p) + m(q)``, and the checked duals of the state-equation LPs of places still open
    (:class:`_CertificateCover`). A place whose least bound has the width of a lower bound
    on its LP optimum (its start value, or a point of the LP: a greedy walk's, an LP's
    checked primal; any bound <= 1 takes the least width, 1 bit) needs no LP of its own,
    and when no place needs one scipy is not even imported (0.4 s and 40 MB). Every bound
    returned is proved: a certificate checked in exact arithmetic, a capacity, or the start
    value of a place no transition adds tokens to. The widths are those of ``floor(LP
    optimum)``, which the per-place LP returns whenever its certificate reaches the float
    optimum. None where the LP is unbounded (or failed) and no capacity or certificate
    bounds the place. Nets of more than ``max_places`` places get the capacities only, as
    in :func:`tight_bounds`; so does a start over a capacity.
    """
    start = np.asarray(start, dtype=np.int64)
    over = any(c is not None and int(s) > c for c, s in zip(net.capacities, start.tolist(), strict=True))
    if net.n_places > max_places or over:
        return tight_bounds(net, start)
    try:
        return _CertificateCover(net, start).bounds()
    except (ValueError, ArithmeticError):  # a net HiGHS refuses outright: the per-place path decides
        return tight_bounds(net, start)


#: Most LPs solved in one solver call (as one block-diagonal LP) by :func:`field_bounds`.
BATCH = 8
#: Most steps of the walk that looks for LP points raising a place's lower bound (:meth:`_CertificateCover._walk`).
WALK_STEPS = 200
#: Limits of the P-semiflow computation in :func:`field_bounds` (past them: the semiflows found, then LPs).
SEMIFLOW_LIMITS: dict[str, Any] = {"max_semiflows": 2_000, "max_seconds": 0.2, "max_bytes": 16 << 20}


class _CertificateCover:
    """Proved place bounds from sub-invariants, settling each place's field width (see :func:`field_bounds`).

    ``upper`` is the least proved bound per place, ``lower`` a lower bound on the floor of
    its LP optimum; a place is settled once both have the same width (or it had its own
    LP). The LP of place ``p`` is ``max m(p)`` s.t. ``m = m0 + C^T x >= 0``, ``m <= K``,
    ``x >= 0``, with rows ``A x <= b``, ``A = [-C^T; C^T_K]`` (places, then capacitated
    places), ``b = [m0; K - m0]``. A checked dual ``y = (y1, y2) / L`` (integers)
    satisfies ``A^T y >= C e_p``, i.e. ``C z <= 0`` for ``z = y1 + L e_p - y2`` (``y2``
    spread over its places): firing never increases ``z . m``. Negative entries of ``z``
    sit on capacitated places, so every reachable ``m`` has ``z+ . m <= z . m0 + z- . K``
    and ``m(q) <= floor((z . m0 + z- . K) / z_q)`` for every ``q`` with ``z_q > 0``.
    """

    def __init__(self, net: PetriNet, start: np.ndarray) -> None:
        self.net = net
        self.inc = np.asarray(net.incidence_matrix, dtype=np.int64)  # (n_transitions, n_places)
        self.start = [int(v) for v in start.tolist()]
        self.caps = list(net.capacities)
        self.capped = [p for p, c in enumerate(self.caps) if c is not None]
        n_p = self.inc.shape[1]
        self.a_int = np.vstack([-self.inc.T, self.inc.T[self.capped]])  # (n_places + n_capped, n_transitions)
        self.b_int = self.start + [int(self.caps[p] or 0) - self.start[p] for p in self.capped]
        self.a_ub = self.a_int.astype(float)
        self._inc_max = int(np.abs(self.inc).max(initial=0))
        self._moving = self.inc[(self.inc != 0).any(axis=1)]  # transitions that change the marking
        self._cap_row = np.array([np.iinfo(np.int64).max if c is None else c for c in self.caps], dtype=np.int64)
        self.b_ub = np.array(self.b_int, dtype=float)
        self.upper: list[int | None] = list(self.caps)  # the least proved bound so far
        self.lower = list(self.start)  # a lower bound on floor(LP optimum): reachable, or LP-feasible
        self.settled = [False] * n_p
        self.n_lps = 0  # LPs solved
        self.n_calls = 0  # solver calls (a batch of LPs is one)
        self.batch = BATCH
        adds = np.asarray((self.inc > 0).any(axis=0)).tolist()  # False everywhere when there are no transitions
        for p in range(n_p):
            if not adds[p]:  # no transition adds tokens: the start value bounds it
                self.upper[p] = self.start[p]
            self._settle(p, force=not adds[p])

    def bounds(self) -> list[int | None]:
        """Settle every place, cheapest certificates first; the bounds, per place.

        The P-semiflows, then a walk for each place bounded but not settled, then, in index
        order, two-place sub-invariants and the LPs of the places still open. The LPs of a
        batch are solved as one block-diagonal LP (one solver call: scipy's overhead per
        call is most of a small LP's cost), batches doubling from one up to ``BATCH`` while
        every block has an optimum.
        """
        n_p = len(self.settled)
        if not all(self.settled):
            self._cover_semiflows()
        for q in range(n_p):
            if not self.settled[q] and self.upper[q] is not None:
                self._settle(q)  # an earlier walk may have raised its lower bound
                if not self.settled[q]:
                    self._walk(q)
        size, nxt = 1, 0
        while nxt < n_p:
            batch: list[int] = []
            while nxt < n_p and len(batch) < size:
                p, nxt = nxt, nxt + 1
                if not self.settled[p]:
                    self._try_pairs(p)
                if not self.settled[p]:
                    batch.append(p)
            if batch:
                self._solve(batch)
            size = min(2 * size, self.batch)
        return [None if u is None else max(u, s) for u, s in zip(self.upper, self.start, strict=True)]

    def _cover_semiflows(self) -> None:
        """Bound the places of the net's minimal P-semiflows (each checked again: ``C y = 0``)."""
        from .invariants import p_semiflows

        index = {pid: i for i, pid in enumerate(self.net.place_ids)}
        for flow in p_semiflows(self.net, **SEMIFLOW_LIMITS):
            z = [0] * len(self.settled)
            for pid, w in flow.vector.items():
                z[index[pid]] = int(w)
            if self._sub_invariant(z):
                self._cover(z)

    def _walk(self, q: int) -> None:
        """Raise ``q``'s lower bound to its bound's width with points of the LP, found without an LP.

        A greedy integer walk from ``m0``: each step adds one transition's effect ``C[t]``
        while ``m`` stays in ``0 <= m <= K`` (enabling is not needed: every point is
        ``m0 + C^T x`` with ``x >= 0``, so it satisfies the LP's constraints), never taking
        tokens from ``q``, preferring transitions that add to it (choice seeded by ``q``:
        the same walk every run), at most ``WALK_STEPS`` steps. Every point raises every
        place's lower bound.
        """
        u = self.upper[q]
        if u is None or self._inc_max >= 2**40 or max(self.start, default=0) >= 2**40:
            return  # nothing to reach, or counts past int64 along the way: left to the LP
        need = 1 << (field_width(u) - 1)  # the least count of that width
        inc = self._moving
        keep = inc[:, q] >= 0
        m = np.array(self.start, dtype=np.int64)
        rng = np.random.default_rng(q)
        for _ in range(WALK_STEPS):
            nxt = m + inc
            ok = keep & (nxt >= 0).all(axis=1) & (nxt <= self._cap_row).all(axis=1)
            up = ok & (inc[:, q] > 0)
            pool = np.flatnonzero(up if up.any() else ok)
            if pool.size == 0:
                break
            m = nxt[pool[int(rng.integers(pool.size))]]
            self.lower = np.maximum(self.lower, m).tolist()
            if m[q] >= need:
                break
        self._settle(q)

    def _sub_invariant(self, z: list[int]) -> bool:
        """Whether ``C z <= 0``, in exact arithmetic."""
        if self._inc_max * sum(abs(v) for v in z) < 2**62:
            return bool((self.inc.dot(np.array(z, dtype=np.int64)) <= 0).all())
        return all(v <= 0 for v in self.inc.astype(object).dot(np.array(z, dtype=object)))

    def _settle(self, q: int, force: bool = False) -> None:
        u = self.upper[q]
        if force or (u is not None and field_width(u) == field_width(self.lower[q])):
            self.settled[q] = True

    @native_stdout_to_stderr()  # HiGHS prints to C stdout: keep it out of the data
    def _solve(self, batch: list[int]) -> None:
        """The LPs of ``batch``'s places, as one block-diagonal LP; each alone when one has no optimum."""
        from scipy.sparse import block_diag, csc_matrix

        from .lp import linprog

        k = len(batch)
        self.n_lps += k
        self.n_calls += 1
        c = -np.concatenate([self.inc[:, p] for p in batch]).astype(float)
        a: Any = self.a_ub if k == 1 else block_diag([csc_matrix(self.a_ub)] * k, format="csc")
        res = linprog(c, A_ub=a, b_ub=np.tile(self.b_ub, k), bounds=(0, None), method="highs",
                      options={"presolve": False})  # presolve costs more than it saves on LPs this small
        if res.status == 0 and res.x is not None:
            x = np.asarray(res.x, dtype=float).reshape(k, -1)
            y = -np.asarray(res.ineqlin.marginals, dtype=float).reshape(k, -1)
            for j, p in enumerate(batch):
                self._use(p, x[j], y[j])
        elif k > 1:  # some block is unbounded (or the solver failed): each LP alone, and no more batches
            self.batch = 1
            for p in batch:
                if not self.settled[p]:
                    self._solve([p])
        else:  # unbounded, or the solver failed: the capacity or a certificate's bound if any, else None
            self.settled[batch[0]] = True

    def _use(self, p: int, x: np.ndarray, y: np.ndarray) -> None:
        """Bounds from the optimum ``x`` (primal) and ``y`` (dual, floats) of ``p``'s LP."""
        from .invariants import certified_dual

        obj = self.inc[:, p]
        got = certified_dual(self.a_int, self.b_int, obj, y, target=int(np.floor(float(obj @ x) + 1e-6)))
        if got is not None:
            bound, scaled, lcm = got
            self._tighten(p, self.start[p] + bound)
            self._cover(self._certificate(p, scaled, lcm))
        self._raise_lower(x)
        self.settled[p] = True

    def _tighten(self, q: int, bound: int) -> None:
        u = self.upper[q]
        self.upper[q] = bound if u is None else min(u, bound)

    def _try_pairs(self, p: int) -> None:
        """Bound ``p`` without an LP where ``m(p) + m(q)`` never grows for some ``q`` (checked exactly)."""
        col = self.inc[:, p]
        t0 = int(np.argmax(col))  # a transition adding tokens to p: q must lose as many there
        cand = np.flatnonzero(self.inc[t0] <= -col[t0])
        ok = cand[((self.inc[:, cand] + col[:, None]) <= 0).all(axis=0)]
        for q in ok.tolist():
            z = [0] * len(self.settled)
            z[p] += 1
            z[q] += 1
            self._cover(z)
            if self.settled[p]:
                return

    def _certificate(self, p: int, scaled: np.ndarray, lcm: int) -> list[int]:
        """The sub-invariant ``z = y1 + L e_p - y2`` of the LP's checked dual (see the class docstring)."""
        n_p = len(self.settled)
        z = [int(v) for v in scaled[:n_p].tolist()]
        z[p] += lcm
        for k, q in enumerate(self.capped):
            z[q] -= int(scaled[n_p + k])
        return z

    def _cover(self, z: list[int]) -> None:
        """Bound every place of the support of the sub-invariant ``z`` (integers, ``C z <= 0``)."""
        total = sum(zq * s for zq, s in zip(z, self.start, strict=True))
        total -= sum(zq * int(self.caps[q] or 0) for q, zq in enumerate(z) if zq < 0)
        for q, zq in enumerate(z):
            if zq > 0 and not self.settled[q]:
                self._tighten(q, total // zq)
                self._settle(q)

    def _raise_lower(self, x: np.ndarray) -> None:
        """Raise the lower bounds with the marking ``m0 + C^T x`` of the LP's primal ``x``, checked exactly."""
        a_max = int(np.abs(self.a_int).max(initial=0))
        b_max = max((abs(v) for v in self.b_int), default=0)
        for denom in (1, 2, 12, 840):
            scaled = np.rint(x * denom)
            top = float(scaled.max(initial=0.0))
            if (scaled < 0).any() or (a_max * top + b_max * denom) * (x.shape[0] + 1) >= 2.0**62:
                continue  # not a point of the LP, or past int64
            rows = self.a_int.dot(scaled.astype(np.int64))  # D * (m0 - m), then D * (m - m0) on capacitated places
            if (rows <= np.array(self.b_int, dtype=np.int64) * denom).all():  # m >= 0, m <= K: LP-feasible
                m = (np.array(self.start, dtype=np.int64) * denom - rows[:len(self.start)]) // denom
                self.lower = np.maximum(self.lower, m).tolist()
                return


#: Odd 64-bit multipliers of the linear hashes (fixed: hashes are reproducible run to run).
_HASH_MULTIPLIERS = np.random.default_rng(0x5EED).integers(0, 1 << 63, size=4096, dtype=np.uint64) * 2 + 1


def linear_hash(columns: np.ndarray) -> np.ndarray:
    """``sum_j columns[:, j] * c_j`` modulo 2**64 (uint64, shape (k,)) for int64 ``columns`` (k, m).

    The hash is linear, so when firing adds a constant to every column exactly (the
    codecs' words), it adds ``linear_hash(delta)`` to the hash: successors' hashes cost
    one addition. It is not injective: the engine checks equal hashes on the keys.
    """
    k, m = columns.shape
    if m > _HASH_MULTIPLIERS.shape[0]:  # pragma: no cover - fields are packed into few words
        raise ValueError(f"{m} hash columns, at most {_HASH_MULTIPLIERS.shape[0]}")
    out = np.zeros(k, dtype=np.uint64)
    for j in range(m):
        out += np.ascontiguousarray(columns[:, j], dtype=np.int64).view(np.uint64) * _HASH_MULTIPLIERS[j]
    return out


#: Width of the pieces words are cut into for hashing (see :class:`_Pieces`).
PIECE_BITS = 21


class _Pieces:
    """Words cut into pieces of at most ``PIECE_BITS`` bits at field boundaries, for hashing.

    A multiplier spreads a piece's low bits over the whole 64-bit product, but a field at
    bit 60 of a word would keep only 4 bits of its multiplier: hashing whole words collides
    often. Pieces start at a field, so firing changes each piece by a constant (fields never
    overflow) and the hash of the pieces stays linear.
    """

    def __init__(self, word: list[int], shift: list[int], bits: list[int], incidence: np.ndarray) -> None:
        cuts: list[tuple[int, int, int]] = []  # (word column, first bit, width) per piece
        piece_of: list[int] = []
        offset: list[int] = []
        for w, sh, b in zip(word, shift, bits, strict=True):
            if not cuts or cuts[-1][0] != w or sh + b - cuts[-1][1] > PIECE_BITS:
                cuts.append((w, sh, 0))
            col, first, _ = cuts[-1]
            cuts[-1] = (col, first, sh + b - first)
            piece_of.append(len(cuts) - 1)
            offset.append(sh - first)
        self.cuts = cuts
        delta = np.zeros((incidence.shape[0], len(cuts)), dtype=np.int64)
        for t, row in enumerate(np.asarray(incidence).tolist()):
            for p, c in enumerate(row):
                if c:
                    delta[t, piece_of[p]] += int(c) << offset[p]
        self.delta_hash = linear_hash(delta)

    def hash(self, words: np.ndarray) -> np.ndarray:
        """Hash of markings given as their words, int64 of shape (k, n_words)."""
        cols = np.empty((words.shape[0], len(self.cuts)), dtype=np.int64)
        for j, (w, first, width) in enumerate(self.cuts):
            cols[:, j] = (words[:, w] >> first) & ((1 << width) - 1)
        return linear_hash(cols)


class _AdditiveCodec:
    """Codecs whose key is linear in the marking: firing adds a per-transition delta key."""

    bits: list[int]
    delta: np.ndarray

    def successors(self, keys: np.ndarray, src: np.ndarray, trans: np.ndarray) -> np.ndarray:
        return keys[src] + self.delta[trans]

    def fire(self, keys: np.ndarray, t: int) -> np.ndarray:
        """Keys after firing transition ``t`` in every marking of ``keys`` (all enabling it)."""
        return keys + self.delta[t]

    def row_dtype(self) -> np.dtype:
        """The narrowest signed integer type that holds every field."""
        return _dtype_for((1 << max(self.bits)) - 1)


class PackedCodec(_AdditiveCodec):
    """Markings packed into int64 codes, ``bits[p]`` bits per place.

    ``guaranteed[p]`` is True when the place's bound is known to fit its field, so the
    engine need not check it for overflow.
    """

    kind = "packed"
    canonical = True  # key order: markings compared from the last place to the first
    key_dtype = np.dtype(np.int64)
    exact_hash = True  # the hash is the key itself: equal hashes are equal markings

    def __init__(self, incidence: np.ndarray, bits: list[int], guaranteed: list[bool]) -> None:
        self.incidence = incidence
        self.bits = [max(1, int(b)) for b in bits]
        self.guaranteed = list(guaranteed)
        shifts, total = [], 0
        for b in self.bits:
            shifts.append(total)
            total += b
        if total > MAX_PACKED_BITS:
            raise ValueError("fields exceed 63 bits")
        self.total_bits = total
        self.shift = np.array(shifts, dtype=np.int64)
        self.fieldmax = [(1 << b) - 1 for b in self.bits]
        self.mask = np.array(self.fieldmax, dtype=np.int64)
        deltas = []
        for row in np.asarray(incidence).tolist():
            d = sum(int(c) << s for c, s in zip(row, shifts, strict=True)) % (1 << 64)
            deltas.append(d - (1 << 64) if d >= 1 << 63 else d)
        self.delta = np.array(deltas, dtype=np.int64)
        self.delta_hash = self.delta.view(np.uint64)

    def hash(self, keys: np.ndarray) -> np.ndarray:
        """The keys' bits as uint64 (same order as the keys: codes are non-negative)."""
        return keys.view(np.uint64)

    def encode(self, rows: np.ndarray) -> np.ndarray:
        rows = np.asarray(rows)
        keys = np.zeros(rows.shape[0], dtype=np.int64)
        for p, s in enumerate(self.shift.tolist()):
            keys |= rows[:, p].astype(np.int64) << s
        return keys

    def column(self, keys: np.ndarray, p: int) -> np.ndarray:
        return (keys >> int(self.shift[p])) & int(self.mask[p])

    def decode(self, keys: np.ndarray, dtype: npt.DTypeLike = np.int64, chunk: int = 1 << 18) -> np.ndarray:
        n_p = len(self.bits)
        out = np.empty((keys.shape[0], n_p), dtype=dtype)
        for lo in range(0, keys.shape[0], chunk):
            block = keys[lo:lo + chunk, None]
            out[lo:lo + chunk] = (block >> self.shift) & self.mask
        return out

    def widened(self, needs: dict[int, int]) -> Codec:
        """A codec whose field ``p`` holds at least ``needs[p]``; a RowCodec past 63 bits."""
        bits = list(self.bits)
        for p, value in needs.items():
            bits[p] = max(bits[p] + 1, int(value).bit_length() + 1)
        return codec_for(self.incidence, bits, self.guaranteed)


class PairCodec(_AdditiveCodec):
    """Markings packed into two words of at most 52 bits, held exactly as one complex128.

    A float64 holds every integer below 2**53 exactly, and numpy sorts, searches and
    compares complex numbers lexicographically (real part, then imaginary part), so a
    complex128 whose real and imaginary parts are the two packed words is an exact,
    sortable 104-bit key; firing still adds a constant (a complex delta). Places
    ``[0, split)`` are packed in the imaginary part and the rest in the real part, so
    that keys sort in the canonical order of :class:`PackedCodec` (markings compared
    from the last place to the first).
    """

    kind = "pair"
    canonical = True
    key_dtype = np.dtype(np.complex128)
    exact_hash = False

    def __init__(self, incidence: np.ndarray, bits: list[int], guaranteed: list[bool], split: int) -> None:
        self.incidence = incidence
        self.bits = [max(1, int(b)) for b in bits]
        self.guaranteed = list(guaranteed)
        self.split = split  # places [0, split) in the imaginary (low) word, the rest in the real one
        shifts, total = [], 0
        for p, b in enumerate(self.bits):
            if p == split:
                total = 0
            shifts.append(total)
            total += b
        self.shift = np.array(shifts, dtype=np.int64)
        self.fieldmax = [(1 << b) - 1 for b in self.bits]
        self.mask = np.array(self.fieldmax, dtype=np.int64)
        deltas = []
        for row in np.asarray(incidence).tolist():
            re = sum(int(c) << s for c, s in zip(row[:split], shifts[:split], strict=True))
            im = sum(int(c) << s for c, s in zip(row[split:], shifts[split:], strict=True))
            deltas.append(complex(im, re))
        self.delta = np.array(deltas, dtype=np.complex128)
        self._pieces = _Pieces([int(p >= split) for p in range(len(self.bits))], shifts, self.bits, incidence)
        self.delta_hash = self._pieces.delta_hash

    def hash(self, keys: np.ndarray) -> np.ndarray:
        """Linear hash of the fields (uint64, shape (k,)); firing adds ``delta_hash[t]``."""
        return self._pieces.hash(self.native_words(keys))

    def native_words(self, keys: np.ndarray) -> np.ndarray:
        """The keys' two words as int64, shape (k, 2): the imaginary (places before ``split``), then the real."""
        return np.stack([keys.imag.astype(np.int64), keys.real.astype(np.int64)], axis=1)

    def _word(self, keys: np.ndarray, p: int) -> np.ndarray:
        return (keys.imag if p < self.split else keys.real).astype(np.int64)

    def encode(self, rows: np.ndarray) -> np.ndarray:
        rows = np.asarray(rows)
        words = [np.zeros(rows.shape[0], dtype=np.int64), np.zeros(rows.shape[0], dtype=np.int64)]
        for p, s in enumerate(self.shift.tolist()):
            words[p >= self.split] |= rows[:, p].astype(np.int64) << s
        keys = np.empty(rows.shape[0], dtype=np.complex128)
        keys.imag = words[0]
        keys.real = words[1]
        return keys

    def column(self, keys: np.ndarray, p: int) -> np.ndarray:
        return (self._word(keys, p) >> int(self.shift[p])) & int(self.mask[p])

    def decode(self, keys: np.ndarray, dtype: npt.DTypeLike = np.int64, chunk: int = 1 << 18) -> np.ndarray:
        n_p, sp = len(self.bits), self.split
        out = np.empty((keys.shape[0], n_p), dtype=dtype)
        for lo in range(0, keys.shape[0], chunk):
            block = keys[lo:lo + chunk]
            low = block.imag.astype(np.int64)[:, None]
            high = block.real.astype(np.int64)[:, None]
            out[lo:lo + chunk, :sp] = (low >> self.shift[:sp]) & self.mask[:sp]
            out[lo:lo + chunk, sp:] = (high >> self.shift[sp:]) & self.mask[sp:]
        return out

    def widened(self, needs: dict[int, int]) -> Codec:
        bits = list(self.bits)
        for p, value in needs.items():
            bits[p] = max(bits[p] + 1, int(value).bit_length() + 1)
        return codec_for(self.incidence, bits, self.guaranteed)


#: Most bits of one word of a :class:`PairCodec` (float64 integers are exact below 2**53).
MAX_PAIR_WORD_BITS = 52


def codec_for(incidence: np.ndarray, bits: list[int], guaranteed: list[bool]) -> Codec:
    """The cheapest codec holding fields of ``bits``: one int64, a complex pair, or byte rows."""
    bits = [max(1, int(b)) for b in bits]
    if sum(bits) <= MAX_PACKED_BITS:
        return PackedCodec(incidence, bits, guaranteed)
    split, acc = 0, 0
    while split < len(bits) and acc + bits[split] <= MAX_PAIR_WORD_BITS:
        acc += bits[split]
        split += 1
    if sum(bits[split:]) <= MAX_PAIR_WORD_BITS:
        return PairCodec(incidence, bits, guaranteed, split)
    if max(bits) <= MAX_WORD_BITS:
        return WordsCodec(incidence, bits, guaranteed)
    return RowCodec(incidence, _dtype_for((1 << max(bits)) - 1), guaranteed)


def _dtype_for(value: int) -> np.dtype:
    for dt in _ROW_DTYPES:
        if value <= np.iinfo(dt).max:
            return np.dtype(dt)
    from .errors import CountOverflowError

    raise CountOverflowError(
        "a reachable marking holds more than 2**63 - 1 tokens in a place, past the explorer's "
        f"64-bit counts (a field of up to {value} was asked for; the engine takes counts up to 2**62)")


class RowCodec:
    """Markings as rows of one small integer type; the row's bytes are the key."""

    kind = "rows"
    canonical = False  # byte order is not the canonical order: the engine re-sorts

    def __init__(self, incidence: np.ndarray, dtype: np.dtype, guaranteed: list[bool]) -> None:
        self.incidence = incidence
        self.dtype = np.dtype(dtype)
        self.n_p = incidence.shape[1]
        self.guaranteed = list(guaranteed)
        self.key_dtype = np.dtype((np.void, self.dtype.itemsize * max(self.n_p, 1)))
        top = int(np.iinfo(self.dtype).max)
        self.fieldmax = [top] * self.n_p
        self.delta_rows = np.asarray(incidence).astype(self.dtype)
        self.delta_hash = linear_hash(np.asarray(incidence, dtype=np.int64).reshape(-1, self.n_p))

    exact_hash = False

    def hash(self, keys: np.ndarray) -> np.ndarray:
        """Linear hash of the rows (uint64, shape (k,)); firing adds ``delta_hash[t]``."""
        return linear_hash(self._rows(keys).astype(np.int64))

    def encode(self, rows: np.ndarray) -> np.ndarray:
        rows = np.ascontiguousarray(np.asarray(rows).astype(self.dtype).reshape(-1, self.n_p))
        if self.n_p == 0:
            return np.zeros(rows.shape[0], dtype=self.key_dtype)
        return rows.view(self.key_dtype).ravel()

    def _rows(self, keys: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(keys).view(self.dtype).reshape(-1, self.n_p)

    def column(self, keys: np.ndarray, p: int) -> np.ndarray:
        return self._rows(keys)[:, p]

    def decode(self, keys: np.ndarray, dtype: npt.DTypeLike | None = None, chunk: int = 0) -> np.ndarray:
        rows = self._rows(keys)
        return rows.copy() if dtype is None or np.dtype(dtype) == self.dtype else rows.astype(dtype)

    def successors(self, keys: np.ndarray, src: np.ndarray, trans: np.ndarray) -> np.ndarray:
        return self.encode(self._rows(keys)[src] + self.delta_rows[trans])

    def fire(self, keys: np.ndarray, t: int) -> np.ndarray:
        """Keys after firing transition ``t`` in every marking of ``keys`` (all enabling it)."""
        return self.encode(self._rows(keys) + self.delta_rows[t])

    def row_dtype(self) -> np.dtype:
        return self.dtype

    def widened(self, needs: dict[int, int]) -> RowCodec:
        top = max(int(v) for v in needs.values())
        new = _dtype_for(max(top, int(np.iinfo(self.dtype).max) + 1))
        return RowCodec(self.incidence, new, self.guaranteed)


#: Most bits of one word of a :class:`WordsCodec` (sums of a field and a delta stay in int64).
MAX_WORD_BITS = 62


class WordsCodec:
    """Markings packed into ``n_words`` words of at most 62 bits, as one big-endian void key.

    Places fill words in index order (``word[p]``, ``shift[p]``); word ``n_words - 1``
    holds the last places and is stored first, each word big-endian, so comparing keys
    byte by byte compares markings from the last place to the first (canonical order).
    Fields never straddle words, so firing adds ``delta[t, w]`` to each word exactly.
    """

    kind = "words"
    canonical = True
    exact_hash = False

    def __init__(self, incidence: np.ndarray, bits: list[int], guaranteed: list[bool]) -> None:
        self.incidence = incidence
        self.bits = [max(1, int(b)) for b in bits]
        self.guaranteed = list(guaranteed)
        word, shift, w, used = [], [], 0, 0
        for b in self.bits:
            if used + b > MAX_WORD_BITS:
                w, used = w + 1, 0
            word.append(w)
            shift.append(used)
            used += b
        self.n_words = w + 1
        self.word = np.array(word, dtype=np.int64)
        self.col = self.n_words - 1 - self.word  # column of each place's word in the stored layout
        self.shift = np.array(shift, dtype=np.int64)
        self.fieldmax = [(1 << b) - 1 for b in self.bits]
        self.mask = np.array(self.fieldmax, dtype=np.int64)
        self.key_dtype = np.dtype((np.void, 8 * self.n_words))
        delta = np.zeros((incidence.shape[0], self.n_words), dtype=np.int64)
        for t, row in enumerate(np.asarray(incidence).tolist()):
            for p, c in enumerate(row):
                if c:
                    delta[t, self.col[p]] += int(c) << int(self.shift[p])
        self.delta = delta.astype(">i8")
        self.delta_native = delta
        self._pieces = _Pieces(self.col.tolist(), shift, self.bits, incidence)
        self.delta_hash = self._pieces.delta_hash

    def hash(self, keys: np.ndarray) -> np.ndarray:
        """Linear hash of the fields (uint64, shape (k,)); firing adds ``delta_hash[t]``."""
        return self._pieces.hash(self.native_words(keys))

    def _words(self, keys: np.ndarray) -> np.ndarray:
        """The stored words, shape (k, n_words), big-endian int64, most significant first."""
        return np.ascontiguousarray(keys).view(">i8").reshape(-1, self.n_words)

    def _keys(self, words: np.ndarray) -> np.ndarray:
        return np.ascontiguousarray(words, dtype=">i8").view(self.key_dtype).ravel()

    def encode(self, rows: np.ndarray) -> np.ndarray:
        rows = np.asarray(rows)
        words = np.zeros((rows.shape[0], self.n_words), dtype=np.int64)
        for p in range(len(self.bits)):
            words[:, self.col[p]] |= rows[:, p].astype(np.int64) << int(self.shift[p])
        return self._keys(words)

    def column(self, keys: np.ndarray, p: int) -> np.ndarray:
        w = self._words(keys)[:, int(self.col[p])].astype(np.int64)
        return (w >> int(self.shift[p])) & int(self.mask[p])

    def columns(self, keys: np.ndarray, places: list[int]) -> dict[int, np.ndarray]:
        """``{p: column(keys, p)}`` for many places, the words byte-swapped once."""
        rows = self.native_words(keys).T.copy()  # (n_words, k), each row contiguous
        return {p: (rows[int(self.col[p])] >> int(self.shift[p])) & int(self.mask[p]) for p in places}

    def native_words(self, keys: np.ndarray) -> np.ndarray:
        """The keys' words as native int64, shape (k, n_words) (firing adds ``delta_native[t]``)."""
        return self._words(keys).astype(np.int64)

    def keys_of_words(self, words: np.ndarray) -> np.ndarray:
        """Keys of native int64 words of shape (k, n_words)."""
        return self._keys(words)

    def decode(self, keys: np.ndarray, dtype: npt.DTypeLike = np.int64, chunk: int = 1 << 15) -> np.ndarray:
        n_p = len(self.bits)
        out = np.empty((keys.shape[0], n_p), dtype=dtype)
        one_bit = max(self.bits) == 1  # safe nets: one bit a place, unpacked in bulk
        runs = self._bit_runs() if one_bit else []
        for lo in range(0, keys.shape[0], chunk):
            words = self._words(keys[lo:lo + chunk]).astype("<i8")
            if one_bit:
                bits = np.unpackbits(words.view(np.uint8), axis=1, bitorder="little")
                block = out[lo:lo + chunk]
                for first, last, at in runs:  # each word's places are consecutive bits
                    block[:, first:last] = bits[:, at:at + last - first]
            else:
                out[lo:lo + chunk] = (words[:, self.col] >> self.shift) & self.mask
        return out

    def _bit_runs(self) -> list[tuple[int, int, int]]:
        """``(first place, end place, first bit)`` per word, bits of the little-endian unpacked words."""
        runs = []
        for w in range(self.n_words):
            places = np.flatnonzero(self.word == w)
            if places.size:
                first = int(places[0])
                runs.append((first, int(places[-1]) + 1, int(self.col[first]) * 64 + int(self.shift[first])))
        return runs

    def successors(self, keys: np.ndarray, src: np.ndarray, trans: np.ndarray) -> np.ndarray:
        return self._keys(self._words(keys)[src] + self.delta[trans])

    def fire(self, keys: np.ndarray, t: int) -> np.ndarray:
        """Keys after firing transition ``t`` in every marking of ``keys`` (all enabling it)."""
        return self._keys(self._words(keys) + self.delta[t])

    def row_dtype(self) -> np.dtype:
        return _dtype_for((1 << max(self.bits)) - 1)

    def widened(self, needs: dict[int, int]) -> Codec:
        bits = list(self.bits)
        for p, value in needs.items():
            bits[p] = max(bits[p] + 1, int(value).bit_length() + 1)
        return codec_for(self.incidence, bits, self.guaranteed)


#: Any of the codecs (they share encode, decode, column, fire, widened and the field tables).
Codec = PackedCodec | PairCodec | WordsCodec | RowCodec


def make_codec(net: PetriNet, start: np.ndarray, bounds: list[int | None]) -> Codec:
    """The narrowest codec for ``bounds`` (None: unknown, start narrow and widen on demand)."""
    bits, guaranteed = [], []
    for b, s in zip(bounds, start.tolist(), strict=True):
        if b is None:
            bits.append(max(int(s).bit_length() + 1, 3))
            guaranteed.append(False)
        else:
            bits.append(max(int(b).bit_length(), 1))
            guaranteed.append(True)
    incidence = np.asarray(net.incidence_matrix, dtype=np.int64)
    return codec_for(incidence, bits, guaranteed)


def recode(keys: np.ndarray, old: Codec, new: Codec) -> np.ndarray:
    """``keys`` of codec ``old`` as keys of codec ``new``."""
    if keys.shape[0] == 0:
        return np.zeros(0, dtype=new.key_dtype)
    return new.encode(old.decode(keys, np.int64))
