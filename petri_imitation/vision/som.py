"""A self-organising map (Kohonen), as in thesis section 3.3.

Units sit on a rectangular or hexagonal grid; each holds a weight vector in feature space.
A sample's best-matching unit (BMU) is the unit whose weights are nearest (equation 3.17).
Training pulls the BMU and its grid neighbours toward the sample, with the Gaussian
neighbourhood ``exp(-|r_c - r_win|^2 / (2 sigma^2))`` of equation 3.16 (cut to zero beyond
3 sigma) and the update of 3.18;
after each epoch the learning rate and the neighbourhood width shrink by the factors
``learning_rate_decay`` and ``sigma_decay`` (equations 3.19, 3.20).

Two ways to train, selectable: ``"online"`` is the thesis's sample-by-sample rule;
``"batch"`` is Kohonen's batch map (each epoch sets every unit to the neighbourhood-weighted
mean of the samples, computed from per-unit sums, so an epoch costs O(N D + U^2 D)) and has
no learning rate. ``partial_fit`` always learns online, so the map keeps learning from new
frames after it was fitted.

Unit indices are row-major: unit ``i`` is at grid row ``i // cols``, column ``i % cols``.

References: T. Kohonen, "Self-organized formation of topologically correct feature maps",
Biological Cybernetics 43 (1982); T. Kohonen, "Essentials of the self-organizing map",
Neural Networks 37 (2013) (the batch map).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Hashable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from sklearn.base import BaseEstimator, TransformerMixin

from ..learners import NotFittedError, check_memory, one_blas_thread
from ._som_refine import Refinement, batch_step, quantise, refine
from .errors import VisionError

__all__ = ["SelfOrganizingMap", "NEIGHBORHOODS"]

#: Neighbourhood functions of the distance d on the grid (grid units) and the width sigma.
NEIGHBORHOODS = ("gaussian", "bubble", "triangle", "mexican_hat")
_TOPOLOGIES = ("rectangular", "hexagonal")
_TRAININGS = ("batch", "online")
_INITS = ("pca", "random")
_TINY = 1e-12
_REFINE_RADIUS = 2.0  # grid units: a dead unit may split a live unit this near on the grid


class SelfOrganizingMap(TransformerMixin, BaseEstimator):
    """A self-organising map of ``rows x cols`` units (a scikit-learn transformer).

    Parameters
    ----------
    rows, cols : grid size (units = rows * cols), default 10 x 10.
    topology : ``"rectangular"`` (neighbours: the 8 around a unit) or ``"hexagonal"``
        (odd rows shifted by half a unit; neighbours: the 6 at distance 1).
    training : ``"batch"`` (default) or ``"online"`` for :meth:`fit`.
    epochs : epochs :meth:`fit` trains, >= 1 (default 20).
    neighborhood : the neighbourhood function of the grid distance d: ``"gaussian"`` (default,
        ``exp(-d^2 / 2 sigma^2)`` cut to zero beyond 3 sigma, equation 3.16), ``"bubble"`` (1 within
        sigma, else 0), ``"triangle"`` (``max(0, 1 - d / sigma)``) or ``"mexican_hat"``
        (``exp(-d^2 / 2 sigma^2) (1 - d^2 / sigma^2)``, negative far out: online training only).
    learning_rate : initial alpha of the online rule, 0 < alpha < 1.
    sigma : initial neighbourhood width in grid units; default ``max(rows, cols) / 2``.
    learning_rate_decay, sigma_decay : the per-epoch factors c1, c2 of equations 3.19-3.20;
        ``None`` derives them so that alpha and sigma reach ``final_learning_rate`` and
        ``final_sigma`` at the last epoch of :meth:`fit`.
    final_learning_rate, final_sigma : end values used when a decay is ``None``.
    init : ``"pca"`` (grid spread over the first two principal components) or ``"random"``
        (weights copied from randomly chosen samples).
    refine : after :meth:`fit`, a convergence phase at the last epoch's neighbourhood (default on).
        A unit that wins no sample is put on the worst-quantised sample of the live unit within
        2 grid units that has the largest distortion, then ``refine_steps`` batch steps run; the
        move is kept only when the quantisation error on the training data falls (so it never
        rises) and the topographic error does not rise by more than the relative QE gain. It
        lets the batch map leave the k-means-like local minimum where one unit holds several
        clusters while a dead neighbour sits between them (see ``_som_refine``).
    refine_trials : at most this many moves are tried (each costs about ``refine_steps`` epochs);
        ``refine_trials // 2`` failed moves in a row end the phase early.
    refine_steps : batch steps after each move, >= 1.
    random_state : seed (int), ``numpy.random.Generator`` or None.
    max_memory_mb : refuse a map whose unit-by-unit matrices (about ``3 U^2`` float64 for
        U = rows * cols units, plus ``2 N U`` for N samples) would not fit; default 3/4 of the RAM
        (:class:`~petri_imitation.learners.MemoryLimitError`, before anything is allocated).

    Attributes
    ----------
    weights_ : shape (rows * cols, n_features), the units' weight vectors.
    grid_ : shape (rows * cols, 2), each unit's position on the grid (x, y).
    n_features_in_ : number of features seen in :meth:`fit`.
    learning_rate_, sigma_ : current values (after the last epoch).
    n_epochs_ : epochs trained so far (``partial_fit`` counts one per call).
    n_refined_ : moves the convergence phase kept in the last :meth:`fit` (0 without ``refine``).

    Examples
    --------
    >>> import numpy as np
    >>> X = np.r_[np.zeros((20, 2)), np.ones((20, 2)) * 5]
    >>> som = SelfOrganizingMap(3, 3, epochs=10, random_state=0).fit(X)
    >>> bool(som.predict(X[:1])[0] != som.predict(X[-1:])[0])
    True
    """

    weights_: NDArray[np.float64]

    def __init__(
        self,
        rows: int = 10,
        cols: int = 10,
        topology: str = "rectangular",
        *,
        training: str = "batch",
        epochs: int = 20,
        neighborhood: str = "gaussian",
        learning_rate: float = 0.5,
        sigma: float | None = None,
        learning_rate_decay: float | None = None,
        sigma_decay: float | None = None,
        final_learning_rate: float = 0.01,
        final_sigma: float = 0.5,
        init: str = "pca",
        refine: bool = True,
        refine_trials: int = 60,
        refine_steps: int = 1,
        random_state: Any = None,
        max_memory_mb: float | None = None,
    ) -> None:
        self.rows = rows
        self.cols = cols
        self.topology = topology
        self.training = training
        self.epochs = epochs
        self.neighborhood = neighborhood
        self.learning_rate = learning_rate
        self.sigma = sigma
        self.learning_rate_decay = learning_rate_decay
        self.sigma_decay = sigma_decay
        self.final_learning_rate = final_learning_rate
        self.final_sigma = final_sigma
        self.init = init
        self.refine = refine
        self.refine_trials = refine_trials
        self.refine_steps = refine_steps
        self.random_state = random_state
        self.max_memory_mb = max_memory_mb

    # ------------------------------------------------------------------ learning
    def fit(self, X: ArrayLike, y: Any = None) -> SelfOrganizingMap:
        """Learn the map from ``X``, shape (n_samples, n_features), over ``epochs`` epochs; ``y`` is ignored."""
        self._check_params()
        epochs = self.epochs
        data = _as_samples(X, "fit")
        with one_blas_thread():  # its products (N x D by D x U) are small: see learners.one_blas_thread
            self._train(data, epochs)
        return self

    def _train(self, data: NDArray[np.float64], epochs: int) -> None:
        rng = np.random.default_rng(self.random_state)
        self._start(data, rng)
        alpha_decay = _decay(self.learning_rate_decay, self.learning_rate, self.final_learning_rate, epochs)
        sigma_decay = _decay(self.sigma_decay, self._sigma0(), self.final_sigma, epochs)
        sq_norms = np.einsum("ij,ij->i", data, data)
        for _ in range(int(epochs)):
            spread = self._neighbourhood()
            if self.training == "batch":
                self._batch_epoch(data, sq_norms, spread)
            else:
                self._online_epoch(data[rng.permutation(len(data))], spread)
            self._end_epoch(alpha_decay, sigma_decay)
        self.n_refined_ = 0
        if self.refine and self.rows * self.cols > 1:
            setting = Refinement(
                self._grid_d2, self._adjacent, spread, _REFINE_RADIUS, int(self.refine_trials), int(self.refine_steps)
            )
            refined, self.n_refined_ = refine(data, self.weights_, setting)
            self.weights_ = refined

    def partial_fit(self, X: ArrayLike, y: Any = None) -> SelfOrganizingMap:
        """Learn online from ``X`` (shape (n_samples, n_features)) in the given order, one epoch (``y`` ignored).

        On an unfitted map this first initialises it from ``X``. The rates decay by the
        given constants after the pass (not at all when the constants are ``None``).
        """
        data = _as_samples(X, "partial_fit")
        if not hasattr(self, "weights_"):
            self._check_params()
            self._start(data, np.random.default_rng(self.random_state))
        else:
            self._check_features(data, "partial_fit")
        self._online_epoch(data, self._neighbourhood())
        self._end_epoch(self.learning_rate_decay or 1.0, self.sigma_decay or 1.0)
        return self

    # ------------------------------------------------------------------ queries
    def transform(self, X: ArrayLike) -> NDArray[np.float64]:
        """Euclidean distance of each sample to each unit, shape (n_samples, rows * cols)."""
        data = self._checked(X, "transform")
        return np.sqrt(_squared_distances(data, self.weights_))

    def predict(self, X: ArrayLike) -> NDArray[np.intp]:
        """Index of each sample's best-matching unit, shape (n_samples,)."""
        data = self._checked(X, "predict")
        return np.argmin(_squared_distances(data, self.weights_), axis=1)

    def quantization_error(self, X: ArrayLike) -> float:
        """Mean Euclidean distance from each sample to its best-matching unit's weights."""
        data = self._checked(X, "quantization_error")
        return float(np.mean(np.sqrt(np.min(_squared_distances(data, self.weights_), axis=1))))

    def topographic_error(self, X: ArrayLike) -> float:
        """Share of samples whose best and second-best units are not grid neighbours.

        Neighbours: within distance sqrt(2) on a rectangular grid (the 8 around a unit),
        distance 1 on a hexagonal grid (the 6 around it).
        """
        data = self._checked(X, "topographic_error")
        if self.weights_.shape[0] < 2:
            raise VisionError("topographic_error needs a map of at least 2 units")
        best_two = np.argsort(_squared_distances(data, self.weights_), axis=1)[:, :2]
        return float(np.mean(~self._adjacent[best_two[:, 0], best_two[:, 1]]))

    def score(self, X: ArrayLike, y: Any = None) -> float:
        """Minus the quantization error of ``X`` (higher is better), for model selection (``GridSearchCV``)."""
        return -self.quantization_error(X)

    def winner(self, x: ArrayLike) -> tuple[int, int]:
        """The (row, column) of the best-matching unit of one sample ``x``, shape (n_features,)."""
        sample = np.asarray(x, dtype=float)
        if sample.ndim != 1:
            raise VisionError(f"SelfOrganizingMap.winner: x must be one sample, shape (n_features,), "
                              f"got {sample.shape}")
        return self.unit_position(int(self.predict(sample[None, :])[0]))

    def distance_map(self, scaling: str = "sum") -> NDArray[np.float64]:
        """The U-matrix, shape (rows, cols): each unit's distance in feature space to its grid neighbours
        (their ``"sum"`` or ``"mean"``), divided by the largest, so values lie in [0, 1]."""
        if not hasattr(self, "weights_"):
            raise NotFittedError("SelfOrganizingMap.distance_map: the map is not fitted yet; call fit first")
        if scaling not in ("sum", "mean"):
            raise VisionError(f"SelfOrganizingMap.distance_map: scaling must be 'sum' or 'mean', got {scaling!r}")
        neighbours = self._adjacent & ~np.eye(len(self.weights_), dtype=bool)
        gaps = np.sqrt(_squared_distances(self.weights_, self.weights_)) * neighbours
        total = gaps.sum(axis=1)
        if scaling == "mean":
            total = total / np.maximum(neighbours.sum(axis=1), 1)
        peak = total.max()
        return (total / peak if peak > 0 else total).reshape(self.rows, self.cols)

    def activation_response(self, X: ArrayLike) -> NDArray[np.int64]:
        """How many samples of ``X`` each unit wins, shape (rows, cols)."""
        wins = np.bincount(self.predict(X), minlength=self.rows * self.cols)
        return wins.astype(np.int64).reshape(self.rows, self.cols)

    def win_map(self, X: ArrayLike) -> dict[tuple[int, int], list[NDArray[np.float64]]]:
        """``{(row, col): [the samples of X that unit wins, in order]}`` for every unit that wins one."""
        data = self._checked(X, "win_map")
        out: dict[tuple[int, int], list[NDArray[np.float64]]] = {}
        for sample, unit in zip(data, self.predict(data), strict=True):
            out.setdefault(self.unit_position(int(unit)), []).append(sample)
        return out

    def labels_map(self, X: ArrayLike, labels: Sequence[Hashable]) -> dict[tuple[int, int], Counter[Hashable]]:
        """``{(row, col): Counter of the labels of the samples that unit wins}`` (labels: one per row of X)."""
        units = self.predict(X)
        if len(labels) != len(units):
            raise VisionError(f"SelfOrganizingMap.labels_map: {len(labels)} labels for {len(units)} samples")
        out: dict[tuple[int, int], Counter[Hashable]] = {}
        for label, unit in zip(labels, units, strict=True):
            out.setdefault(self.unit_position(int(unit)), Counter())[label] += 1
        return out

    def unit_position(self, unit: int) -> tuple[int, int]:
        """The (row, column) of unit index ``unit``."""
        if not 0 <= unit < self.rows * self.cols:
            raise VisionError(f"unit {unit} is outside the map's {self.rows * self.cols} units")
        return divmod(int(unit), self.cols)

    # ------------------------------------------------------------------ internals
    def _check_params(self) -> None:
        for name, least in (("rows", 1), ("cols", 1), ("epochs", 1), ("refine_trials", 0), ("refine_steps", 1)):
            value = getattr(self, name)
            if not isinstance(value, int | np.integer) or value < least:
                word = "a positive integer" if least == 1 else f"an integer >= {least}"
                raise VisionError(f"SelfOrganizingMap: {name} must be {word}, got {value!r}")
        for name, allowed in (("topology", _TOPOLOGIES), ("training", _TRAININGS), ("init", _INITS),
                              ("neighborhood", NEIGHBORHOODS)):
            if getattr(self, name) not in allowed:
                raise VisionError(
                    f"SelfOrganizingMap: {name} must be one of {', '.join(allowed)}, got {getattr(self, name)!r}"
                )
        if self.neighborhood == "mexican_hat" and self.training == "batch":
            raise VisionError("SelfOrganizingMap: neighborhood='mexican_hat' needs training='online' "
                              "(the batch map averages with non-negative weights)")
        self._check_rates()

    def _check_rates(self) -> None:
        if not 0 < self.learning_rate < 1:
            raise VisionError(f"SelfOrganizingMap: learning_rate must lie in (0, 1), got {self.learning_rate!r}")
        if self.sigma is not None and not self.sigma > 0:
            raise VisionError(f"SelfOrganizingMap: sigma must be positive, got {self.sigma!r}")
        for name in ("learning_rate_decay", "sigma_decay"):
            value = getattr(self, name)
            if value is not None and not 0 < value <= 1:
                raise VisionError(f"SelfOrganizingMap: {name} must lie in (0, 1], got {value!r}")
        if not (self.final_sigma > 0 and 0 < self.final_learning_rate < 1):
            raise VisionError("SelfOrganizingMap: final_sigma must be positive and final_learning_rate in (0, 1)")

    def _sigma0(self) -> float:
        return float(self.sigma) if self.sigma is not None else max(self.rows, self.cols) / 2.0

    def _check_memory(self, n_samples: int) -> None:
        units = int(self.rows) * int(self.cols)
        check_memory(8.0 * (3.0 * units * units + 2.0 * n_samples * units),
                     f"SelfOrganizingMap({self.rows}, {self.cols}) on {n_samples:,} samples ({units:,} x {units:,} "
                     "unit matrices)", "use a smaller grid (units = rows * cols), or raise max_memory_mb",
                     self.max_memory_mb)

    def _start(self, data: NDArray[np.float64], rng: np.random.Generator) -> None:
        self._check_memory(len(data))
        self.grid_ = _grid(self.rows, self.cols, self.topology)
        self._grid_d2 = np.sum((self.grid_[:, None, :] - self.grid_[None, :, :]) ** 2, axis=2)
        limit = np.sqrt(2.0) if self.topology == "rectangular" else 1.0  # the neighbours topographic_error counts
        self._adjacent = self._grid_d2 <= limit**2 + 1e-9
        self.n_features_in_ = data.shape[1]
        use_pca = self.init == "pca" and len(data) >= 2
        units = self.rows * self.cols
        self.weights_ = _pca_weights(data, self.rows, self.cols) if use_pca else _sample_weights(data, units, rng)
        self.learning_rate_ = float(self.learning_rate)
        self.sigma_ = self._sigma0()
        self.n_epochs_ = 0

    def _neighbourhood(self) -> NDArray[np.float64]:
        """Shape (U, U): the Gaussian neighbourhood of each winner (row) over all units, cut at 3 sigma.

        The cut matters once sigma is small: without it a unit next to a crowded one is dragged
        toward it by the tail of the Gaussian, however few of its own samples it has.
        """
        if self.neighborhood == "gaussian":
            spread = np.exp(-self._grid_d2 / (2.0 * self.sigma_**2))
            spread[self._grid_d2 > (3.0 * self.sigma_) ** 2] = 0.0
            return spread
        distance = np.sqrt(self._grid_d2)
        if self.neighborhood == "bubble":
            return (distance <= self.sigma_).astype(float)
        if self.neighborhood == "triangle":
            return np.maximum(0.0, 1.0 - distance / self.sigma_)
        ratio = self._grid_d2 / self.sigma_**2  # mexican hat
        return np.exp(-ratio / 2.0) * (1.0 - ratio)

    def _batch_epoch(
        self, data: NDArray[np.float64], sq_norms: NDArray[np.float64], spread: NDArray[np.float64]
    ) -> None:
        winners = quantise(data, sq_norms, self.weights_).winners
        self.weights_ = batch_step(data, winners, spread, self.weights_)

    def _online_epoch(self, data: NDArray[np.float64], spread: NDArray[np.float64]) -> None:
        weights = self.weights_
        for sample in data:
            winner = int(np.argmin(np.sum((weights - sample) ** 2, axis=1)))
            weights += (self.learning_rate_ * spread[winner])[:, None] * (sample - weights)

    def _end_epoch(self, alpha_decay: float, sigma_decay: float) -> None:
        self.learning_rate_ *= alpha_decay
        self.sigma_ *= sigma_decay
        self.n_epochs_ += 1

    def _check_features(self, data: NDArray[np.float64], where: str) -> None:
        if data.shape[1] != self.n_features_in_:
            raise VisionError(
                f"SelfOrganizingMap.{where}: X has {data.shape[1]} features, but SelfOrganizingMap is expecting "
                f"{self.n_features_in_} features as input (the map was fitted on {self.n_features_in_})"
            )

    def _checked(self, X: ArrayLike, where: str) -> NDArray[np.float64]:
        if not hasattr(self, "weights_"):
            raise NotFittedError(f"SelfOrganizingMap.{where}: the map is not fitted yet; call fit or partial_fit first")
        data = _as_samples(X, where)
        self._check_features(data, where)
        return data


class _NotNumericError(VisionError, TypeError):
    """Samples holding something that is not a number (also a ``TypeError``, as numpy's own)."""


def _real_array(X: ArrayLike, at: str) -> NDArray[np.float64]:
    """``X`` as a dense float array: sparse, complex and non-numeric input refused."""
    if hasattr(X, "tocsr") or hasattr(X, "todense"):  # scipy.sparse, without importing it
        raise VisionError(f"{at}: sparse input is not supported; give a dense array (X.toarray())")
    try:
        raw = np.asarray(X)
    except (TypeError, ValueError) as error:
        raise VisionError(f"{at}: X is not an array ({error})") from None
    if np.iscomplexobj(raw):
        raise VisionError(f"{at}: Complex data not supported (got complex values)")
    try:
        return np.asarray(raw, dtype=float)
    except TypeError as error:
        raise _NotNumericError(f"{at}: X is not numeric ({error})") from None
    except ValueError as error:
        raise VisionError(f"{at}: X is not numeric ({error})") from None


def _as_samples(X: ArrayLike, where: str) -> NDArray[np.float64]:
    """``X`` checked as scikit-learn checks it: dense, real, 2-D, non-empty, finite."""
    at = f"SelfOrganizingMap.{where}"
    data = _real_array(X, at)
    if data.ndim == 1:
        raise VisionError(f"{at}: X must be 2-D (n_samples, n_features), got shape {data.shape}: Reshape your data "
                          "with X.reshape(-1, 1) for one feature or X.reshape(1, -1) for one sample")
    if data.ndim != 2:
        raise VisionError(f"{at}: X must have shape (n_samples, n_features), got {data.shape}")
    for axis, what in ((0, "sample"), (1, "feature")):
        if data.shape[axis] == 0:
            raise VisionError(f"{at}: X holds 0 {what}(s) (shape={data.shape}) while a minimum of 1 is required.")
    if not np.all(np.isfinite(data)):
        row = int(np.argwhere(~np.isfinite(data))[0, 0])
        raise VisionError(f"SelfOrganizingMap.{where}: X holds NaN or infinity (first in row {row})")
    return data


def _decay(given: float | None, start: float, end: float, epochs: int) -> float:
    if given is not None:
        return float(given)
    if epochs <= 1 or end >= start:
        return 1.0
    return float((end / start) ** (1.0 / (epochs - 1)))


def _squared_distances(data: NDArray[np.float64], weights: NDArray[np.float64]) -> NDArray[np.float64]:
    """Shape (N, U): squared Euclidean distances, by |x|^2 - 2 x.w + |w|^2, clipped at 0."""
    d2 = np.sum(data**2, axis=1)[:, None] - 2.0 * data @ weights.T + np.sum(weights**2, axis=1)[None, :]
    return np.maximum(d2, 0.0)


def _grid(rows: int, cols: int, topology: str) -> NDArray[np.float64]:
    """Shape (rows * cols, 2): unit positions (x, y), row-major; hexagonal rows are offset."""
    r, c = np.divmod(np.arange(rows * cols), cols)
    if topology == "hexagonal":
        return np.column_stack([c + 0.5 * (r % 2), r * np.sqrt(3.0) / 2.0]).astype(float)
    return np.column_stack([c, r]).astype(float)


def _pca_weights(data: NDArray[np.float64], rows: int, cols: int) -> NDArray[np.float64]:
    """Weights spread over the plane of the first two principal components, one std each way."""
    mean = data.mean(axis=0)
    values, vectors = np.linalg.eigh(np.atleast_2d(np.cov(data, rowvar=False)))
    order = np.argsort(values)[::-1]
    axes = [vectors[:, k] * np.sqrt(max(values[k], 0.0)) for k in order[:2]]
    while len(axes) < 2:
        axes.append(np.zeros_like(mean))
    r, c = np.divmod(np.arange(rows * cols), cols)
    along_r = np.linspace(-1.0, 1.0, rows)[r] if rows > 1 else np.zeros(rows * cols)
    along_c = np.linspace(-1.0, 1.0, cols)[c] if cols > 1 else np.zeros(rows * cols)
    long_axis, short_axis = (along_c, along_r) if cols >= rows else (along_r, along_c)
    return mean + long_axis[:, None] * axes[0] + short_axis[:, None] * axes[1]


def _sample_weights(data: NDArray[np.float64], units: int, rng: np.random.Generator) -> NDArray[np.float64]:
    picks = rng.choice(len(data), size=units, replace=len(data) < units)
    jitter = rng.normal(scale=1e-3 * (data.std(axis=0) + _TINY), size=(units, data.shape[1]))
    return data[picks] + jitter
