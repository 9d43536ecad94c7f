"""n-step transitions for the PDSAC actors and learner (numpy only: the actor imports this).

API (pinned in docs/DESIGN.md; this docstring is the final word)::

    builder = NStepBuilder(n, gamma)
    for each environment step:
        out = builder.add(obs, action, reward, next_obs, terminated, truncated)  # list[Transition]
    builder.reset()                    # drop pending steps (e.g. an aborted episode)
    arrays = transitions_to_arrays(out)          # (N, D) arrays, what replay.add takes
    flat = arrays_to_flat(arrays)                # flat fields of hydrone_msgs/TransitionBatch
    arrays = flat_to_arrays(flat)                # and back (validates the sizes)

`Transition(obs, action, reward, next_obs, n_steps, terminated)` is the n-step transition of
time t: reward = sum_{i<k} gamma^i r_{t+i}, next_obs = the observation at t+k, n_steps = k.
`add` returns the transition of time t-n+1 once n steps are pending (k = n), and at an episode
end (terminated or truncated) every pending one, oldest first, with k = n, n-1, ..., 1.
On termination `terminated` = 1 (no bootstrap); on truncation (time limit) `terminated` = 0 and
next_obs is the last observation, to bootstrap from. The learner's target is
r + gamma^k * (1 - terminated) * V(next_obs): gamma to the power k, not gamma (the authors'
code multiplied an n-step sum by gamma alone).

The flat fields follow hydrone_msgs/TransitionBatch: obs and next_obs N*D float32 row-major,
actions N*A float32, rewards N float32, n_steps and terminated N uint8, priorities N float32
or empty, plus batch_size, obs_dim, act_dim. Assigning these arrays to the message's
array.array fields (e.g. `msg.obs = array.array("f", flat["obs"].tobytes())`) avoids
per-element conversion; `flat_to_arrays` accepts the message's array.array, bytes, lists or
numpy arrays.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping, Sequence
from typing import NamedTuple

import numpy as np

MAX_N = 255  # n_steps travels as uint8


class Transition(NamedTuple):
    obs: np.ndarray  # float32[D], observation at time t
    action: np.ndarray  # float32[A], action at time t
    reward: float  # sum_{i<k} gamma^i r_{t+i}
    next_obs: np.ndarray  # float32[D], observation at time t+k
    n_steps: int  # k
    terminated: bool  # episode terminated within the k steps: no bootstrap


class NStepBuilder:
    """Turns one episode's steps into n-step transitions (one builder per environment)."""

    def __init__(self, n: int, gamma: float):
        if not 1 <= int(n) <= MAX_N:
            raise ValueError(f"n-step must be in 1..{MAX_N}, got {n}")
        if not 0.0 <= float(gamma) <= 1.0:
            raise ValueError(f"gamma must be in [0, 1], got {gamma}")
        self.n = int(n)
        self.gamma = float(gamma)
        self._discounts = self.gamma ** np.arange(self.n)
        self._pending: deque[tuple[np.ndarray, np.ndarray, float]] = deque()

    def __len__(self) -> int:
        """Steps waiting for their n-step return."""
        return len(self._pending)

    def reset(self) -> None:
        self._pending.clear()

    def add(self, obs, action, reward, next_obs, terminated, truncated) -> list[Transition]:
        # Copies: callers often reuse their observation buffers.
        self._pending.append((np.array(obs, np.float32), np.array(action, np.float32),
                              float(reward)))
        if terminated or truncated:
            next_obs = np.array(next_obs, np.float32)
            out = []
            while self._pending:
                out.append(self._emit(next_obs, bool(terminated)))
            return out
        if len(self._pending) == self.n:
            return [self._emit(np.array(next_obs, np.float32), False)]
        return []

    def _emit(self, next_obs: np.ndarray, terminated: bool) -> Transition:
        """The transition of the oldest pending step, bootstrapping from next_obs."""
        k = len(self._pending)
        rewards = np.fromiter((step[2] for step in self._pending), np.float64, k)
        obs, action, _ = self._pending.popleft()
        return Transition(obs, action, float(rewards @ self._discounts[:k]), next_obs, k,
                          terminated)


def transitions_to_arrays(transitions: Sequence[Transition]) -> dict[str, np.ndarray]:
    """Stack transitions into (N, D) / (N, A) / (N,) arrays (the rows replay.add takes)."""
    if not transitions:
        raise ValueError("transitions_to_arrays: no transitions")
    obs, actions, rewards, next_obs, n_steps, terminated = zip(*transitions, strict=True)
    return {
        "obs": np.stack(obs).astype(np.float32, copy=False),
        "actions": np.stack(actions).astype(np.float32, copy=False),
        "rewards": np.asarray(rewards, np.float32),
        "next_obs": np.stack(next_obs).astype(np.float32, copy=False),
        "n_steps": np.asarray(n_steps, np.uint8),
        "terminated": np.asarray(terminated, np.uint8),
    }


def arrays_to_flat(arrays: Mapping[str, np.ndarray], priorities=None) -> dict:
    """The flat TransitionBatch fields of stacked arrays (priorities optional, else empty)."""
    obs = np.ascontiguousarray(arrays["obs"], np.float32)
    actions = np.ascontiguousarray(arrays["actions"], np.float32)
    n, obs_dim = obs.shape
    flat = {
        "batch_size": n, "obs_dim": obs_dim, "act_dim": actions.shape[1],
        "obs": obs.reshape(-1),
        "actions": actions.reshape(-1),
        "rewards": np.asarray(arrays["rewards"], np.float32).reshape(-1),
        "next_obs": np.ascontiguousarray(arrays["next_obs"], np.float32).reshape(-1),
        "n_steps": np.asarray(arrays["n_steps"], np.uint8).reshape(-1),
        "terminated": np.asarray(arrays["terminated"], np.uint8).reshape(-1),
        "priorities": (np.zeros(0, np.float32) if priorities is None
                       else np.asarray(priorities, np.float32).reshape(-1)),
    }
    _check_flat_sizes(flat)
    return flat


def flat_to_arrays(flat) -> dict[str, np.ndarray]:
    """Stacked arrays from TransitionBatch fields (a message or a mapping); ValueError if sizes
    disagree. `priorities` is None when the batch carries none."""
    get = flat.__getitem__ if isinstance(flat, Mapping) else lambda name: getattr(flat, name)
    fields = {"batch_size": int(get("batch_size")), "obs_dim": int(get("obs_dim")),
              "act_dim": int(get("act_dim"))}
    for name, dtype in (("obs", np.float32), ("actions", np.float32), ("rewards", np.float32),
                        ("next_obs", np.float32), ("n_steps", np.uint8),
                        ("terminated", np.uint8), ("priorities", np.float32)):
        fields[name] = _as_array(get(name), dtype)
    _check_flat_sizes(fields)
    n, obs_dim, act_dim = fields["batch_size"], fields["obs_dim"], fields["act_dim"]
    return {
        "obs": fields["obs"].reshape(n, obs_dim),
        "actions": fields["actions"].reshape(n, act_dim),
        "rewards": fields["rewards"],
        "next_obs": fields["next_obs"].reshape(n, obs_dim),
        "n_steps": fields["n_steps"],
        "terminated": fields["terminated"],
        "priorities": fields["priorities"] if len(fields["priorities"]) else None,
    }


def _as_array(value, dtype) -> np.ndarray:
    if isinstance(value, bytes | bytearray | memoryview):
        return np.frombuffer(value, dtype)
    return np.asarray(value, dtype).reshape(-1)  # array.array converts through its buffer


def _check_flat_sizes(flat: Mapping) -> None:
    n, obs_dim, act_dim = flat["batch_size"], flat["obs_dim"], flat["act_dim"]
    expected = {"obs": n * obs_dim, "actions": n * act_dim, "rewards": n,
                "next_obs": n * obs_dim, "n_steps": n, "terminated": n}
    if len(flat["priorities"]) not in (0, n):
        expected["priorities"] = n
    for name, size in expected.items():
        if len(flat[name]) != size:
            raise ValueError(f"TransitionBatch: {name} has {len(flat[name])} values, expected "
                             f"{size} (batch_size {n}, obs_dim {obs_dim}, act_dim {act_dim})")
