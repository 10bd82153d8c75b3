"""Benchmark: big nets load sparse and are analysed within their limits (issue 22, "Big nets load").

Writes a chain of ``--chain`` places and transitions (one token walking down it) and
Philosophers-PT-``--philosophers`` (``analysis/philosophers.py``) as PNML files, then, each
in a fresh process: ``petri_imitation.pnml.load`` alone (seconds, peak RSS), and
``petri-imitation analyze FILE --json --max-seconds S`` (wall and CPU seconds and the
peak from outside, the report's own seconds by stage, the engine, completeness, the
state count checked against ``3**N`` on Philosophers, and the symbolic engine's peak).

    python analysis/bench_big_nets.py [--chain 20000] [--philosophers 5000] [--max-seconds 10]
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "analysis"))

LOAD = """
import resource, sys, time
t = time.perf_counter()
from petri_imitation.pnml import load
net = load(sys.argv[1])
print(time.perf_counter() - t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, net.n_places)
"""


def _analyze(path: str, seconds: float, expected: int | None = None) -> str:
    """``analyze FILE --json --max-seconds S`` in a fresh process (under ``/usr/bin/time`` for its peak)."""
    argv = [sys.executable, "-m", "petri_imitation.cli.main", "analyze", path, "--json", "--max-seconds", str(seconds)]
    with tempfile.NamedTemporaryFile("r", suffix=".time") as peak_file:
        timer = ["/usr/bin/time", "-f", "%M", "-o", peak_file.name] if Path("/usr/bin/time").exists() else []
        start, before = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
        done = subprocess.run(timer + argv, capture_output=True, text=True, cwd=ROOT, timeout=seconds * 20 + 60)
        wall, after = time.perf_counter() - start, resource.getrusage(resource.RUSAGE_CHILDREN)
        peak = f"{int(peak_file.read().split()[-1]) / 1024:.0f} MB" if timer else "-"
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    report = json.loads(done.stdout)
    states = report["states"]
    if expected is not None and states is not None:
        states = f"{'exactly' if states == expected else 'NOT'} the expected count ({len(str(states)):,} digits)"
    return (f"{wall:.1f} s wall, {cpu:.1f} s CPU, process peak {peak} (limit {seconds:g} s; the report's own "
            f"{report['seconds']:.2f} s, stages {report['stage_seconds']}), exit {done.returncode}, engine "
            f"{report['engine']}, complete {report['complete']}, states {states}, stop {report['stop_reason']}, "
            f"symbolic peak {(report.get('symbolic_peak_bytes') or 0) / 2**20:.0f} MB")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--chain", type=int, default=20_000)
    parser.add_argument("--philosophers", type=int, default=5_000)
    parser.add_argument("--max-seconds", type=float, default=10.0)
    args = parser.parse_args()
    from philosophers import philosophers_net

    from petri_imitation.petrinet import token_ring  # a one-token ring: the "chain" of earlier tables
    from petri_imitation.pnml import dump

    with tempfile.TemporaryDirectory() as tmp:
        nets = {"chain": (token_ring(args.chain), args.max_seconds, None),
                "philosophers": (philosophers_net(args.philosophers), 120.0, 3**args.philosophers)}
        for name, (net, seconds, expected) in nets.items():
            path = str(Path(tmp) / f"{name}.pnml")
            dump(net, path)
            load = subprocess.run([sys.executable, "-c", LOAD, path], capture_output=True, text=True, cwd=ROOT)
            load_s, load_mb, places = load.stdout.split()
            print(f"{net.id}: {places} places, {net.n_transitions} transitions; load {float(load_s):.2f} s, "
                  f"{float(load_mb):.0f} MB; analyze: {_analyze(path, seconds, expected)}", flush=True)


if __name__ == "__main__":
    main()
