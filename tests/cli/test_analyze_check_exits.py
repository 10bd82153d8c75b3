"""``analyze`` and ``check``: one exit status per verdict, the same incomplete answer on both engines,
"nothing to check" said as such, and no status line when piped."""

from __future__ import annotations

import json
import re

import pytest

from petri_imitation.analysis.properties import analysis_report
from petri_imitation.cli.check import EXIT_INCOMPLETE
from petri_imitation.cli.main import main
from petri_imitation.petrinet import thesis_example_net
from petri_imitation.pnml import dump
from tests.nets import build_net, token_ring


@pytest.fixture
def thesis(tmp_path):
    path = str(tmp_path / "thesis.pnml")
    dump(thesis_example_net(), path)
    return path


@pytest.mark.parametrize("engine", ["explicit", "symbolic", "auto"])
def test_a_limit_gives_exit_3_on_both_commands(thesis, capsys, engine):
    assert main(["analyze", thesis, "--max-states", "2", "--engine", "explicit", "--json"]) == EXIT_INCOMPLETE
    assert json.loads(capsys.readouterr().out)["complete"] is False
    assert main(["check", thesis, "--formula", "EG p1 + p2 >= 0", "--max-states", "2", "--engine", "explicit",
                 "--json"]) == EXIT_INCOMPLETE
    data = json.loads(capsys.readouterr().out)
    assert data["results"]["formula"] is None and data["stop_reasons"]["formula"] == "max_states"
    # the same verdicts complete: exit 0 on both, whichever engine answers
    assert main(["analyze", thesis, "--engine", engine, "--json"]) == 0
    assert main(["check", thesis, "--formula", "EG p1 + p2 >= 0", "--engine", engine]) == 0


def test_symbolic_time_limit_is_incomplete_alike(tmp_path, capsys):
    path = str(tmp_path / "ring.pnml")
    dump(token_ring(400), path)
    assert main(["analyze", path, "--engine", "symbolic", "--max-seconds", "0", "--json"]) == EXIT_INCOMPLETE
    report = json.loads(capsys.readouterr().out)
    assert report["engine"] == "symbolic" and report["stop_reason"] == "max_seconds" and report["states"] is None
    assert main(["check", path, "--formula", "AG p0 + p1 <= 1", "--engine", "symbolic", "--max-seconds", "0",
                 "--json"]) == EXIT_INCOMPLETE
    data = json.loads(capsys.readouterr().out)
    assert data["engine"] == "symbolic" and data["stop_reasons"]["formula"] == "max_seconds"


def test_memory_limit_gives_the_same_incomplete_report_on_both_engines(monkeypatch):
    """The symbolic engine past its byte limit and the explicit engine's MemoryError: the same keys unknown."""
    net = token_ring(64)
    symbolic = analysis_report(net, engine="symbolic", max_bytes=1)
    import petri_imitation.analysis.properties as properties

    def out_of_memory(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(properties, "reachability_graph", out_of_memory)
    explicit = analysis_report(net, engine="explicit")
    assert symbolic["stop_reason"] == explicit["stop_reason"] == "max_memory"
    assert symbolic["complete"] is explicit["complete"] is False
    unknown = {k for k, v in explicit.items() if v is None}
    assert {"states", "deadlock_reachable", "live", "safe"} <= unknown
    assert all(symbolic[k] is None for k in unknown if k in symbolic)


def test_nothing_to_check_is_said_plainly_and_is_no_unknown(thesis, capsys):
    assert main(["check", thesis, "--task-checks"]) == 0  # the thesis net names no goal and no block
    text = capsys.readouterr().out
    assert "nothing to check (the net names no goal" in text
    assert "unknown" not in text and "not fully explored" not in text
    assert main(["check", thesis, "--task-checks", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["nothing_to_check"] and set(data["nothing_to_check"]) <= set(data["results"])
    assert data["stop_reasons"] == {}


def test_analyze_writes_no_status_line_when_piped(thesis, capsys):
    assert main(["analyze", thesis]) == 0
    err = capsys.readouterr().err
    assert "\r" not in err and "analyze" not in err


def test_bounded_net_past_memory_counted_by_the_binary_encoding(tmp_path, capsys):
    """24 places of 2 tokens: 3**24 markings, past any memory limit explicitly; exact on the binary encoding."""
    net = build_net([p for i in range(24) for p in ((f"a{i}", 2), (f"b{i}", 0))], [f"t{i}" for i in range(24)],
                    [a for i in range(24) for a in ((f"a{i}", f"t{i}"), (f"t{i}", f"b{i}"))])
    path = str(tmp_path / "wide.pnml")
    dump(net, path)
    assert main(["analyze", path, "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["engine"] == "symbolic" and report["states"] == 3**24
    assert report["max_tokens_in_place"] == 2 and report["safe"] is False and report["deadlock_reachable"] is True


def test_analyze_shows_a_status_line_on_a_terminal(thesis, monkeypatch, capsys):
    """Past a second on a terminal, ``analyze`` rewrites one status line on stderr, then clears it."""
    import io
    import sys
    import time

    import petri_imitation.analysis.properties as properties

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    real = properties.analysis_report

    def slow(*args, **kwargs):
        time.sleep(1.6)
        return real(*args, **kwargs)

    monkeypatch.setattr(properties, "analysis_report", slow)
    terminal = Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert main(["analyze", thesis]) == 0
    shown = terminal.getvalue()
    net_id = thesis_example_net().id
    assert re.search(rf"\r\033\[Kanalyze {net_id}: \(\d+ s\)", shown)  # the status line, with the seconds so far
    assert shown.endswith("\r\033[K")  # cleared before the report
