"""Deduplication of one BFS level's candidate successors (exact, on 64-bit hashes first).

A level's candidates are the pairs (frontier state, enabled transition); their hashes are
sorted into groups, each group checked to hold one key (or the level regrouped by the full
keys after a hash collision), and the new states are put in canonical key order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._packing import Codec, WordsCodec

#: Candidates checked on their keys at a time (bounds the temporaries of the exact check).
CHECK_BLOCK = 1 << 17


@dataclass
class Level:
    """A level's candidates deduplicated: ``order`` sorts them into groups of one marking each."""

    order: np.ndarray   # (n_cand,) int64, candidates grouped by marking
    starts: np.ndarray  # (n_groups,) int64, sorted position where each group starts
    first: np.ndarray   # (n_groups,) first candidate (smallest index) of each group
    hashes: np.ndarray  # (n_groups,) uint64, each group's hash
    keys: np.ndarray    # (n_groups,) each group's key

    def group(self) -> np.ndarray:
        """The group of each sorted position, shape (n_cand,), int64."""
        sizes = np.diff(self.starts, append=self.order.shape[0])
        return np.repeat(np.arange(self.starts.shape[0]), sizes)


def dedup_level(codec: Codec, frontier: np.ndarray, hashes: np.ndarray, src: np.ndarray, tt: np.ndarray) -> Level:
    """Group a level's candidates (successor ``tt[i]`` of frontier state ``src[i]``) by marking.

    Sorted on the 64-bit hashes; unless the hash is the key itself, each candidate is then
    checked against its group's key, and on any hash collision the level is grouped by the
    full keys instead (exact either way).
    """
    exact = codec.exact_hash
    order = np.argsort(hashes, kind="stable" if exact else "quicksort")
    sorted_h = hashes[order]
    is_first = np.empty(sorted_h.shape[0], dtype=bool)
    if is_first.shape[0]:
        is_first[0] = True
        np.not_equal(sorted_h[1:], sorted_h[:-1], out=is_first[1:])
    starts = np.flatnonzero(is_first)
    first = order[starts] if exact else (np.minimum.reduceat(order, starts) if starts.shape[0] else starts)
    uniq = sorted_h[starts]
    del sorted_h
    if exact:
        return Level(order, starts, first, uniq, uniq.view(np.int64))
    np.logical_not(is_first, out=is_first)  # now: position j is in the group of position j - 1
    inner = is_first
    wc = codec if isinstance(codec, WordsCodec) else None  # compared as native words: no void keys, no swaps
    fw = step = None
    if wc is not None:
        fw, step = wc.native_words(frontier), wc.delta_native
        reps = fw[src[first]] + step[tt[first]]
        level = Level(order, starts, first, uniq, wc.keys_of_words(reps))
    else:
        level = Level(order, starts, first, uniq, codec.successors(frontier, src[first], tt[first]))
    if starts.shape[0] < order.shape[0] and not _groups_hold_one_key(codec, frontier, fw, src, tt, order, inner):
        return _dedup_by_keys(codec, frontier, hashes, src, tt)
    return level


def _groups_hold_one_key(codec: Codec, frontier: np.ndarray, fw: np.ndarray | None, src: np.ndarray,
                         tt: np.ndarray, order: np.ndarray, inner: np.ndarray) -> bool:
    """Whether the candidates of every hash group share one key.

    ``order`` sorts the candidates by hash; ``inner[j]`` is True where sorted position ``j``
    is in the group of ``j - 1``; ``fw`` are the frontier's native words (WordsCodec) or None.

    Each candidate is compared with the one before it in sorted order (equal neighbours
    within a group make the whole group equal: no gather of the group's key), in blocks
    of ``CHECK_BLOCK``.
    """
    wc = codec if isinstance(codec, WordsCodec) else None
    for lo in range(1, order.shape[0], CHECK_BLOCK):  # in blocks: bounded temporaries
        hi = min(lo + CHECK_BLOCK, order.shape[0])
        if not inner[lo:hi].any():
            continue
        part = order[lo - 1:hi]  # one position of overlap: each position is compared with the one before
        if fw is not None and wc is not None:
            every = fw[src[part]] + wc.delta_native[tt[part]]
            differ = (every[1:] != every[:-1]).any(axis=1)
        else:
            every = codec.successors(frontier, src[part], tt[part])
            differ = every[1:] != every[:-1]
        if bool((differ & inner[lo:hi]).any()):
            return False
    return True


def _dedup_by_keys(codec: Codec, frontier: np.ndarray, hashes: np.ndarray, src: np.ndarray,
                   tt: np.ndarray) -> Level:
    """:func:`_dedup` on the full keys (after a hash collision within the level)."""
    keys = codec.successors(frontier, src, tt)
    order = np.argsort(keys, kind="stable")
    sorted_keys = keys[order]
    is_first = np.empty(sorted_keys.shape[0], dtype=bool)
    if is_first.shape[0]:
        is_first[0] = True
        is_first[1:] = sorted_keys[1:] != sorted_keys[:-1]
    first = order[is_first]
    return Level(order, np.flatnonzero(is_first), first, hashes[first], sorted_keys[is_first])


def canonical_order(codec: Codec, keys: np.ndarray) -> np.ndarray:
    """Indices that put ``keys`` (of ``codec``) in canonical order: markings compared from the last place."""
    if not codec.canonical:
        return np.lexsort(codec.decode(keys, np.int64).T)
    return np.argsort(keys, kind="stable")
