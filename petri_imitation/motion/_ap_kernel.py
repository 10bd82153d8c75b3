"""Compiled (numba) loops of affinity propagation, one pass over a row per update.

Every element is computed with the IEEE operations scikit-learn's numpy updates apply, in
the same order (numba's default ``fastmath=False`` keeps LLVM from contracting ``a * b + c``
into a fused multiply-add or from reordering sums), so the messages are bit-identical to its
dense ones. (:func:`base_row` alone uses explicit fused multiply-adds, on purpose: it only
has to be deterministic and close to the BLAS product.) The column sums of ``max(R, 0)``
are accumulated row after row, from zeros, as numpy's sum over the rows of a matrix does.
``max(x, 0)`` is written ``x if x > 0 else 0`` and ``clip(x, 0, inf)`` ``0 if x < 0 else x``,
numpy's choices for signed zeros. argmax keeps the first maximum. The loops allocate nothing: every array comes from the
caller (numpy), so ``tracemalloc`` sees all the memory of a run.

One :func:`step` does the availability update of one iteration and the responsibility update
of the next, row after row, so each row of R and A is read and written once per iteration;
:func:`run` iterates to convergence without returning to Python.

Shapes: S, R, A (n, n) float64; X (n, d), XT (d, n) float64; ``diff`` (n, n) int8;
``colsum``, ``row`` (n,) float64; ``decisions`` (n,) bool. ``codes`` is the tuple
(X, XT, norms, diff, diagonal, exc_ptr, exc_col, exc_val) of ``_ap_storage.EncodedSimilarity``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, cast

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic


def _fma_intrinsic(typingctx: Any, a: Any, b: Any, c: Any) -> Any:
    """``a * b + c`` rounded once (LLVM's ``llvm.fma.f64``: exact by definition, on any machine)."""
    signature = types.float64(types.float64, types.float64, types.float64)

    def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
        function_type = ir.FunctionType(ir.DoubleType(), [ir.DoubleType()] * 3)
        return builder.call(cgutils.get_or_insert_function(builder.module, function_type, "llvm.fma.f64"), args)

    return signature, codegen


_fma = cast(Callable[[float, float, float], float], intrinsic(_fma_intrinsic))


def _bits_intrinsic(typingctx: Any, x: Any) -> Any:
    """The bit pattern of float64 ``x`` as int64."""

    def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


def _float_intrinsic(typingctx: Any, b: Any) -> Any:
    """The float64 whose bit pattern is int64 ``b``."""

    def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


_bits = cast(Callable[[float], int], intrinsic(_bits_intrinsic))
_float = cast(Callable[[int], float], intrinsic(_float_intrinsic))

Codes = tuple[np.ndarray, ...]
"""What rebuilds S row by row: (X, XT, norms, diff, diagonal, exc_ptr, exc_col, exc_val)."""


@njit(cache=True, nogil=True)
def _dot_first(xi: np.ndarray, XT: np.ndarray, out: np.ndarray) -> int:
    """The first up to four features of :func:`_dot_row` (from 0); returns how many."""
    n, d = XT.shape[1], XT.shape[0]
    if d >= 4:
        x0, x1, x2, x3 = xi[0], xi[1], xi[2], xi[3]
        t0, t1, t2, t3 = XT[0], XT[1], XT[2], XT[3]
        for j in range(n):
            out[j] = _fma(x3, t3[j], _fma(x2, t2[j], _fma(x1, t1[j], _fma(x0, t0[j], 0.0))))
        k = 4
    elif d >= 2:
        x0, x1, t0, t1 = xi[0], xi[1], XT[0], XT[1]
        for j in range(n):
            out[j] = _fma(x1, t1[j], _fma(x0, t0[j], 0.0))
        k = 2
    else:
        x0, t0 = xi[0], XT[0]
        for j in range(n):
            out[j] = _fma(x0, t0[j], 0.0)
        k = 1
    return k


@njit(cache=True, nogil=True)
def _dot_row(X: np.ndarray, XT: np.ndarray, i: int, out: np.ndarray) -> None:
    """``x_i . x_j`` for all j into ``out`` (n,): fused multiply-adds over the features in order, from 0,
    as OpenBLAS's kernels form ``X @ X.T`` (so the result mostly equals it); up to four features a pass."""
    n, d = XT.shape[1], XT.shape[0]
    xi = X[i]
    k = _dot_first(xi, XT, out)
    while k + 4 <= d:
        x0, x1, x2, x3 = xi[k], xi[k + 1], xi[k + 2], xi[k + 3]
        t0, t1, t2, t3 = XT[k], XT[k + 1], XT[k + 2], XT[k + 3]
        for j in range(n):
            out[j] = _fma(x3, t3[j], _fma(x2, t2[j], _fma(x1, t1[j], _fma(x0, t0[j], out[j]))))
        k += 4
    while k + 2 <= d:
        x0, x1, t0, t1 = xi[k], xi[k + 1], XT[k], XT[k + 1]
        for j in range(n):
            out[j] = _fma(x1, t1[j], _fma(x0, t0[j], out[j]))
        k += 2
    if k < d:
        x0, t0 = xi[k], XT[k]
        for j in range(n):
            out[j] = _fma(x0, t0[j], out[j])


@njit(cache=True, nogil=True)
def _base_value(dot: float, norm_i: float, norm_j: float) -> float:
    """``-max((-2 dot + |x_i|^2) + |x_j|^2, 0)``, numpy's order for the negative squared distance."""
    v = (-2.0 * dot + norm_i) + norm_j
    return -(v if v > 0.0 else 0.0)


@njit(cache=True, nogil=True)
def base_row(X: np.ndarray, XT: np.ndarray, norms: np.ndarray, i: int, out: np.ndarray) -> None:
    """The recomputable part of row ``i`` of S, ``-|x_i - x_j|^2`` (numpy's formula) for all j, into ``out``
    (n,). Deterministic (the same bits every time); it need not equal the BLAS-based S exactly,
    the stored ulp differences make up for the rest."""
    _dot_row(X, XT, i, out)
    ni = norms[i]
    for j in range(out.shape[0]):
        out[j] = _base_value(out[j], ni, norms[j])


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
def noisy_row(codes: Codes, i: int, out: np.ndarray) -> None:
    """Row ``i`` of the noisy S into ``out`` (n,): :func:`base_row`, plus ``diff[i]`` ulps (a difference
    of the float64 bit patterns), the exact exceptions of the row, and the diagonal entry."""
    X, XT, norms, diff, diagonal, exc_ptr, exc_col, exc_val = codes
    _dot_row(X, XT, i, out)
    ni, d_row = norms[i], diff[i]
    for j in range(out.shape[0]):
        out[j] = _float(_bits(_base_value(out[j], ni, norms[j])) + d_row[j])
    for e in range(exc_ptr[i], exc_ptr[i + 1]):
        out[exc_col[e]] = exc_val[e]
    out[i] = diagonal[i]


@njit(cache=True, nogil=True)
def decode(codes: Codes, out: np.ndarray) -> None:
    """The whole noisy S into ``out`` (n, n), row by row with :func:`noisy_row`."""
    for i in range(out.shape[0]):
        noisy_row(codes, i, out[i])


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
def step(
    S: np.ndarray,
    codes: Codes,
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
    """Availabilities from ``colsum_old`` (if ``do_a``; exemplar decisions into ``decisions``), then the
    next responsibilities (if ``do_r``; their column sums into ``colsum_new``), row after row.

    S is the stored noisy matrix (n, n), or, when it has no rows, each row is rebuilt from the
    ``codes`` by :func:`noisy_row` into ``row`` (n,)."""
    implicit = S.shape[0] == 0
    for i in range(R.shape[0]):
        if do_a:
            availability_row(R[i], A[i], colsum_old, i, damping, keep)
            decisions[i] = (A[i, i] + R[i, i]) > 0.0
        if do_r:
            if implicit:
                noisy_row(codes, i, row)
                responsibility_row(row, R[i], A[i], colsum_new, i, damping, keep)
            else:
                responsibility_row(S[i], R[i], A[i], colsum_new, i, damping, keep)


@njit(cache=True, nogil=True)
def _held(decisions: np.ndarray, history: np.ndarray, counts: np.ndarray, slot: int) -> tuple[bool, int]:
    """Store the decisions in ``history[slot]`` (window (c, n)); whether every point's decision held
    (or never came) over the window, and the number of exemplars."""
    window, n = history.shape
    exemplars, held = 0, True
    for i in range(n):
        new, old = decisions[i], history[slot, i]
        if new != old:
            counts[i] += 1 if new else -1
        history[slot, i] = new
        if new:
            exemplars += 1
        held = held and (counts[i] == window or counts[i] == 0)
    return held, exemplars


@njit(cache=True, nogil=True)
def run(
    S: np.ndarray,
    codes: Codes,
    row: np.ndarray,
    R: np.ndarray,
    A: np.ndarray,
    colsum: np.ndarray,
    colsum_next: np.ndarray,
    decisions: np.ndarray,
    history: np.ndarray,
    counts: np.ndarray,
    damping: float,
    keep: float,
    max_iter: int,
) -> tuple[int, bool]:
    """Iterate (from R = A = 0) until the decisions held for ``history.shape[0]`` iterations with an
    exemplar (scikit-learn's test), at most ``max_iter``; returns (iterations, converged). The last
    decisions are left in ``decisions``; ``history`` (c, n) bool and ``counts`` (n,) int64 start at 0."""
    step(S, codes, row, R, A, colsum, colsum_next, decisions, damping, keep, False, True)
    colsum, colsum_next = colsum_next, colsum
    window = history.shape[0]
    for it in range(max_iter):
        step(S, codes, row, R, A, colsum, colsum_next, decisions, damping, keep, True, it < max_iter - 1)
        colsum, colsum_next = colsum_next, colsum
        held, exemplars = _held(decisions, history, counts, it % window)
        if it >= window and held and exemplars > 0:
            return it + 1, True
    return max_iter, False
