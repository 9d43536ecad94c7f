"""Hostile TransitionBatch messages, for fault drills (tests/test_graph_malformed.py and
pdsac_learner.chaos): what a rogue node on the learner's domain could publish.

    batch(kind, n=4, obs_dim=26, act_dim=3, actor_id=1) -> TransitionBatch
    KINDS: the malformed kinds (each breaks one rule of the learner's BatchValidator);
    "valid" has no defect (unsigned: a learner with a key drops it too).
    flood(domain, messages, timeout=30.0) -> int: publishes them (a list, or a function of
        the run nonce sniffed from /pdsac/policy) from a node of its own on `domain` (reliable,
        in rounds of the QoS depth) once the learner's subscription is matched; returns how
        many were published (0 when nobody subscribed within timeout).
    peer(domain, name="peer") -> context manager of (node, spin, latched QoS): a node in an
        rclpy context of its own on `domain`; spin(predicate, timeout) spins it until
        predicate() or the timeout, and returns predicate() (the graph tests' peer too).
"""

from __future__ import annotations

import array
import time
from contextlib import contextmanager

import numpy as np

KINDS = ("nan_obs", "action_range", "reward_bound", "short_array", "wrong_dim",
         "unknown_actor", "n_steps", "inf_reward", "huge_obs", "negative_range",
         "far_distance", "angle_range")


def _f32(values) -> array.array:
    out = array.array("f")
    out.frombytes(np.asarray(values, np.float32).tobytes())
    return out


def batch(kind: str, n: int = 4, obs_dim: int = 26, act_dim: int = 3, actor_id: int = 1):
    """A TransitionBatch from actor `actor_id`; `kind` names the defect ("valid" has none).
    Valid observations are uniform in [0, 1]: inside every bound of NavTask (obs_dim 26: 23
    normalised ranges, distance, yaw and elevation errors)."""
    from hydrone_msgs.msg import TransitionBatch

    d, a = obs_dim, act_dim
    rng = np.random.default_rng(len(kind))
    msg = TransitionBatch(actor_id=actor_id, policy_version=0, sequence=0, batch_size=n,
                          obs_dim=d, act_dim=a)
    obs = rng.uniform(0, 1, (n, d))
    actions = rng.uniform(-1, 1, n * a)
    rewards = np.zeros(n)
    n_steps, terminated = [1] * n, [0] * n
    if kind == "nan_obs":
        obs[0, 3] = np.nan
    elif kind == "action_range":
        actions[0] = 3.0
    elif kind == "reward_bound":
        rewards[0] = 1e6
    elif kind == "short_array":
        obs = obs.ravel()[:-1]
    elif kind == "wrong_dim":
        msg.obs_dim = d + 2
    elif kind == "unknown_actor":
        msg.actor_id = 77
    elif kind == "n_steps":
        n_steps = [0] * n
    elif kind == "inf_reward":
        rewards[1] = np.inf
    elif kind == "huge_obs":  # finite, but no lidar range can be 1e30 once normalised
        obs[:, 0] = 1e30
    elif kind == "negative_range":
        obs[1, 2] = -0.5
    elif kind == "far_distance":  # farther than the world's diagonal
        obs[0, d - 3] = 1e4
    elif kind == "angle_range":
        obs[0, d - 2] = 4.0
    msg.obs, msg.next_obs = _f32(obs.ravel()), _f32(rng.uniform(0, 1, n * d))
    msg.actions, msg.rewards = _f32(actions), _f32(rewards)
    msg.n_steps, msg.terminated = array.array("B", n_steps), array.array("B", terminated)
    return msg


@contextmanager
def peer(domain: int, name: str = "peer"):
    """(node, spin, latched QoS) of a node in an rclpy context of its own on `domain`."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    latched = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    context = Context()
    rclpy.init(context=context, domain_id=domain)
    try:
        node = Node(name, context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)

        def spin(predicate, timeout: float = 30.0):
            deadline = time.monotonic() + timeout
            while not predicate() and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.05)
            return predicate()

        yield node, spin, latched
        executor.shutdown()
        node.destroy_node()
    finally:
        context.try_shutdown()


def flood(domain: int, messages, timeout: float = 30.0, depth: int = 100) -> int:
    """Publishes `messages` (a list, or a function of the run nonce seen on /pdsac/policy, 0
    when none is latched there: what a rogue can sniff) once the learner subscribes."""
    from hydrone_msgs.msg import PolicyWeights, TransitionBatch
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

    with peer(domain, "rogue") as (node, spin, latched):
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                         reliability=ReliabilityPolicy.RELIABLE)
        seen = []
        node.create_subscription(PolicyWeights, "/pdsac/policy", seen.append, latched)
        pub = node.create_publisher(TransitionBatch, "/pdsac/experience", qos)
        spin(lambda: pub.get_subscription_count() > 0 and (seen or not callable(messages)),
             timeout)
        if pub.get_subscription_count() == 0:
            return 0
        if callable(messages):
            messages = messages(seen[-1].auth_nonce if seen else 0)
        time.sleep(0.5)  # let the match settle both ways (reliable delivery of the first ones)
        for start in range(0, len(messages), depth):
            for msg in messages[start:start + depth]:
                pub.publish(msg)
            time.sleep(0.5)  # a round per half second: within the subscriber's depth
        time.sleep(1.0)
        return len(messages)
