"""The noisy similarity matrix of affinity propagation over features, stored in about ``n^2 / 8`` float64.

For ``affinity="euclidean"``, S is a function of the features X, so it need not be kept:
each row is recomputed when needed (:func:`._ap_kernel.base_row`, deterministic, the same bits
every time), and only what turns the recomputation into scikit-learn's noisy S is stored: the
difference of their float64 bit patterns, in ulps, as int8, the diagonal (preference plus
noise) as float64, and the entries whose difference does not fit in [-127, 127] (sign changes
near 0, duplicate points, where S = 0 and the noise is ``tiny * noise``, rounding differences
of the BLAS product) exactly, as a row-compressed list of (column, float64 value).
Rebuilding a row is then exact (:func:`._ap_kernel.noisy_row`).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import ModuleType

import numpy as np

EXCEPTION_LIMIT = 1.0 / 16.0
"""Largest fraction of the n^2 entries stored as exceptions (12 bytes each) before the dense path is used."""


@dataclass
class EncodedSimilarity:
    """Features X (n, d) and XT (d, n), squared row norms (n,), int8 ulp differences (n, n), the noisy
    diagonal (n,), and the exceptions: row pointers (n + 1,), columns and values, row after row."""

    X: np.ndarray
    XT: np.ndarray
    norms: np.ndarray
    diff: np.ndarray
    diagonal: np.ndarray
    exc_ptr: np.ndarray
    exc_col: np.ndarray
    exc_val: np.ndarray

    def arrays(self) -> tuple[np.ndarray, ...]:
        """The arrays in the order the kernels take them."""
        return (self.X, self.XT, self.norms, self.diff, self.diagonal, self.exc_ptr, self.exc_col, self.exc_val)

    def decode(self, kernel: ModuleType) -> np.ndarray:
        """The noisy S (n, n), bit for bit."""
        n = self.X.shape[0]
        S = np.empty((n, n))
        kernel.decode(self.arrays(), S)
        return S


def encode(
    S: np.ndarray, X: np.ndarray, rng: np.random.RandomState, block: int, kernel: ModuleType
) -> EncodedSimilarity | None:
    """Add scikit-learn's tie-breaking noise to ``S`` (n, n; preference on the diagonal) in place, drawn
    row block after row block from ``rng``, and encode the noisy S against the features ``X`` (n, d).

    Returns None when more than ``EXCEPTION_LIMIT`` of the entries would be exceptions (``S`` then
    holds the noisy matrix, for the dense path).
    """
    n = S.shape[0]
    X = np.ascontiguousarray(X, dtype=np.float64)
    XT = np.ascontiguousarray(X.T)
    norms = np.einsum("ij,ij->i", X, X)
    diff = np.empty((n, n), dtype=np.int8)
    diagonal = np.empty(n)
    row = np.empty(n)
    eps, tiny = float(np.finfo(np.float64).eps), float(np.finfo(np.float64).tiny * 100)
    for r0 in range(0, n, block):
        rows = S[r0 : r0 + block]
        noise = rng.standard_normal(size=rows.shape)
        kernel.noise_and_encode(rows, noise, r0, eps, tiny, X, XT, norms, diff[r0 : r0 + block], diagonal, row)
    rows_e, cols_e = np.nonzero(diff == -128)
    if rows_e.size > EXCEPTION_LIMIT * n * n:
        return None
    diff[rows_e, cols_e] = 0
    exc_ptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows_e, minlength=n), out=exc_ptr[1:])
    exc_val = S[rows_e, cols_e]
    return EncodedSimilarity(X, XT, norms, diff, diagonal, exc_ptr, cols_e.astype(np.int32), exc_val)
