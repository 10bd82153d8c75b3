"""The set of explored states of the numpy engine: every key in id order, and a hashed index.

:class:`_KeyLog` holds the key of every state, in id order, in fixed-size chunks;
:class:`_Store` answers "which state has this key" through (hash, id) pairs kept in sorted
runs (a log-structured merge): 8 bytes a state, a 32-bit part of the hash whose hits are
checked on the keys in bulk, or 12 bytes when the codec's hash is the key itself (then
a hit is a match).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ._packing import Codec, recode


class _KeyLog:
    """The key of every state, in id order, in chunks of ``CHUNK`` states (gathered by id)."""

    SHIFT = 18
    CHUNK = 1 << SHIFT

    def __init__(self, key_dtype: np.dtype) -> None:
        self.key_dtype = key_dtype
        self.chunks: list[np.ndarray] = []
        self.n = 0

    def append(self, keys: np.ndarray) -> None:
        at = 0
        while at < keys.shape[0]:
            fill = self.n % self.CHUNK
            if fill == 0:  # pages of an empty chunk cost nothing until written
                self.chunks.append(np.empty(self.CHUNK, dtype=self.key_dtype))
            take = min(self.CHUNK - fill, keys.shape[0] - at)
            self.chunks[-1][fill:fill + take] = keys[at:at + take]
            at += take
            self.n += take

    def gather(self, ids: np.ndarray) -> np.ndarray:
        """Keys of states ``ids`` (int64)."""
        if len(self.chunks) == 1:
            return self.chunks[0][ids]
        which = ids >> self.SHIFT
        if len(self.chunks) < (1 << 15):  # a 16-bit stable argsort is a radix sort
            which = which.astype(np.int16)
        order = np.argsort(which, kind="stable")
        bounds = np.searchsorted(which[order], np.arange(len(self.chunks) + 1, dtype=which.dtype)).tolist()
        low = ids & (self.CHUNK - 1)
        out = np.empty(ids.shape[0], dtype=self.key_dtype)
        for c, (a, b) in enumerate(zip(bounds[:-1], bounds[1:], strict=True)):
            if b > a:
                sel = order[a:b]
                out[sel] = self.chunks[c][low[sel]]
        return out

    def parts(self) -> list[np.ndarray]:
        """The filled part of every chunk, in id order."""
        last = self.n - (len(self.chunks) - 1) * self.CHUNK
        return [c if i < len(self.chunks) - 1 else c[:last] for i, c in enumerate(self.chunks)]

    def take(self) -> list[np.ndarray]:
        """:meth:`parts`, dropping the log's own references (the caller frees them as it goes)."""
        parts = self.parts() if self.chunks else []
        self.chunks = []
        return parts

    def recode(self, old: Codec, new: Codec) -> None:
        parts = self.take()
        self.key_dtype = new.key_dtype
        self.n = 0
        while parts:
            self.append(recode(parts.pop(0), old, new))


class _Runs:
    """Sorted runs of (stored hash, state id), merged when sizes come close (a log-structured merge).

    A run is merged with the one before while that one is at most ``RATIO`` times as long:
    the larger the ratio, the fewer runs a lookup searches and the more often states are merged.
    """

    RATIO = 8

    def __init__(self) -> None:
        self.runs: list[tuple[np.ndarray, np.ndarray]] = []

    def add(self, hashes: np.ndarray, ids: np.ndarray) -> None:
        if hashes.shape[0] == 0:
            return
        self.runs.append((hashes, ids))
        while len(self.runs) > 1 and self.runs[-2][0].shape[0] <= self.RATIO * self.runs[-1][0].shape[0]:
            (ka, ia), (kb, ib) = self.runs[-2], self.runs[-1]
            self.runs[-2:] = [_merge(ka, ia, kb, ib)]


class _Hits:
    """Candidate states of a lookup's queries, to be checked on their keys.

    ``single_q``/``single_id`` hold (query, state id) pairs; ``ranges`` holds, per run, the
    queries whose stored hash equals a whole range ``[left, right)`` of the run (several states).
    """

    def __init__(self) -> None:
        self.single_q: list[np.ndarray] = []
        self.single_id: list[np.ndarray] = []
        self.ranges: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []  # (run ids, q, left, right)

    def queries(self) -> np.ndarray:
        """Every query with a candidate (each once: a query's search ends at its first hit)."""
        parts = self.single_q + [q for _, q, _, _ in self.ranges]
        return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)


class _Store:
    """Set of states as (stored hash, state id) pairs, in ``BUCKETS`` buckets of sorted runs.

    A bucket holds the states whose 64-bit hash has the bucket's top ``BUCKET_BITS`` bits,
    so each merge, and the peak memory of merging, stays a small part of the store. When
    the codec's hash is the key itself (``exact``) a run stores the whole hash (uint64,
    12 bytes a state with the int32 id) and a hash hit is a match. Otherwise it stores the
    32 bits below the bucket's (uint32, 8 bytes a state); equal stored hashes are common
    at millions of states, and every hit is checked on the state's key, gathered from the
    :class:`_KeyLog`, in bulk: a query whose stored hash matches a range of equal stored
    hashes is compared with every state of the range at once (numpy, no loop per state).
    """

    BUCKET_BITS = 4
    BUCKETS = 1 << BUCKET_BITS
    #: The stored part of a non-exact hash: bits ``[STORED_SHIFT, STORED_SHIFT + 32)``.
    STORED_SHIFT = 64 - BUCKET_BITS - 32
    #: Candidate (query, state) pairs checked on their keys at a time (bounds the temporaries).
    CHECK_BLOCK = 1 << 18

    def __init__(self, exact: bool) -> None:
        self.buckets = [_Runs() for _ in range(self.BUCKETS)]
        self.exact = exact
        self._edges = (np.arange(1, self.BUCKETS, dtype=np.uint64) << np.uint64(64 - self.BUCKET_BITS))

    @property
    def runs(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Every run of every bucket."""
        return [r for b in self.buckets for r in b.runs]

    @property
    def nbytes(self) -> int:
        """Bytes held by the runs."""
        return sum(h.nbytes + i.nbytes for h, i in self.runs)

    def clear(self) -> None:
        for b in self.buckets:
            b.runs = []

    def widen_ids(self) -> None:
        """Hold the ids as int64 (past 2**31 states)."""
        for b in self.buckets:
            b.runs = [(h, i.astype(np.int64)) for h, i in b.runs]

    def stored(self, hashes: np.ndarray) -> np.ndarray:
        """The part of the 64-bit ``hashes`` a run holds: all of it (exact) or 32 bits below the bucket's."""
        if self.exact:
            return hashes
        return (hashes >> np.uint64(self.STORED_SHIFT)).astype(np.uint32)  # the cast keeps the low 32 bits

    def _cuts(self, sorted_hashes: np.ndarray) -> list[int]:
        return [0, *np.searchsorted(sorted_hashes, self._edges).tolist(), sorted_hashes.shape[0]]

    def lookup(self, hashes: np.ndarray, keys: np.ndarray, log: _KeyLog) -> np.ndarray:
        """State id of each key (``hashes[i]`` its 64-bit hash), -1 where unseen."""
        order = None if bool(np.all(hashes[1:] >= hashes[:-1])) else np.argsort(hashes, kind="stable")
        h = hashes if order is None else hashes[order]
        k = keys if order is None else keys[order]
        found = self._lookup_sorted(h, k, log)
        if order is None:
            return found
        out = np.empty_like(found)
        out[order] = found
        return out

    def _lookup_sorted(self, h: np.ndarray, k: np.ndarray, log: _KeyLog) -> np.ndarray:
        q = self.stored(h)
        found = np.full(h.shape[0], -1, dtype=np.int64)
        hits = _Hits()
        cuts = self._cuts(h)
        for bucket, lo, hi in zip(self.buckets, cuts[:-1], cuts[1:], strict=True):
            if hi > lo and bucket.runs:
                self._search(bucket.runs, q, lo, hi, found, hits)
        if self.exact:
            return found
        _check_pairs(hits, k, log, found, self.CHECK_BLOCK)
        for run_ids, who, left, right in hits.ranges:
            _check_ranges(run_ids, who, left, right, k, log, found, self.CHECK_BLOCK)
        missed = hits.queries()
        missed = np.sort(missed[found[missed] < 0])
        if missed.shape[0]:  # a stored hash matched but not the key: the state may be in another run
            self._rescan(missed, h, q, k, log, found)
        return found

    def _search(self, runs: list[tuple[np.ndarray, np.ndarray]], q: np.ndarray, lo: int, hi: int,
                found: np.ndarray, hits: _Hits) -> None:
        """Search queries ``q[lo:hi]`` (one bucket's, sorted) in ``runs``, oldest first, until a stored hash hits."""
        pending = np.arange(lo, hi)
        for run_h, run_ids in runs:
            if pending.shape[0] == 0:
                break
            qq = q[pending]
            pos = np.searchsorted(run_h, qq)
            np.minimum(pos, run_h.shape[0] - 1, out=pos)
            hit = run_h[pos] == qq
            who, at = pending[hit], pos[hit]
            pending = pending[~hit]
            if self.exact:
                found[who] = run_ids[at]
                continue
            nxt = np.minimum(at + 1, run_h.shape[0] - 1)
            many = (run_h[nxt] == qq[hit]) & (nxt > at)  # a range of equal stored hashes
            if bool(many.any()):
                right = np.searchsorted(run_h, qq[hit][many], side="right")
                hits.ranges.append((run_ids, who[many], at[many], right))
                one = ~many
                who, at = who[one], at[one]
            hits.single_q.append(who)
            hits.single_id.append(run_ids[at])

    def _rescan(self, queries: np.ndarray, h: np.ndarray, q: np.ndarray, k: np.ndarray, log: _KeyLog,
                found: np.ndarray) -> None:
        """Check ``queries`` (sorted indices) against every state of equal stored hash, in every run."""
        cuts = np.searchsorted(h[queries], self._edges).tolist()
        for bucket, a, b in zip(self.buckets, [0, *cuts], [*cuts, queries.shape[0]], strict=True):
            who = queries[a:b]
            for run_h, run_ids in bucket.runs if b > a else []:
                left = np.searchsorted(run_h, q[who], side="left")
                right = np.searchsorted(run_h, q[who], side="right")
                some = right > left
                _check_ranges(run_ids, who[some], left[some], right[some], k, log, found, self.CHECK_BLOCK)

    def add(self, hashes: np.ndarray, ids: np.ndarray) -> None:
        """Add unseen states, ``hashes`` (64-bit) sorted, with their ids."""
        cuts = self._cuts(hashes)
        for bucket, lo, hi in zip(self.buckets, cuts[:-1], cuts[1:], strict=True):
            if hi > lo:
                part = hashes[lo:hi]
                bucket.add(part.copy() if self.exact else self.stored(part), ids[lo:hi].copy())

    def rebuild(self, log: _KeyLog, codec: Codec, id_dtype: npt.DTypeLike) -> None:
        """Every logged state, hashed with ``codec`` (part by part: small temporaries)."""
        self.clear()
        self.exact = bool(codec.exact_hash)
        base = 0
        for part in log.parts() if log.n else []:
            hashes = codec.hash(part)
            order = np.argsort(hashes, kind="stable")
            self.add(hashes[order], (order + base).astype(id_dtype))
            base += part.shape[0]
            del hashes, order


def _check_pairs(hits: _Hits, k: np.ndarray, log: _KeyLog, found: np.ndarray, block: int) -> None:
    """Set ``found[q] = id`` for the single candidates whose key is the query's."""
    if not hits.single_q:
        return
    who = np.concatenate(hits.single_q)
    ids = np.concatenate(hits.single_id).astype(np.int64)
    for lo in range(0, who.shape[0], block):
        w, i = who[lo:lo + block], ids[lo:lo + block]
        same = log.gather(i) == k[w]
        found[w[same]] = i[same]


def _check_ranges(run_ids: np.ndarray, who: np.ndarray, left: np.ndarray, right: np.ndarray, k: np.ndarray,
                  log: _KeyLog, found: np.ndarray, block: int) -> None:
    """Set ``found[who[j]]`` to the state of ``run_ids[left[j]:right[j]]`` with its key, if any.

    Queries sharing one range with many (query, state) pairs are matched by sorting the
    range's keys (:func:`_check_shared_range`); the others are expanded into pairs, about
    ``block`` at a time, and compared.
    """
    if who.shape[0] == 0:
        return
    order = np.argsort(left, kind="stable")
    who, left, right = who[order], left[order], right[order]
    first = np.flatnonzero(np.concatenate([[True], left[1:] != left[:-1]]))
    size = np.diff(first, append=who.shape[0])
    shared = np.flatnonzero(size * (right[first] - left[first]) >= SHARED_RANGE_PAIRS)
    if shared.shape[0]:
        rest = np.ones(who.shape[0], dtype=bool)
        for g in shared.tolist():
            a, b = int(first[g]), int(first[g] + size[g])
            _check_shared_range(run_ids[left[a]:right[a]], who[a:b], k, log, found)
            rest[a:b] = False
        who, left, right = who[rest], left[rest], right[rest]
    _check_expanded(run_ids, who, left, right, k, log, found, block)


#: A range of equal stored hashes shared by queries making this many (query, state) pairs
#: is matched by sorting its keys rather than by comparing every pair.
SHARED_RANGE_PAIRS = 1 << 12


def _check_shared_range(range_ids: np.ndarray, who: np.ndarray, k: np.ndarray, log: _KeyLog,
                        found: np.ndarray) -> None:
    """Match queries ``who`` against the states ``range_ids`` (one range of a run) by sorted keys."""
    ids = range_ids.astype(np.int64)
    range_keys = log.gather(ids)
    by_key = np.argsort(range_keys, kind="stable")
    range_keys = range_keys[by_key]
    wanted = k[who]
    at = np.minimum(np.searchsorted(range_keys, wanted), range_keys.shape[0] - 1)
    same = range_keys[at] == wanted
    found[who[same]] = ids[by_key[at[same]]]


def _check_expanded(run_ids: np.ndarray, who: np.ndarray, left: np.ndarray, right: np.ndarray, k: np.ndarray,
                    log: _KeyLog, found: np.ndarray, block: int) -> None:
    """:func:`_check_ranges` by comparing every (query, state) pair, about ``block`` pairs at a time."""
    count = right - left
    ends = np.cumsum(count)
    a = 0
    while a < who.shape[0]:
        done = int(ends[a - 1]) if a else 0
        b = max(a + 1, int(np.searchsorted(ends, done + block, side="right")))
        c = count[a:b]
        rep = np.repeat(np.arange(a, b), c)
        pos = left[rep] + (np.arange(rep.shape[0]) - np.repeat(ends[a:b] - c - done, c))
        ids = run_ids[pos].astype(np.int64)
        w = who[rep]
        same = log.gather(ids) == k[w]
        found[w[same]] = ids[same]
        a = b


#: States merged at a time (bounds the temporaries of a merge; the result is allocated once).
MERGE_BLOCK = 1 << 16


def _merge(ka: np.ndarray, ia: np.ndarray, kb: np.ndarray, ib: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Merge two sorted runs of stored hashes with their ids (equal hashes may repeat).

    Both runs are cut at the same values (every ``MERGE_BLOCK``-th of the longer run) and
    each pair of pieces is merged by a stable argsort of the two end to end: a timsort,
    which finds the two sorted pieces and merges them in linear time. The temporaries are
    those of one block, not of the whole merge.
    """
    if ka.shape[0] < kb.shape[0]:
        ka, ia, kb, ib = kb, ib, ka, ia
    cut_a = np.arange(MERGE_BLOCK, ka.shape[0], MERGE_BLOCK)
    cut_b = np.searchsorted(kb, ka[cut_a])  # b's values below each cut value go before it
    ends_a = [*cut_a.tolist(), ka.shape[0]]
    ends_b = [*cut_b.tolist(), kb.shape[0]]
    keys = np.empty(ka.shape[0] + kb.shape[0], dtype=ka.dtype)
    ids = np.empty(keys.shape[0], dtype=np.result_type(ia.dtype, ib.dtype))
    a0 = b0 = 0
    for a1, b1 in zip(ends_a, ends_b, strict=True):
        block = np.concatenate([ka[a0:a1], kb[b0:b1]])
        order = np.argsort(block, kind="stable")
        out = slice(a0 + b0, a1 + b1)
        keys[out] = block[order]
        ids[out] = np.concatenate([ia[a0:a1], ib[b0:b1]])[order]
        a0, b0 = a1, b1
    return keys, ids
