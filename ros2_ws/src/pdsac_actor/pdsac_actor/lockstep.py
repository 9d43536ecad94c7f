"""Lockstep client of one hydrone_sim node (ROS side of the actor).

Protocol (docs/DESIGN.md): `/hydrone/reset` makes the sim publish the step-0 scan, odom and
status with one stamp (given in the response); each `/hydrone/cmd_vel` advances one control
period and publishes the next triple. The client spins the sim-domain node in the calling
thread until the triple of the expected (episode, step) is complete, so no thread hand-off sits
on the hot path. Timeouts raise SimUnavailable; the caller resets with backoff. The node should be
created with start_parameter_services=False: every entity costs time in each wait.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from geometry_msgs.msg import Twist
from hydrone_msgs.msg import SimStatus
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


class SimUnavailable(RuntimeError):
    """The sim did not answer in time (not started yet, restarting, or overloaded)."""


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
        deadline = time.monotonic() + timeout
        while not done():
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            self._spinner.spin_once(timeout_sec=min(left, 0.1))
        return True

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
