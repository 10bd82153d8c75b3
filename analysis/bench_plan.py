"""``petri-imitation plan`` on every block-stacking problem of ../shared: wall and CPU
(user + sys) seconds of the whole process (a new Python each run: start-up, imports,
planner and writing included), median of ``--repeats`` runs, with the plan's length and the
net's size. Prints a markdown table (also ``analysis/out/bench_plan.{md,json}``).

``--tree DIR`` (repeatable) runs the command of each source tree in turn (``PYTHONPATH=DIR``),
interleaved run by run so that each tree sees the same load, and checks that every tree
writes the same bytes; e.g. the code before a change against this checkout:

    git archive OLD petri_imitation | tar -x -C /tmp/old
    python analysis/bench_plan.py --repeats 3 --tree /tmp/old --tree .
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FORMS = {"auto": [], "domain": ["--domain-net"], "pnp": ["--pnp"]}


def problems(root: Path) -> list[tuple[Path, Path]]:
    pairs = [(d, p) for d in sorted(root.glob("*/domain.pddl")) for p in sorted(d.parent.glob("*.pddl"))
             if p.name != "domain.pddl"]
    return pairs + [(root / "ipc2000-typed" / "domain.pddl", root / "nao_stack3.pddl")]


def run_once(tree: Path, argv: list[str]) -> tuple[float, float, str]:
    """Wall and CPU (user + sys of the process) seconds and the stdout of one command."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    before = _children_cpu()
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "petri_imitation", *argv], cwd=tree, env=env,
                          capture_output=True, text=True, check=False)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{tree}: petri-imitation {' '.join(argv)} failed: {done.stderr.strip()[-300:]}")
    return wall, _children_cpu() - before, done.stdout


def _children_cpu() -> float:
    """User + sys seconds of every finished child so far (one child runs at a time)."""
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--tree", action="append", type=Path, default=None,
                        help="a source tree to run (repeatable); this checkout by default")
    parser.add_argument("--forms", default="auto,domain,pnp", help=f"comma-separated, of {', '.join(FORMS)}")
    parser.add_argument("--shared", default=os.environ.get("PETRI_IMITATION_SHARED", str(ROOT.parent / "shared")))
    args = parser.parse_args()
    trees = [t.resolve() for t in (args.tree or [ROOT])]
    root = Path(args.shared).resolve() / "data" / "blocksworld"
    forms = args.forms.split(",")
    rows = []
    load_start = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        for domain, problem in problems(root):
            for form in forms:
                walls: dict[Path, list[float]] = {t: [] for t in trees}
                cpus: dict[Path, list[float]] = {t: [] for t in trees}
                written: dict[Path, bytes] = {}
                for _ in range(args.repeats):
                    for k, tree in enumerate(trees):
                        out = Path(tmp) / f"net{k}.pnml"
                        wall, cpu, stdout = run_once(tree, ["plan", str(domain), str(problem), "--out", str(out),
                                                            "--json", *FORMS[form]])
                        walls[tree].append(wall)
                        cpus[tree].append(cpu)
                        data = json.loads(stdout)
                        written[tree] = out.read_bytes()
                same = len(set(written.values())) == 1
                name = (f"{domain.parent.name}/{problem.name}" if problem.parent == domain.parent else problem.name)
                rows.append({"problem": name, "form": data["form"], "length": data["length"],
                             "places": data["net"]["places"], "transitions": data["net"]["transitions"],
                             "same_bytes": same,
                             "wall_s": [statistics.median(walls[t]) for t in trees],
                             "cpu_s": [statistics.median(cpus[t]) for t in trees]})
                print(rows[-1], flush=True)
    load_end = os.getloadavg()
    head = " | ".join(f"wall s {k} | CPU s {k}" for k in range(len(trees)))
    lines = [f"load (1 min) {load_start[0]:.2f} at the start, {load_end[0]:.2f} at the end, on {os.cpu_count()} "
             f"cores; median of {args.repeats} runs; trees: "
             + ", ".join(f"{k} = {t}" for k, t in enumerate(trees)), "",
             f"| problem | form | plan length | places | transitions | {head} | same bytes |",
             "| --- | --- | --- | --- | --- | " + " | ".join("---" for _ in range(2 * len(trees))) + " | --- |"]
    for r in rows:
        times = " | ".join(f"{w:.2f} | {c:.2f}" for w, c in zip(r["wall_s"], r["cpu_s"], strict=True))
        lines.append(f"| {r['problem']} | {r['form']} | {r['length']} | {r['places']} | {r['transitions']} | "
                     f"{times} | {'yes' if r['same_bytes'] else 'NO'} |")
    text = "\n".join(lines) + "\n"
    print(text)
    out_dir = ROOT / "analysis" / "out"
    out_dir.mkdir(exist_ok=True)
    (out_dir / "bench_plan.md").write_text(text)
    (out_dir / "bench_plan.json").write_text(json.dumps({"trees": [str(t) for t in trees], "rows": rows,
                                                          "load": [load_start[0], load_end[0]]}, indent=2))


if __name__ == "__main__":
    main()
