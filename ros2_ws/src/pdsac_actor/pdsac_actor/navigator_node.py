"""The navigator node: flies an exported policy (or a checkpoint) in real time, goals from an
action or a topic. A thin shell over pdsac_actor.navigation_core (every decision is there).

    ros2 run pdsac_actor navigator --ros-args -p policy:=policy.onnx \
        [-r __ns:=/hydrone] [-r scan:=/lidar/scan] [-r goal:=/clicked_point] \
        [-p speed_scale:=0.5] [-p control_rate:=5.0] [-p stale_timeout:=0.5]
        [-p monitor_margin:=0.05]  (the collision monitor, off by default)

Topics (relative, so namespaces and remapping work):
    scan        sensor_msgs/LaserScan, sensor-data QoS; its beam count and field of view must
                fit the policy's metadata, else the node stops at once with one line (exit 2)
    odom        nav_msgs/Odometry (pose in the odometry frame), sensor-data QoS
    range/up, range/down   sensor_msgs/Range, only for a policy trained with them
    goal        geometry_msgs/PointStamped (RViz's Publish Point sends /clicked_point: remap
                it), reliable; a new goal preempts the running one
    cmd_vel     geometry_msgs/Twist (linear.x, angular.z, linear.z), reliable, depth 1
    navigate_to_point   action hydrone_msgs/action/NavigateToPoint: goal a PointStamped,
                feedback distance left and time flown each step, result the outcome
Goals must be in the odometry's frame (frame_id empty or the odometry's header.frame_id).
Against the sim node use -r __ns:=/hydrone and remap goal: the sim publishes its own
episode goal on /hydrone/goal at every reset, which would otherwise become the navigator's.

The ONNX path imports no torch (onnxruntime only); a checkpoint (.pt) path loads torch.
Exit status: 0 after SIGINT / SIGTERM (zero command, running goal aborted), 2 on bad
parameters, an unusable policy file or a scan that does not fit the policy.
"""

from __future__ import annotations

import dataclasses
import signal
import sys
import time

import numpy as np
import rclpy
from geometry_msgs.msg import PointStamped, Twist
from hydrone_msgs.action import NavigateToPoint
from hydrone_sim.ros_util import FastSpinner
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.duration import Duration
from rclpy.exceptions import ParameterException
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future
from rclpy.utilities import remove_ros_args
from sensor_msgs.msg import LaserScan, Range

from pdsac_actor.navigation_core import NavigationCore, Output, ScanMismatch
from pdsac_actor.onnx_policy import PolicyLoadError, load_policy

# name -> (default, description, range or None)
PARAMS = {
    "policy": ("", "exported policy (.onnx, runs without torch) or learner checkpoint (.pt)",
               None),
    "sim_config": ("", "checkpoint only: the run's task settings file (sim_params.yaml); "
                   "empty: <run>/sim_params.yaml when present, else config/sim.yaml", None),
    "control_rate": (0.0, "Hz of the wall-clock timer that repeats cmd_vel and checks for "
                     "stale data; 0: 1 / the policy's control period", (0.0, 1000.0)),
    "stale_timeout": (0.5, "s: scan or odometry older than this stops the drone and aborts "
                      "the goal", (1e-3, 60.0)),
    "speed_scale": (1.0, "(0, 1]: every command is scaled by this (cautious first flights)",
                    (1e-3, 1.0)),
    "max_steps": (0, "control steps before a goal times out; 0: the policy's episode length",
                  (0, 10**9)),
    "monitor_margin": (-1.0, "m: limit the forward command where the scan's outline would come "
                       "nearer than the collision range + this (hydrone_sim.monitor); < 0: off",
                       (-1.0, 10.0)),
}
RESULT_CODES = {"arrived": NavigateToPoint.Result.ARRIVED,
                "collision": NavigateToPoint.Result.COLLISION,
                "timeout": NavigateToPoint.Result.TIMEOUT,
                "aborted": NavigateToPoint.Result.ABORTED,
                "canceled": NavigateToPoint.Result.CANCELED}


class StartupError(Exception):
    """Bad parameters or an unusable policy: one line, exit status 2."""


def _descriptor(name: str, doc: str, bounds) -> ParameterDescriptor:
    d = ParameterDescriptor(name=name, description=doc, read_only=True)
    if bounds and isinstance(bounds[0], float):
        d.floating_point_range = [FloatingPointRange(from_value=bounds[0], to_value=bounds[1])]
    elif bounds:
        d.integer_range = [IntegerRange(from_value=bounds[0], to_value=bounds[1], step=1)]
    return d


def _seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


class NavigatorNode(Node):
    def __init__(self) -> None:
        super().__init__("navigator")
        p = {}
        for name, (default, doc, bounds) in PARAMS.items():
            try:
                p[name] = self.declare_parameter(name, default,
                                                 _descriptor(name, doc, bounds)).value
            except ParameterException as err:
                why = " ".join(str(err).split()).removesuffix(f": {name}")
                raise StartupError(f"parameter {name}: {why}") from None
        if not p["policy"]:
            raise StartupError("no policy given (-p policy:=policy.onnx or a checkpoint .pt)")
        try:
            loaded = load_policy(p["policy"], p["sim_config"] or None)
        except PolicyLoadError as err:
            raise StartupError(str(err)) from None
        task = loaded.task
        if p["max_steps"]:
            config = dataclasses.replace(task.config, max_steps=p["max_steps"])
            task = type(task)(None, config, task.sim_config)
        meta = loaded.meta
        rate = p["control_rate"] or 1.0 / meta["control_period"]
        policy = loaded.policy
        if p["monitor_margin"] >= 0:
            from hydrone_sim.monitor import CollisionMonitor, Monitored

            policy = Monitored(policy, CollisionMonitor(task, margin=p["monitor_margin"]))
        self.core = NavigationCore(task, policy, meta["observation"], rate,
                                   p["stale_timeout"], p["speed_scale"])
        self.fatal = ""
        self.odom_frame = "odom"
        self._goals: dict[int, tuple] = {}  # core goal id -> (goal handle, Future)
        self._handle_ids: dict[bytes, int] = {}

        self.cmd_pub = self.create_publisher(
            Twist, "cmd_vel", QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
        self.hot = [  # taken by the spinner directly (see main)
            self.create_subscription(LaserScan, "scan", self.on_scan, qos_profile_sensor_data),
            self.create_subscription(Odometry, "odom", self.on_odom, qos_profile_sensor_data)]
        for i, name in enumerate(("range/up", "range/down")[: self.core.n_vertical]):
            self.create_subscription(Range, name, lambda m, i=i: self.on_range(i, m),
                                     qos_profile_sensor_data)
        self.create_subscription(PointStamped, "goal", self.on_goal_topic,
                                 QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE))
        self.action = ActionServer(
            self, NavigateToPoint, "navigate_to_point", execute_callback=self.execute,
            goal_callback=self.on_goal_request, handle_accepted_callback=self.on_accepted,
            cancel_callback=self.on_cancel)
        self.timer_period = 1.0 / rate  # the wall-clock timer of main's loop (on_timer)
        # Until then main's loop also spins the executor itself: the action server's tasks
        # (execute, result replies) run there, and the FastSpinner wakes it only for entities.
        self.executor_due = 0.0
        obs = meta["observation"]
        self.get_logger().info(
            f"{loaded.kind} policy {p['policy']}: {obs['n_beams']} beams, obs_dim "
            f"{meta['obs_dim']}, trained {meta['training']['updates']} updates in "
            f"{meta['training']['world']}; control rate {rate:g} Hz, stale_timeout "
            f"{p['stale_timeout']:g} s, speed_scale {p['speed_scale']:g}")

    # --- sensors ------------------------------------------------------------------------
    def on_scan(self, msg: LaserScan) -> None:
        ranges = np.frombuffer(msg.ranges, dtype=np.float32)
        try:
            self.core.check_scan(len(ranges), msg.angle_min, msg.angle_increment)
        except ScanMismatch as err:
            self.fatal = f"refusing the scan on {self.resolve_topic_name('scan')}: {err}"
            return
        self.apply(self.core.on_scan(ranges, _seconds(msg.header.stamp), time.monotonic()))

    def on_odom(self, msg: Odometry) -> None:
        self.odom_frame = msg.header.frame_id or self.odom_frame
        p, o = msg.pose.pose.position, msg.pose.pose.orientation
        self.apply(self.core.on_odom((p.x, p.y, p.z), (o.x, o.y, o.z, o.w),
                                     _seconds(msg.header.stamp), time.monotonic()))

    def on_range(self, index: int, msg: Range) -> None:
        self.apply(self.core.on_vertical(index, msg.range, time.monotonic()))

    def on_timer(self) -> None:
        self.apply(self.core.tick(time.monotonic()))

    # --- goals --------------------------------------------------------------------------
    def _target(self, point: PointStamped):
        """xyz of a goal in the odometry frame, or a one-line reason to refuse it."""
        frame = point.header.frame_id
        if frame not in ("", self.odom_frame):
            return None, f"goal frame {frame!r} is not the odometry frame {self.odom_frame!r}"
        xyz = np.array([point.point.x, point.point.y, point.point.z])
        if not np.isfinite(xyz).all():
            return None, f"goal has NaN or inf: {xyz.tolist()}"
        return xyz, ""

    def on_goal_topic(self, msg: PointStamped) -> None:
        xyz, why = self._target(msg)
        if xyz is None:
            self.get_logger().warning(f"ignoring a goal on {self.resolve_topic_name('goal')}: "
                                      f"{why}")
            return
        goal_id, out = self.core.set_goal(xyz, time.monotonic())
        self.get_logger().info(f"goal {goal_id} (topic): {xyz.round(3).tolist()}")
        self.apply(out)

    def on_goal_request(self, request) -> GoalResponse:
        xyz, why = self._target(request.target)
        if xyz is None:
            self.get_logger().warning(f"rejecting an action goal: {why}")
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def on_accepted(self, handle) -> None:
        xyz, _ = self._target(handle.request.target)
        goal_id, out = self.core.set_goal(xyz, time.monotonic())
        self._goals[goal_id] = (handle, Future(executor=self.executor))
        self._handle_ids[bytes(handle.goal_id.uuid)] = goal_id
        self.get_logger().info(f"goal {goal_id} (action): {xyz.round(3).tolist()}")
        self.apply(out)  # the preempted goal ends first
        handle.execute()
        self.executor_due = time.monotonic() + 1.0

    def on_cancel(self, handle) -> CancelResponse:
        goal_id = self._handle_ids.get(bytes(handle.goal_id.uuid))
        if goal_id is not None:
            self.apply(self.core.cancel(goal_id, time.monotonic()))
        return CancelResponse.ACCEPT

    async def execute(self, handle):
        goal_id = self._handle_ids[bytes(handle.goal_id.uuid)]
        end = await self._goals[goal_id][1]
        del self._goals[goal_id], self._handle_ids[bytes(handle.goal_id.uuid)]
        result = NavigateToPoint.Result(outcome=RESULT_CODES[end.outcome], message=end.message,
                                        distance=float(end.distance),
                                        time_flown=float(end.time_flown))
        if end.outcome == "arrived":
            handle.succeed()
        elif end.outcome == "canceled" and handle.is_cancel_requested:
            handle.canceled()
        else:
            handle.abort()
        return result

    # --- output -------------------------------------------------------------------------
    def apply(self, out: Output) -> None:
        if out.cmd is not None:
            msg = Twist()
            msg.linear.x, msg.angular.z, msg.linear.z = (float(v) for v in out.cmd)
            self.cmd_pub.publish(msg)
        if out.feedback is not None and out.feedback.goal_id in self._goals:
            fb = NavigateToPoint.Feedback(distance_left=float(out.feedback.distance),
                                          time_flown=float(out.feedback.time_flown))
            self._goals[out.feedback.goal_id][0].publish_feedback(fb)
        for end in out.ended:
            text = (f"goal {end.goal_id}: {end.message} (distance {end.distance:.2f} m, "
                    f"{end.time_flown:.1f} s flown)")
            if end.outcome == "arrived":  # one call site per severity (rclpy requires it)
                self.get_logger().info(text)
            else:
                self.get_logger().warning(text)
            if end.goal_id in self._goals:
                self._goals[end.goal_id][1].set_result(end)
                self.executor_due = time.monotonic() + 1.0

    def shutdown(self) -> None:
        """Zero command, the running goal aborted, results delivered; then the publisher
        waits (1 s at most) until the zero command is acknowledged."""
        self.apply(self.core.shutdown(time.monotonic()))
        deadline = time.monotonic() + 1.0
        spins = 0  # a few more after the last result: the action server sends it in a task
        while (self._goals or spins < 5) and time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.02)
            spins = spins + 1 if not self._goals else 0
        self.cmd_pub.wait_for_all_acked(Duration(seconds=1.0))


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv if argv is None else argv
    try:
        extra = remove_ros_args(argv)[1:]
    except Exception as err:  # rclpy's RCLInvalidROSArgsError lives in a private module
        print(f"navigator: bad ROS arguments: {' '.join(str(err).split()).split(', at /')[0]}",
              file=sys.stderr)
        return 2
    if extra:
        print(f"navigator: unexpected arguments {extra}; use --ros-args -p name:=value",
              file=sys.stderr)
        return 2
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    stop: list[int] = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda signum, frame: stop.append(signum))
    node, status = None, 0
    try:
        node = NavigatorNode()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        # The hot subscriptions (scan, odom) are taken straight from the wait set, and the
        # wall-clock timer (time.monotonic) runs in this loop: an rclpy timer and the executor's
        # path for each message cost ~0.5 ms of CPU per control step more (bench_navigator).
        spinner = FastSpinner(node, executor, hot=node.hot)
        next_tick = time.monotonic() + node.timer_period
        while not stop and not node.fatal:
            spinner.spin_once(timeout_sec=max(0.0, min(0.1, next_tick - time.monotonic())))
            if time.monotonic() >= next_tick:
                node.on_timer()
                next_tick = max(next_tick + node.timer_period, time.monotonic())
            if time.monotonic() < node.executor_due:
                executor.spin_once(timeout_sec=0)
        node.shutdown()
        if node.fatal:
            print(f"navigator: {node.fatal}", file=sys.stderr)
            status = 2
        executor.shutdown()
    except StartupError as err:
        print(f"navigator: {err}", file=sys.stderr)
        status = 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return status


if __name__ == "__main__":
    sys.exit(main())
