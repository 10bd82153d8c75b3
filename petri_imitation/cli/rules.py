"""``petri-imitation rules``: add execution rules to a PNP plan, each verified before it is accepted."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "rules",
        help="add execution rules (PNP's '*if* C *during* A *do* R; ending') to a plan, verified",
        description=(
            "Add the rules of RULES.er (PNP's syntax; endings fail_plan, restart_plan, restart_action, "
            "skip_action) or RULES.py (a RULES list of Rule objects or net -> net callables) to the PNP "
            "plan NET.pnml. Each rule is verified first: the net stays bounded, the plan's old runs "
            "stay possible, the goal stays reachable from every reachable marking, no new dead marking "
            "besides the goal, the P-semiflows hold. A refused rule is named with the check and a "
            "witness firing sequence; the exit status is then 1 and nothing is written."
        ),
    )
    parser.add_argument("net", help="a PNP plan (JARP or ISO PNML), e.g. from 'plan --pnp'")
    parser.add_argument("rules", help="RULES.er or RULES.py")
    parser.add_argument("--out", required=True, metavar="NET2.pnml", help="where to write the plan with the rules")
    from .common import add_net_arguments

    add_net_arguments(parser)
    parser.add_argument("--max-states", type=int, default=100_000, metavar="N", help="state limit per exploration")
    parser.add_argument("--max-seconds", type=float, default=30.0, metavar="S", help="time limit per exploration")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import sys

    from ..pnml import dump, report_of
    from ..pnml.jarp import dump_jarp
    from ..rules import add_rules, read_rules
    from .common import check_limits, load_net

    check_limits(args)
    net = load_net(args)
    rules = read_rules(args.rules)
    result = add_rules(net, rules, max_states=args.max_states, max_seconds=args.max_seconds)
    if result.accepted:
        report = report_of(net)
        if report is not None and report.dialect == "JARP PNML":
            dump_jarp(result.net, args.out)
        else:
            dump(result.net, args.out)
    if args.json:
        from .main import print_json

        print_json({"net": net.id, "accepted": result.accepted, "out": args.out if result.accepted else None,
                    "rules": [v.to_dict() for v in result.verdicts],
                    "places": len(result.net.place_ids), "transitions": len(result.net.transition_ids)})
        return 0 if result.accepted else 1
    for k, verdict in enumerate(result.verdicts, 1):
        if verdict.accepted:
            print(f"rule {k} accepted: {verdict.describe()}")
            continue
        check = verdict.refused_by
        assert check is not None
        print(f"rule {k} REFUSED: {verdict.describe()}", file=sys.stderr)
        print(f"    {check.name}: {check.detail}", file=sys.stderr)
        if check.sequence:
            print(f"    witness ({check.start} marking): {' -> '.join(verdict.witness_names())}", file=sys.stderr)
        if check.witness is not None:
            print(f"    at: {check.witness}", file=sys.stderr)
    if result.accepted:
        print(f"wrote {args.out}: {len(result.net.place_ids)} places, {len(result.net.transition_ids)} transitions")
        return 0
    print("nothing written: a rule was refused", file=sys.stderr)
    return 1
