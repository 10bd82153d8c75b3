"""CLI helpers: progress bars only on a terminal."""

from __future__ import annotations

import io

from petri_imitation.cli import common


def test_progress_is_silent_off_a_terminal(monkeypatch):
    stream = io.StringIO()
    monkeypatch.setattr(common.sys, "stderr", stream)
    assert list(common.progress(range(5), total=5, desc="x")) == [0, 1, 2, 3, 4]
    assert stream.getvalue() == ""


def test_progress_draws_a_bar_on_a_terminal(monkeypatch):
    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    stream = Terminal()
    monkeypatch.setattr(common.sys, "stderr", stream)
    assert list(common.progress(range(3), total=3, desc="formulas")) == [0, 1, 2]
    assert "formulas" in stream.getvalue()


def test_python_dash_m_runs_the_same_command_line() -> None:
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "petri_imitation", "--version"], capture_output=True, text=True,
                          timeout=120, check=False)
    assert done.returncode == 0 and done.stdout.startswith("petri-imitation "), done.stderr
