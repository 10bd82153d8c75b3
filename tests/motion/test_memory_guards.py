"""The learners estimate their memory first and refuse, with the figure and a way out, instead of a MemoryError."""

from __future__ import annotations

import time

import numpy as np
import pytest

from petri_imitation import PetriNetError
from petri_imitation.learners import MemoryLimitError, default_memory_bytes
from petri_imitation.motion import DMP, AffinityPropagation, KMedoids, WardClustering, affinity_propagation
from petri_imitation.vision import SelfOrganizingMap

LIMIT_GIB = default_memory_bytes() / 2**30


def _refused(call, *words: str) -> MemoryLimitError:
    start = time.perf_counter()
    with pytest.raises(MemoryLimitError) as info:
        call()
    assert time.perf_counter() - start < 2.0  # refused before anything big exists
    for word in words:
        assert word in str(info.value)
    assert isinstance(info.value, PetriNetError) and isinstance(info.value, MemoryError)
    return info.value


def test_affinity_propagation_on_50000_points():
    if default_memory_bytes() > 3 * 50_000**2 * 8:  # pragma: no cover - a machine with > 80 GB
        pytest.skip("this machine could hold it")
    error = _refused(lambda: AffinityPropagation().fit(np.zeros((50_000, 3))),
                     "50,000 points", "55.9 GiB", "3/4 of the RAM", "cluster a random subset")
    assert f"{LIMIT_GIB:.1f} GiB allowed" in str(error)


def test_som_of_200_by_200_units():
    _refused(lambda: SelfOrganizingMap(200, 200).fit(np.zeros((10, 2))),
             "SelfOrganizingMap(200, 200)", "GiB", "use a smaller grid")
    _refused(lambda: SelfOrganizingMap(200, 200).partial_fit(np.zeros((10, 2))), "use a smaller grid")


def test_dmp_rollout_at_a_nanosecond():
    t = np.linspace(0.0, 1.0, 101)
    dmp = DMP(n_basis=5).fit(np.c_[t, t**2, np.sin(t)], 0.01)
    _refused(lambda: dmp.rollout(dt=1e-9), "DMP.rollout", "samples of 3 DoF", "use a larger dt")
    assert dmp.rollout().shape == (101, 3)  # the default roll-out is untouched


def test_the_limit_is_a_parameter():
    X = np.random.default_rng(0).normal(size=(300, 2))
    _refused(lambda: AffinityPropagation(max_memory_mb=1).fit(X), "max_memory_mb=1")
    _refused(lambda: affinity_propagation(-np.ones((300, 300)), max_memory_mb=1), "pass copy=False")
    _refused(lambda: SelfOrganizingMap(20, 20, max_memory_mb=1).fit(X), "max_memory_mb=1")
    assert AffinityPropagation(max_memory_mb=64).fit(X).labels_.shape == (300,)
    _refused(lambda: KMedoids(2).fit(np.zeros((40_000, 2))), "KMedoids.fit on 40,000 points")


def test_ward_on_100000_points():
    if default_memory_bytes() > 8 * 100_000**2:  # pragma: no cover - a machine with > 100 GB
        pytest.skip("this machine could hold it")
    _refused(lambda: WardClustering(3).fit(np.zeros((100_000, 3))), "WardClustering.fit on 100,000 points",
             "74.5 GiB", "cluster a random subset")
    assert WardClustering(2).fit(np.eye(3)).labels_.shape == (3,)  # small inputs untouched


def test_dmp_fit_with_a_hundred_thousand_basis_functions():
    t = np.linspace(0.0, 1.0, 101)
    _refused(lambda: DMP(n_basis=100_000).fit(np.c_[t, t**2], 0.01), "DMP.fit with 100,000 basis functions",
             "use fewer basis functions")
    assert DMP(n_basis=5).fit(np.c_[t, t**2], 0.01).weights_.shape == (2, 5)
