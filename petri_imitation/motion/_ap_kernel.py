"""Compiled (numba) loops of affinity propagation, one pass over a row per update.

Every element is computed with the IEEE operations scikit-learn's numpy updates apply, in
the same order (numba's default ``fastmath=False`` keeps LLVM from contracting ``a * b + c``
into a fused multiply-add or from reordering sums), so the messages are bit-identical to its
dense ones. The column sums of ``max(R, 0)`` are accumulated row after row, from zeros, as
numpy's sum over the rows of an (n, n) matrix does. ``max(x, 0)`` is written ``x if x > 0
else 0`` and ``clip(x, 0, inf)`` ``0 if x < 0 else x``, numpy's choices for signed zeros.
argmax keeps the first maximum. The loops allocate nothing: every array comes from the
caller (numpy), so ``tracemalloc`` sees all the memory of a run.

One call of :func:`step_dense` / :func:`step_implicit` does the availability update of one
iteration and the responsibility update of the next, row after row, so each row of R and A
is read and written once per iteration.

Shapes: S, R, A (n, n) float64; X (n, d), XT (d, n) float64; ``diff`` (n, n) int8;
``colsum``, ``row`` (n,) float64; ``decisions`` (n,) bool.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def base_row(X: np.ndarray, XT: np.ndarray, norms: np.ndarray, i: int, out: np.ndarray) -> None:
    """``-max((-2 x_i . x_j + |x_i|^2) + |x_j|^2, 0)`` for all j into ``out`` (n,): the recomputable
    part of row ``i`` of S. Deterministic (the same bits every time; IEEE order, no FMA); it need
    not equal the BLAS-based S, the stored ulp differences make up for that."""
    n, d = XT.shape[1], XT.shape[0]
    xi = X[i]
    for j in range(n):
        out[j] = 0.0
    k = 0
    while k + 4 <= d:  # four features per pass over the row: fewer loads and stores
        x0, x1, x2, x3 = xi[k], xi[k + 1], xi[k + 2], xi[k + 3]
        t0, t1, t2, t3 = XT[k], XT[k + 1], XT[k + 2], XT[k + 3]
        for j in range(n):
            out[j] = (((out[j] + x0 * t0[j]) + x1 * t1[j]) + x2 * t2[j]) + x3 * t3[j]
        k += 4
    while k < d:
        x0, t0 = xi[k], XT[k]
        for j in range(n):
            out[j] += x0 * t0[j]
        k += 1
    ni = norms[i]
    for j in range(n):
        v = (-2.0 * out[j] + ni) + norms[j]
        out[j] = -(v if v > 0.0 else 0.0)


@njit(cache=True, nogil=True)
def noise_and_encode(
    S_rows: np.ndarray,
    noise: np.ndarray,
    r0: int,
    eps: float,
    tiny: float,
    X: np.ndarray,
    XT: np.ndarray,
    norms: np.ndarray,
    diff_rows: np.ndarray,
    diagonal: np.ndarray,
    row: np.ndarray,
) -> None:
    """Rows ``r0 ..`` of S (``S_rows``, (b, n)) get scikit-learn's noise ``s + (eps s + tiny) z`` in place,
    and ``diff_rows`` (b, n) int8 their ulp difference to :func:`base_row`, or -128 where it does not
    fit in [-127, 127] (an exception, stored exactly by the caller); the diagonal goes to ``diagonal``."""
    for b in range(S_rows.shape[0]):
        i = r0 + b
        s, z, dr = S_rows[b], noise[b], diff_rows[b]
        for j in range(s.shape[0]):
            s[j] = s[j] + (eps * s[j] + tiny) * z[j]
        base_row(X, XT, norms, i, row)
        sb, bb = s.view(np.int64), row.view(np.int64)
        for j in range(s.shape[0]):
            delta = sb[j] - bb[j]
            dr[j] = delta if -127 <= delta <= 127 else -128
        dr[i] = 0
        diagonal[i] = s[i]


@njit(cache=True, nogil=True)
def noisy_row(
    X: np.ndarray,
    XT: np.ndarray,
    norms: np.ndarray,
    diff: np.ndarray,
    diagonal: np.ndarray,
    exc_ptr: np.ndarray,
    exc_col: np.ndarray,
    exc_val: np.ndarray,
    i: int,
    out: np.ndarray,
) -> None:
    """Row ``i`` of the noisy S into ``out`` (n,): :func:`base_row`, plus ``diff[i]`` ulps (a difference
    of the float64 bit patterns), the exact exceptions of the row, and the diagonal entry."""
    base_row(X, XT, norms, i, out)
    bits = out.view(np.int64)
    d_row = diff[i]
    for j in range(out.shape[0]):
        bits[j] += d_row[j]
    for e in range(exc_ptr[i], exc_ptr[i + 1]):
        out[exc_col[e]] = exc_val[e]
    out[i] = diagonal[i]


@njit(cache=True, nogil=True)
def decode(
    X: np.ndarray,
    XT: np.ndarray,
    norms: np.ndarray,
    diff: np.ndarray,
    diagonal: np.ndarray,
    exc_ptr: np.ndarray,
    exc_col: np.ndarray,
    exc_val: np.ndarray,
    out: np.ndarray,
) -> None:
    """The whole noisy S into ``out`` (n, n), row by row with :func:`noisy_row`."""
    for i in range(out.shape[0]):
        noisy_row(X, XT, norms, diff, diagonal, exc_ptr, exc_col, exc_val, i, out[i])


@njit(cache=True, nogil=True)
def availability_row(
    R_row: np.ndarray, A_row: np.ndarray, colsum: np.ndarray, i: int, damping: float, keep: float
) -> None:
    """``a = d a - (1 - d) clip(rp - colsum, 0)`` for row ``i`` (diagonal: unclipped, ``rp = r``)."""
    n = R_row.shape[0]
    a_ii = A_row[i]
    for j in range(n):
        r = R_row[j]
        t = (r if r > 0.0 else 0.0) - colsum[j]
        t = 0.0 if t < 0.0 else t
        A_row[j] = A_row[j] * damping - t * keep
    t = R_row[i] - colsum[i]
    A_row[i] = a_ii * damping - t * keep


@njit(cache=True, nogil=True)
def _accumulate(R_row: np.ndarray, colsum: np.ndarray, i: int) -> None:
    """``colsum += max(R_row, 0)`` with ``R_row[i]`` itself on the diagonal; row 0 starts from zeros
    (as numpy's sum: ``0.0 + x``, which turns -0.0 into 0.0)."""
    n = R_row.shape[0]
    if i == 0:
        for j in range(n):
            colsum[j] = 0.0
    for j in range(i):
        r = R_row[j]
        colsum[j] += r if r > 0.0 else 0.0
    colsum[i] += R_row[i]
    for j in range(i + 1, n):
        r = R_row[j]
        colsum[j] += r if r > 0.0 else 0.0


@njit(cache=True, nogil=True)
def responsibility_row(
    S_row: np.ndarray, R_row: np.ndarray, A_row: np.ndarray, colsum: np.ndarray, i: int, damping: float, keep: float
) -> None:
    """``r = d r + (1 - d) (s - max_{k' != k} (a + s))`` for row ``i``; adds ``max(r, 0)`` (diagonal:
    ``r``) to ``colsum`` (row 0: starts from zeros). The first maximum wins ties, as ``np.argmax``."""
    n = S_row.shape[0]
    first, second, best = -np.inf, -np.inf, 0
    for j in range(n):
        v = A_row[j] + S_row[j]
        if v > first:
            second, first, best = first, v, j
        elif v > second:
            second = v
    r_best = R_row[best]
    for j in range(n):
        R_row[j] = R_row[j] * damping + (S_row[j] - first) * keep
    R_row[best] = r_best * damping + (S_row[best] - second) * keep
    _accumulate(R_row, colsum, i)


@njit(cache=True, nogil=True)
def _decide_and_availability(
    R: np.ndarray, A: np.ndarray, colsum: np.ndarray, i: int, damping: float, keep: float, decisions: np.ndarray
) -> None:
    availability_row(R[i], A[i], colsum, i, damping, keep)
    decisions[i] = (A[i, i] + R[i, i]) > 0.0


@njit(cache=True, nogil=True)
def step_dense(
    S: np.ndarray,
    R: np.ndarray,
    A: np.ndarray,
    colsum_old: np.ndarray,
    colsum_new: np.ndarray,
    decisions: np.ndarray,
    damping: float,
    keep: float,
    do_a: bool,
    do_r: bool,
) -> None:
    """Availabilities from ``colsum_old`` (if ``do_a``; exemplar decisions into ``decisions``), then
    the next responsibilities (if ``do_r``; their column sums into ``colsum_new``), row by row."""
    for i in range(S.shape[0]):
        if do_a:
            _decide_and_availability(R, A, colsum_old, i, damping, keep, decisions)
        if do_r:
            responsibility_row(S[i], R[i], A[i], colsum_new, i, damping, keep)


@njit(cache=True, nogil=True)
def step_implicit(
    X: np.ndarray,
    XT: np.ndarray,
    norms: np.ndarray,
    diff: np.ndarray,
    diagonal: np.ndarray,
    exc_ptr: np.ndarray,
    exc_col: np.ndarray,
    exc_val: np.ndarray,
    row: np.ndarray,
    R: np.ndarray,
    A: np.ndarray,
    colsum_old: np.ndarray,
    colsum_new: np.ndarray,
    decisions: np.ndarray,
    damping: float,
    keep: float,
    do_a: bool,
    do_r: bool,
) -> None:
    """:func:`step_dense` with each row of S rebuilt by :func:`noisy_row` into ``row`` (n,)."""
    for i in range(R.shape[0]):
        if do_a:
            _decide_and_availability(R, A, colsum_old, i, damping, keep, decisions)
        if do_r:
            noisy_row(X, XT, norms, diff, diagonal, exc_ptr, exc_col, exc_val, i, row)
            responsibility_row(row, R[i], A[i], colsum_new, i, damping, keep)
