"""The explorer's state set (:mod:`petri_imitation.analysis._store`) on its own: exact answers
whatever the hashes, bulk resolution of equal stored hashes, merges, rebuild, wide ids."""

from __future__ import annotations

import numpy as np
import pytest

from petri_imitation.analysis._packing import make_codec
from petri_imitation.analysis._store import _KeyLog, _Store

from ..nets import parallel_buffers

KEY = np.dtype((np.void, 16))


class SmallChunkLog(_KeyLog):
    """A key log of 64-key chunks (gathers cross chunks at small sizes), counting gathered keys."""

    SHIFT = 6
    CHUNK = 1 << SHIFT

    def __init__(self, key_dtype: np.dtype) -> None:
        super().__init__(key_dtype)
        self.gathered = 0

    def gather(self, ids: np.ndarray) -> np.ndarray:
        self.gathered += int(ids.shape[0])
        return super().gather(ids)


def random_keys(rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` distinct void keys of 16 bytes."""
    words = np.unique(rng.integers(0, 1 << 62, size=(2 * n, 2), dtype=np.int64), axis=0)[:n]
    rng.shuffle(words)
    return np.ascontiguousarray(words).view(KEY).ravel()


def store_of(keys: np.ndarray, hashes: np.ndarray, levels: int, log: _KeyLog | None = None) -> tuple[_Store, _KeyLog]:
    """A store of ``keys`` (ids in order), added in ``levels`` batches as the explorer adds a level."""
    log = SmallChunkLog(KEY) if log is None else log
    store = _Store(exact=False)
    for part in np.array_split(np.arange(keys.shape[0]), levels):
        log.append(keys[part])
        order = np.argsort(hashes[part], kind="stable")
        store.add(hashes[part][order], part[order].astype(np.int32))
    return store, log


def assert_lookup_exact(store: _Store, log: _KeyLog, keys: np.ndarray, hashes: np.ndarray, absent: np.ndarray,
                        absent_hashes: np.ndarray) -> None:
    """Every stored key is found with its id, every absent one is not, in a shuffled mixed query."""
    n = keys.shape[0]
    q_keys = np.concatenate([keys, absent])
    q_hashes = np.concatenate([hashes, absent_hashes])
    expected = np.concatenate([np.arange(n), np.full(absent.shape[0], -1)])
    shuffle = np.random.default_rng(1).permutation(q_keys.shape[0])
    got = store.lookup(q_hashes[shuffle], q_keys[shuffle], log)
    assert got.dtype == np.int64
    assert np.array_equal(got, expected[shuffle])


def test_random_keys_present_and_absent():
    rng = np.random.default_rng(0)
    keys = random_keys(rng, 6_000)
    hashes = rng.integers(0, 1 << 63, size=6_000, dtype=np.uint64) * np.uint64(2)
    store, log = store_of(keys[:5_000], hashes[:5_000], levels=40)
    assert sum(h.shape[0] for h, _ in store.runs) == 5_000
    assert store.nbytes == 8 * 5_000  # a uint32 stored hash and an int32 id a state
    assert all(h.dtype == np.uint32 and np.all(h[1:] >= h[:-1]) for h, _ in store.runs)
    assert_lookup_exact(store, log, keys[:5_000], hashes[:5_000], keys[5_000:], hashes[5_000:])


@pytest.mark.parametrize("distinct", [1, 3, 200, 2_000])
def test_forced_equal_hashes_stay_exact(distinct):
    """Few distinct hashes: long and short runs of equal stored hashes, across runs and buckets."""
    rng = np.random.default_rng(distinct)
    keys = random_keys(rng, 3_000)
    values = rng.integers(0, 1 << 63, size=distinct, dtype=np.uint64) * np.uint64(2)
    hashes = values[rng.integers(0, distinct, size=3_000)]
    store, log = store_of(keys[:2_500], hashes[:2_500], levels=25)
    assert_lookup_exact(store, log, keys[:2_500], hashes[:2_500], keys[2_500:], hashes[2_500:])


def test_hashes_equal_in_their_stored_bits_only():
    """64-bit hashes that differ below the stored 32 bits collide in the store, and stay exact."""
    rng = np.random.default_rng(3)
    keys = random_keys(rng, 2_000)
    base = np.uint64(0x5A5A5A5A00000000)
    hashes = base + rng.integers(0, 1 << _Store.STORED_SHIFT, size=2_000, dtype=np.uint64)
    store, log = store_of(keys[:1_500], hashes[:1_500], levels=10)
    assert len({int(v) for h, _ in store.runs for v in np.unique(h)}) == 1  # one stored value
    assert_lookup_exact(store, log, keys[:1_500], hashes[:1_500], keys[1_500:], hashes[1_500:])


def test_equal_hashes_are_resolved_in_bulk():
    """All hashes equal: the keys gathered grow with the store and the queries, not their product."""
    rng = np.random.default_rng(4)
    n, queries = 4_000, 3_000
    keys = random_keys(rng, n + queries)
    hashes = np.zeros(n + queries, dtype=np.uint64)
    store, log = store_of(keys[:n], hashes[:n], levels=8)
    assert isinstance(log, SmallChunkLog)
    log.gathered = 0
    assert_lookup_exact(store, log, keys[:n], hashes[:n], keys[n:], hashes[n:])
    assert log.gathered <= 2 * len(store.runs) * n  # each run's range at most twice (first search, rescan)
    assert log.gathered < (n + queries) * n // 100  # far below one comparison per (query, state) pair


def test_ids_past_merges():
    """Runs merge as levels are added (fewer runs than levels); every id stays with its key."""
    rng = np.random.default_rng(5)
    keys = random_keys(rng, 20_000)
    hashes = rng.integers(0, 1 << 63, size=20_000, dtype=np.uint64) * np.uint64(2)
    store, log = store_of(keys, hashes, levels=200)
    per_bucket = [len(b.runs) for b in store.buckets]
    assert max(per_bucket) < 8 and len(store.runs) < 200
    assert_lookup_exact(store, log, keys, hashes, keys[:0], hashes[:0])


def test_exact_store_answers_without_the_keys():
    """With ``exact`` (the hash is the key) lookups never gather a key: an empty log is enough."""
    keys = np.random.default_rng(6).permutation(np.arange(0, 40_000, 3, dtype=np.int64))
    hashes = keys.view(np.uint64)
    store = _Store(exact=True)
    for part in np.array_split(np.arange(keys.shape[0]), 30):
        order = np.argsort(hashes[part])
        store.add(hashes[part][order], part[order].astype(np.int32))
    assert all(h.dtype == np.uint64 for h, _ in store.runs)
    queries = np.arange(-5, 40_005, dtype=np.int64)
    got = store.lookup(queries.view(np.uint64), queries, _KeyLog(np.dtype(np.int64)))
    where = {int(k): i for i, k in enumerate(keys.tolist())}
    assert got.tolist() == [where.get(int(q), -1) for q in queries.tolist()]


@pytest.mark.parametrize("n, size", [(60, 1), (40, 1), (8, 3)])  # WordsCodec, PairCodec, PackedCodec
def test_rebuild_from_the_log(n, size):
    """``rebuild`` indexes every logged key with a codec's hash; lookups then find every state."""
    net = parallel_buffers(n, size)
    codec = make_codec(net, np.asarray(tuple(net.initial_marking), dtype=np.int64), [size] * net.n_places)
    rng = np.random.default_rng(7)
    full = rng.integers(0, size + 1, size=(5_000, n))
    rows = np.unique(np.stack([size - full, full], axis=2).reshape(5_000, 2 * n), axis=0)
    rng.shuffle(rows)
    keys = codec.encode(rows)
    log = SmallChunkLog(codec.key_dtype)
    log.append(keys[:3_000])
    store = _Store(exact=not codec.exact_hash)  # rebuild takes exactness from the codec
    store.rebuild(log, codec, np.int32)
    assert store.exact == bool(codec.exact_hash)
    assert sum(h.shape[0] for h, _ in store.runs) == 3_000
    got = store.lookup(codec.hash(keys), keys, log)
    assert np.array_equal(got, np.concatenate([np.arange(3_000), np.full(keys.shape[0] - 3_000, -1)]))


def test_widen_ids_keeps_every_answer():
    rng = np.random.default_rng(8)
    keys = random_keys(rng, 3_000)
    hashes = rng.integers(0, 1 << 63, size=3_000, dtype=np.uint64) * np.uint64(2)
    store, log = store_of(keys[:2_000], hashes[:2_000], levels=12)
    store.widen_ids()
    assert all(i.dtype == np.int64 for _, i in store.runs)
    part = np.arange(2_000, 3_000)
    log.append(keys[part])
    order = np.argsort(hashes[part])
    store.add(hashes[part][order], part[order].astype(np.int64))
    assert_lookup_exact(store, log, keys, hashes, keys[:0], hashes[:0])
    store.clear()
    assert store.runs == [] and np.all(store.lookup(hashes, keys, log) == -1)


def test_key_log_gathers_across_chunks():
    keys = random_keys(np.random.default_rng(9), 1_000)
    log = SmallChunkLog(KEY)
    for part in np.array_split(keys, 7):
        log.append(part)
    assert log.n == 1_000 and len(log.chunks) == -(-1_000 // SmallChunkLog.CHUNK)
    ids = np.random.default_rng(10).integers(0, 1_000, size=5_000)
    assert np.array_equal(log.gather(ids), keys[ids])
    assert np.array_equal(np.concatenate(log.parts()), keys)
