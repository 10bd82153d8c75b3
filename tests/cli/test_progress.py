"""Long commands show a status line on a terminal and stay quiet otherwise."""

from __future__ import annotations

import io
import re
import time

from petri_imitation.cli.common import busy
from petri_imitation.cli.main import main
from petri_imitation.experiments.base import progress_to, report_progress


def test_status_line_on_a_terminal_with_counts():
    stream = io.StringIO()
    with busy("experiment x", after_s=0.0, every_s=0.01, stream=stream, tty=True) as update, progress_to(update):
        report_progress(3, 10)
        time.sleep(0.1)
    text = stream.getvalue()
    assert "\rexperiment x: 3/10 (0 s)" in text.replace("\x1b[K", "")
    assert text.endswith("\r\x1b[K")  # the line is cleared at the end


def test_nothing_before_the_first_second_and_nothing_off_a_terminal():
    quick = io.StringIO()
    with busy("search", after_s=5.0, stream=quick, tty=True):
        pass
    assert quick.getvalue() == ""
    piped = io.StringIO()
    with busy("search", after_s=0.0, every_s=0.01, stream=piped, tty=False) as update:
        update(1, 2)
        time.sleep(0.05)
    assert piped.getvalue() == ""
    report_progress(1, 2)  # no command line listening: a no-op


def test_a_command_off_a_terminal_prints_no_status(tmp_path, capsys):
    from petri_imitation import pnml
    from petri_imitation.petrinet import thesis_example_net

    net = tmp_path / "thesis.pnml"
    pnml.dump(thesis_example_net(), net)
    assert main(["search", str(net), "--goal", "p5=1"]) == 0
    assert "\r" not in capsys.readouterr().err


def test_the_recovery_sweep_reports_its_episodes(tmp_path):
    from petri_imitation import experiments

    seen: list[tuple[int, int]] = []
    with progress_to(lambda done, total: seen.append((done, total))):
        experiments.run("recovery", out=tmp_path, trials=6, world="symbolic")
    assert seen[-1] == (6, 6) and len(seen) == 6


def _counters(path) -> None:
    """Three unbounded counters: a goal 10**6 tokens away is never reached breadth-first, nor refuted."""
    from petri_imitation import pnml
    from petri_imitation.petrinet import PetriNet

    net = PetriNet("counters")
    for i in range(3):
        net.add_place(f"c{i}", 0)
        net.add_transition(f"inc{i}")
        net.add_arc(f"inc{i}", f"c{i}")
    pnml.dump(net, path)


def _stderr_of(argv: list[str], *, terminal: bool) -> str:
    """Run the CLI in a child whose stderr is a pseudo-terminal (or a pipe); what it wrote there."""
    import os
    import pty
    import subprocess
    import sys
    from pathlib import Path

    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2])}
    if not terminal:
        done = subprocess.run([sys.executable, "-m", "petri_imitation", *argv], capture_output=True, text=True,
                              env=env, timeout=120)
        assert done.returncode == 0, done.stderr
        return done.stderr
    leader, follower = pty.openpty()
    child = subprocess.Popen([sys.executable, "-m", "petri_imitation", *argv], stdout=subprocess.DEVNULL,
                             stderr=follower, env=env)
    os.close(follower)
    chunks = []
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:  # the child closed the terminal (EIO on Linux)
            break
        if not chunk:
            break
        chunks.append(chunk)
    os.close(leader)
    assert child.wait(timeout=120) == 0
    return b"".join(chunks).decode()


def test_search_shows_its_status_line_on_a_real_terminal_and_clears_it(tmp_path):
    net = tmp_path / "counters.pnml"
    _counters(net)
    # stopped by its 2 s limit (not the default 1 M markings, which a quiet machine reaches within 1.2 s):
    # the line is drawn at 1 s and redrawn at 1.5 s of the same clock
    argv = ["search", str(net), "--goal", "c0=1000000", "--max-seconds", "2", "--max-states", "100000000"]
    seen = _stderr_of(argv, terminal=True)
    lines = [part for part in seen.split("\r\x1b[K") if part]
    assert len(lines) >= 2  # shown past a second, then redrawn every half second
    assert all(re.fullmatch(r"search counters: \(\d+ s\)", line) for line in lines), lines
    assert seen.endswith("\r\x1b[K")  # cleared before the answer is printed
    assert _stderr_of(argv, terminal=False) == ""  # a pipe gets nothing
