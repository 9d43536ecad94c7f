"""Hostile TransitionBatch messages, for fault drills (tests/test_graph_malformed.py and
pdsac_learner.chaos): what a rogue node on the learner's domain could publish.

    batch(kind, n=4, obs_dim=26, act_dim=3, actor_id=1) -> TransitionBatch
    KINDS: the malformed kinds (each breaks one rule of the learner's BatchValidator);
    "valid" has no defect (unsigned: a learner with a key drops it too).
    flood(domain, messages, timeout=30.0) -> int: publishes them (a list, or a function of
        the run nonce sniffed from /pdsac/policy) from a node of its own on `domain` (reliable,
        in rounds of the QoS depth) once the learner's subscription is matched; returns how
        many were published (0 when nobody subscribed within timeout).
"""

from __future__ import annotations

import array
import time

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


def flood(domain: int, messages, timeout: float = 30.0, depth: int = 100) -> int:
    """Publishes `messages` (a list, or a function of the run nonce seen on /pdsac/policy, 0
    when none is latched there: what a rogue can sniff) once the learner subscribes."""
    import rclpy
    from hydrone_msgs.msg import PolicyWeights, TransitionBatch
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    context = Context()
    rclpy.init(context=context, domain_id=domain)
    try:
        node = Node("rogue", context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                         reliability=ReliabilityPolicy.RELIABLE)
        latched = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                             reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        seen = []
        node.create_subscription(PolicyWeights, "/pdsac/policy", seen.append, latched)
        pub = node.create_publisher(TransitionBatch, "/pdsac/experience", qos)
        deadline = time.monotonic() + timeout
        while pub.get_subscription_count() == 0 or (callable(messages) and not seen):
            if time.monotonic() > deadline:
                break
            executor.spin_once(timeout_sec=0.1)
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
        executor.shutdown()
        node.destroy_node()
        return len(messages)
    finally:
        context.try_shutdown()
