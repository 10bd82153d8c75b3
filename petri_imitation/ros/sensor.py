"""A :class:`~petri_imitation.embodiment.Sensor` giving frames from a ``sensor_msgs/Image`` topic.

``RosCameraSensor(node, "camera/image_raw").frame()`` spins ``node`` until an image newer
than the last one arrives and returns it as a :class:`~petri_imitation.embodiment.Frame`
(RGB uint8, shape (H, W, 3); ``time_s`` the image's stamp; ``index`` counting from 0), for the
same perception as the simulated camera's frames. No image within ``timeout_s`` raises RosError.
"""

from __future__ import annotations

import time
from typing import Any

from ..embodiment import Frame
from .errors import RosError
from .messages import image_array, require_ros

__all__ = ["RosCameraSensor"]


class RosCameraSensor:
    """Frames from an image topic (see the module docstring)."""

    def __init__(self, node: Any, topic: str = "camera/image_raw", *, timeout_s: float = 5.0,
                 executor: Any = None) -> None:
        Image = require_ros("sensor_msgs.msg").Image
        executors = require_ros("rclpy.executors")
        qos = require_ros("rclpy.qos")
        self.node, self.topic, self.timeout_s = node, topic, timeout_s
        self.executor = executor or executors.SingleThreadedExecutor(context=node.context)
        if executor is None:
            self.executor.add_node(node)
        self._latest: Any = None
        self._fresh = False
        self._index = 0
        self.subscription = node.create_subscription(Image, topic, self._receive, qos.QoSProfile(depth=1))

    def _receive(self, msg: Any) -> None:
        self._latest, self._fresh = msg, True

    def frame(self) -> Frame:
        """The next image as a Frame (see the module docstring)."""
        end = time.monotonic() + self.timeout_s
        while not self._fresh:
            if time.monotonic() > end:
                raise RosError(f"no image on topic {self.topic!r} within {self.timeout_s} s")
            self.executor.spin_once(timeout_sec=0.02)
        msg, self._fresh = self._latest, False
        stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        frame = Frame(self._index, float(stamp), image_array(msg))
        self._index += 1
        return frame
