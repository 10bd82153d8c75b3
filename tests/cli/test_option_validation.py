"""Every command refuses a bad option at once, in one line, before any work (no folder written, no traceback)."""

from __future__ import annotations

import pytest

from petri_imitation import experiments
from petri_imitation.cli.main import main
from petri_imitation.experiments.base import SEED_MAX, ExperimentError, Option

CASES = [
    ("demo --seed 4294967296", "--seed must be a whole number from 0 to 4294967295"),
    ("demo --seed -1", "--seed must be a whole number from 0 to 4294967295"),
    ("experiment perception --seed 4294967296", "--seed must be a whole number from 0 to 4294967295"),
    ("experiment task-2block --seed -3", "--seed must be a whole number"),
    ("experiment task-3block --fps 0", "--fps must be above 0 and at most 240, got 0.0"),
    ("experiment task-3block --fps nan", "--fps must be a finite number, got nan"),
    ("experiment motion-small --noise-mm -5", "--noise-mm must be at least 0, got -5.0"),
    ("experiment recovery --mix interference=nan", "--mix: fault mix item 'interference=nan': weight must be a finite"),
    ("experiment recovery --mix interference=inf", "--mix: fault mix item 'interference=inf': weight must be a finite"),
    ("experiment task-blocksworld --runs 0", "--runs must be at least 1, got 0"),
    ("experiment motion-large --hmm-draws 0", "--hmm-draws must be at least 1, got 0"),
    ("experiment recovery-unknown --offset-mm nan", "--offset-mm must be a finite number, got nan"),
    ("experiment recovery --workers 10000", "--workers must be at least 1 and at most"),
    ("experiment recovery --blunder-rate 1.5", "--blunder-rate must be at least 0 and at most 1, got 1.5"),
    ("experiment task-3block --fps 1000", "--fps must be above 0 and at most 240, got 1000.0"),
    ("experiment task-2block --fps 241", "--fps must be above 0 and at most 240, got 241.0"),
    ("experiment perception --perturb 5", "--perturb must be at least 0 and at most 3, got 5.0"),
    ("experiment task-custom --fps 0", "--fps must be above 0 and at most 240, got 0.0"),
    ("experiment task-custom --runs 0", "--runs must be at least 1, got 0"),
    ("experiment task-custom --demos 0", "--demos must be at least 1, got 0"),
    ("experiment task-custom --blocks 1", "--blocks must be at least 2 and at most 6, got 1"),
    ("experiment task-custom --blocks 7", "--blocks must be at least 2 and at most 6, got 7"),
    ("experiment recovery-unknown --offset-mm 1e9",
     "--offset-mm must be at least -240 and at most 240, got 1000000000.0"),
    ("experiment recovery --perception vision --world symbolic",
     "--perception vision does not go with --world symbolic, whose only perception is symbolic: drop --perception "
     "or use --world physics"),
    ("experiment recovery-known --world symbolic --perception vision", "--perception vision does not go with --world"),
    ("experiment recovery-unknown --perception symbolic", "--perception symbolic does not go with --world physics"),
    ("experiment recovery --world symbolic --hand",
     "--hand does not go with --world symbolic, where faults set the outcomes and no arm carries"),
]


@pytest.mark.parametrize(("argv", "message"), CASES)
def test_bad_option_is_one_line_before_any_work(argv, message, tmp_path, capsys):
    out = tmp_path / "out"
    assert main([*argv.split(), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()


def test_every_declared_default_is_within_its_own_range():
    for experiment in experiments.available().values():
        values = {option.name: option.default for option in experiment.options}
        experiment.validate(experiment.default_seed, values)
        experiment.validate(SEED_MAX, values)


def test_option_ranges():
    rate = Option("rate", float, 0.5, "a rate", low=0, high=1)
    assert rate.validate(0.0) == 0.0 and rate.validate(1) == 1
    for bad in (-0.1, 1.1, float("nan"), float("inf"), "x", True):
        with pytest.raises(ExperimentError, match="--rate"):
            rate.validate(bad)
    count = Option("count", int, 1, "a count", above=0)
    with pytest.raises(ExperimentError, match="--count must be a whole number, got 1.5"):
        count.validate(1.5)
    with pytest.raises(ExperimentError, match="--count must be above 0, got 0"):
        count.validate(0)


def test_numpy_numbers_and_huge_whole_numbers():
    import numpy as np

    from petri_imitation.experiments.base import check_seed

    runs = Option("runs", int, 1, "runs", low=1, high=5)
    assert runs.validate(np.int64(3)) == 3 and check_seed(np.uint32(7)) == 7
    with pytest.raises(ExperimentError, match="--runs must be at least 1 and at most 5"):
        runs.validate(10**400)
    with pytest.raises(ExperimentError, match="--seed must be a whole number"):
        check_seed(2**64)


def test_the_restated_camera_and_palette_limits_are_the_worlds():
    from petri_imitation.experiments.base import (
        CAMERA_HALF_SPAN_MM,
        CAMERA_MAX_FPS,
        CAMERA_MAX_PERTURB,
        MAX_COLOURED_BLOCKS,
    )
    from petri_imitation.world.camera import MAX_FPS, MAX_PERTURB, CameraCalibration
    from petri_imitation.world.layout import PALETTE

    assert (MAX_FPS, MAX_PERTURB, len(PALETTE)) == (CAMERA_MAX_FPS, CAMERA_MAX_PERTURB, MAX_COLOURED_BLOCKS)
    view = CameraCalibration()
    assert view.origin_px[0] * view.mm_per_px == (view.width_px - view.origin_px[0]) * view.mm_per_px
    assert view.origin_px[0] * view.mm_per_px == CAMERA_HALF_SPAN_MM


def test_each_world_takes_its_own_perception_and_says_which_it_used(tmp_path, capsys):
    argv = ["experiment", "recovery", "--world", "symbolic", "--trials", "2", "--json"]
    assert main([*argv, "--perception", "symbolic", "--out", str(tmp_path / "given")]) == 0
    assert '"perception": "symbolic"' in capsys.readouterr().out
    assert main([*argv, "--out", str(tmp_path / "default")]) == 0  # no --perception: the world's own
    assert '"perception": "symbolic"' in capsys.readouterr().out
