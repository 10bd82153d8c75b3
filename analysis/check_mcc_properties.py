"""Check every MCC property formula of the shared nets against the contest's oracle verdicts.

Usage::

    python analysis/check_mcc_properties.py [--nets NAME ...] [--max-states N]
        [--deadlock mcc|stutter|maximal] [--categories CAT ...] [--json FILE] [--verbose]

For each net of ``../shared/models/mcc`` (or ``$PETRI_IMITATION_SHARED/models/mcc``) the
reachability graph is explored once, then the 112 formulas of the seven categories are
checked on it, in the order of ``CATEGORIES`` (labels of subformulas, atoms and enabling
columns are shared by all of a net's formulas), and compared with ``properties.json``.
Prints one line per net with the wall-clock and CPU seconds of each category and the
process's peak memory, and every mismatch; exits 1 when any verdict differs or is missing.
The script uses only the public API, so it also times older versions of the package
(``PYTHONPATH=<old checkout> python analysis/check_mcc_properties.py ...``).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import time
from pathlib import Path
from typing import Any

from petri_imitation.files import write_json_atomic
from petri_imitation.logic import Checker, LogicError, read_mcc_properties
from petri_imitation.pnml import load

CATEGORIES = (
    "ReachabilityCardinality", "ReachabilityFireability", "CTLCardinality", "CTLFireability",
    "LTLCardinality", "LTLFireability", "UpperBounds",
)


def mcc_dir() -> Path:
    env = os.environ.get("PETRI_IMITATION_SHARED")
    base = Path(env) if env else Path(__file__).resolve().parents[1].parent / "shared"
    return base / "models" / "mcc"


def peak_mb() -> float:
    """Peak resident memory of this process so far, in MB (Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def check_category(checker: Checker, folder: Path, category: str, oracle: dict, out: dict) -> dict[str, Any]:
    """Check one property file; mismatches and unanswered formulas are added to ``out``."""
    wall, cpu = time.perf_counter(), time.process_time()
    props = read_mcc_properties(folder / f"{category}.xml")
    agree = 0
    for prop in props:
        want = oracle[category][prop.id]
        try:
            result = checker.check(prop.formula)
        except (MemoryError, LogicError) as error:  # report, go on with the next formula
            out["unknown"] += 1
            out["mismatches"].append((prop.id, want, f"not answered: {type(error).__name__} {error}"))
            continue
        out["answered_by"][result.engine] = out["answered_by"].get(result.engine, 0) + 1
        if result.engine != out["engine"]:  # the chosen engine does not apply: the checker says why and falls back
            why = result.engine_reason.split(": ", 1)[-1]
            out["fallbacks"][why] = out["fallbacks"].get(why, 0) + 1
        if result.verdict is None:
            out["unknown"] += 1
            out["mismatches"].append((prop.id, want, f"undecided ({result.stop_reason})"))
        elif result.verdict == want and type(result.verdict) is type(want):
            agree += 1
        else:
            out["mismatches"].append((prop.id, want, result.verdict))
    return {"agree": agree, "formulas": len(props), "wall_s": time.perf_counter() - wall,
            "cpu_s": time.process_time() - cpu, "peak_mb_after": peak_mb()}


def check_net(folder: Path, max_states: int | None, deadlock: str,
              categories: tuple[str, ...] | list[str] = CATEGORIES, verbose: bool = False,
              engine: str = "explicit") -> dict[str, Any]:
    """Check one net's formulas on ``engine``; returns counts, mismatches and timings."""
    net = load(folder / "model.pnml")
    oracle = json.loads((folder / "properties.json").read_text())["verdicts"]
    wall, cpu = time.perf_counter(), time.process_time()
    checker = Checker(net, max_states=max_states, deadlock=deadlock, on_the_fly=False, engine=engine)
    choice = checker.choice
    if choice.space is not None:
        states, complete = (choice.space.n_states if choice.space.complete else None), choice.space.complete
    else:
        states, complete = checker.graph.n_states, checker.graph.complete
    out: dict[str, Any] = {
        "net": folder.name, "states": states, "complete": complete, "engine": choice.engine,
        "engine_reason": choice.reason,
        "explore_s": time.perf_counter() - wall, "explore_cpu_s": time.process_time() - cpu,
        "categories": {}, "mismatches": [], "unknown": 0, "answered_by": {}, "fallbacks": {},
    }
    if verbose:
        print(f"  {folder.name}: {states} states explored in {out['explore_s']:.1f}s ({choice.engine})", flush=True)
    for cat in categories:
        v = out["categories"][cat] = check_category(checker, folder, cat, oracle, out)
        if verbose:
            print(f"  {cat}: {v['agree']}/{v['formulas']} in {v['wall_s']:.1f}s wall, {v['cpu_s']:.1f}s cpu, "
                  f"peak {v['peak_mb_after']:.0f} MB", flush=True)
    out["peak_mb"] = peak_mb()
    out["load_average"] = os.getloadavg()
    return out


def report_line(r: dict[str, Any]) -> str:
    cats = "  ".join(f"{c}:{v['agree']}/{v['formulas']}({v['wall_s']:.1f}s wall, {v['cpu_s']:.1f}s cpu)"
                     for c, v in r["categories"].items())
    return (f"{r['net']}: {r['states']} states ({r['engine']}, explored in {r['explore_s']:.1f}s; answered by "
            f"{r['answered_by']}) {cats} "
            f"[process peak {r['peak_mb']:.0f} MB, load {r['load_average'][0]:.1f}]"
            + "".join(f"\n   FALLBACK x{n}: {why}" for why, n in r.get("fallbacks", {}).items()))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--nets", nargs="*", help="net folder names (default: all)")
    parser.add_argument("--max-states", type=int, default=4_000_000)  # Peterson-PT-3 has 3,407,946 markings
    parser.add_argument("--deadlock", default="mcc", choices=("mcc", "stutter", "maximal"))
    parser.add_argument("--categories", nargs="*", default=list(CATEGORIES))
    parser.add_argument("--json", type=Path, help="also write the results to this JSON file")
    parser.add_argument("--verbose", action="store_true", help="a line per category as it ends")
    parser.add_argument("--engine", default="explicit", choices=("explicit", "symbolic", "auto"),
                        help="the checker's engine (symbolic: CTL and bounds on decision diagrams, LTL explicit)")
    args = parser.parse_args(argv)
    root = mcc_dir()
    folders = sorted(p for p in root.iterdir() if (p / "model.pnml").exists())
    if args.nets:
        folders = [f for f in folders if f.name in set(args.nets)]
    results = []
    for folder in folders:
        r = check_net(folder, args.max_states, args.deadlock, args.categories, args.verbose, args.engine)
        results.append(r)
        print(report_line(r), flush=True)
        for pid, want, got in r["mismatches"]:
            print(f"   MISMATCH {pid}: oracle {want}, got {got}", flush=True)
    total = sum(v["formulas"] for r in results for v in r["categories"].values())
    agree = sum(v["agree"] for r in results for v in r["categories"].values())
    print(f"total: {agree}/{total} verdicts match")
    if args.json:
        write_json_atomic(args.json, json.loads(json.dumps(results, default=str)))
    return 1 if any(r["mismatches"] or r["unknown"] for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
