"""The self-organising map: the thesis's update rules, the batch map, errors, and peers (scikit-learn)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sklearn.cluster import KMeans
from sklearn.datasets import make_blobs
from sklearn.decomposition import PCA
from sklearn.metrics import adjusted_rand_score, homogeneity_score

from petri_imitation import PetriNetError
from petri_imitation.learners import NotFittedError
from petri_imitation.vision import SelfOrganizingMap, VisionError
from petri_imitation.vision._som_refine import Refinement, refine
from petri_imitation.vision.som import _pca_weights


def _blobs(seed: int = 0) -> np.ndarray:
    X, _ = make_blobs(n_samples=400, centers=4, n_features=3, cluster_std=0.3, center_box=(-10, 10), random_state=seed)
    return X


@pytest.mark.parametrize("training", ["batch", "online"])
@pytest.mark.parametrize("topology", ["rectangular", "hexagonal"])
def test_separated_clusters_never_share_a_unit_and_batch_gives_kmeans_partition(training: str, topology: str) -> None:
    X = _blobs()
    som = SelfOrganizingMap(3, 3, topology, training=training, random_state=1, epochs=15).fit(X)
    kmeans = KMeans(n_clusters=4, n_init=10, random_state=0).fit(X)
    units = som.predict(X)
    assert homogeneity_score(kmeans.labels_, units) == pytest.approx(1.0), "no unit mixes two clusters"
    if training == "batch":
        assert adjusted_rand_score(kmeans.labels_, units) == pytest.approx(1.0), "one unit per cluster"


def test_online_step_is_equation_3_18() -> None:
    X = _blobs()
    som = SelfOrganizingMap(3, 4, "hexagonal", training="online", random_state=0, epochs=3).fit(X)
    before = som.weights_.copy()
    alpha, sigma = som.learning_rate_, som.sigma_
    x = np.array([0.5, -1.0, 2.0])
    winner = int(np.argmin(np.linalg.norm(before - x, axis=1)))
    grid_gap2 = np.sum((som.grid_ - som.grid_[winner]) ** 2, axis=1)
    h = np.where(grid_gap2 <= (3 * sigma) ** 2, np.exp(-grid_gap2 / (2 * sigma**2)), 0.0)
    expected = before + alpha * h[:, None] * (x - before)
    som.partial_fit(x[None, :])
    np.testing.assert_allclose(som.weights_, expected, rtol=1e-12)
    assert som.n_epochs_ == 4


def test_batch_epoch_is_the_neighbourhood_weighted_mean() -> None:
    X = _blobs(3)
    som = SelfOrganizingMap(3, 3, training="batch", sigma=1.5, sigma_decay=1.0, refine=False, epochs=1).fit(X)
    start = _pca_weights(X, 3, 3)
    winners = np.argmin(np.linalg.norm(X[:, None, :] - start[None, :, :], axis=2), axis=1)
    d2 = np.sum((som.grid_[winners][:, None, :] - som.grid_[None, :, :]) ** 2, axis=2)
    h = np.where(d2 <= (3 * 1.5) ** 2, np.exp(-d2 / (2 * 1.5**2)), 0.0)
    expected = (h.T @ X) / h.sum(axis=0)[:, None]
    np.testing.assert_allclose(som.weights_, expected, rtol=1e-10)


def test_pca_initialisation_lies_in_the_plane_of_the_first_two_components() -> None:
    rng = np.random.default_rng(0)
    X = rng.normal(size=(300, 5)) * np.array([5.0, 3.0, 1.0, 0.5, 0.1])
    weights = _pca_weights(X, 4, 6)
    plane = PCA(n_components=2).fit(X).components_
    centred = weights - X.mean(axis=0)
    residual = centred - (centred @ plane.T) @ plane
    assert np.abs(residual).max() < 1e-9
    assert np.ptp(centred @ plane[0]) > np.ptp(centred @ plane[1]) > 0


def test_errors_match_brute_force_definitions() -> None:
    rng = np.random.default_rng(2)
    X = rng.uniform(size=(500, 2))
    for topology, limit in (("rectangular", np.sqrt(2)), ("hexagonal", 1.0)):
        som = SelfOrganizingMap(6, 6, topology, random_state=0, epochs=20).fit(X)
        qe = np.mean([min(np.linalg.norm(x - w) for w in som.weights_) for x in X])
        assert som.quantization_error(X) == pytest.approx(qe)
        errors = 0
        for x in X:
            first, second = np.argsort(np.linalg.norm(som.weights_ - x, axis=1))[:2]
            errors += np.linalg.norm(som.grid_[first] - som.grid_[second]) > limit + 1e-9
        assert som.topographic_error(X) == pytest.approx(errors / len(X))
        assert som.topographic_error(X) < 0.1, "a trained map on uniform data keeps the topology"


def test_hexagonal_grid_has_six_neighbours_at_distance_one() -> None:
    som = SelfOrganizingMap(5, 5, "hexagonal", epochs=1).fit(np.random.default_rng(0).normal(size=(50, 2)))
    centre = 2 * 5 + 2
    gaps = np.linalg.norm(som.grid_ - som.grid_[centre], axis=1)
    assert int(np.sum(np.isclose(gaps, 1.0))) == 6
    assert som.unit_position(centre) == (2, 2)


def test_same_seed_same_map_and_seeds_matter_for_random_init() -> None:
    X = _blobs(1)
    a = SelfOrganizingMap(4, 4, training="online", init="random", random_state=7, epochs=3).fit(X)
    b = SelfOrganizingMap(4, 4, training="online", init="random", random_state=7, epochs=3).fit(X)
    c = SelfOrganizingMap(4, 4, training="online", init="random", random_state=8, epochs=3).fit(X)
    np.testing.assert_array_equal(a.weights_, b.weights_)
    assert not np.allclose(a.weights_, c.weights_)


def test_decay_reaches_the_final_values_and_given_constants_are_used() -> None:
    X = _blobs()
    som = SelfOrganizingMap(3, 3, sigma=2.0, final_sigma=0.5, learning_rate=0.4, final_learning_rate=0.04,
                            epochs=5)
    som.fit(X)
    ratio = (0.5 / 2.0) ** (1 / 4)
    assert som.sigma_ == pytest.approx(0.5 * ratio)
    fixed = SelfOrganizingMap(3, 3, sigma=2.0, sigma_decay=0.9, learning_rate_decay=0.8, epochs=3).fit(X)
    assert fixed.sigma_ == pytest.approx(2.0 * 0.9**3)
    assert fixed.learning_rate_ == pytest.approx(0.5 * 0.8**3)


def test_partial_fit_learns_incrementally_from_new_data() -> None:
    X = _blobs()
    som = SelfOrganizingMap(4, 4, random_state=0, epochs=10).fit(X)
    far = np.random.default_rng(0).normal(loc=40.0, size=(60, 3))
    before = som.quantization_error(far)
    for _ in range(5):
        som.partial_fit(far)
    assert som.quantization_error(far) < 0.5 * before
    fresh = SelfOrganizingMap(2, 2, random_state=0).partial_fit(X)
    assert fresh.weights_.shape == (4, 3) and fresh.n_epochs_ == 1


def _point_clusters(seed: int) -> tuple[np.ndarray, np.ndarray]:
    """600 samples of up to 30 corners of the 8-cube, noise sd 0.01: nearly discrete, like the block features."""
    rng = np.random.default_rng(seed)
    corners = np.unique(rng.integers(0, 2, size=(30, 8)).astype(float), axis=0)
    labels = rng.integers(0, len(corners), size=600)
    return corners[labels] + rng.normal(scale=0.01, size=(600, 8)), labels


def test_refine_splits_units_that_hold_several_clusters_into_their_dead_neighbours() -> None:
    X, labels = _point_clusters(1)
    plain = SelfOrganizingMap(8, 8, "hexagonal", final_sigma=0.3, refine=False).fit(X)
    refined = SelfOrganizingMap(8, 8, "hexagonal", final_sigma=0.3).fit(X)
    assert homogeneity_score(labels, plain.predict(X)) < 0.97, "the batch map alone leaves units holding 2+ clusters"
    assert homogeneity_score(labels, refined.predict(X)) == pytest.approx(1.0), "after refining no unit mixes two"
    kmeans = KMeans(n_clusters=len(np.unique(labels)), n_init=4, random_state=0).fit(X)
    kmeans_qe = np.mean(np.linalg.norm(X - kmeans.cluster_centers_[kmeans.labels_], axis=1))
    assert refined.quantization_error(X) < 0.25 * plain.quantization_error(X)
    assert refined.quantization_error(X) < 1.1 * kmeans_qe, "as good as k-means with one centre per cluster"
    assert refined.topographic_error(X) <= plain.topographic_error(X) + 0.02, "the topology is kept"
    assert refined.n_refined_ > 0 and plain.n_refined_ == 0


def _line_setting(units: int) -> Refinement:
    """A 1 x ``units`` rectangular grid with a neighbourhood that reaches no neighbour (a Lloyd step)."""
    grid_d2 = (np.arange(units)[:, None] - np.arange(units)[None, :]) ** 2.0
    return Refinement(grid_d2, grid_d2 <= 2.0, np.eye(units), radius=2.0, trials=10, steps=1)


def test_a_dead_unit_splits_only_a_unit_within_two_grid_steps() -> None:
    X = np.repeat([[0.0], [1.0], [10.0]], 20, axis=0)  # clusters A, B, C
    start = np.array([[0.5], [100.0], [100.0], [100.0], [100.0], [10.0]])  # unit 0 holds A and B
    weights, kept = refine(X, start.copy(), _line_setting(6))
    assert kept == 1 and np.allclose(np.sort(weights[:2, 0]), [0.0, 1.0]), "unit 1 (next to 0) took A or B"
    np.testing.assert_array_equal(weights[2:], start[2:])
    far = np.array([[0.5], [20.0], [30.0], [100.0], [100.0], [10.0]])  # the dead units 3, 4 are 3+ steps from 0
    X_far = np.r_[X, np.full((20, 1), 20.0), np.full((20, 1), 30.0)]
    weights, kept = refine(X_far, far.copy(), _line_setting(6))
    assert kept == 0
    np.testing.assert_array_equal(weights, far)


@settings(max_examples=20, deadline=None)
@given(st.integers(2, 6), st.integers(2, 6), st.sampled_from(["rectangular", "hexagonal"]), st.integers(0, 1000))
def test_refine_never_raises_the_quantisation_error(rows: int, cols: int, topology: str, seed: int) -> None:
    rng = np.random.default_rng(seed)
    X = rng.integers(0, 3, size=(80, 4)).astype(float) + rng.normal(scale=0.05, size=(80, 4))
    plain = SelfOrganizingMap(rows, cols, topology, final_sigma=0.3, refine=False, epochs=8).fit(X)
    refined = SelfOrganizingMap(rows, cols, topology, final_sigma=0.3, refine_trials=20, epochs=8).fit(X)
    assert refined.quantization_error(X) <= plain.quantization_error(X) + 1e-12
    if refined.n_refined_ == 0:
        np.testing.assert_array_equal(refined.weights_, plain.weights_)


@settings(max_examples=25, deadline=None)
@given(st.integers(1, 4), st.integers(1, 4), st.integers(0, 1000))
def test_predict_is_the_nearest_unit(rows: int, cols: int, seed: int) -> None:
    X = np.random.default_rng(seed).normal(size=(30, 3))
    som = SelfOrganizingMap(rows, cols, random_state=seed, epochs=2).fit(X)
    units = som.predict(X)
    assert units.shape == (30,) and units.min() >= 0 and units.max() < rows * cols
    np.testing.assert_array_equal(units, np.argmin(som.transform(X), axis=1))


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"rows": 0, "cols": 3}, "rows must be a positive integer"),
        ({"rows": 2, "cols": 2, "topology": "square"}, "topology must be one of"),
        ({"rows": 2, "cols": 2, "training": "mini"}, "training must be one of"),
        ({"rows": 2, "cols": 2, "learning_rate": 1.5}, "learning_rate must lie in"),
        ({"rows": 2, "cols": 2, "sigma_decay": 0.0}, "sigma_decay must lie in"),
        ({"rows": 2, "cols": 2, "refine_trials": -1}, "refine_trials must be an integer >= 0"),
        ({"rows": 2, "cols": 2, "refine_steps": 0}, "refine_steps must be a positive integer"),
    ],
)
def test_bad_parameters_are_named(kwargs: dict, words: str) -> None:
    with pytest.raises(VisionError, match=words):
        SelfOrganizingMap(**kwargs).fit(np.zeros((4, 2)))


def test_bad_input_is_named() -> None:
    som = SelfOrganizingMap(2, 2, epochs=2)
    with pytest.raises(NotFittedError, match="not fitted"):
        som.predict(np.zeros((1, 2)))
    with pytest.raises(VisionError, match=r"must be 2-D \(n_samples, n_features\)"):
        som.fit(np.zeros(5))
    with pytest.raises(VisionError, match="Complex data not supported"):
        som.fit(np.zeros((3, 2)) + 1j)
    with pytest.raises(VisionError, match="NaN or infinity .first in row 1"):
        som.fit([[0.0, 1.0], [np.nan, 1.0]])
    som.fit(np.random.default_rng(0).normal(size=(10, 2)))
    with pytest.raises(VisionError, match="X has 3 features, but SelfOrganizingMap is expecting 2 features"):
        som.quantization_error(np.zeros((2, 3)))
    with pytest.raises(VisionError, match="epochs must be a positive integer"):
        SelfOrganizingMap(2, 2, epochs=0).fit(np.zeros((3, 2)))
    assert issubclass(VisionError, PetriNetError) and issubclass(VisionError, ValueError)
