"""URDF files that would hang the chain walk or give NaN kinematics are refused, naming the file and joint."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from petri_imitation.robot import UrdfError
from petri_imitation.robot.urdf import load_chain


def _urdf(tmp_path: Path, joints: str) -> Path:
    path = tmp_path / "arm.urdf"
    path.write_text(f"<robot name='r'><link name='torso'/><link name='a'/><link name='hand'/>{joints}</robot>")
    return path


def _joint(name: str, parent: str, child: str, inner: str = "") -> str:
    return (f"<joint name='{name}' type='revolute'><parent link='{parent}'/><child link='{child}'/>"
            f"{inner}</joint>")


def test_good_chain(tmp_path: Path) -> None:
    path = _urdf(tmp_path, _joint("j1", "torso", "a", "<origin xyz='0 0 0.1'/><axis xyz='0 0 1'/>")
                 + _joint("j2", "a", "hand", "<origin xyz='0.1 0 0'/><limit lower='-1' upper='1' velocity='2'/>"))
    chain = load_chain(path, "torso", "hand")
    assert chain.joint_names == ("j1", "j2")
    assert np.allclose(chain.tip_position([0.0, 0.0]), [100.0, 0.0, 100.0])


@pytest.mark.parametrize("joints", [
    _joint("j1", "a", "hand") + _joint("j2", "hand", "a"),  # a cycle that never reaches the torso
    _joint("loop", "hand", "hand"),  # a self-loop
])
def test_a_joint_cycle_is_refused_at_once(tmp_path: Path, joints: str) -> None:
    with pytest.raises(UrdfError, match=r"arm\.urdf: joint '(j1|j2|loop)' \(line \d+\) closes a cycle"):
        load_chain(_urdf(tmp_path, joints), "torso", "hand")


@pytest.mark.parametrize(("inner", "message"), [
    ("<limit lower='abc' upper='1'/>", r"<limit lower='abc'> is not a number"),
    ("<limit lower='nan' upper='1'/>", r"<limit lower='nan'> is not a number"),
    ("<limit lower='2' upper='1'/>", r"lower=2.0 is above upper=1.0"),
    ("<axis xyz='0 0 0'/>", r"is the zero vector"),
    ("<origin xyz='0 nan 0'/>", r"xyz='0 nan 0' is not three finite numbers"),
    ("<origin rpy='0 0 inf'/>", r"rpy='0 0 inf' is not three finite numbers"),
])
def test_bad_joint_values_name_the_joint(tmp_path: Path, inner: str, message: str) -> None:
    path = _urdf(tmp_path, _joint("j1", "torso", "hand", inner))
    with pytest.raises(UrdfError, match=r"arm\.urdf: joint 'j1' \(line \d+\).*" + message):
        load_chain(path, "torso", "hand")


@pytest.mark.parametrize("kind", ["floating", "planar", "revolut"])
def test_a_joint_type_a_chain_cannot_move_is_refused_not_read_as_fixed(tmp_path: Path, kind: str) -> None:
    path = _urdf(tmp_path, _joint("j1", "torso", "hand").replace("type='revolute'", f"type='{kind}'"))
    with pytest.raises(UrdfError, match=rf"arm\.urdf: joint 'j1' \(line \d+\) has type '{kind}'"):
        load_chain(path, "torso", "hand")
