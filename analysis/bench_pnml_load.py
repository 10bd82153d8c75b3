"""Loading large PNML files: seconds per arc at 10k / 20k / 40k / 80k arcs, against lxml's parse alone.

Two shapes, both written the way the Model Checking Contest writes its files (every node
with a name and a position, every arc with an inscription):

- ``chain``: n/2 places and n/2 transitions in one line, p_i -> t_i -> p_{i+1} (n arcs);
- ``wide``: n/20 places of 20 arcs each, 10 in and 10 out, to and from n/20 transitions.

For each size and shape it times ``petri_imitation.pnml.load`` and, in the same run,
``lxml.etree.parse`` of the same file (the floor: the XML parse alone), median of
``--repeats`` runs, and prints a markdown table (also written to
``analysis/out/bench_pnml_load.{md,json}``). ``--profile SHAPE`` prints cProfile's top
functions for one 40,000-arc load instead.

    python analysis/bench_pnml_load.py                 # the table
    python analysis/bench_pnml_load.py --profile chain # where the time goes
"""

from __future__ import annotations

import argparse
import cProfile
import functools
import gc
import platform
import pstats
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from lxml import etree

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from petri_imitation.files import write_json_atomic, write_text_atomic  # noqa: E402
from petri_imitation.pnml import load  # noqa: E402

HEAD = ('<?xml version="1.0" encoding="UTF-8"?>\n<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml">\n'
        '<net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet"><name><text>bench</text></name>\n'
        '<page id="page">\n')
TAIL = "</page></net></pnml>\n"


def _place(i: int, tokens: int) -> str:
    marking = f"<initialMarking><text>{tokens}</text></initialMarking>" if tokens else ""
    return (f'<place id="p{i}"><name><text>p{i}</text></name>'
            f'<graphics><position x="{i % 1000}" y="{i // 1000}"/></graphics>{marking}</place>\n')


def _transition(i: int) -> str:
    return (f'<transition id="t{i}"><name><text>t{i}</text></name>'
            f'<graphics><position x="{i % 1000}" y="{i // 1000}"/></graphics></transition>\n')


def _arc(k: int, source: str, target: str) -> str:
    return f'<arc id="a{k}" source="{source}" target="{target}"><inscription><text>1</text></inscription></arc>\n'


def chain_pnml(n_arcs: int) -> str:
    """A chain of n_arcs / 2 places and transitions: p_i -> t_i -> p_{i+1} (the last t back to p0)."""
    n = n_arcs // 2
    parts = [HEAD, *(_place(i, 1 if i == 0 else 0) for i in range(n)), *(_transition(i) for i in range(n))]
    for i in range(n):
        parts.append(_arc(2 * i, f"p{i}", f"t{i}"))
        parts.append(_arc(2 * i + 1, f"t{i}", f"p{(i + 1) % n}"))
    parts.append(TAIL)
    return "".join(parts)


def wide_pnml(n_arcs: int, degree: int = 20) -> str:
    """n_arcs / degree places, each with degree / 2 input and degree / 2 output arcs, as many transitions."""
    n = n_arcs // degree
    half = degree // 2
    parts = [HEAD, *(_place(i, 1) for i in range(n)), *(_transition(i) for i in range(n))]
    k = 0
    for i in range(n):
        for j in range(half):
            parts.append(_arc(k, f"p{i}", f"t{(i + j) % n}"))
            parts.append(_arc(k + 1, f"t{(i + half + j) % n}", f"p{i}"))
            k += 2
    parts.append(TAIL)
    return "".join(parts)


SHAPES: dict[str, Callable[[int], str]] = {"chain": chain_pnml, "wide": wide_pnml}


def _median_s(work: Callable[[], object], repeats: int) -> tuple[float, float]:
    """Median wall-clock and median CPU seconds of ``repeats`` calls of ``work``."""
    wall, cpu = [], []
    for _ in range(repeats):
        gc.collect()
        start, start_cpu = time.perf_counter(), time.process_time()
        work()
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return statistics.median(wall), statistics.median(cpu)


def measure(sizes: list[int], repeats: int, folder: Path) -> list[dict[str, Any]]:
    """One row per (shape, size): load and lxml-parse medians, seconds, and microseconds per arc."""
    rows: list[dict[str, Any]] = []
    for shape, make in SHAPES.items():
        for n_arcs in sizes:
            path = folder / f"{shape}-{n_arcs}.pnml"
            path.write_text(make(n_arcs), encoding="utf-8")
            net = load(path)
            assert len(net.arcs) == n_arcs, (shape, n_arcs, len(net.arcs))
            parse_s, parse_cpu = _median_s(functools.partial(etree.parse, str(path)), repeats)
            load_s, load_cpu = _median_s(functools.partial(load, path), repeats)
            rows.append({"shape": shape, "arcs": n_arcs, "bytes": path.stat().st_size,
                         "load_s": load_s, "lxml_parse_s": parse_s, "load_cpu_s": load_cpu,
                         "lxml_parse_cpu_s": parse_cpu, "load_us_per_arc": 1e6 * load_s / n_arcs,
                         "ratio_to_parse": load_s / parse_s})
    return rows


def table(rows: list[dict[str, Any]]) -> str:
    lines = ["| shape | arcs | MB | load s | lxml parse s | load / parse | load us per arc "
             "| load CPU s | parse CPU s | load CPU us per arc |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for r in rows:
        lines.append(f"| {r['shape']} | {r['arcs']:,} | {r['bytes'] / 1e6:.1f} | {r['load_s']:.3f} | "
                     f"{r['lxml_parse_s']:.3f} | {r['ratio_to_parse']:.1f} | {r['load_us_per_arc']:.1f} | "
                     f"{r['load_cpu_s']:.3f} | {r['lxml_parse_cpu_s']:.3f} | "
                     f"{1e6 * r['load_cpu_s'] / r['arcs']:.1f} |")
    return "\n".join(lines)


def profile(shape: str, n_arcs: int, folder: Path) -> None:
    path = folder / f"{shape}-{n_arcs}.pnml"
    path.write_text(SHAPES[shape](n_arcs), encoding="utf-8")
    profiler = cProfile.Profile()
    profiler.enable()
    load(path)
    profiler.disable()
    pstats.Stats(profiler).sort_stats("cumulative").print_stats(30)
    pstats.Stats(profiler).sort_stats("tottime").print_stats(25)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10_000, 20_000, 40_000, 80_000])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--profile", choices=sorted(SHAPES))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        if args.profile:
            profile(args.profile, 40_000, Path(tmp))
            return
        rows = measure(args.sizes, args.repeats, Path(tmp))
    text = table(rows)
    machine = f"{platform.processor() or platform.machine()}, Python {platform.python_version()}"
    print(text)
    print(f"\nmedian of {args.repeats}, wall-clock and CPU (process) seconds; {machine}")
    out = Path(__file__).parent / "out"
    write_text_atomic(out / "bench_pnml_load.md", text + f"\n\nmedian of {args.repeats}; {machine}\n")
    write_json_atomic(out / "bench_pnml_load.json", rows)


if __name__ == "__main__":
    main()
