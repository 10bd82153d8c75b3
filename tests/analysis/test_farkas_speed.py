"""The fast Farkas elimination (bit-packed adjacency test) against a plain reference kept here.

The reference eliminates the same columns in the same order (fewest new rows first) and tests
adjacency by the float matrix product of the supports, as the package did before; the package's
results must be the same sets of rows, with the same stops under the row limit.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from threadpoolctl import threadpool_limits

from petri_imitation import PetriNet
from petri_imitation.analysis import invariants, p_semiflows, t_semiflows
from petri_imitation.analysis.invariants import _farkas, _keys, _pack, _unpack
from petri_imitation.pnml import load
from tests.nets import build_net


# ---------------------------------------------------------------------- the plain reference
def _plain_distinct_columns(a: np.ndarray) -> np.ndarray:
    """Columns of ``a`` without zero ones and without repeats up to a (signed) factor, first kept."""
    seen, keep = set(), []
    for j in range(a.shape[1]):
        col = a[:, j]
        nz = np.flatnonzero(col)
        if not len(nz):
            continue
        g = math.gcd(*(int(v) for v in col[nz]))
        key = tuple(int(v) // g * (1 if col[nz[0]] > 0 else -1) for v in col)
        if key not in seen:
            seen.add(key)
            keep.append(j)
    return a[:, keep]


def _normalised(rows: np.ndarray) -> np.ndarray:
    out = [[int(v) for v in r] for r in rows]
    for r in out:
        g = math.gcd(*r)
        r[:] = [v // g for v in r] if g > 1 else r
    return np.array(out, dtype=object).reshape(rows.shape)


def reference_farkas(a: np.ndarray, max_rows: int | None = None) -> tuple[set[tuple[int, ...]], bool]:
    """Minimal-support semiflows of ``y^T a = 0`` as a set of tuples, and whether the row limit stopped it."""
    n = a.shape[0]
    rem = _plain_distinct_columns(np.asarray(a, dtype=np.int64))
    tab = np.concatenate([np.eye(n, dtype=np.int64), rem], axis=1).astype(object)
    active = list(range(rem.shape[1]))
    while active:
        npos, nneg = (tab[:, n:] > 0).sum(axis=0), (tab[:, n:] < 0).sum(axis=0)
        j = min(active, key=lambda c: (npos[c] * nneg[c] - npos[c] - nneg[c], c))
        col = tab[:, n + j]
        pos, neg = np.flatnonzero(col > 0), np.flatnonzero(col < 0)
        kept = len(tab) - len(pos) - len(neg)
        if max_rows is not None and len(pos) and len(neg) and kept >= max_rows:
            return _finished(tab, n, active), True
        supp = (tab[:, :n] != 0).astype(np.float64)
        new = []
        for p in pos:
            union = np.maximum(supp[p], supp[neg])  # (len(neg), n)
            inside = ((supp @ (1.0 - union).T) < 0.5).sum(axis=0)  # rows inside each union, p and q included
            new += [(-col[q]) * tab[p] + col[p] * tab[q] for q in neg[inside == 2]]
        if max_rows is not None and kept + len(new) > max_rows:
            return _finished(tab, n, active), True
        zero = np.flatnonzero(col == 0)
        tab = np.concatenate([tab[zero], _normalised(np.array(new, dtype=object).reshape(-1, tab.shape[1]))])
        active.remove(j)
    return {tuple(int(v) for v in r[:n]) for r in tab}, False


def _finished(tab: np.ndarray, n: int, active: list[int]) -> set[tuple[int, ...]]:
    done = ~(tab[:, [n + c for c in active]] != 0).any(axis=1)
    return {tuple(int(v) for v in r[:n]) for r in tab[done]}


def as_set(y: np.ndarray) -> set[tuple[int, ...]]:
    return {tuple(int(v) for v in r) for r in y}


# ---------------------------------------------------------------------- random systems
@pytest.fixture(params=["few-pairs path", "look-up path"])
def adjacency_path(request, monkeypatch):
    """The test runs twice: with the all-at-once test for small steps, and with the key look-ups everywhere."""
    if request.param == "look-up path":
        monkeypatch.setattr(invariants, "_FEW_PAIRS", 0)
    return request.param


def random_system(rng: np.random.Generator, n: int, k: int) -> np.ndarray:
    """An (n, k) integer matrix whose columns have a few positive and a few negative entries (like a net's)."""
    a = np.zeros((n, k), dtype=np.int64)
    for j in range(k):
        rows = rng.choice(n, size=int(rng.integers(2, min(n, 6) + 1)), replace=False)
        split = int(rng.integers(1, len(rows)))
        a[rows[:split], j] = rng.integers(1, 3, size=split)
        a[rows[split:], j] = -rng.integers(1, 3, size=len(rows) - split)
    return a


def random_net(rng: np.random.Generator, places: int, transitions: int) -> PetriNet:
    """A random net whose transitions mostly take as many tokens as they give (so it has P- and T-semiflows)."""
    arcs = []
    weighted = rng.random() < 0.3
    for t in range(transitions):
        k = int(rng.integers(1, 3))
        ends = np.r_[rng.choice(places, size=k, replace=False), rng.choice(places, size=k, replace=False)]
        for side, p in enumerate(ends):
            w = 2 if weighted and rng.random() < 0.2 else 1
            arcs.append((f"p{p}", f"t{t}", w) if side < k else (f"t{t}", f"p{p}", w))
    return build_net([(f"p{i}", 1) for i in range(places)], [f"t{i}" for i in range(transitions)], arcs)


@pytest.mark.parametrize("seed", range(30))
@pytest.mark.usefixtures("adjacency_path")
def test_random_systems_match_the_reference(seed):
    rng = np.random.default_rng(seed)
    n, k = int(rng.integers(3, 70)), int(rng.integers(1, 30))
    a = random_system(rng, n, k)
    want, _ = reference_farkas(a)
    y, complete, reason, _ = _farkas(a, max_rows=None, max_seconds=None, max_bytes=None)
    assert complete and reason is None
    assert as_set(y) == want and len(y) == len(want)  # the same rows, none twice


@pytest.mark.parametrize("seed", range(10))
@pytest.mark.usefixtures("adjacency_path")
def test_row_limit_stops_where_the_reference_stops(seed):
    rng = np.random.default_rng(100 + seed)
    a = random_system(rng, int(rng.integers(20, 60)), int(rng.integers(5, 25)))
    full, _ = reference_farkas(a)
    limit = max(1, len(full) // 2)
    want, stopped = reference_farkas(a, max_rows=limit)
    y, complete, reason, detail = _farkas(a, max_rows=limit, max_seconds=None, max_bytes=None)
    assert complete == (not stopped)
    assert (reason == "max_semiflows") == stopped
    assert as_set(y) == want
    if stopped:
        assert f"max_semiflows = {limit:,}" in detail


@pytest.mark.parametrize("seed", range(10))
@pytest.mark.usefixtures("adjacency_path")
def test_random_nets_p_and_t_semiflows(seed):
    rng = np.random.default_rng(200 + seed)
    net = random_net(rng, int(rng.integers(3, 16)), int(rng.integers(2, 16)))
    c = net.incidence_matrix  # (T, P)
    for got, a, ids in ((p_semiflows(net), c.T, net.place_ids), (t_semiflows(net), c, net.transition_ids)):
        want, _ = reference_farkas(a)
        assert got.complete
        assert {tuple(s.vector.get(i, 0) for i in ids) for s in got} == want


@pytest.mark.usefixtures("adjacency_path")
def test_memory_and_time_limits_keep_their_meaning():
    rng = np.random.default_rng(7)
    a = random_system(rng, 80, 40)
    full, _ = reference_farkas(a)
    y, complete, reason, detail = _farkas(a, max_rows=None, max_seconds=None, max_bytes=60_000)
    assert not complete and reason == "max_bytes" and "max_bytes" in detail
    assert as_set(y) <= full  # what is returned is exact
    wide = np.concatenate([np.eye(14, dtype=np.int64)] * 3) - np.roll(np.concatenate([np.eye(14, dtype=np.int64)] * 3),
                                                                       1, axis=1)
    t0 = time.perf_counter()
    y, complete, reason, _ = _farkas(wide, max_rows=None, max_seconds=0.2, max_bytes=None)
    assert reason == "max_seconds" and not complete
    assert time.perf_counter() - t0 < 2.0  # stops inside a step, not after it
    assert not (y @ wide).any() and (y >= 0).all()


@pytest.mark.usefixtures("adjacency_path")
def test_entries_past_int64_use_python_integers(monkeypatch):
    rng = np.random.default_rng(21)
    a = random_system(rng, 24, 10) * rng.integers(2**20, 2**22, size=(24, 1))  # products past 2**40
    dtypes = []
    combine = invariants._combine_batch

    def recording(*args):
        out = combine(*args)
        dtypes.append(out.dtype.kind)
        return out

    monkeypatch.setattr(invariants, "_combine_batch", recording)
    want, _ = reference_farkas(a)
    y, complete, _, _ = _farkas(a, max_rows=None, max_seconds=None, max_bytes=None)
    assert complete and "O" in dtypes and as_set(y) == want


# ---------------------------------------------------------------------- the pieces
def test_packed_supports_round_trip_and_keys():
    rng = np.random.default_rng(3)
    rows = rng.integers(-1, 2, size=(50, 150)) * (rng.random((50, 150)) < 0.1)
    rows[0] = 0
    rows[1, :] = 0
    rows[1, 149] = 5
    words = _pack(rows)
    assert words.shape == (50, 3) and words.dtype == np.dtype("<u8")
    assert np.array_equal(_unpack(words)[:, :150], rows != 0) and not _unpack(words)[:, 150:].any()
    keys = np.stack(_keys(words[1:], 4), axis=1)
    for r, got in zip(rows[1:], keys, strict=True):
        nz = np.flatnonzero(r).tolist()
        assert got.tolist() == (nz + [nz[0]] * 4)[:4]  # the four lowest, the lowest again for the missing


@pytest.mark.usefixtures("adjacency_path")
def test_minimal_support_is_at_most_rank_plus_one():
    """The necessary condition the docstring proves: |support| <= rank(processed columns) + 1."""
    rng = np.random.default_rng(11)
    for _ in range(10):
        a = random_system(rng, int(rng.integers(5, 40)), int(rng.integers(1, 12)))
        y, complete, _, _ = _farkas(a, max_rows=None, max_seconds=None, max_bytes=None)
        assert complete
        rank = np.linalg.matrix_rank(a)
        for row in y:
            s = np.flatnonzero(row)
            assert len(s) <= rank + 1
            assert len(s) - np.linalg.matrix_rank(a[s]) == 1  # minimal: a one-dimensional kernel on its support


# ---------------------------------------------------------------------- the MCC nets
#: Nets and kinds the reference finishes within a few seconds (the others stop on a limit in both).
MCC_CAP_ROWS = 2_500


@pytest.mark.parametrize("kind", ["P", "T"])
def test_mcc_nets_give_the_reference_counts(shared_dir, kind):
    compared = 0
    for model in sorted((shared_dir / "models" / "mcc").glob("*/model.pnml")):
        net = load(model)
        c = net.incidence_matrix
        a = c.T if kind == "P" else c
        with threadpool_limits(1):  # the reference's products; threads only slow them on a shared machine
            want, stopped = reference_farkas(a, max_rows=MCC_CAP_ROWS)
        got = (p_semiflows if kind == "P" else t_semiflows)(net, max_semiflows=MCC_CAP_ROWS, max_seconds=None)
        assert got.complete == (not stopped), model.parent.name
        if stopped:
            assert got.stop_reason == "max_semiflows"
            continue
        ids = net.place_ids if kind == "P" else net.transition_ids
        assert {tuple(s.vector.get(i, 0) for i in ids) for s in got} == want, model.parent.name
        compared += 1
    assert compared >= 10


def test_module_keeps_its_public_functions():
    assert {"p_semiflows", "t_semiflows"} <= set(invariants.__all__)
