"""A process pool whose workers never outlive the sweep that started them.

``concurrent.futures`` leaves its workers behind when the parent is terminated: they block
on their pipes for good. :func:`map_in_processes` therefore turns SIGTERM into an orderly
exit that terminates the workers first, and each worker asks the kernel (Linux
``PR_SET_PDEATHSIG``) to be sent SIGTERM when its parent dies in any way, SIGKILL included.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from types import FrameType
from typing import TypeVar

__all__ = ["map_in_processes"]

J = TypeVar("J")
R = TypeVar("R")

_PR_SET_PDEATHSIG = 1


def _die_with_parent(parent: int) -> None:
    """Worker initializer: SIGTERM ends the worker (not the parent's handler, inherited by fork), sent
    when the parent dies (Linux); exit at once if the parent is already gone."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(1)


def _exit_on_sigterm(signum: int, frame: FrameType | None) -> None:
    raise SystemExit(128 + signum)


@contextlib.contextmanager
def _sigterm_as_exit() -> Iterator[None]:
    """Within the block (main thread only), SIGTERM raises SystemExit, so cleanup code runs."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _exit_on_sigterm)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _terminate_workers(pool: ProcessPoolExecutor) -> None:
    # concurrent.futures has no public handle on its processes; _processes is {pid: Process}
    workers = list(dict(getattr(pool, "_processes", None) or {}).values())
    for process in workers:
        with contextlib.suppress(Exception):
            process.terminate()
    for process in workers:
        with contextlib.suppress(Exception):
            process.join(timeout=5)


def _run_chunk(fn: Callable[[J], R], chunk: Sequence[J]) -> list[R]:
    return [fn(job) for job in chunk]


def map_in_processes(fn: Callable[[J], R], jobs: Sequence[J], workers: int, chunksize: int = 1,
                     on_result: Callable[[R], object] | None = None) -> list[R]:
    """``[fn(j) for j in jobs]`` on ``workers`` processes, in order; SIGTERM or an error stops every worker.

    Jobs go in chunks of ``chunksize`` (as ``Executor.map`` does), but the futures are ours:
    ``Executor.map`` cancels them on the way out, which races with the pool noticing its
    terminated workers. ``on_result`` is called with each result, in order, as soon as its
    chunk is back (a caller's progress), not only at the end.
    """
    pool = ProcessPoolExecutor(max_workers=workers, initializer=_die_with_parent, initargs=(os.getpid(),))
    finished = False
    try:
        with _sigterm_as_exit():
            futures = [pool.submit(_run_chunk, fn, jobs[i:i + chunksize]) for i in range(0, len(jobs), chunksize)]
            out: list[R] = []
            for future in futures:
                chunk = future.result()
                out.extend(chunk)
                if on_result is not None:
                    for result in chunk:
                        on_result(result)
        finished = True
        return out
    finally:
        if not finished:  # stopped by SIGTERM or an error: no worker may stay behind
            _terminate_workers(pool)
        pool.shutdown(wait=True)
