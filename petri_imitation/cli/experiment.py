"""``petri-imitation experiment NAME``: run one of the package's experiments."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .. import experiments


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "experiment",
        help="run a thesis experiment or study (--list names them)",
        description=(
            "Run one experiment of the package. Every experiment takes --seed, --out and "
            "--json; `petri-imitation experiment NAME --help` lists its own options."
        ),
    )
    parser.add_argument("--list", action="store_true", help="name every experiment and exit")
    sub = parser.add_subparsers(dest="experiment", metavar="NAME")
    for experiment in experiments.available().values():
        _register_one(sub, experiment)
    parser.set_defaults(func=run, parser=parser)


def _register_one(sub: argparse._SubParsersAction, experiment: experiments.Experiment) -> None:
    parser = sub.add_parser(experiment.name, help=experiment.description, description=experiment.description)
    parser.add_argument("--seed", type=int, default=None, help=f"random seed (default {experiment.default_seed})")
    parser.add_argument(
        "--out", type=Path, default=None, help=f"output folder (default {experiments.default_out(experiment.name)})"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    for option in experiment.options:
        if option.kind is bool:
            parser.add_argument(option.flag, dest=option.name, action="store_true", help=option.help)
        else:
            parser.add_argument(
                option.flag,
                dest=option.name,
                type=option.kind,
                default=option.default,
                choices=option.choices,
                help=option.help if option.default is None else f"{option.help} (default {option.default})",
            )
    parser.set_defaults(experiment_spec=experiment)


def run(args: argparse.Namespace) -> int:
    if args.list or not getattr(args, "experiment", None):
        for experiment in experiments.available().values():
            print(f"{experiment.name:20s} {experiment.description}")
        return 0 if args.list else 2
    from ..experiments.base import progress_to
    from .common import busy

    spec: experiments.Experiment = args.experiment_spec
    options = {option.name: getattr(args, option.name) for option in spec.options}
    with busy(f"experiment {spec.name}") as update, progress_to(update):  # a status line on a terminal only
        result = experiments.run(spec.name, seed=args.seed, out=args.out, **options)
    if args.json:
        from .main import print_json

        print_json(result.to_json())
    else:
        if result.summary:
            print(result.summary)
        folder = args.out if args.out is not None else experiments.default_out(spec.name)
        print(f"files written to {folder}", file=sys.stderr)
    return 0
