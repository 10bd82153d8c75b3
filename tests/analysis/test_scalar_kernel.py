"""The scalar explorer's compiled loop (``_scalar_kernel``) against its pure-Python reference.

Both paths must give the same arrays, field for field, on finished explorations and on
hand-overs to the numpy engine: multi-word codes and enabled sets, every field width,
widening, capacities, ``max_states``, ``stop_when`` and ``store_edges=False``. Skipped where
the kernel was not built (an install without a C compiler runs the reference only).
"""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from contextlib import contextmanager

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import petri_imitation.analysis._explore_scalar as scalar
from petri_imitation.analysis import reachability_graph
from petri_imitation.petrinet import PetriNet

from ..nets import parallel_buffers
from ..strategies import random_nets

kernel = pytest.importorskip("petri_imitation.analysis._scalar_kernel", reason="compiled kernel not built")


@contextmanager
def loop(compiled: bool):
    """The compiled loop or the pure-Python reference, for the block (restored after)."""
    old = scalar.KERNEL
    scalar.KERNEL = kernel if compiled else None
    try:
        yield
    finally:
        scalar.KERNEL = old


def run(net: PetriNet, compiled: bool, **kwargs):
    """``explore_scalar`` from the initial marking, with the compiled loop or the reference."""
    start = np.asarray(net.initial_marking.tokens, dtype=np.int64)
    bounds = [c if c is None else max(int(c), int(v)) for c, v in zip(net.capacities, start.tolist(), strict=True)]
    args = dict(max_states=None, deadline=None, store_edges=True, stop_when=None, bounds=bounds, chunk=10**6)
    args.update(kwargs)
    with loop(compiled):
        return scalar.explore_scalar(net, start, **args)


def assert_same(a, b) -> None:
    assert type(a) is type(b)
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            assert isinstance(y, np.ndarray) and x.dtype == y.dtype and np.array_equal(x, y), f.name
        else:
            assert x == y, f.name


def both(net: PetriNet, **kwargs):
    ref = run(net, False, **kwargs)
    got = run(net, True, **kwargs)
    assert_same(got, ref)
    return got


@settings(max_examples=60, deadline=None)
@given(net=random_nets(max_places=14, max_transitions=70, capacities=True, max_tokens=4),
       limit=st.one_of(st.none(), st.integers(1, 300)), store_edges=st.booleans(),
       handover=st.sampled_from([None, (5, 4)]), stop_place=st.one_of(st.none(), st.integers(0, 13)))
def test_kernel_matches_reference_on_random_nets(net, limit, store_edges, handover, stop_place):
    """Up to 14 places (two code words at 8 bits) and 70 transitions (two mask words)."""
    kwargs: dict = dict(max_states=limit if limit is not None else 3000, store_edges=store_edges)
    if handover is not None:
        kwargs.update(handover_states=handover[0], handover_frontier=handover[1])
    if stop_place is not None:
        p = stop_place % net.n_places
        kwargs["stop_when"] = lambda m: m[:, p] >= 3
    both(net, **kwargs)


def counter(tokens: int, weight: int) -> PetriNet:
    """One place filled by ``weight`` per firing from ``tokens``, beside 9 idle places (two words)."""
    net = PetriNet()
    net.add_place("p", tokens=tokens)
    for i in range(9):
        net.add_place(f"idle{i}", tokens=i % 3)
    net.add_place("run", tokens=1)
    net.add_transition("gen")
    net.add_arc("run", "gen")
    net.add_arc("gen", "run")
    net.add_arc("gen", "p", weight=weight)
    return net


@pytest.mark.parametrize("tokens, weight", [(0, 3), (100, 40), (2**40, 1)])  # widened 8 -> 16 ... / 64 bits
def test_kernel_widens_like_the_reference(tokens, weight):
    got = both(counter(tokens, weight), max_states=500)
    assert got.stop_reason == "max_states"
    assert got.markings[:, 0].tolist() == [tokens + weight * i for i in range(500)]


def test_kernel_on_narrow_fields_and_handover():
    """Past 32 places the fields are 2 or 4 bits wide (decoded by table), and widen as counts grow."""
    net = parallel_buffers(20, 2)
    net.add_place("a", tokens=3)
    net.add_place("b")
    net.add_transition("pump")
    net.add_arc("a", "pump")
    net.add_arc("pump", "b", weight=3)
    both(net, max_states=4000)
    both(net, handover_states=300, handover_frontier=200)


def test_kernel_is_the_path_that_runs(monkeypatch):
    """With the kernel loaded, the pure-Python loop is not called; forced off, it is."""
    calls = []
    reference = scalar._expand_block

    def spy(*args):
        calls.append(1)
        return reference(*args)

    monkeypatch.setattr(scalar, "_expand_block", spy)
    net = parallel_buffers(4, 2)
    with loop(True):
        fast = reachability_graph(net)
    assert not calls
    with loop(False):
        slow = reachability_graph(net)
    assert calls
    assert np.array_equal(fast.edge_target, slow.edge_target) and np.array_equal(fast.parent, slow.parent)


def test_environment_switch_forces_the_pure_python_loop():
    code = "import petri_imitation.analysis._explore_scalar as s; print(s.KERNEL is None)"
    for value, expected in (("1", "True"), ("0", "False")):
        env = dict(os.environ, PETRI_IMITATION_NO_KERNEL=value)
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
        assert out.stdout.strip() == expected, value


def test_expander_refuses_tables_of_the_wrong_size():
    with pytest.raises(ValueError, match="delta"):
        kernel.Expander(8, 2, bytes(8), bytes(8), bytes(16), bytes(16), bytes(2), bytes(16),
                        np.zeros(3, np.int64).tobytes(), b"")
    with pytest.raises(ValueError, match="re-test"):
        kernel.Expander(8, 1, bytes(8), bytes(8), bytes(8), bytes(8), bytes(1), bytes(8),
                        np.array([0, 1], np.int64).tobytes(), np.array([5], np.int32).tobytes())


def test_list_conversions_match_numpy_and_to_bytes():
    values = [0, 1, -1, 2**40, -(2**63), 2**63 - 1, 300]
    assert np.array_equal(np.frombuffer(kernel.ints(values), dtype=np.int64), np.asarray(values, dtype=np.int64))
    with pytest.raises(OverflowError):
        kernel.ints([2**63])
    codes = [0, 5, 2**70 + 3, 2**87 - 1]
    for nb in (11, 16):
        assert kernel.join_codes(codes, nb) == b"".join(c.to_bytes(nb, "little") for c in codes)
    with pytest.raises(OverflowError):
        kernel.join_codes([2**88], 11)
    with pytest.raises(OverflowError):
        kernel.join_codes([-1], 11)
