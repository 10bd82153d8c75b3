"""The 3D world's tests skip cleanly, with the reason, when mujoco, an offscreen GL or the NAO URDF is missing."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def gl() -> str:
    """The GL backend MuJoCo renders with; the test is skipped when none can be had."""
    if importlib.util.find_spec("mujoco") is None:
        pytest.skip("mujoco is not installed (pip install -e \".[mujoco]\")")
    from petri_imitation.embodiment.mujoco.gl import GLUnavailable, gl_backend

    try:
        return gl_backend()
    except GLUnavailable as exc:
        pytest.skip(str(exc))


@pytest.fixture(scope="session")
def nao_urdf(shared_dir: Path) -> Path:
    """The NAO V5 URDF under ../shared (skipped when absent)."""
    path = shared_dir / "data" / "nao" / "naoV50_nao.urdf"
    if not path.is_file():
        pytest.skip(f"{path} is absent")
    return path
