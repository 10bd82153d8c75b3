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
    from .common import add_memory_argument

    add_memory_argument(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..logic import Checker, read_mcc_properties
    from ..logic.pnp import is_pnp_plan, pnp_checks
    from ..logic.task_checks import task_checks
    from ..pnml.goals import set_goal
    from .common import check_limits, load_net

    check_limits(args)
    net = load_net(args)
    if args.goal is not None:
        set_goal(net, args.goal)
    checker = Checker(net, max_states=args.max_states, max_seconds=args.max_seconds,
                      deadlock=args.deadlock, on_the_fly=args.formula is not None)
    if args.formula is not None:
        from ..logic import FormulaSyntaxError

        try:
            results = {"formula": checker.check(args.formula)}
        except FormulaSyntaxError as error:
            import sys

            print(error.pointer(), file=sys.stderr)  # the query with a caret under the column
            raise
    elif args.mcc is not None:
        from .common import progress

        properties = read_mcc_properties(args.mcc)
        results = {
            prop.id: checker.check(prop.formula)
            for prop in progress(properties, total=len(properties), desc="formulas")
        }
    elif is_pnp_plan(net):
        results = pnp_checks(net, checker=checker)
    else:
        results = task_checks(net, checker=checker)
    if args.json:
        from .main import print_json

        payload: dict[str, Any] = {
            "net": net.id,
            "results": {k: r.verdict for k, r in results.items()},
            "witnesses": {k: (r.witness.to_dict() if r.witness else None) for k, r in results.items()},
            "complete": {k: r.complete for k, r in results.items()},
            "n_states": max((r.n_states for r in results.values()), default=0),
        }
        print_json(payload)
    else:
        for key, r in results.items():
            verdict = "unknown (state space not fully explored: " + str(r.stop_reason) + ")" \
                if r.verdict is None else str(r.verdict).lower() if isinstance(r.verdict, bool) else str(r.verdict)
            label = str(r.formula) if key == "formula" else key
            print(f"{label}: {verdict}")
            if r.witness is not None:
                for line in _describe(r.witness):
                    print(f"    {line}")
    return 0 if all(r.verdict is not None for r in results.values()) else 3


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


__all__ = ["register", "run", "PetriNetError"]
