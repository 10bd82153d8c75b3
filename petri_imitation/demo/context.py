"""What every stage of the demo sees: its parameters, the output folder, what earlier stages left."""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..drawing.render import Engine
from ..world.camera import CAMERA_FAULTS
from ..world.layout import TASKS as CATALOGUE
from .errors import DemoError

__all__ = ["CAMERAS", "DemoContext", "TASKS", "DEFAULT_TASK", "WORLDS"]

#: Tasks the demo knows, by the name ``--task`` takes: the catalogue's (``world.layout.TASKS``), hyphenated.
TASKS = tuple(name.replace("_", "-") for name in CATALOGUE)
DEFAULT_TASK = "three-blocks"
#: Worlds the stages can run in: the 2D pymunk world (default), the symbolic world (the recovery stages
#: only), the 3D MuJoCo world (every world stage, through its 3D camera; the ``[mujoco]`` extra).
WORLDS = ("physics", "symbolic", "mujoco")
#: Ways to break the camera on purpose (``--camera``), to see the robot notice.
CAMERAS = ("normal", *CAMERA_FAULTS)

Advance = Callable[..., None]


@dataclass
class DemoContext:
    """Parameters of one demo run and the values stages hand on to later stages.

    Parameters
    ----------
    out : path
        The output folder; every file a stage writes goes in it (see :meth:`path`).
    task : str
        One of :data:`TASKS`.
    seed : int
        Seeds every random choice (:attr:`rng`).
    video : bool
        Write the episode's GIF/video (``--no-video`` turns it off).
    engine : {"auto", "dot", "builtin"}
        Drawing engine for nets and graphs.
    world : {"physics", "symbolic", "mujoco"}
        Where the recovery stages run: the pymunk block world seen through the camera, or the
        fast symbolic world of true object states; ``"mujoco"``: every world stage runs in the 3D
        MuJoCo world, seen through its 3D camera.
    camera : {"normal", "frozen", "blank"}
        The robot's camera, or one broken on purpose (the demo then fails at the first stage
        that needs what it sees).
    values : dict
        What stages leave for later ones (e.g. ``values["net"]``).
    """

    out: Path
    task: str = DEFAULT_TASK
    seed: int = 0
    video: bool = True
    engine: Engine = "auto"
    world: str = "physics"
    camera: str = "normal"
    values: dict[str, Any] = field(default_factory=dict)
    _advance: Advance | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self.out = Path(self.out)
        if self.task not in TASKS:
            raise DemoError(f"unknown task {self.task!r}; the demo knows {', '.join(TASKS)}")
        if not isinstance(self.seed, int | np.integer) or self.seed < 0:
            raise DemoError(f"seed must be a non-negative integer, got {self.seed!r}")
        if self.engine not in ("auto", "dot", "builtin"):
            raise DemoError(f"unknown drawing engine {self.engine!r}; use 'auto', 'dot' or 'builtin'")
        if self.world not in WORLDS:
            raise DemoError(f"unknown world {self.world!r}; use {' or '.join(repr(w) for w in WORLDS)}")
        if self.world == "mujoco":
            from ..embodiment.mujoco.gl import GLUnavailable, gl_backend

            try:
                gl_backend()
            except GLUnavailable as exc:
                raise DemoError(f"--world mujoco: {exc}") from None
        if self.camera not in CAMERAS:
            raise DemoError(f"unknown camera {self.camera!r}; use one of {', '.join(CAMERAS)}")
        self.rng = np.random.default_rng(int(self.seed))

    def path(self, name: str) -> Path:
        """``out / name``, its folder created; ``name`` is relative (e.g. ``"figures/net.svg"``)."""
        target = self.out / name
        if Path(name).is_absolute() or ".." in Path(name).parts:
            raise DemoError(f"stage file {name!r} must be a relative path inside the output folder")
        target.parent.mkdir(parents=True, exist_ok=True)
        return target

    def relative(self, path: str | os.PathLike[str]) -> str:
        """``path`` relative to the output folder, with forward slashes."""
        return Path(path).resolve().relative_to(self.out.resolve()).as_posix()

    def require(self, key: str, by: str) -> Any:
        """``values[key]``, or a :class:`DemoError` saying which stage needed it."""
        if key not in self.values:
            raise DemoError(f"stage {by!r} needs {key!r}, which no earlier stage produced")
        return self.values[key]

    def advance(self, done: int, total: int | None = None, message: str = "") -> None:
        """Report progress inside a long stage: ``done`` of ``total`` steps."""
        if self._advance is not None:
            self._advance(done, total, message)

    def attach_progress(self, advance: Advance | None) -> None:
        """Set by the pipeline around each stage."""
        self._advance = advance

    def parameters(self) -> dict[str, Any]:
        """The run's parameters, JSON-ready."""
        return {"task": self.task, "seed": int(self.seed), "video": self.video, "engine": self.engine,
                "world": self.world, "camera": self.camera, "out": str(self.out)}

    @property
    def camera_fault(self) -> str | None:
        """The camera fault to apply (None for a working camera)."""
        return None if self.camera == "normal" else self.camera

    @property
    def definition(self) -> Any:
        """The catalogue's task definition for :attr:`task`."""
        return CATALOGUE[self.task.replace("-", "_")]
