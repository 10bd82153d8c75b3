"""Long commands show a status line on a terminal and stay quiet otherwise."""

from __future__ import annotations

import io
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
