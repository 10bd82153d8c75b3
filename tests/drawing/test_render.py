"""Files: both engines, formats from suffixes, fallback without Graphviz, atomic writes, limits."""

from __future__ import annotations

import importlib
import os
import shutil
import stat
import warnings

import pytest

from petri_imitation.analysis import reachability_graph
from petri_imitation.drawing import (
    DrawingError,
    GraphvizMissingWarning,
    render_net,
    render_reachability,
    to_dot,
)
from petri_imitation.petrinet import thesis_example_net

from .helpers import PNG_SIGNATURE, counter_net, png_size, svg_texts, task_net

render_module = importlib.import_module("petri_imitation.drawing.render")

DOT = shutil.which("dot")
needs_dot = pytest.mark.skipif(DOT is None, reason="Graphviz dot is not installed")

NET_LABELS = ("p1", "p2", "p3", "p4", "p5", "t1", "t2", "t3")
GRAPH_LABELS = ("(1, 1, 0, 0, 0)", "(0, 1, 1, 0, 0)", "(1, 0, 0, 1, 0)", "(0, 0, 1, 1, 0)", "(0, 0, 0, 0, 1)")


@pytest.fixture
def no_dot(monkeypatch):
    """Pretend Graphviz is not installed."""
    real = shutil.which
    monkeypatch.setattr(shutil, "which", lambda name, *a, **k: None if name == "dot" else real(name, *a, **k))


def only_files(folder):
    return sorted(p.name for p in folder.iterdir())


def test_builtin_svg_has_every_label_and_dot_beside(tmp_path):
    result = render_net(thesis_example_net(), tmp_path / "net.svg", engine="builtin")
    assert result.engine == "builtin" and result.format == "svg" and result.n_nodes == 8
    texts = svg_texts(result.path.read_bytes())
    for label in NET_LABELS:
        assert label in texts
    assert result.dot_path == tmp_path / "net.dot"
    assert result.dot_path.read_text() == to_dot(thesis_example_net())
    assert only_files(tmp_path) == ["net.dot", "net.svg"]


def test_builtin_png_signature_and_size(tmp_path):
    result = render_net(task_net(), tmp_path / "net.png", engine="builtin")
    data = result.path.read_bytes()
    assert data.startswith(PNG_SIGNATURE)
    width, height = png_size(data)
    assert 300 <= width <= 4000 and 150 <= height <= 4000


def test_builtin_output_is_deterministic(tmp_path):
    a = render_reachability(thesis_example_net(), tmp_path / "a.svg", engine="builtin").path.read_bytes()
    b = render_reachability(thesis_example_net(), tmp_path / "b.svg", engine="builtin").path.read_bytes()
    assert a == b
    a = render_net(task_net(), tmp_path / "a.png", engine="builtin").path.read_bytes()
    b = render_net(task_net(), tmp_path / "b.png", engine="builtin").path.read_bytes()
    assert a == b


@needs_dot
def test_graphviz_svg_and_png(tmp_path):
    result = render_net(thesis_example_net(), tmp_path / "net.svg")
    assert result.engine == "dot" and result.dot_path is None and not result.graphviz_missing
    texts = svg_texts(result.path.read_bytes())
    for label in NET_LABELS:
        assert label in texts
    png = render_reachability(thesis_example_net(), tmp_path / "graph.png", engine="dot").path.read_bytes()
    width, height = png_size(png)
    assert 200 <= width <= 4000 and 200 <= height <= 4000
    assert only_files(tmp_path) == ["graph.png", "net.svg"]


@needs_dot
def test_graphviz_graph_and_tree_labels(tmp_path):
    graph = render_reachability(thesis_example_net(), tmp_path / "g.svg", engine="dot")
    texts = svg_texts(graph.path.read_bytes())
    for label in GRAPH_LABELS:
        assert label in texts
    assert "dead" in texts
    tree = render_reachability(thesis_example_net(), tmp_path / "t.svg", tree=True, engine="dot")
    texts = svg_texts(tree.path.read_bytes())
    assert tree.n_nodes == 6 and texts.count("(0, 0, 1, 1, 0)") == 2
    assert "terminal" in texts and "repeated" in texts


def test_auto_without_dot_falls_back_and_warns(tmp_path, no_dot):
    with pytest.warns(GraphvizMissingWarning, match="apt-get install graphviz"):
        result = render_reachability(thesis_example_net(), tmp_path / "g.svg")
    assert result.engine == "builtin" and result.graphviz_missing
    texts = svg_texts(result.path.read_bytes())
    for label in GRAPH_LABELS:
        assert label in texts
    assert (tmp_path / "g.dot").read_text() == to_dot(reachability_graph(thesis_example_net()))


def test_forced_dot_without_dot_is_a_clear_error(tmp_path, no_dot):
    with pytest.raises(DrawingError, match="Graphviz 'dot' not found.*brew install graphviz"):
        render_net(thesis_example_net(), tmp_path / "net.svg", engine="dot")
    assert only_files(tmp_path) == []


def test_dot_text_never_needs_graphviz(tmp_path, no_dot):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = render_net(thesis_example_net(), tmp_path / "net.dot", engine="auto")
    assert result.engine == "none" and result.path.read_text() == to_dot(thesis_example_net())


def test_unknown_suffix_and_engine(tmp_path):
    with pytest.raises(DrawingError, match=r"\.svg, \.png or \.dot"):
        render_net(thesis_example_net(), tmp_path / "net.pdf")
    with pytest.raises(DrawingError, match="unknown engine"):
        render_net(thesis_example_net(), tmp_path / "net.svg", engine="neato")  # type: ignore[arg-type]
    with pytest.raises(DrawingError, match="does not exist"):
        render_net(thesis_example_net(), tmp_path / "missing" / "net.svg")
    (tmp_path / "a_file").write_text("x")
    with pytest.raises(DrawingError, match=r"folder .*a_file is a file, not a folder"):
        render_net(thesis_example_net(), tmp_path / "a_file" / "net.svg")


def test_atomic_overwrite_leaves_no_temp_files(tmp_path):
    target = tmp_path / "net.svg"
    target.write_text("old")
    render_net(thesis_example_net(), target, engine="builtin", write_dot=False)
    assert target.read_text().startswith("<?xml")
    assert only_files(tmp_path) == ["net.svg"]
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o644


def test_failed_write_keeps_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "net.svg"
    target.write_text("old")

    def broken(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(render_module.os, "replace", broken)
    with pytest.raises(OSError, match="disk full"):
        render_net(thesis_example_net(), target, engine="builtin")
    assert target.read_text() == "old"
    assert only_files(tmp_path) == ["net.svg"]


def _fake_dot(tmp_path, body: str):
    script = tmp_path / "bin" / "dot"
    script.parent.mkdir()
    script.write_text("#!/bin/sh\n" + body + "\n")
    script.chmod(0o755)
    return str(script)


def test_graphviz_failure_and_timeout_are_drawing_errors(tmp_path, monkeypatch):
    fake = _fake_dot(tmp_path, 'cat > /dev/null; echo "syntax error in line 1" >&2; exit 3')
    monkeypatch.setattr(render_module, "find_dot", lambda: fake)
    with pytest.raises(DrawingError, match="exit 3.*syntax error"):
        render_net(thesis_example_net(), tmp_path / "a.svg")
    slow = tmp_path / "slow"
    slow.mkdir()
    fake = _fake_dot(slow, "exec sleep 5")
    monkeypatch.setattr(render_module, "find_dot", lambda: fake)
    with pytest.raises(DrawingError, match="did not finish within 0.3 s"):
        render_net(thesis_example_net(), tmp_path / "b.svg", timeout_s=0.3)
    assert not (tmp_path / "a.svg").exists() and not (tmp_path / "b.svg").exists()


def test_too_big_state_space_is_refused_with_hint(tmp_path):
    with pytest.raises(DrawingError, match="--max-nodes.*--max-states"):
        render_reachability(counter_net(), tmp_path / "g.svg", max_nodes=30, engine="builtin")
    with pytest.raises(DrawingError, match="--max-nodes"):
        render_reachability(counter_net(), tmp_path / "t.svg", tree=True, max_nodes=30, engine="builtin")
    assert only_files(tmp_path) == []


def test_max_states_draws_a_partial_graph_with_caption(tmp_path):
    result = render_reachability(counter_net(), tmp_path / "g.svg", max_states=6, max_nodes=30, engine="builtin")
    assert not result.complete and result.n_nodes == 6
    texts = svg_texts(result.path.read_bytes())
    assert any(t.startswith("INCOMPLETE") for t in texts)
    assert "not expanded" in texts
    result = render_reachability(counter_net(), tmp_path / "t.svg", tree=True, max_states=6, engine="builtin")
    assert not result.complete
    assert "unexplored" in svg_texts(result.path.read_bytes())


def test_tree_from_a_graph_and_named(tmp_path):
    graph = reachability_graph(thesis_example_net())
    result = render_reachability(graph, tmp_path / "t.svg", tree=True, named=True, engine="builtin")
    texts = svg_texts(result.path.read_bytes())
    assert "{p1: 1, p2: 1}" in texts and "(1, 1, 0, 0, 0)" not in texts
    assert texts.count("{p3: 1, p4: 1}") == 2  # the repeated node and its first occurrence
    with pytest.raises(DrawingError, match="PetriNet"):
        render_net(graph, tmp_path / "x.svg")  # type: ignore[arg-type]
