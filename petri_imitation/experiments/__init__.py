"""The thesis's experiments and the package's studies, one module each.

``available()`` lists them; ``get(name)`` returns one :class:`Experiment`;
``run(name, seed=..., out=..., **options)`` runs it. ``petri-imitation experiment NAME``
is the command-line face of the same functions, and ``analysis/`` calls them too.
An experiment module registers itself by defining ``EXPERIMENT = Experiment(...)``.
"""

from __future__ import annotations

import importlib
import pkgutil
from pathlib import Path
from typing import Any

from .base import Experiment, ExperimentError, ExperimentResult, Option, locked_out

__all__ = ["Experiment", "ExperimentError", "ExperimentResult", "Option", "available", "default_out", "get", "run"]

#: modules of the package that hold no EXPERIMENT: not imported to list the experiments (session and scoring
#: import the worlds, the camera and scikit-learn, seconds of start-up for every command)
_NOT_EXPERIMENTS = {"base", "scoring", "session"}


def available() -> dict[str, Experiment]:
    """Every registered experiment by name, sorted by name."""
    found: dict[str, Experiment] = {}
    for info in pkgutil.iter_modules(__path__):
        if info.name.startswith("_") or info.name in _NOT_EXPERIMENTS:
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        experiment = getattr(module, "EXPERIMENT", None)
        if isinstance(experiment, Experiment):
            found[experiment.name] = experiment
    return dict(sorted(found.items()))


def get(name: str) -> Experiment:
    """The experiment called ``name``; :class:`ExperimentError` names the known ones otherwise."""
    experiments = available()
    if name not in experiments:
        known = ", ".join(experiments) or "none"
        raise ExperimentError(f"no experiment {name!r}; known experiments: {known}")
    return experiments[name]


def default_out(name: str) -> Path:
    """Where experiment ``name`` writes its files when no folder is given: ``./results/NAME``."""
    return Path("results") / name


def run(name: str, *, seed: int | None = None, out: str | Path | None = None, **options: Any) -> ExperimentResult:
    """Run experiment ``name`` with its defaults for every option not given.

    ``out`` defaults to ``./results/NAME``.
    """
    experiment = get(name)
    values = {option.name: option.default for option in experiment.options}
    unknown = set(options) - set(values)
    if unknown:
        raise ExperimentError(f"experiment {name!r} has no option(s) {', '.join(sorted(unknown))}")
    values.update(options)
    seed = experiment.default_seed if seed is None else seed
    experiment.validate(seed, values)  # every option by type and range, before any work
    folder = Path(out) if out is not None else default_out(name)
    with locked_out(folder):  # a second run into the same folder is refused while this one writes
        return experiment.run(seed=seed, out=folder, **values)
