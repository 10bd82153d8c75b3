"""Start-up of ``plan`` and of the package: what a process imports before it works.

A ``plan`` process makes pyperplan's planner and the grounder from their classes with
ConfigSpace deferred, so neither ConfigSpace nor ``scipy.stats`` (1 s of CPU) is imported;
``import petri_imitation`` loads the drawing layer only in an IPython session.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _python(code: str) -> dict:
    """Run ``code`` in a new interpreter on this checkout; it prints one JSON object."""
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=300,
                          check=False, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_import_of_the_package_leaves_the_drawing_layer_unloaded():
    seen = _python("import json, sys, petri_imitation\n"
                   "print(json.dumps({m: m in sys.modules for m in ('petri_imitation.drawing', 'networkx', 'scipy')}))")
    assert seen == {"petri_imitation.drawing": False, "networkx": False, "scipy": False}


@pytest.mark.skipif(importlib.util.find_spec("IPython") is None, reason="IPython is not installed")
def test_in_ipython_the_package_attaches_the_notebook_display():
    seen = _python("import json, IPython, petri_imitation\n"
                   "from petri_imitation.analysis import ReachabilityGraph\n"
                   "classes = (petri_imitation.PetriNet, ReachabilityGraph)\n"
                   "print(json.dumps([hasattr(c, '_repr_svg_') for c in classes]))")
    assert seen == [True, True]


def test_plan_imports_neither_configspace_nor_scipy_stats(blocks, tmp_path):
    domain, problem = blocks / "ipc2000-typed" / "domain.pddl", blocks / "ipc2000-typed" / "instance-1.pddl"
    out = tmp_path / "net.pnml"
    seen = _python(
        "import json, sys\n"
        "from petri_imitation.cli.main import main\n"
        f"code = main(['plan', {str(domain)!r}, {str(problem)!r}, '--out', {str(out)!r}, '--json'])\n"
        "loaded = {m: m in sys.modules for m in ('ConfigSpace', 'scipy.stats', 'petri_imitation.drawing')}\n"
        "from up_pyperplan.engine import OptEngineImpl\n"
        "space = OptEngineImpl.get_configuration_space()  # the deferred ConfigSpace, imported on use\n"
        "import ConfigSpace\n"
        "print(json.dumps({'code': code, 'loaded': loaded, 'space': type(space).__module__,\n"
        "                  'real': isinstance(space, ConfigSpace.ConfigurationSpace),\n"
        "                  'hyperparameters': sorted(space)}))")
    assert seen["code"] == 0 and out.is_file()
    assert seen["loaded"] == {"ConfigSpace": False, "scipy.stats": False, "petri_imitation.drawing": False}
    assert seen["real"] and seen["space"].startswith("ConfigSpace")
    assert seen["hyperparameters"] == ["heuristic", "search"]


def test_plan_is_the_same_where_configspace_is_already_imported(blocks):
    pytest.importorskip("ConfigSpace")
    domain, problem = blocks / "ipc2000-typed" / "domain.pddl", blocks / "ipc2000-typed" / "instance-2.pddl"
    plans = [_python(
        f"import json, sys{first}\n"
        "from petri_imitation.planning.build import plan_from_pddl\n"
        f"planned = plan_from_pddl({str(domain)!r}, {str(problem)!r}, form='domain')\n"
        "print(json.dumps([planned.summary()['plan'], 'scipy.stats' in sys.modules, len(planned.net.transition_ids)]))")
        for first in ("", ", ConfigSpace")]
    assert plans[0][1] is False and plans[1][1] is True  # deferred, then the real ConfigSpace first
    assert plans[0][0] == plans[1][0] and len(plans[0][0]) == 10
    assert plans[0][2] == plans[1][2] > 10  # the grounder gives the same ground actions


def test_what_the_stand_in_cannot_serve_is_made_again_with_the_real_configspace():
    pytest.importorskip("ConfigSpace")
    seen = _python(
        "import importlib, json, sys\n"
        "from petri_imitation.planning import _up\n"
        "name = _up._made(lambda: importlib.import_module('ConfigSpace.api').__name__)  # not in the stand-in\n"
        "print(json.dumps([name, getattr(sys.modules['ConfigSpace'], '__deferred__', False)]))")
    assert seen == ["ConfigSpace.api", False]


def test_the_command_line_parser_loads_no_interpolation_statistics_or_learners():
    # every command registered (--help, --version): the world's constants, not its heavy libraries
    seen = _python("import json, sys\n"
                   "from petri_imitation.cli.main import build_parser\n"
                   "build_parser()\n"
                   "print(json.dumps({m: m in sys.modules for m in ('scipy.interpolate', 'scipy.stats', 'sklearn')}))")
    assert seen == {"scipy.interpolate": False, "scipy.stats": False, "sklearn": False}
