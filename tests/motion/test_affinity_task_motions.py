"""Regression: affinity propagation over the DMP weights of the 3-block task's demonstrated motions.

These six motions (red L -> CL, blue R -> CR, green R -> onto red+blue, in both orders, as the
robot watched them through the camera) put candidate exemplars at near-ties decided by the
tie-breaking noise, ``eps * s`` with ``|s| ~ 1e10``: an earlier implicit form of the
responsibilities, exact in arithmetic but rounded differently, found one cluster where
scikit-learn finds two. The messages must be computed as scikit-learn does."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from sklearn.cluster import AffinityPropagation as SklearnAP

from petri_imitation.motion import AffinityPropagation, affinity_propagation, negative_squared_euclidean
from petri_imitation.motion.dmp import DMP
from petri_imitation.motion.similarity import off_diagonal


@pytest.fixture(scope="module")
def weights() -> np.ndarray:
    """DMP weights (5 per DoF) of the six motions the robot watched of the 3-block task, shape (6, 10)."""
    from tests.learned import learned

    observations = learned("three_blocks", 2, 0).watched.observations
    return np.array([DMP(n_basis=5).fit(m.trajectory_mm, m.dt_s).features() for o in observations
                     for m in o.motions])


def _sklearn(X: np.ndarray, preference: float, damping: float, seed: int) -> SklearnAP:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return SklearnAP(preference=preference, damping=damping, random_state=seed).fit(X)


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("damping", [0.5, 0.9])
@pytest.mark.parametrize("statistic", ["off-diagonal median", "whole-matrix median"])
def test_task_motions_cluster_as_scikit_learn(weights: np.ndarray, seed: int, damping: float,
                                              statistic: str) -> None:
    S = negative_squared_euclidean(weights)
    preference = float(np.median(off_diagonal(S) if statistic == "off-diagonal median" else S))
    ours = AffinityPropagation(preference=preference, damping=damping, random_state=seed).fit(weights)
    theirs = _sklearn(weights, preference, damping, seed)
    assert np.array_equal(ours.labels_, theirs.labels_)
    assert np.array_equal(ours.cluster_centers_indices_, theirs.cluster_centers_indices_)
    assert ours.n_iter_ == theirs.n_iter_


def test_our_median_is_the_off_diagonal_one_and_agrees_with_scikit_learn_given_it(weights: np.ndarray) -> None:
    S = negative_squared_euclidean(weights)
    ours = AffinityPropagation(preference="median", random_state=0).fit(weights)
    assert ours.preference_ == float(np.median(off_diagonal(S))) != float(np.median(S))
    assert np.array_equal(ours.labels_, _sklearn(weights, ours.preference_, 0.5, 0).labels_)


@pytest.mark.parametrize("engine", ["numpy", "auto"])  # row blocks: the numpy messages' and the noise's
@pytest.mark.parametrize("block_rows", [1, 2, 4])
def test_row_blocks_do_not_change_the_messages(weights: np.ndarray, block_rows: int, engine: str) -> None:
    S = negative_squared_euclidean(weights)
    whole = affinity_propagation(S, random_state=0, engine=engine)
    blocked = affinity_propagation(S, random_state=0, block_rows=block_rows, engine=engine)
    assert np.array_equal(whole.labels, blocked.labels) and whole.n_iter == blocked.n_iter
