"""`make bench-imitation`: the cost per frame of the GRU student's fit, most of a DAgger
iteration's time, at several batches of flights in one run.

    python -m pdsac_learner.benchmarks.imitation [--frames DIR/frames.npz] [--flights 64]
        [--batches 8 16 32 64] [--rounds 3] [--obs-dim 147] [--seed 0]

Times one pass of imitation_fit.fit_sequences (policy.RecurrentPolicy forward, backward and Adam
step over whole flights, each group padded as its batch is used) at each batch of
flights, from a fresh student each time. The flights: the first --flights of a DAgger run's
frames.npz (--frames: its lengths, observations and labels), or synthetic ones (lengths uniform
in 100..300 frames, around the 184 of a teacher's flight; random observations of --obs-dim
values, 147 with the scan grid: the cost does not depend on them). Rounds alternate the
batches, so they see the same machine load, and the best round counts. One torch thread (as
imitation runs). Prints JSON: per batch, frames fitted per CPU-second of this process (which
time-sharing with other processes does not dilute) and per wall second, optimiser steps per
pass, and `speedup_vs_8` (the default batch, imitation_fit.SEQUENCES) from this run's rates;
`aggregate_mb`, the flights' arrays, and `fit_peak_extra_mb`, how far the process's peak
resident memory rose over the fits above what it held before them (each batch is padded as it
is used, so this is about one batch's tensors and the GRU's graph, whatever the aggregate).
A DAgger iteration's fit takes about epochs x 2 (mirror images) x aggregate frames /
frames_per_cpu_s seconds of one core.
"""

from __future__ import annotations

import argparse
import json
import resource
import sys
import time

import numpy as np
import torch

from pdsac_learner.imitation_fit import SEQUENCES, fit_batches, fit_sequences
from pdsac_learner.policy import RecurrentPolicy

ACT_DIM = 3


class BenchError(ValueError):
    """Bad arguments, in one line."""


def flights(frames_file: str | None, n: int, obs_dim: int, seed: int) -> tuple:
    """(observations float32[N, obs], labels float32[N, 3], lengths int64[n]) of n flights."""
    if n < 1:
        raise BenchError(f"--flights must be >= 1, got {n}")
    if frames_file is None:
        rng = np.random.default_rng(seed)
        lengths = rng.integers(100, 301, size=n).astype(np.int64)
        total = int(lengths.sum())
        return (rng.standard_normal((total, obs_dim)).astype(np.float32),
                rng.uniform(-1, 1, (total, ACT_DIM)).astype(np.float32), lengths)
    try:
        with np.load(frames_file) as data:
            lengths = data["lengths"][:n].astype(np.int64)
            total = int(lengths.sum())
            return data["observations"][:total], data["labels"][:total], lengths
    except (OSError, KeyError, ValueError) as err:
        raise BenchError(f"{frames_file}: not a DAgger run's frames.npz with flight lengths "
                         f"({type(err).__name__})") from None


def bench(observations: np.ndarray, labels: np.ndarray, lengths: np.ndarray, batches,
          rounds: int, seed: int = 0) -> dict:
    """{batch: {frames_per_cpu_s, frames_per_wall_s, steps_per_pass, speedup_vs_8}}."""
    frames = int(lengths.sum())
    best = {b: (0.0, 0.0) for b in batches}
    for _ in range(rounds):
        for b in batches:
            torch.manual_seed(seed)
            policy = RecurrentPolicy(observations.shape[1], labels.shape[1])
            generator = torch.Generator().manual_seed(seed)
            wall, cpu = time.perf_counter(), time.process_time()
            fit_sequences(policy, observations, labels, lengths, 1, generator, sequences=b)
            wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
            best[b] = (max(best[b][0], frames / max(cpu, 1e-9)),
                       max(best[b][1], frames / max(wall, 1e-9)))
    base = best[SEQUENCES][0] if SEQUENCES in best else None
    return {str(b): {"frames_per_cpu_s": round(cpu_rate, 1),
                     "frames_per_wall_s": round(wall_rate, 1),
                     "steps_per_pass": fit_batches(lengths, frames, "gru", b),
                     "speedup_vs_8": round(cpu_rate / base, 3) if base else None}
            for b, (cpu_rate, wall_rate) in best.items()}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m pdsac_learner.benchmarks.imitation",
                                description=__doc__.splitlines()[0])
    p.add_argument("--frames", default=None, help="a DAgger run's frames.npz (default: "
                   "synthetic flights)")
    p.add_argument("--flights", type=int, default=64, help="flights fitted per pass")
    p.add_argument("--batches", type=int, nargs="+", default=[8, 16, 32, 64],
                   help="flights per batch to time")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--obs-dim", type=int, default=147, help="synthetic observations' size")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    try:
        if min(args.batches) < 1 or args.rounds < 1 or args.obs_dim < 1:
            raise BenchError("--batches, --rounds and --obs-dim must be >= 1")
        observations, labels, lengths = flights(args.frames, args.flights, args.obs_dim,
                                                args.seed)
        torch.set_num_threads(1)
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB on Linux
        result = {"threads": 1, "flights": len(lengths), "frames": int(lengths.sum()),
                  "obs_dim": int(observations.shape[1]),
                  "source": args.frames or "synthetic",
                  "batches": bench(observations, labels, lengths, list(dict.fromkeys(
                      args.batches)), args.rounds, args.seed),
                  "aggregate_mb": round((observations.nbytes + labels.nbytes) / 2**20, 1),
                  "fit_peak_extra_mb": round((resource.getrusage(resource.RUSAGE_SELF)
                                              .ru_maxrss - before) / 1024, 1)}
    except BenchError as err:
        print(f"bench-imitation: {err}", file=sys.stderr)
        return 2
    print(json.dumps(result, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
