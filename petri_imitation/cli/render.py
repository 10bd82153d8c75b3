"""``petri-imitation render``: a picture of a net (``.svg``, ``.png`` or ``.dot``)."""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Callable
from typing import Any

from ..drawing import DEFAULT_MAX_NODES, GraphvizMissingWarning, RenderResult

__all__ = ["register", "run", "add_drawing_options", "drawn_with_notes", "result_json"]


def add_drawing_options(parser: argparse.ArgumentParser) -> None:
    """The options shared by ``render`` and ``reachability``."""
    parser.add_argument("-o", "--output", required=True, metavar="FILE",
                        help="picture to write: .svg, .png or .dot (the suffix chooses the format)")
    parser.add_argument("--engine", choices=("auto", "dot", "builtin"), default="auto",
                        help="layout: Graphviz dot, the built-in layered layout, or dot when installed (default)")
    parser.add_argument("--max-nodes", type=int, default=DEFAULT_MAX_NODES, metavar="N",
                        help=f"refuse to draw more than N nodes (default {DEFAULT_MAX_NODES})")
    parser.add_argument("--dot", action="store_true",
                        help="also write the DOT text beside the picture (FILE with the suffix .dot), e.g. to lay "
                             "it out later with Graphviz; only FILE is written otherwise")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "render",
        help="draw a Petri net to .svg, .png or .dot",
        description=(
            "Draw the net of a PNML file: places as circles with their tokens, transitions as bars, "
            "arc weights above 1, names, meanings and capacities as labels. Uses Graphviz dot when "
            "installed, else a built-in layout. Writes only FILE (--dot: the .dot text beside it too)."
        ),
    )
    parser.add_argument("net", metavar="NET.pnml", help="the net to draw")
    from .common import add_net_arguments

    add_net_arguments(parser)
    add_drawing_options(parser)
    parser.set_defaults(func=run)


def drawn_with_notes(draw: Callable[[], RenderResult]) -> RenderResult:
    """Call ``draw``; say on stderr when the built-in layout stood in for Graphviz."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", GraphvizMissingWarning)
        result = draw()
    for message in dict.fromkeys(str(w.message) for w in caught if issubclass(w.category, GraphvizMissingWarning)):
        print(message, file=sys.stderr)
    return result


def result_json(result: RenderResult) -> dict[str, Any]:
    return {
        "output": str(result.path),
        "format": result.format,
        "engine": result.engine,
        "nodes": result.n_nodes,
        "complete": result.complete,
        "dot": str(result.dot_path) if result.dot_path else None,
        "graphviz_missing": result.graphviz_missing,
    }


def report(result: RenderResult, as_json: bool, extra: dict[str, Any] | None = None) -> None:
    if as_json:
        from .main import print_json

        print_json({**(extra or {}), **result_json(result)})
        return
    how = {"dot": "Graphviz dot", "builtin": "built-in layout", "none": "DOT text"}[result.engine]
    print(f"wrote {result.path} ({result.format}, {how}, {result.n_nodes} nodes)")
    if result.dot_path:
        print(f"wrote {result.dot_path} (DOT text; lay it out later with: dot -Tsvg {result.dot_path})")


def run(args: argparse.Namespace) -> int:
    from ..drawing import render_net
    from .common import load_net

    net = load_net(args)
    result = drawn_with_notes(
        lambda: render_net(net, args.output, engine=args.engine, max_nodes=args.max_nodes, write_dot=args.dot)
    )
    report(result, args.json, {"net": net.id})
    return 0
