"""``petri-imitation reachability``: a picture of the reachability graph or tree of a net."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from .render import add_drawing_options, drawn_with_notes, report

if TYPE_CHECKING:
    from ..analysis import ReachabilityGraph, ReachabilityTree

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "reachability",
        help="draw the reachability graph (or tree) of a net to .svg, .png or .dot",
        description=(
            "Explore the markings reachable from the initial marking of a PNML net and draw them, "
            "written as in the thesis, (1, 1, 0, 0, 0): the initial marking highlighted, dead "
            "markings marked, edges labelled by transitions. --tree draws the reachability tree "
            "of thesis figure 3.3 (terminal and repeated leaves, dotted lines to repeated nodes)."
        ),
    )
    parser.add_argument("net", metavar="NET.pnml", help="the net to explore")
    from .common import add_net_arguments

    add_net_arguments(parser)
    add_drawing_options(parser)
    parser.add_argument("--tree", action="store_true", help="draw the reachability tree instead of the graph")
    parser.add_argument("--max-states", type=int, default=None, metavar="N",
                        help="explore at most N states (tree: nodes) and draw them, marked incomplete; "
                             "without it a state space bigger than --max-nodes is refused")
    parser.add_argument("--named", action="store_true", help="write markings by name, {p1: 1, p2: 1}")
    from .common import add_memory_argument

    add_memory_argument(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..drawing import reachability_object, render
    from .common import check_limits, load_net

    check_limits(args)
    net = load_net(args)
    max_states = args.max_states
    if max_states is not None and args.max_nodes is not None and max_states > args.max_nodes:
        # more states than --max-nodes cannot be drawn anyway: explore one past it, so that a
        # bigger state space is refused after max_nodes + 1 states instead of max_states
        max_states = None
    from .common import busy

    with busy(f"reachability {net.id}"):  # a status line past a second, on a terminal only
        obj = reachability_object(net, tree=args.tree, max_nodes=args.max_nodes, max_states=max_states)
        result = drawn_with_notes(
            lambda: render(obj, args.output, engine=args.engine, named=args.named, max_nodes=args.max_nodes,
                           write_dot=args.dot)
        )
    from ..analysis import ReachabilityTree

    summary, text = _tree_summary(obj, net.id) if isinstance(obj, ReachabilityTree) else _graph_summary(obj, net.id)
    if not obj.complete:
        text += " (INCOMPLETE: --max-states stopped the exploration)"
    if args.json:
        report(result, True, {"net": net.id, **summary})
    else:
        print(text)
        report(result, False)
    return 0


def _tree_summary(tree: ReachabilityTree, net_id: str) -> tuple[dict[str, Any], str]:
    """The JSON summary and the one-line text of a reachability tree."""
    leaves = [n for n in tree.nodes if n.kind in ("terminal", "repeated")]
    terminal = [str(n.marking) for n in leaves if n.kind == "terminal"]
    repeated = [str(n.marking) for n in leaves if n.kind == "repeated"]
    summary = {"kind": "tree", "nodes": len(tree.nodes), "terminal": terminal, "repeated": repeated}
    text = (f"reachability tree of {net_id}: {len(tree.nodes)} nodes; terminal "
            f"{', '.join(terminal) or 'none'}; repeated {', '.join(repeated) or 'none'}")
    return summary, text


def _graph_summary(graph: ReachabilityGraph, net_id: str) -> tuple[dict[str, Any], str]:
    """The JSON summary and the one-line text of a reachability graph."""
    dead = [str(graph.marking(i)) for i in graph.dead_states()]
    initial = str(graph.marking(0))
    summary = {"kind": "graph", "states": graph.n_states, "edges": graph.n_edges, "dead": dead, "initial": initial}
    text = (f"reachability graph of {net_id}: {graph.n_states} states, {graph.n_edges} edges; "
            f"initial {initial}; dead {', '.join(dead) or 'none'}")
    return summary, text
