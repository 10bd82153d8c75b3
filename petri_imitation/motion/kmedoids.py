"""K-medoids by PAM (Kaufman and Rousseeuw): greedy BUILD, then best-improvement SWAP.

Each SWAP round evaluates every (medoid, non-medoid) exchange at once from the nearest and
second-nearest medoid distances (the FastPAM1 decomposition of Schubert and Rousseeuw), in
O(n^2 k) array operations, and takes the best one until no exchange lowers the total
deviation. Works on any dissimilarity matrix; ``metric="euclidean"`` builds it from features.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from sklearn.base import BaseEstimator, ClusterMixin

from ..learners import check_memory
from ._validate import as_features, as_square
from .errors import MotionError, NotFittedError

__all__ = ["KMedoids", "pam"]


def _build(D: np.ndarray, k: int) -> list[int]:
    medoids = [int(np.argmin(D.sum(axis=0)))]
    nearest = D[:, medoids[0]].copy()
    for _ in range(1, k):
        gain = np.maximum(nearest[:, None] - D, 0.0).sum(axis=0)
        gain[medoids] = -np.inf
        best = int(np.argmax(gain))
        medoids.append(best)
        np.minimum(nearest, D[:, best], out=nearest)
    return medoids


def _nearest_two(D: np.ndarray, medoids: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    to_medoids = D[:, medoids]
    order = np.argsort(to_medoids, axis=1, kind="stable")
    rows = np.arange(D.shape[0])
    first = to_medoids[rows, order[:, 0]]
    second = to_medoids[rows, order[:, 1]] if medoids.size > 1 else np.full(D.shape[0], np.inf)
    return order[:, 0], first, second


def _best_swap(D: np.ndarray, medoids: np.ndarray) -> tuple[float, int, int]:
    """Change of total deviation of the best exchange, the medoid slot and the candidate point."""
    owner, d1, d2 = _nearest_two(D, medoids)
    shared = (np.minimum(D, d1[None, :]) - d1[None, :]).sum(axis=1)
    d2_finite = np.where(np.isinf(d2), D.max() * 2 + 1.0, d2)
    extra = np.minimum(D, d2_finite[None, :]) - np.minimum(D, d1[None, :])
    onehot = np.zeros((D.shape[0], medoids.size))
    onehot[np.arange(D.shape[0]), owner] = 1.0
    delta = shared[:, None] + extra @ onehot
    delta[medoids, :] = np.inf
    candidate, slot = np.unravel_index(int(np.argmin(delta)), delta.shape)
    return float(delta[candidate, slot]), int(slot), int(candidate)


def pam(D: Any, k: int, max_swaps: int = 1000) -> tuple[np.ndarray, np.ndarray, float, int]:
    """Medoid indices (k,), labels (n,), total deviation and number of swaps for dissimilarities ``D`` (n, n)."""
    D = as_square(D, "D")
    n = D.shape[0]
    if not 1 <= k <= n:
        raise MotionError(f"n_clusters must lie in 1..{n} (the number of points), got {k}")
    medoids = np.array(_build(D, k), dtype=np.intp)
    swaps = 0
    tolerance = 1e-12 * max(float(np.abs(D).max()), 1.0)
    while swaps < max_swaps and k < n:
        change, slot, candidate = _best_swap(D, medoids)
        if change >= -tolerance:
            break
        medoids[slot] = candidate
        swaps += 1
    labels = np.argmin(D[:, medoids], axis=1)
    labels[medoids] = np.arange(k)
    cost = float(D[np.arange(n), medoids[labels]].sum())
    return medoids, labels, cost, swaps


class KMedoids(ClusterMixin, BaseEstimator):
    """K-medoids clustering (PAM). ``metric`` ``"euclidean"`` (features) or ``"precomputed"`` (dissimilarities).

    Attributes after ``fit``: ``medoid_indices_`` (k,), ``labels_`` (n,), ``inertia_`` (sum of
    distances to the medoids), ``n_swaps_``, ``cluster_centers_`` (euclidean only), ``n_features_in_``.
    A scikit-learn clusterer (``clone``, ``get_params``, ``GridSearchCV``, ``check_estimator``).
    """

    def __init__(self, n_clusters: int = 8, metric: str = "euclidean", max_swaps: int = 1000) -> None:
        self.n_clusters = n_clusters
        self.metric = metric
        self.max_swaps = max_swaps

    def fit(self, X: Any, y: Any = None) -> KMedoids:
        """Cluster ``X`` (features (n, d), or dissimilarities (n, n) when precomputed); ``y`` is ignored."""
        if self.metric == "euclidean":
            features = as_features(X, "X")
            n, d = features.shape
            check_memory(8.0 * n * n * (d + 3), f"KMedoids.fit on {n:,} points of {d} features (an n x n x d "
                         "difference array)", "cluster a random subset, or pass metric='precomputed' with your own "
                         "dissimilarities")
            diff = features[:, None, :] - features[None, :, :]
            D = np.sqrt(np.einsum("ijk,ijk->ij", diff, diff))
        elif self.metric == "precomputed":
            features = None
            D = as_square(X, "X (precomputed dissimilarities)")
            if (D < 0).any():
                raise MotionError("precomputed dissimilarities must be non-negative")
        else:
            raise MotionError(f"metric must be 'euclidean' or 'precomputed', got {self.metric!r}")
        self.n_features_in_ = D.shape[0] if features is None else features.shape[1]
        for name, value, low in (("n_clusters", self.n_clusters, 1), ("max_swaps", self.max_swaps, 0)):
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
                raise MotionError(f"{name} must be a whole number >= {low}, got {value!r}")
        medoids, labels, cost, swaps = pam(D, int(self.n_clusters), int(self.max_swaps))
        self.medoid_indices_, self.labels_, self.inertia_, self.n_swaps_ = medoids, labels, cost, swaps
        if features is not None:
            self.cluster_centers_ = features[medoids].copy()
        return self

    def fit_predict(self, X: Any, y: Any = None, **kwargs: Any) -> np.ndarray:
        """``fit(X)`` and return ``labels_``."""
        return np.asarray(self.fit(X).labels_)

    def __sklearn_tags__(self) -> Any:
        tags = super().__sklearn_tags__()
        tags.input_tags.pairwise = self.metric == "precomputed"
        return tags

    @property
    def exemplars_(self) -> np.ndarray:
        if not hasattr(self, "medoid_indices_"):
            raise NotFittedError("KMedoids is not fitted yet: call fit(X) first")
        return np.asarray(self.medoid_indices_)
