"""The experiment contract: a declared set of options, one entry function, one result object.

An experiment module defines ``EXPERIMENT = Experiment(...)``. The command line builds its
flags from ``options`` (every experiment also gets ``--seed``, ``--out`` and ``--json``),
calls ``run(seed=..., out=..., **options)`` and prints the returned
:class:`ExperimentResult` as text or as one JSON object. Nothing here imports the CLI.
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import numbers
import os
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..petrinet.errors import PetriNetError

__all__ = ["Option", "Experiment", "ExperimentResult", "ExperimentError", "SEED_MAX", "check_seed", "CPU_CORES",
           "CAMERA_MAX_FPS", "CAMERA_MAX_PERTURB", "MAX_COLOURED_BLOCKS", "CAMERA_HALF_SPAN_MM",
           "locked_out", "LOCK_NAME", "report_progress", "progress_to"]

#: Largest seed every command accepts (numpy's legacy generators take 0 .. 2**32 - 1).
SEED_MAX = 2**32 - 1
#: CPU cores of this machine: the most worker processes an option allows.
CPU_CORES = os.cpu_count() or 1
#: The camera's limits (``world.camera.MAX_FPS`` and ``MAX_PERTURB``) and the colours a random task has
#: (``len(world.layout.PALETTE)``), restated so that declaring options imports no world (a test keeps them equal).
CAMERA_MAX_FPS = 240.0
CAMERA_MAX_PERTURB = 3.0
MAX_COLOURED_BLOCKS = 6
#: Half the table's width the default camera sees (x = -240 .. +240 mm): the farthest a block can be put off-centre.
CAMERA_HALF_SPAN_MM = 240.0


class ExperimentError(PetriNetError):
    """An experiment could not run (bad option, missing data); the message says which."""


def check_seed(seed: Any, flag: str = "--seed") -> int:
    """``seed`` as an int in 0 .. :data:`SEED_MAX`; ExperimentError naming ``flag`` otherwise."""
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or not 0 <= int(seed) <= SEED_MAX:
        raise ExperimentError(f"{flag} must be a whole number from 0 to {SEED_MAX} (2**32 - 1), got {seed!r}")
    return int(seed)


_PROGRESS: contextvars.ContextVar[Callable[[int, int], None] | None] = contextvars.ContextVar(
    "experiment_progress", default=None)


def report_progress(done: int, total: int) -> None:
    """An experiment's (or its study's) steps done so far; shown by the command line on a terminal, else nothing."""
    sink = _PROGRESS.get()
    if sink is not None:
        sink(done, total)


@contextmanager
def progress_to(sink: Callable[[int, int], None]) -> Iterator[None]:
    """Within the block, :func:`report_progress` calls ``sink(done, total)`` (the command line's status line)."""
    token = _PROGRESS.set(sink)
    try:
        yield
    finally:
        _PROGRESS.reset(token)


#: The lock file a run keeps in its output folder while it writes there.
LOCK_NAME = ".petri-imitation.lock"


@contextmanager
def locked_out(folder: str | os.PathLike[str]) -> Iterator[Path]:
    """Hold ``folder`` (created when missing) for one run: a second run into it is refused while this one lives.

    The lock is ``folder/.petri-imitation.lock`` holding the owner's process id, created
    exclusively; a lock left by a process that no longer exists is taken over. Raises
    ExperimentError naming the folder and the other run's pid.
    """
    path = Path(folder)
    if path.exists() and not path.is_dir():
        raise ExperimentError(f"the output folder {path} is a file, not a folder; give another --out")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ExperimentError(f"cannot create the output folder {path}: {exc.strerror or exc}") from None
    lock = path / LOCK_NAME
    for _attempt in range(3):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            owner = _lock_owner(lock)
            if owner is not None and _alive(owner):
                raise ExperimentError(f"another run (pid {owner}) is writing into {path}; wait for it to end or "
                                      f"give another --out (or remove {lock} if that run is gone)") from None
            with contextlib.suppress(FileNotFoundError):
                lock.unlink()  # a stale lock: its process is gone
            continue
        with os.fdopen(fd, "w") as handle:
            handle.write(f"{os.getpid()}\n")
        break
    else:  # pragma: no cover - three races lost in a row
        raise ExperimentError(f"could not lock {path} (another run keeps taking it)")
    try:
        yield path
    finally:
        with contextlib.suppress(FileNotFoundError):
            lock.unlink()


def _lock_owner(lock: Path) -> int | None:
    try:
        return int(lock.read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # alive, owned by someone else
        return True
    return True


@dataclass(frozen=True)
class Option:
    """One experiment-specific flag, e.g. ``Option("runs", int, 5, "imitation runs", low=1)``.

    ``name`` is the keyword passed to ``run`` (``--max-frames`` for ``max_frames``);
    ``kind`` is ``int``, ``float``, ``str``, ``bool`` (a switch) or ``Path``;
    ``choices`` restricts the values; ``low``/``high`` bound a number (inclusive) and
    ``above`` bounds it strictly from below (``above=0``: positive). A float must
    always be finite. ``check`` validates a text value (e.g. parses it), raising the
    package's error. :meth:`validate` applies all of them, before any work. A ``default``
    of None means "not given" (the experiment picks), and None then passes the choices.
    """

    name: str
    kind: type
    default: Any
    help: str
    choices: Sequence[Any] | None = None
    low: float | None = None
    high: float | None = None
    above: float | None = None
    check: Callable[[Any], object] | None = None

    @property
    def flag(self) -> str:
        return "--" + self.name.replace("_", "-")

    def validate(self, value: Any) -> Any:
        """``value`` when it fits the option's type and range; ExperimentError naming the flag and value."""
        if self.kind in (int, float) and value is not None:
            self._check_number(value)
        if self.choices is not None and value not in self.choices and not (value is None and self.default is None):
            raise ExperimentError(f"{self.flag} must be one of {', '.join(map(str, self.choices))}, got {value!r}")
        if self.check is not None and value is not None:
            try:
                self.check(value)
            except PetriNetError as exc:
                raise ExperimentError(f"{self.flag}: {exc}") from None
        return value

    def _check_number(self, value: Any) -> None:
        whole = self.kind is int
        raw: Any = value  # kept un-narrowed: numpy's numbers convert with int() and float()
        if isinstance(value, bool) or not isinstance(value, numbers.Integral if whole else numbers.Real):
            raise ExperimentError(f"{self.flag} must be {'a whole number' if whole else 'a number'}, got {value!r}")
        number: int | float = int(raw) if whole else float(raw)  # a whole number stays exact, however large
        if not whole and not math.isfinite(number):
            raise ExperimentError(f"{self.flag} must be a finite number, got {value!r}")
        parts = []
        if self.above is not None:
            parts.append(f"above {self.above:g}")
        if self.low is not None:
            parts.append(f"at least {self.low:g}")
        if self.high is not None:
            parts.append(f"at most {self.high:g}")
        if ((self.above is not None and not number > self.above) or (self.low is not None and number < self.low)
                or (self.high is not None and number > self.high)):
            raise ExperimentError(f"{self.flag} must be {' and '.join(parts)}, got {value!r}")


@dataclass
class ExperimentResult:
    """What an experiment returns.

    ``data`` is the JSON object printed by ``--json`` (plain JSON types only);
    ``summary`` is the short text printed otherwise; ``files`` are the paths written
    into the output folder.
    """

    name: str
    data: dict[str, Any]
    summary: str = ""
    files: list[Path] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        """The JSON object of ``--json``: ``data`` plus the experiment name and the files."""
        out = {"experiment": self.name, **self.data}
        out.setdefault("files", [str(path) for path in self.files])
        return out


@dataclass(frozen=True)
class Experiment:
    """A registered experiment: its name, a one-line description, options and entry point.

    ``run`` is called as ``run(seed=int, out=Path, **{option.name: value})`` and returns an
    :class:`ExperimentResult`. ``default_seed`` is the seed used when none is given.
    ``check`` validates a combination of options (``{name: value}``), raising ExperimentError.
    """

    name: str
    description: str
    run: Callable[..., ExperimentResult]
    options: tuple[Option, ...] = ()
    default_seed: int = 0
    check: Callable[[Mapping[str, Any]], None] | None = None

    def validate(self, seed: Any, values: Mapping[str, Any]) -> None:
        """Every option by type and range, the seed, then the combination: ExperimentError naming the flag."""
        check_seed(seed)
        for option in self.options:
            option.validate(values[option.name])
        if self.check is not None:
            self.check(values)
