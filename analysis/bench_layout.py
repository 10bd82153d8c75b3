"""Benchmark: the built-in layered layout against Graphviz dot, on nets and reachability graphs.

Usage::

    python analysis/bench_layout.py [--repeat 3] [--timeout 60]

For each figure (the thesis net, the learned 3-block net, MCC nets and their reachability
graphs from ``../shared/models/mcc``, or ``$PETRI_IMITATION_SHARED/models/mcc``), times the
built-in layout written as SVG in this process (CPU seconds) and ``dot -Tsvg`` on the same
figure's DOT text in a child process (its CPU seconds, from ``resource``), median of
``--repeat`` runs each; a dot run past ``--timeout`` seconds is reported as such and not
repeated. Also reports the built-in layout's layers and dummy nodes. Prints a markdown table.
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

from petri_imitation.analysis import reachability_graph
from petri_imitation.drawing import layout as layout_module
from petri_imitation.drawing.dot import figure_to_dot
from petri_imitation.drawing.model import graph_figure, net_figure
from petri_imitation.drawing.svg import scene_to_svg
from petri_imitation.petrinet import thesis_example_net
from petri_imitation.pnml import load

NETS = ("Philosophers-PT-000005", "HouseConstruction-PT-00002", "SharedMemory-PT-000005")


def _figures(shared: Path) -> list[tuple[str, object]]:
    figures: list[tuple[str, object]] = [("thesis net", net_figure(thesis_example_net()))]
    three = Path(__file__).resolve().parents[1] / "pnml_models" / "three_blocks.pnml"
    figures.append(("three_blocks net", net_figure(load(three))))
    for name in NETS:
        path = shared / "models" / "mcc" / name / "model.pnml"
        if not path.exists():
            continue
        net = load(path)
        figures.append((f"{name} net", net_figure(net, max_nodes=None)))
        figures.append((f"{name} reachability graph", graph_figure(reachability_graph(net), max_nodes=None)))
    return figures


def _builtin(figure: object) -> tuple[float, int, int]:
    """(CPU seconds, layers, dummy nodes) of one built-in layout and its SVG."""
    seen: dict[str, int] = {}
    order = layout_module._order

    def spy(levels, up, down, sweeps=12):  # noqa: ANN001, ANN202 - records the layered graph's size
        seen.update(layers=len(levels), nodes=sum(map(len, levels)))
        return order(levels, up, down, sweeps)

    layout_module._order = spy
    try:
        start = time.process_time()
        scene_to_svg(layout_module.layout_figure(figure))  # type: ignore[arg-type]
        seconds = time.process_time() - start
    finally:
        layout_module._order = order
    real = len(figure.nodes)  # type: ignore[attr-defined]
    return seconds, seen.get("layers", 0), seen.get("nodes", real) - real


def _dot(executable: str, text: str, timeout: float) -> float | None:
    """CPU seconds of ``dot -Tsvg`` on ``text``, None past ``timeout`` (wall)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    try:
        subprocess.run([executable, "-Tsvg"], input=text.encode(), capture_output=True, timeout=timeout, check=True)
    except subprocess.TimeoutExpired:
        return None
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds a dot run may take (wall)")
    args = parser.parse_args(argv)
    env = os.environ.get("PETRI_IMITATION_SHARED")
    shared = Path(env) if env else Path(__file__).resolve().parents[1].parent / "shared"
    dot = shutil.which("dot")
    print(f"load average {os.getloadavg()[0]:.2f}; dot: {dot or 'not installed'}", file=sys.stderr)
    print("| figure | nodes | layers | dummy nodes | built-in CPU s | dot CPU s | dot / built-in |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for name, figure in _figures(shared):
        runs = [_builtin(figure) for _ in range(args.repeat)]
        ours = statistics.median(r[0] for r in runs)
        _, layers, dummies = runs[0]
        theirs: float | None = None
        if dot:
            text = figure_to_dot(figure)  # type: ignore[arg-type]
            times = []
            for _ in range(args.repeat):
                t = _dot(dot, text, args.timeout)
                if t is None:
                    break
                times.append(t)
            theirs = statistics.median(times) if len(times) == args.repeat else None
        cell = "-" if not dot else (f"timeout ({args.timeout:g} s)" if theirs is None else f"{theirs:.3f}")
        ratio = f"{theirs / ours:.1f}x" if theirs is not None and ours > 0 else "-"
        n = len(figure.nodes)  # type: ignore[attr-defined]
        print(f"| {name} | {n:,} | {layers} | {dummies:,} | {ours:.3f} | {cell} | {ratio} |", flush=True)
    print(f"load average {os.getloadavg()[0]:.2f}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
