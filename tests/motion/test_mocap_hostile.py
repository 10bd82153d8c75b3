"""Malformed motion-capture files give MotionError naming the file and line, never a raw error or silent NaN."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.io import savemat

from petri_imitation.motion import MotionError
from petri_imitation.motion.mocap import AMCMotion, amc_channels, read_amc, read_asf, read_bvh, read_mocap6

BVH = """HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 3 Xposition Yposition Zposition
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 1 Zrotation
    End Site
    {
      OFFSET 0 5 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.1
0 1 2 3
4 5 6 7
"""

ASF = """:version 1.10
:units
  mass 1.0
  length 0.45
:root
  order TX TY TZ RX RY RZ
:bonedata
  begin
    id 1
    name lhipjoint
    direction 0.6 -0.7 0.3
    length 2.4
    dof rx rz
  end
"""


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_the_good_files_read(tmp_path: Path) -> None:
    assert read_asf(_write(tmp_path, "axis.asf", ASF.replace("length 2.4", "length 2.4\n    axis 0 0 -20 XYZ")))
    bvh = read_bvh(_write(tmp_path, "ok.bvh", BVH))
    assert bvh.joints == ["Hips", "Spine", "Spine_end"] and bvh.parents == [-1, 0, 1]
    assert bvh.values.shape == (2, 4) and bvh.offsets.shape == (3, 3)
    asf = read_asf(_write(tmp_path, "ok.asf", ASF))
    assert asf.length_unit == 0.45 and asf.lengths["lhipjoint"] == 2.4 and asf.dofs["lhipjoint"] == ["rx", "rz"]


@pytest.mark.parametrize(("edit", "message"), [
    (("name lhipjoint", "name"), r"bad\.asf:10: 'name' needs one bone name"),
    (("length 2.4", "length"), r"bad\.asf:12: 'length' needs 1 number\(s\), got 0"),
    (("direction 0.6 -0.7 0.3", "direction"), r"bad\.asf:11: 'direction' needs 3 number\(s\), got 0"),
    (("direction 0.6 -0.7 0.3", "direction 0.6 -0.7"), r"bad\.asf:11: 'direction' needs 3"),
    (("  length 0.45", "  length"), r"bad\.asf:4: ':units length' needs 1 number"),
    (("length 2.4", "length nan"), r"bad\.asf:12: 'length' holds a value that is not finite"),
    (("dof rx rz", "dof"), r"bad\.asf:13: 'dof' needs degrees of freedom among rx ry rz tx ty tz l, got ''"),
    (("dof rx rz", "dof rx qz"), r"bad\.asf:13: 'dof' needs degrees of freedom .* got 'rx qz'"),
    (("length 2.4", "length 2.4\n    axis"), r"bad\.asf:13: 'axis' needs 3 number\(s\), got 0"),
    (("length 2.4", "length 2.4\n    axis 0 0 -20"), r"bad\.asf:13: 'axis' needs three angles and an order"),
    (("length 2.4", "length 2.4\n    axis 0 0 -20 XXZ"), r"bad\.asf:13: 'axis' needs three angles and an order"),
])
def test_asf_values_missing_or_bad(tmp_path: Path, edit: tuple[str, str], message: str) -> None:
    with pytest.raises(MotionError, match=message):
        read_asf(_write(tmp_path, "bad.asf", ASF.replace(*edit)))


@pytest.mark.parametrize(("edit", "message"), [
    (("ROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n",
      "CHANNELS 3 Xposition Yposition Zposition\nROOT Hips\n{\n  OFFSET 0 0 0\n"),
     r"bad\.bvh:2: CHANNELS outside a joint"),
    (("OFFSET 0 10 0", "OFFSET 0 10"), r"bad\.bvh:8: OFFSET needs three finite numbers"),
    (("OFFSET 0 10 0", "OFFSET 0 nan 0"), r"bad\.bvh:8: OFFSET needs three finite numbers"),
    (("CHANNELS 3 Xposition Yposition Zposition", "CHANNELS 6 Xposition Yposition Zposition"),
     r"bad\.bvh:5: CHANNELS count does not match"),
    (("CHANNELS 1 Zrotation", "CHANNELS 1 Qrotation"), r"bad\.bvh:9: unknown channel 'Qrotation'"),
    (("Frame Time: 0.1", "Frame Time: 0"), r"bad\.bvh:18: Frame Time must be a positive number"),
    (("Frame Time: 0.1", "Frame Time: -0.1"), r"Frame Time must be a positive"),
    (("Frame Time: 0.1", "Frame Time: nan"), r"Frame Time must be a positive"),
    (("Frame Time: 0.1", "Frame Time: inf"), r"Frame Time must be a positive"),
    (("4 5 6 7", "4 nan 6 7"), r"bad\.bvh:20: the frame holds a value that is not finite"),
    (("4 5 6 7", "4 5 inf 7"), r"bad\.bvh:20: the frame holds a value that is not finite"),
    (("4 5 6 7", "4 5 6"), r"bad\.bvh:20: the frame holds 3 values, the hierarchy declares 4"),
])
def test_bvh_malformed(tmp_path: Path, edit: tuple[str, str], message: str) -> None:
    with pytest.raises(MotionError, match=message):
        read_bvh(_write(tmp_path, "bad.bvh", BVH.replace(*edit)))


def test_bvh_without_any_closing_brace_is_not_read_as_one_chain(tmp_path: Path) -> None:
    with pytest.raises(MotionError, match=r"bad\.bvh:16: MOTION with 3 joint\(s\) still open"):
        read_bvh(_write(tmp_path, "bad.bvh", BVH.replace("}", "")))


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_amc_non_finite_values(tmp_path: Path, value: str) -> None:
    path = _write(tmp_path, "bad.amc", f":DEGREES\n1\nroot 0 1 2\n2\nroot 0 {value} 2\n")
    with pytest.raises(MotionError, match=r"bad\.amc:5: 'root' holds a value that is not finite"):
        read_amc(path)


@pytest.mark.parametrize("rate", [0.0, -120.0, float("nan"), float("inf")])
def test_amc_frame_rate_that_is_not_a_positive_number(tmp_path: Path, rate: float) -> None:
    path = _write(tmp_path, "ok.amc", ":DEGREES\n1\nroot 0 1 2\n")
    assert read_amc(path, frame_rate=60).frame_rate == 60
    with pytest.raises(MotionError, match=r"ok\.amc\): frame_rate must be a positive number of Hz"):
        read_amc(path, frame_rate=rate)


def test_amc_channels_of_nothing() -> None:
    motion = AMCMotion({"root": np.zeros((2, 6))}, 2)
    with pytest.raises(MotionError, match="no channel asked for"):
        amc_channels(motion, [])


def _mat(tmp_path: Path, data: object) -> Path:
    path = tmp_path / "mocap6.mat"
    savemat(str(path), {"DataBySeq": data, "ActionNames": np.array(["a", "b"], dtype=object),
                        "ChannelNames": np.array(["c1", "c2"], dtype=object)})
    return path


def _seq(X: np.ndarray, labels: np.ndarray) -> np.ndarray:
    entry = np.empty((1,), dtype=[("X", object), ("TrueZ", object), ("filename", object)])
    entry[0] = (X, labels, "13_29")
    return entry


def test_mocap6_good_then_bad_sequences(tmp_path: Path) -> None:
    good = read_mocap6(_mat(tmp_path, _seq(np.ones((3, 2)), np.array([1, 2, 2]))))
    assert good.sequences[0].labels.tolist() == [0, 1, 1] and good.sequences[0].frame_rate == 10.0
    with pytest.raises(MotionError, match="'DataBySeq' is not a struct array"):
        read_mocap6(_mat(tmp_path, np.ones((2, 2))))
    with pytest.raises(MotionError, match="sequence 0 is empty"):
        read_mocap6(_mat(tmp_path, _seq(np.zeros((0, 2)), np.zeros((0,)))))
    bad = np.ones((3, 2))
    bad[1, 1] = np.nan
    with pytest.raises(MotionError, match="sequence 0: X holds a value that is not finite"):
        read_mocap6(_mat(tmp_path, _seq(bad, np.array([1, 2, 2]))))
    bad[1, 1] = np.inf
    with pytest.raises(MotionError, match="sequence 0: X holds a value that is not finite"):
        read_mocap6(_mat(tmp_path, _seq(bad, np.array([1, 2, 2]))))
    with pytest.raises(MotionError, match="sequence 0 has 5 channels in X but 'ChannelNames' names 2"):
        read_mocap6(_mat(tmp_path, _seq(np.ones((3, 5)), np.array([1, 2, 2]))))


@pytest.mark.parametrize("content", [b"hello", b"MATLAB 5.0 MAT-file" + b"\0" * 200])
def test_mocap6_file_that_is_not_a_mat_file(tmp_path: Path, content: bytes) -> None:
    path = tmp_path / "mocap6.mat"
    path.write_bytes(content)
    with pytest.raises(MotionError, match=r"cannot read mocap6 file .*mocap6\.mat: "):
        read_mocap6(path)
