"""``petri-imitation check``: answer CTL/LTL/reachability queries on a PNML net."""

from __future__ import annotations

import argparse
from typing import Any

from ..petrinet.errors import PetriNetError


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "check",
        help="check CTL/LTL properties of a net (readable queries, MCC XML files, task checks)",
        description=(
            "Check properties of NET.pnml in its initial marking, exactly, on the reachability "
            "graph: a query in the readable syntax (--formula), every formula of an MCC property "
            "file (--mcc), or the ready-made task-net checks (--task-checks). Each answer comes "
            "with a witness or counterexample. See docs/properties.md."
        ),
    )
    parser.add_argument("net", metavar="NET.pnml", help="the net (PNML)")
    what = parser.add_mutually_exclusive_group(required=True)
    what.add_argument("--formula", metavar="QUERY", help='a query, e.g. "AG EF (p7 + p8 >= 3)"')
    what.add_argument("--mcc", metavar="FILE.xml", help="an MCC property file")
    what.add_argument("--task-checks", action="store_true",
                      help="goal reachability, deadlocks, conservation, dead places; on a Petri Net Plans plan "
                           "(places init and goal): goal on every path, deadlock before goal, safe, concurrent actions")
    parser.add_argument("--max-states", type=int, default=10_000_000, help="state limit (default 10,000,000)")
    parser.add_argument("--max-seconds", type=float, default=None, help="time limit of the exploration, seconds")
    parser.add_argument("--deadlock", choices=("mcc", "stutter", "maximal"), default="mcc",
                        help="reading of dead markings (default: the MCC's rule)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--goal", metavar="SPEC", default=None,
                        help="the 'goal' of formulas and task checks: 'final' (the file's final marking, as pm4py "
                             "writes it) or 'p1=1, p2=0'")
    from .common import add_net_arguments

    add_net_arguments(parser)
    from .analyze import add_engine_argument
    from .common import add_memory_argument

    add_engine_argument(parser)
    add_memory_argument(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..logic import Checker
    from ..pnml.goals import set_goal
    from .common import check_limits, load_net, report_memory_stop

    check_limits(args)
    net = load_net(args)
    if args.goal is not None:
        set_goal(net, args.goal)
    from .analyze import engine_memory_bytes

    checker = Checker(net, max_states=args.max_states, max_seconds=args.max_seconds,
                      deadlock=args.deadlock, on_the_fly=args.formula is not None,
                      engine=args.engine, max_bytes=engine_memory_bytes(args))
    try:
        results = _results(args, net, checker)
    except MemoryError:  # the explicit engine under --max-memory: the same incomplete answer as analyze's
        from ..logic import CheckResult, parse
        from ..logic.formulas import Const

        what = parse(args.formula) if args.formula is not None else Const(True)
        results = {"formula" if args.formula is not None else "checks": CheckResult(
            what, None, False, None, "", 0, stop_reason="max_memory", engine="explicit",
            engine_reason=checker.choice.reason)}
    stopped = next((r for r in results.values() if r.stop_reason == "max_memory"), None)
    if stopped is not None:
        report_memory_stop("check", stopped.engine, args.max_memory)
    nothing = {k: (r.stop_reason or "")[len(NOTHING):] for k, r in results.items()
               if r.verdict is None and (r.stop_reason or "").startswith(NOTHING)}
    engine = checker.choice
    if args.json:
        _print_json(net.id, engine, results, nothing)
    else:
        _print_text(engine, results, nothing)
    unknown = [k for k, r in results.items() if r.verdict is None and k not in nothing]
    return EXIT_INCOMPLETE if unknown else 0


def _results(args: argparse.Namespace, net: Any, checker: Any) -> dict[str, Any]:
    """The results of what ``args`` asks: one formula, an MCC file's formulas, or the task checks."""
    from ..logic import read_mcc_properties
    from ..logic.pnp import is_pnp_plan, pnp_checks
    from ..logic.task_checks import task_checks

    if args.formula is not None:
        from ..logic import FormulaSyntaxError

        try:
            return {"formula": checker.check(args.formula)}
        except FormulaSyntaxError as error:
            import sys

            print(error.pointer(), file=sys.stderr)  # the query with a caret under the column
            raise
    if args.mcc is not None:
        from .common import progress

        properties = read_mcc_properties(args.mcc)
        return {prop.id: checker.check(prop.formula)
                for prop in progress(properties, total=len(properties), desc="formulas")}
    if is_pnp_plan(net):
        return pnp_checks(net, checker=checker)
    return task_checks(net, checker=checker)


#: ``stop_reason`` prefix of a task check with nothing to check (no goal, no block).
NOTHING = "nothing to check: "

#: Exit status of ``check`` and ``analyze`` when a limit (``--max-states``, ``--max-seconds``,
#: ``--max-memory``) stopped the exploration before an answer was known.
EXIT_INCOMPLETE = 3


def _verdict_text(r: Any, nothing: str | None) -> str:
    """One verdict in words: the value, ``nothing to check: why``, or ``unknown (why)``."""
    if nothing is not None:
        return f"nothing to check ({nothing})"
    if r.verdict is None:
        return f"unknown: a limit stopped the exploration first ({r.stop_reason})"
    return str(r.verdict).lower() if isinstance(r.verdict, bool) else str(r.verdict)


def _print_json(net_id: str, engine: Any, results: dict[str, Any], nothing: dict[str, str]) -> None:
    """One JSON object: verdicts, witnesses, which engine answered each and why."""
    from .main import print_json

    print_json({
        "net": net_id,
        "engine": engine.engine,
        "engine_reason": engine.reason,
        "results": {k: r.verdict for k, r in results.items()},
        "witnesses": {k: (r.witness.to_dict() if r.witness else None) for k, r in results.items()},
        "complete": {k: r.complete for k, r in results.items()},
        "engines": {k: r.engine for k, r in results.items()},
        "engine_reasons": {k: r.engine_reason for k, r in results.items() if r.engine != engine.engine},
        "stop_reasons": {k: r.stop_reason for k, r in results.items() if r.verdict is None and k not in nothing},
        "nothing_to_check": nothing,
        "n_states": max((r.n_states for r in results.values()), default=0),
    })


def _print_text(engine: Any, results: dict[str, Any], nothing: dict[str, str]) -> None:
    """One line per verdict, its witness indented under it; the engine that answered last."""
    for key, r in results.items():
        label = str(r.formula) if key == "formula" else key
        print(f"{label}: {_verdict_text(r, nothing.get(key))}")
        if r.engine != engine.engine:
            print(f"    answered by the {r.engine} engine: {r.engine_reason}")
        if r.witness is not None and key not in nothing:
            for line in _describe(r.witness):
                print(f"    {line}")
    print(f"engine: {engine.engine} ({engine.reason})")


def _describe(w: Any, depth: int = 0) -> list[str]:
    out = []
    if w.note:
        out.append(w.note)
    if w.kind in ("path", "lasso"):
        out.append("firing sequence: " + (" ".join(w.transitions) if w.transitions else "(none)"))
        out.append(f"reaching: {w.markings[-1]}")
    if w.kind == "lasso":
        if w.cycle_transitions:
            out.append("then forever: " + " ".join(w.cycle_transitions))
        else:
            out.append("then it stays in that dead marking" if not w.ends else "and the path ends there")
    if w.kind == "marking" and w.markings:
        out.append(f"marking: {w.markings[-1]}")
    if w.details.get("never_marked"):
        out.append("never marked: " + ", ".join(w.details["never_marked"]))
    if w.then is not None and depth < 3:
        out.extend("  " + line for line in _describe(w.then, depth + 1))
    return out


__all__ = ["register", "run", "PetriNetError", "EXIT_INCOMPLETE"]
