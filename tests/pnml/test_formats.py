"""TINA .net, LoLA and PIPE: each writer read back to the same net and checked against the
format's published grammar; every net of ../shared/models/mcc/ round-trips through each format."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from petri_imitation.petrinet import PetriNet, thesis_example_net
from petri_imitation.pnml import PNMLError, dumps, load, loads
from petri_imitation.pnml.formats import FORMATS, SUFFIXES, dumps_net, read_net, write_net
from petri_imitation.pnml.lola import dumps_lola, loads_lola
from petri_imitation.pnml.pipe import dumps_pipe
from petri_imitation.pnml.tina import dumps_tina, loads_tina

from ..strategies import random_nets
from .grammars import lola_errors, tina_errors
from .helpers import DATA, assert_valid, grammar

DIALECTS = DATA / "dialects"


def same_net(a: PetriNet, b: PetriNet) -> None:
    """Same places, transitions, arc weights and initial marking (by id)."""
    assert set(a.place_ids) == set(b.place_ids)
    assert set(a.transition_ids) == set(b.transition_ids)
    assert {(x.source, x.target): x.weight for x in a.arcs} == {(x.source, x.target): x.weight for x in b.arcs}
    assert a.initial_marking.named() == b.initial_marking.named()


def awkward_net() -> PetriNet:
    net = PetriNet("odd names")
    net.add_place("p {1}", tokens=3)
    net.add_place("q\\x", tokens=2000)
    net.add_place("tr")  # a TINA keyword as a place name
    net.add_transition("t'1")
    net.add_arc("p {1}", "t'1", weight=2)
    net.add_arc("t'1", "q\\x", weight=1000)
    net.add_arc("t'1", "tr")
    return net


def test_tina_writer_quotes_names_and_matches_the_grammar():
    net = awkward_net()
    text = dumps_tina(net)
    assert tina_errors(text) == []
    assert "pl {p \\{1\\}} (3)" in text and "pl {tr}" in text
    same_net(loads_tina(text)[0], net)


def test_tina_reader_features():
    text = """# a comment line
net demo
pl p1 (2K) -> t1*3
pl p2 : label t1 -> t2
tr t1 [0,w[ -> p3*2
tr t2 p2 -> p1
"""
    net, report = loads_tina(text)
    assert net.initial_marking.named() == {"p1": 2000}
    assert net.weight("p1", "t1") == 3 and net.weight("t1", "p2") == 1 and net.weight("t1", "p3") == 2
    # p2 -> t2 is declared twice (pl p2 and tr t2): the declarations superpose, weights added
    assert net.weight("p2", "t2") == 2 and net.weight("t2", "p1") == 1
    assert report.dialect == "TINA .net" and "timing set aside" in report.summary()
    with pytest.raises(PNMLError, match=r":2: TINA .net: transition 't': the arc p1\?-1 is an inhibitor arc"):
        loads_tina("# inhibitor\ntr t p1?-1 -> p2\n", path="x.net")
    with pytest.raises(PNMLError, match="test arc"):
        loads_tina("tr t p1?1 -> p2\n")


def test_lola_writer_matches_the_grammar_and_reads_back():
    net = thesis_example_net()
    net.add_place("capped", tokens=1, capacity=4)
    text = dumps_lola(net)
    assert lola_errors(text) == []
    back = loads_lola(text)[0]
    same_net(back, net)
    assert back.place("capped").capacity == 4
    with pytest.raises(PNMLError, match="cannot be written as a LoLA name"):
        dumps_lola(awkward_net())


def test_lola_reader_comments_and_safe_groups():
    text = "{ c } PLACE SAFE : a, b; c; /* x */ MARKING a: 1; TRANSITION t WEAK FAIR CONSUME a: 1; PRODUCE c: 2;"
    net = loads_lola(text)[0]
    assert net.capacities == (1, 1, None) and net.weight("t", "c") == 2 and net.initial_marking.tokens == (1, 0, 0)
    with pytest.raises(PNMLError, match="not a place"):
        loads_lola("PLACE a; MARKING z: 1;")


def test_pipe_writer_regroups_token_classes(tmp_path):
    net = load(DIALECTS / "pipe_readers_writers.xml")
    data = dumps_pipe(net)
    assert b"<value>Default,2,Writers,1</value>" in data and b'type="P/T net"' in data
    again = loads(data)
    same_net(again, net)
    assert again.place("P0[Writers]").name == "waiting[Writers]"
    assert again.transition("T0").meta["pipe"]["priority"] == "2"
    path = net.arc("P0[Default]", "T0").meta["pipe"]["arcpath"]
    assert again.arc("P0[Default]", "T0").meta["pipe"]["arcpath"] == path
    plain = loads(dumps_pipe(thesis_example_net()))  # a net made elsewhere: one class, Default
    same_net(plain, thesis_example_net())


def test_formats_refuse_what_they_cannot_say():
    net = thesis_example_net()
    net.add_place("capped", capacity=2)
    with pytest.raises(PNMLError, match="TINA .net has no place capacities"):
        dumps_tina(net)


def mcc_models(shared_dir):
    return sorted(p for p in (shared_dir / "models" / "mcc").iterdir() if (p / "model.pnml").is_file())


def test_every_mcc_net_round_trips_through_every_format(shared_dir, tmp_path):
    rng = grammar(shared_dir)
    models = mcc_models(shared_dir)
    assert len(models) >= 20
    for folder in models:  # all of them: the largest (Peterson-PT-3, 256 KB) takes well under a second
        net = load(folder / "model.pnml")
        for fmt in FORMATS:
            data = dumps_net(net, fmt)
            if fmt == "pnml":
                assert_valid(rng, data)
            elif fmt == "tina":
                assert tina_errors(data.decode()) == [], folder.name
            elif fmt == "lola":
                assert lola_errors(data.decode()) == [], folder.name
            path = write_net(net, fmt, tmp_path / f"{folder.name}{SUFFIXES[fmt]}")
            back, _ = read_net(path)
            same_net(back, net)
            if fmt in ("pnml", "pipe"):
                assert back.name == net.name or fmt == "pipe"


def test_iso_pnml_of_a_dialect_file_validates(shared_dir):
    rng = grammar(shared_dir)
    for name in ("pipe_mutex.xml", "pipe_readers_writers.xml", "pnp_fetch.pnml"):
        net = load(DIALECTS / name)
        data = dumps(net)
        assert_valid(rng, data)
        again = loads(data, strict=True)  # our ISO output passes strict reading
        same_net(again, net)
        assert again.capacities == net.capacities


@settings(max_examples=25, deadline=None)
@given(random_nets(max_places=5, max_transitions=5, max_weight=4, max_tokens=3, capacities=True),
       st.sampled_from(["pnml", "pipe", "lola", "tina"]))
def test_random_nets_round_trip(net, fmt):
    if fmt == "tina" and any(c is not None for c in net.capacities):
        with pytest.raises(PNMLError, match="no place capacities"):
            dumps_net(net, fmt)
        return
    data = dumps_net(net, fmt)
    if fmt == "tina":
        assert tina_errors(data.decode()) == []
        back = loads_tina(data.decode())[0]
    elif fmt == "lola":
        assert lola_errors(data.decode()) == []
        back = loads_lola(data.decode())[0]
    else:
        back = loads(data)
    same_net(back, net)
    assert dict(zip(back.place_ids, back.capacities, strict=True)) == dict(
        zip(net.place_ids, net.capacities, strict=True))


@pytest.mark.parametrize("text", ["", "\n  \n", "# a comment only\n"])
def test_an_empty_tina_file_is_no_net(text, tmp_path):
    with pytest.raises(PNMLError, match="TINA .net: the file holds no declaration"):
        loads_tina(text)
    path = tmp_path / "empty.net"
    path.write_text(text)
    with pytest.raises(PNMLError, match=r"empty\.net: TINA .net: the file holds no declaration"):
        read_net(path)
    assert loads_tina("net lonely")[0].id == "lonely"  # a declared net without nodes is still read
