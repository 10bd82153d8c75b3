"""NUPN units read from PNML (the contest's ``toolspecific tool="nupn"``) and the variable order seeded by them."""

from __future__ import annotations

import pytest

from petri_imitation.analysis.symbolic import symbolic_state_space
from petri_imitation.analysis.symbolic.order import force_order, unit_order
from petri_imitation.pnml import PNMLError, dump, load, loads

NUPN = """<?xml version="1.0"?>
<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml">
<net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="pg">
<place id="a"><initialMarking><text>1</text></initialMarking></place><place id="b"/>
<place id="c"><initialMarking><text>1</text></initialMarking></place><place id="d"/>
<transition id="t1"/><transition id="t2"/>
<arc id="e1" source="a" target="t1"/><arc id="e2" source="t1" target="b"/>
<arc id="e3" source="c" target="t2"/><arc id="e4" source="t2" target="d"/>
<toolspecific tool="nupn" version="1.1"><size places="4" transitions="2" arcs="4"/>
<structure units="3" root="u0" safe="true">
<unit id="u0"><places/><subunits>u1 u2</subunits></unit>
<unit id="u1"><places>{u1}</places><subunits/></unit>
<unit id="u2"><places>c d</places><subunits>{u2sub}</subunits></unit>
</structure></toolspecific>
</page></net></pnml>"""


def _net(u1: str = "b a", u2sub: str = ""):
    return loads(NUPN.format(u1=u1, u2sub=u2sub))


def test_units_read_and_kept_through_a_round_trip(tmp_path):
    net = _net()
    nupn = net.meta["pnml"]["nupn"]
    assert nupn["root"] == "u0" and nupn["safe"] is True
    assert nupn["units"]["u1"] == {"places": ["b", "a"], "subunits": []}
    assert [net.place_ids[i] for i in unit_order(net)] == ["b", "a", "c", "d"]  # unit by unit, depth first
    dump(net, tmp_path / "n.pnml")
    assert load(tmp_path / "n.pnml").meta["pnml"]["nupn"] == nupn


@pytest.mark.parametrize(("u1", "u2sub", "message"), [
    ("a x", "", "nupn unit 'u1' names place 'x', which the net lacks"),
    ("a b", "u9", "nupn unit 'u2' names subunit 'u9', which is not defined"),
    ("a b", "u1", "nupn unit 'u1' is reached twice"),
])
def test_bad_units_are_refused_naming_the_unit(u1, u2sub, message):
    with pytest.raises(PNMLError, match=message):
        _net(u1, u2sub)


def test_order_seeded_by_units_is_a_permutation_and_counts_the_same():
    net = _net()
    seeded = force_order(net)
    plain = force_order(net, start=list(range(net.n_places)))
    assert sorted(seeded) == sorted(plain) == list(range(net.n_places))
    assert symbolic_state_space(net, order=seeded).n_states == symbolic_state_space(net, order=plain).n_states == 4


@pytest.mark.shared
def test_contest_units_on_peterson(shared_dir):
    net = load(shared_dir / "models" / "mcc" / "Peterson-PT-2" / "model.pnml")
    order = unit_order(net)
    assert order is not None and sorted(order) == list(range(net.n_places))
    assert symbolic_state_space(net).n_states == 20754
