"""Stand-ins for a robot's ROS 2 side, for tests and demonstrations without a robot.

- :class:`ArmControllerStandIn`: an action server of the package's carry action
  (:class:`~.codecs.CarryCodec`) standing in for the arm's controller. For each goal it reads
  the trajectory, follows it point by point (``track(point) -> tracking error in mm``, e.g. an
  IK solver moving a simulated arm; ``step_s`` seconds a point), sends feedback per point,
  stops when asked to cancel, and then has ``body`` (any
  :class:`~petri_imitation.embodiment.Body`, e.g. a simulated world's) carry the action out:
  a failing outcome aborts the goal with the body's cause.
- :class:`CameraStandIn`: publishes the frames of a :class:`~petri_imitation.embodiment.Sensor`
  on an image topic.

Both live on a node of their own; :func:`spin_in_background` spins nodes on a
multi-threaded executor in a daemon thread.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ..embodiment import Body, Sensor
from .codecs import encode_result
from .errors import RosError
from .messages import action_of, image_message, require_ros

__all__ = ["ArmControllerStandIn", "CameraStandIn", "spin_in_background"]


def spin_in_background(nodes: Sequence[Any]) -> Any:
    """A multi-threaded executor spinning ``nodes`` in a daemon thread; call ``.shutdown()`` to stop."""
    executors = require_ros("rclpy.executors")
    executor = executors.MultiThreadedExecutor(context=nodes[0].context)
    for node in nodes:
        executor.add_node(node)
    threading.Thread(target=executor.spin, daemon=True, name="ros-standin").start()
    return executor


class ArmControllerStandIn:
    """The arm controller's stand-in (see the module docstring)."""

    def __init__(self, node: Any, body: Body, action_name: str = "carry_block", *,
                 track: Callable[[np.ndarray], float] | None = None, step_s: float = 0.0,
                 trajectory_wait_s: float = 2.0) -> None:
        action = require_ros("rclpy.action")
        groups = require_ros("rclpy.callback_groups")
        qos = require_ros("rclpy.qos")
        JointTrajectory = require_ros("trajectory_msgs.msg").JointTrajectory
        self.action_type = require_ros("test_msgs.action").Fibonacci
        self.node, self.body, self.track, self.step_s = node, body, track, step_s
        self.trajectory_wait_s = trajectory_wait_s
        self._trajectories: dict[int, Any] = {}
        self._lock = threading.Lock()
        self.goals: list[dict[str, Any]] = []  # one record per goal: key, block, points, status
        group = groups.ReentrantCallbackGroup()
        profile = qos.QoSProfile(depth=16, reliability=qos.ReliabilityPolicy.RELIABLE,
                                 durability=qos.DurabilityPolicy.TRANSIENT_LOCAL)
        node.create_subscription(JointTrajectory, f"{action_name}/trajectory", self._store, profile,
                                 callback_group=group)
        self.server = action.ActionServer(node, self.action_type, action_name, execute_callback=self._execute,
                                          cancel_callback=lambda _goal: action.CancelResponse.ACCEPT,
                                          callback_group=group)

    def _store(self, traj: Any) -> None:
        try:
            key, _ = action_of(traj)
        except RosError:
            return  # not one of ours: ignored
        with self._lock:
            self._trajectories[key] = traj

    def _trajectory(self, key: int) -> Any:
        end = time.monotonic() + self.trajectory_wait_s
        while time.monotonic() < end:
            with self._lock:
                if key in self._trajectories:
                    return self._trajectories.pop(key)
            time.sleep(0.005)
        return None

    def _finish(self, handle: Any, record: dict[str, Any], status: str, code: int, done: int,
                cause: str | None = None) -> Any:
        record.update(status=status, cause=cause, done=done)
        getattr(handle, {"succeeded": "succeed", "aborted": "abort", "canceled": "canceled"}[status])()
        result = self.action_type.Result()
        result.sequence = encode_result(code, done, cause)
        return result

    def _execute(self, handle: Any) -> Any:
        key = int(handle.request.order)
        record: dict[str, Any] = {"key": key}
        self.goals.append(record)
        traj = self._trajectory(key)
        if traj is None:
            return self._finish(handle, record, "aborted", 2, 0, f"no trajectory for goal {key}")
        _, act = action_of(traj)
        record["block"] = act.block
        points = [] if act.path_mm is None else list(np.asarray(act.path_mm, dtype=float))
        feedback = self.action_type.Feedback()
        for k, point in enumerate(points):
            if handle.is_cancel_requested:
                return self._finish(handle, record, "canceled", 3, k, "canceled")
            error = float(self.track(point)) if self.track is not None else 0.0
            feedback.sequence = [k + 1, len(points), int(round(error * 1000))]
            handle.publish_feedback(feedback)
            if self.step_s:
                time.sleep(self.step_s)
        outcome = self.body.carry(act)
        if not outcome.ok:
            return self._finish(handle, record, "aborted", 1, len(points), outcome.cause or "the body failed")
        return self._finish(handle, record, "succeeded", 0, len(points))


class CameraStandIn:
    """Publishes a sensor's frames as ``sensor_msgs/Image`` (``rgb8``) on ``topic``."""

    def __init__(self, node: Any, sensor: Sensor, topic: str = "camera/image_raw") -> None:
        Image = require_ros("sensor_msgs.msg").Image
        qos = require_ros("rclpy.qos")
        self.sensor = sensor
        self.publisher = node.create_publisher(Image, topic, qos.QoSProfile(depth=1))
        self.published = 0

    def publish(self) -> None:
        """Publish the sensor's next frame (a camera frame: it must have an image)."""
        frame = self.sensor.frame()
        if frame.image is None:
            raise RosError("a symbolic frame has no image to publish")
        self.publisher.publish(image_message(frame.image, stamp_s=frame.time_s))
        self.published += 1
