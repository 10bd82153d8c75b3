"""Benchmark: the explicit engine, the symbolic engine and ``auto`` side by side (``analyze`` figures).

Each run is a fresh process (``analysis_report(net, engine=...)``), timed around the report
only (loading the net excluded; wall and CPU seconds), with its peak RSS (``ru_maxrss``) and a timeout. Nets: the
shipped ``../shared/models/symbolic`` ones, a few MCC nets, and Philosophers-PT-N built by
``analysis/philosophers.py`` for the growth with N. Output: a Markdown table on stdout.

    python analysis/bench_symbolic.py [--timeout 120] [--engines explicit,symbolic,auto] [--runs 3] [--only A,B]

Built nets: TokenRing, SharedMemory and Dekker by ``analysis/mcc_families.py``. A cell is
the median of ``--runs`` fresh-process runs (engines interleaved), with the process's peak
RSS and, for the symbolic engine, its own peak (``symbolic_peak_bytes``).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared" if (ROOT.parent / "shared").is_dir() else Path("/work/shared")

CHILD = r"""
import json, resource, sys, time
sys.path.insert(0, {analysis!r})
from petri_imitation.analysis.properties import analysis_report
spec, engine = sys.argv[1], sys.argv[2]
if spec.startswith("philosophers:"):
    from philosophers import philosophers_net
    net = philosophers_net(int(spec.split(":")[1]))
elif spec.startswith("family:"):
    from mcc_families import FAMILIES
    _, family, size = spec.split(":")
    net = FAMILIES[family](int(size))
else:
    from petri_imitation.pnml import load
    net = load(spec)
t, c = time.perf_counter(), time.process_time()
r = analysis_report(net, engine=engine, max_seconds={seconds})
seconds, cpu = time.perf_counter() - t, time.process_time() - c
print(json.dumps({{"seconds": seconds, "cpu": cpu, "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "states": r["states"], "engine": r["engine"], "complete": r["complete"],
                  "deadlock": r["deadlock_reachable"], "symbolic_mb": (r.get("symbolic_peak_bytes") or 0) / 2**20}}))
"""


def _nets() -> list[tuple[str, str]]:
    out = [(p.name, str(p / "model.pnml")) for p in sorted((SHARED / "models" / "symbolic").iterdir())]
    for name in ("LamportFastMutEx-PT-4", "SharedMemory-PT-000005", "Dekker-PT-010", "TokenRing-PT-005",
                 "Peterson-PT-2"):
        out.append((name, str(SHARED / "models" / "mcc" / name / "model.pnml")))
    out += [("TokenRing-PT-010 (built)", "family:token_ring:10"), ("SharedMemory-PT-000010 (built)",
                                                                  "family:shared_memory:10")]
    out += [(f"Dekker-PT-{n:03d} (built)", f"family:dekker:{n}") for n in (5, 15, 25, 30)]
    out += [(f"Philosophers-PT-{n:06d} (built)", f"philosophers:{n}") for n in (10, 50, 200, 500, 1000, 5000)]
    return out


def _run(spec: str, engine: str, timeout: float) -> dict | None:
    code = CHILD.format(analysis=str(ROOT / "analysis"), seconds=timeout)
    try:
        done = subprocess.run([sys.executable, "-c", code, spec, engine], capture_output=True, text=True,
                              timeout=timeout + 30, cwd=ROOT)
    except subprocess.TimeoutExpired:
        return None
    if done.returncode != 0:
        return {"error": done.stderr.strip().splitlines()[-1] if done.stderr.strip() else "failed"}
    return json.loads(done.stdout.strip().splitlines()[-1])


def _cell(r: dict | None) -> str:
    if r is None:
        return "timeout"
    if "error" in r:
        return "error"
    state = "" if r["complete"] else " (incomplete)"
    diagram = f" (diagrams {r['symbolic_mb']:.0f} MB)" if r.get("symbolic_mb") else ""
    return f"{r['seconds']:.2f} s ({r['cpu']:.2f} s CPU), {r['peak_mb']:.0f} MB{diagram}{state}"


def _median(runs: list[dict | None]) -> dict | None:
    """The run of median time (a timeout counts as the longest)."""
    done = sorted((r for r in runs if r is not None and "error" not in r), key=lambda r: r["seconds"])
    if len(done) < len(runs) - len(done):
        return next((r for r in runs if r is None or "error" in r), None)
    return done[(len(done) - 1) // 2] if done else None


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--timeout", type=float, default=120.0)
    parser.add_argument("--engines", default="explicit,symbolic,auto")
    parser.add_argument("--only", default=None, help="comma-separated net names (prefix match)")
    parser.add_argument("--runs", type=int, default=1, help="fresh-process runs per cell (median shown)")
    args = parser.parse_args()
    engines = args.engines.split(",")
    print("| net | states | " + " | ".join(engines) + " | auto chose |")
    print("|---|---|" + "---|" * len(engines) + "---|")
    for name, spec in _nets():
        if args.only and not any(name.startswith(o) for o in args.only.split(",")):
            continue
        runs: dict[str, list[dict | None]] = {e: [] for e in engines}
        for _ in range(args.runs):  # engines interleaved run by run
            for e in engines:
                runs[e].append(_run(spec, e, args.timeout))
        results = {e: _median(runs[e]) for e in engines}
        states = next((r["states"] for r in results.values() if r and r.get("states") is not None), None)
        digits = str(states)
        big = isinstance(states, int) and states > 10**9
        shown = f"{digits[0]}.{digits[1:4]}e+{len(digits) - 1}" if big else digits
        chose = (results.get("auto") or {}).get("engine", "-")
        print(f"| {name} | {shown} | " + " | ".join(_cell(results[e]) for e in engines) + f" | {chose} |",
              flush=True)


if __name__ == "__main__":
    main()
