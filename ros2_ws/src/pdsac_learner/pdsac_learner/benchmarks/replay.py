"""Replay throughput benchmark: sample(batch) + update_priorities(batch) rounds per second.

    python -m pdsac_learner.benchmarks.replay [--stored 131072 1000000] [--seconds 2] [--batch 256]

prints JSON: uniform and PER (this package's numpy sum tree) at each stored size, and the same
PER round on cpprb 11's PrioritizedReplayBuffer wrapped with the same serial check, which is
the comparison behind the backend choice written in replay.py. `replay_throughput` is also
what `make bench-learner` (pdsac_learner.benchmarks.learner) reports.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from pdsac_learner.replay import PrioritizedReplay, UniformReplay

OBS_DIM, ACT_DIM = 26, 3
FILL_CHUNK = 65_536


class CpprbPrioritizedReplay:
    """cpprb's PrioritizedReplayBuffer with this package's stale-update guard (serial per slot).

    Only for the comparison: cpprb's own check_for_update forgets overwrites at the next
    sample(), so the same serial array as PrioritizedReplay is kept beside it.
    """

    def __init__(self, capacity: int, obs_dim: int, act_dim: int, alpha=0.6, eps=1e-4):
        from cpprb import PrioritizedReplayBuffer

        self.capacity = capacity
        self.beta = 0.4
        self._buffer = PrioritizedReplayBuffer(capacity, {
            "obs": {"shape": obs_dim, "dtype": np.float32},
            "next_obs": {"shape": obs_dim, "dtype": np.float32},
            "actions": {"shape": act_dim, "dtype": np.float32},
            "rewards": {"dtype": np.float32},
            "n_steps": {"dtype": np.uint8},
            "terminated": {"dtype": np.uint8},
        }, alpha=alpha, eps=eps)
        self._serial = np.full(capacity, -1, np.int64)
        self._added = 0

    def add(self, obs, actions, rewards, next_obs, n_steps, terminated, priorities=None):
        n = len(obs)
        serials = np.arange(self._added, self._added + n, dtype=np.int64)
        self._serial[serials % self.capacity] = serials
        self._added += n
        self._buffer.add(obs=obs, actions=actions, rewards=rewards, next_obs=next_obs,
                         n_steps=n_steps, terminated=terminated)

    def sample(self, batch_size: int) -> dict[str, np.ndarray]:
        batch = self._buffer.sample(batch_size, beta=self.beta)
        batch["indexes"] = self._serial[batch["indexes"]]
        return batch

    def update_priorities(self, indexes, priorities) -> int:
        slots = indexes % self.capacity
        fresh = self._serial[slots] == indexes
        if fresh.any():  # cpprb raises IndexError on empty arrays
            self._buffer.update_priorities(slots[fresh], priorities[fresh])
        return int(fresh.sum())


def make_filled(kind: str, stored: int, obs_dim: int = OBS_DIM, act_dim: int = ACT_DIM,
                seed: int = 0):
    """A replay of `kind` ("uniform", "per" or "cpprb") holding `stored` random transitions."""
    if kind == "uniform":
        replay = UniformReplay(stored, obs_dim, act_dim, seed=seed)
    elif kind == "per":
        replay = PrioritizedReplay(stored, obs_dim, act_dim, seed=seed)
    elif kind == "cpprb":
        replay = CpprbPrioritizedReplay(stored, obs_dim, act_dim)
    else:
        raise ValueError(f"unknown replay kind {kind!r} (uniform, per, cpprb)")
    rng = np.random.default_rng(seed)
    for start in range(0, stored, FILL_CHUNK):
        n = min(FILL_CHUNK, stored - start)
        replay.add(rng.standard_normal((n, obs_dim), np.float32),
                   rng.uniform(-1, 1, (n, act_dim)).astype(np.float32),
                   rng.standard_normal(n, np.float32), rng.standard_normal((n, obs_dim),
                                                                           np.float32),
                   np.ones(n, np.uint8), np.zeros(n, np.uint8),
                   rng.exponential(1.0, n) if kind != "uniform" else None)
    return replay


def _timed_rounds(replay, batch: int, seconds: float, min_rounds: int = 20):
    """(rounds, sample seconds, update seconds) of sample + update_priorities rounds."""
    new_priorities = np.random.default_rng(1).exponential(1.0, batch)
    sample_s = update_s = 0.0
    rounds = 0
    deadline = time.perf_counter() + seconds
    while rounds < min_rounds or time.perf_counter() < deadline:
        t0 = time.perf_counter()
        sampled = replay.sample(batch)
        t1 = time.perf_counter()
        replay.update_priorities(sampled["indexes"], new_priorities)
        t2 = time.perf_counter()
        sample_s += t1 - t0
        update_s += t2 - t1
        rounds += 1
    return rounds, sample_s, update_s


def _summary(kind: str, stored: int, batch: int, rounds: int, sample_s: float,
             update_s: float) -> dict:
    return {"kind": kind, "stored": stored, "batch": batch, "rounds": rounds,
            "rounds_per_s": round(rounds / (sample_s + update_s), 1),
            "sample_us": round(1e6 * sample_s / rounds, 1),
            "update_us": round(1e6 * update_s / rounds, 1)}


def replay_throughput(kind: str, stored: int, batch: int = 256, seconds: float = 2.0,
                      replay=None) -> dict:
    """Rounds/s of sample(batch) + update_priorities(batch) on a memory holding `stored` rows.

    kind: "uniform" or "per" (this package's memories) or "cpprb" (the comparison).
    """
    replay = replay if replay is not None else make_filled(kind, stored)
    return _summary(kind, stored, batch, *_timed_rounds(replay, batch, seconds))


def compare(kinds: list[str], stored: int, batch: int, seconds: float, slices: int = 10):
    """replay_throughput of each kind, measured in interleaved slices so that the load of a
    shared machine hits every kind alike."""
    replays = {kind: make_filled(kind, stored) for kind in kinds}
    totals = {kind: [0, 0.0, 0.0] for kind in kinds}
    for _ in range(slices):
        for kind, replay in replays.items():
            for i, value in enumerate(_timed_rounds(replay, batch, seconds / slices, 5)):
                totals[kind][i] += value
    return [_summary(kind, stored, batch, *totals[kind]) for kind in kinds]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pdsac_learner.benchmarks.replay",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--stored", type=int, nargs="+", default=[131_072, 1_000_000])
    parser.add_argument("--seconds", type=float, default=2.0, help="per kind and size")
    parser.add_argument("--batch", type=int, default=256)
    parser.add_argument("--kinds", nargs="+", default=["uniform", "per", "cpprb"],
                        choices=["uniform", "per", "cpprb"])
    args = parser.parse_args(argv)
    if min(args.stored) < args.batch or args.batch < 1 or args.seconds <= 0:
        print("bench_replay: need --stored >= --batch >= 1 and --seconds > 0", file=sys.stderr)
        return 2
    results = []
    for stored in args.stored:
        results += compare(args.kinds, stored, args.batch, args.seconds)
    by_key = {(r["kind"], r["stored"]): r["rounds_per_s"] for r in results}
    speedup = {str(stored): round(by_key[("per", stored)] / by_key[("cpprb", stored)], 2)
               for stored in args.stored if ("per", stored) in by_key
               and ("cpprb", stored) in by_key}
    print(json.dumps({"replay": results, "per_over_cpprb_speed": speedup}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
