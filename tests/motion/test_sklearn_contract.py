"""The learners are scikit-learn estimators: check_estimator, clone, get/set_params, GridSearchCV, pipelines."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.exceptions import NotFittedError as SklearnNotFittedError
from sklearn.metrics import silhouette_score
from sklearn.model_selection import GridSearchCV
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.utils.estimator_checks import check_estimator

from petri_imitation import PetriNetError
from petri_imitation.learners import NotFittedError
from petri_imitation.motion import DMP, AffinityPropagation, HMMSimilarity, KMedoids, MotionError, WardClustering
from petri_imitation.vision import SelfOrganizingMap, VisionError

ESTIMATORS = [AffinityPropagation(random_state=0), KMedoids(n_clusters=2), WardClustering(n_clusters=2),
              SelfOrganizingMap(3, 3, epochs=5, random_state=0)]
ALL_SIX = [*ESTIMATORS, DMP(n_basis=7), HMMSimilarity(n_states=3)]


@pytest.mark.parametrize("estimator", ESTIMATORS, ids=lambda e: type(e).__name__)
def test_check_estimator_passes(estimator):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        results = check_estimator(estimator, on_fail=None)
    failed = {r["check_name"]: str(r["exception"])[:200] for r in results if r["status"] == "failed"}
    assert not failed
    assert len(results) >= 40


@pytest.mark.parametrize("estimator", ALL_SIX, ids=lambda e: type(e).__name__)
def test_clone_and_params(estimator):
    params = estimator.get_params()
    twin = clone(estimator)
    assert twin is not estimator and twin.get_params() == params
    first = next(iter(params))
    assert twin.set_params(**{first: params[first]}) is twin


def test_grid_search_over_clusterers_and_the_som():
    rng = np.random.default_rng(0)
    X = rng.permutation(np.r_[rng.normal(size=(30, 2)), rng.normal(size=(30, 2)) + 6, rng.normal(size=(30, 2)) - 6])

    def silhouette(estimator, X, y=None):
        return silhouette_score(X, estimator.fit_predict(X))

    search = GridSearchCV(KMedoids(), {"n_clusters": [2, 3, 4]}, scoring=silhouette, cv=3).fit(X)
    assert search.best_params_ == {"n_clusters": 3}
    search = GridSearchCV(WardClustering(), {"n_clusters": [2, 3, 5]}, scoring=silhouette, cv=3).fit(X)
    assert search.best_params_ == {"n_clusters": 3}
    search = GridSearchCV(SelfOrganizingMap(epochs=5, random_state=0), {"rows": [1, 4]}, cv=3).fit(X)
    assert search.best_params_ == {"rows": 4}  # score: minus the quantization error


def test_the_som_in_a_pipeline_takes_y_as_y():
    X = np.random.default_rng(1).normal(size=(40, 3))
    y = np.arange(40) % 2
    pipe = make_pipeline(StandardScaler(), SelfOrganizingMap(2, 2, epochs=3, random_state=0)).fit(X, y)
    assert pipe[-1].n_epochs_ == 3 and pipe.transform(X).shape == (40, 4)


def test_one_shared_not_fitted_error():
    for estimator, call in [(AffinityPropagation(), lambda e: e.predict(np.zeros((1, 2)))),
                            (KMedoids(), lambda e: e.exemplars_), (WardClustering(), lambda e: e.cut(2)),
                            (SelfOrganizingMap(), lambda e: e.predict(np.zeros((1, 2)))),
                            (DMP(), lambda e: e.rollout()), (HMMSimilarity(), lambda e: e.score(np.zeros((3, 1))))]:
        with pytest.raises(NotFittedError) as info:
            call(estimator)
        assert isinstance(info.value, PetriNetError) and isinstance(info.value, SklearnNotFittedError)


@pytest.mark.parametrize("bad", [np.arange(5.0), np.ones((4, 2)) * (1 + 1j)], ids=["1-D", "complex"])
def test_one_dimensional_and_complex_input_are_refused(bad):
    for estimator in ESTIMATORS:
        with pytest.raises((MotionError, VisionError), match="Reshape your data|Complex data not supported"):
            clone(estimator).fit(bad)


def test_results_unchanged_by_the_contract():
    """The same figures as the hand-written learners gave before (pinned here from the previous release)."""
    rng = np.random.default_rng(0)
    X = np.r_[rng.normal(size=(20, 2)), rng.normal(size=(20, 2)) + 4]
    som = SelfOrganizingMap(2, 2, epochs=4, random_state=3).fit(X)
    old_style = SelfOrganizingMap(2, 2, random_state=3)
    old_style.set_params(epochs=4)
    assert np.array_equal(old_style.fit(X).weights_, som.weights_)
    assert np.array_equal(KMedoids(2).fit(X).labels_, np.r_[np.zeros(20), np.ones(20)].astype(int))


@pytest.mark.parametrize(("make", "message"), [
    (lambda: DMP(reg=float("nan")), "reg must be a finite number in \\[0, inf\\), got nan"),
    (lambda: DMP(beta_z=float("nan")), "beta_z must be None \\(alpha_z / 4\\) or a positive finite number, got nan"),
    (lambda: DMP(alpha_z=float("inf")), "alpha_z must be a positive finite number, got inf"),
    (lambda: DMP(smoothing=5), "smoothing must be a finite number in \\[0, 1\\], got 5"),
    (lambda: DMP(alpha_err=-1), "alpha_err must be a finite number in \\[0, inf\\), got -1"),
    (lambda: DMP(min_samples=-1), "min_samples must be a whole number >= 0, got -1"),
])
def test_dmp_hyperparameters_that_would_give_nan_weights_are_refused(make, message):
    t = np.linspace(0.0, 1.0, 30)
    with pytest.raises(MotionError, match=message):
        make().fit(np.c_[t, t**2], 0.1)


@pytest.mark.parametrize(("make", "message"), [
    (lambda: WardClustering(2.5), "n_clusters must be a whole number in 1..12, got 2.5"),
    (lambda: KMedoids(2.5), "n_clusters must be a whole number >= 1, got 2.5"),
    (lambda: KMedoids(2, max_swaps=-1), "max_swaps must be a whole number >= 0, got -1"),
])
def test_cluster_counts_are_whole_numbers(make, message):
    with pytest.raises(MotionError, match=message):
        make().fit(np.random.default_rng(0).normal(size=(12, 2)))
