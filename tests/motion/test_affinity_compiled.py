"""Affinity propagation's compiled paths: S rebuilt from the features bit for bit, the compiled messages
bit-identical to the numpy ones, scikit-learn's labels on duplicates, ties, many dimensions, both paths."""

from __future__ import annotations

import tracemalloc
import warnings

import numpy as np
import pytest
from sklearn.cluster import AffinityPropagation as SklearnAP
from sklearn.datasets import make_blobs

from petri_imitation.motion import (
    AffinityPropagation,
    MotionError,
    _ap_storage,
    affinity_propagation,
    negative_squared_euclidean,
)
from petri_imitation.motion import affinity as ap

kernel = pytest.importorskip("petri_imitation.motion._ap_kernel", reason="numba is not installed")


def _noisy_dense(X: np.ndarray, preference: float, seed: int, block: int) -> np.ndarray:
    """The noisy S as the numpy path makes it (scikit-learn's: checked against its labels elsewhere)."""
    S = negative_squared_euclidean(X)
    np.fill_diagonal(S, preference)
    ap._add_noise(S, np.random.RandomState(seed), block)
    return S


def _encoded(X: np.ndarray, preference: float, seed: int, block: int) -> _ap_storage.EncodedSimilarity | None:
    S = negative_squared_euclidean(X)
    np.fill_diagonal(S, preference)
    return _ap_storage.encode(S, X, np.random.RandomState(seed), block, kernel)


def _sklearn(X: np.ndarray, **settings: object) -> SklearnAP:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return SklearnAP(**settings).fit(X)


def _data(kind: str, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    if kind == "blobs":
        return make_blobs(150, centers=6, n_features=5, random_state=seed)[0]
    if kind == "duplicates":  # many exact copies: S = 0 off the diagonal, noise tiny * 100 * z
        base = rng.normal(size=(30, 3))
        return base[rng.integers(0, 30, 120)]
    if kind == "grid":  # integer points: many exactly equal distances, ties broken by the noise only
        return rng.integers(0, 4, size=(100, 2)).astype(float)
    if kind == "far":  # far from the origin: |x|^2 ~ 1e12, distances ~ 1: S is mostly BLAS rounding
        return 1e6 + rng.normal(size=(90, 4))
    if kind == "wide":  # more features than the implicit path takes: S stored
        return make_blobs(120, centers=4, n_features=ap.IMPLICIT_MAX_FEATURES + 8, random_state=seed)[0]
    raise AssertionError(kind)


@pytest.mark.parametrize("kind", ["blobs", "duplicates", "grid", "far"])
@pytest.mark.parametrize("block", [1, 7, 64])
def test_rebuilt_similarities_are_bit_identical(kind: str, block: int) -> None:
    X = _data(kind, 3)
    S = negative_squared_euclidean(X)
    preference = float(np.median(S))
    encoded = _encoded(X, preference, 3, block)
    assert encoded is not None
    dense = _noisy_dense(X, preference, 3, block)
    rebuilt = encoded.decode(kernel)
    assert np.array_equal(rebuilt.view(np.int64), dense.view(np.int64))  # every bit, signed zeros included
    row = np.empty(X.shape[0])
    for i in (0, X.shape[0] // 2, X.shape[0] - 1):  # the row the iterations use
        kernel.noisy_row(encoded.arrays(), i, row)
        assert np.array_equal(row.view(np.int64), dense[i].view(np.int64))


def test_exceptions_hold_what_the_codes_cannot() -> None:
    dup = _encoded(_data("duplicates", 0), -1.0, 0, 16)
    assert dup is not None
    n = dup.X.shape[0]
    duplicate_pairs = int((negative_squared_euclidean(dup.X) == 0).sum()) - n
    assert dup.exc_ptr[-1] >= duplicate_pairs > 0  # each duplicate pair: sign change of S = -0.0 under the noise
    assert np.all(np.diff(dup.exc_ptr) >= 0) and dup.exc_col.size == dup.exc_val.size == dup.exc_ptr[-1]


def test_too_many_exceptions_fall_back_to_the_stored_matrix(monkeypatch: pytest.MonkeyPatch) -> None:
    X = _data("duplicates", 1)
    preference = float(np.median(negative_squared_euclidean(X)))
    monkeypatch.setattr(_ap_storage, "EXCEPTION_LIMIT", 0.0)
    S = negative_squared_euclidean(X)
    np.fill_diagonal(S, preference)
    assert _ap_storage.encode(S, X, np.random.RandomState(1), 10, kernel) is None
    assert np.array_equal(S, _noisy_dense(X, preference, 1, 10))  # S keeps the noisy matrix for the dense path
    encodings: list[_ap_storage.EncodedSimilarity | None] = []
    monkeypatch.setattr(ap, "encode", lambda *args: encodings.append(_ap_storage.encode(*args)) or encodings[-1])
    ours = AffinityPropagation(preference=preference, random_state=1).fit(X)
    assert encodings == [None]  # the fit took the fallback
    assert np.array_equal(ours.labels_, _sklearn(X, preference=preference, random_state=1).labels_)


@pytest.mark.parametrize("damping", [0.5, 0.8])
def test_compiled_messages_are_bit_identical_to_numpy(damping: float) -> None:
    X = _data("grid", 4)
    S = _noisy_dense(X, float(np.median(negative_squared_euclidean(X))), 4, 8)
    numpy_messages = ap._Messages(S.copy(), damping, 9)
    encoded = _encoded(X, float(np.median(negative_squared_euclidean(X))), 4, 8)
    assert encoded is not None
    compiled = [ap._KernelMessages.dense(S.copy(), damping, kernel),
                ap._KernelMessages.implicit(encoded, damping, kernel)]
    for iteration in range(25):
        last = iteration == 24
        expected = numpy_messages.iterate()
        for messages in compiled:
            assert np.array_equal(messages.iterate(last=last), expected)
            assert np.array_equal(messages.A.view(np.int64), numpy_messages.A.view(np.int64))
    for messages in compiled:  # after the last iteration the responsibilities are in step again
        assert np.array_equal(messages.R.view(np.int64), numpy_messages.R.view(np.int64))


@pytest.mark.parametrize("kind", ["blobs", "duplicates", "grid", "far", "wide"])
@pytest.mark.parametrize("seed", [0, 1])
def test_labels_equal_scikit_learn(kind: str, seed: int) -> None:
    X = _data(kind, seed)
    preference = float(np.median(negative_squared_euclidean(X)))
    for damping in (0.5, 0.9):
        ours = AffinityPropagation(preference=preference, damping=damping, random_state=seed).fit(X)
        theirs = _sklearn(X, preference=preference, damping=damping, random_state=seed)
        assert np.array_equal(ours.labels_, theirs.labels_)
        assert np.array_equal(ours.cluster_centers_indices_, theirs.cluster_centers_indices_)
        assert ours.n_iter_ == theirs.n_iter_
        assert np.array_equal(ours.affinity_matrix_, theirs.affinity_matrix_)  # the noisy S, rebuilt


@pytest.mark.parametrize("d", [1, 2, ap.IMPLICIT_MAX_FEATURES, ap.IMPLICIT_MAX_FEATURES + 1])
def test_labels_equal_scikit_learn_over_dimensions(d: int) -> None:
    X, _ = make_blobs(200, centers=5, n_features=d, cluster_std=3.0, random_state=d)
    preference = float(np.median(negative_squared_euclidean(X)))
    ours = AffinityPropagation(preference=preference, random_state=7).fit(X)
    theirs = _sklearn(X, preference=preference, random_state=7)
    assert np.array_equal(ours.labels_, theirs.labels_) and ours.n_iter_ == theirs.n_iter_


@pytest.mark.parametrize("engine", ["compiled", "numpy"])
def test_precomputed_path_equals_scikit_learn(engine: str) -> None:
    X = _data("grid", 5)
    S = -np.abs(X[:, None, :] - X[None, :, :]).sum(axis=2)  # negative L1: ties everywhere
    preference = float(np.median(S))
    ours = affinity_propagation(S, preference=preference, random_state=2, damping=0.7, engine=engine)
    theirs = _sklearn(S, affinity="precomputed", preference=preference, random_state=2, damping=0.7)
    assert np.array_equal(ours.labels, theirs.labels_) and ours.n_iter == theirs.n_iter_


def test_engine_is_checked() -> None:
    with pytest.raises(MotionError, match="engine"):
        affinity_propagation(np.zeros((3, 3)), engine="gpu")


def test_implicit_path_keeps_about_two_matrices() -> None:
    X, _ = make_blobs(500, centers=5, n_features=4, random_state=0)
    preference = float(np.median(negative_squared_euclidean(X)))
    AffinityPropagation(preference=preference, max_iter=2).fit(X)  # compiled code loaded before measuring
    tracemalloc.start()
    try:
        AffinityPropagation(preference=preference, max_iter=30).fit(X)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    matrix = 500 * 500 * 8
    assert 2.0 * matrix < peak < 2.4 * matrix  # R, A and the int8 codes (S alone: 1 matrix; dense: 3)
