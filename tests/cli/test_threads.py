"""The command line starts no thread pools a many-core machine cannot afford: BLAS and HiGHS on one thread.

OpenBLAS (numpy's and scipy's copies) starts a thread a core when it loads, HiGHS half the cores at its
first solve; under a process-count limit or ``--max-memory`` (an address-space limit) on a many-core
machine they fail to start and ``analyze`` crashed ("terminate called without an active exception") or
hung. A machine of many cores is faked here with a preloaded library that reports 128 CPUs.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

_BLAS_THREADS = """
import json, petri_imitation.cli.main, scipy.linalg
from threadpoolctl import threadpool_info
print(json.dumps(sorted(i["num_threads"] for i in threadpool_info() if i["internal_api"] == "openblas")))
"""


def _env(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS",
                                                           "OMP_NUM_THREADS")}
    env.update(PYTHONPATH=str(ROOT), **extra)
    return env


def test_the_command_line_starts_blas_on_one_thread_unless_told():
    run = subprocess.run([sys.executable, "-c", _BLAS_THREADS], env=_env(), capture_output=True, text=True,
                         timeout=120, check=True)
    assert json.loads(run.stdout) and set(json.loads(run.stdout)) == {1}  # numpy's and scipy's
    told = subprocess.run([sys.executable, "-c", _BLAS_THREADS], env=_env(OPENBLAS_NUM_THREADS="2"),
                          capture_output=True, text=True, timeout=120, check=True)
    assert set(json.loads(told.stdout)) == {2}  # the user's setting is kept


def test_every_linear_program_goes_through_analysis_lp():
    """scipy's solvers are called from one module, which asks HiGHS for one thread."""
    direct = re.compile(r"from scipy\.optimize import[^\n]*\b(linprog|milp)\b|scipy\.optimize\.(linprog|milp)\(")
    offenders = [str(p.relative_to(ROOT)) for p in (ROOT / "petri_imitation").rglob("*.py")
                 if p.name != "lp.py" and direct.search(p.read_text())]
    assert offenders == []


_MANY_CORES_C = r"""
#define _GNU_SOURCE
#include <dlfcn.h>
#include <sched.h>
#include <string.h>
#include <unistd.h>
int get_nprocs(void) { return 128; }
int get_nprocs_conf(void) { return 128; }
long sysconf(int name) {
    static long (*real)(int);
    if (!real) real = (long (*)(int))dlsym(RTLD_NEXT, "sysconf");
    return name == _SC_NPROCESSORS_ONLN || name == _SC_NPROCESSORS_CONF ? 128 : real(name);
}
int sched_getaffinity(pid_t pid, size_t size, cpu_set_t *mask) {
    (void)pid;
    memset(mask, 0, size);
    for (int i = 0; i < 128 && i < (int)(size * 8); i++) CPU_SET_S(i, size, mask);
    return 0;
}
"""

_ANALYZE_THREADS = """
import json, os, sys
from petri_imitation.cli.main import main
from petri_imitation.analysis.invariants import structurally_bounded
from petri_imitation.pnml import load
assert main(["analyze", sys.argv[1], "--json", "--max-memory", "400"]) == 0
structurally_bounded(load(sys.argv[1]))  # an LP at least, whatever analyze decided without one
print(json.dumps({"cpus": os.cpu_count(), "threads": len(os.listdir("/proc/self/task"))}), file=sys.stderr)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux") or shutil.which("gcc") is None,
                    reason="needs Linux and gcc to fake a many-core machine")
def test_on_a_many_core_machine_analyze_starts_no_thread_pools(tmp_path):
    source = tmp_path / "many_cores.c"
    source.write_text(_MANY_CORES_C)
    lib = tmp_path / "many_cores.so"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O1", "-o", str(lib), str(source), "-ldl"], check=True,
                   capture_output=True, timeout=120)
    net = tmp_path / "pump.pnml"  # not safe: analyze bounds its places by linear programs
    from petri_imitation.petrinet import PetriNet
    from petri_imitation.pnml import dump

    pump = PetriNet("pump")
    for place, tokens in (("p", 2), ("q", 0)):
        pump.add_place(place, tokens=tokens)
    pump.add_transition("t")
    pump.add_transition("u")
    pump.add_arc("p", "t")
    pump.add_arc("t", "q", 2)
    pump.add_arc("q", "u", 2)
    pump.add_arc("u", "p")
    dump(pump, str(net))
    run = subprocess.run([sys.executable, "-c", _ANALYZE_THREADS, str(net)], env=_env(LD_PRELOAD=str(lib)),
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    report = json.loads(run.stdout)
    assert report["states"] == 3
    seen = json.loads(run.stderr.strip().splitlines()[-1])
    assert seen["cpus"] == 128  # the machine looks like 128 cores ...
    assert seen["threads"] <= 4, seen  # ... and the process runs on a handful of threads, not 64 + 64 + 64
