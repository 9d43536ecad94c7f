"""1,000 malformed TransitionBatch messages (pdsac_learner.rogue: NaN, wrong sizes, ... and finite but
impossible observations such as 1e30 ranges) injected into a live learner: none reaches the replay,
the learner stays up and counts every one; a valid batch afterwards is accepted."""

import pytest
from pdsac_learner.rogue import KINDS, batch
from test_graph_common import FAST_PARAMS, alive, executable, metrics

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_malformed_experience_is_counted_and_dropped(procs, ros_env, ros_domain, tmp_path,
                                                     wait_for):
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
    wait_for(lambda: metrics(run_dir), 60, "the learner's first metrics row")

    context = Context()
    rclpy.init(context=context, domain_id=ros_domain)
    try:
        node = Node("injector", context=context)
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                         reliability=ReliabilityPolicy.RELIABLE)
        pub = node.create_publisher(TransitionBatch, "/pdsac/experience", qos)
        wait_for(lambda: pub.get_subscription_count() > 0, 30, "the learner's subscription")
        messages = [batch(KINDS[i % len(KINDS)]) for i in range(1000)]
        # In rounds of 100 (the QoS depth), each delivered before the next is sent.
        for start in range(0, 1000, 100):
            for msg in messages[start:start + 100]:
                pub.publish(msg)
            wait_for(lambda s=start: int(metrics(run_dir)[-1]["rejected_batches"]) >= s + 100,
                     30, f"{start + 100} rejections")
        last = metrics(run_dir)[-1]
        assert int(last["rejected_batches"]) == 1000
        assert int(last["accepted_batches"]) == 0 and int(last["replay_size"]) == 0
        assert learner.poll() is None and alive(learner.pid)

        pub.publish(batch("valid"))
        wait_for(lambda: int(metrics(run_dir)[-1]["accepted_batches"]) == 1, 30,
                 "the valid batch")
        last = metrics(run_dir)[-1]
        assert int(last["replay_size"]) == 4 and int(last["rejected_batches"]) == 1000
    finally:
        context.try_shutdown()
    procs.stop(learner)
    output = learner.stdout.read()
    assert "rejected" in output and "Traceback" not in output
