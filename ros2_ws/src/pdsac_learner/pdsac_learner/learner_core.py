"""The learner node's ROS-free core: what decides whether experience may reach the replay
(BatchValidator: dimensions, finite numbers, the task's observation and n-step reward bounds,
known actors), the checkpoint files of a run (CheckpointStore), and small bookkeeping helpers.
pdsac_learner.learner_node is the ROS shell around it.

    reward_bounds(task_cfg, sim_cfg, n_step, gamma) -> (low[k], high[k])
    BatchValidator(obs_dim, act_dim, n_step, bounds, explorer_ids, ...)(msg) -> dict of arrays,
        InvalidBatch (one line) for a batch that must not reach the replay
    CheckpointStore(run_dir, keep): paths(), latest(), path_for(updates), prune()
    write_json_atomic(path, data), success_summary(returns, successes)
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np

from pdsac_learner.atomic import write_text_atomic

CHECKPOINT_RE = re.compile(r"^ckpt_(\d{9})\.pt$")


class InvalidBatch(ValueError):
    """A TransitionBatch that must not reach the replay (the message says why)."""


def reward_bounds(task_cfg, sim_cfg, n_step: int, gamma: float) -> tuple[np.ndarray, np.ndarray]:
    """Lowest and highest possible n-step discounted reward sums, indexed by k = 1..n_step.

    A k-step window holds at most one terminal event (arrival or collision, discounted by
    gamma^j <= 1), and every step pays step_reward plus shaping of at most `shaping` per m of
    progress (the drone moves at most control_period times its top speed per step), less a
    clearance penalty of at most clearance_penalty * clearance_margin (a range of 0)."""
    top_speed = math.hypot(sim_cfg.max_linear, sim_cfg.max_vertical)
    shaping = abs(task_cfg.shaping) * top_speed * sim_cfg.control_period
    clearance = task_cfg.clearance_penalty * task_cfg.clearance_margin
    events = (task_cfg.arrival_reward, task_cfg.collision_reward, 0.0)
    per_step_low = min(task_cfg.step_reward, 0.0) - shaping - clearance
    per_step_high = max(task_cfg.step_reward, 0.0) + shaping
    discount_sum = np.concatenate([[0.0], np.cumsum(gamma ** np.arange(n_step))])  # [k]
    lows = min(events) + per_step_low * discount_sum
    highs = max(events) + per_step_high * discount_sum
    slack = 1e-4 * max(1.0, -lows.min(), highs.max())  # float32 rounding of the actor's sums
    return lows - slack, highs + slack


class BatchValidator:
    """Turns a TransitionBatch into replay rows, or raises InvalidBatch (no per-element loops)."""

    def __init__(self, obs_dim: int, act_dim: int, n_step: int, bounds, explorer_ids,
                 max_rows: int, obs_bounds=None) -> None:
        self.obs_dim, self.act_dim, self.n_step = obs_dim, act_dim, n_step
        self.low, self.high = bounds
        # NavTask.observation_bounds(): what the actors' task can produce (float32 rounding
        # of the normalisation and of pi kept as slack).
        self.obs_low = self.obs_high = None
        if obs_bounds is not None:
            low, high = (np.asarray(b, np.float32) for b in obs_bounds)
            if low.shape != (obs_dim,) or high.shape != (obs_dim,):
                raise ValueError(f"observation bounds of shape {low.shape}, expected ({obs_dim},)")
            slack = 1e-5 * np.maximum(1.0, np.maximum(np.abs(low), np.abs(high)))
            self.obs_low, self.obs_high = low - slack, high + slack
        self.explorer_ids = frozenset(explorer_ids)
        self.max_rows = max_rows

    def __call__(self, msg) -> dict[str, np.ndarray]:
        n, d, a = int(msg.batch_size), int(msg.obs_dim), int(msg.act_dim)
        if msg.actor_id not in self.explorer_ids:
            raise InvalidBatch(f"unknown exploring actor id {msg.actor_id}")
        if (d, a) != (self.obs_dim, self.act_dim):
            raise InvalidBatch(f"dims {d}/{a}, expected obs_dim {self.obs_dim}, "
                               f"act_dim {self.act_dim}")
        if not 1 <= n <= self.max_rows:
            raise InvalidBatch(f"batch_size {n} not in 1..{self.max_rows}")
        expected = {"obs": n * d, "next_obs": n * d, "actions": n * a, "rewards": n,
                    "n_steps": n, "terminated": n}
        for name, size in expected.items():
            if len(getattr(msg, name)) != size:
                raise InvalidBatch(f"{name} has {len(getattr(msg, name))} values, expected {size}")
        if len(msg.priorities) not in (0, n):
            raise InvalidBatch(f"priorities has {len(msg.priorities)} values, expected 0 or {n}")
        rows = {
            "obs": np.frombuffer(msg.obs, np.float32).reshape(n, d),
            "next_obs": np.frombuffer(msg.next_obs, np.float32).reshape(n, d),
            "actions": np.frombuffer(msg.actions, np.float32).reshape(n, a),
            "rewards": np.frombuffer(msg.rewards, np.float32),
            "n_steps": np.frombuffer(msg.n_steps, np.uint8),
            "terminated": np.frombuffer(msg.terminated, np.uint8),
        }
        for name in ("obs", "next_obs", "actions", "rewards"):
            if not np.isfinite(rows[name]).all():
                raise InvalidBatch(f"{name} has NaN or inf")
        if np.abs(rows["actions"]).max() > 1.0 + 1e-6:
            raise InvalidBatch("actions outside [-1, 1]")
        if self.obs_low is not None:
            for name in ("obs", "next_obs"):
                out = (rows[name] < self.obs_low) | (rows[name] > self.obs_high)
                if out.any():
                    column = int(np.flatnonzero(out.any(axis=0))[0])
                    raise InvalidBatch(f"{name} outside the task's observation bounds "
                                       f"(column {column}: {float(rows[name][:, column].min()):.4g}"
                                       f"..{float(rows[name][:, column].max()):.4g}, allowed "
                                       f"{float(self.obs_low[column]):.4g}.."
                                       f"{float(self.obs_high[column]):.4g})")
        k = rows["n_steps"]
        if k.min() < 1 or k.max() > self.n_step:
            raise InvalidBatch(f"n_steps outside 1..{self.n_step}")
        if rows["terminated"].max() > 1:
            raise InvalidBatch("terminated not 0/1")
        r = rows["rewards"]
        if ((r < self.low[k]) | (r > self.high[k])).any():
            raise InvalidBatch("rewards outside the task's n-step bounds")
        if len(msg.priorities):
            priorities = np.frombuffer(msg.priorities, np.float32)
            if not (np.isfinite(priorities).all() and priorities.min() >= 0):
                raise InvalidBatch("priorities not finite and >= 0")
            rows["priorities"] = priorities
        return rows


class CheckpointStore:
    """run_dir/checkpoints/ckpt_<updates>.pt files; the newest `keep` survive."""

    def __init__(self, run_dir: Path, keep: int) -> None:
        self.dir = run_dir / "checkpoints"
        self.keep = max(1, keep)

    def paths(self) -> list[Path]:
        if not self.dir.is_dir():
            return []
        found = [(int(m.group(1)), p) for p in self.dir.iterdir()
                 if (m := CHECKPOINT_RE.match(p.name))]
        return [p for _, p in sorted(found)]

    def latest(self) -> Path | None:
        paths = self.paths()
        return paths[-1] if paths else None

    def path_for(self, updates: int) -> Path:
        self.dir.mkdir(parents=True, exist_ok=True)
        return self.dir / f"ckpt_{updates:09d}.pt"

    def prune(self) -> None:
        for old in self.paths()[:-self.keep]:
            old.unlink(missing_ok=True)


def write_json_atomic(path: Path, data: dict) -> None:
    write_text_atomic(path, json.dumps(data, indent=2) + "\n")


def success_summary(returns: list[float], successes: list[bool]) -> dict:
    n = len(returns)
    return {
        "episodes": n,
        "success_rate": 100.0 * sum(successes) / n if n else float("nan"),
        "return_mean": float(np.mean(returns)) if n else float("nan"),
        "return_std": float(np.std(returns)) if n else float("nan"),
    }


