"""Regression: affinity propagation over the DMP weights of the 3-block task's demonstrated motions.

These six motions (red L -> CL, blue R -> CR, green R -> onto red+blue, in both orders) put two
candidate exemplars (the two green moves) at a near-tie decided by the tie-breaking noise,
``eps * s`` with ``|s| ~ 1e10``: an earlier implicit form of the responsibilities, exact in
arithmetic but rounded differently, found one cluster where scikit-learn finds two (seed 0,
damping 0.5, the off-diagonal median). The messages must be computed as scikit-learn does."""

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
    """DMP weights (5 per DoF) of the six motions of the shipped 3-block net's demonstrations, shape (6, 10)."""
    from petri_imitation.task.demonstration import demonstrate
    from petri_imitation.task.imitation import staged_world
    from petri_imitation.task.observe import observe
    from petri_imitation.world.layout import LOCATION_X_MM, TASKS

    td = TASKS["three_blocks"]
    features = []
    for k, order in enumerate(td.orders()):
        world = staged_world(td.initial_scene(), LOCATION_X_MM, dict(td.initial_x_mm), jitter_mm=3.0,
                             random_state=k)
        observation = observe(demonstrate(world, order, random_state=500 + k))
        features += [DMP(n_basis=5).fit(m.trajectory_mm, m.dt_s).features() for m in observation.motions]
    return np.array(features)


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
