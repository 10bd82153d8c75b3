"""A cache of bool vectors over states, kept bit-packed.

Labelling many formulas over millions of states keeps one bool vector per
subformula, atom and transition: a byte a state each, gigabytes on wide nets.
:class:`MaskCache` stores them at one bit a state and keeps the few used last
unpacked, so repeated reads cost nothing and the rest cost an unpacking pass.
"""

from __future__ import annotations

from collections.abc import Hashable

import numpy as np

__all__ = ["MaskCache"]


class MaskCache:
    """Bool vectors by key (a dict's ``[]``, ``get``, ``in``, ``len``), stored at one bit an entry.

    Vectors handed out are read-only: they may be shared by later reads.

    Parameters
    ----------
    hot : int
        How many of the vectors read or stored last are also kept unpacked.
    """

    def __init__(self, hot: int = 16) -> None:
        self.hot = max(1, int(hot))
        self._packed: dict[Hashable, tuple[np.ndarray, int]] = {}
        self._unpacked: dict[Hashable, np.ndarray] = {}

    def __len__(self) -> int:
        return len(self._packed)

    def __contains__(self, key: Hashable) -> bool:
        return key in self._packed

    def __getitem__(self, key: Hashable) -> np.ndarray:
        mask = self._unpacked.pop(key, None)
        if mask is None:
            bits, size = self._packed[key]
            mask = np.unpackbits(bits, count=size).view(bool)
            mask.flags.writeable = False
        self._keep(key, mask)
        return mask

    def get(self, key: Hashable, default: np.ndarray | None = None) -> np.ndarray | None:
        """The vector stored under ``key``, else ``default``."""
        return self[key] if key in self._packed else default

    def __setitem__(self, key: Hashable, mask: np.ndarray) -> None:
        mask = np.asarray(mask, dtype=bool)
        if mask.ndim != 1:
            raise ValueError(f"a mask is one-dimensional, got shape {mask.shape}")
        self._packed[key] = (np.packbits(mask), int(mask.size))
        self._unpacked.pop(key, None)
        mask = mask.view()
        mask.flags.writeable = False
        self._keep(key, mask)

    @property
    def nbytes(self) -> int:
        """Bytes held: the packed vectors and the unpacked ones kept."""
        return sum(b.nbytes for b, _ in self._packed.values()) + sum(m.nbytes for m in self._unpacked.values())

    def _keep(self, key: Hashable, mask: np.ndarray) -> None:
        self._unpacked[key] = mask  # most recently used last
        while len(self._unpacked) > self.hot:
            del self._unpacked[next(iter(self._unpacked))]
