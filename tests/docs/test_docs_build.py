"""The documentation builds with ``mkdocs build --strict``, so that it cannot rot.

The strict build fails on any warning: a page missing from the nav (or a nav entry for a
missing page), a broken link between pages, a docstring mkdocstrings cannot parse. When
a test here fails, its message names the page or file to fix. Skipped when mkdocs or
mkdocstrings is not installed (they come with the ``test`` extra).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
CONFIG = ROOT / "mkdocs.yml"
#: Subpackages without a reference page: the command line is documented by ``--help``.
NO_REFERENCE = {"cli"}

mkdocs = pytest.importorskip("mkdocs", reason="mkdocs is not installed (pip install -e '.[test]')")
pytest.importorskip("mkdocstrings_handlers.python", reason="mkdocstrings-python is not installed")


def _nav_pages(entries: object) -> list[str]:
    if isinstance(entries, str):
        return [entries]
    if isinstance(entries, list):
        return [page for entry in entries for page in _nav_pages(entry)]
    if isinstance(entries, dict):
        return [page for value in entries.values() for page in _nav_pages(value)]
    return []


def _config() -> dict:
    import yaml

    return yaml.safe_load(CONFIG.read_text(encoding="utf-8"))


def test_nav_lists_exactly_the_pages():
    listed = _nav_pages(_config()["nav"])
    pages = sorted(p.relative_to(DOCS).as_posix() for p in DOCS.rglob("*.md"))
    missing = sorted(set(pages) - set(listed))
    dangling = sorted(set(listed) - set(pages))
    assert not missing, f"pages not in the nav of mkdocs.yml: {missing}"
    assert not dangling, f"nav entries of mkdocs.yml without a page: {dangling}"
    assert len(listed) == len(set(listed)), "a page is listed twice in the nav"


def test_a_reference_page_per_subpackage():
    package = ROOT / "petri_imitation"
    subpackages = sorted(p.parent.name for p in package.glob("*/__init__.py"))
    for name in subpackages:
        if name in NO_REFERENCE:
            continue
        page = DOCS / "reference" / f"{name}.md"
        assert page.is_file(), f"no API reference page docs/reference/{name}.md for petri_imitation.{name}"
        assert f"::: petri_imitation.{name}" in page.read_text(encoding="utf-8"), page


def test_getting_started_begins_with_the_readme_commands():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    index = (DOCS / "index.md").read_text(encoding="utf-8")
    commands = [line for line in readme.splitlines() if line.startswith("python -m pip install")]
    assert len(commands) == 2, "the README's two set-up commands"
    first_block = index.split("```sh", 1)[1].split("```", 1)[0]
    for command in commands:
        assert command in first_block, f"docs/index.md does not begin with {command!r}"


def test_docs_build_strict(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--config-file", str(CONFIG),
         "--site-dir", str(tmp_path / "site")],
        cwd=ROOT, capture_output=True, text=True, timeout=300,
    )
    warnings = [line for line in done.stderr.splitlines() if "WARNING" in line or "ERROR" in line]
    detail = "\n".join(warnings or done.stderr.splitlines()[-20:])
    assert done.returncode == 0, "mkdocs build --strict failed:\n" + detail
    for page in ("index.html", "guides/learn-your-own-task.html", "reference/petrinet.html"):
        assert (tmp_path / "site" / page).is_file(), page
    reference = (tmp_path / "site" / "reference" / "analysis.html").read_text(encoding="utf-8")
    assert 'id="petri_imitation.analysis.reachability_graph"' in reference  # the docstrings were rendered
    # modules whose function shares their name (the package exports the function) are listed whole
    assert 'id="petri_imitation.analysis.state_equation.state_equation"' in reference
    drawing = (tmp_path / "site" / "reference" / "drawing.html").read_text(encoding="utf-8")
    assert 'id="petri_imitation.drawing.render.render"' in drawing
