"""Our LoLA exports run through a real LoLA 2 agree with our own analysis (skipped without a LoLA binary).

LoLA is found as ``$LOLA`` or ``lola`` on the PATH; docs/formats.md ("Running LoLA") says how to build
it. LoLA counts markings with ``--check=full``; its partial-order reduction (stubborn sets) and net
reduction are switched off so that it counts every reachable marking, as ours does.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from petri_imitation import pnml
from petri_imitation.analysis import reachability_graph
from petri_imitation.petrinet import PetriNet, thesis_example_net
from petri_imitation.pnml.lola import dump_lola, load_lola

from ..conftest import shared_path
from .test_other_tools import _buffer

TIMEOUT_S = 120


@pytest.fixture(scope="module")
def lola() -> str:
    """The LoLA 2 binary: ``$LOLA``, else ``lola`` on the PATH; the test is skipped without one."""
    given = os.environ.get("LOLA")
    found = given if given and Path(given).is_file() else shutil.which("lola")
    if found is None:
        pytest.skip("no LoLA 2 binary: set $LOLA or put `lola` on the PATH to compare our LoLA exports with it "
                    "(docs/formats.md, 'Running LoLA', says how to build it)")
    return found


def _run(lola: str, path: Path, *args: str) -> str:
    done = subprocess.run([lola, str(path), *args], capture_output=True, text=True, timeout=TIMEOUT_S)
    text = done.stdout + done.stderr
    assert done.returncode == 0, f"LoLA refused {path.name} (exit {done.returncode}):\n{text[-2000:]}"
    return text


def lola_markings(lola: str, path: Path) -> int:
    """How many markings LoLA finds reachable in the net file ``path`` (no reductions)."""
    text = _run(lola, path, "--check=full", "--stubborn=off", "--netreduction=off")
    counts = re.findall(r"markings\s*:\s*(\d+)", text)
    assert counts, f"no marking count in LoLA's output:\n{text[-2000:]}"
    return int(counts[-1])


def lola_formula(lola: str, path: Path, formula: str) -> bool:
    """LoLA's verdict on ``formula`` (e.g. ``EF buf > 2``) for the net file ``path``."""
    text = _run(lola, path, f"--formula={formula}")
    verdict = re.search(r"formula #\s*0:[A-Z ]+?\s(true|false|unknown)\s", text)
    assert verdict is not None and verdict.group(1) != "unknown", f"no verdict for {formula!r}:\n{text[-2000:]}"
    return verdict.group(1) == "true"


def test_lola_agrees_with_us_on_the_capacity_net(lola, tmp_path):
    net = _buffer()  # buf has capacity 2; a burst would fill it past 2 without the capacity
    ours = reachability_graph(net)
    buf = net.place_ids.index("buf")
    path = dump_lola(net, tmp_path / "buffer.lola")
    assert lola_markings(lola, path) == ours.n_states == 6
    assert lola_formula(lola, path, "EF buf > 2") is False
    assert int(np.max(ours.markings[:, buf])) == 2
    assert lola_formula(lola, path, "EF buf = 2") is True  # the formula is read, not vacuously false


def _learned_task_net() -> PetriNet:
    from petri_imitation.task import train

    from ..task.helpers import demos

    return train(demos("three_blocks")).net


def _mcc(name: str) -> PetriNet:
    shared = shared_path()
    model = shared / "models" / "mcc" / name / "model.pnml" if shared else None
    if model is None or not model.is_file():
        pytest.skip(f"the MCC net {name} of ../shared is absent")
    return pnml.load(model)


NETS = {
    "thesis": thesis_example_net,
    "learned three_blocks": _learned_task_net,
    "Philosophers-PT-000005": lambda: _mcc("Philosophers-PT-000005"),
    "SharedMemory-PT-000005": lambda: _mcc("SharedMemory-PT-000005"),
    "HouseConstruction-PT-00002": lambda: _mcc("HouseConstruction-PT-00002"),
}


@pytest.mark.parametrize("name", sorted(NETS))
def test_lola_counts_our_markings_on_our_exports(lola, tmp_path, name):
    net = NETS[name]()
    ours = reachability_graph(net)
    assert ours.complete
    assert lola_markings(lola, dump_lola(net, tmp_path / "net.lola")) == ours.n_states


def test_lola_and_our_reader_take_the_default_multiplicity(lola, tmp_path):
    path = tmp_path / "default.lola"
    path.write_text("PLACE p, q, r;\nMARKING p, r: 2;\nTRANSITION t\n  CONSUME p, r;\n  PRODUCE q, r: 2;\n"
                    "TRANSITION u\n  CONSUME q, r: 2;\n  PRODUCE p;\n")
    net, _report = load_lola(path)
    assert net.initial_marking.tokens == (1, 0, 2) and net.weight("p", "t") == 1 and net.weight("t", "r") == 2
    ours = reachability_graph(net)
    assert lola_markings(lola, path) == ours.n_states == 5
    assert lola_formula(lola, path, "EF r > 2") is (int(np.max(ours.markings[:, 2])) > 2)
