"""The hydrone_sim ROS 2 node: a thin shell that translates topics, a service and parameters
into calls on the ROS-free core (world, physics, task).

    ros2 run hydrone_sim sim --ros-args -p world:=env2 [-p stepping:=realtime] \
        [--params-file my_sim.yaml]

Topics (relative names, in the node's namespace: /hydrone by default, `-r __ns:=/uav1` moves
them, so several sim nodes share one domain): publishes scan, odom, status (one stamp per
control step), with vertical_rangefinders range/up and range/down (sensor_msgs/Range, the same
stamp), goal and markers (the room as visualization_msgs/MarkerArray; both transient local),
/tf (odom -> base_link per step, REP-105, where tf2_msgs is installed) and /clock (simulated
time; both global); subscribes cmd_vel; serves
reset (hydrone_msgs/srv/ResetSim). Those are env 0's. With lockstep stepping it also serves the
batched interface of all n_envs envs (hydrone_sim.vector.VectorSim): batch/cmd
(hydrone_msgs/CommandBatch) -> batch/state (StateBatch), one message each way per control step
of all envs (reliable, depth 10, volatile). Clients: hydrone_sim.lockstep_client.

Stepping:
- "lockstep" (default): each valid cmd_vel advances exactly one control period and publishes
  that step's scan, odom and status; nothing moves without a command. A reset publishes the
  step-0 triple before it answers (its stamp is in the response). Simulated time advances by
  one control period per step and per reset, so stamps are unique and /clock never goes back.
  Scan, odom and status are reliable, depth 10, transient local: a late subscriber (say,
  `ros2 topic echo --once`) still gets the latest step of an idle sim.
- "realtime": a timer steps the sim every control_period / real_time_factor s of wall time,
  holding the last command; the drone stops when no command came for cmd_timeout s.
  Scan, odom and status use the sensor-data profile (best effort).

Batched lockstep: each valid CommandBatch resets the flagged envs (as reset without a
start) and steps the others, then publishes one StateBatch with the batch's sequence and one
simulated-time stamp. Env 0's scan, odom and status are then published only while someone
subscribes to them (debugging works, an unwatched batch costs nothing extra). A batch of the
wrong size or with NaN/inf values is refused: nothing moves, a StateBatch with `error` set
answers, a counter and a throttled warning record it.

Commands with NaN or inf are ignored (no step, a throttled warning); commands beyond the speed
limits are clipped to them. Ranges travel as float32 and poses as float64 exactly as the core
computes them, so a client running hydrone_sim.task sees the in-process observation bit for bit.

It is longer than the project's ~400 lines because SimNode is one role, the ROS shell of VectorSim
(one descriptor per config field, both stepping modes, the single-env and batch interfaces,
markers and /tf); the physics, task, scene and generator are ROS-free modules.
"""

from __future__ import annotations

import array
import dataclasses
import math
import signal
import sys
import time

import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PointStamped, Twist
from hydrone_msgs.msg import CommandBatch, SimStatus, StateBatch
from hydrone_msgs.srv import ResetSim
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import InvalidParameterTypeException, ParameterException
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import (
    DurabilityPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)
from rclpy.signals import SignalHandlerOptions
from rclpy.utilities import remove_ros_args
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import LaserScan, Range
from visualization_msgs.msg import Marker, MarkerArray

from hydrone_sim.config import (
    FIELD_BOUNDS,
    SIM_FIELDS,
    TASK_FIELDS,
    SimConfig,
    TaskConfig,
    default_params_path,
    load_sim_params,
    read_param_file,
)
from hydrone_sim.generator import world_source
from hydrone_sim.ros_util import FastSpinner
from hydrone_sim.scene import world_shapes
from hydrone_sim.vector import VectorSim
from hydrone_sim.world import WorldError, available_worlds

PACKAGE = "hydrone_sim"
DEFAULT_NAMESPACE = "/hydrone"
# The vertical rangefinders (sensor_msgs/Range): a laser point sensor's beam, about 2 deg wide.
RANGEFINDER_FOV = 0.035  # rad
STEPPING_MODES = ("lockstep", "realtime")

# The node's own parameters (the core's SimConfig / TaskConfig fields are declared besides).
# config/sim.yaml may set them too; these are the fallbacks when it does not.
NODE_PARAMS: dict[str, tuple[object, str]] = {
    "stepping": ("lockstep", "lockstep: one control step per cmd_vel; realtime: a timer steps"),
    "real_time_factor": (1.0, "realtime stepping: simulated seconds per wall-clock second"),
    "cmd_timeout": (
        0.5,
        "realtime stepping: s of wall time without cmd_vel before the drone stops",
    ),
    "odom_frame": ("odom", "frame of odometry, goal and status (REP-105)"),
    "base_frame": ("base_link", "frame of the drone's body and its lidar (REP-105)"),
    "seed": (
        0,
        "seed of goal sampling and sim noise (as gymnasium's reset(seed)); reset can reseed; "
        "env i > 0 uses hydrone_sim.vector.env_seed(seed, i)",
    ),
    "n_envs": (
        1,
        "envs (drones) in this node, stepped together by batch/cmd (lockstep only); "
        "env 0 also serves the single-env topics",
    ),
}

# Ranges advertised in the descriptors: the core's bounds (hydrone_sim.config.FIELD_BOUNDS,
# which it checks) plus the node's own parameters; descriptors need finite, closed ranges.
def _descriptor_range(low: float, high: float, low_excluded: bool) -> tuple[float, float]:
    return (low + 1e-9 if low_excluded else low), min(high, 1e9)


FLOAT_RANGES: dict[str, tuple[float, float]] = {
    name: _descriptor_range(low, high, excluded)
    for name, (_, low, high, excluded) in FIELD_BOUNDS.items() if isinstance(low, float)
}
FLOAT_RANGES.update(real_time_factor=(1e-9, 1e9), cmd_timeout=(1e-9, 1e9))
INT_RANGES: dict[str, tuple[int, int]] = {
    name: (low, 10**9) for name, (_, low, _, _) in FIELD_BOUNDS.items() if isinstance(low, int)
}
INT_RANGES["seed"] = (0, 2**63 - 1)
INT_RANGES["n_envs"] = (1, 1024)


STOP = (0.0, 0.0, 0.0)


def tf_message_type():
    """tf2_msgs/msg/TFMessage, or None where no tf2_msgs is installed (a pip-only install
    without the workspace's ros2_ws/vendor/tf2_msgs): the sim then publishes no /tf."""
    try:
        from tf2_msgs.msg import TFMessage
    except ImportError:
        return None
    return TFMessage


def marker_array(world, frame_id: str, stamp: Time) -> MarkerArray:
    """The world's walls and obstacles (hydrone_sim.scene) as one MarkerArray."""
    markers = MarkerArray()
    for i, shape in enumerate(world_shapes(world)):
        m = Marker()
        m.header.frame_id, m.header.stamp = frame_id, stamp
        m.ns, m.id, m.type, m.action = shape.group, i, getattr(Marker, shape.kind.upper()), Marker.ADD
        p, q = m.pose.position, m.pose.orientation
        p.x, p.y, p.z = shape.position.tolist()
        q.x, q.y, q.z, q.w = shape.quaternion.tolist()
        m.scale.x, m.scale.y, m.scale.z = shape.scale.tolist()
        m.color.r, m.color.g, m.color.b, m.color.a = shape.rgba
        m.frame_locked = True
        markers.markers.append(m)
    return markers


class StartupError(Exception):
    """A problem with the node's configuration, reported as one line before exiting."""


def _descriptor(name: str, description: str) -> ParameterDescriptor:
    descriptor = ParameterDescriptor(name=name, description=description, read_only=True)
    if name in FLOAT_RANGES:
        low, high = FLOAT_RANGES[name]
        descriptor.floating_point_range = [FloatingPointRange(from_value=low, to_value=high)]
    if name in INT_RANGES:
        low, high = INT_RANGES[name]
        descriptor.integer_range = [IntegerRange(from_value=low, to_value=high, step=1)]
    return descriptor


def _stamp(nanoseconds: int) -> Time:
    sec, nanosec = divmod(nanoseconds, 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


class SimNode(Node):
    """Owns a VectorSim of n_envs drones (env 0 behind the single-env topics, all of them
    behind the batch topics) and serves it over ROS."""

    def __init__(self) -> None:
        # Relative names in the /hydrone namespace by default; `-r __ns:=/uav1` moves them all.
        super().__init__("hydrone_sim", namespace=DEFAULT_NAMESPACE)
        self.params_file = str(default_params_path())
        sim_cfg, task_cfg, node_cfg = self._declare_parameters()
        self.sim_cfg, self.task_cfg = sim_cfg, task_cfg
        self.stepping = node_cfg["stepping"]
        self.cmd_timeout = node_cfg["cmd_timeout"]
        self.real_time_factor = node_cfg["real_time_factor"]

        self.n_envs = node_cfg["n_envs"]
        if self.n_envs > 1 and self.stepping != "lockstep":
            raise StartupError(f"parameter n_envs: {self.n_envs} envs need lockstep stepping")

        # A world file, or "random" / a generator spec: a fresh room per world_every episodes.
        self.source = world_source(sim_cfg.world, sim_cfg.world_every)
        self.world = self.source.initial
        # Env i is seeded like HydroneNavEnv.reset(seed=env_seed(seed, i)) (gymnasium's
        # np_random is default_rng), so a reset with seed s gives the env's goal and noise.
        self.envs = VectorSim(self.source, sim_cfg, task_cfg, self.n_envs, node_cfg["seed"])
        self.sim, self.task = self.envs.sims[0], self.envs.task
        self.period_ns = round(sim_cfg.control_period * 1e9)

        self.sim_time_ns = 0
        self.cmd = STOP
        self.last_cmd_wall = -math.inf
        self.refused_batches = 0

        self._make_messages(node_cfg["odom_frame"], node_cfg["base_frame"])
        self._make_interfaces()
        self.markers_pub.publish(marker_array(self.world, node_cfg["odom_frame"], _stamp(0)))
        if self.tf_pub is None:
            self.get_logger().info("no tf2_msgs installed: /tf is not published (the scan, "
                                   "odom and markers are)")
        try:
            for i in range(1, self.n_envs):  # envs 1.. report episode 0 from the start too
                self.envs.reset_env(i)
            self.reset_episode(None, None)
        except RuntimeError as exc:  # NavTask.sample_goal found no valid goal
            raise StartupError(_one_line(exc)) from exc
        self.get_logger().info(
            f"world {sim_cfg.world}, {self.stepping} stepping, control period "
            f"{sim_cfg.control_period} s, {sim_cfg.n_beams} beams, {self.n_envs} env(s)"
        )

    @property
    def episode(self) -> int:  # env 0's reset counter (the start-up reset makes it 0)
        return int(self.envs.episodes[0])

    @property
    def goal(self) -> np.ndarray:
        return self.envs.goals[0]

    # --- configuration ------------------------------------------------------------------
    def _declare_parameters(self) -> tuple[SimConfig, TaskConfig, dict]:
        """Declares one read-only ROS parameter per config field with sim.yaml's defaults;
        --params-file and -p override them. Returns the configs built from the final values."""
        try:
            file_params = read_param_file(self.params_file)
            sim_defaults, task_defaults = load_sim_params(self.params_file)
        except ValueError as exc:
            raise StartupError(_one_line(exc)) from exc
        defaults = {**dataclasses.asdict(sim_defaults), **dataclasses.asdict(task_defaults)}
        docs = {name: doc for name, (_, doc) in {**SIM_FIELDS, **TASK_FIELDS}.items()}
        values = {name: self._declare(name, defaults[name], docs[name]) for name in docs}
        node_cfg = {
            name: self._declare(name, file_params.get(name, fallback), description)
            for name, (fallback, description) in NODE_PARAMS.items()
        }
        if node_cfg["stepping"] not in STEPPING_MODES:
            raise StartupError(
                f"parameter stepping: {node_cfg['stepping']!r} is not one of "
                f"{', '.join(STEPPING_MODES)}"
            )
        try:
            sim_cfg, task_cfg = load_sim_params(self.params_file, values)
        except ValueError as exc:
            raise StartupError(f"bad parameter: {_one_line(exc)}") from exc
        return sim_cfg, task_cfg, node_cfg

    def _declare(self, name: str, default, description: str):
        try:
            return self.declare_parameter(name, default, _descriptor(name, description)).value
        except ParameterException as exc:
            message = _one_line(exc).removesuffix(f": {name}")
            if isinstance(exc, InvalidParameterTypeException) and "'DOUBLE'" in message:
                message += " (write a decimal point, e.g. 2.0)"
            raise StartupError(f"parameter {name}: {message}") from exc

    # --- ROS interfaces -----------------------------------------------------------------
    def _make_messages(self, odom_frame: str, base_frame: str) -> None:
        """Preallocates the per-step messages and fills their constant fields once."""
        cfg = self.sim_cfg
        scan = LaserScan()
        scan.header.frame_id = base_frame
        scan.angle_min = self.sim.angle_min
        scan.angle_increment = self.sim.angle_increment
        scan.angle_max = self.sim.angle_max
        scan.time_increment = 0.0
        scan.scan_time = float(cfg.control_period)
        scan.range_min = float(cfg.range_min)
        scan.range_max = float(cfg.range_max)
        self.scan_msg = scan

        odom = Odometry()
        odom.header.frame_id = odom_frame
        odom.child_frame_id = base_frame
        self.odom_msg = odom
        self.range_msgs = []
        if cfg.vertical_rangefinders:
            for _ in ("up", "down"):
                rng = Range()
                rng.header.frame_id = base_frame
                rng.radiation_type = Range.INFRARED
                rng.field_of_view = RANGEFINDER_FOV
                rng.min_range, rng.max_range = float(cfg.range_min), float(cfg.range_max)
                self.range_msgs.append(rng)
        self.status_msg = SimStatus()
        self.status_msg.header.frame_id = odom_frame
        self.goal_msg = PointStamped()
        self.goal_msg.header.frame_id = odom_frame
        self.clock_msg = ClockMsg()
        tf_type = tf_message_type()
        self.tf_msg = None
        if tf_type is not None:
            from geometry_msgs.msg import TransformStamped

            transform = TransformStamped()
            transform.header.frame_id, transform.child_frame_id = odom_frame, base_frame
            self.tf_msg = tf_type(transforms=[transform])
        self.state_msg = StateBatch()
        self.state_msg.header.frame_id = odom_frame
        self.state_msg.n_envs = self.n_envs
        self.state_msg.n_ranges = self.envs.n_ranges

    def _make_interfaces(self) -> None:
        if self.stepping == "lockstep":
            # A lost message would stall a lockstep client; transient local serves late joiners.
            step_qos = QoSProfile(
                depth=10,
                reliability=ReliabilityPolicy.RELIABLE,
                durability=DurabilityPolicy.TRANSIENT_LOCAL,
            )
        else:
            step_qos = qos_profile_sensor_data
        self.scan_pub = self.create_publisher(LaserScan, "scan", step_qos)
        self.odom_pub = self.create_publisher(Odometry, "odom", step_qos)
        self.status_pub = self.create_publisher(SimStatus, "status", step_qos)
        self.range_pubs = [self.create_publisher(Range, f"range/{side}", step_qos)
                           for side in ("up", "down")] if self.range_msgs else []
        goal_qos = QoSProfile(
            depth=1,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        )
        self.goal_pub = self.create_publisher(PointStamped, "goal", goal_qos)
        # The room as markers, once: transient local, so RViz or Foxglove joining later gets it.
        self.markers_pub = self.create_publisher(MarkerArray, "markers", goal_qos)
        # odom -> base_link on the global /tf (REP-105), one transform per published step.
        self.tf_pub = None
        if self.tf_msg is not None:
            self.tf_pub = self.create_publisher(type(self.tf_msg), "/tf", QoSProfile(depth=100))
        clock_qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
        self.clock_pub = self.create_publisher(ClockMsg, "/clock", clock_qos)
        self.cmd_sub = self.create_subscription(Twist, "cmd_vel", self.on_cmd_vel, 10)
        self.create_service(ResetSim, "reset", self.on_reset)
        self.batch_sub = None
        if self.stepping == "lockstep":
            batch_qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
            self.state_pub = self.create_publisher(StateBatch, "batch/state", batch_qos)
            self.batch_sub = self.create_subscription(
                CommandBatch, "batch/cmd", self.on_cmd_batch, batch_qos
            )
        if self.stepping == "realtime":
            # A steady clock, so the timer runs even if someone sets use_sim_time on this node.
            period = self.sim_cfg.control_period / self.real_time_factor
            self.create_timer(period, self.on_timer, clock=Clock(clock_type=ClockType.STEADY_TIME))

    # --- callbacks ----------------------------------------------------------------------
    def on_cmd_vel(self, msg: Twist) -> None:
        cmd = (msg.linear.x, msg.angular.z, msg.linear.z)
        if not all(math.isfinite(v) for v in cmd):
            self.get_logger().warning(
                f"ignoring a cmd_vel with NaN or inf: {cmd}", throttle_duration_sec=2.0
            )
            return
        self.cmd = cmd  # DroneSim.step clips it to the speed limits
        if self.stepping == "lockstep":
            self.advance(self.cmd)
        else:
            self.last_cmd_wall = time.monotonic()

    def on_timer(self) -> None:
        if time.monotonic() - self.last_cmd_wall > self.cmd_timeout:
            self.cmd = STOP
        self.advance(self.cmd)

    def on_reset(self, request: ResetSim.Request, response: ResetSim.Response):
        try:
            start = _pose_from_msg(request.start) if request.use_start else None
            goal = _finite_xyz(request.goal, "goal") if request.use_goal else None
            if request.use_seed and request.seed < 0:
                raise ValueError(f"seed must be >= 0, got {request.seed}")
        except ValueError as exc:
            response.success = False
            response.message = str(exc)
            return response
        if request.use_seed:
            self.envs.reseed(0, request.seed)
        try:
            stamp = self.reset_episode(start, goal)
        except RuntimeError as exc:  # NavTask.sample_goal found no valid goal
            response.success = False
            response.message = _one_line(exc)
            return response
        position, quaternion = self.sim.pose
        response.success = True
        p, o = response.start.position, response.start.orientation
        p.x, p.y, p.z = position.tolist()
        o.x, o.y, o.z, o.w = quaternion.tolist()
        response.goal.x, response.goal.y, response.goal.z = self.goal.tolist()
        response.episode = self.episode
        response.stamp = stamp
        return response

    # --- stepping -----------------------------------------------------------------------
    def reset_episode(self, start: tuple | None, goal: np.ndarray | None) -> Time:
        """Puts env 0's drone at start (None: the world's), sets the goal (None: a training
        goal sampled as HydroneNavEnv.reset does), publishes step 0."""
        self.envs.reset_env(0, start, goal)
        self.cmd = STOP
        self.last_cmd_wall = -math.inf
        stamp = self._tick()
        self._publish_goal(stamp)
        self.publish_step(stamp)
        return stamp

    def _publish_goal(self, stamp: Time) -> None:
        """Env 0's new episode and goal: into the status message, and latched on goal."""
        self.status_msg.episode = self.episode
        g = self.status_msg.goal
        g.x, g.y, g.z = self.goal.tolist()
        self.goal_msg.header.stamp = stamp
        self.goal_msg.point = g
        self.goal_pub.publish(self.goal_msg)
        if self.envs.worlds[0] is not self.world:  # env 0 got a generated room: show it
            self.world = self.envs.worlds[0]
            markers = marker_array(self.world, self.goal_msg.header.frame_id, stamp)
            markers.markers.insert(0, Marker(action=Marker.DELETEALL))  # the old room's go
            self.markers_pub.publish(markers)

    def advance(self, cmd: tuple[float, float, float]) -> None:
        self.sim.step(cmd)
        self.envs.steps[0] += 1
        self.publish_step(self._tick())

    def on_cmd_batch(self, msg: CommandBatch) -> None:
        """One control step of every env (resets where flagged), answered by one StateBatch."""
        try:
            cmds, reset, goals, seed = self._parse_batch(msg)
            stamp = self._tick()
            state = self.envs.step(cmds, reset, goals, seed)
        except (ValueError, RuntimeError) as exc:  # bad batch / NavTask found no valid goal
            self._refuse_batch(msg, _one_line(exc))
            return
        reply = self.state_msg
        reply.header.stamp = stamp
        reply.sequence = msg.sequence
        reply.error = ""
        reply.ranges = array.array("f", state.ranges.tobytes())  # float32, as the core
        reply.positions = array.array("d", state.positions.tobytes())
        reply.quaternions = array.array("d", state.quaternions.tobytes())
        reply.in_contact = array.array("B", state.in_contact.tobytes())
        reply.step = array.array("I", state.steps.astype(np.uint32).tobytes())
        reply.episode = array.array("Q", state.episodes.astype(np.uint64).tobytes())
        reply.goals = array.array("d", state.goals.tobytes())
        self.state_pub.publish(reply)
        if reset[0]:
            self._publish_goal(stamp)
        self.publish_step(stamp, lazy=True)

    def _parse_batch(self, msg: CommandBatch):
        """(cmds float64[N, 3], reset bool[N], goals float64[N, 3] with NaN rows = sample,
        seed or None); ValueError (one line) for a batch that does not fit this sim."""
        n = self.n_envs
        if msg.n_envs != n:
            raise ValueError(f"a batch for {msg.n_envs} envs, this sim has n_envs {n}")
        sizes = {"cmd": (len(msg.cmd), (3 * n,)), "reset": (len(msg.reset), (n,)),
                 "use_goal": (len(msg.use_goal), (0, n)), "goal": (len(msg.goal), (0, 3 * n))}
        for name, (size, allowed) in sizes.items():
            if size not in allowed:
                raise ValueError(f"{name} has {size} values, expected "
                                 f"{' or '.join(map(str, allowed))} for {n} envs")
        cmds = np.frombuffer(msg.cmd, np.float64).reshape(n, 3)
        reset = np.frombuffer(bytes(msg.reset), np.uint8) != 0
        goals = None
        if len(msg.use_goal) and any(msg.use_goal):
            if not len(msg.goal):
                raise ValueError("use_goal is set but goal is empty")
            use_goal = np.frombuffer(bytes(msg.use_goal), np.uint8) != 0
            goals = np.frombuffer(msg.goal, np.float64).reshape(n, 3).copy()
            goals[~(use_goal & reset)] = np.nan  # NaN row: the sim samples that env's goal
            self.task.check_goals(goals[use_goal & reset])  # OutOfBounds: NaN, inf, outside
        self.task.check_commands(cmds[~reset])  # OutOfBounds: NaN, inf, beyond the limits
        if msg.use_seed and msg.seed < 0:
            raise ValueError(f"seed must be >= 0, got {msg.seed}")
        return cmds, reset, goals, (int(msg.seed) if msg.use_seed else None)

    def _refuse_batch(self, msg: CommandBatch, reason: str) -> None:
        self.refused_batches += 1
        self.get_logger().warning(
            f"refused a command batch: {reason} ({self.refused_batches} refused so far)",
            throttle_duration_sec=2.0,
        )
        reply = StateBatch()
        reply.header.frame_id = self.state_msg.header.frame_id
        reply.header.stamp = _stamp(self.sim_time_ns)
        reply.sequence, reply.error = msg.sequence, reason
        reply.n_envs, reply.n_ranges = self.n_envs, self.envs.n_ranges
        self.state_pub.publish(reply)

    def _tick(self) -> Time:
        self.sim_time_ns += self.period_ns
        return _stamp(self.sim_time_ns)

    def publish_step(self, stamp: Time, lazy: bool = False) -> None:
        """Publishes env 0's scan, odom and status of the current state with one stamp (with
        lazy, each only while it has a subscriber), then /clock."""
        self.clock_msg.clock = stamp
        self.clock_pub.publish(self.clock_msg)
        publishers = (self.scan_pub, self.odom_pub, self.status_pub, *self.range_pubs)
        if self.tf_pub is not None:
            publishers += (self.tf_pub,)
        if lazy and not any(pub.get_subscription_count() for pub in publishers):
            return
        position, quaternion = self.sim.pose
        linear, angular = self.sim.velocity
        ranges = self.sim.ranges()  # float32: beams, then up and down (the core's builder)
        n_beams = self.sim_cfg.n_beams

        scan = self.scan_msg
        scan.header.stamp = stamp
        scan.ranges = array.array("f", ranges[:n_beams].tobytes())  # float32, as the core
        for msg, value in zip(self.range_msgs, ranges[n_beams:].tolist(), strict=True):
            msg.header.stamp = stamp
            msg.range = value  # a float32 value, carried exactly by Range's float32

        odom = self.odom_msg
        odom.header.stamp = stamp
        pose = odom.pose.pose
        pose.position.x, pose.position.y, pose.position.z = position.tolist()
        o = pose.orientation
        o.x, o.y, o.z, o.w = quaternion.tolist()
        twist = odom.twist.twist
        twist.linear.x, twist.linear.y, twist.linear.z = linear.tolist()
        twist.angular.x, twist.angular.y, twist.angular.z = angular.tolist()

        status = self.status_msg
        status.header.stamp = stamp
        status.step = int(self.envs.steps[0])
        status.in_contact = bool(self.sim.in_contact())

        messages = (scan, odom, status, *self.range_msgs)
        if self.tf_pub is not None:
            transform = self.tf_msg.transforms[0]
            transform.header.stamp = stamp
            t, r = transform.transform.translation, transform.transform.rotation
            t.x, t.y, t.z = position.tolist()
            r.x, r.y, r.z, r.w = quaternion.tolist()
            messages += (self.tf_msg,)
        for pub, msg in zip(publishers, messages, strict=True):
            if not lazy or pub.get_subscription_count():
                pub.publish(msg)

    def close(self) -> None:
        self.envs.close()


def _finite_xyz(point, what: str) -> np.ndarray:
    xyz = np.array([point.x, point.y, point.z], dtype=np.float64)
    if not np.all(np.isfinite(xyz)):
        raise ValueError(f"{what} has NaN or inf: {xyz.tolist()}")
    return xyz


def _pose_from_msg(pose) -> tuple[np.ndarray, np.ndarray]:
    position = _finite_xyz(pose.position, "start position")
    o = pose.orientation
    quaternion = np.array([o.x, o.y, o.z, o.w], dtype=np.float64)
    norm = float(np.linalg.norm(quaternion))
    if not math.isfinite(norm) or norm < 1e-6:
        raise ValueError(f"start orientation is not a quaternion: {quaternion.tolist()}")
    return position, quaternion / norm


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split())


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv if argv is None else argv
    try:
        extra = remove_ros_args(argv)[1:]
    except Exception as exc:  # rclpy's RCLInvalidROSArgsError lives in a private module
        print(
            f"hydrone_sim: bad ROS arguments: {_one_line(exc).split(', at /')[0]}", file=sys.stderr
        )
        return 2
    if extra:
        print(
            f"hydrone_sim: unexpected arguments {extra}; use --ros-args -p name:=value",
            file=sys.stderr,
        )
        return 2
    # Our own SIGINT/SIGTERM handlers: rclpy's shut the context down under the running
    # executor, which can surface as an RCLError traceback instead of a clean exit.
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    stop = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda signum, frame: stop.append(signum))
    node = None
    try:
        node = SimNode()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        hot = [node.cmd_sub] + ([node.batch_sub] if node.batch_sub else [])
        spinner = FastSpinner(node, executor, hot=hot)
        while not stop:
            spinner.spin_once(timeout_sec=0.1)  # the timeout bounds the exit latency only
        executor.shutdown()
    except WorldError as exc:
        message = _one_line(exc)
        if "available" not in message:
            message += f" (available worlds: {', '.join(available_worlds())})"
        print(f"hydrone_sim: {message}", file=sys.stderr)
        return 2
    except StartupError as exc:
        print(f"hydrone_sim: {exc}", file=sys.stderr)
        return 2
    finally:
        if node is not None:
            node.close()
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
