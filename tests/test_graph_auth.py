"""A live learner with an auth key (issue 21): it announces its run nonce in signed PolicyWeights,
accepts a batch signed for that nonce, and drops (counts, logs) unsigned, forged, replayed,
stale and authentic-but-impossible batches; the rogue's messages never reach the replay."""

import json

import pytest
from pdsac_learner import auth
from pdsac_learner.rogue import batch
from test_graph_common import FAST_PARAMS, executable, metrics, peer

pytestmark = [pytest.mark.ros, pytest.mark.slow]


def test_learner_takes_only_signed_fresh_experience(procs, ros_env, ros_domain, tmp_path, wait_for):
    from hydrone_msgs.msg import PolicyWeights, TransitionBatch
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

    key_path = auth.write_key(tmp_path / "auth.key")
    key = auth.load_key(key_path)
    run_dir = tmp_path / "run"
    params = [p for p in FAST_PARAMS if not p.startswith("log_every")] + [
        "log_every:=0.3", f"run_dir:={run_dir}", "n_actors:=2", "min_replay:=100000"]
    args = [executable("pdsac_learner", "learner"), "--ros-args"]
    for param in params:
        args += ["-p", param]
    env = dict(ros_env, HYDRONE_AUTH_KEY_FILE=str(key_path))  # the environment's key file
    learner = procs.start(args, env=env)
    wait_for(lambda: metrics(run_dir), 60, "the learner's first metrics row")

    with peer(ros_domain) as (node, spin, latched):
        announced = []
        node.create_subscription(PolicyWeights, "/pdsac/policy", announced.append, latched)
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                         reliability=ReliabilityPolicy.RELIABLE)
        pub = node.create_publisher(TransitionBatch, "/pdsac/experience", qos)
        assert spin(lambda: announced), "no nonce announcement"
        assert spin(lambda: pub.get_subscription_count() > 0), "no learner subscription"
        weights = announced[-1]
        assert weights.version == 0 and len(weights.data) == 0 and weights.auth_nonce != 0
        guard = auth.WeightsGuard(key)
        assert guard.check(weights) is None and guard.nonce == weights.auth_nonce
        assert auth.WeightsGuard(b"w" * 32).check(weights).startswith("forged")

        actor = auth.ActorSigner(key)
        good = batch("valid")
        actor.sign(good, weights.auth_nonce)
        wrong_key = batch("valid")
        auth.ActorSigner(b"w" * 32).sign(wrong_key, weights.auth_nonce)
        stale = batch("valid")
        stale.sequence = 1
        actor.sign(stale, 12345)  # another run's nonce
        impossible = batch("huge_obs")  # authentic, but 1e30 ranges
        impossible.sequence = 2
        actor.sign(impossible, weights.auth_nonce)
        for msg in (good, batch("valid"), wrong_key, stale, good, impossible):
            pub.publish(msg)  # good twice: the second is a replay
        wait_for(lambda: int(metrics(run_dir)[-1]["rejected_batches"]) >= 5, 30,
                 "five rejections")
        last = metrics(run_dir)[-1]
        assert int(last["accepted_batches"]) == 1 and int(last["replay_size"]) == 4
        assert int(last["rejected_batches"]) == 5
    procs.stop(learner)
    output = learner.stdout.read()
    assert "experience and weights signed" in output and "Traceback" not in output
    ingest = json.loads((run_dir / "ingest" / f"{weights.auth_nonce:016x}.json").read_text())
    assert ingest["signed"] and ingest["reject_kinds"] == {
        "unsigned": 1, "forged": 1, "stale": 1, "replayed": 1, "obs": 1}
    [session] = ingest["sessions"]
    assert session["session"] == f"{actor.session:016x}"
    assert (session["accepted"], session["rejected"]) == (1, 1)
    assert session["runs"] == [[0, 0], [2, 2]]  # sequence 1 was the stale one: a gap


def test_bad_key_file_stops_the_learner_in_one_line(procs, ros_env, tmp_path):
    key_path = tmp_path / "loose.key"
    key_path.write_text("k" * 40)
    key_path.chmod(0o644)
    args = [executable("pdsac_learner", "learner"), "--ros-args", "-p",
            f"run_dir:={tmp_path / 'run'}", "-p", f"auth_key_file:={key_path}"]
    proc = procs.start(args, env=ros_env)
    assert proc.wait(timeout=60) == 2
    output = proc.stdout.read()
    assert "chmod 600" in output and "Traceback" not in output
