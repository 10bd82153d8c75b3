"""What MiniSom users reach for: winner, distance_map (U-matrix), activation_response, win_map, labels_map,
and a choice of neighbourhood function; checked against MiniSom itself where it is installed."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from petri_imitation.vision import SelfOrganizingMap, VisionError
from petri_imitation.vision.som import NEIGHBORHOODS


@pytest.fixture(scope="module")
def fitted():
    rng = np.random.default_rng(0)
    X = np.r_[rng.normal(size=(40, 3)), rng.normal(size=(40, 3)) + 5]
    return SelfOrganizingMap(4, 5, epochs=10, random_state=0).fit(X), X


def test_winner_activation_win_map_and_labels_map_agree(fitted):
    som, X = fitted
    units = som.predict(X)
    assert som.winner(X[7]) == divmod(int(units[7]), 5)
    counts = som.activation_response(X)
    assert counts.shape == (4, 5) and counts.sum() == len(X)
    wins = som.win_map(X)
    assert {k: len(v) for k, v in wins.items()} == {divmod(u, 5): int(n) for u, n in enumerate(counts.ravel()) if n}
    labels = ["a"] * 40 + ["b"] * 40
    by_unit = som.labels_map(X, labels)
    assert sum(by_unit.values(), Counter()) == Counter(labels)
    assert all(len(c) == 1 for c in by_unit.values())  # two far blobs never share a unit
    with pytest.raises(VisionError, match="3 labels for 80 samples"):
        som.labels_map(X, ["a", "b", "c"])


def test_distance_map_is_the_u_matrix(fitted):
    som, _ = fitted
    u = som.distance_map()
    assert u.shape == (4, 5) and u.max() == pytest.approx(1.0) and u.min() >= 0
    mean = som.distance_map(scaling="mean")
    assert mean.max() == pytest.approx(1.0)


def test_against_minisom_on_the_same_weights(fitted):
    minisom = pytest.importorskip("minisom")
    som, X = fitted
    peer = minisom.MiniSom(4, 5, 3, topology="rectangular", random_seed=0)
    peer._weights = som.weights_.reshape(4, 5, 3).copy()
    for scaling in ("sum", "mean"):
        assert np.allclose(som.distance_map(scaling=scaling), peer.distance_map(scaling=scaling))
    assert np.array_equal(som.activation_response(X), peer.activation_response(X))
    assert som.winner(X[3]) == tuple(int(v) for v in peer.winner(X[3]))
    mine, theirs = som.win_map(X), peer.win_map(X)
    assert set(mine) == {tuple(int(v) for v in k) for k in theirs}


@pytest.mark.parametrize("name", NEIGHBORHOODS)
def test_each_neighbourhood_trains_and_separates_two_blobs(name):
    rng = np.random.default_rng(2)
    X = np.r_[rng.normal(size=(30, 2)), rng.normal(size=(30, 2)) + 6]
    training = "online" if name == "mexican_hat" else "batch"
    som = SelfOrganizingMap(3, 3, training=training, neighborhood=name, epochs=8, random_state=0).fit(X)
    assert set(som.predict(X[:30])).isdisjoint(som.predict(X[30:]))
    spread = som._neighbourhood()
    assert np.allclose(np.diag(spread), 1.0)


def test_mexican_hat_needs_online_training():
    with pytest.raises(VisionError, match="mexican_hat' needs training='online'"):
        SelfOrganizingMap(2, 2, neighborhood="mexican_hat").fit(np.zeros((4, 2)))
    with pytest.raises(VisionError, match="neighborhood must be one of"):
        SelfOrganizingMap(2, 2, neighborhood="cone").fit(np.zeros((4, 2)))
