"""The robot knows only what it perceives: the modules that perceive, learn, plan, execute and monitor
cannot reach the simulator's true state.

They import nothing of the world that holds or derives the truth (its physics, its true states, its
recorder, its person), and they read no truth: no ``true_scene`` / ``true_states``, no ``.truth``,
no block poses. Only scoring code (``experiments.scoring``), the worlds themselves (the embodiment's
implementations, whose person acts in the world) and tests read it.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "petri_imitation"
ROBOT_MIND = ("vision", "motion", "task", "recovery")
FORBIDDEN_MODULES = ("world.truth", "world.physics", "world.episode", "world.demonstrator", "world.staging",
                     "embodiment.physical", "embodiment.symbolic", "experiments")
FORBIDDEN_NAMES = {"true_scene", "true_states", "TrueState"}
FORBIDDEN_ATTRIBUTES = {"truth", "pose", "poses", "block_track_mm"}


def _modules() -> list[Path]:
    return sorted(p for layer in ROBOT_MIND for p in (PACKAGE / layer).rglob("*.py"))


def _resolve(parts: tuple[str, ...], node: ast.ImportFrom) -> str:
    """The dotted module an import names, relative to ``petri_imitation``, in the module at ``parts``."""
    if node.level == 0:
        return (node.module or "").removeprefix("petri_imitation.").removeprefix("petri_imitation")
    package = list(parts[:-1])
    base = package[: len(package) - (node.level - 1)]
    return ".".join([*base, *([node.module] if node.module else [])])


def _forbidden(module: str) -> bool:
    return any(module == f or module.startswith(f + ".") for f in FORBIDDEN_MODULES)


def reaches_truth(source: str, parts: tuple[str, ...]) -> list[str]:
    """What the module with ``source`` at ``parts`` (e.g. ``("task", "watch.py")``) does to reach the truth."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom):
            module = _resolve(parts, node)
            found += [f"imports {m}" for m in [module] + [f"{module}.{a.name}" for a in node.names] if _forbidden(m)]
            found += [f"imports {a.name}" for a in node.names if a.name in FORBIDDEN_NAMES]
        elif isinstance(node, ast.Import):
            found += [f"imports {a.name}" for a in node.names if _forbidden(a.name.removeprefix("petri_imitation."))]
        elif isinstance(node, ast.Name) and node.id in FORBIDDEN_NAMES:
            found.append(f"uses {node.id} (line {node.lineno})")
        elif isinstance(node, ast.Attribute) and node.attr in FORBIDDEN_ATTRIBUTES:
            found.append(f"reads .{node.attr} (line {node.lineno})")
    return found


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_the_robots_modules_cannot_reach_the_truth(path: Path) -> None:
    assert reaches_truth(path.read_text(encoding="utf-8"), path.relative_to(PACKAGE).parts) == []


def test_the_check_catches_a_module_that_reads_the_truth() -> None:
    source = ("from ..world.truth import true_scene\nfrom ..experiments import scoring\n"
              "def peek(world):\n    return world.truth(), world.block('red').pose(), true_scene(world)\n")
    found = reaches_truth(source, ("task", "probe.py"))
    assert {"imports world.truth", "imports true_scene", "imports experiments", "reads .truth (line 4)",
            "reads .pose (line 4)", "uses true_scene (line 4)"} <= set(found)
