"""``petri-imitation search``: a firing sequence from a marking to a goal."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from ..analysis.errors import AnalysisError
from ..analysis.goals import parse_marking_spec
from ..analysis.search import (
    DEFAULT_MAX_STATES,
    all_shortest_firing_sequences,
    cheapest_firing_sequence,
    shortest_firing_sequence,
)

if TYPE_CHECKING:
    from ..petrinet import PetriNet


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "search",
        help="find a firing sequence that reaches a goal",
        description=(
            "Find a shortest (or, with --costs, cheapest) firing sequence from the initial "
            "marking (or --from) to a goal. The goal is a comma-separated conjunction "
            "'p3=1, p4>=2' (ops = != < <= > >=) or a full vector '(0,0,0,0,1)'. "
            "Unreachable goals come with a proof: the state equation has no solution, or "
            "every reachable marking was explored."
        ),
    )
    parser.add_argument("net", help="PNML file (or TINA .net, LoLA)")
    from .common import add_net_arguments

    add_net_arguments(parser)
    parser.add_argument("--goal", required=True, metavar="SPEC",
                        help="goal: 'p3=1, p4>=2', '(0,0,1)', or 'final' (the file's final marking, as in pm4py)")
    parser.add_argument("--from", dest="start", metavar="SPEC",
                        help="start marking: 'p1=1, p2=1' (unlisted places 0) or '(1,1,0)'; default mu0")
    parser.add_argument("--all-shortest", action="store_true", help="list every shortest sequence")
    parser.add_argument("--costs", metavar="T=C,...", help="transition costs, e.g. t1=2,t2=1 (others 1)")
    parser.add_argument("--max-states", type=int, default=DEFAULT_MAX_STATES, metavar="N",
                        help=f"state limit (default {DEFAULT_MAX_STATES})")
    parser.add_argument("--max-seconds", type=float, default=None, metavar="S", help="time limit in seconds")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    from .common import add_memory_argument

    add_memory_argument(parser)
    parser.set_defaults(func=run)


def _parse_costs(text: str, net: PetriNet) -> dict[str, float]:
    costs: dict[str, float] = {}
    for item in text.split(","):
        if not item.strip():
            continue
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep:
            raise AnalysisError(f"--costs: expected 'transition=cost', got {item.strip()!r}")
        if not net.is_transition(name):
            raise AnalysisError(f"--costs: unknown transition {name!r}")
        try:
            costs[name] = float(value)
        except ValueError:
            raise AnalysisError(f"--costs: cost of {name!r} is not a number: {value.strip()!r}") from None
    return costs


def _final_goal_spec(net: PetriNet, goal: str) -> str:
    """``goal`` itself, or for ``final`` the file's final marking written as ``'p=count, ...'``."""
    from ..pnml.goals import final_goal

    if goal.strip().lower() != "final":
        return goal
    return ", ".join(f"{place}={count}" for place, count in final_goal(net).items())


def run(args: argparse.Namespace) -> int:
    from .common import check_limits, load_net

    check_limits(args)
    net = load_net(args)
    args.goal = _final_goal_spec(net, args.goal)
    start = parse_marking_spec(net, args.start) if args.start is not None else net.initial_marking
    limits = {"max_states": args.max_states, "max_seconds": args.max_seconds}
    if args.costs and args.all_shortest:
        raise AnalysisError("--costs and --all-shortest cannot be combined")
    from .common import busy

    with busy(f"search {net.id}"):  # a status line past a second, on a terminal only
        if args.costs:
            result = cheapest_firing_sequence(net, args.goal, start, costs=_parse_costs(args.costs, net), **limits)
        elif args.all_shortest:
            result = all_shortest_firing_sequences(net, args.goal, start, **limits)
        else:
            result = shortest_firing_sequence(net, args.goal, start, **limits)
    if args.json:
        from .main import print_json

        data = {"net": net.id, "goal": args.goal, "from": list(start.tokens), **result.to_dict()}
        if not args.all_shortest:
            data.pop("sequences")
            data.pop("sequences_complete")
        print_json(data)
        return 0
    print(f"net {net.id}: goal {args.goal} from {start}")
    if result.reachable:
        print(f"reachable: yes, length {result.length}" + (f", cost {result.cost:g}" if args.costs else ""))
        print(f"sequence: {' '.join(result.sequence or []) or '(empty: the start is a goal marking)'}")
        print(f"reaches: {result.markings[-1]}   {result.markings[-1].named()}")
        if args.all_shortest:
            more = "" if result.sequences_complete else " (list cut at the limit)"
            print(f"all shortest sequences ({len(result.sequences)}{more}):")
            for seq in result.sequences:
                print(f"  {' '.join(seq) or '(empty)'}")
    elif result.reachable is False:
        why = ("the state equation has no non-negative solution, checked exactly"
               if result.proof == "state_equation"
               else f"all {result.states_explored} reachable markings explored")
        print(f"reachable: no ({why})")
    else:
        print(f"reachable: unknown (stopped by {result.stop_reason} after "
              f"{result.states_explored} markings)")
    return 0
