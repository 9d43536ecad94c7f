"""The navigator node against a scripted robot in this process: remapped topics, the action
(feedback, arrival, preemption, cancel), the goal topic, stale sensors, a mismatching scan, the
shutdown stop, and no torch on the ONNX path."""

from __future__ import annotations

import math
import signal
import subprocess
import sys
import time

import pytest
import rclpy
from geometry_msgs.msg import PointStamped, Twist
from hydrone_msgs.action import NavigateToPoint
from nav_msgs.msg import Odometry
from pdsac_actor.goal_client import OUTCOME_NAMES, GoalClient
from pdsac_actor.steering_policy import save_steering_checkpoint
from pdsac_learner.export import export_policy, lidar_fan
from rclpy.action import ActionClient
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import LaserScan

pytestmark = pytest.mark.ros

NS = "/robot"
SCAN_TOPIC = "/lidar/scan"  # remapped: -r scan:=/lidar/scan


@pytest.fixture(scope="module")
def policy_files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("policy")
    ckpt = save_steering_checkpoint(folder / "steer.pt")
    onnx_path, _ = export_policy(ckpt, folder / "steer.onnx")
    return onnx_path, ckpt


class Robot:
    """Publishes a scan and the odometry of the same stamp every `period` s (the sim's order)
    while `sensing`, records every cmd_vel, and carries action clients."""

    def __init__(self, domain: int, n_beams: int = 23, period: float = 0.05) -> None:
        self.context = rclpy.context.Context()
        rclpy.init(context=self.context, domain_id=domain)
        self.node = rclpy.create_node("robot", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.scan_pub = self.node.create_publisher(LaserScan, SCAN_TOPIC, qos_profile_sensor_data)
        self.odom_pub = self.node.create_publisher(Odometry, f"{NS}/odom", qos_profile_sensor_data)
        self.goal_pub = self.node.create_publisher(
            PointStamped, f"{NS}/goal", QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
        self.cmds: list[tuple[float, tuple]] = []
        self.node.create_subscription(
            Twist, f"{NS}/cmd_vel",
            lambda m: self.cmds.append((time.monotonic(), (m.linear.x, m.angular.z, m.linear.z))),
            10)
        self.client = GoalClient(self.node, f"{NS}/navigate_to_point")
        self.raw = ActionClient(self.node, NavigateToPoint, f"{NS}/navigate_to_point")
        self.scan = LaserScan()
        self.scan.header.frame_id = "base_link"
        self.scan.angle_min, self.scan.angle_increment = lidar_fan(n_beams, 2 * math.pi)
        self.scan.ranges = [math.inf] * n_beams
        self.position = [0.0, 0.0, 2.5]
        self.sensing, self.period, self.stamp, self._next = True, period, 0.0, 0.0

    def publish(self) -> None:
        self.stamp += 0.2
        sec, nsec = int(self.stamp), int(round((self.stamp % 1) * 1e9))
        self.scan.header.stamp.sec, self.scan.header.stamp.nanosec = sec, nsec
        self.scan_pub.publish(self.scan)
        odom = Odometry()
        odom.header.frame_id, odom.child_frame_id = "odom", "base_link"
        odom.header.stamp.sec, odom.header.stamp.nanosec = sec, nsec
        p = odom.pose.pose.position
        p.x, p.y, p.z = self.position
        odom.pose.pose.orientation.w = 1.0
        self.odom_pub.publish(odom)

    def spin(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while True:
            now = time.monotonic()
            if self.sensing and now >= self._next:
                self._next = now + self.period
                self.publish()
            if now >= end:
                return
            self.executor.spin_once(timeout_sec=min(0.01, end - now))

    def spin_until(self, predicate, timeout: float, what: str):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            value = predicate()
            if value:
                return value
            self.spin(0.02)
        pytest.fail(f"timed out after {timeout} s waiting for {what}")

    def send(self, xyz, frame="odom"):
        goal = NavigateToPoint.Goal()
        goal.target.header.frame_id = frame
        goal.target.point.x, goal.target.point.y, goal.target.point.z = xyz
        feedback = []
        future = self.raw.send_goal_async(goal, feedback_callback=lambda m: feedback.append(
            m.feedback))
        handle = self.spin_until(lambda: future.done() and future.result(), 20, "goal response")
        return handle, feedback

    def result(self, handle, timeout=20.0):
        future = handle.get_result_async()
        response = self.spin_until(lambda: future.done() and future.result(), timeout, "result")
        return OUTCOME_NAMES[response.result.outcome], response.result

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        self.context.try_shutdown()


def start_navigator(procs, ros_env, policy, *params):
    args = [sys.executable, "-m", "pdsac_actor.navigator_node", "--ros-args", "-r",
            f"__ns:={NS}", "-r", f"scan:={SCAN_TOPIC}", "-p", f"policy:={policy}",
            "-p", "control_rate:=20.0"]
    for p in params:
        args += ["-p", p]
    return procs.start(args, env=ros_env)  # a few log lines: the pipe never fills


@pytest.fixture
def robot(ros_domain_env):
    r = Robot(ros_domain_env)
    yield r
    r.close()


def test_action_goal_feedback_arrival_preemption_topic_goal_and_cancel(
        policy_files, procs, ros_env, robot):
    nav = start_navigator(procs, ros_env, policy_files[0])
    robot.spin_until(lambda: robot.raw.server_is_ready(), 30, "the navigator's action server")
    # 1. An action goal straight ahead: it flies (forward, no turn), feedback every step.
    handle, feedback = robot.send((3.0, 0.0, 2.5))
    assert handle.accepted
    robot.spin_until(lambda: len(feedback) >= 3, 10, "feedback")
    assert feedback[0].distance_left == pytest.approx(3.0, abs=1e-5)
    flown = [fb.time_flown / 0.2 for fb in feedback[:3]]  # sensor stamps, 0.2 s apart
    assert flown[0] == 0.0 and flown[0] < flown[1] < flown[2]
    assert all(abs(f - round(f)) < 1e-3 for f in flown)
    linear, angular, vertical = robot.cmds[-1][1]
    assert linear == pytest.approx(0.25 * math.tanh(3.0)) and angular == vertical == 0.0
    robot.position = [2.5, 0.0, 2.5]  # 0.5 m from the goal: arrived
    outcome, result = robot.result(handle)
    assert outcome == "arrived" and result.distance == pytest.approx(0.5)
    robot.spin(0.2)
    assert robot.cmds[-1][1] == (0.0, 0.0, 0.0)

    # 2. A second action goal preempts the first; the goal topic preempts that one.
    robot.position = [0.0, 0.0, 2.5]
    first, _ = robot.send((0.0, 3.0, 2.5))
    robot.spin_until(lambda: robot.cmds[-1][1][1] > 0, 10, "a left turn to the first goal")
    assert robot.cmds[-1][1][1] == pytest.approx(0.1 * math.tanh(10 * math.pi / 2))
    second, _ = robot.send((0.0, -3.0, 2.5))
    outcome, result = robot.result(first)
    assert (outcome, result.message) == ("aborted", "preempted by a new goal")
    robot.spin_until(lambda: robot.cmds[-1][1][1] < 0, 5, "a right turn to the second goal")
    point = PointStamped()
    point.header.frame_id = "odom"
    point.point.x, point.point.y, point.point.z = -3.0, 0.0, 2.5
    robot.goal_pub.publish(point)
    outcome, result = robot.result(second)
    assert (outcome, result.message) == ("aborted", "preempted by a new goal")

    # 3. A goal in a foreign frame is rejected; cancel stops the drone.
    bad, _ = robot.send((1.0, 1.0, 1.0), frame="map")
    assert not bad.accepted
    third, _ = robot.send((3.0, 0.0, 2.5))
    robot.spin_until(lambda: robot.cmds[-1][1][0] > 0.2, 5, "forward flight")
    cancel = third.cancel_goal_async()
    robot.spin_until(lambda: cancel.done(), 10, "the cancel response")
    outcome, result = robot.result(third)
    assert outcome == "canceled"
    assert robot.cmds[-1][1] == (0.0, 0.0, 0.0)
    count = len(robot.cmds)
    robot.spin(0.5)  # no goal: nothing more is published
    assert len(robot.cmds) == count
    assert nav.poll() is None


def test_stale_scan_stops_the_drone_and_aborts(policy_files, procs, ros_env, robot):
    start_navigator(procs, ros_env, policy_files[0], "stale_timeout:=0.5")
    robot.spin_until(lambda: robot.raw.server_is_ready(), 30, "the navigator's action server")
    handle, _ = robot.send((3.0, 0.0, 2.5))
    robot.spin_until(lambda: robot.cmds and robot.cmds[-1][1][0] > 0.2, 10, "forward flight")
    robot.sensing = False  # the lidar and odometry stall
    stalled = time.monotonic()
    outcome, result = robot.result(handle)
    assert outcome == "aborted"
    assert "stale_timeout 0.5 s" in result.message and "scan" in result.message
    assert robot.cmds[-1][1] == (0.0, 0.0, 0.0)
    # Until then the timer kept repeating the command at the control rate (20 Hz).
    repeats = [t for t, c in robot.cmds if t > stalled + 0.1 and c[0] > 0.2]
    assert len(repeats) >= 3


def test_monitor_margin_holds_the_drone_short_of_a_wall_ahead(policy_files, procs, ros_env,
                                                           robot):
    """-p monitor_margin: a wall 0.68 m ahead (inside collision_range 0.65 + 0.05) stops the
    forward command of a policy that flies at its goal; once the way is clear it flies."""
    start_navigator(procs, ros_env, policy_files[0], "monitor_margin:=0.05")
    n = len(robot.scan.ranges)
    angles = [robot.scan.angle_min + i * robot.scan.angle_increment for i in range(n)]
    robot.scan.ranges = [0.68 / math.cos(a) if math.cos(a) > 0.1 else math.inf for a in angles]
    robot.spin_until(lambda: robot.raw.server_is_ready(), 30, "the navigator's action server")
    handle, feedback = robot.send((3.0, 0.0, 2.5))
    assert handle.accepted
    robot.spin_until(lambda: len(feedback) >= 5, 10, "five control steps")
    assert robot.cmds and all(c[0] == 0.0 for _, c in robot.cmds)  # held at the wall
    robot.scan.ranges = [math.inf] * n
    robot.spin_until(lambda: robot.cmds[-1][1][0] > 0.2, 10, "forward flight once clear")
    assert robot.cmds[-1][1][0] == pytest.approx(0.25 * math.tanh(3.0))


def test_sigint_commands_zero_and_aborts_the_goal(policy_files, procs, ros_env, robot):
    nav = start_navigator(procs, ros_env, policy_files[1])  # the checkpoint works too (torch)
    robot.spin_until(lambda: robot.raw.server_is_ready(), 60, "the navigator's action server")
    handle, _ = robot.send((3.0, 0.0, 2.5))
    robot.spin_until(lambda: robot.cmds and robot.cmds[-1][1][0] > 0.2, 10, "forward flight")
    procs.signal_group(nav, signal.SIGINT)
    outcome, result = robot.result(handle)
    assert (outcome, result.message) == ("aborted", "the navigator is shutting down")
    robot.spin_until(lambda: nav.poll() is not None, 10, "the navigator to exit")
    assert nav.returncode == 0
    assert robot.cmds[-1][1] == (0.0, 0.0, 0.0)


def test_a_scan_that_does_not_fit_the_policy_is_refused_in_one_line(
        policy_files, procs, ros_env, ros_domain_env):
    robot = Robot(ros_domain_env, n_beams=20)
    try:
        nav = start_navigator(procs, ros_env, policy_files[0])
        robot.spin_until(lambda: nav.poll() is not None, 30, "the navigator to refuse")
    finally:
        robot.close()
    output = nav.stdout.read().strip().splitlines()
    assert nav.returncode == 2
    assert output[-1] == ("navigator: refusing the scan on /lidar/scan: the scan has 20 beams, "
                          "the policy was trained with 23")


def test_bad_policy_and_parameters_are_one_line_and_exit_2(tmp_path, ros_env):
    cases = [(["-p", f"policy:={tmp_path / 'none.onnx'}"],
              f"navigator: policy file {tmp_path / 'none.onnx'} does not exist"),
             ([], "navigator: no policy given (-p policy:=policy.onnx or a checkpoint .pt)")]
    garbage = tmp_path / "garbage.onnx"
    garbage.write_bytes(b"\x00not onnx")
    cases.append((["-p", f"policy:={garbage}"], f"navigator: policy file {garbage} is not a "
                  "usable ONNX model"))
    for params, line in cases:
        proc = subprocess.run([sys.executable, "-m", "pdsac_actor.navigator_node", "--ros-args",
                               *params], capture_output=True, text=True, timeout=60, env=ros_env)
        assert proc.returncode == 2
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith(line), proc.stderr


def test_the_onnx_path_imports_no_torch(policy_files, ros_env):
    code = (
        "import sys, rclpy\n"
        "from pdsac_actor.navigator_node import NavigatorNode\n"
        f"rclpy.init(args=['n', '--ros-args', '-p', 'policy:={policy_files[0]}'])\n"
        "node = NavigatorNode()\n"
        "print(node.core.task.obs_dim, 'onnxruntime' in sys.modules, 'torch' in sys.modules)\n"
        "node.destroy_node(); rclpy.shutdown()\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, env=ros_env)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["26", "True", "False"]
