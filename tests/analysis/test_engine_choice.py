"""``analyze --engine auto|explicit|symbolic``: the same figures, the engine and its reason in the JSON."""

from __future__ import annotations

import json

import pytest

from petri_imitation.analysis.properties import analysis_report
from petri_imitation.cli.main import main
from petri_imitation.petrinet import PetriNet, thesis_example_net
from petri_imitation.pnml import dump
from tests.nets import parallel_buffers

FIGURES = ("states", "edges", "deadlock_reachable", "safe", "quasi_live", "max_tokens_in_place",
           "max_tokens_in_marking", "stable_marking", "dead_transitions", "deadlock_witness")


def _run(capsys, *argv: str, code: int = 0) -> dict:
    assert main([*argv, "--json"]) == code
    return json.loads(capsys.readouterr().out)


def test_engines_agree_on_the_thesis_net():
    net = thesis_example_net()
    explicit = analysis_report(net, engine="explicit")
    symbolic = analysis_report(net, engine="symbolic")
    assert explicit["engine"] == "explicit" and symbolic["engine"] == "symbolic"
    assert {k: symbolic[k] for k in FIGURES} == {k: explicit[k] for k in FIGURES}
    assert symbolic["live"] == explicit["live"] and symbolic["reversible"] == explicit["reversible"]


def test_cli_states_exact_past_doubles(tmp_path, capsys):
    path = str(tmp_path / "ring.pnml")
    dump(parallel_buffers(60), path)
    report = _run(capsys, "analyze", path, "--engine", "symbolic")
    assert report["states"] == 2**60 and isinstance(report["states"], int)
    assert report["deadlock_reachable"] is False and report["safe"] is True
    assert report["engine"] == "symbolic" and "symbolic" in report["engine_reason"]
    auto = _run(capsys, "analyze", path)  # 2**60 markings: the explicit trial cannot finish
    assert auto["engine"] == "symbolic" and auto["states"] == 2**60
    assert "trial" in auto["engine_reason"]


def test_auto_keeps_small_nets_explicit(tmp_path, capsys):
    path = str(tmp_path / "ring.pnml")
    dump(parallel_buffers(4), path)
    report = _run(capsys, "analyze", path)
    assert report["engine"] == "explicit" and "trial" in report["engine_reason"]
    assert report["states"] == 16


def test_unsafe_net_falls_back_with_a_reason(tmp_path, capsys):
    net = PetriNet("pump")
    net.add_place("p", tokens=1)
    net.add_place("q")
    net.add_transition("t")
    net.add_arc("p", "t")
    net.add_arc("t", "p")
    net.add_arc("t", "q")
    path = str(tmp_path / "pump.pnml")
    dump(net, path)
    report = _run(capsys, "analyze", path, "--engine", "symbolic")
    assert report["engine"] == "explicit"
    assert "not safe" in report["engine_reason"] and "q" in report["engine_reason"]
    assert report["bounded"] is False


@pytest.mark.parametrize("engine", ["explicit", "symbolic"])
def test_time_limit_gives_the_same_incomplete_shape(tmp_path, capsys, engine):
    path = str(tmp_path / "ring.pnml")
    dump(parallel_buffers(400), path)
    report = _run(capsys, "analyze", path, "--engine", engine, "--max-seconds", "0", code=3)  # a limit: exit 3
    assert report["complete"] is False and report["stop_reason"] == "max_seconds"
    assert report["states"] is None and report["deadlock_reachable"] is None
    assert report["engine"] == engine


def test_unknown_engine_is_refused(tmp_path, capsys):
    path = str(tmp_path / "t.pnml")
    dump(thesis_example_net(), path)
    with pytest.raises(SystemExit):
        main(["analyze", path, "--engine", "magic"])
    with pytest.raises(ValueError, match="engine must be one of"):
        analysis_report(thesis_example_net(), engine="magic")


def test_a_trial_cut_by_its_time_says_how_many_markings_it_found(monkeypatch):
    import re

    from petri_imitation.analysis import engines

    monkeypatch.setattr(engines, "TRIAL_EXPLICIT_SECONDS", 1e-6)  # the trial stops at once, far below its cap
    report = analysis_report(parallel_buffers(60), engine="auto", max_seconds=30)
    found = re.search(r"depth (\d+) only, with ([\d,]+) markings", report["engine_reason"])
    assert found, report["engine_reason"]
    assert 0 < int(found.group(2).replace(",", "")) < engines.TRIAL_STATES
