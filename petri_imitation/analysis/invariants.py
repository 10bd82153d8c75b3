"""Structural invariants: P- and T-semiflows, conservativeness, structural boundedness, LP bounds.

Semiflows are computed exactly over the integers by the Farkas algorithm in its
double-description form (Martínez & Silva 1982; Colom & Silva 1991): the identity
is appended to the incidence matrix, one column is eliminated at a time by
non-negative combinations of rows with opposite signs, and only pairs that pass the
combinatorial adjacency test are combined (no other row has its support inside the
union of the pair's supports). The rows kept are then exactly the minimal-support
semiflows of the columns eliminated so far, each normalised by the gcd of its
entries. No floating point is involved; entries are int64 while small and Python
ints beyond. The adjacency test works on bit-packed supports (uint64 words): for each
row of the smaller side, a few of every other row's variables outside it are looked
up in bitmaps of the other side, and only the pairs passing get the full subset test.

The LP-based checks (conservative, structurally bounded, place bounds) use
``scipy.optimize.linprog`` (HiGHS); each LP answer that claims a certificate is
turned into integers and verified exactly before it is returned.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, overload

import numpy as np

from ..petrinet.net import MarkingLike, PetriNet
from ._quiet import native_stdout_to_stderr
from .errors import AnalysisError

__all__ = [
    "Semiflow", "SemiflowResult", "p_semiflows", "t_semiflows", "ConservativeResult",
    "is_conservative", "StructuralBoundednessResult", "structurally_bounded", "place_bounds_lp",
]


@dataclass(frozen=True)
class Semiflow:
    """A minimal-support semiflow: a non-negative integer vector with ``y^T C = 0`` (P) or ``C^T x = 0`` (T).

    ``vector`` holds only the positive entries ``{node_id: weight}``; ``kind`` is
    ``"P"`` or ``"T"``. A P-semiflow's weighted token sum is the same in every
    reachable marking (:meth:`value`); a T-semiflow is a firing-count vector that
    reproduces any marking it is fired from.
    """

    vector: dict[str, int]
    kind: str

    @property
    def support(self) -> frozenset[str]:
        """Ids with a positive entry."""
        return frozenset(self.vector)

    def value(self, marking: Mapping[str, int] | Sequence[int], net: PetriNet | None = None) -> int:
        """The weighted sum ``y . m`` of a marking (P-semiflows); a sequence needs ``net`` for the order."""
        if self.kind != "P":
            raise AnalysisError("value() is defined for P-semiflows only")
        if not isinstance(marking, Mapping):
            if net is None:
                raise AnalysisError("a marking vector needs the net to know the place order")
            marking = dict(zip(net.place_ids, net.marking(marking).tokens, strict=True))
        return sum(w * int(marking.get(p, 0)) for p, w in self.vector.items())

    def __str__(self) -> str:
        return " + ".join(f"{w} {p}" if w != 1 else p for p, w in self.vector.items())


@dataclass(frozen=True)
class SemiflowResult(Sequence[Semiflow]):
    """The minimal semiflows found, with ``complete`` (all of them) and ``stop_reason``.

    When a limit stopped the computation, the semiflows returned are still exact
    minimal-support semiflows, but others may exist; ``stop_reason`` is
    ``"max_seconds"``, ``"max_semiflows"`` or ``"max_bytes"`` and ``detail`` says it in words.
    """

    semiflows: tuple[Semiflow, ...]
    kind: str
    complete: bool
    stop_reason: str | None = None
    seconds: float = 0.0
    #: What stopped the computation, in words (None when complete).
    detail: str | None = None

    def __len__(self) -> int:
        return len(self.semiflows)

    @overload
    def __getitem__(self, i: int) -> Semiflow: ...
    @overload
    def __getitem__(self, i: slice) -> tuple[Semiflow, ...]: ...

    def __getitem__(self, i: int | slice) -> Semiflow | tuple[Semiflow, ...]:
        return self.semiflows[i]

    def __iter__(self) -> Iterator[Semiflow]:
        return iter(self.semiflows)

    @property
    def covered(self) -> frozenset[str]:
        """Union of the supports: the nodes covered by some semiflow."""
        out: set[str] = set()
        for s in self.semiflows:
            out |= s.support
        return frozenset(out)


# ---------------------------------------------------------------------- Farkas
_SMALL = 1 << 40  # int64 rows are combined as a*r + b*s; keep |entries| below this

#: Default limit on the Farkas tableau's working memory, bytes (see :func:`p_semiflows`).
DEFAULT_MAX_BYTES = 512 * 2**20
#: Working bytes per tableau cell: the int64 tableau with room to grow (and its copy while it grows), the
#: supports, the step's new rows. Measured: 17 on a 2,000-place chain, 19 on an exploding net, with float32
#: supports; the bit-packed ones take an eighth of a byte a variable, so the figure is kept as a safe bound.
_BYTES_PER_CELL = 32
_BYTES_PER_OBJECT_CELL = 80  # once entries outgrow int64 they are Python ints
#: uint64 words of one batch of the adjacency test's key look-ups (a few ms): the deadline is checked between batches.
_PAIR_WORK = 1_000_000
#: Steps whose (rows x pairs x words) is at most this test all pairs at once (a few ms, a few MB).
_FEW_PAIRS = 1_000_000
#: Variables of a row looked up before the full subset test (each one a gather of the other side's bitmaps).
_KEYS = 2
#: Cells of one batch of new rows: the deadline is checked between batches.
_COMBINE_CELLS = 2_000_000


@dataclass
class _Budget:
    """The limits of one Farkas run: a wall-clock deadline, tableau rows, tableau bytes."""

    deadline: float | None
    max_rows: int | None
    max_bytes: int | None

    def late(self) -> bool:
        return self.deadline is not None and time.perf_counter() > self.deadline

    def max_cells(self, dtype: np.dtype) -> int | None:
        if self.max_bytes is None:
            return None
        per_cell = _BYTES_PER_OBJECT_CELL if dtype.kind == "O" else _BYTES_PER_CELL
        return self.max_bytes // per_cell

    def room(self, kept: int, columns: int, dtype: np.dtype) -> tuple[int | None, str]:
        """How many new rows one step may add to ``kept`` rows of ``columns`` cells, and the limit that says so."""
        room, reason = None, "max_semiflows"
        if self.max_rows is not None:
            room = self.max_rows - kept
        cells = self.max_cells(dtype)
        if cells is not None:
            by_bytes = cells // max(columns, 1) - kept
            if room is None or by_bytes < room:
                room, reason = by_bytes, "max_bytes"
        return room, reason


class _Tableau:
    """The Farkas tableau ``[Y | A Y]`` in a row buffer: the live rows are ``buf[:m]``, shape (m, n + k).

    The first n columns are the combinations ``Y``; ``active`` marks the columns of ``A Y``
    not yet eliminated (an eliminated column is zero in every live row). A step removes the
    rows it combined and adds the combinations in place, so it costs the rows it touches, not
    the whole tableau; the per-column sign counts (``npos``, ``nneg``) and the supports of ``Y``
    (``supp``, bit-packed: shape (m, W) uint64, variable ``i`` is bit ``i % 64`` of word ``i // 64``,
    for the adjacency test) are kept up to date alongside.
    """

    def __init__(self, full: np.ndarray, n: int) -> None:
        self.buf = full
        self.m = full.shape[0]
        self.n = n
        self.active = np.ones(full.shape[1] - n, dtype=bool)
        self.npos = (full[:, n:] > 0).sum(axis=0)
        self.nneg = (full[:, n:] < 0).sum(axis=0)
        self.supp = _pack(full[:, :n])
        #: Columns eliminated so far.
        self.eliminated = 0

    @property
    def rows(self) -> np.ndarray:
        return self.buf[:self.m]

    def finished_rows(self) -> np.ndarray:
        """Rows of ``Y`` that are zero on every column not yet eliminated: semiflows of the whole system."""
        rows = self.rows
        rem = rows[:, self.n:][:, self.active]
        done = ~(rem != 0).any(axis=1) if rem.shape[1] else np.ones(self.m, dtype=bool)
        return rows[done, :self.n]

    def pick_column(self) -> int:
        """The active column whose elimination adds the fewest rows (``npos * nneg - npos - nneg``)."""
        score = self.npos * self.nneg - self.npos - self.nneg
        score[~self.active] = np.iinfo(np.int64).max
        return int(np.argmin(score))

    def replace(self, dead: np.ndarray, parts: list[np.ndarray]) -> None:
        """Remove the live rows ``dead`` (indices) and add the rows of ``parts`` (the new rows, in batches)."""
        self._count(self.buf[dead], -1)
        for part in parts:
            self._count(part, 1)
        if any(part.dtype.kind == "O" for part in parts) and self.buf.dtype.kind != "O":
            self.buf = self.buf.astype(object)
        slots = dead
        for part in parts:
            fill = min(len(slots), len(part))
            self._put(slots[:fill], part[:fill])
            slots = slots[fill:]
            if len(part) > fill:
                self._append(part[fill:])
        if len(slots):
            self._drop(slots)

    def _count(self, rows: np.ndarray, sign: int) -> None:
        rem = rows[:, self.n:]
        self.npos += sign * (rem > 0).sum(axis=0)
        self.nneg += sign * (rem < 0).sum(axis=0)

    def _put(self, slots: np.ndarray, rows: np.ndarray) -> None:
        self.buf[slots] = rows
        self.supp[slots] = _pack(rows[:, :self.n])

    def _append(self, rows: np.ndarray) -> None:
        need = self.m + len(rows)
        if need > self.buf.shape[0]:
            capacity = max(need, self.buf.shape[0] * 3 // 2)
            buf = np.empty((capacity, self.buf.shape[1]), dtype=self.buf.dtype)
            buf[:self.m] = self.buf[:self.m]
            supp = np.empty((capacity, self.supp.shape[1]), dtype=self.supp.dtype)
            supp[:self.m] = self.supp[:self.m]
            self.buf, self.supp = buf, supp
        self.buf[self.m:need] = rows
        self.supp[self.m:need] = _pack(rows[:, :self.n])
        self.m = need

    def _drop(self, holes: np.ndarray) -> None:
        """Remove the live rows ``holes``: the last live rows move into those before the new end."""
        end = self.m - len(holes)
        tail = np.arange(end, self.m)
        movers = tail[~np.isin(tail, holes)]
        front = holes[holes < end]
        self.buf[front] = self.buf[movers]
        self.supp[front] = self.supp[movers]
        self.m = end

    def settle(self) -> None:
        """After a step: back to int64 when entries allow; drop eliminated columns once they are half."""
        if self.buf.dtype.kind == "O" and np.abs(self.rows).max(initial=0) < _SMALL:
            self.buf = self.rows.astype(np.int64)
            self.supp = self.supp[:self.m]
        inactive = int((~self.active).sum())
        if inactive >= max(64, int(self.active.sum())):
            keep = np.concatenate([np.arange(self.n), self.n + np.flatnonzero(self.active)])
            self.buf = self.rows[:, keep]
            self.supp = self.supp[:self.m]
            self.npos, self.nneg = self.npos[self.active], self.nneg[self.active]
            self.active = np.ones(len(keep) - self.n, dtype=bool)


def _farkas(
    a: np.ndarray,
    *,
    max_rows: int | None,
    max_seconds: float | None,
    max_bytes: int | None = DEFAULT_MAX_BYTES,
) -> tuple[np.ndarray, bool, str | None, str | None]:
    """Minimal-support non-negative integer ``y`` with ``y^T a = 0``; rows of ``y`` returned.

    ``a`` has shape (n, k): one row per variable. Returns (Y of shape (m, n), complete, stop_reason,
    detail): the reason is ``"max_seconds"`` (checked between and inside elimination steps, per
    batch of row pairs), ``"max_semiflows"`` (a step would keep more than ``max_rows`` rows) or
    ``"max_bytes"`` (the tableau would need more working memory than ``max_bytes``).
    """
    t0 = time.perf_counter()
    budget = _Budget(None if max_seconds is None else t0 + max_seconds, max_rows, max_bytes)
    n = a.shape[0]
    rem = _distinct_columns(a)
    cells = budget.max_cells(np.dtype(np.int64))
    if cells is not None and n * (n + rem.shape[1]) > cells:
        need = n * (n + rem.shape[1]) * _BYTES_PER_CELL
        return np.zeros((0, n), dtype=np.int64), False, "max_bytes", (
            f"not computed: the Farkas tableau of {n:,} x {n + rem.shape[1]:,} cells needs about "
            f"{need / 2**20:,.0f} MB of working memory, over max_bytes = {_mb(max_bytes)}")
    tab = _Tableau(np.concatenate([np.eye(n, dtype=np.int64), rem], axis=1), n)
    columns = rem.shape[1]
    while tab.active.any():
        stop = "max_seconds" if budget.late() else _eliminate_one(tab, budget)
        if stop is not None:
            return tab.finished_rows(), False, stop, _stop_detail(stop, tab, columns, budget, t0)
    return tab.rows[:, :n], True, None, None


def _mb(max_bytes: int | None) -> str:
    return "none" if max_bytes is None else f"{max_bytes / 2**20:,.0f} MB"


def _stop_detail(reason: str, tab: _Tableau, columns: int, budget: _Budget, t0: float) -> str:
    """The words for a stop: which limit, after how much of the elimination."""
    where = f"after {tab.eliminated:,} of {columns:,} elimination steps, with {tab.m:,} rows"
    if reason == "max_seconds":
        return f"stopped by the time limit after {time.perf_counter() - t0:.2f} s, {where}"
    if reason == "max_semiflows":
        return f"stopped {where}: the next step would keep more than max_semiflows = {budget.max_rows:,} rows"
    return (f"stopped {where}: the next step's tableau would need more working memory than "
            f"max_bytes = {_mb(budget.max_bytes)}")


def _eliminate_one(tab: _Tableau, budget: _Budget) -> str | None:
    """Eliminate one column of ``tab`` in place; a stop reason (``tab`` unchanged) when a limit is hit."""
    j = tab.pick_column()
    rows = tab.rows
    col = rows[:, tab.n + j].copy()
    pos, neg = np.flatnonzero(col > 0), np.flatnonzero(col < 0)
    room, reason = budget.room(tab.m - len(pos) - len(neg), rows.shape[1], rows.dtype)
    if budget.late():
        return "max_seconds"
    pairs, stop = _adjacent_pairs(tab.supp[:tab.m], pos, neg, budget, room, reason, tab.eliminated)
    if stop is not None:
        return stop
    new = _combine(rows, col, pairs, budget)
    if new is None:
        return "max_seconds"
    tab.replace(np.concatenate([pos, neg]), new)
    tab.active[j] = False
    tab.eliminated += 1
    tab.settle()
    return None


def _distinct_columns(a: np.ndarray) -> np.ndarray:
    """``a`` (int64) without zero columns and duplicate or opposite columns: they add no constraint.

    Works on the non-zero entries only (O(non-zeros)): each column is divided by its gcd and
    signed so that its first non-zero entry is positive, hashed, and equal hashes are checked
    exactly; the first column of each normal form is kept, in the original order.
    """
    n = a.shape[0]
    cols, rows = np.nonzero(np.asarray(a).T)  # column-major: sorted by column, then row
    if len(cols) == 0:
        return np.zeros((n, 0), dtype=np.int64)
    values = np.asarray(a)[rows, cols].astype(np.int64)
    starts = np.flatnonzero(np.r_[True, cols[1:] != cols[:-1]])
    gcds = np.gcd.reduceat(np.abs(values), starts)
    signs = np.where(values[starts] > 0, 1, -1)
    normal = values // np.repeat(gcds * signs, np.diff(np.r_[starts, len(cols)]))
    weights = np.asarray(np.random.default_rng(0).random(size=n), dtype=np.float64)
    hashes: list[float] = np.add.reduceat(weights[rows] * normal, starts).tolist()
    ends = np.r_[starts[1:], len(cols)].tolist()
    seen: dict[float, list[tuple[int, int]]] = {}
    keep: list[int] = []
    for k, (lo, hi) in enumerate(zip(starts.tolist(), ends, strict=True)):
        group = seen.setdefault(hashes[k], [])
        if any(np.array_equal(rows[lo:hi], rows[glo:ghi]) and np.array_equal(normal[lo:hi], normal[glo:ghi])
               for glo, ghi in group):
            continue
        group.append((lo, hi))
        keep.append(int(cols[lo]))
    return np.asarray(a[:, keep], dtype=np.int64).reshape(n, len(keep))


_Pairs = tuple[np.ndarray, np.ndarray]


def _pack(rows: np.ndarray) -> np.ndarray:
    """Supports of ``rows`` (shape (k, n)) bit-packed: shape (k, ceil(n / 64)) uint64, variable i at bit i % 64."""
    k, n = rows.shape
    words = max(1, -(-n // 64))
    bits = np.zeros((k, words * 64), dtype=bool)
    bits[:, :n] = rows != 0
    return np.packbits(bits, axis=1, bitorder="little").view("<u8").reshape(k, words)


def _unpack(words: np.ndarray) -> np.ndarray:
    """The 0/1 matrix of bit-packed supports: shape (k, 64 * W) bool."""
    return np.unpackbits(np.ascontiguousarray(words).view(np.uint8), axis=1, bitorder="little").astype(bool)


def _lowest_bit(words: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index of the lowest set bit of each row of ``words`` (shape (k, W); 0 for a zero row); the words without it."""
    at = np.argmax(words != 0, axis=1)
    rows = np.arange(len(words))
    x = words[rows, at]
    low = x & (~x + np.uint64(1))  # the lowest set bit alone: a power of two, exact in float64
    index = at * 64 + np.log2(np.maximum(low, np.uint64(1)).astype(np.float64)).astype(np.int64)
    rest = words.copy()
    rest[rows, at] = x & ~low
    return index, rest


def _keys(rest: np.ndarray, count: int = _KEYS) -> list[np.ndarray]:
    """``count`` variables of each non-empty support in ``rest``: its lowest (the lowest again for missing ones)."""
    first, rest = _lowest_bit(rest)
    keys = [first]
    for _ in range(count - 1):
        spent = ~rest.any(axis=1)
        key, rest = _lowest_bit(rest)
        keys.append(np.where(spent, first, key))
    return keys


def _partners(
    supp: np.ndarray, s: int, other: np.ndarray, other_t: np.ndarray, by_size: np.ndarray, max_support: int,
    budget: _Budget,
) -> np.ndarray | None:
    """Positions in ``other`` of the rows ``o`` adjacent to row ``s``: no row but s, o has its support in theirs.

    ``supp`` holds the bit-packed supports (m, W); ``other_t`` is ``other``'s supports transposed and
    bit-packed: row v holds the rows of ``other`` that have variable v, shape (64 W, ceil(len(other) / 64));
    ``by_size`` is every row, smallest support first. Pairs whose union has more than ``max_support``
    variables are rejected at once (see :func:`_adjacent_pairs`). A row r lies inside ``supp[s] | supp[o]``
    exactly when ``rest = supp[r] & ~supp[s]`` lies inside ``supp[o]``; a cheap necessary condition is that
    a few variables of ``rest`` (its keys, the rarest in ``other``) are in ``supp[o]``, looked up in
    ``other_t``; only the pairs passing it get the full word test. None when the deadline passes.
    """
    rest = supp & ~supp[s]
    nonempty = rest.any(axis=1)
    if len(nonempty) - int(nonempty.sum()) > 1:  # some row r != s has its support inside s's: none qualifies
        return np.zeros(0, dtype=np.int64)
    size = np.bitwise_count(rest).sum(axis=1)  # variables of each row outside s's support
    blocked = size[other] + int(np.bitwise_count(supp[s]).sum()) > max_support
    # A row lies inside no union once it has more variables outside s than any o has; small ones first (the
    # likeliest to lie inside, blocking o early), in chunks growing from 1,024 rows.
    cand = by_size[(nonempty & (size <= size[other].max()))[by_size]]
    lo, chunk, cap = 0, 1024, max(1, _PAIR_WORK // other_t.shape[1])
    while lo < len(cand):
        if budget.late():
            return None
        if blocked.all():
            break
        rows = cand[lo:lo + chunk]
        lo, chunk = lo + chunk, min(2 * chunk, cap)
        hit = _pack(~blocked[None, :])  # the rows of other still in question, bit-packed like other_t's rows
        for key in _keys(rest[rows]):
            hit = hit & other_t[key]
        ri, wi = np.nonzero(hit)
        hi, bit = np.nonzero(_unpack(hit[ri, wi][:, None]))
        if not _block_inside(rest, supp, rows[ri[hi]], other, wi[hi] * 64 + bit, blocked, budget):
            return None
    return np.flatnonzero(~blocked)


def _block_inside(
    rest: np.ndarray, supp: np.ndarray, r: np.ndarray, other: np.ndarray, oi: np.ndarray, blocked: np.ndarray,
    budget: _Budget,
) -> bool:
    """Set ``blocked[oi]`` where ``rest[r]`` lies inside ``supp[other[oi]]`` (r != that row); False when late."""
    step = max(1, _PAIR_WORK // max(1, rest.shape[1]))
    for lo in range(0, len(r), step):
        if lo and budget.late():
            return False
        rr, oo = r[lo:lo + step], oi[lo:lo + step]
        rr, oo = rr[~blocked[oo]], oo[~blocked[oo]]
        inside = ~(rest[rr] & ~supp[other[oo]]).any(axis=1) & (rr != other[oo])
        blocked[oo[inside]] = True
    return True


def _few_adjacent_pairs(
    supp: np.ndarray, pos: np.ndarray, neg: np.ndarray, max_support: int, room: int | None, reason: str,
) -> tuple[_Pairs, str | None]:
    """:func:`_adjacent_pairs` for a few pairs: every row against every pair's union at once (rows x pairs x words)."""
    p, q = np.repeat(pos, len(neg)), np.tile(neg, len(pos))
    union = supp[p] | supp[q]
    inside = ~(supp[:, None, :] & ~union[None, :, :]).any(axis=2)  # (rows, pairs): p and q are always inside
    ok = (inside.sum(axis=0) == 2) & (np.bitwise_count(union).sum(axis=1) <= max_support)
    if room is not None and int(ok.sum()) > room:
        empty = np.zeros(0, dtype=np.int64)
        return (empty, empty), reason
    return (p[ok], q[ok]), None


def _adjacent_pairs(
    supp: np.ndarray, pos: np.ndarray, neg: np.ndarray, budget: _Budget, room: int | None, reason: str,
    eliminated: int,
) -> tuple[_Pairs, str | None]:
    """Pairs (row of ``pos``, row of ``neg``) whose combination has a minimal support.

    ``supp`` is the bit-packed support matrix (rows x words, uint64). A pair qualifies when no
    other row's support lies inside the union of theirs. The rows of the smaller side are taken
    one at a time against the whole other side (:func:`_partners`). Returns the pairs (two index
    arrays) and None, or a stop reason: ``"max_seconds"`` (checked before every row and batch of
    look-ups) or ``reason`` once more than ``room`` pairs qualify.

    ``eliminated`` (columns eliminated before this one) gives a necessary condition tried first: a
    qualifying union has at most ``eliminated + 2`` variables. Proof: the new row y is a
    minimal-support solution of ``y^T A_J = 0`` for the J = ``eliminated + 1`` columns done after
    this step, with support S the union (both rows are non-negative, combined with positive
    factors). If ``rank(A_J[S]) < |S| - 1``, the left kernel of ``A_J[S]`` holds some z not
    parallel to y with a positive entry; ``y - t z`` for ``t = min(y_i / z_i : z_i > 0)`` is then a
    non-zero, non-negative solution with a smaller support, against minimality. So
    ``|S| - 1 <= rank(A_J[S]) <= |J|``. (Such pairs also fail the subset test: this only saves its work.)
    """
    empty = np.zeros(0, dtype=np.int64)
    if not (len(pos) and len(neg)):
        return (empty, empty), None
    if room is not None and room < 1:
        return (empty, empty), reason
    max_support = eliminated + 2
    if len(pos) * len(neg) * supp.size <= _FEW_PAIRS:
        return _few_adjacent_pairs(supp, pos, neg, max_support, room, reason)
    swap = len(pos) > len(neg)
    fixed, other = (neg, pos) if swap else (pos, neg)
    # Renumber the variables, rarest in ``other`` first: the keys (lowest bits) then pass for few rows of other.
    dense = _unpack(supp)
    order = np.argsort(dense[other].sum(axis=0), kind="stable")
    supp = _pack(dense[:, order])
    other_t = _pack(dense[other][:, order].T)
    by_size = np.argsort(dense.sum(axis=1), kind="stable")
    found_f: list[np.ndarray] = []
    found_o: list[np.ndarray] = []
    count = 0
    for s in fixed.tolist():
        if budget.late():
            return (empty, empty), "max_seconds"
        ok = _partners(supp, s, other, other_t, by_size, max_support, budget)
        if ok is None:
            return (empty, empty), "max_seconds"
        found_f.append(np.full(len(ok), s, dtype=np.int64))
        found_o.append(other[ok])
        count += len(ok)
        if room is not None and count > room:
            return (empty, empty), reason
    f, o = np.concatenate(found_f), np.concatenate(found_o)
    return ((o, f) if swap else (f, o)), None


def _combine(full: np.ndarray, col: np.ndarray, pairs: _Pairs, budget: _Budget) -> list[np.ndarray] | None:
    """The rows ``cn * full[p] + cp * full[q]`` cancelling ``col`` for each pair, normalised.

    Built in batches of about ``_COMBINE_CELLS`` cells (at most a sixteenth of the budget's cells), returned
    as the list of batches; None when the deadline passes between two.
    Switches to Python integers (object arrays) when int64 could overflow.
    """
    p_idx, n_idx = pairs
    max_cells = budget.max_cells(full.dtype)
    cells = _COMBINE_CELLS if max_cells is None else min(_COMBINE_CELLS, max_cells // 16)
    batch = max(1, cells // max(1, full.shape[1]))
    parts = []
    for lo in range(0, len(p_idx), batch):
        if budget.late():
            return None
        parts.append(_combine_batch(full, col, p_idx[lo:lo + batch], n_idx[lo:lo + batch]))
    return parts


def _normalise(rows: np.ndarray) -> np.ndarray:
    """Each row divided by the gcd of its entries."""
    if rows.shape[0] == 0:
        return rows
    if rows.dtype == object:
        out = []
        for r in rows:
            g = 0
            for v in r:
                g = math.gcd(g, int(v))
            out.append([int(v) // g for v in r] if g > 1 else list(r))
        return np.array(out, dtype=object).reshape(rows.shape)
    g = np.gcd.reduce(np.abs(rows), axis=1)
    g[g == 0] = 1
    return rows // g[:, None]


def _combine_batch(full: np.ndarray, col: np.ndarray, p_idx: np.ndarray, n_idx: np.ndarray) -> np.ndarray:
    cp = col[p_idx]
    cn = -col[n_idx]
    if full.dtype != object:
        g = np.gcd(cp, cn)
        cp, cn = cp // g, cn // g
        rows_p, rows_n = full[p_idx], full[n_idx]
        top = max(int(np.abs(rows_p).max(initial=0)), int(np.abs(rows_n).max(initial=0)))
        if top * (int(np.abs(cp).max()) + int(np.abs(cn).max())) < _SMALL:
            return _normalise(cn[:, None] * rows_p + cp[:, None] * rows_n)
        full = full.astype(object)
    cp = np.array([int(v) for v in cp], dtype=object)
    cn = np.array([int(v) for v in cn], dtype=object)
    gg = np.array([math.gcd(int(u), int(v)) for u, v in zip(cp, cn, strict=True)], dtype=object)
    cp, cn = cp // gg, cn // gg
    return _normalise(cn[:, None] * full[p_idx] + cp[:, None] * full[n_idx])


def _semiflows(
    a: np.ndarray, ids: tuple[str, ...], kind: str, max_semiflows: int | None, max_seconds: float | None,
    max_bytes: int | None,
) -> SemiflowResult:
    if max_semiflows is not None and max_semiflows < 1:
        raise AnalysisError(f"max_semiflows must be at least 1, got {max_semiflows}")
    if max_bytes is not None and max_bytes < 1:
        raise AnalysisError(f"max_bytes must be positive, got {max_bytes}")
    t0 = time.perf_counter()
    y, complete, reason, detail = _farkas(a, max_rows=max_semiflows, max_seconds=max_seconds, max_bytes=max_bytes)
    keyed = []
    for row in y:
        nz = np.flatnonzero(row)
        if len(nz):
            keyed.append((nz.tolist(), Semiflow({ids[i]: int(row[i]) for i in nz}, kind)))
    keyed.sort(key=lambda pair: pair[0])  # by support, in node order
    flows = tuple(flow for _, flow in keyed)
    return SemiflowResult(flows, kind, complete, reason, time.perf_counter() - t0, detail)


def p_semiflows(
    net: PetriNet, *, max_semiflows: int | None = 10_000, max_seconds: float | None = 30.0,
    max_bytes: int | None = DEFAULT_MAX_BYTES,
) -> SemiflowResult:
    """The minimal-support P-semiflows of ``net``: ``y >= 0``, ``y != 0``, ``C y = 0`` (C is T x P).

    Parameters
    ----------
    net : PetriNet
    max_semiflows : int or None
        Stop when an intermediate step would keep more rows than this.
    max_seconds : float or None
        Stop after about this much wall-clock time (checked between elimination steps and
        inside each, per batch of row pairs: a few milliseconds of work).
    max_bytes : int or None
        Stop when the elimination tableau (rows x (places + transitions), int64) would need
        more working memory than this, about 32 bytes a cell (80 once entries outgrow int64);
        default 512 MiB. Rows can grow combinatorially: this bounds the memory however they do.

    Returns
    -------
    SemiflowResult
        A sequence of :class:`Semiflow`, with ``complete`` and ``stop_reason``.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> [str(s) for s in p_semiflows(thesis_example_net())]
    ['p1 + p3 + p5', 'p2 + p4 + p5']

    References
    ----------
    J. Martínez, M. Silva, "A simple and fast algorithm to obtain all invariants of a
    generalised Petri net", Application and Theory of Petri Nets (1982).
    J. M. Colom, M. Silva, "Convex geometry and semiflows in P/T nets", Advances in
    Petri Nets 1990, LNCS 483 (1991).
    """
    return _semiflows(net.incidence_matrix.T, net.place_ids, "P", max_semiflows, max_seconds, max_bytes)


def t_semiflows(
    net: PetriNet, *, max_semiflows: int | None = 10_000, max_seconds: float | None = 30.0,
    max_bytes: int | None = DEFAULT_MAX_BYTES,
) -> SemiflowResult:
    """The minimal-support T-semiflows of ``net``: ``x >= 0``, ``x != 0``, ``C^T x = 0``.

    Same algorithm and limits as :func:`p_semiflows`.

    Examples
    --------
    >>> from petri_imitation.petrinet import PetriNet
    >>> net = PetriNet()
    >>> _ = net.add_place("a", tokens=1); _ = net.add_place("b")
    >>> _ = net.add_transition("go"); _ = net.add_transition("back")
    >>> for s, d in [("a", "go"), ("go", "b"), ("b", "back"), ("back", "a")]: _ = net.add_arc(s, d)
    >>> [s.vector for s in t_semiflows(net)]
    [{'go': 1, 'back': 1}]
    """
    return _semiflows(net.incidence_matrix, net.transition_ids, "T", max_semiflows, max_seconds, max_bytes)


# ---------------------------------------------------------------------- LP helpers
def _integer_certificate(x: np.ndarray | None, check: Callable[[list[int]], bool]) -> list[int] | None:
    """Scale an LP solution to positive integers that pass ``check``; None when none found.

    ``x`` is the solver's solution, None when it returned none (then there is no certificate).
    """
    if x is None:
        return None
    x = np.maximum(np.asarray(x, dtype=float), 0.0)
    for denom in (1, 2, 6, 12, 60, 840, 10_000, 1_000_000):
        fr = [Fraction(v).limit_denominator(denom) for v in x]
        lcm = 1
        for f in fr:
            lcm = lcm * f.denominator // math.gcd(lcm, f.denominator)
        ints = [int(f * lcm) for f in fr]
        g = 0
        for v in ints:
            g = math.gcd(g, v)
        if g > 1:
            ints = [v // g for v in ints]
        if check(ints):
            return ints
    return None


def _sparse_incidence(net: PetriNet) -> Any:
    """``C`` (T x P, ``O - I``) as a scipy CSR matrix of int64, built from the arcs (no dense T x P array)."""
    from scipy.sparse import csr_matrix

    t_index, p_index = net.transition_index, net.place_index  # the net's cached index maps
    rows, cols, values = [], [], []
    for arc in net.arcs:
        if net.is_place(arc.source):
            rows.append(t_index(arc.target))
            cols.append(p_index(arc.source))
            values.append(-arc.weight)
        else:
            rows.append(t_index(arc.source))
            cols.append(p_index(arc.target))
            values.append(arc.weight)
    shape = (net.n_transitions, net.n_places)
    m = csr_matrix((np.array(values, dtype=np.int64), (rows, cols)), shape=shape)  # a self-loop's two arcs add up
    m.eliminate_zeros()
    return m


def _exact_product(m: Any, v: list[int]) -> list[int]:
    """``m @ v`` exactly for a CSR matrix ``m`` of int64 and Python ints ``v``: int64 when no sum can
    overflow, Python ints otherwise."""
    top_m = int(np.abs(m.data).max(initial=0)) if m.nnz else 0
    top_v = max((abs(x) for x in v), default=0)
    widest = int(np.diff(m.indptr).max(initial=0)) if m.shape[0] else 0
    if top_m * top_v * max(widest, 1) < 2**62:
        return (m @ np.asarray(v, dtype=np.int64)).tolist()
    data, indices, indptr = m.data.tolist(), m.indices.tolist(), m.indptr.tolist()
    return [sum(data[k] * v[indices[k]] for k in range(indptr[r], indptr[r + 1])) for r in range(m.shape[0])]


@dataclass(frozen=True)
class ConservativeResult:
    """``conservative``: some ``y >= 1`` (integer) has ``C y = 0``; ``weights`` is such a y, verified exactly."""

    conservative: bool
    weights: dict[str, int] | None = None

    def __bool__(self) -> bool:
        return self.conservative


@native_stdout_to_stderr()  # HiGHS prints to C stdout: keep it out of the data
def is_conservative(net: PetriNet) -> ConservativeResult:
    """Whether a P-semiflow with every entry positive exists (the weighted token count is constant).

    Decided by the LP ``min sum(y)`` s.t. ``C y = 0``, ``y >= 1``; the weights are
    scaled to integers and checked exactly.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> r = is_conservative(thesis_example_net())
    >>> r.conservative, r.weights
    (True, {'p1': 1, 'p2': 1, 'p3': 1, 'p4': 1, 'p5': 2})
    """
    from .lp import linprog

    c = _sparse_incidence(net)
    n_p = net.n_places
    if n_p == 0:
        return ConservativeResult(True, {})
    res = linprog(np.ones(n_p), A_eq=c.astype(float) if c.shape[0] else None,
                  b_eq=np.zeros(c.shape[0]) if c.shape[0] else None,
                  bounds=[(1, None)] * n_p, method="highs")
    if res.status == 2:
        return ConservativeResult(False)
    if res.status != 0:
        raise AnalysisError(f"LP solver failed on the conservativeness test: {res.message}")

    def ok(y: list[int]) -> bool:
        return all(v > 0 for v in y) and not any(_exact_product(c, y))

    y = _integer_certificate(res.x, ok)
    if y is None:  # an exact answer from the semiflows instead
        flows = p_semiflows(net, max_seconds=10.0)
        if flows.complete:
            if flows.covered != frozenset(net.place_ids):
                return ConservativeResult(False)
            total = {p: 0 for p in net.place_ids}
            for s in flows:
                for p, w in s.vector.items():
                    total[p] += w
            return ConservativeResult(True, total)
        raise AnalysisError("could not turn the LP's conservativeness certificate into integers")
    return ConservativeResult(True, dict(zip(net.place_ids, y, strict=True)))


@dataclass(frozen=True)
class StructuralBoundednessResult:
    """``bounded``: some integer ``y >= 1`` has ``C y <= 0``, so ``y . m <= y . m0`` for every reachable m.

    ``weights`` is that y (verified exactly), from which ``m(p) <= (y . m0) / y(p)``.
    When not structurally bounded, ``increasing`` is a firing-count vector ``x >= 0``
    with ``C^T x >= 0`` and ``C^T x != 0`` (Farkas alternative; the net is unbounded
    from a marking large enough to fire it). Capacities are ignored (they only bound
    further). ``bounded`` is None when ``max_seconds`` stopped the LP first.
    """

    bounded: bool | None
    weights: dict[str, int] | None = None
    increasing: dict[str, int] | None = None

    def __bool__(self) -> bool:
        return bool(self.bounded)

    def bound(self, place: str, net: PetriNet, marking: MarkingLike | None = None) -> int | None:
        """The bound ``floor(y . m0 / y(p))`` of one place, or None when not structurally bounded."""
        if not self.weights:
            return None
        m0 = net.marking(marking).tokens
        total = sum(self.weights[p] * v for p, v in zip(net.place_ids, m0, strict=True))
        return total // self.weights[place]


@native_stdout_to_stderr()  # HiGHS prints to C stdout: keep it out of the data
def structurally_bounded(net: PetriNet, *, max_seconds: float | None = None) -> StructuralBoundednessResult:
    """Whether ``net`` is bounded from every initial marking (LP, exact verification).

    Examples
    --------
    >>> from petri_imitation.petrinet import PetriNet
    >>> net = PetriNet(); _ = net.add_place("p"); _ = net.add_transition("src"); _ = net.add_arc("src", "p")
    >>> r = structurally_bounded(net)
    >>> r.bounded, r.increasing
    (False, {'src': 1})
    """
    from .lp import linprog

    n_p, n_t = net.n_places, net.n_transitions
    if n_p == 0:
        return StructuralBoundednessResult(True, {})
    if n_t == 0:
        return StructuralBoundednessResult(True, {p: 1 for p in net.place_ids})
    c = _sparse_incidence(net)  # sparse: no dense T x P copy to build or convert, whatever the net's size
    opts: Any = None if max_seconds is None else {"time_limit": max(0.01, max_seconds)}
    res = linprog(np.ones(n_p), A_ub=c.astype(float), b_ub=np.zeros(n_t),
                  bounds=[(1, None)] * n_p, method="highs", options=opts)
    if res.status == 1:  # the time limit: nothing decided
        return StructuralBoundednessResult(None, None)
    if res.status == 0:
        def ok(y: list[int]) -> bool:
            return all(v > 0 for v in y) and all(v <= 0 for v in _exact_product(c, y))

        y = _integer_certificate(res.x, ok)
        if y is not None:
            return StructuralBoundednessResult(True, dict(zip(net.place_ids, y, strict=True)))
        raise AnalysisError("could not turn the LP's boundedness certificate into integers")
    if res.status != 2:
        raise AnalysisError(f"LP solver failed on the structural boundedness test: {res.message}")
    return StructuralBoundednessResult(False, None, _increasing_vector(net, c, opts))


def _increasing_vector(net: PetriNet, c: Any, opts: Any) -> dict[str, int] | None:
    """The Farkas alternative: an integer ``x >= 0`` with ``C^T x >= 0``, ``C^T x != 0`` (checked exactly).

    ``c`` is the sparse incidence matrix (T x P, int64) of :func:`_sparse_incidence`. Called from
    :func:`structurally_bounded` only, whose guard keeps the solver's prints off standard output.
    """
    from scipy.sparse import csr_matrix
    from scipy.sparse import vstack as sparse_vstack

    from .lp import linprog

    n_p, n_t = net.n_places, net.n_transitions
    # alternative: x >= 0, C^T x >= 0, sum(C^T x) >= 1
    ct_int = c.T.tocsr()
    ct = ct_int.astype(float)
    total = csr_matrix(np.asarray(ct.sum(axis=0)).reshape(1, n_t))
    alt = linprog(np.ones(n_t), A_ub=sparse_vstack([-ct, -total], format="csr"),
                  b_ub=np.concatenate([np.zeros(n_p), [-1.0]]), bounds=[(0, None)] * n_t,
                  method="highs", options=opts)
    if alt.status != 0:
        return None

    def ok_x(x: list[int]) -> bool:
        delta = _exact_product(ct_int, x)
        return all(v >= 0 for v in x) and all(d >= 0 for d in delta) and any(delta)

    x = _integer_certificate(alt.x, ok_x)
    return None if x is None else {net.transition_ids[t]: v for t, v in enumerate(x) if v}


@native_stdout_to_stderr()  # HiGHS prints to C stdout: keep it out of the data
def place_bounds_lp(net: PetriNet, marking: MarkingLike | None = None) -> dict[str, int | None]:
    """Upper bounds on the tokens of each place over the reachable markings, from the state equation.

    For each place ``p``, maximise ``m(p)`` subject to ``m = m0 + C^T x``, ``m >= 0``,
    ``m <= K`` where a capacity ``K`` exists, ``x >= 0`` (real). Every reachable
    marking satisfies these constraints, so the optimum bounds ``m(p)``. The solver works
    in floating point; its answer is not trusted: the bound returned is ``floor(m0(p) +
    b . y)`` for the solver's dual ``y`` turned into rationals and checked exactly to be
    dual feasible (``y >= 0``, ``A^T y >= c_p``), which makes it a proved bound whatever
    rounding the solver did. None when the LP is unbounded, the solver failed, or no
    checked dual was found (then the capacity, if any).

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> place_bounds_lp(thesis_example_net())
    {'p1': 1, 'p2': 1, 'p3': 1, 'p4': 1, 'p5': 1}
    """
    from .lp import linprog

    m0_int = net.marking(marking).tokens
    m0 = np.array(m0_int, dtype=float)
    c_int = net.incidence_matrix
    c = c_int.astype(float)  # T x P
    n_t = net.n_transitions
    caps = net.capacities
    out: dict[str, int | None] = {}
    if n_t == 0:
        return {p: int(v) for p, v in zip(net.place_ids, m0, strict=True)}
    # constraints on x: -C^T x <= m0 ; C^T x <= K - m0 for capacitated places
    a_rows = [-c.T]
    b_rows = [m0]
    capped = [i for i, k in enumerate(caps) if k is not None]
    if capped:
        a_rows.append(c.T[capped])
        b_rows.append(np.array([caps[i] for i in capped], dtype=float) - m0[capped])
    a_ub = np.vstack(a_rows)
    b_ub = np.concatenate(b_rows)
    a_int = np.vstack([-c_int.T, c_int.T[capped]]) if capped else -c_int.T
    b_int = [int(v) for v in m0_int] + [int(caps[i] or 0) - int(m0_int[i]) for i in capped]
    for i, p in enumerate(net.place_ids):
        if not c[:, i].any():
            out[p] = int(m0_int[i])
            continue
        res = linprog(-c[:, i], A_ub=a_ub, b_ub=b_ub, bounds=[(0, None)] * n_t, method="highs")
        cap = caps[i]
        value = None
        if res.status == 0 and res.fun is not None:
            value = certified_lp_bound(a_int, b_int, c_int[:, i], -np.asarray(res.ineqlin.marginals),
                                       target=math.floor(-res.fun + 1e-6))
        if value is not None:
            value += int(m0_int[i])
        out[p] = cap if value is None else (value if cap is None else min(value, cap))
    return out


def certified_lp_bound(a: np.ndarray, b: list[int], obj: np.ndarray, y: np.ndarray,
                       target: int | None = None) -> int | None:
    """``floor(b . y)`` for rationals ``y`` near the float dual ``y``, once checked exactly dual
    feasible for ``max obj . x`` over ``{x >= 0 : a x <= b}`` (``y >= 0``, ``a^T y >= obj``),
    so an upper bound on that maximum by weak duality (the least over a few roundings); None
    when no rounding passes.

    ``a`` (m, n) and ``obj`` (n,) integer arrays, ``b`` m Python ints, ``y`` (m,) floats.
    Stops at the first bound ``<= target`` (the floor of the float optimum: none is better).

    Examples
    --------
    >>> a = np.array([[1, 1], [1, -1]]); obj = np.array([1, 0])  # max x0: x0 + x1 <= 3, x0 - x1 <= 1
    >>> certified_lp_bound(a, [3, 1], obj, np.array([0.5000000001, 0.4999999999]))
    2
    """
    got = certified_dual(a, b, obj, y, target)
    return None if got is None else got[0]


def certified_dual(a: np.ndarray, b: list[int], obj: np.ndarray, y: np.ndarray,
                   target: int | None = None) -> tuple[int, np.ndarray, int] | None:
    """The checked dual behind :func:`certified_lp_bound`: ``(bound, scaled, lcm)``, or None.

    Same roundings, same checks and the same ``bound`` as :func:`certified_lp_bound`
    (``floor(b . y)`` for the best rounding that passes), with the rational dual itself:
    ``y = scaled / lcm``, ``scaled`` a non-negative integer vector of shape (m,) (int64,
    or Python ints when large) with ``a^T scaled >= lcm * obj`` checked exactly.

    Examples
    --------
    >>> a = np.array([[1, 1], [1, -1]]); obj = np.array([1, 0])  # max x0: x0 + x1 <= 3, x0 - x1 <= 1
    >>> bound, scaled, lcm = certified_dual(a, [3, 1], obj, np.array([0.5000000001, 0.4999999999]))
    >>> bound, scaled.tolist(), lcm
    (2, [1, 1], 2)
    """
    y = np.maximum(np.asarray(y, dtype=float), 0.0)
    m = y.shape[0]
    nz = np.flatnonzero(y > 1e-12)
    if nz.size == 0:
        return (0, np.zeros(m, dtype=np.int64), 1) if (np.asarray(obj) <= 0).all() else None
    rows_int = np.asarray(a)[nz]
    small = rows_int.dtype != object and int(np.abs(rows_int).max(initial=0)) < 2**20
    rows_obj: np.ndarray | None = None  # the rows as Python ints, made when first needed
    best: tuple[int, np.ndarray, int] | None = None
    for denom in (1, 2, 12, 840, 10**6, 10**9):
        fr = [Fraction(float(v)).limit_denominator(denom) for v in y[nz]]
        lcm = 1
        for f in fr:
            lcm = lcm * f.denominator // math.gcd(lcm, f.denominator)
        scaled = [int(f * lcm) for f in fr]
        exact64 = small and max(abs(v) for v in scaled) * len(fr) < 2**40  # exact in int64
        if exact64:
            combo = rows_int.T.astype(np.int64).dot(np.array(scaled, dtype=np.int64)).tolist()
        else:
            if rows_obj is None:
                rows_obj = rows_int.astype(object)
            combo = rows_obj.T.dot(np.array(scaled, dtype=object)).tolist()
        if all(int(v) >= int(o) * lcm for v, o in zip(combo, obj, strict=True)):
            bound = sum(int(b[int(k)]) * u for k, u in zip(nz, scaled, strict=True)) // lcm
            if best is None or bound < best[0]:
                full = np.zeros(m, dtype=np.int64 if exact64 else object)
                full[nz] = scaled
                best = (bound, full, lcm)
            if target is not None and best[0] <= target:
                break
    return best
