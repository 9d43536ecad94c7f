"""Lockstep clients of one hydrone_sim node (ROS side of the actor): LockstepSim drives its
single env (env 0), BatchLockstepSim all of its n_envs envs at once.

Protocol (docs/DESIGN.md): `/hydrone/reset` makes the sim publish the step-0 scan, odom and
status with one stamp (given in the response); each `/hydrone/cmd_vel` advances one control
period and publishes the next triple. The client spins the sim-domain node in the calling
thread until the triple of the expected (episode, step) is complete, so no thread hand-off sits
on the hot path. Timeouts raise SimUnavailable; the caller resets with backoff. The node should be
created with start_parameter_services=False: every entity costs time in each wait.

Batched protocol: one hydrone_msgs/CommandBatch on /hydrone/batch/cmd (per env a command or a
reset flag) is answered by one StateBatch on /hydrone/batch/state with the same sequence. The
client checks that every env is where it should be (reset envs at step 0, the others one step
further in the same episode), so a restarted sim shows up as SimUnavailable, not as experience
that mixes two sims.
"""

from __future__ import annotations

import array
import time
from dataclasses import dataclass

import numpy as np
from geometry_msgs.msg import Twist
from hydrone_msgs.msg import CommandBatch, SimStatus, StateBatch
from hydrone_msgs.srv import ResetSim
from hydrone_sim.sim_node import FastSpinner
from nav_msgs.msg import Odometry
from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import LaserScan

# Lockstep sims publish scan/odom/status reliable depth 10 (a lost scan would stall us).
LOCKSTEP_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                          reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.VOLATILE)
_MAX_PENDING_STAMPS = 64


BATCH_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                       reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE)


class SimUnavailable(RuntimeError):
    """The sim did not answer in time (not started yet, restarting, or overloaded)."""


class BatchRefused(ValueError):
    """The sim refused a command batch (e.g. its n_envs differs): a configuration error."""


@dataclass
class Frame:
    """What the sim reports after one control step (bit-identical to the in-process values)."""

    ranges: np.ndarray  # float32[n_beams], +inf for no return
    position: np.ndarray  # float64[3]
    quaternion: np.ndarray  # float64[4] xyzw
    in_contact: bool
    step: int
    episode: int
    stamp_ns: int


def _stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def spin_until(spinner, done, timeout: float) -> bool:
    """Spins until done() is true (True) or timeout s have passed (False)."""
    deadline = time.monotonic() + timeout
    while not done():
        left = deadline - time.monotonic()
        if left <= 0:
            return False
        spinner.spin_once(timeout_sec=min(left, 0.1))
    return True


class LockstepSim:
    """Drives one sim node through reset/cmd_vel, on the node's (sim-domain) executor."""

    def __init__(self, node, executor, step_timeout: float, reset_timeout: float) -> None:
        self._node, self._executor = node, executor
        self.step_timeout, self.reset_timeout = step_timeout, reset_timeout
        self._pending: dict[int, list] = {}  # stamp -> [scan, odom, status]
        # No QoS event handlers: each would be one more entity in every wait of the hot loop.
        self._cmd_pub = node.create_publisher(
            Twist, "/hydrone/cmd_vel", 10,
            event_callbacks=PublisherEventCallbacks(use_default_callbacks=False))
        quiet = SubscriptionEventCallbacks(use_default_callbacks=False)
        self._subs = [
            node.create_subscription(msg_type, topic, lambda m, i=i: self._store(i, m),
                                     LOCKSTEP_QOS, event_callbacks=quiet)
            for i, (msg_type, topic) in enumerate(((LaserScan, "/hydrone/scan"),
                                                   (Odometry, "/hydrone/odom"),
                                                   (SimStatus, "/hydrone/status")))
        ]
        self._reset_client = node.create_client(ResetSim, "/hydrone/reset")
        # The sim package's direct-WaitSet spinner: about half the CPU of executor.spin_once
        # per message (hydrone_sim.sim_node.FastSpinner); the rest still goes to the executor.
        self._spinner = FastSpinner(node, executor, self._subs)
        self.episode = -1
        self.step_index = 0

    def _store(self, slot: int, msg) -> None:
        key = _stamp_ns(msg.header.stamp)
        self._pending.setdefault(key, [None, None, None])[slot] = msg
        if len(self._pending) > _MAX_PENDING_STAMPS:  # stale triples of an old episode
            del self._pending[min(self._pending)]

    def _spin_until(self, done, timeout: float) -> bool:
        return spin_until(self._spinner, done, timeout)

    def connected(self) -> bool:
        """True when the sim's publishers, subscriber and service are all matched."""
        return (all(s.get_publisher_count() > 0 for s in self._subs)
                and self._cmd_pub.get_subscription_count() > 0
                and self._reset_client.service_is_ready())

    def _take_frame(self, episode: int, step: int) -> Frame | None:
        for key in sorted(self._pending):
            scan, odom, status = self._pending[key]
            if scan is None or odom is None or status is None:
                continue
            if status.episode == episode and status.step == step:
                for old in [k for k in self._pending if k <= key]:
                    del self._pending[old]
                p, q = odom.pose.pose.position, odom.pose.pose.orientation
                return Frame(np.frombuffer(scan.ranges, np.float32).copy(),
                             np.array([p.x, p.y, p.z]), np.array([q.x, q.y, q.z, q.w]),
                             bool(status.in_contact), int(status.step), int(status.episode),
                             key)
        return None

    def _wait_frame(self, episode: int, step: int, timeout: float) -> Frame:
        frame: list[Frame | None] = [None]

        def complete() -> bool:
            frame[0] = self._take_frame(episode, step)
            return frame[0] is not None

        if not self._spin_until(complete, timeout):
            raise SimUnavailable(f"no scan/odom/status for episode {episode} step {step} "
                                 f"within {timeout:.1f} s")
        return frame[0]

    def reset(self, goal: np.ndarray | None = None, seed: int | None = None):
        """Starts an episode; returns (goal float64[3], step-0 Frame)."""
        if not self._spin_until(self.connected, self.reset_timeout):
            raise SimUnavailable("sim not discovered (topics/service not matched)")
        request = ResetSim.Request()
        if goal is not None:
            request.use_goal = True
            request.goal.x, request.goal.y, request.goal.z = (float(v) for v in goal)
        if seed is not None:
            request.use_seed, request.seed = True, int(seed)
        self._pending.clear()  # whatever came before belongs to an old episode (or old sim)
        future = self._reset_client.call_async(request)
        if not self._spin_until(future.done, self.reset_timeout):
            self._reset_client.remove_pending_request(future)
            raise SimUnavailable(f"reset not answered within {self.reset_timeout:.1f} s")
        response = future.result()
        if not response.success:
            raise SimUnavailable(f"sim refused the reset: {response.message}")
        self.episode, self.step_index = int(response.episode), 0
        frame = self._wait_frame(self.episode, 0, self.step_timeout)
        g = response.goal
        return np.array([g.x, g.y, g.z]), frame

    def step(self, cmd: np.ndarray) -> Frame:
        """Sends one velocity command (linear_x, angular_z, linear_z) and waits for its triple."""
        twist = Twist()
        twist.linear.x, twist.angular.z, twist.linear.z = (float(v) for v in cmd)
        self._cmd_pub.publish(twist)
        self.step_index += 1
        return self._wait_frame(self.episode, self.step_index, self.step_timeout)


@dataclass
class BatchFrame:
    """All envs after one CommandBatch (the fields of hydrone_sim.vector.BatchState)."""

    ranges: np.ndarray  # float32[N, R]
    positions: np.ndarray  # float64[N, 3]
    quaternions: np.ndarray  # float64[N, 4] xyzw
    in_contact: np.ndarray  # bool[N]
    steps: np.ndarray  # int64[N]
    episodes: np.ndarray  # int64[N]
    goals: np.ndarray  # float64[N, 3]
    stamp_ns: int


class BatchLockstepSim:
    """Drives all n_envs envs of one sim node through /hydrone/batch/cmd and /batch/state."""

    def __init__(self, node, executor, n_envs: int, step_timeout: float,
                 reset_timeout: float) -> None:
        self.n_envs, self.step_timeout, self.reset_timeout = n_envs, step_timeout, reset_timeout
        self._cmd_pub = node.create_publisher(
            CommandBatch, "/hydrone/batch/cmd", BATCH_QOS,
            event_callbacks=PublisherEventCallbacks(use_default_callbacks=False))
        self._sub = node.create_subscription(
            StateBatch, "/hydrone/batch/state", self._store, BATCH_QOS,
            event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False))
        self._spinner = FastSpinner(node, executor, [self._sub])
        self._reply: StateBatch | None = None
        self._command = CommandBatch(n_envs=n_envs)
        self.sequence = 0
        self.episodes = np.full(n_envs, -1, np.int64)
        self.steps = np.zeros(n_envs, np.int64)

    def _store(self, msg: StateBatch) -> None:
        if msg.sequence == self.sequence:  # older answers (a timed-out step) are stale
            self._reply = msg

    def _spin_until(self, done, timeout: float) -> bool:
        return spin_until(self._spinner, done, timeout)

    def connected(self) -> bool:
        return self._sub.get_publisher_count() > 0 and self._cmd_pub.get_subscription_count() > 0

    def step(self, cmds: np.ndarray, reset: np.ndarray, goals: np.ndarray | None = None,
             seed: int | None = None) -> BatchFrame:
        """One control step of every env: envs flagged in reset (bool[N]) start an episode
        (goal float64[N, 3] rows or None: sampled; seed: see CommandBatch), the others take
        their row of cmds (float64[N, 3]). Raises SimUnavailable, BatchRefused."""
        n = self.n_envs
        if reset.all() and not self._spin_until(self.connected, self.reset_timeout):
            raise SimUnavailable("sim not discovered (batch topics not matched)")
        msg = self._command
        self.sequence += 1
        msg.sequence = self.sequence
        msg.cmd = array.array("d", np.ascontiguousarray(cmds, np.float64).tobytes())
        msg.reset = array.array("B", reset.astype(np.uint8).tobytes())
        if goals is None:
            msg.use_goal, msg.goal = array.array("B"), array.array("d")
        else:
            use_goal = reset & np.isfinite(goals).all(axis=1)  # NaN rows: the sim samples
            msg.use_goal = array.array("B", use_goal.astype(np.uint8).tobytes())
            msg.goal = array.array("d", np.ascontiguousarray(goals, np.float64).tobytes())
        msg.use_seed, msg.seed = seed is not None, int(seed or 0)
        self._reply = None
        self._cmd_pub.publish(msg)
        timeout = self.reset_timeout if reset.all() else self.step_timeout
        if not self._spin_until(lambda: self._reply is not None, timeout):
            raise SimUnavailable(f"no state batch {self.sequence} within {timeout:.1f} s")
        reply = self._reply
        if reply.error:
            raise BatchRefused(f"sim refused the command batch: {reply.error}")
        if reply.n_envs != n or len(reply.ranges) != n * reply.n_ranges:
            raise BatchRefused(f"sim answered for {reply.n_envs} envs, n_envs is {n}")
        frame = BatchFrame(
            np.frombuffer(reply.ranges, np.float32).reshape(n, reply.n_ranges),
            np.frombuffer(reply.positions, np.float64).reshape(n, 3),
            np.frombuffer(reply.quaternions, np.float64).reshape(n, 4),
            np.frombuffer(bytes(reply.in_contact), np.uint8) != 0,
            np.frombuffer(reply.step, np.uint32).astype(np.int64),
            np.frombuffer(reply.episode, np.uint64).astype(np.int64),
            np.frombuffer(reply.goals, np.float64).reshape(n, 3),
            _stamp_ns(reply.header.stamp))
        expected = np.where(reset, 0, self.steps + 1)
        same_episode = reset | (frame.episodes == self.episodes)
        if not (np.array_equal(frame.steps, expected) and same_episode.all()):
            self.episodes[:] = -1
            raise SimUnavailable("the sim's envs are out of step with this client "
                                 "(did the sim restart?)")
        self.episodes[:], self.steps[:] = frame.episodes, frame.steps
        return frame
