"""`make bench-learner`: every learner update variant in one run, against this CPU's GEMM peak.

    python -m pdsac_learner.benchmarks.learner [--seconds 1.0] [--rounds 3] [--threads 1] [--batch 256]
        [--critics categorical quantile] [--variants legacy fp32-eager fp32-compile ...]

Prints JSON. For the categorical and quantile critics (default config: 3 x 256 networks,
26-dim observations, 3-dim actions, batch 256) it measures updates/s of Agent.update in the
variants fp32-eager (the default config), fp32-compile, bf16-eager, bf16-compile (config keys
precision / compile), and `legacy`: the update as it was before issue 23 (foreach Adam, the
pairwise quantile loss; benchmarks.reference.LegacyAgent), so `speedup_vs_legacy` is the speed-up over
"today" and `speedup_vs_fp32_eager` that of each option, both measured in this run. Rounds
alternate the variants, so they see the same machine load, and the best round counts. Rates
are per CPU-second of this (one-thread) process, `updates_per_s`, which time-sharing with other
processes does not dilute (the wall-clock rate is beside it as `updates_per_wall_s`); the
GEMM peak is measured the same way.

`flops_per_update`: the matrix-product FLOPs of one update (critic, actor and target passes,
forward and backward), counted by torch.utils.flop_counter.FlopCounterMode; `gemm_peak`: the
GFLOP/s of a 256 x 256 weight times a batch-256 activation, looped, in fp32 and bf16;
`fraction_of_peak` = flops_per_update x updates/s / the peak of the variant's precision.
`first_update_s` includes torch.compile's compilation for the compile variants. On a CPU
without AMX / AVX-512-bf16 (`native_bf16` false) bf16 is emulated and very slow, so its
variants are timed over a few updates only (at least --min-updates after one warm-up).
Then `bare`: the same categorical update written as a bare PyTorch loop (benchmarks.reference.BareSAC);
`project_slowdown` = bare rate / fp32-eager rate (goal <= 1.15), and the replay sample +
priority-update rate (pdsac_learner.benchmarks.replay) for uniform and PER at 128k stored, the PER
round as a fraction of one categorical fp32-eager update (goal < 10 %). One torch thread by
default: the machine is shared, and the learner runs with torch_threads 1.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import torch
import torch.nn.functional as F
from torch.utils.flop_counter import FlopCounterMode

from pdsac_learner import accel
from pdsac_learner.benchmarks.reference import ACT_DIM, OBS_DIM, BareSAC, LegacyAgent, random_batch
from pdsac_learner.benchmarks.replay import replay_throughput
from pdsac_learner.config import load_config
from pdsac_learner.sac import Agent

VARIANTS = ("legacy", "fp32-eager", "fp32-compile", "bf16-eager", "bf16-compile")
CRITICS = ("categorical", "quantile")


def gemm_peak(dtype: torch.dtype, seconds: float, size: int = 256, batch: int = 256) -> float:
    """GFLOP/s of a batch-`batch` activation times a size x size weight in `dtype`, looped for
    about `seconds` each as x @ w and as F.linear (x @ w^T, another kernel path): the best."""
    g = torch.Generator().manual_seed(0)
    x = torch.randn(batch, size, generator=g).to(dtype)
    w = torch.randn(size, size, generator=g).to(dtype)
    best = 0.0
    for product in (lambda: torch.mm(x, w), lambda: F.linear(x, w)):
        product()
        n, start, cpu = 0, time.perf_counter(), time.process_time()
        while n < 3 or time.perf_counter() - start < seconds:
            product()
            n += 1
        best = max(best, 2.0 * batch * size * size * n / (time.process_time() - cpu) / 1e9)
    return best


def make_agent(critic: str, variant: str, batch_size: int):
    torch.manual_seed(0)
    overrides = {"critic": critic, "batch_size": batch_size}
    if variant == "legacy":
        return LegacyAgent(load_config("pdsac", overrides=overrides), OBS_DIM, ACT_DIM)
    precision, mode = variant.split("-")
    overrides.update(precision=precision, compile=mode == "compile")
    return Agent(load_config("pdsac", overrides=overrides), OBS_DIM, ACT_DIM)


def flops_per_update(agent, batch: dict) -> int:
    with FlopCounterMode(display=False) as counter:
        agent.update(batch)
    return int(counter.get_total_flops())


def updates_per_second(update, batch: dict, seconds: float, min_updates: int = 5):
    """(updates per wall second, updates per CPU second of this process) after a warm-up."""
    update(batch)
    n, start, cpu = 0, time.perf_counter(), time.process_time()
    while n < min_updates or time.perf_counter() - start < seconds:
        update(batch)
        n += 1
    return n / (time.perf_counter() - start), n / max(time.process_time() - cpu, 1e-9)


def bench_critic(critic: str, variants, batch: dict, seconds: float, rounds: int,
                 min_slow: int, peak: dict) -> dict:
    agents, result = {}, {}
    for variant in variants:
        agents[variant] = make_agent(critic, variant, len(batch["rewards"]))
        start = time.perf_counter()
        agents[variant].update(batch)  # compiles, where it does
        result[variant] = {"first_update_s": round(time.perf_counter() - start, 3)}
        agent = agents[variant]
        if getattr(agent, "compiler", None) is not None and agent.compiler.failed:
            result[variant]["compile_failed"] = agent.compiler.failed
    flops = flops_per_update(make_agent(critic, "fp32-eager", len(batch["rewards"])), batch)
    best, wall = dict.fromkeys(variants, 0.0), dict.fromkeys(variants, 0.0)
    slow = {v for v in variants if v.startswith("bf16") and not peak["native_bf16"]}
    for _ in range(rounds):
        for variant in variants:
            rates = updates_per_second(agents[variant].update, batch, seconds,
                                       min_slow if variant in slow else 5)
            wall[variant] = max(wall[variant], rates[0])
            best[variant] = max(best[variant], rates[1])
    for variant in variants:
        precision = "fp32" if variant == "legacy" else variant.split("-")[0]
        entry = result[variant]
        entry["updates_per_s"] = round(best[variant], 2)
        entry["updates_per_wall_s"] = round(wall[variant], 2)
        entry["gflop_per_s"] = round(flops * best[variant] / 1e9, 2)
        entry["fraction_of_peak"] = round(flops * best[variant] / 1e9 / peak[precision], 3)
        for base in ("legacy", "fp32-eager"):
            if base in best and variant != base:
                entry[f"speedup_vs_{base.replace('-', '_')}"] = round(best[variant] / best[base], 3)
    return {"flops_per_update": flops, "variants": result}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pdsac_learner.benchmarks.learner",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0, help="per measurement")
    parser.add_argument("--rounds", type=int, default=3, help="alternating rounds, best counts")
    parser.add_argument("--threads", type=int, default=1, help="torch threads")
    parser.add_argument("--batch", type=int, default=256)
    parser.add_argument("--critics", nargs="+", default=list(CRITICS), choices=CRITICS)
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=VARIANTS)
    parser.add_argument("--min-updates", type=int, default=2,
                        help="updates per measurement of an emulated (slow) bf16 variant")
    parser.add_argument("--replay-stored", type=int, default=131_072)
    parser.add_argument("--no-bare", action="store_true", help="skip the bare PyTorch loop")
    parser.add_argument("--no-replay", action="store_true", help="skip the replay rounds")
    args = parser.parse_args(argv)
    if args.seconds <= 0 or args.rounds < 1 or args.batch < 1 or args.threads < 1 \
            or args.min_updates < 1:
        print("bench: need --seconds > 0, --rounds >= 1, --batch >= 1, --threads >= 1, "
              "--min-updates >= 1", file=sys.stderr)
        return 2
    if args.replay_stored < args.batch:
        print("bench: need --replay-stored >= --batch", file=sys.stderr)
        return 2

    started = time.perf_counter()
    torch.set_num_threads(args.threads)
    batch = random_batch(args.batch)
    peak_s = min(0.5, args.seconds)
    peak = {"fp32": gemm_peak(torch.float32, peak_s), "bf16": gemm_peak(torch.bfloat16, peak_s),
            "native_bf16": accel.native_bf16()}
    report: dict = {
        "batch": args.batch, "obs_dim": OBS_DIM, "act_dim": ACT_DIM, "threads": args.threads,
        "hidden": load_config("pdsac").critic_hidden, "torch": torch.__version__,
        "cpu_capability": torch.backends.cpu.get_cpu_capability(),
        "native_bf16": peak["native_bf16"], "auto_precision": accel.resolve_precision("auto"),
        "gemm_peak_gflop_per_s": {"fp32": round(peak["fp32"], 2), "bf16": round(peak["bf16"], 2),
                                  "shape": "[256, 256] @ [256, 256] (batch x in, in x out), best of mm and linear"},
    }
    for critic in args.critics:
        report[critic] = bench_critic(critic, args.variants, batch, args.seconds, args.rounds,
                                      args.min_updates, peak)
    base = report.get("categorical", {}).get("variants", {}).get("fp32-eager")
    if base and not args.no_bare:
        bare = BareSAC(load_config("pdsac", overrides={"batch_size": args.batch}))
        rate = max(updates_per_second(bare.update, batch, args.seconds)[1]
                   for _ in range(args.rounds))
        report["bare_categorical"] = {"updates_per_s": round(rate, 2),
                                      "project_slowdown": round(rate / base["updates_per_s"], 3)}
    if base and not args.no_replay:
        replay = {kind: replay_throughput(kind, args.replay_stored, args.batch, args.seconds)
                  for kind in ("uniform", "per")}
        per_us = 1e6 / replay["per"]["rounds_per_s"]
        report["replay"] = replay
        report["per_round_us"] = round(per_us, 1)
        report["per_fraction_of_update"] = round(per_us * base["updates_per_s"] / 1e6, 4)
    report["goals"] = {"default_speedup_vs_legacy_min": 1.5, "project_slowdown_max": 1.15,
                       "per_fraction_max": 0.10}
    report["wall_s"] = round(time.perf_counter() - started, 1)
    print(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
