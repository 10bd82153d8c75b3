"""Outputs: one run per --out folder at a time, null for an undefined figure, a warning for what a format drops."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import pytest

from petri_imitation import experiments
from petri_imitation.cli.main import main, print_json
from petri_imitation.experiments.base import LOCK_NAME, ExperimentError, locked_out
from petri_imitation.files import json_text, write_json_atomic


def test_a_second_run_into_a_locked_folder_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    with locked_out(out):
        assert (out / LOCK_NAME).read_text().strip().isdigit()
        with pytest.raises(ExperimentError, match=r"another run \(pid \d+\) is writing into"):
            experiments.run("task-2block", out=out)
        assert main(["demo", "--out", str(out)]) == 1
        assert "is writing into" in capsys.readouterr().err
    assert not (out / LOCK_NAME).exists()


def test_a_stale_lock_is_taken_over(tmp_path):
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    (tmp_path / LOCK_NAME).write_text(f"{gone.pid}\n")
    with locked_out(tmp_path):
        assert (tmp_path / LOCK_NAME).read_text().strip() == str(os.getpid())


def test_undefined_figures_are_null_in_json(tmp_path, capsys):
    data = {"accuracy": math.nan, "rates": [1.0, math.inf, -math.inf], "n": 1}
    assert json.loads(json_text(data)) == {"accuracy": None, "rates": [1.0, None, None], "n": 1}
    print_json(data)
    text = capsys.readouterr().out
    assert "NaN" not in text and "Infinity" not in text and json.loads(text)["accuracy"] is None
    path = write_json_atomic(tmp_path / "x.json", data)
    assert json.loads(path.read_text(), parse_constant=lambda c: pytest.fail(c))["rates"][1] is None


def test_convert_to_pipe_warns_about_the_task_it_drops(tmp_path, capsys):
    from petri_imitation.task import save_task_net, train

    from ..task.helpers import demos

    source = tmp_path / "task.pnml"
    save_task_net(train(demos("two_blocks")), source)
    assert main(["convert", str(source), "--to", "pipe", "-o", str(tmp_path / "task.xml")]) == 0
    err = capsys.readouterr().err
    assert "warning: the pipe format cannot hold meta['task'] of the net" in err
    assert "'motion' of 2 transitions" in err and "'state' of 4 places" in err
    assert main(["convert", str(source), "--to", "pnml", "-o", str(tmp_path / "same.pnml")]) == 0
    assert "warning" not in capsys.readouterr().err


def test_an_out_that_is_a_file_is_one_line(tmp_path, capsys):
    blocker = tmp_path / "results"
    blocker.write_text("not a folder")
    assert main(["experiment", "recovery", "--world", "symbolic", "--trials", "2", "--out", str(blocker)]) == 1
    err = capsys.readouterr().err
    assert f"the output folder {blocker} is a file, not a folder; give another --out" in err and err.count("\n") == 1
    assert main(["experiment", "recovery", "--world", "symbolic", "--trials", "2",
                 "--out", str(blocker / "sub")]) == 1
    assert f"cannot create the output folder {blocker / 'sub'}: Not a directory" in capsys.readouterr().err
