"""pdsac_learner.auth (issue 21 part 2): key files, signing, and every way a message is dropped."""

import os
import subprocess
import sys

import numpy as np
import pytest
from hydrone_msgs.msg import EpisodeStats, PolicyWeights
from pdsac_learner import auth
from pdsac_learner.rogue import batch

KEY, OTHER = b"k" * 32, b"x" * 40


def key_file(tmp_path, data=b"0123456789abcdef0123456789abcdef\n", mode=0o600, name="a.key"):
    path = tmp_path / name
    path.write_bytes(data)
    path.chmod(mode)
    return path


def test_load_key_refuses_bad_files_in_one_line(tmp_path):
    assert auth.load_key(key_file(tmp_path)) == b"0123456789abcdef0123456789abcdef"
    for path, message in ((key_file(tmp_path, mode=0o644, name="b.key"), "mode 0644.*chmod 600"),
                          (key_file(tmp_path, data=b"short\n", name="c.key"),
                           "holds 5 bytes, at least 32"),
                          (tmp_path / "missing.key", "No such file"),
                          (tmp_path, "not a regular file")):
        if path == tmp_path:
            path.chmod(0o700)
        with pytest.raises(auth.AuthError, match=message) as err:
            auth.load_key(path)
        assert "\n" not in str(err.value)


def test_keygen_writes_a_private_key_and_never_overwrites(tmp_path):
    path = tmp_path / "new.key"
    run = [sys.executable, "-m", "pdsac_learner.auth"]
    done = subprocess.run(run + ["keygen", str(path)], capture_output=True, text=True)
    assert done.returncode == 0 and oct(path.stat().st_mode & 0o777) == "0o600"
    assert len(auth.load_key(path)) == 64
    again = subprocess.run(run + ["keygen", str(path)], capture_output=True, text=True)
    assert again.returncode == 2 and again.stderr.count("\n") == 1 and "exists" in again.stderr
    path.chmod(0o640)
    bad = subprocess.run(run + ["check", str(path)], capture_output=True, text=True)
    assert bad.returncode == 2 and "chmod 600" in bad.stderr and "Traceback" not in bad.stderr


def test_key_file_comes_from_the_parameter_or_the_environment():
    assert auth.key_file("", {}) == ""
    assert auth.key_file("", {auth.KEY_ENV: "/k"}) == "/k"
    assert auth.key_file("/p", {auth.KEY_ENV: "/k"}) == "/p"


def signed(actor, learner, sequence, kind="valid"):
    msg = batch(kind)
    msg.sequence = sequence
    actor.sign(msg, learner.nonce)
    return msg


def test_learner_accepts_signed_and_drops_unsigned_forged_stale_replayed():
    learner, actor = auth.Authenticator(KEY), auth.ActorSigner(KEY)
    assert learner.check(signed(actor, learner, 0), 0) is None
    assert learner.check(signed(actor, learner, 1), 1) is None
    reasons = []
    reasons.append(learner.check(batch("valid"), 2))                    # no signature
    reasons.append(learner.check(signed(auth.ActorSigner(OTHER), learner, 2), 2))  # wrong key
    replay = signed(actor, learner, 1)
    reasons.append(learner.check(replay, 1))                            # sequence 1 again
    tampered = signed(actor, learner, 3)
    tampered.obs[0] = 0.5  # changed after signing
    reasons.append(learner.check(tampered, 3))
    tampered = signed(actor, learner, 3)
    tampered.sequence = 9  # a sequence not signed
    reasons.append(learner.check(tampered, 9))
    old_run = auth.Authenticator(KEY)  # a message of another run (learner restarted since)
    reasons.append(learner.check(signed(actor, old_run, 5), 5))
    assert [r.split()[0] for r in reasons] == ["unsigned", "forged", "replayed", "forged",
                                               "forged", "stale"]
    # A restarted actor (new session) starts its sequence again: accepted.
    assert learner.check(signed(auth.ActorSigner(KEY), learner, 0), 0) is None
    # Without a key the learner takes everything (today's behaviour).
    assert auth.Authenticator(None).check(batch("valid"), 0) is None


def test_episode_stats_are_signed_and_checked_too():
    learner, actor = auth.Authenticator(KEY), auth.ActorSigner(KEY)
    msg = EpisodeStats(actor_id=0, role="evaluate", episode=0, episode_return=200.0)
    actor.sign(msg, learner.nonce)
    assert learner.check(msg, msg.episode) is None
    assert learner.check(msg, msg.episode).startswith("replayed")
    msg.episode, msg.episode_return = 1, 180.0
    assert learner.check(msg, msg.episode).startswith("forged")  # fields outside the array too


def weights(learner, version, sec, data=(1.0, 2.0)):
    msg = PolicyWeights(version=version, architecture="{}")
    msg.stamp.sec = sec
    msg.data = list(data)
    learner.sign_weights(msg)
    return msg


def test_actor_accepts_signed_weights_only_and_no_replays():
    learner = auth.Authenticator(KEY)
    guard = auth.WeightsGuard(KEY)
    assert guard.check(weights(learner, 0, 10)) is None and guard.nonce == learner.nonce
    assert guard.check(weights(learner, 2, 11)) is None
    unsigned = weights(auth.Authenticator(None), 3, 12)
    assert guard.check(unsigned).startswith("unsigned")
    assert guard.check(weights(auth.Authenticator(OTHER), 3, 12)).startswith("forged")
    hostile = weights(learner, 3, 12)
    hostile.data[1] = 1e6
    assert guard.check(hostile).startswith("forged")
    assert guard.check(weights(learner, 1, 13)).startswith("replayed")  # older version
    old_run = weights(auth.Authenticator(KEY), 7, 5)  # stamped before the weights held
    assert guard.check(old_run).startswith("replayed")
    assert guard.nonce == learner.nonce
    restarted = auth.Authenticator(KEY)  # the learner restarted (resume): new nonce, later
    assert guard.check(weights(restarted, 2, 20)) is None and guard.nonce == restarted.nonce
    # An actor without a key takes unsigned weights (today's behaviour).
    assert auth.WeightsGuard(None).check(unsigned) is None


@pytest.mark.slow  # a timed benchmark: ~12 s
def test_signing_cost_is_printed_by_the_bench_command():
    done = subprocess.run([sys.executable, "-m", "pdsac_learner.auth", "bench"],
                          capture_output=True, text=True, env=dict(os.environ), timeout=120)
    assert done.returncode == 0, done.stderr
    figures = dict(line.split(": ") for line in done.stdout.splitlines())
    for name in ("batch_sign_us", "batch_verify_us", "weights_sign_us", "weights_verify_us"):
        assert 0 < float(figures[name]) < 1e6, name
    assert int(float(figures["weights_floats"])) > 70000  # the graph's 2 x 256 policy
    assert float(figures["learner_updates_per_s"]) > 0
    # The goal (< 2 % of the learner's throughput), with a loaded machine's margin.
    assert 0 < float(figures["learner_auth_percent_of_update"]) < 2.0


def test_digest_covers_every_field_but_the_signature():
    signer = auth.Signer(KEY)
    msg = batch("valid")
    base = signer.digest(msg)
    for field in msg.get_fields_and_field_types():
        if field in ("signature", "header"):
            continue
        changed = batch("valid")
        value = getattr(changed, field)
        if hasattr(value, "__len__") and not len(value):
            continue  # empty (priorities)
        if hasattr(value, "__len__"):
            value = np.frombuffer(bytes(memoryview(value).cast("B")), np.uint8).copy()
            value[0] ^= 1
            setattr(changed, field, type(getattr(changed, field))(
                getattr(changed, field).typecode, value.tobytes()))
        else:
            setattr(changed, field, value + 1)
        assert signer.digest(changed) != base, field
    changed = batch("valid")
    changed.header.stamp.sec = 1
    assert signer.digest(changed) != base


def test_train_sh_refuses_a_bad_key_file_before_starting_anything(tmp_path):
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    loose = key_file(tmp_path, mode=0o644)
    for args, message in ((["--auth-key-file", str(loose)], "chmod 600"),
                          (["--auth-key-file", str(tmp_path / "none.key")], "does not exist")):
        done = subprocess.run(["bash", os.path.join(repo, "scripts", "train.sh"), "--out",
                               str(tmp_path / "run"), *args], capture_output=True, text=True,
                              timeout=120)
        assert done.returncode == 2 and message in done.stderr, done.stderr
        assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr
        assert not (tmp_path / "run" / "logs" / "learner.log").exists()  # nothing started
