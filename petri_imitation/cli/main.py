"""Entry point of ``petri-imitation``: builds the parser from the subcommand modules."""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence
from typing import Any

from .. import __version__
from ..petrinet.errors import PetriNetError

__all__ = ["main", "build_parser", "print_json"]


def _subcommand_modules(only: str | None = None) -> list[Any]:
    """The modules that register subcommands; with ``only``, just the module of that name (when
    there is one): each module registers the command of its name."""
    package = importlib.import_module(__package__ or "petri_imitation.cli")
    modules = []
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda m: m.name):
        if info.name.startswith("_") or info.name in ("main", "common") or only not in (None, info.name):
            continue
        module = importlib.import_module(f"{package.__name__}.{info.name}")
        if hasattr(module, "register"):
            modules.append(module)
    return modules


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The argument parser with every subcommand registered (with ``only``, that one alone, so
    that a command does not import what the others need: ``plan`` need not load the camera)."""
    parser = argparse.ArgumentParser(
        prog="petri-imitation",
        description="Learn tasks from demonstrations as Petri nets, analyse them, recover from errors.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in _subcommand_modules(only):
        module.register(subparsers)
    if only is not None and only not in subparsers.choices:
        return build_parser()
    return parser


def print_json(data: Any) -> None:
    """Print one JSON object on stdout (the ``--json`` output of every subcommand); an undefined figure is null."""
    from ..files import json_text

    sys.stdout.write(json_text(data, indent=2, sort_keys=False) + "\n")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 1 error, 2 usage)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    first = argv[0] if argv and not argv[0].startswith("-") else None
    parser = build_parser(first)
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        from .common import memory_limit

        with memory_limit(args):  # commands with --max-memory; a no-op for the others
            return int(args.func(args) or 0)
    except PetriNetError as error:
        print(f"petri-imitation {args.command}: error: {error}", file=sys.stderr)
        return 1
    except OSError as error:
        print(f"petri-imitation {args.command}: error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
