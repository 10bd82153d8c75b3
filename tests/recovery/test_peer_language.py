"""The language check (b) against pm4py's token game: every old firing sequence replayed in pm4py's new net."""

from __future__ import annotations

import pytest

from petri_imitation.recovery import extend_with_correction, verify_extension
from petri_imitation.states import ObjectState
from tests.nets import to_pm4py

pm4py = pytest.importorskip("pm4py")


def _sequences(pn, marking, depth):
    """Every firing sequence of pm4py's net up to ``depth`` firings (its own token game)."""
    from pm4py.objects.petri_net import semantics

    out, stack = [], [((), marking)]
    while stack:
        seq, m = stack.pop()
        out.append(seq)
        if len(seq) < depth:
            for t in semantics.enabled_transitions(pn, m):
                stack.append((seq + (t.name,), semantics.execute(t, pn, m)))
    return out


def _fires(pn, marking, seq):
    from pm4py.objects.petri_net import semantics

    by_name = {t.name: t for t in pn.transitions}
    for name in seq:
        t = by_name.get(name)
        if t is None or not semantics.is_enabled(t, pn, marking):
            return False
        marking = semantics.execute(t, pn, marking)
    return True


@pytest.mark.parametrize("break_t2", [False, True])
def test_language_verdict_agrees_with_pm4py(task, markings, break_t2):
    net, goal, spec = task
    error = {**spec.goal, "green": ObjectState("green", "C", "blue+red", aligned=False)}
    new = extend_with_correction(net, error, spec.goal, failed="t3", before=markings["m3"]).net
    if break_t2:
        new.add_place("gate")
        new.add_arc("gate", "t2")
    old_pn, old_m = to_pm4py(net)
    new_pn, new_m = to_pm4py(new)
    old_sequences = _sequences(old_pn, old_m, depth=6)
    assert len(old_sequences) == 7  # (), t1, t2, t1 t2, t2 t1, t1 t2 t3, t2 t1 t3
    pm4py_says = all(_fires(new_pn, new_m, seq) for seq in old_sequences)
    assert verify_extension(net, new, goal).checks["language"].held is pm4py_says is (not break_t2)
