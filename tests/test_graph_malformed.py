"""1,000 malformed TransitionBatch messages injected into a live learner: none reaches the replay,
the learner stays up and counts every one; a valid batch afterwards is accepted."""

import array

import numpy as np
import pytest
from test_graph_common import FAST_PARAMS, alive, executable, metrics, wait_until

pytestmark = [pytest.mark.ros, pytest.mark.slow]

D, A = 26, 3


def f32(values) -> array.array:
    out = array.array("f")
    out.frombytes(np.asarray(values, np.float32).tobytes())
    return out


def batch(kind: str, n: int = 4):
    """A TransitionBatch from actor 1; `kind` names the defect ("valid" has none)."""
    from hydrone_msgs.msg import TransitionBatch

    rng = np.random.default_rng(len(kind))
    msg = TransitionBatch(actor_id=1, policy_version=0, sequence=0, batch_size=n, obs_dim=D,
                          act_dim=A)
    obs = rng.uniform(0, 1, n * D)
    actions = rng.uniform(-1, 1, n * A)
    rewards = np.zeros(n)
    n_steps, terminated = [1] * n, [0] * n
    if kind == "nan_obs":
        obs[3] = np.nan
    elif kind == "action_range":
        actions[0] = 3.0
    elif kind == "reward_bound":
        rewards[0] = 1e6
    elif kind == "short_array":
        obs = obs[:-1]
    elif kind == "wrong_dim":
        msg.obs_dim = D + 2
    elif kind == "unknown_actor":
        msg.actor_id = 77
    elif kind == "n_steps":
        n_steps = [0] * n
    elif kind == "inf_reward":
        rewards[1] = np.inf
    msg.obs, msg.next_obs, msg.actions = f32(obs), f32(rng.uniform(0, 1, n * D)), f32(actions)
    msg.rewards = f32(rewards)
    msg.n_steps, msg.terminated = array.array("B", n_steps), array.array("B", terminated)
    return msg


KINDS = ("nan_obs", "action_range", "reward_bound", "short_array", "wrong_dim",
         "unknown_actor", "n_steps", "inf_reward")


def test_malformed_experience_is_counted_and_dropped(procs, ros_env, ros_domain, tmp_path):
    import rclpy
    from hydrone_msgs.msg import TransitionBatch
    from rclpy.context import Context
    from rclpy.node import Node
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

    run_dir = tmp_path / "run"
    params = [p for p in FAST_PARAMS if not p.startswith("log_every")] + [
        "log_every:=0.3", f"run_dir:={run_dir}", "n_actors:=2", "min_replay:=100000"]
    args = [executable("pdsac_learner", "learner"), "--ros-args"]
    for param in params:
        args += ["-p", param]
    learner = procs.start(args, env=ros_env)
    wait_until(lambda: metrics(run_dir), 60, "the learner's first metrics row")

    context = Context()
    rclpy.init(context=context, domain_id=ros_domain)
    try:
        node = Node("injector", context=context)
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                         reliability=ReliabilityPolicy.RELIABLE)
        pub = node.create_publisher(TransitionBatch, "/pdsac/experience", qos)
        wait_until(lambda: pub.get_subscription_count() > 0, 30, "the learner's subscription")
        messages = [batch(KINDS[i % len(KINDS)]) for i in range(1000)]
        # In rounds of 100 (the QoS depth), each delivered before the next is sent.
        for start in range(0, 1000, 100):
            for msg in messages[start:start + 100]:
                pub.publish(msg)
            wait_until(lambda s=start: int(metrics(run_dir)[-1]["rejected_batches"]) >= s + 100,
                       30, f"{start + 100} rejections")
        last = metrics(run_dir)[-1]
        assert int(last["rejected_batches"]) == 1000
        assert int(last["accepted_batches"]) == 0 and int(last["replay_size"]) == 0
        assert learner.poll() is None and alive(learner.pid)

        pub.publish(batch("valid"))
        wait_until(lambda: int(metrics(run_dir)[-1]["accepted_batches"]) == 1, 30,
                   "the valid batch")
        last = metrics(run_dir)[-1]
        assert int(last["replay_size"]) == 4 and int(last["rejected_batches"]) == 1000
    finally:
        context.try_shutdown()
    procs.stop(learner)
    output = learner.stdout.read()
    assert "rejected" in output and "Traceback" not in output
