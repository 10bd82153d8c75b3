"""Hidden Markov models of motions (hmmlearn) and the symmetric KL similarity between them.

One left-to-right Gaussian HMM (``n_states`` states, diagonal covariances) is fitted per
motion: the chain starts in state 0 and moves only to itself or the next state; means and
variances start from equal time slices of the motion, so fitting is deterministic. Guards
against hmmlearn's failure modes: a state that receives no frames (NaN means, zero
variances) gets its initial slice statistics back, a transition row that sums to zero
becomes a self-loop, variances are floored, and a motion with fewer than two frames per
state gets fewer states. The distance between models ``i`` and ``j`` is the symmetric
Kullback-Leibler rate of Juang and Rabiner, estimated by seeded Monte Carlo:
``D(i, j) = (log P(O_i | i) - log P(O_i | j)) / T`` with ``O_i`` sampled from model ``i``,
averaged with ``D(j, i)``; the similarity for affinity propagation is ``-D``.
"""

from __future__ import annotations

import contextlib
import logging
import warnings
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import numpy as np
from sklearn.base import BaseEstimator

from ._validate import as_trajectory
from .errors import MotionError, NotFittedError

__all__ = ["fit_left_to_right_hmm", "HMMSimilarity", "symmetric_kl"]


def _slices(y: np.ndarray, n_states: int, floor: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    chunks = np.array_split(np.arange(len(y)), n_states)
    means = np.stack([y[c].mean(axis=0) for c in chunks])
    variances = np.stack([y[c].var(axis=0) if len(c) > 1 else np.zeros(y.shape[1]) for c in chunks])
    return means, np.maximum(variances, floor)


def _left_to_right(n_states: int, frames: int) -> np.ndarray:
    stay = 1.0 - n_states / max(frames, n_states + 1)
    transmat = np.zeros((n_states, n_states))
    for i in range(n_states - 1):
        transmat[i, i], transmat[i, i + 1] = stay, 1.0 - stay
    transmat[-1, -1] = 1.0
    return transmat


@contextlib.contextmanager
def _quiet_hmmlearn() -> Iterator[None]:
    """hmmlearn reports degenerate fits through logging; the guards here handle them, so mute it."""
    logger = logging.getLogger("hmmlearn")
    level = logger.level
    logger.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        logger.setLevel(level)


def _repair(model: Any, means0: np.ndarray, vars0: np.ndarray, floor: np.ndarray) -> None:
    means = np.array(model.means_)
    bad = ~np.isfinite(means).all(axis=1)
    means[bad] = means0[bad]
    model.means_ = means
    variances = np.array(model._covars_) if hasattr(model, "_covars_") else np.array(vars0)
    variances = np.where(np.isfinite(variances), variances, vars0)
    variances[bad] = vars0[bad]
    model.covars_ = np.maximum(variances, floor)
    transmat = np.nan_to_num(np.array(model.transmat_), nan=0.0)
    rows = transmat.sum(axis=1)
    for i in np.flatnonzero(rows <= 1e-12):
        transmat[i] = 0.0
        transmat[i, i] = 1.0
    model.transmat_ = transmat / transmat.sum(axis=1, keepdims=True)
    start = np.zeros(model.n_components)
    start[0] = 1.0
    model.startprob_ = start


def fit_left_to_right_hmm(
    y: Any, n_states: int = 5, n_iter: int = 20, random_state: int = 0, min_variance: float = 1e-3
) -> Any:
    """A left-to-right ``hmmlearn.hmm.GaussianHMM`` fitted to one motion ``y`` (shape (T, D)).

    ``min_variance`` floors each variance, relative to the motion's overall variance per DoF.
    """
    from hmmlearn import hmm

    y = as_trajectory(y, "y", min_samples=2)
    if n_states < 1:
        raise MotionError(f"n_states must be at least 1, got {n_states}")
    states = max(1, min(n_states, len(y) // 2))
    floor = np.maximum(min_variance * y.var(axis=0), 1e-9)
    means0, vars0 = _slices(y, states, floor)
    model = hmm.GaussianHMM(
        n_components=states, covariance_type="diag", n_iter=n_iter, init_params="", params="tmc",
        random_state=random_state, min_covar=float(floor.min()),
    )
    model.startprob_ = np.eye(states)[0]
    model.transmat_ = _left_to_right(states, len(y))
    model.means_ = means0
    model.covars_ = vars0
    with warnings.catch_warnings(), np.errstate(all="ignore"), _quiet_hmmlearn():
        warnings.simplefilter("ignore")
        with contextlib.suppress(ValueError):
            model.fit(y)
    _repair(model, means0, vars0, floor)
    return model


def _sample(model: Any, length: int, seed: int) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        observations, _ = model.sample(length, random_state=seed)
    return np.asarray(observations)


def _score(model: Any, observations: np.ndarray) -> float:
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        value = float(model.score(observations))
    return value if np.isfinite(value) else -1e300


def symmetric_kl(
    models: Sequence[Any], lengths: Sequence[int], n_draws: int = 2, random_state: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> np.ndarray:
    """Symmetric KL rates between all ``models`` (shape (n, n), zero diagonal), from seeded samples.

    Model ``i`` draws ``n_draws`` sequences of ``lengths[i]`` frames; ``progress(done, total)``
    is called after each model's row.
    """
    n = len(models)
    rng = np.random.RandomState(random_state)
    seeds = rng.randint(0, 2**31 - 1, size=(n, n_draws))
    rate = np.zeros((n, n))
    for i, model in enumerate(models):
        for draw in range(n_draws):
            observations = _sample(model, int(lengths[i]), int(seeds[i, draw]))
            scores = np.array([_score(other, observations) for other in models])
            rate[i] += (scores[i] - scores) / len(observations)
        if progress is not None:
            progress(i + 1, n)
    rate /= n_draws
    distance = 0.5 * (rate + rate.T)
    np.fill_diagonal(distance, 0.0)
    return np.maximum(distance, 0.0)


class HMMSimilarity(BaseEstimator):
    """Fit one left-to-right HMM per motion and the negative symmetric KL similarity between them.

    A scikit-learn estimator for its parameters (``get_params``, ``set_params``, ``clone``);
    ``fit`` takes a list of motions of different lengths, which no (n_samples, n_features)
    array holds, so ``check_estimator`` does not apply (see docs/motion.md).

    Attributes after ``fit(motions)``: ``models_`` (hmmlearn models), ``distance_`` and
    ``similarity_`` (both (n, n); ``similarity_ = -distance_``).
    """

    def __init__(self, n_states: int = 5, n_iter: int = 20, n_draws: int = 2, random_state: int = 0) -> None:
        self.n_states = n_states
        self.n_iter = n_iter
        self.n_draws = n_draws
        self.random_state = random_state

    def fit(self, motions: Sequence[Any], progress: Callable[[int, int], None] | None = None) -> HMMSimilarity:
        if len(motions) < 1:
            raise MotionError("HMMSimilarity.fit needs at least one motion")
        arrays = [as_trajectory(m, f"motions[{i}]", min_samples=2) for i, m in enumerate(motions)]
        dofs = {a.shape[1] for a in arrays}
        if len(dofs) != 1:
            raise MotionError(f"all motions must have the same number of DoFs, got {sorted(dofs)}")
        self.models_ = [
            fit_left_to_right_hmm(a, self.n_states, self.n_iter, self.random_state) for a in arrays
        ]
        self.distance_ = symmetric_kl(self.models_, [len(a) for a in arrays], self.n_draws, self.random_state, progress)
        self.similarity_ = -self.distance_
        return self

    def score(self, motion: Any) -> np.ndarray:
        """Log-likelihood per frame of ``motion`` under each fitted model, shape (n,)."""
        if not hasattr(self, "models_"):
            raise NotFittedError("HMMSimilarity is not fitted yet: call fit(motions) first")
        y = as_trajectory(motion, "motion", min_samples=1)
        return np.array([_score(m, y) / len(y) for m in self.models_])
