"""``petri-imitation demo``: the main job on the built-in default task, with its report."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..demo import CAMERAS, DEFAULT_TASK, TASKS, WORLDS, DemoRun, ProgressEvent, run_demo

__all__ = ["register", "run", "StepPrinter"]

DEFAULT_OUT = "petri-imitation-demo"


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "demo",
        help="run the pipeline on the built-in default task and write its report",
        description=(
            "Run the demo's stages (the task net drawn and written as PNML, its firing sequence "
            "replayed by the engine as in thesis table 3.3, its reachability tree and graph, its "
            "properties checked with witnesses) and write report.html, report.md and demo.json "
            "into --out. Progress goes to stderr when it is a terminal."
        ),
    )
    parser.add_argument("--task", choices=TASKS, default=DEFAULT_TASK, help=f"the task (default {DEFAULT_TASK})")
    parser.add_argument("--seed", type=int, default=0, metavar="N", help="random seed (default 0)")
    parser.add_argument("--out", default=DEFAULT_OUT, metavar="DIR",
                        help=f"output folder for the report and its files (default ./{DEFAULT_OUT})")
    parser.add_argument("--no-video", action="store_true", help="do not write the episode's GIF/video")
    parser.add_argument("--engine", choices=("auto", "dot", "builtin"), default="auto",
                        help="drawing engine: Graphviz when present (auto), Graphviz only, or built-in")
    parser.add_argument("--world", choices=WORLDS, default="physics",
                        help="where the recovery stages run: the pymunk block world seen through the camera "
                             "(default) or the fast symbolic world of true object states, faults set directly; "
                             "mujoco: every world stage in the 3D MuJoCo world, through its 3D camera "
                             "(pip install -e \".[mujoco]\")")
    parser.add_argument("--camera", choices=CAMERAS, default="normal",
                        help="the robot's camera (default), or one broken on purpose: frozen on its first frame, "
                             "or blank; the demo then stops at the first stage that needs what it sees")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(func=run)


class StepPrinter:
    """Shows stage progress on a terminal: a line per stage, a tqdm bar while a stage advances."""

    def __init__(self, stream: Any = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.bar: Any = None

    def _close_bar(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None

    def __call__(self, event: ProgressEvent) -> None:
        head = f"[{event.index}/{event.n_stages}] {event.title}"
        if event.kind == "start":
            print(f"{head} ...", file=self.stream, flush=True)
        elif event.kind == "advance":
            if self.bar is None:
                from tqdm import tqdm

                self.bar = tqdm(total=event.total, desc=f"  {event.stage}", leave=False, file=self.stream)
            self.bar.total = event.total
            self.bar.n = event.done
            self.bar.set_postfix_str(event.message, refresh=True)
        else:
            self._close_bar()
            state = "done" if event.kind == "done" else "FAILED"
            print(f"{head}: {state} in {event.seconds:.2f} s", file=self.stream, flush=True)


def _json(run: DemoRun) -> dict[str, Any]:
    net = run.results["engine"].data if "engine" in run.results else {}
    markings, fired = net.get("markings", []), [None, *net.get("fired", [])]
    return {
        "net": net.get("net"),
        "places": net.get("places"),
        "transitions": net.get("transitions"),
        "steps": [{"fired": t, "marking": m} for t, m in zip(fired, markings, strict=True)],
        "stages": [{"name": t.name, "title": t.title, "seconds": round(t.seconds, 4)} for t in run.timings],
        "seconds": round(run.seconds, 4),
        "report": str(run.report.html) if run.report else None,
        "markdown": str(run.report.markdown) if run.report else None,
    }


def run(args: argparse.Namespace) -> int:
    from ..experiments.base import check_seed, locked_out

    check_seed(args.seed)  # before the first stage, as every experiment does
    progress = StepPrinter() if sys.stderr.isatty() and not args.json else None
    with locked_out(args.out):  # a second demo into the same folder is refused while this one writes
        result = run_demo(Path(args.out), task=args.task, seed=args.seed, video=not args.no_video,
                          engine=args.engine, world=args.world, camera=args.camera, progress=progress)
    if args.json:
        from .main import print_json

        print_json(_json(result))
        return 0
    print("\n".join(result.summary_lines()))
    stages = ", ".join(f"{t.name} {t.seconds:.2f} s" for t in result.timings)
    print(f"Stages: {stages}; total {result.seconds:.1f} s")
    if result.report is not None:
        print(f"Report: {result.report.html}  (markdown: {result.report.markdown})")
    return 0
