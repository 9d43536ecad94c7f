"""The one ROS client of a lockstep hydrone_sim node, used by the actor, the evaluator's ROS back
end, the benchmarks and the tests.

    conn = SimConnection(domain, "my_client")        # or your own node + executor
    sim = LockstepClient(conn.node, conn.executor, vertical=False)
    goal, frame = sim.reset(goal=None, seed=None)    # /hydrone/reset, then the step-0 Frame
    frame = sim.step(cmd)                            # one cmd_vel, then that step's Frame
    batch = BatchLockstepClient(conn.node, conn.executor, n_envs)
    state = batch.step(cmds, reset, goals=None, seed=None)   # CommandBatch -> StateBatch

Frame and BatchState (hydrone_sim.frames) are the types the in-process sims return too.

Single env (env 0 of the sim): /hydrone/reset makes the sim publish the step-0 scan, odom,
status (and, with vertical_rangefinders, range/up and range/down) with one stamp, given in the
response; each cmd_vel advances one control period and publishes the next set. The client
spins in the calling thread until the set of the expected (episode, step) is complete, so no
thread hand-off sits on the hot path. Frames carry exactly the sim's values: ranges float32
(the horizontal beams, then up and down, as hydrone_sim.physics.DroneSim.ranges() makes them
in process), poses float64, so a client's NavTask computes the in-process observation bit for
bit.

Batched: one CommandBatch on batch/cmd (per env a command or a reset flag) is answered by one
StateBatch on batch/state with the same sequence. The client checks that every env is where it
should be (reset envs at step 0, the others one step further in the same episode), so a
restarted sim shows up as SimUnavailable, never as experience that mixes two sims.

Names are relative to the client node's namespace (SIM_NAMESPACE, /hydrone, by default), so a
client in /uav1 drives the sim started with `-r __ns:=/uav1`. Timeouts raise SimUnavailable;
the caller resets with backoff. Create the node with start_parameter_services=False (as
SimConnection does): every entity costs time in each wait.
"""

from __future__ import annotations

import array

import numpy as np
import rclpy
from geometry_msgs.msg import Twist
from hydrone_msgs.msg import CommandBatch, SimStatus, StateBatch
from hydrone_msgs.srv import ResetSim
from nav_msgs.msg import Odometry
from rclpy.context import Context
from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import LaserScan, Range

from hydrone_sim.frames import BatchState, Frame
from hydrone_sim.ros_util import FastSpinner, call_resent, spin_until

SIM_NAMESPACE = "/hydrone"  # the sim node's default namespace (its topics: /hydrone/scan, ...)

# Lockstep sims publish their steps reliable, depth 10, transient local; a volatile reader is
# compatible and sees only what comes after it matched (the client checks that before a reset).
LOCKSTEP_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.VOLATILE)
BATCH_QOS = LOCKSTEP_QOS
# The topics of one step of env 0, in the order of a message set; up/down only with vertical.
STEP_TOPICS = (("scan", LaserScan), ("odom", Odometry), ("status", SimStatus),
               ("range/up", Range), ("range/down", Range))
MAX_PENDING = 64  # stamps of incomplete or untaken sets kept (a real-time sim publishes unasked)


class SimUnavailable(RuntimeError):
    """The sim did not answer in time (not started yet, restarting, or overloaded), or refused
    a reset."""


class BatchRefused(ValueError):
    """The sim refused a command batch (e.g. its n_envs differs): a configuration error."""


def stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def frame_from_messages(messages: tuple) -> Frame:
    """A Frame from one step's (scan, odom, status[, up, down]) messages."""
    scan, odom, status = messages[:3]
    ranges = np.frombuffer(scan.ranges, np.float32)  # array('f'): the very bits the sim made
    if len(messages) == 5:
        ranges = np.concatenate([ranges, np.array([m.range for m in messages[3:]], np.float32)])
    else:
        ranges = ranges.copy()
    p, q = odom.pose.pose.position, odom.pose.pose.orientation
    lin, ang = odom.twist.twist.linear, odom.twist.twist.angular
    return Frame(ranges, np.array([p.x, p.y, p.z]), np.array([q.x, q.y, q.z, q.w]),
                 np.array([lin.x, lin.y, lin.z]), np.array([ang.x, ang.y, ang.z]),
                 bool(status.in_contact), int(status.step), int(status.episode),
                 stamp_ns(status.header.stamp))


class SimConnection:
    """A context, node and executor of their own on one domain, for a client that does not live
    inside another node (benchmarks, the evaluator, tests). close() shuts them down in order."""

    def __init__(self, domain: int, name: str = "sim_client",
                 namespace: str = SIM_NAMESPACE) -> None:
        self.context = Context()
        rclpy.init(context=self.context, domain_id=int(domain))
        self.node = rclpy.create_node(name, namespace=namespace, context=self.context,
                                      start_parameter_services=False)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def close(self) -> None:
        try:
            self.executor.shutdown(timeout_sec=1.0)
            self.node.destroy_node()
        finally:
            self.context.try_shutdown()


class LockstepClient:
    """Drives env 0 of one sim node through reset / cmd_vel, on the node's executor."""

    def __init__(self, node, executor, vertical: bool = False, step_timeout: float = 5.0,
                 reset_timeout: float = 10.0, qos: QoSProfile = LOCKSTEP_QOS) -> None:
        self.node, self.executor = node, executor
        self.step_timeout, self.reset_timeout = step_timeout, reset_timeout
        self.slots = 5 if vertical else 3
        self.pending: dict[int, list] = {}  # stamp -> one step's messages
        # No QoS event handlers: each would be one more entity in every wait of the hot loop.
        self.cmd_pub = node.create_publisher(
            Twist, "cmd_vel", 10,
            event_callbacks=PublisherEventCallbacks(use_default_callbacks=False))
        quiet = SubscriptionEventCallbacks(use_default_callbacks=False)
        self.subscriptions = [
            node.create_subscription(msg_type, topic, lambda m, i=i: self._store(i, m), qos,
                                     event_callbacks=quiet)
            for i, (topic, msg_type) in enumerate(STEP_TOPICS[:self.slots])
        ]
        self.reset_client = node.create_client(ResetSim, "reset")
        self.spinner = FastSpinner(node, executor, self.subscriptions)
        self.episode = -1
        self.step_index = 0
        self._twist = Twist()

    def _store(self, slot: int, msg) -> None:
        key = stamp_ns(msg.header.stamp)
        self.pending.setdefault(key, [None] * self.slots)[slot] = msg
        if len(self.pending) > MAX_PENDING:  # stale sets of an old episode
            del self.pending[min(self.pending)]

    def spin_until(self, done, timeout: float) -> bool:
        return spin_until(self.spinner, done, timeout)

    def connected(self) -> bool:
        """True when the sim's publishers, subscriber and service are all matched."""
        return (all(s.get_publisher_count() > 0 for s in self.subscriptions)
                and self.cmd_pub.get_subscription_count() > 0
                and self.reset_client.service_is_ready())

    def wait_connected(self, timeout: float | None = None) -> None:
        timeout = self.reset_timeout if timeout is None else timeout
        if not self.spin_until(self.connected, timeout):
            raise SimUnavailable(f"sim not discovered within {timeout:.0f} s "
                                 f"(topics/service in {self.node.get_namespace()} not matched)")

    def take_messages(self, episode: int, step: int) -> tuple | None:
        """The complete message set of that episode and step, dropping older ones."""
        for key in sorted(self.pending):
            found = self.pending[key]
            status = found[2]
            if None in found or status.episode != episode or status.step != step:
                continue
            for old in [k for k in self.pending if k <= key]:
                del self.pending[old]
            return tuple(found)
        return None

    def wait_messages(self, episode: int, step: int, timeout: float | None = None) -> tuple:
        timeout = self.step_timeout if timeout is None else timeout
        found: list = [None]

        def complete() -> bool:
            found[0] = self.take_messages(episode, step)
            return found[0] is not None

        if not self.spin_until(complete, timeout):
            raise SimUnavailable(f"no scan/odom/status for episode {episode} step {step} "
                                 f"within {timeout:.1f} s")
        return found[0]

    def call_reset(self, request: ResetSim.Request | None = None) -> ResetSim.Response:
        """Calls reset once the sim is matched, sending it again while unanswered (ros_util.
        call_resent); the response as it came (success or not)."""
        self.wait_connected()
        self.pending.clear()  # whatever came before belongs to an old episode (or old sim)
        response = call_resent(self.reset_client, request or ResetSim.Request(),
                               self.spin_until, self.reset_timeout, on_resend=self._resent)
        if response is None:
            raise SimUnavailable(f"reset not answered within {self.reset_timeout:.1f} s")
        return response

    def _resent(self, attempt: int, waited: float) -> None:
        self.node.get_logger().warning(
            f"reset not answered within {waited:g} s: sent again (try {attempt})")

    def reset_messages(self, request: ResetSim.Request | None = None):
        """(response, step-0 messages), or (response, None) when the sim refused the reset."""
        response = self.call_reset(request)
        if not response.success:
            return response, None
        self.episode, self.step_index = int(response.episode), 0
        return response, self.wait_messages(self.episode, 0)

    def reset(self, goal=None, seed: int | None = None, start=None) -> tuple[np.ndarray, Frame]:
        """Starts an episode (goal xyz or None: sampled; start (position, quaternion) or None:
        the world's start or a training start); returns (goal float64[3], step-0 Frame)."""
        request = ResetSim.Request()
        if goal is not None:
            request.use_goal = True
            request.goal.x, request.goal.y, request.goal.z = (float(v) for v in goal)
        if start is not None:
            position, quaternion = start
            request.use_start = True
            p, o = request.start.position, request.start.orientation
            p.x, p.y, p.z = (float(v) for v in position)
            o.x, o.y, o.z, o.w = (float(v) for v in quaternion)
        if seed is not None:
            request.use_seed, request.seed = True, int(seed)
        response, messages = self.reset_messages(request)
        if messages is None:
            raise SimUnavailable(f"sim refused the reset: {response.message}")
        g = response.goal
        return np.array([g.x, g.y, g.z]), frame_from_messages(messages)

    def send(self, cmd) -> None:
        """Publishes one velocity command (linear_x, angular_z, linear_z)."""
        twist = self._twist
        twist.linear.x, twist.angular.z, twist.linear.z = (float(v) for v in cmd)
        self.cmd_pub.publish(twist)

    def step_messages(self, cmd, timeout: float | None = None) -> tuple:
        self.send(cmd)
        self.step_index += 1
        return self.wait_messages(self.episode, self.step_index, timeout)

    def step(self, cmd) -> Frame:
        """Sends one velocity command and waits for that step's frame."""
        return frame_from_messages(self.step_messages(cmd))


class BatchLockstepClient:
    """Drives all n_envs envs of one sim node through batch/cmd and batch/state."""

    def __init__(self, node, executor, n_envs: int, step_timeout: float = 5.0,
                 reset_timeout: float = 10.0) -> None:
        self.n_envs, self.step_timeout, self.reset_timeout = n_envs, step_timeout, reset_timeout
        self.cmd_pub = node.create_publisher(
            CommandBatch, "batch/cmd", BATCH_QOS,
            event_callbacks=PublisherEventCallbacks(use_default_callbacks=False))
        self.subscription = node.create_subscription(
            StateBatch, "batch/state", self._store, BATCH_QOS,
            event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False))
        self.spinner = FastSpinner(node, executor, [self.subscription])
        self.reply: StateBatch | None = None
        self._command = CommandBatch(n_envs=n_envs)
        self.sequence = 0
        self.episodes = np.full(n_envs, -1, np.int64)
        self.steps = np.zeros(n_envs, np.int64)

    def _store(self, msg: StateBatch) -> None:
        if msg.sequence == self.sequence:  # older answers (a timed-out step) are stale
            self.reply = msg

    def spin_until(self, done, timeout: float) -> bool:
        return spin_until(self.spinner, done, timeout)

    def connected(self) -> bool:
        return (self.subscription.get_publisher_count() > 0
                and self.cmd_pub.get_subscription_count() > 0)

    def send(self, cmds: np.ndarray, reset: np.ndarray, goals: np.ndarray | None = None,
             seed: int | None = None, sequence: int | None = None) -> CommandBatch:
        """Publishes one CommandBatch (the next sequence unless given); returns it."""
        msg = self._command
        self.sequence = self.sequence + 1 if sequence is None else int(sequence)
        msg.sequence = self.sequence
        msg.cmd = array.array("d", np.ascontiguousarray(cmds, np.float64).tobytes())
        msg.reset = array.array("B", np.asarray(reset).astype(np.uint8).tobytes())
        if goals is None:
            msg.use_goal, msg.goal = array.array("B"), array.array("d")
        else:
            use_goal = reset & np.isfinite(goals).all(axis=1)  # NaN rows: the sim samples
            msg.use_goal = array.array("B", use_goal.astype(np.uint8).tobytes())
            msg.goal = array.array("d", np.ascontiguousarray(goals, np.float64).tobytes())
        msg.use_seed, msg.seed = seed is not None, int(seed or 0)
        self.reply = None
        self.cmd_pub.publish(msg)
        return msg

    def step(self, cmds: np.ndarray, reset: np.ndarray, goals: np.ndarray | None = None,
             seed: int | None = None) -> BatchState:
        """One control step of every env: envs flagged in reset (bool[N]) start an episode
        (goal float64[N, 3] rows or None: sampled; seed: see CommandBatch), the others take
        their row of cmds (float64[N, 3]). Raises SimUnavailable, BatchRefused."""
        n = self.n_envs
        if reset.all() and not self.spin_until(self.connected, self.reset_timeout):
            raise SimUnavailable("sim not discovered (batch topics not matched)")
        self.send(cmds, reset, goals, seed)
        timeout = self.reset_timeout if reset.all() else self.step_timeout
        if not self.spin_until(lambda: self.reply is not None, timeout):
            raise SimUnavailable(f"no state batch {self.sequence} within {timeout:.1f} s")
        reply = self.reply
        if reply.error:
            raise BatchRefused(f"sim refused the command batch: {reply.error}")
        if reply.n_envs != n or len(reply.ranges) != n * reply.n_ranges:
            raise BatchRefused(f"sim answered for {reply.n_envs} envs, n_envs is {n}")
        frame = BatchState(
            np.frombuffer(reply.ranges, np.float32).reshape(n, reply.n_ranges),
            np.frombuffer(reply.positions, np.float64).reshape(n, 3),
            np.frombuffer(reply.quaternions, np.float64).reshape(n, 4),
            np.frombuffer(bytes(reply.in_contact), np.uint8).copy(),
            np.frombuffer(reply.step, np.uint32).astype(np.int64),
            np.frombuffer(reply.episode, np.uint64).astype(np.int64),
            np.frombuffer(reply.goals, np.float64).reshape(n, 3),
            stamp_ns(reply.header.stamp))
        expected = np.where(reset, 0, self.steps + 1)
        same_episode = reset | (frame.episodes == self.episodes)
        if not (np.array_equal(frame.steps, expected) and same_episode.all()):
            self.episodes[:] = -1
            raise SimUnavailable("the sim's envs are out of step with this client "
                                 "(did the sim restart?)")
        self.episodes[:], self.steps[:] = frame.episodes, frame.steps
        return frame

