"""A :class:`~petri_imitation.embodiment.Body` that sends each action as a goal to a ROS 2
action server (the arm's controller), with feedback, cancel and abort.

``RosBody(node).carry(action)`` sends the goal (:mod:`.codecs`: the package's own carry
action by default, ``FollowJointTrajectory`` with :class:`~.codecs.FollowJointTrajectoryCodec`),
spins ``node`` until the result, and returns an :class:`~petri_imitation.embodiment.Outcome`:
``ok`` when the controller succeeded; ``ok=False`` with the controller's cause when it
aborted (the failing outcome of the transition: recovery takes over), ``"canceled"`` when
:meth:`RosBody.cancel` was called during the action, ``"the controller rejected the goal"``,
or a timeout (the goal is then canceled). Each feedback message goes to ``on_feedback`` and
is kept in :attr:`RosBody.feedback`. A server that never answers raises RosError.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable
from typing import Any

from ..embodiment import Action, Outcome
from .codecs import CarryCodec
from .errors import RosError
from .messages import require_ros

__all__ = ["RosBody"]

_SPIN_S = 0.02


class RosBody:
    """Carries out actions through a ROS 2 action server (see the module docstring).

    ``node``: an rclpy node (spun by this body during :meth:`carry` on ``executor``, by default
    a single-threaded executor of its own); ``action_name``: the server's name; ``codec``: how
    actions become goals; ``server_timeout_s`` / ``result_timeout_s``: seconds to wait for the
    server and for a result.
    """

    def __init__(self, node: Any, action_name: str = "carry_block", *, codec: Any = None,
                 server_timeout_s: float = 5.0, result_timeout_s: float = 60.0,
                 on_feedback: Callable[[dict[str, Any]], None] | None = None, executor: Any = None) -> None:
        action = require_ros("rclpy.action")
        executors = require_ros("rclpy.executors")
        self.node, self.action_name = node, action_name
        self.codec = codec if codec is not None else CarryCodec()
        self.codec.attach(node, action_name)
        self.client = action.ActionClient(node, self.codec.action_type, action_name)
        self.server_timeout_s, self.result_timeout_s = server_timeout_s, result_timeout_s
        self.on_feedback = on_feedback
        self.executor = executor or executors.SingleThreadedExecutor(context=node.context)
        if executor is None:
            self.executor.add_node(node)
        self.feedback: list[dict[str, Any]] = []
        self._keys = itertools.count(1)
        self._cancel = False

    def cancel(self) -> None:
        """Ask the controller to cancel the action in progress (safe from a feedback callback)."""
        self._cancel = True

    def _feedback(self, message: Any) -> None:
        data = self.codec.feedback(message.feedback)
        self.feedback.append(data)
        if self.on_feedback is not None:
            self.on_feedback(data)

    def _wait(self, future: Any, seconds: float, handle: Any = None) -> bool:
        """Spin until ``future`` is done (True) or ``seconds`` pass (False); cancels on request."""
        end = time.monotonic() + seconds
        asked = False
        while not future.done():
            if time.monotonic() > end:
                return False
            if handle is not None and self._cancel and not asked:
                handle.cancel_goal_async()
                asked = True
            self.executor.spin_until_future_complete(future, timeout_sec=_SPIN_S)
        return True

    def carry(self, action: Action) -> Outcome:
        """Send ``action`` as a goal and wait for its result (see the module docstring)."""
        if not self.client.wait_for_server(timeout_sec=self.server_timeout_s):
            raise RosError(f"no action server {self.action_name!r} answered within {self.server_timeout_s} s")
        self.feedback, self._cancel = [], False
        start = time.monotonic()
        sent = self.client.send_goal_async(self.codec.goal(action, next(self._keys)), feedback_callback=self._feedback)
        if not self._wait(sent, self.server_timeout_s):
            return Outcome(False, f"the controller did not take the goal within {self.server_timeout_s} s")
        handle = sent.result()
        if not handle.accepted:
            return Outcome(False, "the controller rejected the goal", {"transition": action.transition})
        result = handle.get_result_async()
        if not self._wait(result, self.result_timeout_s, handle):
            handle.cancel_goal_async()
            return Outcome(False, f"no result within {self.result_timeout_s} s; the goal was canceled",
                           {"feedback": len(self.feedback)})
        answer = result.result()
        detail = {"feedback": len(self.feedback), "seconds": round(time.monotonic() - start, 4),
                  "transition": action.transition}
        if self.feedback:
            detail["last_feedback"] = self.feedback[-1]
        return self.codec.outcome(int(answer.status), answer.result, detail)

    def close(self) -> None:
        """Destroy the action client (the node stays the caller's)."""
        self.client.destroy()
