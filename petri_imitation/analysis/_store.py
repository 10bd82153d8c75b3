"""The set of explored states of the numpy engine: every key in id order, and a hashed index.

:class:`_KeyLog` holds the key of every state, in id order, in fixed-size chunks;
:class:`_Store` answers "which state has this key" through (hash, id) pairs kept in sorted
runs (a log-structured merge), checking each hash hit on the key itself unless the
codec's hash is the key.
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
        """Keys of states ``ids``."""
        if len(self.chunks) == 1:
            return self.chunks[0][ids]
        which = ids >> self.SHIFT
        out = np.empty(ids.shape[0], dtype=self.key_dtype)
        for c in np.unique(which).tolist():
            sel = which == c
            out[sel] = self.chunks[c][ids[sel] & (self.CHUNK - 1)]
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
    """Sorted runs of (hash, state id), merged when sizes come close (a log-structured merge)."""

    def __init__(self) -> None:
        self.runs: list[tuple[np.ndarray, np.ndarray]] = []

    def add(self, hashes: np.ndarray, ids: np.ndarray) -> None:
        if hashes.shape[0] == 0:
            return
        self.runs.append((hashes, ids))
        while len(self.runs) > 1 and self.runs[-2][0].shape[0] <= 2 * self.runs[-1][0].shape[0]:
            (ka, ia), (kb, ib) = self.runs[-2], self.runs[-1]
            self.runs[-2:] = [_merge(ka, ia, kb, ib)]


class _Store:
    """Set of states as (64-bit hash, state id) pairs, in ``BUCKETS`` buckets of sorted runs.

    A hash hit is checked on the state's key (gathered from the :class:`_KeyLog`) unless
    the codec's hash is the key itself, so answers are exact; the keys are held once.
    Buckets (by the hash's top bits) keep each merge, and so the peak memory of merging,
    to a small part of the store.
    """

    BUCKETS = 16

    def __init__(self, exact: bool) -> None:
        self.buckets = [_Runs() for _ in range(self.BUCKETS)]
        self.exact = exact
        self._edges = (np.arange(1, self.BUCKETS, dtype=np.uint64) << np.uint64(64 - 4))

    @property
    def runs(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """Every run of every bucket."""
        return [r for b in self.buckets for r in b.runs]

    def clear(self) -> None:
        for b in self.buckets:
            b.runs = []

    def widen_ids(self) -> None:
        """Hold the ids as int64 (past 2**31 states)."""
        for b in self.buckets:
            b.runs = [(h, i.astype(np.int64)) for h, i in b.runs]

    def _cuts(self, sorted_hashes: np.ndarray) -> list[int]:
        return [0, *np.searchsorted(sorted_hashes, self._edges).tolist(), sorted_hashes.shape[0]]

    def lookup(self, hashes: np.ndarray, keys: np.ndarray, log: _KeyLog) -> np.ndarray:
        """State id of each key (``hashes[i]`` its hash), -1 where unseen."""
        order = None if bool(np.all(hashes[1:] >= hashes[:-1])) else np.argsort(hashes, kind="stable")
        h = hashes if order is None else hashes[order]
        k = keys if order is None else keys[order]
        found = np.full(h.shape[0], -1, dtype=np.int64)
        cuts = self._cuts(h)
        for bucket, lo, hi in zip(self.buckets, cuts[:-1], cuts[1:], strict=True):
            if hi > lo and bucket.runs:
                found[lo:hi] = self._lookup_runs(bucket.runs, h[lo:hi], k[lo:hi], log)
        if order is None:
            return found
        out = np.empty_like(found)
        out[order] = found
        return out

    def _lookup_runs(self, runs: list[tuple[np.ndarray, np.ndarray]], hashes: np.ndarray, keys: np.ndarray,
                     log: _KeyLog) -> np.ndarray:
        out = np.full(hashes.shape[0], -1, dtype=np.int64)
        pending = np.arange(hashes.shape[0])
        for run_h, run_ids in runs:
            if pending.shape[0] == 0:
                break
            q = hashes[pending]
            pos = np.searchsorted(run_h, q)
            np.minimum(pos, run_h.shape[0] - 1, out=pos)
            hit = np.flatnonzero(run_h[pos] == q)
            got = run_ids[pos[hit]].astype(np.int64)
            who = pending[hit]
            if not self.exact and hit.shape[0]:
                same = log.gather(got) == keys[who]
                for i in np.flatnonzero(~same).tolist():  # a hash collision: scan the equal hashes
                    match = self._scan(run_h, run_ids, int(pos[hit[i]]), keys[who[i]], log)
                    if match >= 0:
                        same[i], got[i] = True, match
                who, got = who[same], got[same]
            out[who] = got
            pending = pending[out[pending] < 0]
        return out

    @staticmethod
    def _scan(run_h: np.ndarray, run_ids: np.ndarray, at: int, key: np.ndarray, log: _KeyLog) -> int:
        end = int(np.searchsorted(run_h, run_h[at], side="right"))
        for j in range(at, end):
            if log.gather(run_ids[j:j + 1].astype(np.int64))[0] == key:
                return int(run_ids[j])
        return -1

    def add(self, hashes: np.ndarray, ids: np.ndarray) -> None:
        """Add unseen states, ``hashes`` sorted, with their ids."""
        cuts = self._cuts(hashes)
        for bucket, lo, hi in zip(self.buckets, cuts[:-1], cuts[1:], strict=True):
            if hi > lo:
                bucket.add(hashes[lo:hi].copy(), ids[lo:hi].copy())

    def rebuild(self, log: _KeyLog, codec: Codec, id_dtype: npt.DTypeLike) -> None:
        """Every logged state, hashed with ``codec``."""
        self.clear()
        self.exact = bool(codec.exact_hash)
        if log.n == 0:
            return
        hashes = np.concatenate([codec.hash(part) for part in log.parts()])
        order = np.argsort(hashes, kind="stable")
        self.add(hashes[order], order.astype(id_dtype))


def _merge(ka: np.ndarray, ia: np.ndarray, kb: np.ndarray, ib: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Merge two sorted, disjoint key runs with their ids."""
    n = ka.shape[0] + kb.shape[0]
    where_b = np.searchsorted(ka, kb) + np.arange(kb.shape[0])
    in_a = np.ones(n, dtype=bool)
    in_a[where_b] = False
    keys = np.empty(n, dtype=ka.dtype)
    ids = np.empty(n, dtype=ia.dtype)
    keys[where_b] = kb
    ids[where_b] = ib
    keys[in_a] = ka
    ids[in_a] = ia
    return keys, ids
