"""The package's values as ROS 2 messages, and back.

- images: ``sensor_msgs/Image`` (``rgb8``, ``bgr8``, ``rgba8``, ``bgra8``, ``mono8``) to the RGB
  uint8 arrays of :class:`~petri_imitation.embodiment.Frame` (:func:`image_array`), and back
  (:func:`image_message`, ``rgb8``);
- trajectories: an :class:`~petri_imitation.embodiment.Action`'s path as a
  ``trajectory_msgs/JointTrajectory`` (:func:`cartesian_trajectory`: pseudo-joints ``x_mm`` and
  ``y_mm``, one point per path point, ``dt_s`` apart), for a controller that solves the arm's
  inverse kinematics itself; an arm-specific function can put joint angles there instead;
- the action's identity (block, target state, kind, transition, goal key) as JSON, carried in
  the trajectory's ``header.frame_id`` by the package's own carry action (:mod:`.body`).
"""

from __future__ import annotations

import importlib
import json
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..embodiment import Action
from ..states import parse_place_id
from .errors import RosError

__all__ = ["require_ros", "image_array", "image_message", "cartesian_trajectory", "trajectory_path",
           "action_identity", "action_of", "Trajectorizer"]

Trajectorizer = Callable[[Action], Any]
_CHANNELS = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1}


def require_ros(module: str = "rclpy") -> Any:
    """Import a ROS 2 Python module, or a RosError saying to install the ``[ros]`` extra."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise RosError(f"ROS 2 ({module}) is not importable: {exc}; pip install 'petri-imitation[ros]'") from None


def image_array(msg: Any) -> NDArray[np.uint8]:
    """The RGB uint8 array, shape (H, W, 3), of a ``sensor_msgs/Image``."""
    encoding = str(msg.encoding).lower()
    if encoding not in _CHANNELS:
        raise RosError(f"image encoding {msg.encoding!r} is not one of {', '.join(_CHANNELS)}")
    h, w, c = int(msg.height), int(msg.width), _CHANNELS[encoding]
    data = np.frombuffer(bytes(msg.data), dtype=np.uint8)
    if int(msg.step) < w * c or data.size < h * int(msg.step):
        raise RosError(f"image of {w}x{h} {encoding}: step {msg.step} and {data.size} bytes do not fit")
    rows = data[: h * int(msg.step)].reshape(h, int(msg.step))[:, : w * c].reshape(h, w, c)
    if encoding == "mono8":
        return np.repeat(rows, 3, axis=2)
    if encoding.startswith("bgr"):
        rows = rows[:, :, 2::-1]
    return np.ascontiguousarray(rows[:, :, :3])


def image_message(rgb: NDArray[np.uint8], *, stamp_s: float = 0.0, frame_id: str = "camera") -> Any:
    """A ``sensor_msgs/Image`` (``rgb8``) of an RGB uint8 array, shape (H, W, 3)."""
    Image = require_ros("sensor_msgs.msg").Image
    rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
    if rgb.ndim != 3 or rgb.shape[2] != 3:
        raise RosError(f"an RGB image has shape (H, W, 3), got {rgb.shape}")
    msg = Image()
    msg.height, msg.width = int(rgb.shape[0]), int(rgb.shape[1])
    msg.encoding, msg.is_bigendian, msg.step = "rgb8", 0, int(rgb.shape[1] * 3)
    msg.data = rgb.tobytes()
    msg.header.frame_id = frame_id
    msg.header.stamp.sec = int(stamp_s)
    msg.header.stamp.nanosec = int(round((stamp_s - int(stamp_s)) * 1e9))
    return msg


def cartesian_trajectory(action: Action, *, dt_s: float = 0.02) -> Any:
    """The action's path as a ``trajectory_msgs/JointTrajectory`` over ``x_mm`` and ``y_mm``."""
    tm = require_ros("trajectory_msgs.msg")
    if action.path_mm is None:
        raise RosError(f"action on {action.block!r} has no path (a symbolic action): nothing to send to an arm")
    path = np.asarray(action.path_mm, dtype=float)
    traj = tm.JointTrajectory()
    traj.joint_names = ["x_mm", "y_mm"]
    for k, (x, y) in enumerate(path.tolist()):
        point = tm.JointTrajectoryPoint()
        point.positions = [float(x), float(y)]
        t = (k + 1) * dt_s
        point.time_from_start.sec = int(t)
        point.time_from_start.nanosec = int(round((t - int(t)) * 1e9))
        traj.points.append(point)
    return traj


def trajectory_path(traj: Any) -> NDArray[np.float64]:
    """The points of a trajectory, shape (T, J), in its ``joint_names`` order."""
    return np.array([list(p.positions) for p in traj.points], dtype=float).reshape(len(traj.points), -1)


def action_identity(action: Action, key: int) -> str:
    """The JSON the carry action puts in ``header.frame_id``: goal key, block, target, kind, transition."""
    return json.dumps({"key": key, "block": action.block, "target": action.target.place_id(),
                       "kind": action.kind, "transition": action.transition}, sort_keys=True)


def action_of(traj: Any) -> tuple[int, Action]:
    """The goal key and the :class:`Action` of a carry trajectory (its path from the points)."""
    try:
        ident = json.loads(traj.header.frame_id)
        target = parse_place_id(ident["target"])
        path = trajectory_path(traj)
        return int(ident["key"]), Action(str(ident["block"]), target, path if path.size else None,
                                         ident.get("kind", "carry"), str(ident.get("transition", "")))
    except (ValueError, KeyError, TypeError) as exc:
        raise RosError(f"trajectory header {traj.header.frame_id!r} is not a carry action: {exc}") from None
