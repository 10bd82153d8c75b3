"""Affinity propagation (Frey and Dueck 2007; thesis section 3.2, equations 3.13 to 3.15).

Responsibilities ``r(j, k) = s(j, k) - max_{k' != k} (a(j, k') + s(j, k'))`` and availabilities
``a(j, k) = min(0, r(k, k) + sum_{j' not in {j, k}} max(0, r(j', k)))``,
``a(k, k) = sum_{j' != k} max(0, r(j', k))``, both damped. The run stops when the exemplar
decisions (``a(k, k) + r(k, k) > 0``) have held for ``convergence_iter`` iterations, and
``converged_`` says whether that happened within ``max_iter``. Ties are broken by adding tiny
seeded noise to the similarities (Frey and Dueck's degeneracy removal, as scikit-learn does
with the same random stream, so the labels agree at equal settings).

The messages are computed element by element with scikit-learn's floating-point operations
in its order: AP's decisions can turn on one-ulp differences, so anything less makes the
labels differ on near-ties. Three engines give the same bits:

- compiled (numba, ``_ap_kernel``; the default when numba imports): one pass over each row
  of R and A per iteration, the whole run in one compiled call. For features
  (``affinity="euclidean"``, at most ``IMPLICIT_MAX_FEATURES`` of them) S is not stored: each
  row is rebuilt from X and int8 ulp codes (``_ap_storage``), so the peak is about
  ``2.1 n^2`` float64 (R, A, the codes); over a precomputed S, about ``3 n^2`` (S, R, A);
- numpy (``_Messages``, when numba is missing or ``engine="numpy"``): numpy operations over
  blocks of rows with a small scratch block, about ``3 n^2``.

scikit-learn's peak is about ``6 n^2``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from types import ModuleType
from typing import Any

import numpy as np
from sklearn.base import BaseEstimator, ClusterMixin

from ..learners import check_memory
from ._ap_storage import EncodedSimilarity, encode
from ._validate import as_features, as_square
from .errors import MotionError, NotFittedError
from .similarity import negative_squared_euclidean, off_diagonal, resolve_preference

__all__ = ["AffinityPropagation", "APResult", "affinity_propagation", "cluster_features", "preference_sweep"]


@dataclass
class APResult:
    """Outcome of one run: exemplar indices (K,), labels (n,) in 0..K-1 (or -1), iterations, convergence."""

    exemplars: np.ndarray
    labels: np.ndarray
    n_iter: int
    converged: bool


def _rng(random_state: Any) -> np.random.RandomState:
    if random_state is None:
        return np.random.RandomState(0)
    if isinstance(random_state, np.random.RandomState):
        return random_state
    if isinstance(random_state, int | np.integer):
        return np.random.RandomState(int(random_state))
    raise MotionError(f"random_state must be None, an int or a numpy RandomState, got {random_state!r}")


def _check_settings(damping: float, max_iter: int, convergence_iter: int) -> None:
    if not 0.5 <= damping < 1.0:
        raise MotionError(f"damping must lie in [0.5, 1), got {damping}")
    if int(max_iter) < 1 or int(convergence_iter) < 1:
        raise MotionError(f"max_iter and convergence_iter must be positive, got {max_iter} and {convergence_iter}")


def _degenerate(S: np.ndarray, preference: np.ndarray | float) -> APResult | None:
    """One point, or all similarities and preferences equal: no messages to pass."""
    n = S.shape[0]
    if n == 1:
        return APResult(np.array([0]), np.array([0]), 0, True)
    pref = np.asarray(preference)
    if not np.all(pref == pref.flat[0]):
        return None
    value = S[0, 1]
    if not np.all(S[0, 1:] == value):  # the usual case, decided by the first row
        return None
    equal = (value == S) | np.eye(n, dtype=bool)
    if not equal.all():
        return None
    if pref.flat[0] > value:
        return APResult(np.arange(n), np.arange(n), 0, True)
    return APResult(np.array([0]), np.zeros(n, dtype=np.intp), 0, True)


def _add_noise(S: np.ndarray, rng: np.random.RandomState, block: int) -> None:
    eps, tiny = np.finfo(np.float64).eps, np.finfo(np.float64).tiny * 100
    for r0 in range(0, S.shape[0], block):
        rows = S[r0 : r0 + block]
        noise = rng.standard_normal(size=rows.shape)
        noise *= eps * rows + tiny
        rows += noise


class _Messages:
    """The responsibilities R and availabilities A (both (n, n)); :meth:`iterate` is one AP iteration.

    Every element is computed with the same floating-point operations in the same order as
    scikit-learn's dense updates, so the exemplar decisions are bit-identical at equal settings
    (AP's decisions can hinge on differences of one ulp: the tie-breaking noise is ``eps * s``).
    The updates run over blocks of rows with a small scratch block; the column sums of
    ``max(R, 0)`` are accumulated row after row, as numpy's reduction over the rows of the whole
    matrix does. Peak memory: S, R and A, about ``3 n^2`` float64 (scikit-learn: 5 to 6 ``n^2``).
    """

    def __init__(self, S: np.ndarray, damping: float, block: int) -> None:
        n = S.shape[0]
        self.S, self.damping, self.block, self.n = S, damping, block, n
        self.A = np.zeros((n, n))
        self.R = np.zeros((n, n))
        self.tmp = np.empty((min(block, n) + 1, n))  # row 0 carries the running column sum
        self.colsum = np.zeros(n)

    def _responsibilities(self, r0: int, r1: int) -> None:
        """``R = d R + (1 - d) R_new`` for rows ``r0:r1``; adds their ``max(r, 0)`` column sums
        (diagonal: ``r(k, k)``) to ``colsum``, row after row."""
        d = self.damping
        tmp = self.tmp[1 : 1 + r1 - r0]
        rows = np.arange(r1 - r0)
        S = self.S[r0:r1]
        np.add(self.A[r0:r1], S, out=tmp)
        best = np.argmax(tmp, axis=1)
        first = tmp[rows, best]
        tmp[rows, best] = -np.inf
        second = np.max(tmp, axis=1)
        np.subtract(S, first[:, None], out=tmp)
        tmp[rows, best] = S[rows, best] - second
        tmp *= 1.0 - d
        R = self.R[r0:r1]
        R *= d
        R += tmp
        np.maximum(R, 0.0, out=tmp)
        tmp[rows, rows + r0] = R[rows, rows + r0]
        self.tmp[0] = self.colsum
        np.sum(self.tmp[: 1 + r1 - r0], axis=0, out=self.colsum)

    def _availabilities(self, r0: int, r1: int) -> None:
        """``A = d A + (1 - d) A_new`` for rows ``r0:r1`` (equations 3.14 and 3.15)."""
        tmp = self.tmp[1 : 1 + r1 - r0]
        rows = np.arange(r1 - r0)
        index = (rows, rows + r0)
        R = self.R[r0:r1]
        np.maximum(R, 0.0, out=tmp)
        tmp[index] = R[index]
        tmp -= self.colsum  # -A_new before clipping
        diagonal = tmp[index].copy()
        np.clip(tmp, 0.0, np.inf, out=tmp)
        tmp[index] = diagonal
        tmp *= 1.0 - self.damping
        A = self.A[r0:r1]
        A *= self.damping
        A -= tmp

    def iterate(self) -> np.ndarray:
        """One AP iteration (responsibilities, then availabilities); returns its exemplar decisions (n,) bool."""
        n = self.n
        self.colsum.fill(0.0)
        for r0 in range(0, n, self.block):
            self._responsibilities(r0, min(n, r0 + self.block))
        for r0 in range(0, n, self.block):
            self._availabilities(r0, min(n, r0 + self.block))
        return np.asarray((np.diag(self.A) + np.diag(self.R)) > 0)

    def run(self, max_iter: int, convergence_iter: int) -> tuple[np.ndarray, int, bool]:
        """Iterate until the decisions hold ``convergence_iter`` iterations: (last decisions, iterations, converged)."""
        n = self.n
        history = np.zeros((n, convergence_iter), dtype=bool)
        iteration = 0
        decisions = np.zeros(n, dtype=bool)
        for iteration in range(max_iter):  # noqa: B007 - the count is reported
            decisions = self.iterate()
            history[:, iteration % convergence_iter] = decisions
            if iteration >= convergence_iter:
                held = history.sum(axis=1)
                if np.all((held == convergence_iter) | (held == 0)) and decisions.any():
                    return decisions, iteration + 1, True
        return decisions, iteration + 1, False

    def release(self) -> np.ndarray:
        """Drop R and A; return the noisy S (n, n)."""
        del self.R, self.A, self.tmp
        return self.S


class _KernelMessages:
    """R and A (both (n, n)) updated by the compiled loops of ``_ap_kernel``, one pass per row.

    One kernel step does the availabilities of one iteration and the responsibilities of the
    next (the first only the responsibilities), so each row of R and A is read and written once
    per iteration; :meth:`run` iterates to convergence in compiled code, :meth:`iterate` one
    iteration at a time (for checks). Bit-identical to :class:`_Messages`. S comes either stored
    (:meth:`dense`, peak about ``3 n^2`` float64) or rebuilt row by row from the features and
    codes (:meth:`implicit`, ``_ap_storage``: R, A and n^2 int8, about ``2.1 n^2``).
    """

    def __init__(self, source: tuple[Any, ...], n: int, damping: float, kernel: ModuleType) -> None:
        self.source, self.kernel = source, kernel  # (S, codes, row) as the kernel steps take them
        self.damping, self.keep = damping, 1.0 - damping
        self.R = np.zeros((n, n))
        self.A = np.zeros((n, n))
        self.colsum, self.next_colsum = np.zeros(n), np.zeros(n)
        self.decisions = np.zeros(n, dtype=bool)
        self.encoded: EncodedSimilarity | None = None
        self.started = False

    @classmethod
    def dense(cls, S: np.ndarray, damping: float, kernel: ModuleType) -> _KernelMessages:
        """Over the stored noisy S (n, n)."""
        none2, none1 = np.zeros((0, 0)), np.zeros(0)
        codes = (none2, none2, none1, np.zeros((0, 0), np.int8), none1, np.zeros(1, np.int64),
                 np.zeros(0, np.int32), none1)
        return cls((S, codes, none1), S.shape[0], damping, kernel)

    @classmethod
    def implicit(cls, encoded: EncodedSimilarity, damping: float, kernel: ModuleType) -> _KernelMessages:
        """Over S rebuilt from ``encoded`` row by row."""
        n = encoded.X.shape[0]
        messages = cls((np.zeros((0, 0)), encoded.arrays(), np.empty(n)), n, damping, kernel)
        messages.encoded = encoded
        return messages

    def _advance(self, do_a: bool, do_r: bool) -> None:
        self.kernel.step(*self.source, self.R, self.A, self.colsum, self.next_colsum, self.decisions,
                         self.damping, self.keep, do_a, do_r)
        if do_r:
            self.colsum, self.next_colsum = self.next_colsum, self.colsum

    def iterate(self, last: bool = False) -> np.ndarray:
        """One AP iteration; returns its exemplar decisions (n,) bool. ``last``: no next responsibilities."""
        if not self.started:
            self._advance(False, True)
            self.started = True
        self._advance(True, not last)
        return self.decisions.copy()

    def run(self, max_iter: int, convergence_iter: int) -> tuple[np.ndarray, int, bool]:
        """All iterations from R = A = 0: (last decisions (n,), iterations, converged)."""
        n = self.decisions.size
        history = np.zeros((convergence_iter, n), dtype=bool)
        counts = np.zeros(n, dtype=np.int64)
        n_iter, converged = self.kernel.run(*self.source, self.R, self.A, self.colsum, self.next_colsum,
                                            self.decisions, history, counts, self.damping, self.keep, max_iter)
        return self.decisions.copy(), int(n_iter), bool(converged)

    def release(self) -> np.ndarray:
        """Drop R and A; return the noisy S (n, n) (rebuilt bit for bit when implicit)."""
        del self.R, self.A
        if self.encoded is None:
            return self.source[0]
        S = self.encoded.decode(self.kernel)
        del self.source, self.encoded
        return S


_Engine = _Messages | _KernelMessages
ENGINES = ("auto", "compiled", "numpy")
IMPLICIT_MAX_FEATURES = 16
"""Most features for which S is recomputed per iteration instead of stored (beyond, storing is faster)."""


@lru_cache(maxsize=1)
def _compiled_kernel() -> ModuleType | None:
    try:
        from . import _ap_kernel
    except ImportError:  # numba missing or broken: the numpy updates
        return None
    return _ap_kernel


def _kernel(engine: str) -> ModuleType | None:
    """The compiled kernel module for ``engine`` ("auto": when numba imports), or None for numpy."""
    if engine not in ENGINES:
        raise MotionError(f"engine must be one of {ENGINES}, got {engine!r}")
    if engine == "numpy":
        return None
    kernel = _compiled_kernel()
    if kernel is None and engine == "compiled":
        raise MotionError("engine='compiled' needs numba, which does not import here")
    return kernel


def _assign(S: np.ndarray, exemplars: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Refine each cluster's exemplar (the member most similar to the others) and label every point."""
    K = exemplars.size
    c = np.argmax(S[:, exemplars], axis=1)
    c[exemplars] = np.arange(K)
    for k in range(K):
        members = np.flatnonzero(c == k)
        best = np.argmax(np.sum(S[members[:, None], members], axis=0))
        exemplars[k] = members[best]
    c = np.argmax(S[:, exemplars], axis=1)
    c[exemplars] = np.arange(K)
    labels = exemplars[c]
    centres = np.unique(labels)
    return centres, np.searchsorted(centres, labels)


def _run(messages: _Engine, n: int, max_iter: int, convergence_iter: int) -> tuple[APResult, np.ndarray]:
    """Pass the messages to convergence; returns the result and the noisy S (n, n)."""
    decisions, n_iter, converged = messages.run(max_iter, convergence_iter)
    S = messages.release()
    del messages
    exemplars = np.flatnonzero(decisions)
    if exemplars.size == 0:
        return APResult(np.array([], dtype=np.intp), np.full(n, -1, dtype=np.intp), n_iter, False), S
    centres, labels = _assign(S, exemplars)
    return APResult(centres, labels, n_iter, converged), S


def _dense_messages(S: np.ndarray, damping: float, block: int, kernel: ModuleType | None) -> _Engine:
    return _KernelMessages.dense(S, damping, kernel) if kernel is not None else _Messages(S, damping, block)


def _default_block(n: int) -> int:
    return max(1, (1 << 17) // n)


def affinity_propagation(
    S: Any,
    *,
    preference: Any = None,
    damping: float = 0.5,
    max_iter: int = 200,
    convergence_iter: int = 15,
    random_state: Any = None,
    copy: bool = True,
    block_rows: int | None = None,
    engine: str = "auto",
    max_memory_mb: float | None = None,
) -> APResult:
    """Cluster by affinity propagation over the similarity matrix ``S`` (shape (n, n), larger = more alike).

    ``preference``: a number, ``n`` numbers, ``"median"`` (default) or ``"minimum"`` of the
    off-diagonal similarities, or ``"quantile:q"``. ``random_state`` seeds the tie-breaking
    noise (``None`` means 0, so runs repeat). ``copy=False`` lets the run overwrite ``S``.
    ``block_rows`` sets the rows the numpy updates and the noise take at a time (default: about
    1 MB of scratch). ``engine``: ``"compiled"`` (numba loops, one pass per row), ``"numpy"``
    (row blocks of numpy operations), ``"auto"`` (compiled when numba imports); all give the
    same bits. Peak memory: S, R and A, about ``3 n^2`` float64; R and A (and S's copy) past
    ``max_memory_mb`` (default 3/4 of the RAM) are refused before they exist.
    Degenerate inputs: one point is its own cluster; when all similarities and preferences
    are equal, every point is an exemplar if the preference is larger, else one cluster.
    When no exemplar emerges, labels are -1 and ``converged`` is False.
    """
    _check_settings(damping, max_iter, convergence_iter)
    kernel = _kernel(engine)
    S = as_square(S, "S")
    n = S.shape[0]
    check_memory((3.0 if copy else 2.0) * n * n * 8, f"affinity_propagation on {n:,} points (R, A"
                 f"{' and a copy of S' if copy else ''}: {n:,} x {n:,} each)",
                 "cluster a random subset of the points, pass copy=False, or raise max_memory_mb", max_memory_mb)
    if copy:
        S = S.copy()
    elif not S.flags.c_contiguous or not S.flags.writeable:
        S = np.ascontiguousarray(S).copy()
    preference = resolve_preference(S, preference)
    trivial = _degenerate(S, preference)
    if trivial is not None:
        return trivial
    n = S.shape[0]
    block = int(block_rows) if block_rows is not None else _default_block(n)
    S.reshape(-1)[:: n + 1] = preference
    _add_noise(S, _rng(random_state), block)
    messages = _dense_messages(S, float(damping), block, kernel)
    del S
    return _run(messages, n, int(max_iter), int(convergence_iter))[0]


def cluster_features(
    X: np.ndarray,
    *,
    preference: Any = None,
    damping: float = 0.5,
    max_iter: int = 200,
    convergence_iter: int = 15,
    random_state: Any = None,
    engine: str = "auto",
) -> tuple[APResult, np.ndarray, np.ndarray | float]:
    """Affinity propagation over the rows of ``X`` (n, d) by negative squared Euclidean distance.

    Returns the result, the noisy S (n, n; preference and noise on it, as scikit-learn's
    ``affinity_matrix_``) and the preference used. With the compiled engine and ``d <=
    IMPLICIT_MAX_FEATURES``, S is not kept while the messages run: each row is rebuilt from X
    and the stored ulp differences (``_ap_storage``), so the peak is about ``2.1 n^2`` float64
    (R, A, n^2 int8) after a set-up of about ``1.3 n^2`` (S, its codes); else S is kept (about
    ``3 n^2``). A preference statistic (median, quantile) costs two more ``n^2`` at set-up.
    """
    _check_settings(damping, max_iter, convergence_iter)
    kernel = _kernel(engine)
    S = negative_squared_euclidean(X)
    preference_value = resolve_preference(S, preference)
    trivial = _degenerate(S, preference_value)
    if trivial is not None:
        return trivial, S, preference_value
    n = S.shape[0]
    S.reshape(-1)[:: n + 1] = preference_value
    rng, block = _rng(random_state), _default_block(n)
    encoded = None
    if kernel is not None and X.shape[1] <= IMPLICIT_MAX_FEATURES:
        encoded = encode(S, X, rng, block, kernel)  # None: too many exceptions, S holds the noisy matrix
    else:
        _add_noise(S, rng, block)
    messages: _Engine
    if encoded is not None and kernel is not None:
        del S
        messages = _KernelMessages.implicit(encoded, float(damping), kernel)
    else:
        messages = _dense_messages(S, float(damping), block, kernel)
        del S
    result, S = _run(messages, n, int(max_iter), int(convergence_iter))
    return result, S, preference_value


def preference_sweep(
    S: Any, preferences: Any = None, *, n_values: int = 25, **options: Any
) -> list[tuple[float, int]]:
    """Number of clusters found at each preference (thesis figures 4.5, 4.9, 4.11).

    ``preferences`` defaults to twice the minimum off-diagonal similarity and ``n_values``
    quantiles of the off-diagonal similarities (evenly spaced levels from 0 to 1), so the
    grid follows the similarities however skewed they are. Returns ``(preference, n_clusters)``
    pairs in the order of ``preferences`` (the default grid increases).
    """
    S = as_square(S, "S")
    if preferences is None:
        off = off_diagonal(S) if S.shape[0] > 1 else np.zeros(1)
        levels = np.quantile(off, np.linspace(0.0, 1.0, n_values))
        low = float(off.min())
        preferences = np.unique(np.concatenate(([2.0 * low if low < 0 else 0.5 * low], levels)))
    found: list[tuple[float, int]] = []
    for value in np.asarray(preferences, dtype=np.float64).reshape(-1):
        result = affinity_propagation(S, preference=float(value), **options)
        found.append((float(value), int(result.exemplars.size)))
    return found


class AffinityPropagation(ClusterMixin, BaseEstimator):
    """Affinity propagation with scikit-learn's constructor and attributes, plus ``converged_`` and ``exemplars_``.

    ``affinity="euclidean"`` clusters rows of ``X`` by negative squared Euclidean distance;
    ``"precomputed"`` takes ``X`` as the similarity matrix. Attributes after ``fit``:
    ``labels_`` (n,), ``cluster_centers_indices_`` = ``exemplars_`` (K,), ``cluster_centers_``
    (K, d; euclidean only), ``affinity_matrix_`` (without the noise), ``n_iter_``,
    ``converged_``, ``preference_`` (the value used). As in scikit-learn, ``affinity_matrix_``
    holds the preference on its diagonal and the tie-breaking noise after ``fit`` when the
    package computed it (euclidean) or when ``copy=False``; a user's precomputed matrix is
    copied unless ``copy=False``. Peak memory (compiled engine): about ``2.1 n^2`` float64 for
    euclidean with at most ``IMPLICIT_MAX_FEATURES`` features (S rebuilt per row from X; the
    noisy S is rebuilt whole at the end, for ``affinity_matrix_``), else about ``3 n^2``.
    ``n_features_in_`` is set by ``fit``. A scikit-learn clusterer (``clone``, ``get_params``,
    ``GridSearchCV``, ``check_estimator``).
    """

    def __init__(
        self,
        damping: float = 0.5,
        max_iter: int = 200,
        convergence_iter: int = 15,
        copy: bool = True,
        preference: Any = None,
        affinity: str = "euclidean",
        random_state: Any = None,
        max_memory_mb: float | None = None,
    ) -> None:
        self.damping = damping
        self.max_iter = max_iter
        self.convergence_iter = convergence_iter
        self.copy = copy
        self.preference = preference
        self.affinity = affinity
        self.random_state = random_state
        self.max_memory_mb = max_memory_mb

    def fit(self, X: Any, y: Any = None) -> AffinityPropagation:
        """Cluster ``X`` (features (n, d), or similarities (n, n) when precomputed); returns self.

        Refuses at once (:class:`~petri_imitation.learners.MemoryLimitError`) when the n x n
        matrices would not fit in ``max_memory_mb`` (default 3/4 of the RAM).
        """
        if self.affinity == "euclidean":
            features = as_features(X, "X")
            self._check_memory(features.shape[0])
            self.n_features_in_ = features.shape[1]
            result, self.affinity_matrix_, self.preference_ = cluster_features(
                features,
                preference=self.preference,
                damping=self.damping,
                max_iter=self.max_iter,
                convergence_iter=self.convergence_iter,
                random_state=self.random_state,
            )
            self.cluster_centers_ = features[result.exemplars].copy()
        elif self.affinity == "precomputed":
            result = self._fit_precomputed(X)
        else:
            raise MotionError(f"affinity must be 'euclidean' or 'precomputed', got {self.affinity!r}")
        self.labels_ = result.labels
        self.cluster_centers_indices_ = result.exemplars
        self.n_iter_ = result.n_iter
        self.converged_ = result.converged
        return self

    def _check_memory(self, n: int) -> None:
        """About 3 n x n float64 (S, R, A; see the class text), before any of them exists."""
        check_memory(3.0 * n * n * 8, f"AffinityPropagation.fit on {n:,} points (three {n:,} x {n:,} matrices)",
                     "cluster a random subset of the points (or KMedoids / WardClustering on fewer), "
                     "or raise max_memory_mb", self.max_memory_mb)

    def _fit_precomputed(self, X: Any) -> APResult:
        if hasattr(X, "shape") and len(X.shape) == 2:
            self._check_memory(int(X.shape[0]))
        S = as_square(X, "X (precomputed similarities)")
        self.n_features_in_ = S.shape[0]
        own = not (isinstance(X, np.ndarray) and np.shares_memory(S, X))
        self.affinity_matrix_ = S
        self.preference_ = resolve_preference(S, self.preference)
        return affinity_propagation(
            S,
            preference=self.preference_,
            damping=self.damping,
            max_iter=self.max_iter,
            convergence_iter=self.convergence_iter,
            random_state=self.random_state,
            copy=self.copy and not own,
            max_memory_mb=self.max_memory_mb,
        )

    @property
    def exemplars_(self) -> np.ndarray:
        """Indices of the exemplars (same as ``cluster_centers_indices_``)."""
        if not hasattr(self, "cluster_centers_indices_"):
            raise NotFittedError("AffinityPropagation is not fitted yet: call fit(X) first")
        return np.asarray(self.cluster_centers_indices_)

    def fit_predict(self, X: Any, y: Any = None, **kwargs: Any) -> np.ndarray:
        """``fit(X)`` and return ``labels_``."""
        return np.asarray(self.fit(X).labels_)

    def __sklearn_tags__(self) -> Any:
        tags = super().__sklearn_tags__()
        tags.input_tags.pairwise = self.affinity == "precomputed"
        return tags

    def predict(self, X: Any) -> np.ndarray:
        """Nearest exemplar of each row of ``X`` (euclidean affinity only), shape (m,)."""
        if not hasattr(self, "labels_"):
            raise NotFittedError("AffinityPropagation is not fitted yet: call fit(X) first")
        if not hasattr(self, "cluster_centers_"):
            raise MotionError("predict needs an AffinityPropagation fitted with affinity='euclidean'")
        points = as_features(X, "X")
        if points.shape[1] != self.n_features_in_:
            raise MotionError(f"X has {points.shape[1]} features, but AffinityPropagation is expecting "
                              f"{self.n_features_in_} features as input")
        if self.cluster_centers_.shape[0] == 0:
            return np.full(points.shape[0], -1, dtype=np.intp)
        distance = ((points[:, None, :] - self.cluster_centers_[None, :, :]) ** 2).sum(axis=2)
        return np.asarray(np.argmin(distance, axis=1))
