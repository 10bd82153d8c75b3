"""``petri-imitation experiment``: the registry, --list, unknown names and options, --json."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from petri_imitation import experiments
from petri_imitation.cli.main import main

THESIS_EXPERIMENTS = {"motion-small", "motion-large", "perception", "task-2block", "task-3block",
                      "recovery-known", "recovery-unknown", "recovery"}


def test_list_names_every_registered_experiment(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["experiment", "--list"]) == 0
    listed = {line.split()[0] for line in capsys.readouterr().out.splitlines() if line.strip()}
    assert listed == set(experiments.available())
    assert listed >= THESIS_EXPERIMENTS


def test_unknown_experiment_and_option_are_clear_errors() -> None:
    with pytest.raises(experiments.ExperimentError, match="known experiments: .*task-3block"):
        experiments.get("no-such-experiment")
    with pytest.raises(experiments.ExperimentError, match="no option.*bogus"):
        experiments.run("recovery-known", bogus=1)


def test_json_prints_one_object_with_the_files(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code = main(["experiment", "recovery-known", "--world", "symbolic", "--out", str(tmp_path), "--json"])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert data["experiment"] == "recovery-known" and data["seed"] == 0
    assert data["files"] and all(Path(f).exists() for f in data["files"])


def test_default_output_folder() -> None:
    assert experiments.default_out("task-2block") == Path("results") / "task-2block"


def test_listing_the_experiments_imports_no_world_camera_or_learner() -> None:
    """Every `experiment` command builds its options from the registry, so a bad option is refused at once:
    listing the experiments must not import the worlds, the camera or scikit-learn (seconds of start-up)."""
    import os
    import subprocess
    import sys

    probe = ("import sys; from petri_imitation import experiments; experiments.available(); "
             "print(' '.join(m for m in ('sklearn', 'scipy.stats', 'pymunk', 'petri_imitation.vision', "
             "'petri_imitation.world.episode', 'petri_imitation.recovery.executor') if m in sys.modules))")
    root = str(Path(__file__).resolve().parents[2])
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONPATH": root})
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == ""
