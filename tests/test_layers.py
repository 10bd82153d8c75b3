"""The layer rule of docs/architecture.md: each subpackage imports only the layers below it."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "petri_imitation"
NET_LAYERS = {"petrinet", "analysis", "pnml", "logic", "drawing"}
BASE = {"states", "files", "learners"}

#: subpackage -> the subpackages (and top-level modules) it may import
ALLOWED: dict[str, set[str]] = {
    "petrinet": set(),
    "analysis": {"petrinet"},
    "pnml": {"petrinet", "files"},
    "logic": {"petrinet", "analysis"},
    "drawing": {"petrinet", "analysis", "files"},
    "states": set(),
    "files": set(),
    "learners": {"petrinet"},  # the learners' shared NotFittedError (imports scikit-learn)
    "world": {"petrinet", "states", "files"},
    "robot": {"petrinet", "states", "files"},
    "embodiment": {"petrinet", "world", "robot", "states", "files"},
    "vision": {"petrinet", "world", "embodiment", "states", "files", "learners"},
    "motion": {"petrinet", "world", "states", "files", "learners"},
    "task": NET_LAYERS | BASE | {"world", "robot", "embodiment", "vision", "motion"},
    "verification": {"petrinet", "analysis"},
    "recovery": NET_LAYERS | BASE | {"world", "robot", "embodiment", "vision", "motion", "task", "verification",
                 "rules"},
    "report": {"petrinet", "files"},
    "planning": NET_LAYERS | BASE | {"task"},
    "rules": {"petrinet", "analysis", "logic", "verification"},
    "ros": {"petrinet", "embodiment", "states"},
}
TOP = {"demo", "experiments"}  # may import every library layer, never the CLI


def _layer_of(path: Path) -> str:
    parts = path.relative_to(PACKAGE).parts
    layer = parts[0] if len(parts) > 1 else parts[0].removesuffix(".py")
    return "cli" if layer == "__main__" else layer  # ``python -m petri_imitation`` is the command line


def _imported_layers(source: str, parts: tuple[str, ...]) -> set[str]:
    """The package's layers imported (absolutely or relatively, at any depth) by the module
    with ``source`` at ``parts`` below the package folder (e.g. ``("task", "imitation.py")``)."""
    package = list(parts[:-1])  # the module's own package, below petri_imitation
    found: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found.update(a.name.split(".")[1] for a in node.names if a.name.startswith("petri_imitation."))
        elif isinstance(node, ast.ImportFrom):
            module = node.module or ""
            if node.level == 0:
                if module.startswith("petri_imitation."):
                    found.add(module.split(".")[1])
                elif module == "petri_imitation":
                    found.update(alias.name for alias in node.names)
                continue
            base = package[: len(package) - (node.level - 1)] if node.level - 1 <= len(package) else []
            if base:
                found.add(base[0])
            elif module:
                found.add(module.split(".")[0])
            else:
                found.update(alias.name for alias in node.names)
    return found


def _imports_of(path: Path) -> set[str]:
    return _imported_layers(path.read_text(encoding="utf-8"), path.relative_to(PACKAGE).parts)


def _modules() -> list[Path]:
    return sorted(p for p in PACKAGE.rglob("*.py") if p.name != "__init__.py" or p.parent != PACKAGE)


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_module_imports_only_lower_layers(path: Path) -> None:
    layer = _layer_of(path)
    imported = _imports_of(path) - {layer}
    assert "cli" not in imported or layer == "cli", f"{path.name}: library modules never import the CLI"
    if layer in TOP or layer == "cli":
        return
    allowed = ALLOWED.get(layer)
    assert allowed is not None, f"new layer {layer!r}: add it to ALLOWED here and to docs/architecture.md"
    forbidden = imported - allowed
    assert not forbidden, f"{path.relative_to(PACKAGE)} ({layer}) imports {sorted(forbidden)}, above or beside it"


def test_import_reader_resolves_relative_imports() -> None:
    """The reader itself: relative imports are resolved against the module's own folder."""
    source = "from ..task import imitation\nfrom . import helpers\nfrom ...states import ObjectState\n"
    assert _imported_layers(source, ("recovery", "deep", "x.py")) == {"recovery", "states"}
    assert _imported_layers("from .. import files\n", ("world", "camera.py")) == {"files"}
    assert _imported_layers("import petri_imitation.cli.main\n", ("demo", "x.py")) == {"cli"}
    assert _imported_layers("from .errors import E\n", ("motion", "dmp.py")) == {"motion"}
