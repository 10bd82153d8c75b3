"""Benchmark: our reachability engine against pm4py, SNAKES and a plain Python BFS.

Every (engine, model, repetition) runs in a fresh process; the child loads the net,
times only the state-space construction, and reports states, edges, seconds and its
peak resident memory (``resource.getrusage(RUSAGE_SELF).ru_maxrss``), and the CPU time
(user + system) of the same region. The table gives the median over the repetitions; a run
over the timeout counts as a timeout. The speed ratios are given in wall-clock time and in
CPU time (which a loaded machine disturbs less), with the load average before and after. Our
engine's children also report which expansion loop ran (the compiled kernel or pure Python;
``PETRI_IMITATION_NO_KERNEL=1`` in the environment forces the latter in every child).

    python analysis/bench_reachability.py                 # default models, 3 runs
    python analysis/bench_reachability.py --runs 1 --models Kanban-PT-00005

Writes ``analysis/out/bench_reachability.{md,csv,png}`` (atomically).
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
SHARED = Path(os.environ.get("PETRI_IMITATION_SHARED", ROOT.parent / "shared"))
MCC = SHARED / "models" / "mcc"
OUT = HERE / "out"

ENGINES = ("ours", "ours_markings", "plain", "pm4py", "snakes")
SMALL = [
    "Philosophers-PT-000005", "RobotManipulation-PT-00002", "BridgeAndVehicles-PT-V04P05N02",
    "SharedMemory-PT-000005", "FMS-PT-00002", "HouseConstruction-PT-00002", "Dekker-PT-010",
    "GPPP-PT-C0001N0000000001", "Peterson-PT-2", "Referendum-PT-0010", "Philosophers-PT-000010",
    "SwimmingPool-PT-01",
]
LARGE = ["HouseConstruction-PT-00005", "Kanban-PT-00005"]

CHILD = r'''
import json, resource, sys, time
engine, path = sys.argv[1], sys.argv[2]
from petri_imitation.pnml import load
net = load(path)

def plain_bfs(net):
    """The baseline: tuples in a set, a deque, the firing rule written out per arc."""
    from collections import deque
    I, C = net.input_matrix.tolist(), net.incidence_matrix.tolist()
    pre = [[(p, w) for p, w in enumerate(row) if w] for row in I]
    change = [[(p, d) for p, d in enumerate(row) if d] for row in C]
    start = tuple(net.initial_marking.tokens)
    seen = {start}
    queue = deque([start])
    edges = 0
    while queue:
        m = queue.popleft()
        for ins, ch in zip(pre, change):
            if all(m[p] >= w for p, w in ins):
                new = list(m)
                for p, d in ch:
                    new[p] += d
                key = tuple(new)
                edges += 1
                if key not in seen:
                    seen.add(key)
                    queue.append(key)
    return len(seen), edges

t0, c0 = time.perf_counter(), time.process_time()
if engine in ("ours", "ours_markings"):
    # imports are not timed, as for pm4py and SNAKES (PYTHONDONTWRITEBYTECODE may be set:
    # a fresh process then compiles every module it imports)
    from petri_imitation.analysis import reachability_graph
    from petri_imitation.analysis._explore_scalar import KERNEL
    loop = "compiled" if KERNEL is not None else "python"  # the scalar engine's expansion loop
    t0, c0 = time.perf_counter(), time.process_time()
    g = reachability_graph(net, max_states=None, store_edges=(engine == "ours"))
    assert g.complete
    states, edges = g.n_states, g.n_edges
elif engine == "plain":
    loop = None
    states, edges = plain_bfs(net)
elif engine == "pm4py":
    loop = None
    import contextlib, io
    with contextlib.redirect_stdout(io.StringIO()):
        from pm4py.objects.petri_net.obj import Marking, PetriNet as PN
        from pm4py.objects.petri_net.utils.petri_utils import add_arc_from_to
        from pm4py.objects.petri_net.utils.reachability_graph import construct_reachability_graph
    t0, c0 = time.perf_counter(), time.process_time()
    pn = PN(net.id); nodes = {}
    for p in net.place_ids:
        nodes[p] = PN.Place(p); pn.places.add(nodes[p])
    for t in net.transition_ids:
        nodes[t] = PN.Transition(t, t); pn.transitions.add(nodes[t])
    for a in net.arcs:
        add_arc_from_to(nodes[a.source], nodes[a.target], pn, weight=a.weight)
    im = Marking({nodes[p]: k for p, k in zip(net.place_ids, net.initial_marking) if k})
    ts = construct_reachability_graph(pn, im)
    states, edges = len(ts.states), len(ts.transitions)
elif engine == "snakes":
    loop = None
    import snakes.nets as sn
    t0, c0 = time.perf_counter(), time.process_time()
    s = sn.PetriNet(net.id)
    for p, k in zip(net.place_ids, net.initial_marking):
        s.add_place(sn.Place(p, [sn.dot] * k, sn.tBlackToken))
    for t in net.transition_ids:
        s.add_transition(sn.Transition(t))
    lab = lambda w: sn.Value(sn.dot) if w == 1 else sn.MultiArc([sn.Value(sn.dot)] * w)
    for a in net.arcs:
        if net.is_place(a.source):
            s.add_input(a.source, a.target, lab(a.weight))
        else:
            s.add_output(a.target, a.source, lab(a.weight))
    g = sn.StateGraph(s); g.build()
    states = len(g)
    edges = sum(len(labels) for st in g for labels in g._succ[st].values())
seconds, cpu_seconds = time.perf_counter() - t0, time.process_time() - c0
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
print(json.dumps({"states": states, "edges": edges, "seconds": seconds, "cpu_seconds": cpu_seconds,
                  "rss_bytes": rss, "loop": loop}))
'''


def child_env() -> dict:
    env = dict(os.environ)
    # the machine sets these for old OpenBLAS builds; they slow a current numpy (benchmark only)
    env.pop("OPENBLAS_CORETYPE", None)
    env.pop("OPENBLAS_L2_SIZE", None)
    return env


def run_once(engine: str, model: str, timeout: float) -> dict:
    path = MCC / model / "model.pnml"
    try:
        proc = subprocess.run([sys.executable, "-c", CHILD, engine, str(path)], capture_output=True,
                              text=True, timeout=timeout, env=child_env(), cwd=ROOT)
    except subprocess.TimeoutExpired:
        return {"status": "timeout"}
    if proc.returncode != 0:
        return {"status": "error", "error": proc.stderr.strip().splitlines()[-1:]}
    data = json.loads(proc.stdout.strip().splitlines()[-1])
    data["status"] = "ok"
    return data


def write_atomic(path: Path, text: str | bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    mode = "wb" if isinstance(text, bytes) else "w"
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(fd, mode) as fh:
        fh.write(text)
    os.chmod(tmp, 0o644)
    os.replace(tmp, path)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=120.0)
    parser.add_argument("--models", nargs="*", default=SMALL + LARGE)
    parser.add_argument("--engines", nargs="*", default=list(ENGINES))
    args = parser.parse_args(argv)
    if not MCC.is_dir():
        print(f"no MCC models at {MCC}", file=sys.stderr)
        return 1
    rows = []
    args.load_before = os.getloadavg()
    for model in args.models:
        for engine in args.engines:
            runs = []
            for _ in range(args.runs):
                r = run_once(engine, model, args.timeout)
                runs.append(r)
                if r["status"] != "ok":
                    break  # a timeout or error is not repeated
            ok = [r for r in runs if r["status"] == "ok"]
            row = {"model": model, "engine": engine, "runs": len(ok)}
            if len(ok) == len(runs):
                row.update(states=ok[0]["states"], edges=ok[0]["edges"],
                           seconds=statistics.median(r["seconds"] for r in ok),
                           cpu_seconds=statistics.median(r["cpu_seconds"] for r in ok),
                           rss_mb=statistics.median(r["rss_bytes"] for r in ok) / 2**20,
                           loop=ok[0].get("loop"))
                row["states_per_s"] = row["states"] / row["seconds"] if row["seconds"] > 0 else float("inf")
                row["status"] = "ok"
            else:
                row["status"] = runs[-1]["status"]
            rows.append(row)
            print(json.dumps(row), flush=True)
    args.load_after = os.getloadavg()
    report(rows, args)
    return 0


def report(rows: list[dict], args) -> None:
    """The CSV, the markdown table with the speed ratios, and the bar chart of ``rows``."""
    fields = ["model", "engine", "status", "runs", "states", "edges", "seconds", "cpu_seconds", "states_per_s",
              "rss_mb", "loop"]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=fields, extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow(r)
    write_atomic(OUT / "bench_reachability.csv", buf.getvalue())
    by = {(r["model"], r["engine"]): r for r in rows}
    models = list(dict.fromkeys(r["model"] for r in rows))
    load = "load average (1/5/15 min) {:.2f} {:.2f} {:.2f} before, {:.2f} {:.2f} {:.2f} after".format(
        *args.load_before, *args.load_after)
    loops = sorted({r["loop"] for r in rows if r.get("loop")})
    lines = [*_table(by, models, args), "", f"- {load}",
             f"- our scalar engine's expansion loop: {', '.join(loops) or '-'} "
             "(PETRI_IMITATION_NO_KERNEL=1 forces python)",
             *_ratios(by, models, args.engines), ""]
    write_atomic(OUT / "bench_reachability.md", "\n".join(lines))
    _plot(by, models, args.engines)


def _cell(r: dict | None) -> str:
    if r is None:
        return "-"
    if r["status"] != "ok":
        return r["status"]
    return f"{r['seconds']:.3f} s ({r['cpu_seconds']:.3f} s CPU), {r['states_per_s']:,.0f}/s, {r['rss_mb']:.0f} MB"


def _table(by: dict, models: list[str], args) -> list[str]:
    """The markdown table: one row per model, one column per engine."""
    lines = [f"Median of {args.runs} fresh-process runs, timeout {args.timeout:.0f} s per run; "
             "cell = wall seconds (CPU seconds), states/s (wall), peak RSS.", "",
             "| model | states | edges | " + " | ".join(args.engines) + " |",
             "| --- | ---: | ---: | " + " | ".join("---" for _ in args.engines) + " |"]
    for m in models:
        ref = next((by[(m, e)] for e in args.engines if by.get((m, e), {}).get("status") == "ok"), None)
        lines.append(f"| {m} | {ref['states'] if ref else '-'} | {ref['edges'] if ref else '-'} | "
                     + " | ".join(_cell(by.get((m, e))) for e in args.engines) + " |")
    return lines


def _ratios(by: dict, models: list[str], engines: list[str]) -> list[str]:
    """Ours against each peer (median over the models every peer run finishes), in wall and in CPU
    time, and against plain BFS."""
    ratios = []
    peers = [p for p in ("pm4py", "snakes") if p in engines]
    for peer in peers:
        wall, cpu = [], []
        for m in models:
            a, b = by.get((m, "ours")), by.get((m, peer))
            every = all(by.get((m, p), {}).get("status") == "ok" for p in peers)
            if a and b and a["status"] == b["status"] == "ok" and every:
                wall.append(b["seconds"] / a["seconds"])
                cpu.append(b["cpu_seconds"] / a["cpu_seconds"])
        if wall:
            ratios.append(f"- ours / {peer} in states per second, median over the {len(wall)} models "
                          f"{'every peer finishes' if len(peers) > 1 else 'it finishes'}: wall "
                          f"**{statistics.median(wall):.0f}x** (min {min(wall):.0f}x, max {max(wall):.0f}x), "
                          f"CPU **{statistics.median(cpu):.0f}x** (min {min(cpu):.0f}x, max {max(cpu):.0f}x)")
    for m in LARGE:
        a, b = by.get((m, "ours")), by.get((m, "plain"))
        if a and b and a["status"] == b["status"] == "ok":
            ratios.append(f"- {m}: plain Python BFS {b['seconds']:.2f} s / ours {a['seconds']:.2f} s = "
                          f"**{b['seconds'] / a['seconds']:.2f}x** (floor 3.5x); peak RSS ours "
                          f"{a['rss_mb']:.0f} MB with the graph, "
                          f"{by.get((m, 'ours_markings'), {}).get('rss_mb', float('nan')):.0f} MB markings only")
    return ratios


def _plot(by: dict, models: list[str], engines: list[str]) -> None:
    """Bar chart of states per second, per model and engine (log scale), as PNG."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover
        return
    fig, ax = plt.subplots(figsize=(10, 5))
    width = 0.8 / len(engines)
    for i, e in enumerate(engines):
        ys = [by.get((m, e), {}).get("states_per_s", 0) or 0 for m in models]
        ax.bar([j + i * width for j in range(len(models))], ys, width, label=e)
    ax.set_yscale("log")
    ax.set_ylabel("states per second (log)")
    ax.set_xticks([j + 0.4 - width / 2 for j in range(len(models))])
    ax.set_xticklabels(models, rotation=45, ha="right", fontsize=7)
    ax.legend()
    ax.set_title("Reachability graph construction (median of fresh-process runs)")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    write_atomic(OUT / "bench_reachability.png", buf.getvalue())


if __name__ == "__main__":
    sys.exit(main())
