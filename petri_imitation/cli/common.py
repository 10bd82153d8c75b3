"""Helpers shared by the subcommands (not a subcommand itself)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, TypeVar

if TYPE_CHECKING:
    from ..petrinet.net import PetriNet

T = TypeVar("T")

__all__ = ["progress", "add_net_arguments", "load_net", "check_limits", "add_memory_argument", "memory_limit",
           "busy", "StatusLine"]


def progress(items: Iterable[T], *, total: int | None = None, desc: str = "") -> Iterator[T]:
    """Iterate ``items`` with a progress bar on stderr when it is a terminal, silently otherwise."""
    if not sys.stderr.isatty():
        yield from items
        return
    from tqdm import tqdm

    yield from tqdm(items, total=total, desc=desc, unit="", leave=False, file=sys.stderr)


class StatusLine:
    """One status line on a terminal, rewritten in place: ``desc: done/total (12 s)``.

    A daemon thread redraws it every ``every_s`` once ``after_s`` have passed (so quick
    commands show nothing); :meth:`update` records the counts a long job reports.
    """

    def __init__(self, desc: str, stream: Any, after_s: float, every_s: float) -> None:
        import threading
        import time

        self.desc, self.stream, self.after_s, self.every_s = desc, stream, after_s, every_s
        self.start = time.monotonic()
        self.counts: tuple[int, int] | None = None
        self.shown = False
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, name="status-line", daemon=True)

    def update(self, done: int, total: int) -> None:
        self.counts = (int(done), int(total))

    def text(self) -> str:
        import time

        elapsed = time.monotonic() - self.start
        counts = f" {self.counts[0]}/{self.counts[1]}" if self.counts else ""
        return f"{self.desc}:{counts} ({elapsed:.0f} s)"

    def _run(self) -> None:
        if self.stop.wait(self.after_s):
            return
        while True:
            self.stream.write("\r\033[K" + self.text())
            self.stream.flush()
            self.shown = True
            if self.stop.wait(self.every_s):
                return

    def close(self) -> None:
        self.stop.set()
        self.thread.join()
        if self.shown:
            self.stream.write("\r\033[K")
            self.stream.flush()


@contextmanager
def busy(desc: str, *, after_s: float = 1.0, every_s: float = 0.5, stream: Any = None,
         tty: bool | None = None) -> Iterator[Callable[[int, int], None]]:
    """Within the block, a status line on stderr when it is a terminal and the block runs past ``after_s``.

    Yields ``update(done, total)`` for a job that counts its steps. Off a terminal (a pipe,
    a file, CI) nothing is written at all.
    """
    stream = sys.stderr if stream is None else stream
    on_terminal = stream.isatty() if tty is None else tty
    if not on_terminal:
        yield lambda done, total: None
        return
    line = StatusLine(desc, stream, after_s, every_s)
    line.thread.start()
    try:
        yield line.update
    finally:
        line.close()


def add_net_arguments(parser: argparse.ArgumentParser) -> None:
    """``--net ID``, ``--strict`` and ``--verbose`` for a command that reads a net file."""
    parser.add_argument("--net", "--net-id", dest="net_choice", metavar="ID", default=None,
                        help="which net of a PNML file holding several (by id, then by name)")
    parser.add_argument("--strict", action="store_true", help="refuse anything that is not ISO/IEC 15909-2 PNML")
    parser.add_argument("--verbose", action="store_true", help="list what the reader translated, element by element")


def load_net(args: argparse.Namespace, path: str | None = None) -> PetriNet:
    """Read the net of ``args.net`` (PNML in any dialect, TINA .net, LoLA); one report line on stderr.

    The line names the dialect and what was translated, and is printed only when
    there is something to say (an ISO file read as it is prints nothing);
    ``--verbose`` adds one line per detail.
    """
    from ..pnml.formats import read_net

    net, report = read_net(path or args.net, net_id=getattr(args, "net_choice", None),
                           strict=getattr(args, "strict", False))
    if report:
        print(f"{path or args.net}: {report.summary()}", file=sys.stderr)
    if getattr(args, "verbose", False):
        for line in report.details:
            print(f"    {line}", file=sys.stderr)
    return net


def check_limits(args: argparse.Namespace) -> None:
    """Refuse ``--max-states`` below 1 and a negative ``--max-seconds`` alike in every command.

    Raises
    ------
    AnalysisError
        Naming the flag and the value given.
    """
    from ..analysis.errors import AnalysisError

    states = getattr(args, "max_states", None)
    seconds = getattr(args, "max_seconds", None)
    if states is not None and states < 1:
        raise AnalysisError(f"--max-states must be at least 1, got {states}")
    if seconds is not None and not seconds >= 0:  # also refuses nan
        raise AnalysisError(f"--max-seconds must be 0 or more, got {seconds:g}")


def report_memory_stop(command: str, engine: object, max_memory: object) -> None:
    """On stderr: ``command``'s ``engine`` stopped incomplete at the ``--max-memory`` limit."""
    print(f"petri-imitation {command}: the {engine} engine stopped incomplete: the limit of "
          f"{max_memory} MB (--max-memory) was reached; lower --max-states or raise --max-memory",
          file=sys.stderr)


def _default_memory_mb() -> int:
    """Three quarters of the machine's RAM, in MB (8192 when it cannot be read)."""
    import os

    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") * 0.75) >> 20
    except (ValueError, OSError, AttributeError):
        return 8192


def add_memory_argument(parser: argparse.ArgumentParser) -> None:
    """``--max-memory MB`` with the default three quarters of the machine's RAM."""
    default = _default_memory_mb()
    parser.add_argument("--max-memory", type=int, default=default, metavar="MB",
                        help=f"stop with an error past MB megabytes of memory (default {default}, 3/4 of the RAM)")


def _address_space_for(resident_bytes: int) -> int:
    """The address-space limit (bytes) that lets the process grow to about ``resident_bytes`` resident.

    ``RLIMIT_AS`` counts reserved address space, and the libraries loaded at start reserve
    far more than they touch (hundreds of MB): the limit is the address space now plus what
    may still become resident (``resident_bytes`` minus the resident set now), read from
    ``/proc/self/statm``; without it, ``resident_bytes`` itself. The figure is approximate:
    address space reserved but untouched at the start may still become resident, so the
    process can pass ``resident_bytes`` by at most that much.
    """
    import os

    try:
        with open("/proc/self/statm") as statm:
            size_pages, resident_pages = (int(v) for v in statm.read().split()[:2])
    except (OSError, ValueError):
        return resident_bytes
    page = os.sysconf("SC_PAGE_SIZE")
    size, resident = size_pages * page, resident_pages * page
    if resident_bytes <= resident:
        from ..analysis.errors import AnalysisError

        raise AnalysisError(f"--max-memory {resident_bytes >> 20} MB is below the {resident >> 20} MB "
                            "the program holds already")
    return size + resident_bytes - resident


def _load_blas() -> None:
    """Load scipy's BLAS (OpenBLAS, through ``scipy.linalg``) now, before the address-space limit.

    A BLAS reserves address space for its thread pool when it loads: a stack and a buffer a
    thread, one thread a core, gigabytes on a many-core machine. Loaded under ``RLIMIT_AS``
    (the analyses import scipy's graph and LP modules, which load it), its threads fail to
    start and the import hangs. Reserved first, it counts in the address space the limit
    adds to (:func:`_address_space_for`), as numpy's BLAS, loaded at start, already does.
    """
    import scipy.linalg  # noqa: F401


@contextmanager
def memory_limit(args: argparse.Namespace) -> Iterator[None]:
    """Within the block, allocations past ``--max-memory`` raise a clean error naming the limit.

    The limit is set on the process's address space (``RLIMIT_AS``, see :func:`_address_space_for`;
    after :func:`_load_blas`) so that the resident memory may grow to about ``--max-memory``;
    it is restored on exit, and a ``MemoryError`` inside becomes an ``AnalysisError``.
    A command without ``--max-memory`` runs unlimited.
    """
    from ..analysis.errors import AnalysisError

    mb = getattr(args, "max_memory", None)
    if mb is None:
        yield
        return
    if mb < 64:
        raise AnalysisError(f"--max-memory must be at least 64 (MB), got {mb}")
    import resource

    _load_blas()
    saved = resource.getrlimit(resource.RLIMIT_AS)
    want = _address_space_for(mb << 20)
    if saved[1] != resource.RLIM_INFINITY:
        want = min(want, saved[1])
    resource.setrlimit(resource.RLIMIT_AS, (want, saved[1]))
    try:
        yield
    except MemoryError:
        raise AnalysisError(f"out of memory: the limit of {mb} MB (--max-memory) was reached; "
                            "lower --max-states or raise --max-memory") from None
    finally:
        resource.setrlimit(resource.RLIMIT_AS, saved)
