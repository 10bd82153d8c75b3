"""Recovery sweeps: the fault mix, teaching once, and the same results serially, on processes and on Dask."""

from __future__ import annotations

import pytest

from petri_imitation.analysis import reachability_graph
from petri_imitation.experiments._recovery_faults import draw_faults, parse_mix
from petri_imitation.experiments._recovery_sweep import recovery_sweep
from petri_imitation.recovery import RecoveryError

MIX = "interference=1,help=1,slide=1,misalign=2,fall=0.5,noise=1"


@pytest.fixture
def sweep_input(three):
    net = three.net
    plan = ["t1", "t2", "t3"]
    run = net.fire_sequence(net.initial_marking, plan)
    g = reachability_graph(net)
    valid = [g.marking(i) for i in range(g.n_states)]
    specs = draw_faults(run, plan, valid, 16, 3, parse_mix(MIX), blunder_rate=0.5)
    return three.task, specs, run, plan


def _strip(episodes):
    return [{k: v for k, v in e.items() if k != "seconds"} for e in episodes]


def test_mix_is_read_with_clear_errors():
    assert parse_mix("misalign=3") == {"misalign_small": 1.0, "misalign_medium": 1.0, "misalign_large": 1.0}
    with pytest.raises(RecoveryError, match="unknown kind 'wobble'"):
        parse_mix("wobble=1")
    with pytest.raises(RecoveryError, match="not a number"):
        parse_mix("slide=x")


def test_sweep_teaches_each_variant_once_and_recovers_the_rest(sweep_input):
    result = recovery_sweep(*sweep_input)
    summary = result.summary()
    assert summary["episodes_teaching_per_variant"] and set(summary["episodes_teaching_per_variant"].values()) == {1}
    assert summary["unsafe_extensions_accepted"] == 0
    assert summary["recoverable_reached_goal"] == summary["recoverable"]
    for e in result.episodes:
        if e["outcome"] == "recovered_after_teaching":
            first = min(x["index"] for x in result.episodes if x["variant"] == e["variant"])
            assert first < e["index"] and result.episodes[first]["outcome"] == "taught"


def test_dask_and_process_pool_give_the_same_results(sweep_input):
    distributed = pytest.importorskip("distributed")
    serial = recovery_sweep(*sweep_input)
    pooled = recovery_sweep(*sweep_input, workers=2)
    with distributed.LocalCluster(n_workers=1, processes=False, threads_per_worker=1, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        on_dask = recovery_sweep(*sweep_input, dask=client)
    assert _strip(on_dask.episodes) == _strip(pooled.episodes) == _strip(serial.episodes)
    assert on_dask.task.net.structurally_equal(pooled.task.net)
    assert all(e["world"] == "symbolic" for e in serial.episodes)


def test_a_dask_cluster_without_workers_stops_the_sweep_with_a_message(sweep_input, monkeypatch):
    distributed = pytest.importorskip("distributed")
    from petri_imitation.experiments import _recovery_sweep as sweep

    monkeypatch.setattr(sweep, "DASK_NO_WORKER_GRACE_S", 1.0)
    with distributed.LocalCluster(n_workers=1, processes=False, threads_per_worker=1, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        client.retire_workers(list(client.scheduler_info()["workers"]), close_workers=True)
        with pytest.raises(RecoveryError, match=r"the Dask cluster has had no worker for 1 s .* episodes unfinished"):
            recovery_sweep(*sweep_input, dask=client)


def test_progress_advances_with_each_episode_not_all_at_the_end(sweep_input, monkeypatch):
    from petri_imitation.experiments import _recovery_sweep as sweep

    ran: list[int] = []
    real = sweep.run_episode

    def counted(job):
        ran.append(job.index)
        return real(job)

    monkeypatch.setattr(sweep, "run_episode", counted)
    seen: list[tuple[int, int]] = []
    recovery_sweep(*sweep_input, progress=lambda done, total: seen.append((done, len(ran))))
    n = len(sweep_input[1])
    assert [done for done, _ in seen] == list(range(1, n + 1))
    assert all(done == episodes_run for done, episodes_run in seen)  # each reported as soon as it has run


def test_a_dask_address_that_does_not_answer_stops_the_study_before_any_work(tmp_path, monkeypatch):
    from petri_imitation import experiments
    from petri_imitation.experiments import _recovery_study as study
    from petri_imitation.experiments import _recovery_sweep as sweep

    def no_scheduler(address):
        raise RecoveryError(f"no Dask scheduler answers at {address!r} within 10 s: test")

    def work(*args, **kwargs):
        raise AssertionError("the study set its task up before connecting")

    monkeypatch.setattr(sweep, "_connect", no_scheduler)
    monkeypatch.setattr(study, "setting", work)
    with pytest.raises(RecoveryError, match="no Dask scheduler answers at 'tcp://127.0.0.1:1'"):
        experiments.run("recovery", out=tmp_path / "out", trials=3, dask="tcp://127.0.0.1:1")


def test_dask_results_finishing_while_looked_at_are_all_delivered(monkeypatch):
    distributed = pytest.importorskip("distributed")
    from petri_imitation.experiments import _recovery_sweep as sweep

    class Flipping:  # not done when first asked, done ever after: finishes while the sweep looks
        def __init__(self, value: int) -> None:
            self.value, self.asked = value, 0

        def done(self) -> bool:
            self.asked += 1
            return self.asked > 1

        def result(self) -> int:
            return self.value

    class Done(Flipping):
        def done(self) -> bool:
            return True

    class Client:
        def scheduler_info(self):
            return {"workers": {"w": {}}}

    monkeypatch.setattr(distributed, "wait", lambda futures, timeout=None: None)
    got: list[int] = []
    sweep._wait_on_dask(Client(), [Done(0), *(Flipping(i) for i in range(1, 5))], 30.0, got.append)
    assert sorted(got) == [0, 1, 2, 3, 4]
