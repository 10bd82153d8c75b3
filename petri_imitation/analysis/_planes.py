"""The enabling test on bit planes, for markings of one bit a place (safe nets).

When every place of a codec has a one-bit field whose bound is known, a marking is a
string of bits and a transition is enabled iff the bits of its input places are set and
the bits of the places its capacity rule needs empty. For a block of ``k`` markings the
explorer transposes the bits once into *planes* (plane ``i`` holds bit ``i`` of every
marking, packed 64 markings to a uint64), so that the test of every transition on the
whole block is a few whole-array ANDs on arrays of ``n_transitions x k / 64`` words,
with no Python work per transition. The enabled pairs come out in transition-major
order (then by marking), as the explorer's other path gives them.
"""

from __future__ import annotations

import numpy as np

from ..petrinet.net import PetriNet
from ._packing import Codec, PackedCodec, PairCodec, RowCodec, WordsCodec

#: Most markings in one block: a block's local indices fit uint16, whose stable sort is a radix sort.
MAX_BLOCK = 1 << 16

_POPCOUNT = np.array([bin(v).count("1") for v in range(256)], dtype=np.int64)
_BIT_AT = np.array([[b for b in range(8) if v >> b & 1] + [0] * (8 - bin(v).count("1")) for v in range(256)],
                   dtype=np.int64)  # (256, 8): the set bits of each byte value, lowest first
_BIT_AT_FLAT = _BIT_AT.reshape(-1)


def _transpose_bytes(x: np.ndarray) -> np.ndarray:
    """Each uint64 of ``x`` as an 8 x 8 bit matrix (bit ``8 r + c`` is row ``r``, column ``c``) transposed."""
    t = np.empty_like(x)
    for shift, mask in ((7, 0x00AA00AA00AA00AA), (14, 0x0000CCCC0000CCCC), (28, 0x00000000F0F0F0F0)):
        s, m = np.uint64(shift), np.uint64(mask)
        np.right_shift(x, s, out=t)  # in place: t = (x ^ (x >> s)) & m; x ^= t ^ (t << s)
        t ^= x
        t &= m
        x ^= t
        t <<= s
        x ^= t
    return x


def bit_planes(words: np.ndarray) -> np.ndarray:
    """Bit planes of markings given as words, int64 of shape (k, n_words).

    Returns uint64 of shape (64 n_words, ceil(k / 64)): bit ``s % 64`` of
    ``planes[64 c + b, s // 64]`` is bit ``b`` of word ``c`` of marking ``s`` (zero past ``k``).
    """
    k, n_words = words.shape
    padded = -(-k // 64) * 64
    if padded != k or words.dtype != np.dtype("<i8"):
        full = np.zeros((padded, n_words), dtype="<i8")
        full[:k] = words
        words = full
    by_state = np.ascontiguousarray(words).view(np.uint8).reshape(padded // 8, 8, 8 * n_words)
    # x[j, g]: byte j of markings 8g .. 8g + 7, one byte each (marking 8g + r in byte r)
    x = np.ascontiguousarray(by_state.transpose(2, 0, 1)).view(np.uint64)[:, :, 0]
    x = _transpose_bytes(x)  # now byte c of x[j, g] holds bit c of byte j of those 8 markings
    planes = np.ascontiguousarray(x.view(np.uint8).reshape(8 * n_words, padded // 8, 8).transpose(0, 2, 1))
    return planes.reshape(64 * n_words, padded // 64, 8).view(np.uint64)[:, :, 0]


def set_bits(packed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(row, column) of every set bit of ``packed`` (uint64, shape (rows, n)), row-major.

    Column ``c`` is bit ``c % 64`` of word ``c // 64`` of the row; both outputs int64. The
    words are scanned first and only the bytes of non-zero words after (enabled pairs are
    few and clustered: on Peterson-PT-3 one word in ten is non-zero).
    """
    words = packed.reshape(-1)
    word_at = np.flatnonzero(words)
    by_byte = words[word_at].view(np.uint8)
    byte_in = np.flatnonzero(by_byte)
    values = by_byte[byte_in]
    at = (word_at[byte_in >> 3] << 3) | (byte_in & 7)  # the byte's index in ``packed``'s bytes
    counts = _POPCOUNT[values]
    total = int(counts.sum())
    if total > at.shape[0]:  # some bytes hold several bits: one entry per bit
        which = np.repeat(np.arange(at.shape[0]), counts)
        starts = np.cumsum(counts) - counts
        nth = np.arange(total) - starts[which]
        at = at[which]
        bit = _BIT_AT_FLAT[(values[which].astype(np.int64) << 3) | nth]
    else:
        bit = _BIT_AT_FLAT[values.astype(np.int64) << 3]
    n_bytes = 8 * packed.shape[1]
    if n_bytes & (n_bytes - 1) == 0:  # a power of two: shifts, not divisions
        return at >> (n_bytes.bit_length() - 1), ((at & (n_bytes - 1)) << 3) | bit
    return at // n_bytes, (at % n_bytes) * 8 + bit


def word_layout(codec: Codec) -> tuple[np.ndarray, np.ndarray] | None:
    """(word column, bit) of each place's field in the words of :func:`words_of`, or None."""
    if isinstance(codec, WordsCodec):
        return codec.col.astype(np.int64), codec.shift.astype(np.int64)
    if isinstance(codec, PackedCodec):
        return np.zeros(len(codec.bits), dtype=np.int64), codec.shift.astype(np.int64)
    if isinstance(codec, PairCodec):
        col = (np.arange(len(codec.bits)) >= codec.split).astype(np.int64)
        return col, codec.shift.astype(np.int64)
    return None


def words_of(codec: Codec, keys: np.ndarray) -> np.ndarray:
    """The keys' fields as native int64 words, shape (k, n_words), laid out as :func:`word_layout` says."""
    if isinstance(codec, PackedCodec):
        return keys.reshape(-1, 1)
    assert isinstance(codec, WordsCodec | PairCodec)  # the planes apply to the three word codecs only
    return codec.native_words(keys)


class PlanePlan:
    """The enabling test of every transition on bit planes, for a codec of one-bit fields."""

    def __init__(self, net: PetriNet, codec: Codec) -> None:
        layout = word_layout(codec)
        assert layout is not None and self.applies(codec)
        col, bit = layout
        plane_of = col * 64 + bit
        i_mat = np.asarray(net.input_matrix)
        c_mat = np.asarray(net.incidence_matrix)
        caps = net.capacities
        n_t = net.n_transitions
        ones: list[list[int]] = []
        zeros: list[list[int]] = []
        dead = np.zeros(n_t, dtype=bool)
        for t in range(n_t):
            need = [int(p) for p in np.flatnonzero(i_mat[t])]
            dead[t] |= bool((i_mat[t, need] > 1).any())  # a one-bit field never holds 2 tokens
            ones.append([int(plane_of[p]) for p in need])
            empty: list[int] = []
            for p in np.flatnonzero(c_mat[t] > 0).tolist():
                cap = caps[p]
                if cap is None:
                    continue
                limit = cap - int(c_mat[t, p])
                if limit < 0:
                    dead[t] = True
                elif limit == 0:
                    empty.append(int(plane_of[p]))
            zeros.append(empty)
        self.n_t = n_t
        self.dead = np.flatnonzero(dead)
        self.ones = self._columns(ones)
        self.zeros = self._columns(zeros)

    @staticmethod
    def applies(codec: Codec) -> bool:
        """Whether ``codec`` is a word codec whose fields are all one bit, bounds known."""
        if isinstance(codec, RowCodec):
            return False
        return max(codec.bits) == 1 and all(codec.guaranteed)

    @staticmethod
    def _columns(lists: list[list[int]]) -> list[tuple[np.ndarray, np.ndarray]]:
        """Per depth ``i``: (transitions with more than ``i`` planes, their plane number ``i``)."""
        out = []
        for i in range(max((len(x) for x in lists), default=0)):
            ts = [t for t, x in enumerate(lists) if len(x) > i]
            out.append((np.array(ts, dtype=np.int64), np.array([lists[t][i] for t in ts], dtype=np.int64)))
        return out

    def enabled_pairs(self, words: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(marking, transition) of every enabled pair of a block, transition-major, int64 each.

        ``words`` (k, n_words) int64 as :func:`words_of` gives them, ``k <= MAX_BLOCK``.
        """
        k = words.shape[0]
        planes = bit_planes(words)  # zero past k
        n_cols = planes.shape[1]
        width = 1 << max(n_cols - 1, 0).bit_length()  # rows padded to a power of two (shifts, not divisions)
        if width != n_cols:
            padded = np.zeros((planes.shape[0], width), dtype=np.uint64)
            padded[:, :n_cols] = planes
            planes = padded
        first_t, first_p = self.ones[0] if self.ones else (np.zeros(0, dtype=np.int64),) * 2
        if first_t.shape[0] == self.n_t:  # every transition has an input: start from its first plane
            enabled = planes[first_p]
        else:  # transitions without inputs start from the block's markings
            enabled = np.zeros((self.n_t, width), dtype=np.uint64)
            enabled[:, :n_cols] = np.uint64(0xFFFFFFFFFFFFFFFF)
            if k % 64:
                enabled[:, n_cols - 1] = np.uint64((1 << (k % 64)) - 1)
            enabled[first_t] = planes[first_p]
        for ts, ps in self.ones[1:]:
            enabled[ts] &= planes[ps]
        for ts, ps in self.zeros:  # padding stays clear: a transition with an input has it there
            enabled[ts] &= ~planes[ps]
        enabled[self.dead] = 0
        t_of, local = set_bits(enabled)
        return local, t_of
