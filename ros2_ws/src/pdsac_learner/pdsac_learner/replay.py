"""Replay memories of the PDSAC learner: uniform and proportional prioritized (Schaul et al. 2016).

API (pinned in docs/DESIGN.md; this docstring is the final word)::

    replay = make_replay(cfg, obs_dim, act_dim)      # UniformReplay or PrioritizedReplay
    replay.add(obs, actions, rewards, next_obs, n_steps, terminated, priorities=None)
    batch = replay.sample(batch_size)                # dict of numpy arrays, see below
    replay.update_priorities(batch["indexes"], new_priorities)   # -> number applied
    replay.set_progress(fraction)                    # beta annealing, fraction of the run done
    len(replay), replay.capacity, replay.nbytes, replay.beta

`add` takes N rows: obs and next_obs (N, obs_dim), actions (N, act_dim), rewards, n_steps and
terminated (N,); they are stored as float32 / uint8 (one n-step transition per row, see
`pdsac_learner.nstep`). `sample` returns copies: obs, actions, rewards, next_obs (float32),
n_steps, terminated (uint8), weights (float32 importance weights, all 1 for uniform) and
indexes (int64).

`indexes` are write serials, not slot positions: the k-th row ever added has serial k and
lives in slot k % capacity until it is overwritten. `update_priorities` applies a priority only
where the slot still holds the same serial, so an update computed from a batch whose slots have
since been overwritten by wrap-around is dropped (the stale-index safety) and the new data keep
their priorities. `sample` also returns `slots` (the positions) for diagnostics.

Prioritized replay (proportional variant): priority p_i = (|delta_i| + eps)^alpha, where
delta_i is the raw priority the caller passes (the critic's per-sample loss); sampling
probability P(i) = p_i / sum_j p_j (stratified: one draw in each of batch_size equal slices of
the total mass); importance weight w_i = (N P(i))^-beta normalised by the maximum weight over
the whole buffer, i.e. the weight of the minimum priority (Schaul et al.), so
w_i = (p_i / p_min)^-beta <= 1. Beta goes linearly from beta0 to 1 as `set_progress` goes from
0 to 1. Rows added without priorities get the largest priority seen so far (initially 1.0);
rows added with `priorities` (raw, as in update_priorities) get those.

Thread-safety: every public method takes an internal lock, so the learner node may ingest on one
thread and sample/update on another.

Checkpoints do not include the replay (as in most RL libraries): a resumed run refills it.

`make_replay` reads the LearnerConfig (pdsac_learner.config) fields replay_capacity,
prioritized, per_alpha, per_beta0, per_eps and seed (< 0: unseeded).

Memory: 234 bytes per 26-dim transition (obs + next_obs 208, actions 12, reward 4, n_steps 1,
terminated 1, serial 8) plus 32 bytes per leaf for the PER sum and min trees: about 0.27 GB
per million transitions.
"""

from __future__ import annotations

import threading

import numpy as np

from pdsac_learner.config import LearnerConfig

# Backend: numpy sum forest, sample+update(256) 2.2k/1.6k/s at 128k/1M vs cpprb 11 2.0k/1.4k/s.


class UniformReplay:
    """Ring buffer of n-step transitions sampled uniformly with replacement."""

    prioritized = False

    def __init__(self, capacity: int, obs_dim: int, act_dim: int, seed: int | None = None):
        if int(capacity) < 1:
            raise ValueError(f"replay capacity must be >= 1, got {capacity}")
        if int(obs_dim) < 1 or int(act_dim) < 1:
            raise ValueError(f"obs_dim and act_dim must be >= 1, got {obs_dim}, {act_dim}")
        self.capacity = int(capacity)
        self.obs_dim = int(obs_dim)
        self.act_dim = int(act_dim)
        self._obs = np.zeros((self.capacity, self.obs_dim), np.float32)
        self._next_obs = np.zeros((self.capacity, self.obs_dim), np.float32)
        self._actions = np.zeros((self.capacity, self.act_dim), np.float32)
        self._rewards = np.zeros(self.capacity, np.float32)
        self._n_steps = np.zeros(self.capacity, np.uint8)
        self._terminated = np.zeros(self.capacity, np.uint8)
        self._serial = np.full(self.capacity, -1, np.int64)  # serial of the row in each slot
        self._added = 0  # rows ever added = next serial
        self._rng = np.random.default_rng(seed)
        self._lock = threading.Lock()
        self._beta = 1.0

    def __len__(self) -> int:
        return min(self._added, self.capacity)

    @property
    def nbytes(self) -> int:
        return sum(a.nbytes for a in self._arrays())

    @property
    def beta(self) -> float:
        return self._beta

    def set_progress(self, fraction: float) -> None:
        """Uniform replay has no importance weights; kept so callers need not branch."""

    def add(self, obs, actions, rewards, next_obs, n_steps, terminated, priorities=None) -> None:
        rows = self._check_rows(obs, actions, rewards, next_obs, n_steps, terminated, priorities)
        with self._lock:
            slots = self._write(*rows[:6])
            self._after_write(slots, rows[6])

    def sample(self, batch_size: int) -> dict[str, np.ndarray]:
        with self._lock:
            size = self._check_sample(batch_size)
            slots = self._rng.integers(0, size, int(batch_size))
            batch = self._gather(slots)
        batch["weights"] = np.ones(int(batch_size), np.float32)
        return batch

    def update_priorities(self, indexes, priorities) -> int:
        """No priorities to update; returns 0 (the number applied)."""
        return 0

    # -- shared by both memories ------------------------------------------------------------

    def _arrays(self) -> list[np.ndarray]:
        return [self._obs, self._next_obs, self._actions, self._rewards, self._n_steps,
                self._terminated, self._serial]

    def _check_rows(self, obs, actions, rewards, next_obs, n_steps, terminated, priorities):
        obs = np.asarray(obs, np.float32).reshape(-1, self.obs_dim)
        next_obs = np.asarray(next_obs, np.float32).reshape(-1, self.obs_dim)
        actions = np.asarray(actions, np.float32).reshape(-1, self.act_dim)
        rewards = np.asarray(rewards, np.float32).reshape(-1)
        n_steps = np.asarray(n_steps).reshape(-1)
        terminated = np.asarray(terminated).reshape(-1)
        n = len(obs)
        fields = {"next_obs": next_obs, "actions": actions, "rewards": rewards,
                  "n_steps": n_steps, "terminated": terminated}
        if priorities is not None and np.size(priorities) > 0:
            priorities = np.asarray(priorities, np.float64).reshape(-1)
            if not np.all(np.isfinite(priorities)):
                raise ValueError("replay.add: priorities must be finite")
            fields["priorities"] = priorities
        else:
            priorities = None
        for name, value in fields.items():
            if len(value) != n:
                raise ValueError(f"replay.add: {name} has {len(value)} rows, obs has {n}")
        if n and (n_steps.min() < 1 or n_steps.max() > 255):
            raise ValueError("replay.add: n_steps must be in 1..255")
        return obs, actions, rewards, next_obs, n_steps.astype(np.uint8), \
            (terminated != 0).astype(np.uint8), priorities

    def _write(self, obs, actions, rewards, next_obs, n_steps, terminated) -> np.ndarray:
        n = len(obs)
        skip = max(0, n - self.capacity)  # more rows than capacity: only the last ones survive
        serials = np.arange(self._added + skip, self._added + n, dtype=np.int64)
        slots = serials % self.capacity
        self._obs[slots] = obs[skip:]
        self._next_obs[slots] = next_obs[skip:]
        self._actions[slots] = actions[skip:]
        self._rewards[slots] = rewards[skip:]
        self._n_steps[slots] = n_steps[skip:]
        self._terminated[slots] = terminated[skip:]
        self._serial[slots] = serials
        self._added += n
        return slots

    def _after_write(self, slots: np.ndarray, priorities: np.ndarray | None) -> None:
        """Hook for PrioritizedReplay (priorities are ignored here)."""

    def _check_sample(self, batch_size: int) -> int:
        if int(batch_size) < 1:
            raise ValueError(f"batch_size must be >= 1, got {batch_size}")
        size = len(self)
        if size == 0:
            raise ValueError("cannot sample from an empty replay")
        return size

    def _gather(self, slots: np.ndarray) -> dict[str, np.ndarray]:
        return {
            "obs": self._obs.take(slots, axis=0),
            "actions": self._actions.take(slots, axis=0),
            "rewards": self._rewards.take(slots),
            "next_obs": self._next_obs.take(slots, axis=0),
            "n_steps": self._n_steps.take(slots),
            "terminated": self._terminated.take(slots),
            "indexes": self._serial.take(slots),
            "slots": slots.astype(np.int64),
        }


class PrioritizedReplay(UniformReplay):
    """Proportional prioritized replay over a numpy sum forest (plus a min forest for weights).

    Each forest is a binary heap-layout array (children of node i at 2i and 2i+1, leaf of slot
    s at `leaves + s`, leaves = next power of two >= capacity) whose levels above `top` are
    never built: the 2^top subtree roots are searched flat (cumsum + searchsorted, one numpy
    call each), which replaces the `top` slowest per-level steps of a full tree walk. Batch
    sampling and updates are vectorised across the batch, one numpy step per remaining level.
    Parents are always recomputed from their children (never updated by deltas), so sums do
    not drift.
    """

    prioritized = True
    TOP_LEVEL = 12  # 4096 subtree roots searched flat (tuned with bench_replay: 10..14 similar)

    def __init__(self, capacity: int, obs_dim: int, act_dim: int, alpha: float = 0.6,
                 beta0: float = 0.4, eps: float = 1e-4, seed: int | None = None):
        super().__init__(capacity, obs_dim, act_dim, seed)
        if alpha < 0 or not 0 <= beta0 <= 1 or eps <= 0:
            raise ValueError(f"need alpha >= 0, 0 <= beta0 <= 1, eps > 0; got {alpha}, "
                             f"{beta0}, {eps}")
        self.alpha = float(alpha)
        self.beta0 = float(beta0)
        self.eps = float(eps)
        self._beta = self.beta0
        self._depth = max(1, int(np.ceil(np.log2(self.capacity))))
        self._top = min(self.TOP_LEVEL, self._depth)
        self._leaves = 1 << self._depth
        self._sum = np.zeros(2 * self._leaves, np.float64)
        self._min = np.full(2 * self._leaves, np.inf, np.float64)
        self._max_priority = 1.0  # largest p = (|delta| + eps)^alpha seen so far

    def _arrays(self) -> list[np.ndarray]:
        return super()._arrays() + [self._sum, self._min]

    def set_progress(self, fraction: float) -> None:
        """Anneal beta linearly from beta0 (fraction 0) to 1 (fraction >= 1)."""
        fraction = min(max(float(fraction), 0.0), 1.0)
        with self._lock:
            self._beta = self.beta0 + (1.0 - self.beta0) * fraction

    def priority_of(self, slots) -> np.ndarray:
        """Stored priorities p = (|delta| + eps)^alpha of the given slots (for tests, metrics)."""
        with self._lock:
            return self._sum.take(self._leaves + np.asarray(slots, np.int64))

    def total_priority(self) -> float:
        """Sum of the stored priorities (the normaliser of the sampling probabilities)."""
        with self._lock:
            return float(self._sum[1 << self._top:2 << self._top].sum())

    def sample(self, batch_size: int) -> dict[str, np.ndarray]:
        batch_size = int(batch_size)
        with self._lock:
            size = self._check_sample(batch_size)
            lo, hi = 1 << self._top, 2 << self._top
            roots_cum = np.cumsum(self._sum[lo:hi])
            total = roots_cum[-1]
            # Stratified: one uniform draw in each of batch_size equal slices of the mass.
            mass = (np.arange(batch_size) + self._rng.random(batch_size)) * (total / batch_size)
            root = np.minimum(np.searchsorted(roots_cum, mass, side="right"), lo - 1)
            mass -= roots_cum.take(root) - self._sum.take(lo + root)
            node = lo + root
            for _ in range(self._depth - self._top):
                node <<= 1
                left = self._sum.take(node)
                go_right = mass >= left
                np.subtract(mass, left, out=mass, where=go_right)
                node += go_right
            # Rounding can only push a draw rightwards, into the empty leaves past the data.
            slots = np.minimum(node - self._leaves, size - 1)
            p = self._sum.take(self._leaves + slots)
            p_min = self._min[lo:hi].min()
            weights = (p / p_min) ** -self._beta
            batch = self._gather(slots)
        batch["weights"] = weights.astype(np.float32)
        return batch

    def update_priorities(self, indexes, priorities) -> int:
        """Set priorities of sampled rows whose slot still holds them; returns how many."""
        indexes = np.asarray(indexes, np.int64).reshape(-1)
        values = (np.abs(np.asarray(priorities, np.float64).reshape(-1)) + self.eps) ** self.alpha
        if len(indexes) != len(values):
            raise ValueError(f"update_priorities: {len(indexes)} indexes but "
                             f"{len(values)} priorities")
        if len(indexes) == 0:
            return 0
        if not np.isfinite(values.sum()):  # one NaN or inf makes the sum non-finite
            raise ValueError("update_priorities: priorities must be finite")
        if indexes.min() < 0:
            raise ValueError("update_priorities: indexes must come from sample() (>= 0)")
        slots = indexes % self.capacity
        with self._lock:
            fresh = self._serial.take(slots) == indexes
            if not fresh.all():
                slots, values = slots[fresh], values[fresh]
                if len(slots) == 0:
                    return 0
            self._max_priority = max(self._max_priority, float(values.max()))
            self._set_leaves(slots, values)
            return len(slots)

    def _after_write(self, slots: np.ndarray, priorities: np.ndarray | None) -> None:
        if priorities is None:
            values = np.full(len(slots), self._max_priority)
        else:
            values = (np.abs(priorities[len(priorities) - len(slots):]) + self.eps) ** self.alpha
            self._max_priority = max(self._max_priority, float(values.max()))
        self._set_leaves(slots, values)

    def _set_leaves(self, slots: np.ndarray, values: np.ndarray) -> None:
        node = slots + self._leaves
        self._sum[node] = values
        self._min[node] = values
        levels = self._depth - self._top
        if len(node) * levels > self._leaves:  # bulk write: rebuilding every level is cheaper
            for level in range(self._depth - 1, self._top - 1, -1):
                lo, hi = 1 << level, 2 << level
                self._sum[lo:hi] = self._sum[2 * lo:2 * hi:2] + self._sum[2 * lo + 1:2 * hi:2]
                np.minimum(self._min[2 * lo:2 * hi:2], self._min[2 * lo + 1:2 * hi:2],
                           out=self._min[lo:hi])
            return
        sum_pairs = self._sum.reshape(-1, 2)  # row i = the two children of node i
        min_pairs = self._min.reshape(-1, 2)
        for _ in range(levels):
            node >>= 1
            children = sum_pairs.take(node, axis=0)
            self._sum[node] = children[:, 0] + children[:, 1]
            children = min_pairs.take(node, axis=0)
            self._min[node] = np.minimum(children[:, 0], children[:, 1])


def make_replay(cfg: LearnerConfig, obs_dim: int, act_dim: int) -> UniformReplay:
    """The replay memory that the LearnerConfig `cfg` asks for (fields in the docstring)."""
    seed = None if cfg.seed < 0 else cfg.seed
    if cfg.prioritized:
        return PrioritizedReplay(cfg.replay_capacity, obs_dim, act_dim, alpha=cfg.per_alpha,
                                 beta0=cfg.per_beta0, eps=cfg.per_eps, seed=seed)
    return UniformReplay(cfg.replay_capacity, obs_dim, act_dim, seed=seed)
