"""Per-place least and largest counts of packed safe markings, read off the words.

When every field of a graph's codec is one bit (a safe net), a place's largest count is
1 iff some marking has its bit set, its least count 0 iff some marking has it clear, and
a marking's total is the number of set bits of its words. OR- and AND-reductions of each
block of words, and a population count, give all of them without decoding the markings
into rows (which costs a byte per place per marking, and a strided argmin/argmax per
place: 7 s on Peterson-PT-3's 3.4 M markings of 244 places).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._packing import Codec
from ._planes import _POPCOUNT, PlanePlan, word_layout, words_of

#: Markings per block (words of one block are live at a time).
BLOCK = 1 << 16

_BYTE_POPCOUNT = _POPCOUNT.astype(np.uint8)  # set bits of each byte value (the table of :mod:`._planes`)


@dataclass(frozen=True)
class BitExtremes:
    """Least and largest count of each place with the first state of each, largest total."""

    low: np.ndarray         # (n_places,) int64, 0 or 1
    high: np.ndarray        # (n_places,) int64, 0 or 1
    low_state: np.ndarray   # (n_places,) int64, first state holding ``low``
    high_state: np.ndarray  # (n_places,) int64, first state holding ``high``
    top_total: int
    top_total_state: int


def applies(codec: Codec | None) -> bool:
    """Whether ``codec``'s keys are one-bit fields in words (the planes' codecs)."""
    return codec is not None and PlanePlan.applies(codec)


def _popcount(words: np.ndarray) -> np.ndarray:
    """Set bits of each row of ``words`` (k, n_words) int64, int64 of shape (k,)."""
    if hasattr(np, "bitwise_count"):  # numpy >= 2.0; unsigned: it counts a signed value's absolute value
        return np.bitwise_count(words.view(np.uint64)).sum(axis=1, dtype=np.int64)
    as_bytes = np.ascontiguousarray(words).view(np.uint8).reshape(words.shape[0], -1)
    return _BYTE_POPCOUNT[as_bytes].sum(axis=1, dtype=np.int64)


def bit_extremes(codec: Codec, keys: np.ndarray) -> BitExtremes:
    """:class:`BitExtremes` of the markings ``keys`` (of ``codec``, one-bit fields; at least one key)."""
    layout = word_layout(codec)
    assert layout is not None  # a word codec (see applies)
    col, bit = layout
    n_p = col.shape[0]
    one_state = np.full(n_p, -1, dtype=np.int64)   # first state with the bit set, -1: none yet
    zero_state = np.full(n_p, -1, dtype=np.int64)  # first state with the bit clear
    top_total, top_state = -1, 0
    for lo in range(0, keys.shape[0], BLOCK):
        words = words_of(codec, keys[lo:lo + BLOCK])
        for state, reduced, wanted in ((one_state, np.bitwise_or.reduce(words, axis=0), 1),
                                       (zero_state, np.bitwise_and.reduce(words, axis=0), 0)):
            # a bit set in the OR (clear in the AND) is set (clear) in some marking of the block
            present = ((reduced[col] >> bit) & 1) == wanted
            for p in np.flatnonzero(present & (state < 0)).tolist():
                column = (words[:, col[p]] >> bit[p]) & 1
                state[p] = lo + int(np.argmax(column == wanted))
        totals = _popcount(words)
        best = int(np.argmax(totals))
        if int(totals[best]) > top_total:
            top_total, top_state = int(totals[best]), lo + best
    high = (one_state >= 0).astype(np.int64)
    low = (zero_state < 0).astype(np.int64)
    return BitExtremes(low=low, high=high, low_state=np.where(zero_state >= 0, zero_state, 0),
                       high_state=np.where(one_state >= 0, one_state, 0), top_total=top_total,
                       top_total_state=top_state)
