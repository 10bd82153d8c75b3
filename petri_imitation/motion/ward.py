"""Hierarchical agglomerative clustering by minimum variance (Ward), through scipy, with its dendrogram."""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.cluster.hierarchy import fcluster, linkage
from sklearn.base import BaseEstimator, ClusterMixin

from ..learners import check_memory
from ._validate import as_features
from .errors import MotionError, NotFittedError

__all__ = ["WardClustering", "plot_dendrogram"]


class WardClustering(ClusterMixin, BaseEstimator):
    """Ward linkage on features ``X`` (n, d), cut into ``n_clusters`` flat clusters.

    Attributes after ``fit``: ``linkage_`` (scipy's (n - 1, 4) matrix), ``labels_`` (n,) in
    0..n_clusters-1, ``n_features_in_``. :meth:`cut` gives labels for another number of clusters.
    A scikit-learn clusterer (``clone``, ``get_params``, ``GridSearchCV``, ``check_estimator``).
    """

    def __init__(self, n_clusters: int = 2) -> None:
        self.n_clusters = n_clusters

    def fit(self, X: Any, y: Any = None) -> WardClustering:
        """Cluster the rows of ``X`` (n, d); ``y`` is ignored (scikit-learn's signature)."""
        features = as_features(X, "X")
        n = features.shape[0]
        whole = isinstance(self.n_clusters, int | np.integer) and not isinstance(self.n_clusters, bool)
        if not whole or not 1 <= self.n_clusters <= n:
            raise MotionError(f"n_clusters must be a whole number in 1..{n}, got {self.n_clusters!r}")
        # scipy's Ward linkage holds the condensed distances (n (n - 1) / 2 floats) and a working copy of them
        check_memory(8.0 * n * (n - 1), f"WardClustering.fit on {n:,} points (two condensed {n:,} x {n:,} distance "
                     "arrays)", "cluster a random subset of the points (or KMedoids on fewer)")
        self.n_features_in_ = features.shape[1]
        self.n_samples_ = n
        self.linkage_ = linkage(features, method="ward") if n > 1 else np.zeros((0, 4))
        self.labels_ = self.cut(self.n_clusters)
        return self

    def cut(self, n_clusters: int) -> np.ndarray:
        """Labels (n,) of the tree cut into ``n_clusters`` clusters."""
        if not hasattr(self, "linkage_"):
            raise NotFittedError("WardClustering is not fitted yet: call fit(X) first")
        if self.n_samples_ == 1:
            return np.zeros(1, dtype=np.intp)
        labels = fcluster(self.linkage_, t=n_clusters, criterion="maxclust")
        return np.asarray(np.unique(labels, return_inverse=True)[1], dtype=np.intp)

    def fit_predict(self, X: Any, y: Any = None, **kwargs: Any) -> np.ndarray:
        """``fit(X)`` and return ``labels_``."""
        return np.asarray(self.fit(X).labels_)


def plot_dendrogram(
    model: WardClustering, ax: Any, labels: list[str] | None = None, cuts: tuple[int, ...] = ()
) -> None:
    """Draw ``model``'s dendrogram on matplotlib axes ``ax``, with horizontal lines at the ``cuts`` cluster counts."""
    from scipy.cluster.hierarchy import dendrogram

    if not hasattr(model, "linkage_") or model.n_samples_ < 2:
        raise MotionError("a dendrogram needs a WardClustering fitted on at least two points")
    dendrogram(model.linkage_, ax=ax, labels=labels, leaf_font_size=6, color_threshold=0)
    heights = model.linkage_[:, 2]
    for k in cuts:
        if 1 < k <= model.n_samples_:
            level = 0.5 * (heights[-k] + heights[-k + 1]) if k > 1 else heights[-1]
            ax.axhline(level, linestyle="--", linewidth=0.8, color="tab:red")
            ax.text(ax.get_xlim()[1], level, f" {k} clusters", va="center", fontsize=7, color="tab:red")
    ax.set_ylabel("Ward distance")
