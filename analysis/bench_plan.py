"""``petri-imitation plan`` on every block-stacking problem of ../shared: wall seconds of the
whole command (a new Python process each run, planner and import of unified-planning
included), the seconds it measures itself, the plan's length and the net's size, median of
``--repeats`` runs. Prints a markdown table (also ``analysis/out/bench_plan.{md,json}``).

    python analysis/bench_plan.py --repeats 5
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def problems(root: Path) -> list[tuple[Path, Path]]:
    pairs = [(d, p) for d in sorted(root.glob("*/domain.pddl")) for p in sorted(d.parent.glob("*.pddl"))
             if p.name != "domain.pddl"]
    return pairs + [(root / "ipc2000-typed" / "domain.pddl", root / "nao_stack3.pddl")]


def run_once(domain: Path, problem: Path, form: list[str], out: Path) -> tuple[float, dict]:
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "petri_imitation.cli.main", "plan", str(domain), str(problem),
                           "--out", str(out), "--json", *form], cwd=ROOT, capture_output=True, text=True, check=True)
    return time.perf_counter() - start, json.loads(done.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--shared", default=os.environ.get("PETRI_IMITATION_SHARED", str(ROOT.parent / "shared")))
    args = parser.parse_args()
    root = Path(args.shared) / "data" / "blocksworld"
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for domain, problem in problems(root):
            for form in ([], ["--domain-net"], ["--pnp"]):
                walls, inner, data = [], [], {}
                for _ in range(args.repeats):
                    wall, data = run_once(domain, problem, form, Path(tmp) / "net.pnml")
                    walls.append(wall)
                    inner.append(data["times"]["total"])
                rows.append({"problem": f"{domain.parent.name}/{problem.name}" if problem.parent == domain.parent
                             else problem.name, "form": data["form"], "length": data["length"],
                             "places": data["net"]["places"], "transitions": data["net"]["transitions"],
                             "wall_s": statistics.median(walls), "command_s": statistics.median(inner)})
    lines = [f"load: {os.getloadavg()[0]:.2f} (1 min) on {os.cpu_count()} cores, median of {args.repeats} runs", "",
             "| problem | form | plan length | places | transitions | wall s | in-command s |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    lines += [f"| {r['problem']} | {r['form']} | {r['length']} | {r['places']} | {r['transitions']} | "
              f"{r['wall_s']:.2f} | {r['command_s']:.2f} |" for r in rows]
    text = "\n".join(lines) + "\n"
    print(text)
    out = ROOT / "analysis" / "out"
    out.mkdir(exist_ok=True)
    (out / "bench_plan.md").write_text(text)
    (out / "bench_plan.json").write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
