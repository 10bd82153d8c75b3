"""A BFS level's deduplication and canonical order, against plain Python references on decoded markings."""

from __future__ import annotations

import numpy as np
import pytest

import petri_imitation.analysis._dedup as dedup
import petri_imitation.analysis._packing as packing
from petri_imitation.analysis._packing import Codec, PackedCodec, PairCodec, RowCodec, WordsCodec, codec_for

#: (codec kind, bits per place): each gives the codec of that kind from ``codec_for``.
KINDS = {
    "packed": [2] * 20,
    "pair": [2] * 45,            # 90 bits: two words of at most 52
    "words": [2] * 70,           # 140 bits: three 62-bit words
    "safe_words": [1] * 130,     # one bit a place, the wide safe nets' codec
    "rows": [63] + [2] * 20,     # a field past 62 bits: byte rows
}
CLASSES = {"packed": PackedCodec, "pair": PairCodec, "words": WordsCodec, "safe_words": WordsCodec, "rows": RowCodec}


Candidates = tuple[Codec, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def random_level(kind: str, rng: np.random.Generator, n_frontier: int = 300, n_t: int = 12) -> Candidates:
    """A codec of ``kind``, a frontier of distinct markings and their candidates, many of them equal.

    The markings differ in a few active places only (values within the fields), and the
    transitions move tokens among those places, so different (state, transition) pairs
    often reach one marking. Candidates come in a random order. Returns
    ``(codec, frontier keys, frontier rows, hashes, src, tt)``.
    """
    bits = KINDS[kind]
    n_p = len(bits)
    top, active = (1, 12) if kind == "safe_words" else (3, 5)
    places = rng.choice(n_p, size=active, replace=False)
    incidence = np.zeros((n_t, n_p), dtype=np.int64)
    incidence[:, places] = rng.integers(-1, 2, size=(n_t, active)) * (rng.random((n_t, active)) < 0.4)
    codec = codec_for(incidence, bits, [True] * n_p)
    assert isinstance(codec, CLASSES[kind])
    base = rng.integers(0, top + 1, size=n_p)
    rows = np.tile(base, (n_frontier, 1))
    rows[:, places] = rng.integers(0, top + 1, size=(n_frontier, active))
    rows = np.unique(rows, axis=0)
    succ = rows[:, None, :] + incidence[None, :, :]  # (k, n_t, n_p)
    valid = ((succ >= 0) & (succ <= top)).all(axis=2)
    src, tt = np.nonzero(valid)
    perm = rng.permutation(src.shape[0])
    src, tt = src[perm].astype(np.int32), tt[perm].astype(np.int16)
    keys = codec.encode(rows)
    hashes = codec.hash(keys)[src] + codec.delta_hash[tt]
    return codec, keys, rows, hashes, src, tt


def reference_groups(rows: np.ndarray, incidence: np.ndarray, src: np.ndarray, tt: np.ndarray) -> dict[tuple, list]:
    """Candidates grouped by their decoded successor marking, with a Python dict."""
    groups: dict[tuple, list] = {}
    for i, (s, t) in enumerate(zip(src.tolist(), tt.tolist(), strict=True)):
        groups.setdefault(tuple((rows[s] + incidence[t]).tolist()), []).append(i)
    return groups


def assert_level_matches(codec: Codec, level: dedup.Level, rows: np.ndarray, hashes: np.ndarray,
                         src: np.ndarray, tt: np.ndarray) -> None:
    ref = reference_groups(rows, np.asarray(codec.incidence), src, tt)
    n = src.shape[0]
    assert sorted(level.order.tolist()) == list(range(n))
    assert level.starts.shape[0] == len(ref)  # as many groups as distinct markings
    ends = np.append(level.starts[1:], n)[:level.starts.shape[0]]
    decoded = codec.decode(level.keys, np.int64)
    seen = set()
    for g, (a, b) in enumerate(zip(level.starts.tolist(), ends.tolist(), strict=True)):
        members = sorted(level.order[a:b].tolist())
        marking = tuple(decoded[g].tolist())
        assert marking not in seen
        seen.add(marking)
        assert ref[marking] == members  # exactly the candidates reaching this marking
        assert level.first[g] == members[0]
        assert level.hashes[g] == hashes[members[0]]
    if level.words is not None:
        assert isinstance(codec, WordsCodec)
        assert (level.words == codec.native_words(level.keys).T).all()


@pytest.mark.parametrize("kind", sorted(KINDS))
@pytest.mark.parametrize("multiplier", [None, 1, 0])
def test_dedup_level_matches_a_dict_of_markings(monkeypatch, kind, multiplier):
    """Every codec; real hashes, weak ones (multipliers 1: many collisions) and one hash for all (0)."""
    if multiplier is not None:
        monkeypatch.setattr(packing, "_HASH_MULTIPLIERS", np.full(4096, multiplier, dtype=np.uint64))
    rng = np.random.default_rng([sorted(KINDS).index(kind), 2 if multiplier is None else multiplier])
    for _ in range(3):
        codec, keys, rows, hashes, src, tt = random_level(kind, rng)
        level = dedup.dedup_level(codec, keys, hashes, src, tt)
        assert_level_matches(codec, level, rows, hashes, src, tt)
        if isinstance(codec, WordsCodec):  # the frontier's words given: the same level
            again = dedup.dedup_level(codec, keys, hashes, src, tt, frontier_words=dedup.frontier_words_of(codec, keys))
            assert (again.keys == level.keys).all() and (again.first == level.first).all()


@pytest.mark.parametrize("kind", ["pair", "words", "safe_words", "rows"])
def test_a_collision_across_check_blocks_is_found(monkeypatch, kind):
    """Blocks of 7 candidates: groups straddle blocks, the comparison across a block edge must see a collision."""
    monkeypatch.setattr(dedup, "CHECK_BLOCK", 7)
    monkeypatch.setattr(packing, "_HASH_MULTIPLIERS", np.full(4096, 1, dtype=np.uint64))
    rng = np.random.default_rng(5)
    codec, keys, rows, hashes, src, tt = random_level(kind, rng, n_frontier=120)
    assert_level_matches(codec, dedup.dedup_level(codec, keys, hashes, src, tt), rows, hashes, src, tt)


def test_two_markings_forced_onto_one_hash_stay_apart():
    """Two candidates whose hashes are made equal by hand (not by the hash) fall back to the keys."""
    rng = np.random.default_rng(2)
    codec, keys, rows, hashes, src, tt = random_level("safe_words", rng)
    ref = reference_groups(rows, np.asarray(codec.incidence), src, tt)
    a, b = (members[0] for members in list(ref.values())[:2])
    forged = hashes.copy()
    forged[forged == hashes[b]] = hashes[a]  # marking b's candidates now share marking a's hash
    level = dedup.dedup_level(codec, keys, forged, src, tt)
    assert level.starts.shape[0] == len(ref)
    assert_level_matches(codec, level, rows, forged, src, tt)


@pytest.mark.parametrize("kind", sorted(KINDS))
@pytest.mark.parametrize("n", [0, 1])
def test_levels_of_no_or_one_candidate(kind, n):
    codec, keys, rows, hashes, src, tt = random_level(kind, np.random.default_rng(8))
    level = dedup.dedup_level(codec, keys, hashes[:n], src[:n], tt[:n])
    assert level.order.shape == level.starts.shape == level.keys.shape == (n,)
    assert_level_matches(codec, level, rows, hashes[:n], src[:n], tt[:n])


@pytest.mark.parametrize("kind", ["pair", "safe_words", "rows"])
def test_a_collision_on_a_block_edge_is_found(monkeypatch, kind):
    """Two single candidates of different markings forced onto one hash, the block edge between them."""
    rng = np.random.default_rng(4)
    codec, keys, rows, hashes, src, tt = random_level(kind, rng)
    singles = [members[0] for members in reference_groups(rows, np.asarray(codec.incidence), src, tt).values()
               if len(members) == 1]
    a, b = singles[:2]
    forged = hashes.copy()
    forged[b] = hashes[a]
    order, *_ = dedup._packed_hash_groups(forged)
    at = int(np.flatnonzero(forged[order] == hashes[a])[0])  # the forged pair: sorted positions at, at + 1
    monkeypatch.setattr(dedup, "CHECK_BLOCK", at + 1)
    level = dedup.dedup_level(codec, keys, forged, src, tt)
    assert_level_matches(codec, level, rows, forged, src, tt)


def test_the_packed_hash_sort_falls_back_when_high_bits_tie(monkeypatch):
    """Hashes equal in their high bits but not in the low ones (the packed sort's blind spot) group exactly."""
    rng = np.random.default_rng(3)
    codec, keys, rows, hashes, src, tt = random_level("words", rng)
    low = hashes & np.uint64(0xFF)
    level = dedup.dedup_level(codec, keys, low, src, tt)  # all high bits zero: every hash ties there
    assert_level_matches(codec, level, rows, low, src, tt)


def test_hashes_tied_in_high_bits_are_regrouped_by_the_full_hash(monkeypatch):
    """Distinct 24-bit hashes: the packed sort's groups hold several keys, the argsort's are right (no key sort)."""
    rng = np.random.default_rng(3)
    codec, keys, rows, hashes, src, tt = random_level("words", rng)
    short = hashes >> np.uint64(40)
    n_markings = len(reference_groups(rows, np.asarray(codec.incidence), src, tt))
    assert np.unique(short).shape[0] == n_markings  # no collision of the full (short) hashes

    def no_key_sort(*args: object) -> None:
        raise AssertionError("regrouped by the keys")

    monkeypatch.setattr(dedup, "_dedup_by_keys", no_key_sort)
    level = dedup.dedup_level(codec, keys, short, src, tt)
    assert_level_matches(codec, level, rows, short, src, tt)
    _, starts, _, _ = dedup._packed_hash_groups(short)
    assert starts.shape[0] < n_markings  # the packed sort alone would have merged markings


def canonical_reference(rows: np.ndarray) -> list[int]:
    """Indices sorting the markings from the last place to the first (Python's stable sort)."""
    return sorted(range(rows.shape[0]), key=lambda i: tuple(rows[i, ::-1].tolist()))


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_canonical_order_sorts_from_the_last_place(kind):
    rng = np.random.default_rng(7)
    bits = KINDS[kind]
    incidence = np.zeros((1, len(bits)), dtype=np.int64)
    codec = codec_for(incidence, bits, [True] * len(bits))
    tops = [(1 << b) - 1 for b in bits]
    rows = np.stack([rng.integers(0, min(t, 5) + 1, size=400) for t in tops], axis=1)
    rows[:, -1] = rng.integers(0, 2, size=400)  # the most significant place: many ties below it
    rows[50:60] = rows[0]                       # repeated markings: stable order among equals
    if kind == "words":
        rows[:, 30] = rng.integers(0, 4, size=400)
    keys = codec.encode(rows)
    expected = canonical_reference(rows)
    assert dedup.canonical_order(codec, keys).tolist() == expected
    if isinstance(codec, WordsCodec):
        words = dedup.frontier_words_of(codec, keys)
        assert dedup.canonical_order(codec, keys, words=words).tolist() == expected


def test_canonical_order_of_full_words():
    """Words using all 62 bits (top digit included) and fields of 62 bits."""
    rng = np.random.default_rng(11)
    bits = [62, 62, 62]
    codec = codec_for(np.zeros((1, 3), dtype=np.int64), bits, [True] * 3)
    assert isinstance(codec, WordsCodec)
    rows = rng.integers(0, 2**62, size=(300, 3))
    rows[:100, 2] = rows[0, 2]
    rows[:50, 1] = rows[0, 1]
    keys = codec.encode(rows)
    assert dedup.canonical_order(codec, keys).tolist() == canonical_reference(rows)


@pytest.mark.parametrize("k", [0, 1, 2])
def test_canonical_order_of_tiny_levels(k):
    codec = codec_for(np.zeros((1, 70), dtype=np.int64), [2] * 70, [True] * 70)
    rows = np.ones((k, 70), dtype=np.int64)
    assert dedup.canonical_order(codec, codec.encode(rows)).tolist() == list(range(k))
