"""ROS 2 on loopback, in-process: a real action server stands in for the arm's controller (it
moves a simulated NAO arm along the path by inverse kinematics), a camera topic publishes
frames of the block world's camera. Goal, feedback, result, cancel, abort (a failing outcome),
frames from the topic."""

from __future__ import annotations

import os
from collections.abc import Iterator

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy", reason="the [ros] extra (ros-rclpy and its messages) is not installed")
pytest.importorskip("test_msgs.action", reason="the [ros] extra (ros-test-msgs) is not installed")
pytest.importorskip("sensor_msgs.msg", reason="the [ros] extra (ros-sensor-msgs) is not installed")

from petri_imitation.embodiment import Action, Body, Frame, Outcome, Sensor  # noqa: E402
from petri_imitation.robot.ik import IKSolver  # noqa: E402
from petri_imitation.robot.kinematics import NaoArm  # noqa: E402
from petri_imitation.ros import RosError  # noqa: E402
from petri_imitation.ros.body import RosBody  # noqa: E402
from petri_imitation.ros.messages import image_array, image_message  # noqa: E402
from petri_imitation.ros.sensor import RosCameraSensor  # noqa: E402
from petri_imitation.ros.standin import ArmControllerStandIn, CameraStandIn, spin_in_background  # noqa: E402
from petri_imitation.states import ObjectState  # noqa: E402


@pytest.fixture(scope="module")
def context() -> Iterator[object]:
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")  # loopback only
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=100 + os.getpid() % 100)
    yield ctx
    rclpy.shutdown(context=ctx)


class SimulatedArm:
    """The world behind the stand-in controller: a NAO arm following the path by IK, and the
    blocks' states; carrying ``fail_block`` fails as a missed grasp."""

    def __init__(self, fail_block: str | None = None) -> None:
        self.arm, self.solver = NaoArm("left"), IKSolver(NaoArm("left"))
        self.q = np.zeros(5)
        self.visited: list[np.ndarray] = []
        self.scene: dict[str, ObjectState] = {}
        self.fail_block = fail_block

    def track(self, point: np.ndarray) -> float:
        """Move the hand to the path point (table mm, mapped into the arm's reach); the IK error."""
        target = np.array([150.0, 120.0 + 0.1 * point[0], 20.0 + 0.1 * point[1]])
        result = self.solver.solve(target, self.q)
        self.q = result.q
        self.visited.append(self.arm.forward(self.q))
        return float(result.error_mm)

    def carry(self, action: Action) -> Outcome:
        if action.block == self.fail_block:
            return Outcome(False, "the grasp missed")
        self.scene[action.block] = action.target
        return Outcome(True)


@pytest.fixture()
def rig(context, request):
    """A client node with a RosBody, a server node with the stand-in, spun in the background."""
    name = f"carry_{request.node.name.replace('[', '_').replace(']', '_')}"
    arm = SimulatedArm(fail_block="blue")
    server_node = rclpy.create_node("arm_controller", context=context)
    client_node = rclpy.create_node("robot", context=context)
    standin = ArmControllerStandIn(server_node, arm, name, track=arm.track, step_s=0.01)
    executor = spin_in_background([server_node])
    body = RosBody(client_node, name, server_timeout_s=5.0, result_timeout_s=10.0)
    yield body, standin, arm
    body.close()
    executor.shutdown()
    server_node.destroy_node()
    client_node.destroy_node()


def _action(block: str, points: int = 5) -> Action:
    path = np.column_stack([np.linspace(0.0, 80.0, points), np.linspace(0.0, 40.0, points)])
    return Action(block, ObjectState(block, "CL", "red"), path, "carry", "t2")


def test_goal_feedback_result_move_the_simulated_arm(rig):
    body, standin, arm = rig
    assert isinstance(body, Body)
    outcome = body.carry(_action("green"))
    assert outcome.ok and outcome.cause is None
    assert [f["done"] for f in body.feedback] == [1, 2, 3, 4, 5] and body.feedback[-1]["total"] == 5
    assert all(f["error_mm"] < 0.1 for f in body.feedback)
    assert arm.scene == {"green": ObjectState("green", "CL", "red")}
    # the arm went along the path: its hand moved 8 mm sideways and 4 mm up in its frame
    hand = np.array(arm.visited)
    assert hand.shape == (5, 3) and np.allclose(hand[-1] - hand[0], [0.0, 8.0, 4.0], atol=0.1)
    assert outcome.detail["transition"] == "t2" and outcome.detail["points_done"] == 5
    assert standin.goals[-1]["status"] == "succeeded"


def test_an_aborted_action_is_the_failing_outcome_with_its_cause(rig):
    body, standin, arm = rig
    outcome = body.carry(_action("blue"))
    assert outcome == Outcome(False, "the grasp missed", outcome.detail)
    assert outcome.detail["code"] == 1 and "blue" not in arm.scene
    assert standin.goals[-1]["status"] == "aborted"
    assert body.carry(_action("green")).ok  # the controller goes on with the next goal


def test_cancel_during_the_action(rig):
    body, standin, arm = rig
    body.on_feedback = lambda data: body.cancel() if data["done"] == 3 else None
    outcome = body.carry(_action("green", points=40))
    assert not outcome.ok and outcome.cause == "canceled"
    assert 3 <= len(body.feedback) < 40 and "green" not in arm.scene
    assert standin.goals[-1]["status"] == "canceled"


def test_no_server_is_a_clear_error(context):
    node = rclpy.create_node("lonely", context=context)
    body = RosBody(node, "nobody_serves_this", server_timeout_s=0.2)
    with pytest.raises(RosError, match="no action server 'nobody_serves_this' answered within 0.2 s"):
        body.carry(_action("green"))
    body.close()
    node.destroy_node()


class WorldCamera:
    """The block world's camera as a sensor: a frame every 0.1 s of world time."""

    def __init__(self) -> None:
        from petri_imitation.world.camera import Camera
        from petri_imitation.world.physics import BlockWorld

        self.world = BlockWorld({"red": -100.0, "blue": 22.0, "green": 150.0}, hand_start_mm=(0.0, 200.0))
        self.camera, self.k, self.sent = Camera(perturb=0.0), 0, []

    def frame(self) -> Frame:
        self.world.settle(0.1)
        self.k += 1
        image = self.camera.render(self.world, self.k).image
        self.sent.append(image)
        return Frame(self.k, 0.1 * self.k, image)


def test_frames_from_an_image_topic(context):
    pub_node, sub_node = rclpy.create_node("camera", context=context), rclpy.create_node("eyes", context=context)
    camera = WorldCamera()
    assert isinstance(camera, Sensor)
    standin = CameraStandIn(pub_node, camera, "test/image_raw")
    sensor = RosCameraSensor(sub_node, "test/image_raw", timeout_s=5.0)
    assert isinstance(sensor, Sensor)
    frames = []
    for _ in range(3):
        deadline = 50
        while not sensor._fresh and deadline:  # publish until the subscription has matched
            standin.publish()
            sensor.executor.spin_once(timeout_sec=0.05)
            deadline -= 1
        frames.append(sensor.frame())
    assert [f.index for f in frames] == [0, 1, 2] and all(f.kind == "camera" for f in frames)
    sent = {round(0.1 * (k + 1), 6): img for k, img in enumerate(camera.sent)}
    for f in frames:
        assert f.image is not None and f.image.shape == (240, 320, 3)
        assert np.array_equal(f.image, sent[round(f.time_s, 6)])
        assert len(np.unique(f.image.reshape(-1, 3), axis=0)) > 4  # table, background and three blocks
    empty = RosCameraSensor(sub_node, "test/no_camera", timeout_s=0.1)
    with pytest.raises(RosError, match="no image on topic 'test/no_camera' within 0.1 s"):
        empty.frame()
    pub_node.destroy_node()
    sub_node.destroy_node()


def test_image_encodings():
    rgb = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)
    msg = image_message(rgb, stamp_s=1.5)
    assert (msg.encoding, msg.step, msg.header.stamp.sec, msg.header.stamp.nanosec) == ("rgb8", 9, 1, 500_000_000)
    assert np.array_equal(image_array(msg), rgb)
    msg.encoding, msg.data = "bgr8", rgb[:, :, ::-1].tobytes()
    assert np.array_equal(image_array(msg), rgb)
    msg.encoding, msg.step, msg.data = "mono8", 3, rgb[:, :, 0].tobytes()
    assert np.array_equal(image_array(msg)[:, :, 2], rgb[:, :, 0])
    msg.encoding = "yuv422"
    with pytest.raises(RosError, match="image encoding 'yuv422' is not one of"):
        image_array(msg)


# ---------------------------------------------------------------- end to end: abort -> recovery


class Slipping:
    """The arm behind the controller: the world's NAO arms, whose first ``misses`` carries slip (nothing moves)."""

    def __init__(self, body: Body, misses: int = 1) -> None:
        self.body, self.misses = body, misses

    def carry(self, action: Action) -> Outcome:
        if self.misses > 0:
            self.misses -= 1
            return Outcome(False, "the gripper slipped")
        return self.body.carry(action)


class RosWorld:
    """The physical world as the robot meets it through ROS 2: each action a goal to the controller's
    stand-in, each frame an image from the camera topic (published on demand by the camera's stand-in)."""

    kind = "physical via ros"

    def __init__(self, world, body: RosBody, camera: CameraStandIn, sensor: RosCameraSensor) -> None:
        self.world, self.body, self.camera, self.topic = world, body, camera, sensor
        self.sensor = self

    def frame(self) -> Frame:
        for _ in range(100):  # until the subscription has matched and the image arrived
            self.camera.publish()
            self.topic.executor.spin_once(timeout_sec=0.02)
            if self.topic._fresh:
                break
        return self.topic.frame()

    @property
    def time_s(self) -> float:
        return self.world.time_s

    def wait(self, seconds: float) -> None:
        self.world.wait(seconds)

    def truth(self) -> dict[str, ObjectState]:
        return self.world.truth()


def test_an_aborted_action_is_its_failing_outcome_and_recovery_takes_over(context):
    from petri_imitation.embodiment import Embodiment
    from petri_imitation.experiments.session import physical_world, run_task
    from petri_imitation.world.layout import TASKS
    from tests.learned import learned

    watched = learned("three_blocks")
    definition = TASKS["three_blocks"]
    world = physical_world(definition.initial_scene(), definition.initial_x_mm, seed=5,
                           positions_mm=watched.task.positions_mm)
    nodes = [rclpy.create_node(n, context=context) for n in ("nao_controller", "nao_camera", "robot_e2e", "eyes_e2e")]
    standin = ArmControllerStandIn(nodes[0], Slipping(world.body), "carry_e2e")
    camera = CameraStandIn(nodes[1], world.sensor, "e2e/image_raw")
    spinner = spin_in_background(nodes[:1])
    body = RosBody(nodes[2], "carry_e2e", server_timeout_s=5.0, result_timeout_s=60.0)
    ros_world = RosWorld(world, body, camera, RosCameraSensor(nodes[3], "e2e/image_raw", timeout_s=5.0))
    assert isinstance(ros_world, Embodiment)
    try:
        stopped, _ = run_task(watched.task, ros_world, watched.perception)  # by default a failed action stops
        assert not stopped.reached_goal and stopped.reason.endswith("could not be carried out: the gripper slipped")
        assert [g["status"] for g in standin.goals] == ["aborted"]
        standin.body = Slipping(world.body)  # the next first carry slips again
        result, _ = run_task(watched.task, ros_world, watched.perception, failed_actions="recover")
    finally:
        body.close()
        spinner.shutdown()
        for node in nodes:
            node.destroy_node()
    plan = watched.task.plan()
    assert result.reached_goal and result.world_at_goal  # the world's truth: the goal
    assert [g["status"] for g in standin.goals[1:]] == ["aborted"] + ["succeeded"] * len(plan)
    failed = next(e for e in result.events if e.kind == "action_failed")
    assert failed.detail["cause"].endswith("the gripper slipped") and failed.transition == plan[0]
    known = next(e for e in result.events if e.kind == "known_error")  # recovery: a new plan from what it sees
    assert known.transition == plan[0] and known.detail["plan"] == plan
    assert result.fired == [plan[0], *plan] and camera.published > 0
    assert all(f.kind == "camera" for f, _ in result.looks)
