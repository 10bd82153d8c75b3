"""Fixtures of the planning tests: the block-stacking problems of ../shared, a 6-block problem."""

from __future__ import annotations

from pathlib import Path

import pytest

SIX_BLOCKS = """; two towers of three swapped around: a 6-block problem of the IPC-2000 BLOCKS domain
(define (problem six) (:domain BLOCKS) (:objects a b c d e f - block)
 (:init (clear a) (on a b) (on b c) (ontable c) (clear d) (on d e) (on e f) (ontable f) (handempty))
 (:goal (and (on c b) (on b a) (on f e) (on e d))))
"""


@pytest.fixture(scope="session")
def blocks(shared_dir: Path) -> Path:
    pytest.importorskip("unified_planning", reason="the [planning] extra (unified-planning) is not installed")
    pytest.importorskip("up_pyperplan", reason="the [planning] extra (up-pyperplan) is not installed")
    path = shared_dir / "data" / "blocksworld"
    if not path.is_dir():
        pytest.skip("../shared/data/blocksworld is absent")
    return path


def problems(root: Path) -> list[tuple[Path, Path]]:
    """Every (domain, problem) pair of the folder: each problem with its folder's domain."""
    pairs = []
    for domain in sorted(root.glob("*/domain.pddl")):
        for problem in sorted(domain.parent.glob("*.pddl")):
            if problem.name != "domain.pddl":
                pairs.append((domain, problem))
    pairs.append((root / "ipc2000-typed" / "domain.pddl", root / "nao_stack3.pddl"))
    return pairs


@pytest.fixture()
def six_blocks(tmp_path: Path, blocks: Path) -> tuple[Path, Path]:
    problem = tmp_path / "six.pddl"
    problem.write_text(SIX_BLOCKS)
    return blocks / "ipc2000-typed" / "domain.pddl", problem
