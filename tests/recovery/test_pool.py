"""The sweep's process pool leaves no worker behind: on SIGTERM, on an error, or when its parent is killed."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from petri_imitation.experiments._pool import map_in_processes

ROOT = Path(__file__).resolve().parents[2]
SLEEPER = f"""
import sys, time
sys.path.insert(0, {str(ROOT)!r})
from petri_imitation.experiments._pool import map_in_processes
map_in_processes(time.sleep, [60] * 4, 2)
"""

pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")


def _stat(pid: int) -> list[str] | None:
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return text[text.rindex(")") + 2:].split()  # fields after the command name: state, ppid, ...


def _children(pid: int) -> list[int]:
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            fields = _stat(int(entry.name))
            if fields is not None and int(fields[1]) == pid:
                out.append(int(entry.name))
    return out


def _alive(pid: int) -> bool:
    fields = _stat(pid)
    return fields is not None and fields[0] != "Z"  # a zombie is dead, waiting to be reaped


def _start_with_workers() -> tuple[subprocess.Popen, list[int]]:
    parent = subprocess.Popen([sys.executable, "-c", SLEEPER], stderr=subprocess.PIPE)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        workers = _children(parent.pid)
        if len(workers) >= 2:
            return parent, workers
        time.sleep(0.05)
    parent.kill()
    raise AssertionError("the pool's workers did not start")


def _all_gone(pids: list[int], seconds: float = 10.0) -> bool:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if not any(_alive(p) for p in pids):
            return True
        time.sleep(0.05)
    return False


def test_results_in_order_over_chunks():
    assert map_in_processes(abs, [-1, -2, -3, -4, -5], 2, chunksize=2) == [1, 2, 3, 4, 5]


def test_each_result_is_handed_on_as_its_chunk_comes_back():
    seen: list[int] = []
    assert map_in_processes(abs, [-1, -2, -3, -4, -5], 2, chunksize=2, on_result=seen.append) == [1, 2, 3, 4, 5]
    assert seen == [1, 2, 3, 4, 5]


def test_sigterm_stops_the_workers_with_the_sweep():
    parent, workers = _start_with_workers()
    parent.send_signal(signal.SIGTERM)
    assert parent.wait(timeout=20) == 128 + signal.SIGTERM
    assert _all_gone(workers), "workers outlived a terminated sweep"
    assert b"Traceback" not in parent.stderr.read()


def test_workers_die_with_a_killed_parent():
    parent, workers = _start_with_workers()
    parent.kill()
    parent.wait(timeout=20)
    assert _all_gone(workers), "workers outlived a killed sweep"


def test_an_error_in_a_job_stops_the_pool():
    with pytest.raises(ZeroDivisionError):
        map_in_processes(_inverse, [1, 2, 0, 4], 2)


def _inverse(x: int) -> float:
    return 1 / x


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="--workers 2 needs two cores")
def test_sigterm_to_experiment_recovery_leaves_no_process(tmp_path):
    """The case of the issue: ``experiment recovery --workers 2`` terminated mid-sweep."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    parent = subprocess.Popen([sys.executable, "-m", "petri_imitation.cli.main", "experiment", "recovery",
                               "--workers", "2", "--world", "symbolic", "--trials", "5000", "--out", str(tmp_path)],
                              stderr=subprocess.PIPE, env=env)
    deadline = time.monotonic() + 60
    workers: list[int] = []
    while time.monotonic() < deadline and len(workers) < 2 and parent.poll() is None:
        workers = _children(parent.pid)
        time.sleep(0.05)
    if len(workers) < 2:
        parent.kill()
        pytest.fail("the sweep's workers did not start")
    parent.send_signal(signal.SIGTERM)
    assert parent.wait(timeout=30) == 128 + signal.SIGTERM
    assert _all_gone(workers)
    assert b"Traceback" not in parent.stderr.read()
