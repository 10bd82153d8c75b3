"""``petri-imitation analyze``: state space and behavioural properties of a PNML net."""

from __future__ import annotations

import argparse
from typing import Any

__all__ = ["register", "run", "add_engine_argument", "engine_memory_bytes"]

_ORDER = [
    ("places", "places"), ("transitions", "transitions"), ("arcs", "arcs"),
    ("states", "reachable markings"), ("edges", "reachability graph edges"),
    ("complete", "state space complete"), ("bounded", "bounded"), ("safe", "safe (1-bounded)"),
    ("max_tokens_in_place", "max tokens in a place"), ("max_tokens_in_marking", "max tokens in a marking"),
    ("deadlock_reachable", "deadlock reachable"), ("dead_markings", "dead markings"),
    ("quasi_live", "quasi-live (L1)"), ("live", "live (L4)"), ("reversible", "reversible"),
    ("stable_marking", "some place stable"), ("p_semiflows", "minimal P-semiflows"),
    ("t_semiflows", "minimal T-semiflows"),
]


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "analyze",
        help="state space and behavioural properties of a net (deadlock, liveness, bounds, ...)",
        description=(
            "Decide boundedness (state equation LP, then coverability), explore the reachability "
            "graph within the limits and report its size, deadlocks, dead transitions, liveness, "
            "reversibility, stable places, bounds and semiflow counts. Unbounded figures are 'inf'; "
            "figures the limits kept from being known are null (JSON) or 'unknown'."
        ),
    )
    parser.add_argument("net", metavar="NET.pnml", help="the net to analyse")
    from .common import add_net_arguments

    add_net_arguments(parser)
    parser.add_argument("--max-states", type=int, default=10_000_000, metavar="N",
                        help="explore at most N states (default 10,000,000)")
    parser.add_argument("--max-seconds", type=float, default=None, metavar="S",
                        help="stop exploring after about S seconds")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    from .common import add_memory_argument

    add_engine_argument(parser)

    add_memory_argument(parser)
    parser.set_defaults(func=run)


def add_engine_argument(parser: argparse.ArgumentParser) -> None:
    """``--engine auto|explicit|symbolic`` (default auto), shared by ``analyze`` and ``check``."""
    parser.add_argument("--engine", choices=("auto", "explicit", "symbolic"), default="auto",
                        help="explicit: every marking stored; symbolic: decision diagrams (safe nets); "
                             "auto (default): chosen from the structure and short trials; the JSON says which "
                             "answered and why")


def engine_memory_bytes(args: argparse.Namespace) -> int | None:
    """The resident size (bytes) past which an engine stops with ``stop_reason: "max_memory"``:
    nine tenths of ``--max-memory``, so that it stops before the process limit is hit."""
    mb = getattr(args, "max_memory", None)
    return None if mb is None else int((mb << 20) * 0.9)


def _text(value: object) -> str:
    if value is None:
        return "unknown"
    if value is True:
        return "yes"
    if value is False:
        return "no"
    return str(value)


def run(args: argparse.Namespace) -> int:
    from ..analysis.properties import analysis_report
    from .common import busy, check_limits, load_net, report_memory_stop

    check_limits(args)
    net = load_net(args)  # within --max-memory: main() sets the limit around every command
    with busy(f"analyze {net.id}"):  # a status line on a terminal past a second; nothing when piped
        report = analysis_report(net, max_states=args.max_states, max_seconds=args.max_seconds,
                                 engine=args.engine, max_bytes=engine_memory_bytes(args))
    if args.json:
        from .main import print_json

        print_json(report)
    else:
        _print_report(report)
    from .check import EXIT_INCOMPLETE

    if report.get("stop_reason") == "max_memory":
        report_memory_stop("analyze", report.get("engine"), args.max_memory)
    return EXIT_INCOMPLETE if report.get("stop_reason") in LIMITS else 0


#: The ``stop_reason`` values of a limit: ``analyze`` then exits with status 3, as ``check`` does.
LIMITS = ("max_states", "max_seconds", "max_memory")


def _print_unbounded(report: dict[str, Any]) -> None:
    """Unbounded places with their pumps, and why figures stayed unknown."""
    if report.get("unbounded_places"):
        print(f"  unbounded places             {', '.join(report['unbounded_places'])}")
        for place, witness in (report.get("unbounded_witnesses") or {}).items():
            print(f"  pump for {place}: fire {' '.join(witness['prefix']) or '(nothing)'}, "
                  f"then repeat {' '.join(witness['pump'])}")
    for key in ("deadlock_reason", "live_reason", "unbounded_places_reason"):
        if report.get(key):
            print(f"  note: {report[key]}")


def _print_report(report: dict[str, Any]) -> None:
    """The report as aligned text lines, witnesses and limits included."""
    print(f"net {report['net']}")
    print(f"  {'engine':28s} {report.get('engine')} ({report.get('engine_reason')})")
    for key, label in _ORDER:
        print(f"  {label:28s} {_text(report.get(key))}")
    if not report["complete"] and report.get("stop_reason"):
        print(f"  stopped by {report['stop_reason']} after {report['states_found']} states")
    if report.get("stopped_in"):
        print(f"  the time limit stopped       {report['stopped_in']}")
    _print_unbounded(report)
    if report.get("deadlock_witness") is not None:
        print(f"  a deadlock after             {' '.join(report['deadlock_witness']) or '(the start)'}")
    if report.get("dead_transitions"):
        print(f"  dead transitions             {', '.join(report['dead_transitions'])}")
    if report.get("non_live_transitions"):
        print(f"  non-live transitions         {', '.join(report['non_live_transitions'])}")
    if report.get("stable_places"):
        print(f"  stable places                {', '.join(f'{p}={v}' for p, v in report['stable_places'].items())}")
    print(f"  seconds                      {report['seconds']:.3f}")
