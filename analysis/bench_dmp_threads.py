"""Benchmark: DMP fitting with the default BLAS threads (before) and on one thread (after), against the peers.

The job of ``bench_learners.py`` (3 DoF, 1000 samples, 50 basis functions, 1 ms steps), each
library in its own process, so that one's thread pools and imports do not slow another:

- ``ours, default BLAS threads`` runs the fit's body (``DMP._fit``) without a thread limit,
  as ``DMP.fit`` did before it ran on one BLAS thread;
- ``ours, one BLAS thread`` is ``DMP.fit`` as it is now (``learners.one_blas_thread``);
- ``pydmps`` (``DMPs_discrete.imitate_path``) and ``movement_primitives`` (``DMP.imitate``).

Each process times ``--runs`` fits after one warm-up and prints its median; the processes
run ``--rounds`` times in turn, and the table gives the median of the rounds' medians (ms)
and each library's ratio to ours after. Run on a shared machine: the ``uptime`` load is
recorded. Writes ``analysis/out/bench_dmp_threads.{md,json}``. Needs the ``bench`` extra.

    python analysis/bench_dmp_threads.py [--runs 41] [--rounds 3]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
LIBRARIES = ("ours, default BLAS threads", "ours, one BLAS thread", "pydmps", "movement_primitives")


def _one(library: str, runs: int) -> float:
    """Median fit time of ``library`` in this process, in ms."""
    sys.path.insert(0, str(HERE))
    sys.path.insert(0, str(ROOT))
    import bench_learners as bench

    from petri_imitation.motion import DMP

    y = bench.demonstration()
    if library == "ours, default BLAS threads":
        def fit() -> object:
            return DMP(bench.BASIS)._fit(y, bench.DT)
    elif library == "ours, one BLAS thread":
        def fit() -> object:
            return DMP(bench.BASIS).fit(y, bench.DT)
    elif library == "pydmps":
        fit = bench.dmp_pydmps(y)[0]
    else:
        fit = bench.dmp_movement_primitives(y)[0]
    fit()
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fit()
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1000.0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=41)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--one", choices=LIBRARIES, help=argparse.SUPPRESS)
    parser.add_argument("--out", type=Path, default=HERE / "out")
    args = parser.parse_args(argv)
    if args.one:
        print(json.dumps(_one(args.one, args.runs)))
        return 0
    medians: dict[str, list[float]] = {name: [] for name in LIBRARIES}
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    load_before = os.getloadavg()
    for _ in range(args.rounds):
        for name in LIBRARIES:
            done = subprocess.run([sys.executable, __file__, "--one", name, "--runs", str(args.runs)],
                                  capture_output=True, text=True, env=env, check=True)
            medians[name].append(float(done.stdout.strip().splitlines()[-1]))
    load_after = os.getloadavg()
    ms = {name: statistics.median(values) for name, values in medians.items()}
    after = ms["ours, one BLAS thread"]
    rows = [f"| {name} | {ms[name]:.2f} | {ms[name] / after:.2f} |" for name in LIBRARIES]
    text = ("# DMP fitting: BLAS threads (3 DoF x 1000 samples x 50 bases)\n\n"
            f"Median of {args.rounds} rounds of {args.runs} fits, each library in its own process; machine "
            f"shared, load average {load_before[0]:.2f} before and {load_after[0]:.2f} after "
            f"({os.cpu_count()} cores).\n\n| library | fit (ms) | ratio to ours (one thread) |\n| --- | --- | --- |\n"
            + "\n".join(rows) + "\n")
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "bench_dmp_threads.md").write_text(text)
    (args.out / "bench_dmp_threads.json").write_text(json.dumps(
        {"ms": ms, "rounds": medians, "load": [load_before, load_after], "runs": args.runs}, indent=2) + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
