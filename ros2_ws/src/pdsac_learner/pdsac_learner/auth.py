"""Authenticated experience and weights on the learner domain (ROS-free): HMAC-SHA256 with a
shared key, a per-run nonce and per-actor sequences, so that nobody without the key can feed the
replay or the actors, and no message can be replayed.

The Fast DDS of the pip wheels has no DDS-Security (SROS2 cannot work), so the graph signs its
own messages. The key is a file (>= 32 bytes, mode 0600 or stricter) named by the nodes'
`auth_key_file` parameter or the HYDRONE_AUTH_KEY_FILE environment variable; there is no default
key. Without a key nothing is signed or checked (the graph trusts its domain, as before).

Protocol:
    learner  picks a random 64-bit run nonce per process (new at every restart) and signs every
             PolicyWeights over (nonce, version, stamp, learner_updates, architecture, data). At
             start it publishes a version-0 PolicyWeights without data: the nonce announcement.
    actor    takes the nonce of the newest authentic PolicyWeights and signs every
             TransitionBatch and EpisodeStats for it, with a random per-process actor_session;
             (actor_id, actor_session, sequence) - episode for EpisodeStats - only grows.
    learner  drops (counted, logged) an unsigned message, one for another nonce (stale: an old
             run's, or sent before the actor saw this run's nonce), a wrong signature (forged)
             and a sequence not above the last one of its (actor_id, session) (replayed).
    actor    drops unsigned or forged weights, older versions of the same nonce, and weights of
             another nonce not stamped later than the weights it holds (an old run's, replayed).

The digest covers every field of the message but `signature` (walked from the message type's
own field list, so a field added later is covered too), prefixed by the type name. Arrays are
hashed as their raw bytes (both ends little-endian: every ROS 2 tier-1 platform is).

    python -m pdsac_learner.auth keygen FILE    a new random key (mode 0600, refuses to overwrite)
    python -m pdsac_learner.auth bench          signing cost per batch and per weights message

API: load_key(path) -> bytes; key_file(param, environ) -> str; Signer(key); Authenticator(key)
(learner side: .nonce, .sign_weights(msg), .check(msg, sequence) -> None | reason);
WeightsGuard(key) (actor side: .check(msg) -> None | reason, .nonce); ActorSigner(key)
(.session, .sign(msg, nonce)).
"""

from __future__ import annotations

import argparse
import hashlib
import hmac
import os
import secrets
import stat
import struct
import sys
from collections import OrderedDict
from pathlib import Path

import numpy as np

KEY_ENV = "HYDRONE_AUTH_KEY_FILE"
MIN_KEY_BYTES = 32
MAX_SESSIONS = 4096  # (actor_id, session) pairs remembered by the learner (oldest forgotten)
_STRUCT = {"boolean": "?", "octet": "B", "byte": "B", "char": "B", "uint8": "B", "int8": "b",
           "uint16": "H", "int16": "h", "uint32": "I", "int32": "i", "uint64": "Q",
           "int64": "q", "float": "f", "double": "d"}


class AuthError(ValueError):
    """A key file that cannot be used (the message says why, in one line)."""


def key_file(param: str = "", environ=os.environ) -> str:
    """The key file to use: the parameter if set, else $HYDRONE_AUTH_KEY_FILE; "" = none."""
    return (param or environ.get(KEY_ENV, "")).strip()


def load_key(path: str | os.PathLike) -> bytes:
    """The key bytes of a key file (surrounding whitespace stripped); AuthError when it is
    missing, readable by group or others, or shorter than MIN_KEY_BYTES."""
    path = Path(path).expanduser()
    try:
        info = path.stat()
        if not stat.S_ISREG(info.st_mode):
            raise AuthError(f"auth key file {path} is not a regular file")
        if info.st_mode & 0o077:
            raise AuthError(f"auth key file {path} has mode {stat.S_IMODE(info.st_mode):04o}; "
                            f"it must not be readable by group or others (chmod 600 {path})")
        data = path.read_bytes().strip()
    except OSError as err:
        raise AuthError(f"auth key file {path}: {err.strerror or err}") from None
    if len(data) < MIN_KEY_BYTES:
        raise AuthError(f"auth key file {path} holds {len(data)} bytes, at least "
                        f"{MIN_KEY_BYTES} are needed (python -m pdsac_learner.auth keygen FILE)")
    return data


def write_key(path: str | os.PathLike) -> Path:
    """A new random key (32 random bytes as 64 hex digits) in a new file of mode 0600."""
    path = Path(path).expanduser()
    try:  # O_EXCL: never overwrite a key (the graph would lose its peers); 0600 from the start
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except OSError as err:
        raise AuthError(f"cannot create auth key file {path}: {err.strerror or err}") from None
    with os.fdopen(fd, "w") as out:
        out.write(secrets.token_hex(32) + "\n")
    return path


def _random_id() -> int:
    return secrets.randbits(64) | 1  # never 0: 0 means "none" in the messages


def _update(mac, value, kind: str) -> None:
    if kind.startswith("sequence<") or kind.endswith("]"):
        try:
            raw = memoryview(value).cast("B")
        except TypeError:  # a list (rclpy converts on assignment; duck-typed test objects)
            raw = memoryview(np.ascontiguousarray(value)).cast("B")
        mac.update(struct.pack("<Q", raw.nbytes))
        mac.update(raw)
    elif kind.startswith("string"):
        data = value.encode("utf-8")
        mac.update(struct.pack("<Q", len(data)) + data)
    elif kind in _STRUCT:
        mac.update(struct.pack("<" + _STRUCT[kind], value))
    else:  # a nested message (std_msgs/Header, builtin_interfaces/Time, geometry_msgs/Point)
        _update_message(mac, value)


def _update_message(mac, msg, skip: str = "") -> None:
    for name, kind in msg.get_fields_and_field_types().items():
        if name != skip:
            _update(mac, getattr(msg, name), kind)


class Signer:
    """HMAC-SHA256 of a message's fields (all but `signature`)."""

    def __init__(self, key: bytes) -> None:
        if len(key) < MIN_KEY_BYTES:
            raise AuthError(f"an auth key needs at least {MIN_KEY_BYTES} bytes")
        self._key = key

    def digest(self, msg) -> bytes:
        mac = hmac.new(self._key, type(msg).__name__.encode(), hashlib.sha256)
        _update_message(mac, msg, skip="signature")
        return mac.digest()

    def sign(self, msg) -> None:
        msg.signature = self.digest(msg)

    def valid(self, msg) -> bool:
        return hmac.compare_digest(bytes(msg.signature), self.digest(msg))


class Authenticator:
    """The learner's side: its run nonce, signing weights, checking actors' messages."""

    def __init__(self, key: bytes | None) -> None:
        self.signer = Signer(key) if key else None
        self.nonce = _random_id()
        self._last: OrderedDict[tuple[int, int, str], int] = OrderedDict()

    @property
    def enabled(self) -> bool:
        return self.signer is not None

    def sign_weights(self, msg) -> None:
        msg.auth_nonce = self.nonce
        if self.signer:
            self.signer.sign(msg)

    def check(self, msg, sequence: int) -> str | None:
        """None when msg (TransitionBatch or EpisodeStats) is authentic and new, else the
        reason (its first word the kind: unsigned, stale, forged, replayed). No key: None."""
        if self.signer is None:
            return None
        if not len(msg.signature):
            return "unsigned message (this learner has an auth key)"
        if msg.auth_nonce != self.nonce:
            return f"stale nonce {msg.auth_nonce:016x} (this run's is {self.nonce:016x})"
        if not self.signer.valid(msg):
            return f"forged signature (claims actor {msg.actor_id})"
        key = (int(msg.actor_id), int(msg.actor_session), type(msg).__name__)
        last = self._last.get(key)
        if last is not None and sequence <= last:
            return f"replayed sequence {sequence} of actor {msg.actor_id} (last {last})"
        self._last[key] = int(sequence)
        self._last.move_to_end(key)
        while len(self._last) > MAX_SESSIONS:
            self._last.popitem(last=False)
        return None


class ActorSigner:
    """The actor's side of experience and episodes: its random session, signing for a nonce."""

    def __init__(self, key: bytes | None) -> None:
        self.signer = Signer(key) if key else None
        self.session = _random_id()

    def sign(self, msg, nonce: int) -> None:
        msg.auth_nonce, msg.actor_session = nonce, self.session
        if self.signer:
            self.signer.sign(msg)


class WeightsGuard:
    """The actor's check of PolicyWeights; .nonce is that of the newest authentic ones."""

    def __init__(self, key: bytes | None) -> None:
        self.signer = Signer(key) if key else None
        self.nonce = 0
        self._version = 0
        self._stamp = (0, 0)

    @property
    def enabled(self) -> bool:
        return self.signer is not None

    def check(self, msg) -> str | None:
        stamp = (int(msg.stamp.sec), int(msg.stamp.nanosec))
        if self.signer is not None:
            if not len(msg.signature):
                return "unsigned weights (this actor has an auth key)"
            if not self.signer.valid(msg):
                return f"forged signature on weights version {msg.version}"
            if msg.auth_nonce == self.nonce and msg.version < self._version:
                return f"replayed weights version {msg.version} (holding {self._version})"
            if msg.auth_nonce != self.nonce and self.nonce and stamp <= self._stamp:
                return f"replayed weights of another run (nonce {msg.auth_nonce:016x})"
        self.nonce, self._version, self._stamp = int(msg.auth_nonce), int(msg.version), stamp
        return None


def bench(repeats: int = 200, seconds: float = 2.0) -> dict:
    """Sign and verify costs (us) of a 50-row TransitionBatch (obs_dim 26) and of the graph's
    PolicyWeights (the tuned profile's 2 x 256 policy), and the learner's share of them per update:
    verifying the batches of an update (replay_ratio: 1 / ratio transitions, in 50-row
    batches) and signing weights every weights_every updates, against one Agent.update of
    the graph's PDSAC-P settings here (one torch thread), in percent."""
    import time

    from hydrone_msgs.msg import PolicyWeights, TransitionBatch

    from pdsac_learner.benchmarks.learner import ACT_DIM, OBS_DIM, random_batch, updates_per_second
    from pdsac_learner.config import DEFAULT_PROFILE, load_config
    from pdsac_learner.policy import GaussianPolicy, flatten_policy

    rng = np.random.default_rng(0)
    batch = TransitionBatch(actor_id=1, sequence=1, batch_size=50, obs_dim=OBS_DIM,
                            act_dim=ACT_DIM)
    batch.obs = batch.next_obs = rng.uniform(0, 1, 50 * OBS_DIM).astype(np.float32).tolist()
    batch.actions = rng.uniform(-1, 1, 50 * ACT_DIM).astype(np.float32).tolist()
    batch.rewards = [0.0] * 50
    batch.n_steps, batch.terminated = [1] * 50, [0] * 50
    # The graph's settings; no mirror images here (they need the task, and cost no signing).
    cfg = load_config("pdsac-p", profile=DEFAULT_PROFILE, overrides={"mirror_augment": 0.0})
    architecture, data = flatten_policy(GaussianPolicy(OBS_DIM, ACT_DIM, cfg.actor_hidden,
                                                       cfg.log_std_min, cfg.log_std_max))
    weights = PolicyWeights(version=1, architecture=architecture)
    weights.data = data.astype(np.float32).tolist()
    signer = Signer(secrets.token_bytes(32))

    def per_call_us(function, msg) -> float:
        t0 = time.perf_counter()
        for _ in range(repeats):
            function(msg)
        return 1e6 * (time.perf_counter() - t0) / repeats

    results = {}
    for name, msg in (("batch", batch), ("weights", weights)):
        results[f"{name}_sign_us"] = per_call_us(signer.sign, msg)
        results[f"{name}_verify_us"] = per_call_us(signer.valid, msg)
        assert signer.valid(msg)
    results["weights_floats"] = len(weights.data)

    import torch

    from pdsac_learner.sac import Agent

    torch.set_num_threads(1)
    agent = Agent(cfg, OBS_DIM, ACT_DIM)
    _, rate = updates_per_second(agent.update, random_batch(cfg.batch_size), seconds)
    batches_per_update = 1.0 / cfg.replay_ratio / 50  # actor.yaml: 50-row batches
    per_update_us = (results["batch_verify_us"] * batches_per_update
                     + results["weights_sign_us"] / 100)  # weights_every 100
    results["learner_updates_per_s"] = rate
    results["learner_auth_percent_of_update"] = 100.0 * per_update_us * rate / 1e6
    return results


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pdsac_learner.auth", description=__doc__
                                     .split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("keygen", help="write a new random key file (mode 0600)").add_argument("file")
    sub.add_parser("check", help="check that a key file is usable").add_argument("file")
    sub.add_parser("bench", help="signing + verification cost per message")
    args = parser.parse_args(argv)
    try:
        if args.command == "keygen":
            print(f"auth: wrote a new key to {write_key(args.file)}")
        elif args.command == "check":
            print(f"auth: {args.file} holds a usable {len(load_key(args.file))}-byte key")
        else:
            for name, value in bench().items():
                print(f"{name}: {value:.4g}" if isinstance(value, float) else f"{name}: {value}")
    except AuthError as err:
        print(f"auth: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
