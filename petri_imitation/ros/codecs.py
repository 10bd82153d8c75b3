"""How an :class:`~petri_imitation.embodiment.Action` travels as a ROS 2 action goal.

:class:`CarryCodec` is the package's own carry action, for ROS 2 installs without
``control_msgs`` wheels (the Python wheels of ROS 2 ship one generic action type,
``test_msgs/action/Fibonacci``, and no trajectory action):

- before the goal, the trajectory (``trajectory_msgs/JointTrajectory``, by default the
  Cartesian path of :func:`~.messages.cartesian_trajectory`) is published on
  ``<action>/trajectory`` (reliable, transient local), its ``header.frame_id`` the action's
  identity as JSON (goal key, block, target state, kind, transition);
- the goal is ``Fibonacci.Goal(order=key)``: the controller looks the trajectory up by key;
- feedback is ``sequence = [points done, points in all, tracking error in micrometres]``;
- the result is ``sequence = [code, points done, *cause]``: code 0 on success; on an abort
  the cause's UTF-8 bytes follow, so the outcome says why (``"the grasp missed"``).

:class:`FollowJointTrajectoryCodec` sends ``control_msgs/action/FollowJointTrajectory`` goals
(the trajectory controller of ros2_control arms) where ``control_msgs`` is installed; a
``to_trajectory`` function gives the arm's joint trajectory for an action.
"""

from __future__ import annotations

from typing import Any

from ..embodiment import Action, Outcome
from .messages import Trajectorizer, action_identity, cartesian_trajectory, require_ros

__all__ = ["CarryCodec", "FollowJointTrajectoryCodec", "encode_result", "decode_result", "STATUS"]

#: action_msgs/GoalStatus codes by name
STATUS = {"succeeded": 4, "canceled": 5, "aborted": 6}


def encode_result(code: int, done: int, cause: str | None = None) -> list[int]:
    """The carry result's ``sequence``: code, points done, then the cause's UTF-8 bytes."""
    return [int(code), int(done), *(cause or "").encode("utf-8")]


def decode_result(sequence: list[int]) -> tuple[int, int, str | None]:
    """``(code, points done, cause or None)`` of a carry result's ``sequence``."""
    if len(sequence) < 2:
        return -1, 0, "the controller sent an empty result"
    cause = bytes(int(b) & 0xFF for b in sequence[2:]).decode("utf-8", "replace") or None
    return int(sequence[0]), int(sequence[1]), cause


def _status_outcome(status: int, detail: dict[str, Any]) -> Outcome | None:
    if status == STATUS["canceled"]:
        return Outcome(False, "canceled", detail)
    if status not in (STATUS["succeeded"], STATUS["aborted"]):
        return Outcome(False, f"the goal ended with status {status}", detail)
    return None


class CarryCodec:
    """The package's own carry action (see the module docstring)."""

    def __init__(self, to_trajectory: Trajectorizer = cartesian_trajectory) -> None:
        self.to_trajectory = to_trajectory
        self.action_type = require_ros("test_msgs.action").Fibonacci
        self._publisher: Any = None

    def attach(self, node: Any, action_name: str) -> None:
        """Create the trajectory publisher beside the action client."""
        qos = require_ros("rclpy.qos")
        profile = qos.QoSProfile(depth=16, reliability=qos.ReliabilityPolicy.RELIABLE,
                                 durability=qos.DurabilityPolicy.TRANSIENT_LOCAL)
        JointTrajectory = require_ros("trajectory_msgs.msg").JointTrajectory
        self._publisher = node.create_publisher(JointTrajectory, f"{action_name}/trajectory", profile)

    def goal(self, action: Action, key: int) -> Any:
        traj = self.to_trajectory(action)
        traj.header.frame_id = action_identity(action, key)
        self._publisher.publish(traj)
        goal = self.action_type.Goal()
        goal.order = int(key)
        return goal

    @staticmethod
    def feedback(message: Any) -> dict[str, Any]:
        seq = list(message.sequence) + [0, 0, 0]
        return {"done": int(seq[0]), "total": int(seq[1]), "error_mm": seq[2] / 1000.0}

    def outcome(self, status: int, result: Any, detail: dict[str, Any]) -> Outcome:
        code, done, cause = decode_result(list(result.sequence))
        detail = {**detail, "code": code, "points_done": done}
        early = _status_outcome(status, detail)
        if early is not None:
            return early
        if status == STATUS["succeeded"] and code == 0:
            return Outcome(True, None, detail)
        return Outcome(False, cause or f"the controller aborted the action (code {code})", detail)


class FollowJointTrajectoryCodec:
    """``control_msgs/action/FollowJointTrajectory`` goals from ``to_trajectory(action)``."""

    def __init__(self, to_trajectory: Trajectorizer) -> None:
        self.to_trajectory = to_trajectory
        self.action_type = require_ros("control_msgs.action").FollowJointTrajectory

    def attach(self, node: Any, action_name: str) -> None:
        """Nothing beside the action client."""

    def goal(self, action: Action, key: int) -> Any:
        goal = self.action_type.Goal()
        goal.trajectory = self.to_trajectory(action)
        return goal

    @staticmethod
    def feedback(message: Any) -> dict[str, Any]:
        error = [abs(float(e)) for e in message.error.positions]
        return {"joints": list(message.joint_names), "error_rad": max(error, default=0.0)}

    def outcome(self, status: int, result: Any, detail: dict[str, Any]) -> Outcome:
        detail = {**detail, "error_code": int(result.error_code)}
        early = _status_outcome(status, detail)
        if early is not None:
            return early
        if status == STATUS["succeeded"] and int(result.error_code) == 0:
            return Outcome(True, None, detail)
        return Outcome(False, str(result.error_string) or f"trajectory error code {int(result.error_code)}", detail)
