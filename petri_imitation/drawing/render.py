"""Pictures of nets, reachability graphs and trees as files: ``.svg``, ``.png`` or ``.dot``.

Graphviz's ``dot`` lays the picture out when it is installed; otherwise the
built-in layered layout (:mod:`.layout`) draws it, the DOT text is written beside
the picture so that it can be laid out later, and a
:class:`~.errors.GraphvizMissingWarning` says how to get Graphviz.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from ..analysis import ReachabilityGraph, ReachabilityTree, reachability_graph, reachability_tree
from ..analysis.reachability import DEFAULT_MAX_STATES
from ..files import write_bytes_atomic
from ..petrinet.net import PetriNet
from .dot import figure_to_dot
from .errors import GRAPHVIZ_HINT, DrawingError, GraphvizMissingWarning
from .layout import layout_figure
from .model import DEFAULT_MAX_NODES, Figure, figure_of

__all__ = [
    "Engine", "RenderResult", "find_dot", "draw", "to_svg", "render",
    "render_net", "render_reachability", "reachability_object", "write_atomic", "FORMATS",
]

Engine = Literal["auto", "dot", "builtin"]
Drawable = PetriNet | ReachabilityGraph | ReachabilityTree

#: Output format for each file suffix.
FORMATS = {".svg": "svg", ".png": "png", ".dot": "dot"}

#: Pixels per inch of PNGs laid out by Graphviz (the built-in engine uses the same).
PNG_DPI = 144

MISSING_MESSAGE = "Graphviz 'dot' not found; used the built-in layout. " + GRAPHVIZ_HINT


@dataclass(frozen=True)
class RenderResult:
    """What :func:`render` wrote.

    Attributes
    ----------
    path : Path
        The picture (or DOT text) written.
    format : str
        ``"svg"``, ``"png"`` or ``"dot"``.
    engine : str
        ``"dot"`` (Graphviz), ``"builtin"``, or ``"none"`` for DOT text.
    n_nodes : int
        Nodes drawn (places and transitions, states, or tree nodes).
    complete : bool
        False when the graph or tree drawn is only part of the state space.
    dot_path : Path or None
        The DOT text written beside a picture drawn by the built-in layout.
    graphviz_missing : bool
        ``engine="auto"`` found no ``dot`` and fell back to the built-in layout.
    """

    path: Path
    format: str
    engine: str
    n_nodes: int
    complete: bool = True
    dot_path: Path | None = None
    graphviz_missing: bool = False


def find_dot() -> str | None:
    """Path of Graphviz's ``dot`` executable, or None when it is not on PATH."""
    return shutil.which("dot")


def write_atomic(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file in the same folder and ``os.replace``.

    A reader sees either the old file or the whole new one, never a part.
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        problem = "is a file, not a folder" if folder.exists() else "does not exist"
        raise DrawingError(f"cannot write {target}: folder {folder} {problem}")
    return write_bytes_atomic(target, data)


def _run_dot(executable: str, text: str, fmt: str, timeout_s: float) -> bytes:
    command = [executable, f"-T{fmt}"]
    if fmt == "png":
        command.append(f"-Gdpi={PNG_DPI}")
    try:
        done = subprocess.run(command, input=text.encode("utf-8"), capture_output=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        raise DrawingError(
            f"Graphviz dot did not finish within {timeout_s} s; raise timeout_s, draw a smaller "
            "object, or use engine='builtin'"
        ) from None
    except OSError as error:
        raise DrawingError(f"could not run Graphviz dot ({executable}): {error}") from None
    if done.returncode != 0 or not done.stdout:
        detail = done.stderr.decode("utf-8", "replace").strip().splitlines()
        raise DrawingError(
            f"Graphviz dot failed (exit {done.returncode}): {detail[0] if detail else 'no output'}"
        )
    return done.stdout


def _choose_engine(engine: str) -> tuple[str, str | None, bool]:
    """(engine used, dot executable, fell back) for ``engine``."""
    if engine not in ("auto", "dot", "builtin"):
        raise DrawingError(f"unknown engine {engine!r}; use 'auto', 'dot' or 'builtin'")
    if engine == "builtin":
        return "builtin", None, False
    executable = find_dot()
    if executable is None:
        if engine == "dot":
            raise DrawingError("Graphviz 'dot' not found on PATH. " + GRAPHVIZ_HINT)
        warnings.warn(MISSING_MESSAGE, GraphvizMissingWarning, stacklevel=4)
        return "builtin", None, True
    return "dot", executable, False


def _draw_figure(figure: Figure, fmt: str, engine: str, timeout_s: float) -> tuple[bytes, str, bool]:
    if fmt == "dot":
        return figure_to_dot(figure).encode("utf-8"), "none", False
    used, executable, fell_back = _choose_engine(engine)
    if used == "dot":
        assert executable is not None
        return _run_dot(executable, figure_to_dot(figure), fmt, timeout_s), "dot", False
    scene = layout_figure(figure)
    if fmt == "svg":
        from .svg import scene_to_svg

        return scene_to_svg(scene).encode("utf-8"), "builtin", fell_back
    from .raster import scene_to_png

    return scene_to_png(scene, dpi=PNG_DPI), "builtin", fell_back


def draw(
    obj: Drawable,
    format: str = "svg",
    *,
    engine: Engine = "auto",
    named: bool = False,
    max_nodes: int | None = DEFAULT_MAX_NODES,
    timeout_s: float = 60.0,
) -> bytes:
    """The picture of ``obj`` as bytes: ``format`` is ``"svg"``, ``"png"`` or ``"dot"``.

    Parameters
    ----------
    obj : PetriNet, ReachabilityGraph or ReachabilityTree
    format : {"svg", "png", "dot"}
    engine : {"auto", "dot", "builtin"}
        ``auto`` uses Graphviz when ``dot`` is on PATH and the built-in layout
        otherwise (with a :class:`GraphvizMissingWarning`); ``dot`` requires Graphviz.
    named : bool
        Markings by name (``{p1: 1, p2: 1}``) instead of vectors; graphs and trees only.
    max_nodes : int or None
        Refuse objects with more nodes (:class:`DrawingError`).
    timeout_s : float
        Seconds Graphviz may take.

    Examples
    --------
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> draw(thesis_example_net(), "svg", engine="builtin")[:5]
    b'<?xml'
    """
    if format not in ("svg", "png", "dot"):
        raise DrawingError(f"unknown picture format {format!r}; use 'svg', 'png' or 'dot'")
    figure = figure_of(obj, named=named, max_nodes=max_nodes)
    return _draw_figure(figure, format, engine, timeout_s)[0]


def to_svg(
    obj: Drawable,
    *,
    engine: Engine = "auto",
    named: bool = False,
    max_nodes: int | None = DEFAULT_MAX_NODES,
    timeout_s: float = 60.0,
) -> str:
    """The SVG text of ``obj`` (see :func:`draw`)."""
    return draw(obj, "svg", engine=engine, named=named, max_nodes=max_nodes, timeout_s=timeout_s).decode("utf-8")


def _format_of(path: Path) -> str:
    fmt = FORMATS.get(path.suffix.lower())
    if fmt is None:
        raise DrawingError(
            f"cannot tell the picture format of {path.name!r}: use a file name ending in .svg, .png or .dot"
        )
    return fmt


def render(
    obj: Drawable,
    path: str | os.PathLike,
    *,
    engine: Engine = "auto",
    named: bool = False,
    max_nodes: int | None = DEFAULT_MAX_NODES,
    timeout_s: float = 60.0,
    write_dot: bool | None = None,
) -> RenderResult:
    """Write the picture of ``obj`` to ``path``; the format comes from the suffix.

    ``.dot`` writes DOT text and never needs Graphviz. ``write_dot`` writes the DOT
    text beside an ``.svg``/``.png`` too (same name, suffix ``.dot``); None (the
    default) does so when the built-in layout drew the picture. Files are written
    atomically. See :func:`draw` for the other parameters.

    Raises
    ------
    DrawingError
        Unknown suffix or engine, too many nodes, Graphviz missing (``engine="dot"``) or failing.
    """
    target = Path(path)
    fmt = _format_of(target)
    figure = figure_of(obj, named=named, max_nodes=max_nodes)
    data, used, fell_back = _draw_figure(figure, fmt, engine, timeout_s)
    write_atomic(target, data)
    dot_path = None
    if fmt != "dot" and (write_dot or (write_dot is None and used == "builtin")):
        dot_path = write_atomic(target.with_suffix(".dot"), figure_to_dot(figure).encode("utf-8"))
    n_nodes = sum(1 for node in figure.nodes if node.kind != "start")
    complete = bool(getattr(obj, "complete", True))
    return RenderResult(target, fmt, used, n_nodes, complete, dot_path, fell_back)


def render_net(
    net: PetriNet,
    path: str | os.PathLike,
    *,
    engine: Engine = "auto",
    max_nodes: int | None = DEFAULT_MAX_NODES,
    timeout_s: float = 60.0,
    write_dot: bool | None = None,
) -> RenderResult:
    """Draw a net to ``path`` (``.svg``, ``.png`` or ``.dot``).

    Places are circles with their tokens as dots (a number above four), their
    name, meaning (``meta["state"]``) and capacity (``K=k``) beneath;
    transitions are black bars with their name and action (``meta["action"]``)
    beneath; arc weights above 1 label the arcs.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> result = render_net(thesis_example_net(), folder / "net.dot")
    >>> result.format, result.engine, result.n_nodes
    ('dot', 'none', 8)
    """
    if not isinstance(net, PetriNet):
        raise DrawingError(f"render_net draws a PetriNet, not a {type(net).__name__}")
    return render(net, path, engine=engine, max_nodes=max_nodes, timeout_s=timeout_s, write_dot=write_dot)


def reachability_object(
    net_or_graph: PetriNet | ReachabilityGraph | ReachabilityTree,
    *,
    tree: bool = False,
    max_nodes: int | None = DEFAULT_MAX_NODES,
    max_states: int | None = None,
) -> ReachabilityGraph | ReachabilityTree:
    """The graph (or, with ``tree``, the tree) to draw for ``net_or_graph``.

    A net is explored here. Without ``max_states`` the exploration stops just
    above ``max_nodes`` and a bigger state space is refused with a
    :class:`DrawingError`; with ``max_states`` the first states are drawn and the
    caption says the picture is incomplete.
    """
    if isinstance(net_or_graph, ReachabilityTree):
        if not tree:
            raise DrawingError("got a reachability tree; pass tree=True, or a net or a graph")
        return net_or_graph
    if isinstance(net_or_graph, ReachabilityGraph):
        if not tree:
            return net_or_graph
        net, start = net_or_graph.net, net_or_graph.marking(0)
    elif isinstance(net_or_graph, PetriNet):
        net, start = net_or_graph, None
    else:
        raise DrawingError(
            f"cannot draw the reachability of a {type(net_or_graph).__name__}; pass a PetriNet or a ReachabilityGraph"
        )
    explicit = max_states is not None
    if max_states is not None:
        limit = max_states
    elif max_nodes is not None:
        limit = max_nodes + 1
    else:
        limit = DEFAULT_MAX_STATES
    what = "tree" if tree else "graph"
    if tree:
        result: ReachabilityGraph | ReachabilityTree = reachability_tree(
            net, start, max_nodes=limit)
    else:
        result = reachability_graph(net, start, max_states=limit)
    if not result.complete and not explicit:
        raise DrawingError(
            f"the reachability {what} of net {net.id!r} has more than max_nodes={max_nodes} nodes; "
            "too big to draw legibly. Pass a larger max_nodes (--max-nodes), or max_states "
            "(--max-states) to draw only the first states."
        )
    return result


def render_reachability(
    net_or_graph: PetriNet | ReachabilityGraph | ReachabilityTree,
    path: str | os.PathLike,
    *,
    tree: bool = False,
    named: bool = False,
    engine: Engine = "auto",
    max_nodes: int | None = DEFAULT_MAX_NODES,
    max_states: int | None = None,
    timeout_s: float = 60.0,
    write_dot: bool | None = None,
) -> RenderResult:
    """Draw the reachability graph (or tree, thesis figure 3.3) of a net to ``path``.

    Parameters
    ----------
    net_or_graph : PetriNet, ReachabilityGraph or ReachabilityTree
        A net is explored from its initial marking (see :func:`reachability_object`).
    path : path-like
        ``.svg``, ``.png`` or ``.dot``.
    tree : bool
        Draw the reachability tree: leaves marked terminal or repeated, a
        dotted line from each repeated node to its first occurrence.
    named : bool
        Markings by name (``{p1: 1, p2: 1}``) instead of ``(1, 1, 0, 0, 0)``.
    engine, max_nodes, timeout_s, write_dot
        As in :func:`render`.
    max_states : int or None
        Explore at most this many states (tree: nodes) and draw them; an
        incomplete picture says so in its caption.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from petri_imitation.petrinet import thesis_example_net
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> r = render_reachability(thesis_example_net(), folder / "tree.dot", tree=True)
    >>> r.n_nodes, "(0, 0, 0, 0, 1)" in r.path.read_text()
    (6, True)
    """
    obj = reachability_object(net_or_graph, tree=tree, max_nodes=max_nodes, max_states=max_states)
    return render(obj, path, engine=engine, named=named, max_nodes=max_nodes, timeout_s=timeout_s,
                  write_dot=write_dot)
