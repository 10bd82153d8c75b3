"""Check the large MCC nets against the oracle, with time per marking against Kanban's.

The test suite leaves them out for time; this script explores each completely and
compares every figure of ``expected.json`` (states, edges, bounds, deadlock, liveness,
safeness, quasi-liveness, stable marking). Each net runs in its own process, twice: the
full graph with the properties, and a markings-only exploration, so that each peak
memory figure (``ru_maxrss`` of that process) is the net's own. Time per marking (wall
and CPU time of the exploration) is given against Kanban-PT-00005's in the same run (the
machine may be shared: compare ratios, not seconds).

    python analysis/check_mcc_large.py [MODEL ...] [--repeat 3] [--analyze]

With ``--analyze`` it times the whole ``petri-imitation analyze NET --json`` command
instead (exploration, structural analyses and properties: the issue's own measurement),
each run in its own process, with that process's CPU time and maximum resident memory.
"""

from __future__ import annotations

import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MCC = Path(os.environ.get("PETRI_IMITATION_SHARED", ROOT.parent / "shared")) / "models" / "mcc"
KEYS = ("states", "edges", "max_tokens_in_place", "max_tokens_in_marking", "deadlock_reachable",
        "live", "safe", "quasi_live", "stable_marking")
DEFAULT = ["Kanban-PT-00005", "HouseConstruction-PT-00005", "LamportFastMutEx-PT-4", "Peterson-PT-3"]


def one(model: str, markings_only: bool) -> dict:
    """Explore one model in this process; its figures, seconds and peak RSS (MB)."""
    from petri_imitation.analysis import reachability_graph
    from petri_imitation.analysis.properties import deadlocks, is_live, is_quasi_live, place_bounds, stable_places
    from petri_imitation.pnml import load

    net = load(MCC / model / "model.pnml")
    t0, c0 = time.perf_counter(), time.process_time()
    g = reachability_graph(net, max_states=None, store_edges=not markings_only)
    t1 = time.perf_counter()
    out: dict = {"model": model, "places": net.n_places, "transitions": net.n_transitions,
                 "states": g.n_states, "edges": g.n_edges, "graph_s": t1 - t0, "graph_cpu_s": time.process_time() - c0}
    if not markings_only:
        b = place_bounds(g)
        out.update({"max_tokens_in_place": b.max_tokens_in_place, "max_tokens_in_marking": b.max_tokens_in_marking,
                    "deadlock_reachable": deadlocks(g).found, "live": is_live(g), "safe": b.safe,
                    "quasi_live": is_quasi_live(g), "stable_marking": stable_places(g).stable_marking})
        out["properties_s"] = time.perf_counter() - t1
    out["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return out


def _child_env() -> dict[str, str]:
    """The environment of a child run: this checkout first on the import path."""
    return {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))}


def _with_kanban(models: list[str]) -> list[str]:
    """The models to run (the default list when none), Kanban-PT-00005 first unless given."""
    models = models or DEFAULT
    return models if "Kanban-PT-00005" in models else ["Kanban-PT-00005", *models]


def _ratio_median(values: list[float], kanban: list[float]) -> float:
    """Median over the rounds of each round's value over Kanban's."""
    return statistics.median(v / k for v, k in zip(values, kanban, strict=True))


def _run(model: str, markings_only: bool) -> dict:
    cmd = [sys.executable, __file__, "--one", model] + (["--markings-only"] if markings_only else [])
    done = subprocess.run(cmd, capture_output=True, text=True, check=True, env=_child_env())
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(models: list[str], repeat: int) -> int:
    models = _with_kanban(models)
    runs: dict[str, list[dict]] = {m: [] for m in models}
    light: dict[str, list[dict]] = {m: [] for m in models}
    for _ in range(repeat):  # interleaved, so that each round sees the same machine load
        for m in models:
            runs[m].append(_run(m, False))
            light[m].append(_run(m, True))
    failures = 0
    kanban_us = [r["graph_s"] / r["states"] * 1e6 for r in runs["Kanban-PT-00005"]]
    kanban_cpu = [r["graph_cpu_s"] / r["states"] * 1e6 for r in runs["Kanban-PT-00005"]]
    print("| net (places, transitions) | markings | edges | graph s | us/marking | x Kanban | CPU us/marking "
          "| x Kanban (CPU) | peak MB (graph) | budget MB | peak MB (markings only) | budget MB | oracle |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |")
    for m in models:
        expected = json.loads((MCC / m / "expected.json").read_text())
        r = runs[m][0]
        bad = {f"{k} (round {i + 1})": (x[k], expected[k])
               for i, x in enumerate(runs[m]) for k in KEYS if x[k] != expected[k]}
        failures += bool(bad)
        us = [x["graph_s"] / x["states"] * 1e6 for x in runs[m]]
        ratio = _ratio_median(us, kanban_us)
        cpu = [x["graph_cpu_s"] / x["states"] * 1e6 for x in runs[m]]
        cpu_ratio = _ratio_median(cpu, kanban_cpu)
        n = r["states"]
        print(f"| {m} ({r['places']}, {r['transitions']}) | {n:,} | {r['edges']:,} | "
              f"{statistics.median(x['graph_s'] for x in runs[m]):.2f} | {statistics.median(us):.2f} | "
              f"{ratio:.2f} | {statistics.median(cpu):.2f} | {cpu_ratio:.2f} | "
              f"{statistics.median(x['peak_mb'] for x in runs[m]):.0f} | {150 + 150 * n / 1e6:.0f} | "
              f"{statistics.median(x['peak_mb'] for x in light[m]):.0f} | {150 + 40 * n / 1e6:.0f} | "
              f"{'OK' if not bad else 'MISMATCH ' + str(bad)} |")
    print(f"(medians of {repeat} interleaved runs; 'x Kanban' is the median of the per-round ratios; "
          "CPU is the process's CPU time, which a shared machine disturbs less than wall time)")
    return 1 if failures else 0


def _analyze(model: str) -> dict:
    """``petri-imitation analyze <model> --json`` in a child process: its report, wall s, CPU s, max RSS MB."""
    code = "import sys; from petri_imitation.cli.main import main; sys.exit(main(sys.argv[1:]))"
    cmd = [sys.executable, "-c", code, "analyze", str(MCC / model / "model.pnml"), "--json"]
    t0 = time.perf_counter()
    child = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=_child_env(), text=True)
    out = child.stdout.read() if child.stdout else ""
    _, status, usage = os.wait4(child.pid, 0)  # this child's own resource usage
    wall = time.perf_counter() - t0
    if status != 0:
        raise RuntimeError(f"analyze {model} exited with status {status}")
    report = json.loads(out)
    return {"report": report, "wall_s": wall, "cpu_s": usage.ru_utime + usage.ru_stime,
            "max_rss_mb": usage.ru_maxrss / 1024}


def main_analyze(models: list[str], repeat: int) -> int:
    """The issue's own measurement: the whole ``analyze --json`` command per net, against Kanban's."""
    models = _with_kanban(models)
    runs: dict[str, list[dict]] = {m: [] for m in models}
    for _ in range(repeat):  # interleaved rounds
        for m in models:
            runs[m].append(_analyze(m))
    wall_us = {m: [r["wall_s"] / r["report"]["states"] * 1e6 for r in rs] for m, rs in runs.items()}
    cpu_us = {m: [r["cpu_s"] / r["report"]["states"] * 1e6 for r in rs] for m, rs in runs.items()}
    print("| net | markings | analyze s | us/marking | x Kanban | CPU us/marking | x Kanban (CPU) | max RSS MB "
          "| budget MB | stages (s, median) | oracle |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- | --- |")
    failures = 0
    for m in models:
        expected = json.loads((MCC / m / "expected.json").read_text())
        reports = [r["report"] for r in runs[m]]
        bad = sorted({k for rep in reports for k in KEYS if rep.get(k) != expected[k]})
        failures += bool(bad)
        n = reports[0]["states"]
        wall = statistics.median(wall_us[m])
        cpu = statistics.median(cpu_us[m])
        ratio = _ratio_median(wall_us[m], wall_us["Kanban-PT-00005"])
        cpu_ratio = _ratio_median(cpu_us[m], cpu_us["Kanban-PT-00005"])
        stages = {k: statistics.median(rep["stage_seconds"].get(k, 0.0) for rep in reports)
                  for k in reports[0]["stage_seconds"]}
        print(f"| {m} | {n:,} | {statistics.median(r['wall_s'] for r in runs[m]):.2f} | {wall:.2f} | {ratio:.2f} | "
              f"{cpu:.2f} | {cpu_ratio:.2f} | {statistics.median(r['max_rss_mb'] for r in runs[m]):.0f} | "
              f"{150 + 150 * n / 1e6:.0f} | {', '.join(f'{k} {v:.2f}' for k, v in stages.items())} | "
              f"{'OK' if not bad else 'MISMATCH ' + ', '.join(bad)} |")
    print(f"(medians of {repeat} interleaved runs of the whole command, each in its own process; 'x Kanban' is "
          "the median of the per-round ratios)")
    return 1 if failures else 0


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("models", nargs="*", metavar="MODEL",
                        help=f"MCC model folders under ../shared/models/mcc (default: {', '.join(DEFAULT)})")
    parser.add_argument("--repeat", type=int, default=3, help="rounds, each model once per round (default 3)")
    parser.add_argument("--analyze", action="store_true",
                        help="time the whole `petri-imitation analyze --json` command (the issue's measurement)")
    parser.add_argument("--one", metavar="MODEL", help=argparse.SUPPRESS)
    parser.add_argument("--markings-only", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one(args.one, args.markings_only)))
        sys.exit(0)
    sys.exit(main_analyze(args.models, args.repeat) if args.analyze else main(args.models, args.repeat))
