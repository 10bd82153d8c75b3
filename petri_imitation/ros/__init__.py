"""ROS 2 for the robot (the ``[ros]`` extra): a Body that sends actions as goals to an action
server, a Sensor reading frames from an image topic, and stand-ins of a robot's controller
and camera for tests. See ``docs/ros.md``. Importing this package does not import rclpy;
using it without ROS 2 raises a RosError saying what to install."""

from .errors import RosError

__all__ = ["RosError"]
