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
