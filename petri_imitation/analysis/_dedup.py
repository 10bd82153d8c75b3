"""Deduplication of one BFS level's candidate successors (exact, on 64-bit hashes first).

A level's candidates are the pairs (frontier state, enabled transition); their hashes are
sorted into groups, each group checked to hold one key (or the level regrouped by the full
keys after a hash collision), and the new states are put in canonical key order.

The check and the groups' keys are one pass over the candidates in hash order: each
candidate's key is built (``key[src] + delta[t]``) and compared with the one before it,
and the key at each group's start is kept. A :class:`WordsCodec` key is built word by word
on 1-D native arrays (the frontier's words transposed, shape (n_words, k)), which is
several times faster than gathering and comparing rows of words or big-endian void keys.
The hashes are sorted as values with the candidate's index in their low bits (faster than
an argsort); a group that this merges by mistake fails the check, and the level is then
regrouped by an argsort of the full hashes (then, on a true collision, by the keys).

The canonical order sorts the keys' words in wide digits packed with their position as
plain uint64 values (a stable least-significant-digit-first sort), not the void keys.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._packing import MAX_PAIR_WORD_BITS, MAX_WORD_BITS, Codec, PairCodec, RowCodec, WordsCodec

#: Candidates checked on their keys at a time (bounds the temporaries of the exact check).
CHECK_BLOCK = 1 << 17

#: Most candidate-index bits packed into the low bits of the hashes to sort them as values
#: (past ~2**21 candidates, two hashes sharing their high bits become likely: argsort then).
MAX_INDEX_BITS = 20


@dataclass
class Level:
    """A level's candidates deduplicated: ``order`` sorts them into groups of one marking each."""

    order: np.ndarray   # (n_cand,) int64 or int32 (large levels), candidates grouped by marking
    starts: np.ndarray  # (n_groups,) int64, sorted position where each group starts
    first: np.ndarray   # (n_groups,) first candidate (smallest index) of each group
    hashes: np.ndarray  # (n_groups,) uint64, each group's hash
    keys: np.ndarray    # (n_groups,) each group's key
    #: Each group's key as native int64 words, shape (n_words, n_groups), most significant word
    #: first (the layout :func:`canonical_order` takes as ``words``) where a grouping kept them
    #: (after a hash collision, WordsCodec only); else None (the dedup builds the keys directly,
    #: a level's words are not kept twice).
    words: np.ndarray | None = None

    def spread(self, values: np.ndarray) -> np.ndarray:
        """``values`` (one per group) repeated at each sorted position of its group, shape (n_cand,)."""
        sizes = np.diff(self.starts, append=self.order.shape[0])
        return np.repeat(values, sizes)


def spread_range(starts: np.ndarray, values: np.ndarray, lo: int, hi: int) -> np.ndarray:
    """``Level.spread(values)[lo:hi]`` from the groups' ``starts``, built for those sorted positions only."""
    g0 = int(np.searchsorted(starts, lo, side="right")) - 1
    g1 = int(np.searchsorted(starts, hi, side="left"))
    bounds = np.empty(g1 - g0 + 1, dtype=np.int64)
    bounds[:-1] = starts[g0:g1]
    bounds[0], bounds[-1] = lo, hi
    return np.repeat(values[g0:g1], np.diff(bounds))


def frontier_words_of(codec: WordsCodec, keys: np.ndarray) -> np.ndarray:
    """The keys' words as native int64 rows, shape (n_words, k), most significant word first."""
    return np.ascontiguousarray(codec.native_words(keys).T)


def dedup_level(codec: Codec, frontier: np.ndarray, hashes: np.ndarray, src: np.ndarray, tt: np.ndarray,
                frontier_words: np.ndarray | None = None) -> Level:
    """Group a level's candidates (successor ``tt[i]`` of frontier state ``src[i]``) by marking.

    Sorted on the 64-bit hashes; unless the hash is the key itself, each candidate is then
    checked against its group's key, and on any hash collision the level is grouped by the
    full keys instead (exact either way). ``frontier_words`` (WordsCodec only, optional) are
    the frontier's native words, shape (n_words, k) as :func:`frontier_words_of` gives them
    (e.g. the new states' columns of the level before's :attr:`Level.words`); computed from
    ``frontier`` when None.
    """
    if codec.exact_hash:
        order, starts, first, uniq = _exact_hash_groups(hashes)
        return Level(order, starts, first, uniq, uniq.view(np.int64))
    fw = None
    if isinstance(codec, WordsCodec):
        fw = frontier_words_of(codec, frontier) if frontier_words is None else frontier_words
    level = None
    packed = _packed_hash_groups(hashes)
    if packed is not None:  # grouped by the hashes' high bits: a false group fails the check below
        level = _checked_level(codec, frontier, fw, hashes, src, tt, packed)
        del packed
    if level is None:
        level = _checked_level(codec, frontier, fw, hashes, src, tt, _argsort_hash_groups(hashes))
    return _dedup_by_keys(codec, frontier, hashes, src, tt) if level is None else level


#: ``(order, starts, first, inner)`` of a grouping of the candidates: ``order`` sorts them into
#: groups, group ``g`` starting at sorted position ``starts[g]``, ``first[g]`` its smallest
#: candidate; ``inner[j]`` is True where sorted position ``j`` is in the group of ``j - 1``.
Groups = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def _checked_level(codec: Codec, frontier: np.ndarray, fw: np.ndarray | None, hashes: np.ndarray, src: np.ndarray,
                   tt: np.ndarray, groups: Groups) -> Level | None:
    """The level of ``groups`` if each group holds one key (checked on the keys), else None."""
    order, starts, first, inner = groups
    if isinstance(codec, WordsCodec):
        assert fw is not None  # given for a WordsCodec
        rows = _checked_group_words(codec, fw, src, tt, order, inner, starts)
        if rows is None:
            return None
        return Level(order, starts, first, hashes.take(first), codec.keys_of_words(rows))
    keys = _checked_group_keys(codec, frontier, src, tt, order, inner, starts)
    return None if keys is None else Level(order, starts, first, hashes.take(first), keys)


def _exact_hash_groups(hashes: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(order, starts, first, group hashes)`` by a stable argsort (runs of sorted hashes merge cheaply)."""
    order = _narrow(np.argsort(hashes, kind="stable"))
    is_first = _run_starts_in(hashes, order)
    starts = np.flatnonzero(is_first)
    first = order[starts]
    return order, starts, first, hashes.take(first)


def _narrow(order: np.ndarray) -> np.ndarray:
    """An argsort's int64 indices as int32 when they fit (half the bytes for the rest of the level)."""
    return order.astype(np.int32) if order.shape[0] < (1 << 31) else order


def _run_starts_in(values: np.ndarray, order: np.ndarray) -> np.ndarray:
    """Where each run of equal values of ``values[order]`` starts, bool of shape (n,), gathered in
    blocks of ``CHECK_BLOCK`` (no full-size sorted copy)."""
    n = order.shape[0]
    is_first = np.empty(n, dtype=bool)
    if n:
        is_first[0] = True
    for lo in range(1, n, CHECK_BLOCK):
        hi = min(n, lo + CHECK_BLOCK)
        v = values.take(order[lo - 1:hi])
        np.not_equal(v[1:], v[:-1], out=is_first[lo:hi])
    return is_first


def _packed_hash_groups(hashes: np.ndarray) -> Groups | None:
    """Candidates grouped by the high bits of their hashes, in increasing index within a group.

    Sorts the hashes with their low bits replaced by the candidate's index as plain uint64
    values (numpy's vectorised sort, about 3x faster than an argsort): the low bits give
    the order, groups come in increasing hash and ``first`` is each group's first
    candidate. Two different hashes equal in their high bits share a group, which then
    holds two keys (rare: ``d**2 / 2**(65 - b)`` for ``d`` distinct hashes and ``b`` index
    bits, 3e-3 for a level of 2**20 candidates of which 350,000 distinct); the caller's
    check on the keys finds it. None past ``2**MAX_INDEX_BITS`` candidates.
    """
    n = hashes.shape[0]
    bits = max(1, (n - 1).bit_length())
    if bits > MAX_INDEX_BITS:
        return None
    low = np.uint64((1 << bits) - 1)
    packed = hashes & ~low
    packed |= np.arange(n, dtype=np.uint64)
    packed.sort()
    is_first = np.empty(n, dtype=bool)
    if n:
        is_first[0] = True
        np.greater(packed[1:] ^ packed[:-1], low, out=is_first[1:])  # the high bits differ
    starts = np.flatnonzero(is_first)
    packed &= low
    order = packed.view(np.int64)  # the indices (below 2**MAX_INDEX_BITS)
    inner = np.logical_not(is_first, out=is_first)
    return order, starts, order[starts], inner


def _argsort_hash_groups(hashes: np.ndarray) -> Groups:
    """Candidates grouped by their full hashes, by an argsort (``first``: each group's smallest index)."""
    order = _narrow(np.argsort(hashes))
    is_first = _run_starts_in(hashes, order)
    starts = np.flatnonzero(is_first)
    first = np.minimum.reduceat(order, starts) if starts.shape[0] else starts
    return order, starts, first, np.logical_not(is_first, out=is_first)


def _blocks(order: np.ndarray, starts: np.ndarray) -> list[tuple[int, int, int, int]]:
    """``(lo, hi, g_lo, g_hi)``: sorted positions ``[lo, hi)`` in blocks, the groups starting in each."""
    n = order.shape[0]
    bounds = np.arange(0, n + CHECK_BLOCK, CHECK_BLOCK).clip(max=n)
    at = np.searchsorted(starts, bounds).tolist()
    edges = bounds.tolist()
    return [(edges[i], edges[i + 1], at[i], at[i + 1]) for i in range(len(edges) - 1) if edges[i] < edges[i + 1]]


def _checked_group_words(codec: WordsCodec, fw: np.ndarray, src: np.ndarray, tt: np.ndarray, order: np.ndarray,
                         inner: np.ndarray, starts: np.ndarray) -> np.ndarray | None:
    """Each group's key as big-endian words (the stored layout, so that its keys are a view),
    shape (n_groups, n_words), or None if a group holds two keys.

    ``fw`` are the frontier's native words (n_words, k); ``order`` sorts the candidates by
    hash; ``inner[j]`` is True where sorted position ``j`` is in the group of ``j - 1``.
    Each candidate is compared with the one before it in sorted order (equal neighbours
    within a group make the whole group equal), one word at a time on 1-D arrays.
    """
    n_words = fw.shape[0]
    step = np.ascontiguousarray(codec.delta_native.T)  # (n_words, n_t)
    out = np.empty((starts.shape[0], n_words), dtype=">i8")
    last = np.zeros(n_words, dtype=np.int64)  # each word of the previous block's last candidate
    for lo, hi, g_lo, g_hi in _blocks(order, starts):
        part = order[lo:hi]
        s = src.take(part).astype(np.intp)
        t = tt.take(part).astype(np.intp)
        at = starts[g_lo:g_hi] - lo
        inn = inner[lo:hi]
        check = bool(inn.any())
        differ = np.zeros(hi - lo, dtype=bool) if check else None
        for w in range(n_words):
            v = fw[w].take(s)
            v += step[w].take(t)
            out[g_lo:g_hi, w] = v.take(at)
            if differ is not None:
                differ[0] |= v[0] != last[w]  # position lo against the block before (masked out if a start)
                differ[1:] |= v[1:] != v[:-1]
            last[w] = v[-1]
        if differ is not None and bool((differ & inn).any()):
            return None
    return out


def _checked_group_keys(codec: Codec, frontier: np.ndarray, src: np.ndarray, tt: np.ndarray, order: np.ndarray,
                        inner: np.ndarray, starts: np.ndarray) -> np.ndarray | None:
    """:func:`_checked_group_words` for the codecs with 1-D keys (PairCodec, RowCodec): the groups' keys."""
    out = np.empty(starts.shape[0], dtype=codec.key_dtype)
    last: np.ndarray | None = None
    for lo, hi, g_lo, g_hi in _blocks(order, starts):
        part = order[lo:hi]
        every = codec.successors(frontier, src[part], tt[part])
        out[g_lo:g_hi] = every[starts[g_lo:g_hi] - lo]
        inn = inner[lo:hi]
        if bool(inn.any()):
            if lo > 0 and bool(inn[0]) and last is not None and bool(every[0] != last[0]):
                return None
            if bool((inn[1:] & (every[1:] != every[:-1])).any()):
                return None
        last = every[-1:]
    return out


def _dedup_by_keys(codec: Codec, frontier: np.ndarray, hashes: np.ndarray, src: np.ndarray,
                   tt: np.ndarray) -> Level:
    """:func:`dedup_level` on the full keys (after a hash collision within the level)."""
    keys = codec.successors(frontier, src, tt)
    order = np.argsort(keys, kind="stable")
    sorted_keys = keys[order]
    is_first = np.empty(sorted_keys.shape[0], dtype=bool)
    if is_first.shape[0]:
        is_first[0] = True
        is_first[1:] = sorted_keys[1:] != sorted_keys[:-1]
    first = order[is_first]
    group_keys = sorted_keys[is_first]
    words = frontier_words_of(codec, group_keys) if isinstance(codec, WordsCodec) else None
    return Level(order, np.flatnonzero(is_first), first, hashes[first], group_keys, words)


def canonical_order(codec: Codec, keys: np.ndarray, words: np.ndarray | None = None) -> np.ndarray:
    """Indices that put ``keys`` (of ``codec``) in canonical order: markings compared from the last place.

    The same permutation as a stable argsort of the keys in canonical order (ties keep their
    order). ``words`` (WordsCodec only, optional): the keys' native words, shape
    (n_words, k), as in :attr:`Level.words`.
    """
    if keys.shape[0] < 2:
        return np.arange(keys.shape[0])
    if isinstance(codec, RowCodec):  # rows of small integers: the last place is the most significant digit
        rows = codec.decode(keys, None)
        return _lexsort_varying([rows[:, p] for p in range(rows.shape[1] - 1, -1, -1)], keys.shape[0])
    if not codec.canonical:  # pragma: no cover - every codec but RowCodec keeps keys in canonical order
        return np.lexsort(codec.decode(keys, np.int64).T)
    if isinstance(codec, WordsCodec):
        w = frontier_words_of(codec, keys) if words is None else words
        return _sorted_by_words(list(w), MAX_WORD_BITS)
    if isinstance(codec, PairCodec):  # real part (the last places) first, then the imaginary part
        return _sorted_by_words([keys.real.astype(np.int64), keys.imag.astype(np.int64)], MAX_PAIR_WORD_BITS)
    return np.argsort(keys, kind="stable")


def _sorted_by_words(words: list[np.ndarray], word_bits: int) -> np.ndarray:
    """Stable order of keys given as non-negative int64 words (most significant first, each below ``2**word_bits``).

    A least-significant-digit-first sort whose digits are as wide as the words' bits allow
    next to the position: each pass sorts ``digit << b | position`` as plain uint64 values
    (numpy's vectorised sort; the position makes it stable), ``b`` bits holding a position.
    About 6 passes for keys of 4 x 62 bits, against 16 of a radix lexsort of 16-bit digits
    and a comparison sort of void keys: 1.8x and 3x faster on Peterson-PT-3's levels.
    """
    k = words[0].shape[0]
    b = max(1, (k - 1).bit_length())
    width = min(64 - b, word_bits)
    low = np.uint64((1 << b) - 1)
    position = np.arange(k, dtype=np.uint64)
    perm = np.arange(k, dtype=np.int64)
    end = len(words) * word_bits  # the digits end here, in bits from the first word's top bit
    while end > 0:
        w = min(width, end)
        key = _bit_field(words, word_bits, perm, end - w, w).view(np.uint64)
        key <<= np.uint64(b)
        key |= position
        key.sort()
        key &= low
        perm = perm.take(key.view(np.int64))
        end -= w
    return perm


def _bit_field(words: list[np.ndarray], word_bits: int, rows: np.ndarray, at: int, width: int) -> np.ndarray:
    """Bits ``[at, at + width)`` of the keys ``rows``, counted from the first word's top bit; int64 of shape (n,).

    The words are read as one string of ``word_bits``-bit pieces; ``width <= word_bits``, so
    a field spans at most two words.
    """
    w0, off = divmod(at, word_bits)
    avail = word_bits - off  # bits of word w0 from the field's start down to its bit 0
    head = words[w0].take(rows)
    if width <= avail:
        head >>= avail - width
        head &= (1 << width) - 1
        return head
    rest = width - avail
    head &= (1 << avail) - 1
    head <<= rest
    head |= words[w0 + 1].take(rows) >> (word_bits - rest)
    return head


def _lexsort_varying(digits: list[np.ndarray], k: int) -> np.ndarray:
    """Stable lexicographic order of ``digits`` (most significant first), skipping constant digits.

    Digits of 16 bits or fewer (the rows of a RowCodec of int8 or int16) are sorted by
    numpy's radix sort, several times faster than comparing void keys.
    """
    varying = [d for d in digits if d.shape[0] and d.min() != d.max()]
    if not varying:
        return np.arange(k)
    return np.lexsort(varying[::-1])
