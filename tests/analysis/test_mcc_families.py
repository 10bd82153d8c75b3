"""The model families of analysis/mcc_families.py are the contest's nets, arc for arc, at the shipped sizes."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from petri_imitation.pnml import load

_SPEC = importlib.util.spec_from_file_location(
    "mcc_families", Path(__file__).resolve().parents[2] / "analysis" / "mcc_families.py")
assert _SPEC is not None and _SPEC.loader is not None
families = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(families)


def _structure(net, rename=None):
    rename = rename or {}
    name = lambda p: rename.get(p, p)  # noqa: E731
    arcs = {t: (sorted((name(p), w) for p, w in net.preset(t).items()),
                sorted((name(p), w) for p, w in net.postset(t).items())) for t in net.transition_ids}
    start = {name(p): v for p, v in zip(net.place_ids, net.initial_marking.tokens, strict=True) if v}
    return sorted(name(p) for p in net.place_ids), arcs, start


@pytest.mark.shared
@pytest.mark.parametrize(("family", "n", "model", "rename"), [
    ("dekker", 10, "Dekker-PT-010", {"p34": "p3_4"}),  # the contest's file names p3_4 "p34"
    ("token_ring", 5, "TokenRing-PT-005", None),
    ("shared_memory", 5, "SharedMemory-PT-000005", None),
])
def test_built_net_is_the_shipped_one(shared_dir, family, n, model, rename):
    shipped = load(shared_dir / "models" / "mcc" / model / "model.pnml")
    built = families.FAMILIES[family](n)
    assert _structure(built) == _structure(shipped, rename)


_PHIL = importlib.util.spec_from_file_location(
    "philosophers", Path(__file__).resolve().parents[2] / "analysis" / "philosophers.py")
assert _PHIL is not None and _PHIL.loader is not None
philosophers = importlib.util.module_from_spec(_PHIL)
_PHIL.loader.exec_module(philosophers)


@pytest.mark.shared
@pytest.mark.parametrize(("n", "folder"), [(5, "mcc/Philosophers-PT-000005"), (10, "mcc/Philosophers-PT-000010"),
                                           (100, "symbolic/Philosophers-PT-000100")])
def test_built_philosophers_are_the_shipped_ones(shared_dir, n, folder):
    """analysis/philosophers.py builds the sizes the benchmarks use past the shipped ones (1,000; 5,000)."""
    shipped = load(shared_dir / "models" / folder / "model.pnml")
    assert _structure(philosophers.philosophers_net(n)) == _structure(shipped)


@pytest.mark.shared
def test_built_dekker_20_is_the_shipped_one(shared_dir):
    shipped = load(shared_dir / "models" / "symbolic" / "Dekker-PT-020" / "model.pnml")
    built = families.FAMILIES["dekker"](20)
    assert _structure(built) == _structure(shipped)
