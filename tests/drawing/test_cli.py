"""``petri-imitation render`` and ``reachability``: files written, Graphviz present or not, clean errors."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from petri_imitation import pnml
from petri_imitation.analysis import reachability_graph
from petri_imitation.cli.main import main
from petri_imitation.petrinet import thesis_example_net

from .helpers import PNG_SIGNATURE, counter_net, png_size, svg_texts, task_net

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "pnml_models" / "thesis_example.pnml"
DOT = shutil.which("dot")
needs_dot = pytest.mark.skipif(DOT is None, reason="Graphviz dot is not installed")
MISSING_LINE = ("Graphviz 'dot' not found; used the built-in layout. Install Graphviz "
                "(apt-get install graphviz / brew install graphviz / conda install graphviz) for better layouts.")


@pytest.fixture
def thesis_pnml(tmp_path):
    path = tmp_path / "thesis.pnml"
    pnml.dump(thesis_example_net(), path)
    return path


def run_without_dot(args, cwd):
    """The CLI in a subprocess whose PATH holds no Graphviz."""
    env = {k: v for k, v in os.environ.items() if k != "PATH"}
    env["PATH"] = str(cwd)  # an empty folder: no dot, and nothing else either
    env["PYTHONPATH"] = str(Path(__file__).resolve().parents[2])  # this checkout's package, not an installed one
    return subprocess.run([sys.executable, "-m", "petri_imitation.cli.main", *args],
                          capture_output=True, text=True, env=env, cwd=cwd, timeout=120)


def test_render_without_dot_in_path(tmp_path, thesis_pnml):
    out = tmp_path / "net.svg"
    done = run_without_dot(["render", str(thesis_pnml), "-o", str(out)], tmp_path)
    assert done.returncode == 0, done.stderr
    assert MISSING_LINE in done.stderr
    assert f"wrote {out}" in done.stdout
    texts = svg_texts(out.read_bytes())
    for label in ("p1", "p5", "t3"):
        assert label in texts
    assert sorted(p.name for p in tmp_path.iterdir() if p.suffix != ".pnml") == ["net.svg"]  # only what was asked


def test_render_dot_writes_the_dot_text_and_says_where(tmp_path, thesis_pnml, capsys):
    out = tmp_path / "net.svg"
    assert main(["render", str(thesis_pnml), "-o", str(out), "--engine", "builtin", "--dot"]) == 0
    dot = tmp_path / "net.dot"
    assert f"wrote {dot} (DOT text" in capsys.readouterr().out
    assert dot.read_text().startswith('digraph "thesis table 3.2"')


def test_reachability_png_without_dot_in_path(tmp_path, thesis_pnml):
    out = tmp_path / "tree.png"
    done = run_without_dot(["reachability", str(thesis_pnml), "-o", str(out), "--tree"], tmp_path)
    assert done.returncode == 0, done.stderr
    assert MISSING_LINE in done.stderr
    assert "terminal (0, 0, 0, 0, 1); repeated (0, 0, 1, 1, 0)" in done.stdout
    width, height = png_size(out.read_bytes())
    assert width > 200 and height > 200


@needs_dot
def test_render_with_dot(tmp_path, thesis_pnml, capsys):
    out = tmp_path / "net.png"
    assert main(["render", str(thesis_pnml), "-o", str(out), "--engine", "dot"]) == 0
    assert "Graphviz dot" in capsys.readouterr().out
    assert out.read_bytes().startswith(PNG_SIGNATURE)
    assert not (tmp_path / "net.dot").exists()


def test_render_builtin_engine_and_json(tmp_path, thesis_pnml, capsys):
    out = tmp_path / "net.svg"
    assert main(["render", str(thesis_pnml), "-o", str(out), "--engine", "builtin", "--json"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    assert data["engine"] == "builtin" and data["nodes"] == 8 and data["net"] == "thesis_example"
    assert not data["graphviz_missing"] and captured.err == ""
    assert data["dot"] is None and sorted(p.name for p in tmp_path.iterdir() if p.suffix != ".pnml") == ["net.svg"]
    assert main(["render", str(thesis_pnml), "-o", str(out), "--engine", "builtin", "--json", "--dot"]) == 0
    assert Path(json.loads(capsys.readouterr().out)["dot"]).exists()


def test_reachability_graph_summary_and_picture(tmp_path, thesis_pnml, capsys):
    out = tmp_path / "graph.svg"
    assert main(["reachability", str(thesis_pnml), "-o", str(out), "--engine", "builtin"]) == 0
    text = capsys.readouterr().out
    graph = reachability_graph(thesis_example_net())
    assert f"{graph.n_states} states, {graph.n_edges} edges; initial (1, 1, 0, 0, 0); dead (0, 0, 0, 0, 1)" in text
    texts = svg_texts(out.read_bytes())
    for i in range(graph.n_states):
        assert str(graph.marking(i)) in texts


def test_reachability_named_json(tmp_path, thesis_pnml, capsys):
    out = tmp_path / "graph.dot"
    assert main(["reachability", str(thesis_pnml), "-o", str(out), "--named", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["kind"] == "graph" and data["states"] == 5 and data["dead"] == ["(0, 0, 0, 0, 1)"]
    assert data["engine"] == "none"
    assert "{p1: 1, p2: 1}" in out.read_text()


def test_too_big_is_a_one_line_error_naming_max_nodes(tmp_path, capsys):
    path = tmp_path / "counter.pnml"
    pnml.dump(counter_net(), path)
    assert main(["reachability", str(path), "-o", str(tmp_path / "g.svg"), "--max-nodes", "20"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("petri-imitation reachability: error:") and "--max-nodes" in err
    assert err.count("\n") == 1
    assert main(["reachability", str(path), "-o", str(tmp_path / "g.svg"), "--max-nodes", "20",
                 "--max-states", "8", "--engine", "builtin"]) == 0
    assert "INCOMPLETE" in capsys.readouterr().out
    assert any(t.startswith("INCOMPLETE") for t in svg_texts((tmp_path / "g.svg").read_bytes()))
    big = tmp_path / "task.pnml"
    pnml.dump(task_net(), big)
    assert main(["render", str(big), "-o", str(tmp_path / "n.svg"), "--max-nodes", "3"]) == 1
    assert "--max-nodes" in capsys.readouterr().err


def test_bad_suffix_and_missing_file(tmp_path, thesis_pnml, capsys):
    assert main(["render", str(thesis_pnml), "-o", str(tmp_path / "net.jpg")]) == 1
    assert ".svg, .png or .dot" in capsys.readouterr().err
    assert main(["render", str(tmp_path / "absent.pnml"), "-o", str(tmp_path / "n.svg")]) == 1
    assert "error" in capsys.readouterr().err


@pytest.mark.skipif(not SHIPPED.exists(), reason="pnml_models/thesis_example.pnml not shipped yet")
def test_shipped_thesis_model(tmp_path, capsys):
    out = tmp_path / "tree.dot"
    assert main(["reachability", str(SHIPPED), "-o", str(out), "--tree"]) == 0
    text = out.read_text()
    assert "(1, 1, 0, 0, 0)" in text and "repeated" in text and "terminal" in text
