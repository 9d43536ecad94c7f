"""Packing n-step transitions into flat batches, and the bounded outbox (ROS-free).

The actor sends experience in local batches (50 transitions by default, like Ape-X). A batch is
kept as flat row-major numpy arrays so the node turns it into a hydrone_msgs/TransitionBatch
with one buffer copy per field (no per-element Python conversion).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np


@dataclass
class PackedBatch:
    """N transitions as flat arrays (the TransitionBatch layout)."""

    obs: np.ndarray  # float32[N, D]
    actions: np.ndarray  # float32[N, A]
    rewards: np.ndarray  # float32[N]
    next_obs: np.ndarray  # float32[N, D]
    n_steps: np.ndarray  # uint8[N]
    terminated: np.ndarray  # uint8[N]
    policy_version: int  # oldest policy version among the rows (the conservative lag)

    def __len__(self) -> int:
        return len(self.rewards)


class TransitionPacker:
    """Collects transitions (objects with obs, action, reward, next_obs, n_steps, terminated)
    into batches of batch_size rows."""

    def __init__(self, batch_size: int, obs_dim: int, act_dim: int) -> None:
        if batch_size < 1:
            raise ValueError(f"batch_size must be >= 1, got {batch_size}")
        self.batch_size, self.obs_dim, self.act_dim = batch_size, obs_dim, act_dim
        self._new_buffers()

    def _new_buffers(self) -> None:
        n, d, a = self.batch_size, self.obs_dim, self.act_dim
        self._obs = np.empty((n, d), np.float32)
        self._actions = np.empty((n, a), np.float32)
        self._rewards = np.empty(n, np.float32)
        self._next_obs = np.empty((n, d), np.float32)
        self._n_steps = np.empty(n, np.uint8)
        self._terminated = np.empty(n, np.uint8)
        self._rows = 0
        self._version: int | None = None

    def __len__(self) -> int:
        return self._rows

    def add(self, transition, policy_version: int) -> PackedBatch | None:
        """Adds one transition; returns the full batch when this one completes it."""
        i = self._rows
        self._obs[i] = transition.obs
        self._actions[i] = transition.action
        self._rewards[i] = transition.reward
        self._next_obs[i] = transition.next_obs
        self._n_steps[i] = transition.n_steps
        self._terminated[i] = 1 if transition.terminated else 0
        self._version = policy_version if self._version is None else min(self._version,
                                                                         policy_version)
        self._rows += 1
        return self.flush() if self._rows == self.batch_size else None

    def flush(self) -> PackedBatch | None:
        """The rows collected so far as a (possibly short) batch; None when empty."""
        if self._rows == 0:
            return None
        n = self._rows
        batch = PackedBatch(self._obs[:n], self._actions[:n], self._rewards[:n],
                            self._next_obs[:n], self._n_steps[:n], self._terminated[:n],
                            int(self._version))
        self._new_buffers()  # the batch keeps the old arrays
        return batch


class Outbox:
    """FIFO of ready messages, bounded: beyond capacity the oldest are dropped (and counted),
    so an actor whose learner is down keeps acting with bounded memory."""

    def __init__(self, capacity: int) -> None:
        if capacity < 1:
            raise ValueError(f"outbox capacity must be >= 1, got {capacity}")
        self._items: deque = deque(maxlen=capacity)
        self.dropped = 0

    def __len__(self) -> int:
        return len(self._items)

    def push(self, item) -> None:
        if len(self._items) == self._items.maxlen:
            self.dropped += 1
        self._items.append(item)

    def pop(self, n: int) -> list:
        """Up to n of the oldest items, removed, oldest first."""
        return [self._items.popleft() for _ in range(min(n, len(self._items)))]
