"""Loading MuJoCo with a headless OpenGL, and the reason when none can be had.

MuJoCo picks its GL platform from ``MUJOCO_GL`` when it is first imported. :func:`load_mujoco`
sets it, unless the caller did, to the first of :data:`BACKENDS` that creates an offscreen
context here (EGL, e.g. Mesa's ``libEGL_mesa``; then OSMesa, Debian's ``libosmesa6``).
"""

from __future__ import annotations

import os
import subprocess
import sys
from types import ModuleType

__all__ = ["BACKENDS", "GLUnavailable", "gl_backend", "load_mujoco"]

BACKENDS = ("egl", "osmesa")
_PROBE = ("import mujoco; m = mujoco.MjModel.from_xml_string('<mujoco/>'); "
          "r = mujoco.Renderer(m, 8, 8); r.render(); r.close()")
_chosen: str | None = None


class GLUnavailable(RuntimeError):
    """MuJoCo or an offscreen OpenGL cannot be had on this machine (the message says why)."""


def _works(backend: str) -> bool:
    env = {**os.environ, "MUJOCO_GL": backend, "PYOPENGL_PLATFORM": backend}
    try:
        done = subprocess.run([sys.executable, "-c", _PROBE], env=env, capture_output=True, timeout=60, check=False)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return done.returncode == 0


def gl_backend() -> str:
    """The GL backend MuJoCo renders with here: ``$MUJOCO_GL`` when set, else the first of :data:`BACKENDS`
    that works (probed once, in a child process); :class:`GLUnavailable` when none does."""
    global _chosen
    if _chosen is not None:
        return _chosen
    try:
        import importlib.util

        if importlib.util.find_spec("mujoco") is None:
            raise GLUnavailable("mujoco is not installed (pip install -e \".[mujoco]\")")
    except ValueError:
        pass
    wanted = os.environ.get("MUJOCO_GL")
    for backend in ([wanted] if wanted else list(BACKENDS)):
        if _works(backend):
            _chosen = backend
            return backend
    tried = wanted or ", ".join(BACKENDS)
    raise GLUnavailable(f"no offscreen OpenGL for MuJoCo here (tried MUJOCO_GL={tried}); install Mesa's EGL "
                        "(libegl1 libegl-mesa0) or OSMesa (libosmesa6)")


def load_mujoco() -> ModuleType:
    """The ``mujoco`` module, imported with a working headless GL (see :func:`gl_backend`)."""
    if "mujoco" not in sys.modules:
        backend = gl_backend()
        os.environ.setdefault("MUJOCO_GL", backend)
        os.environ.setdefault("PYOPENGL_PLATFORM", backend)
    import mujoco

    return mujoco
