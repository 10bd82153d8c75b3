"""Packaging: the check tools are pinned exactly, the runtime dependencies are ranges, Dask is an extra."""

from __future__ import annotations

import re
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
CHECK_TOOLS = ("ruff", "mypy", "scipy-stubs", "optype", "types-tqdm", "lxml-stubs")


def _split(requirement: str) -> tuple[str, str]:
    name = re.match(r"[A-Za-z0-9_.\-]+", requirement)
    assert name is not None, requirement
    return name.group(0).lower(), requirement[name.end():].strip()


def test_check_tools_are_pinned_exactly():
    pins = dict(_split(r) for r in PROJECT["optional-dependencies"]["test"])
    for tool in CHECK_TOOLS:
        assert re.fullmatch(r"==[0-9][0-9A-Za-z.]*", pins.get(tool, "")), f"{tool}: {pins.get(tool)!r}"


def test_installed_check_tools_match_their_pins():
    pins = dict(_split(r) for r in PROJECT["optional-dependencies"]["test"])
    for tool in CHECK_TOOLS:
        try:
            installed = metadata.version(tool)
        except metadata.PackageNotFoundError:
            pytest.skip(f"{tool} is not installed")
        assert pins[tool] == f"=={installed}", f"{tool} {installed} installed, pinned {pins[tool]}"


def test_runtime_dependencies_are_ranges_and_dask_is_an_extra():
    runtime = dict(_split(r) for r in PROJECT["dependencies"])
    assert all(spec.startswith(">=") for spec in runtime.values()), runtime
    assert "distributed" not in runtime and "dask" not in runtime
    assert {_split(r)[0] for r in PROJECT["optional-dependencies"]["dask"]} == {"dask", "distributed"}


def test_sweep_without_distributed_says_how_to_install_it(monkeypatch):
    from petri_imitation.experiments._recovery_sweep import _mapper
    from petri_imitation.recovery import RecoveryError

    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    with pytest.raises(RecoveryError, match=r"pip install 'petri_imitation\[dask\]'"):
        _mapper(1, "tcp://127.0.0.1:1")


def test_python_dash_m_runs_the_command_line_of_this_checkout():
    import subprocess

    done = subprocess.run([sys.executable, "-m", "petri_imitation", "--version"], cwd=ROOT, capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("petri-imitation")
