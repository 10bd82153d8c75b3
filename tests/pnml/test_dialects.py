"""The pre-ISO dialects (PIPE, JARP / Petri Net Plans, pm4py), the reading report, strict reading,
and the hostile-input defects of issue 13 section 3 that concern the PNML reader.

The fixtures under data/dialects were written for this project from the tools' published formats.
"""

from __future__ import annotations

import warnings

import pytest

from petri_imitation.analysis import reachability_graph
from petri_imitation.petrinet import thesis_example_net
from petri_imitation.pnml import PNMLError, dumps, load, load_with_report, loads, loads_with_report, report_of
from petri_imitation.pnml import reader as pnml_reader

from .helpers import DATA, count_states

DIALECTS = DATA / "dialects"


def arcs(net):
    return {(a.source, a.target): a.weight for a in net.arcs}


def states_and_edges(net):
    g = reachability_graph(net)
    assert g.complete
    assert count_states(net) == g.n_states  # the package's explorer against a plain BFS
    return g.n_states, g.n_edges


def test_pipe_one_class_gspn_capacity():
    net, report = load_with_report(DIALECTS / "pipe_mutex.xml")
    assert net.place_ids == ("P0", "P1", "P2")
    assert [net.place(p).name for p in net.place_ids] == ["idle", "busy", "lock"]
    assert net.initial_marking.tokens == (2, 0, 1)  # from "Default,2", "Default,0", "Default,1"
    assert net.capacities == (None, None, 1)  # PIPE's capacity 0 means no limit
    assert arcs(net) == {("P0", "T0"): 1, ("P2", "T0"): 1, ("T0", "P1"): 1, ("P1", "T1"): 1,
                         ("T1", "P0"): 1, ("T1", "P2"): 1}
    assert [net.transition(t).name for t in net.transition_ids] == ["enter", "leave"]
    # the GSPN data is kept, not analysed; positions and arc paths kept
    assert net.transition("T0").meta["pipe"]["rate"] == "2.5" and net.transition("T0").meta["pipe"]["timed"] == "true"
    assert net.transition("T0").meta["pnml"]["graphics"]["position"] == (180.0, 30.0)
    assert net.arc("P0", "T0").meta["pipe"]["arcpath"][1] == ["001", "176", "42", "false"]
    assert net.arc("P0", "T0").id == "P0 to T0"
    assert states_and_edges(net) == (2, 2)  # idle=2, lock=1: enter, then leave
    line = report.summary()
    assert "\n" not in line and line.startswith("read as PIPE PNML: ")
    assert "labels in <value>" in line and "timing set aside" in line and "read as no limit" in line
    assert any("rate '2.5'" in d for d in report.details)
    assert report is report_of(net) and "pnml_report" not in net.meta


def test_pipe_token_classes_become_places():
    net, report = load_with_report(DIALECTS / "pipe_readers_writers.xml")
    assert net.place_ids == ("P0[Default]", "P0[Writers]", "P1[Default]", "P1[Writers]")
    assert net.place("P0[Writers]").name == "waiting[Writers]"
    assert net.initial_marking.tokens == (2, 1, 0, 0)
    assert arcs(net) == {("P0[Default]", "T0"): 2, ("P0[Writers]", "T0"): 1, ("T0", "P1[Default]"): 2,
                         ("T0", "P1[Writers]"): 1, ("P1[Writers]", "T1"): 1, ("T1", "P0[Writers]"): 1}
    # enter takes 2 readers and the writer; leave returns the writer only: 3 states, 2 edges
    assert states_and_edges(net) == (3, 2)
    assert net.place("P0[Writers]").meta["pipe_class"] == {"place": "P0", "class": "Writers", "name": "waiting"}
    assert "2 token classes split into places" in report.summary()
    assert "priority" in " ".join(report.details)  # priority 2 of 'enter' set aside, said so


def test_inhibitor_and_reset_arcs_are_refused_by_name():
    with pytest.raises(PNMLError, match=r"pipe_inhibitor.xml:50: arc 'P2 to T0' is an inhibitor arc"):
        load(DIALECTS / "pipe_inhibitor.xml")
    text = ('<pnml><net id="n" type="P/T net"><place id="p"/><transition id="t"/>'
            '<arc id="r1" source="p" target="t" type="reset"/></net></pnml>')
    with pytest.raises(PNMLError, match="arc 'r1' is a reset arc"):
        loads(text)
    iso = ('<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml"><net id="n" '
           'type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="g"><place id="p"/>'
           '<transition id="t"/><arc id="i1" source="p" target="t"><type><text>inhibitor</text></type></arc>'
           '</page></net></pnml>')
    with pytest.raises(PNMLError, match="arc 'i1' is an inhibitor arc"):
        loads(iso)


def test_pnp_plans_read_with_their_markings():
    net, report = load_with_report(DIALECTS / "pnp_fetch.pnml")
    names = {net.place(p).name: p for p in net.place_ids}
    assert net.initial_marking.named() == {names["init"]: 1}  # not 0, as before <value> was read
    assert len(net.place_ids) == 19 and len(net.transition_ids) == 19 and len(net.arcs) == 40
    assert net.transition("t5").name == "goTo.interrupt [obstacle]"
    assert net.weight("t0", names["goTo.start"]) == 1 and net.weight(names["sense.exec"], "t12") == 1
    assert net.place(names["goal"]).meta["pnml"]["graphics"]["position"] == (160.0, 200.0)  # as in the file
    # init; after the fork lookAround (3 places) interleaves with goTo and its recovery loop (6 places):
    # 18 markings; after the join sense, then grasp or askHelp, then goal: 9. Edges: 1 fork, 12 lookAround
    # moves, 18 goTo / recover moves, 1 join, 9 after it.
    assert states_and_edges(net) == (1 + 18 + 9, 1 + 12 + 18 + 1 + 9)
    assert report.dialect == "JARP PNML"
    assert report.summary().startswith("read as JARP PNML: ") and "labels in <value>" in report.summary()


def test_one_report_per_file_and_no_warning_machinery():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for path in sorted(DIALECTS.iterdir()):
            if path.name == "pipe_inhibitor.xml":
                continue
            report = load_with_report(path)[1]
            assert len(report.summary().splitlines()) == 1


def test_strict_refuses_anything_not_iso():
    for name in ("pipe_mutex.xml", "pnp_fetch.pnml"):
        with pytest.raises(PNMLError, match="not ISO/IEC 15909-2 PNML"):
            load(DIALECTS / name, strict=True)
    net = thesis_example_net()
    again, report = loads_with_report(dumps(net), strict=True)
    assert again == net and report.is_iso and report.summary() == "read as ISO PNML"


def test_pm4py_final_marking_and_invisible_transitions(tmp_path):
    from pm4py.objects.petri_net.exporter import exporter as pm4py_exporter
    from pm4py.objects.petri_net.obj import Marking
    from pm4py.objects.petri_net.obj import PetriNet as Pm4pyNet
    from pm4py.objects.petri_net.utils.petri_utils import add_arc_from_to

    pn = Pm4pyNet("process")
    source, sink = Pm4pyNet.Place("source"), Pm4pyNet.Place("sink")
    work, skip = Pm4pyNet.Transition("work", "do the work"), Pm4pyNet.Transition("skip", None)
    pn.places.update({source, sink})
    pn.transitions.update({work, skip})
    for t in (work, skip):
        add_arc_from_to(source, t, pn)
        add_arc_from_to(t, sink, pn)
    path = tmp_path / "process.pnml"
    pm4py_exporter.apply(pn, Marking({source: 1}), str(path), final_marking=Marking({sink: 1}))
    net, report = load_with_report(path)
    assert net.meta["final_marking"] == {"sink": 1}
    assert net.transition("skip").meta.get("invisible") is True and "invisible" not in net.transition("work").meta
    assert report.dialect == "pm4py PNML" and "final marking read as the goal" in report.summary()
    again = loads(dumps(net))  # written back: the goal and the invisible mark survive
    assert again == net and again.meta["final_marking"] == {"sink": 1}
    assert any("$invisible$" in ts for ts in again.transition("skip").meta["pnml"]["toolspecific"])


# ------------------------------------------------------------------ issue 13, section 3
ISO_HEAD = ('<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml"><net id="n" '
            'type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="g">')
ISO_TAIL = "</page></net></pnml>"


@pytest.mark.parametrize(("body", "match"), [
    ('<place id="p">\n<initialMarking><text>1</text></initialMarking>\n'
     '<initialMarking><text>5</text></initialMarking></place>',
     r"<string>:3: place 'p' has a second <initialMarking> \(the first at line 2\)"),
    ('<place id="p"/><transition id="t"/><arc id="a" source="p" target="t">\n'
     '<inscription><text>1</text></inscription>\n<inscription><text>7</text></inscription></arc>',
     r"<string>:3: arc 'a' has a second <inscription> \(the first at line 2\)"),
])
def test_a_second_label_is_an_error_naming_element_and_line(body, match):
    with pytest.raises(PNMLError, match=match):
        loads(ISO_HEAD + body + ISO_TAIL)


def test_xinclude_is_refused_not_dropped():
    text = (ISO_HEAD.replace("<pnml ", '<pnml xmlns:xi="http://www.w3.org/2001/XInclude" ')
            + '<place id="p"/>\n<xi:include href="more.pnml"/>' + ISO_TAIL)
    with pytest.raises(PNMLError, match=r"<string>:2: <include> of XInclude \('more.pnml'\)"):
        loads(text)


def test_nul_bytes_and_empty_files_get_a_clear_message(tmp_path):
    nul = tmp_path / "zeros.pnml"
    nul.write_bytes(b"\x00" * 100_000)
    with pytest.raises(PNMLError, match="all of its 100000 bytes are NUL"):
        load(nul)
    with pytest.raises(PNMLError, match="the file is empty"):
        loads(b"")


def test_messages_name_real_flags():
    with pytest.raises(PNMLError) as info:
        load(DATA / "two_nets.pnml")
    assert "--net ID" in str(info.value)
    with pytest.raises(PNMLError) as info:
        loads(b"<pnml>" + b"<a>" * 300 + b"</a>" * 300 + b"</pnml>")
    assert "XML_PARSE_HUGE" not in str(info.value) and "safety limits" in str(info.value)
    with pytest.raises(PNMLError) as info:
        loads(dumps(thesis_example_net()), max_bytes=10)
    assert "pass " not in str(info.value) and "size limit of 10 bytes" in str(info.value)


@pytest.mark.parametrize("n", [2000, 5000])
def test_reference_chains_resolve_in_linear_work(monkeypatch, n):
    refs = "".join(f'<referencePlace id="r{i}" ref="{"p" if i == 0 else f"r{i - 1}"}"/>' for i in range(n))
    arcs_text = "".join(f'<arc id="a{i}" source="r{i}" target="t"/>' for i in range(0, n, 100))
    text = ISO_HEAD + '<place id="p"><initialMarking><text>1</text></initialMarking></place>' \
        + '<transition id="t"/>' + refs + arcs_text.replace('<arc id="a0" source="r0"', '<arc id="a0" source="p"') \
        + ISO_TAIL
    calls = 0
    original = pnml_reader._Reader.node

    def counting(self, *args):
        nonlocal calls
        calls += 1
        return original(self, *args)

    monkeypatch.setattr(pnml_reader._Reader, "node", counting)
    net = loads(text)
    assert len(net.meta["pnml"]["references"]) == n
    assert all(r["node"] == "p" for r in net.meta["pnml"]["references"])
    assert net.weight("p", "t") == n // 100  # the arcs through references are summed onto p -> t
    assert calls <= 3 * n  # each reference looked up a bounded number of times (quadratic: ~n^2 / 2)
