"""Files other tools write (PIPE 5, LoLA, pm4py) read back right, and our LoLA capacities mean what ours do."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

from petri_imitation import pnml
from petri_imitation.analysis import reachability_graph
from petri_imitation.petrinet import PetriNet
from petri_imitation.pnml.lola import dumps_lola, loads_lola

PIPE5 = """<?xml version="1.0" encoding="ISO-8859-1"?>
<pnml>
<net type="P/T net">
<token id="Default" enabled="true" red="0" green="0" blue="0"/>
<place id="P0"><initialMarking><value>Default,1</value></initialMarking><capacity><value>0</value></capacity></place>
<place id="P1"><initialMarking><value>Default,0</value></initialMarking><capacity><value>0</value></capacity></place>
<transition id="T0"/>
<arc id="P0 to T0" source="P0" target="T0"><inscription><value>Default,1</value></inscription></arc>
<arc id="T0 to P1" source="T0" target="P1"><inscription><value>Default,1</value></inscription></arc>
</net>
</pnml>
"""


def test_a_pipe5_net_without_an_id_is_named_after_the_file(tmp_path):
    path = tmp_path / "saved_by_pipe.xml"
    path.write_text(PIPE5, encoding="ISO-8859-1")
    net, report = pnml.load_with_report(path)
    assert net.id == "saved_by_pipe"
    assert net.place_ids == ("P0", "P1") and net.fire(None, "T0").tokens == (0, 1)
    assert any("has no id (as PIPE saves it); named 'saved_by_pipe'" in d for d in report.details)
    assert pnml.loads(PIPE5).id == "net"  # no file: a plain name


def _buffer() -> PetriNet:
    """A producer filling a buffer of capacity 2 that a consumer empties, and a burst that fills it alone."""
    net = PetriNet("buffer", id="buffer")
    net.add_place("ready", tokens=1)
    net.add_place("made")
    net.add_place("buf", capacity=2)
    net.add_place("idle", tokens=2)
    for t, (pre, post) in {"make": (["ready"], ["made"]), "put": (["made"], ["buf", "ready"]),
                           "take": (["buf", "idle"], ["idle"]), "burst": (["idle"], ["idle", "buf"])}.items():
        net.add_transition(t)
        for p in pre:
            net.add_arc(p, t)
        for p in post:
            net.add_arc(t, p)
    return net


def _as_lola_sees_it(text: str) -> PetriNet:
    """The LoLA text with every comment removed: the net LoLA itself explores (no capacity anywhere)."""
    bare = re.sub(r"\{[^}]*\}", " ", text)
    assert "SAFE" not in bare
    return loads_lola(bare)[0]


def test_lola_capacities_are_complement_places_so_lola_finds_our_markings():
    net = _buffer()
    ours = reachability_graph(net)
    text = dumps_lola(net)
    theirs = reachability_graph(_as_lola_sees_it(text))
    assert ours.complete and theirs.complete and ours.n_states == theirs.n_states == 6
    uncapped = loads_lola(text.replace("buf__free: 1, ", "").replace(", buf__free: 1", "")
                          .replace(", buf__free: 2", "").replace("{ capacity", "{"))[0]
    assert not reachability_graph(uncapped, max_states=1000).complete  # what `SAFE 2: buf;` let LoLA explore
    buf = theirs.markings[:, list(_as_lola_sees_it(text).place_ids).index("buf")]
    assert int(np.max(buf)) == 2  # LoLA's EF buf > 2 is false, as ours
    free = _as_lola_sees_it(text).place_ids.index("buf__free")
    assert set((buf + theirs.markings[:, free]).tolist()) == {2}
    back = loads_lola(text)[0]  # our reader folds the complement back into the capacity
    assert back.place_ids == net.place_ids and back.capacities == net.capacities
    assert back.signature() == net.signature()


def test_an_edited_complement_is_refused():
    text = dumps_lola(_buffer()).replace("buf__free: 2", "buf__free: 1")
    with pytest.raises(pnml.PNMLError, match=r"complement buf__free \}: the two places' initial tokens"):
        loads_lola(text)


def test_lola_default_multiplicity_is_one():
    net = loads_lola("PLACE p, q; MARKING p; TRANSITION t CONSUME p; PRODUCE q, p: 2;")[0]
    assert net.initial_marking.tokens == (1, 0)
    assert net.weight("p", "t") == 1 and net.weight("t", "q") == 1 and net.weight("t", "p") == 2


def test_a_task_net_written_back_by_pm4py_keeps_its_place_ids(tmp_path):
    pm4py = pytest.importorskip("pm4py")
    from petri_imitation.task import save_task_net, train

    from ..task.helpers import demos

    task = train(demos("three_blocks"))
    ours = tmp_path / "three.pnml"
    save_task_net(task, ours)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pn, im, fm = pm4py.read_pnml(str(ours))
        assert "green_C_blue_x002B_red" in {p.name for p in pn.places}  # pm4py keeps our XML-name escape
        pm4py.write_pnml(pn, im, fm, str(tmp_path / "back.pnml"))
    back, report = pnml.load_with_report(tmp_path / "back.pnml")
    assert set(back.place_ids) == set(task.net.place_ids)
    assert "green_C_blue+red" in back.place_ids
    assert back.weight("t3", "green_C_blue+red") == 1
    assert "XML-name escapes in ids undone" in report.summary()
