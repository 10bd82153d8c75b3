"""``petri-imitation plan``: a plan net from a PDDL problem or a PNPgen plan file."""

from __future__ import annotations

import argparse
import time


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "plan",
        help="solve a PDDL problem (or read a PNPgen plan file) and write the plan as a net",
        description=(
            "Solve DOMAIN.pddl PROBLEM.pddl with unified-planning (default planner pyperplan-opt, "
            "optimal) and write the plan as a net: a task net of object states for block-stacking "
            "domains (as learned nets are), else the plan's actions over ground-fact places; "
            "--domain-net writes every ground action instead, --pnp PNP's plan form in JARP PNML. "
            "With one file (.plan, .cplan, .pddlout in PNPgen's notation) the PNP net of that plan."
        ),
    )
    parser.add_argument("files", nargs="+", metavar="FILE",
                        help="DOMAIN.pddl PROBLEM.pddl, or one PNPgen plan file")
    parser.add_argument("--out", required=True, metavar="NET.pnml", help="where to write the net")
    parser.add_argument("--planner", default=None, metavar="NAME",
                        help="unified-planning engine: pyperplan-opt (default), pyperplan, fast-downward, ...")
    form = parser.add_mutually_exclusive_group()
    form.add_argument("--pnp", action="store_true", help="PNP's plan form (start/exec/end places), JARP PNML")
    form.add_argument("--domain-net", action="store_true", help="the whole grounded domain as the net")
    form.add_argument("--facts", action="store_true", help="ground-fact places even for block stacking")
    parser.add_argument("--max-seconds", type=float, default=None, metavar="S", help="planner time limit")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..planning import PlanningError
    from ..planning.build import plan_from_file, plan_from_pddl, write_planned
    from ..planning.pddl import DEFAULT_PLANNER

    start = time.perf_counter()
    if len(args.files) == 1:
        if args.planner or args.domain_net or args.facts:
            raise PlanningError("--planner, --domain-net and --facts need DOMAIN.pddl PROBLEM.pddl")
        planned = plan_from_file(args.files[0])
    elif len(args.files) == 2:
        form = "pnp" if args.pnp else "domain" if args.domain_net else "facts" if args.facts else "auto"
        planned = plan_from_pddl(args.files[0], args.files[1], planner=args.planner or DEFAULT_PLANNER,
                                 form=form, max_seconds=args.max_seconds)
    else:
        raise PlanningError(f"expected DOMAIN.pddl PROBLEM.pddl or one plan file, got {len(args.files)} files")
    write_planned(planned, args.out)
    planned.times["total"] = time.perf_counter() - start
    summary = planned.summary()
    summary["out"] = args.out
    if args.json:
        from .main import print_json

        print_json(summary)
        return 0
    net = summary["net"]
    print(f"plan of {summary['length']} steps" + (f" by {summary['planner']}" if summary["planner"] else "")
          + (" (optimal)" if summary["optimal"] else ""))
    for k, step in enumerate(summary["plan"], 1):
        print(f"  {k:3d}. {step}")
    print(f"wrote {args.out}: {summary['form']} net {net['id']}, {net['places']} places, "
          f"{net['transitions']} transitions, in {planned.times['total']:.2f} s")
    return 0
