"""``petri-imitation convert``: a net in another tool's format (ISO PNML, PIPE, TINA, LoLA)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction) -> None:
    from ..pnml.formats import FORMATS

    parser = subparsers.add_parser(
        "convert",
        help="write a net as ISO PNML, PIPE PNML, TINA .net or LoLA",
        description=(
            "Read NET (PNML in any dialect: ISO, PIPE, JARP / Petri Net Plans, pm4py, SNAKES; "
            "TINA .net; LoLA) and write it as ISO PNML (pnml), PIPE's dialect (pipe, opens in PIPE's "
            "editor), TINA's .net text (tina) or LoLA's net format (lola). Places, transitions, arc "
            "weights and the initial marking are kept exactly. See docs/formats.md."
        ),
    )
    parser.add_argument("net", metavar="NET", help="the net file (.pnml, .xml, .net, .lola)")
    parser.add_argument("--to", required=True, choices=FORMATS, help="the format to write")
    parser.add_argument("-o", "--output", metavar="FILE", default=None,
                        help="file to write (default: standard output)")
    parser.add_argument("--from", dest="source_format", choices=FORMATS, default=None,
                        help="the format of NET (default: from its suffix or first bytes)")
    from .common import add_net_arguments

    add_net_arguments(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..pnml.formats import dumps_net, meta_lost_by, read_net, write_net

    net, report = read_net(args.net, fmt=args.source_format, net_id=args.net_choice, strict=args.strict)
    if report:
        print(f"{args.net}: {report.summary()}", file=sys.stderr)
    if args.verbose:
        for line in report.details:
            print(f"    {line}", file=sys.stderr)
    lost = meta_lost_by(net, args.to)
    if lost:
        print(f"warning: the {args.to} format cannot hold {'; '.join(lost)}: they are not written "
              "(--to pnml keeps them)", file=sys.stderr)
    if args.output is None:
        sys.stdout.buffer.write(dumps_net(net, args.to))
        sys.stdout.flush()
        return 0
    path = write_net(net, args.to, Path(args.output))
    print(f"wrote {path} ({args.to}: {net.n_places} places, {net.n_transitions} transitions, "
          f"{len(net.arcs)} arcs)", file=sys.stderr)
    return 0
