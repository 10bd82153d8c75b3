"""The semiflow computation keeps to its limits: time (inside a step), rows and memory; analyze names the stage."""

from __future__ import annotations

import time

import numpy as np
import pytest

from petri_imitation import PetriNet
from petri_imitation.analysis import p_semiflows, t_semiflows
from petri_imitation.analysis.errors import AnalysisError
from petri_imitation.analysis.properties import analysis_report
from tests.nets import build_net


def parallel_stages(stages: int, width: int) -> PetriNet:
    """A cycle of ``stages`` transitions with ``width`` parallel places between neighbours.

    Its minimal P-semiflows pick one place per stage: ``width ** stages`` of them.
    """
    net = PetriNet(f"parallel-{stages}x{width}")
    for i in range(stages):
        net.add_transition(f"t{i}")
    for i in range(stages):
        for k in range(width):
            place = f"p{i}_{k}"
            net.add_place(place, tokens=1 if i == 0 else 0)
            net.add_arc(f"t{i}", place)
            net.add_arc(place, f"t{(i + 1) % stages}")
    return net


def chain(n: int) -> PetriNet:
    """A cycle p0 -> t0 -> p1 -> ... -> t(n-1) -> p0: one P- and one T-semiflow."""
    return build_net(
        [(f"p{i}", 1 if i == 0 else 0) for i in range(n)],
        [f"t{i}" for i in range(n)],
        [(f"p{i}", f"t{i}") for i in range(n)] + [(f"t{i}", f"p{(i + 1) % n}") for i in range(n)],
    )


def assert_semiflows(net: PetriNet, result) -> None:
    c = net.incidence_matrix
    for s in result:
        y = np.array([s.vector.get(p, 0) for p in net.place_ids])
        assert (y >= 0).all() and y.any() and not (c @ y).any()


def test_small_exploding_net_is_exact():
    net = parallel_stages(4, 3)
    res = p_semiflows(net)
    assert res.complete and len(res) == 3**4
    assert_semiflows(net, res)
    assert len(t_semiflows(net)) == 1


def test_time_limit_stops_inside_the_elimination():
    net = parallel_stages(14, 3)  # 3**14 = 4.8 million minimal semiflows: never finishes
    t0 = time.perf_counter()
    res = p_semiflows(net, max_semiflows=None, max_seconds=0.3, max_bytes=None)
    elapsed = time.perf_counter() - t0
    assert not res.complete and res.stop_reason == "max_seconds"
    assert "time limit" in (res.detail or "")
    assert elapsed < 10  # generous: the point is that it stops, not the exact figure
    assert_semiflows(net, res)  # what was found before the stop is still exact


def test_row_and_memory_limits_are_named():
    net = parallel_stages(14, 3)
    by_rows = p_semiflows(net, max_semiflows=500, max_seconds=None, max_bytes=None)
    assert by_rows.stop_reason == "max_semiflows" and "max_semiflows = 500" in (by_rows.detail or "")
    by_bytes = p_semiflows(net, max_semiflows=None, max_seconds=None, max_bytes=2**20)
    assert by_bytes.stop_reason == "max_bytes" and "max_bytes = 1 MB" in (by_bytes.detail or "")
    assert_semiflows(net, by_bytes)


def test_a_tableau_past_the_memory_limit_is_refused_at_once():
    net = chain(600)  # 600 x 1,200 cells: about 22 MB of working memory
    res = p_semiflows(net, max_bytes=4 * 2**20)
    assert res.stop_reason == "max_bytes" and len(res) == 0
    assert "not computed" in (res.detail or "") and "600 x 1,200" in (res.detail or "")
    full = p_semiflows(net)  # within the default limit it is computed, exactly
    assert full.complete and [s.vector for s in full] == [{p: 1 for p in net.place_ids}]


def test_bad_limits_are_refused():
    with pytest.raises(AnalysisError, match="max_bytes"):
        p_semiflows(chain(3), max_bytes=0)


def test_analyze_names_the_semiflow_stage_when_it_stops():
    net = chain(1500)  # 1,500 reachable markings; its semiflows take seconds (1,500 dense elimination steps)
    t0 = time.perf_counter()
    report = analysis_report(net, max_seconds=60.0, semiflow_seconds=0.3)
    assert time.perf_counter() - t0 < 30  # generous
    assert report["states"] == 1500 and report["p_semiflows"] is None
    assert report["stopped_in"] == "semiflows"
    assert report["stage_seconds"]["semiflows"] < 10  # the stage kept to its share (0.3 s), generously
