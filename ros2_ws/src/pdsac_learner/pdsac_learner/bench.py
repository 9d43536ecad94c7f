"""`make bench-learner`: learner update rates, a bare PyTorch reference, replay costs. JSON.

    python -m pdsac_learner.bench [--seconds 1.5] [--rounds 3] [--threads 1 2] [--batch 256]

For each torch thread count: updates/s of the project's Agent.update at the configured batch
(default config: 3 x 256 networks, 26-dim observations, 3-dim actions) for the mlp (SAC),
categorical (DSAC) and quantile critics, next to the same SAC and categorical update written
as a bare PyTorch loop right here (two nn.Sequential critics, default Adam, CleanRL style);
`project_slowdown` = bare rate / project rate (goal <= 1.15; below 1 the project is faster).
Rounds alternate project and bare runs and the best round
counts, which is the fairest figure on a shared machine. Then the replay sample +
priority-update rate (pdsac_learner.bench_replay) for uniform and PER at 128k stored, and the
PER round as a fraction of one categorical update (goal < 10 %). `fastest_threads` is the
thread count with the best categorical rate: the learner's torch_threads default.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from pdsac_learner.bench_replay import replay_throughput
from pdsac_learner.config import load_config
from pdsac_learner.sac import Agent

OBS_DIM, ACT_DIM = 26, 3


def random_batch(batch: int, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {
        "obs": rng.standard_normal((batch, OBS_DIM)).astype(np.float32),
        "actions": rng.uniform(-1, 1, (batch, ACT_DIM)).astype(np.float32),
        "rewards": rng.standard_normal(batch).astype(np.float32),
        "next_obs": rng.standard_normal((batch, OBS_DIM)).astype(np.float32),
        "n_steps": np.ones(batch, np.uint8),
        "terminated": (rng.random(batch) < 0.05).astype(np.uint8),
        "weights": rng.uniform(0.5, 1.0, batch).astype(np.float32),
    }


class BareSAC:
    """The reference: SAC / categorical DSAC as one would write it inline, no project code."""

    def __init__(self, cfg: dict) -> None:
        def mlp(in_dim: int, out_dim: int) -> nn.Sequential:
            layers, width = [], in_dim
            for h in cfg["critic_hidden"]:
                layers += [nn.Linear(width, h), nn.ReLU()]
                width = h
            return nn.Sequential(*layers, nn.Linear(width, out_dim))

        self.categorical = cfg["critic"] == "categorical"
        out = cfg["n_atoms"] if self.categorical else 1
        self.actor = mlp(OBS_DIM, 2 * ACT_DIM)
        self.q1, self.q2 = mlp(OBS_DIM + ACT_DIM, out), mlp(OBS_DIM + ACT_DIM, out)
        self.q1_target, self.q2_target = copy.deepcopy(self.q1), copy.deepcopy(self.q2)
        self.log_alpha = torch.zeros((), requires_grad=True)
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=cfg["actor_lr"])
        self.q_opt = torch.optim.Adam([*self.q1.parameters(), *self.q2.parameters()],
                                      lr=cfg["critic_lr"])
        self.alpha_opt = torch.optim.Adam([self.log_alpha], lr=cfg["alpha_lr"])
        self.gamma, self.tau, self.target_entropy = cfg["gamma"], cfg["tau"], -float(ACT_DIM)
        self.v_min, self.v_max, self.n_atoms = cfg["v_min"], cfg["v_max"], cfg["n_atoms"]
        self.z = torch.linspace(self.v_min, self.v_max, self.n_atoms)

    def sample(self, obs):
        mean, log_std = self.actor(obs).chunk(2, -1)
        std = log_std.clamp(-5, 2).exp()
        u = mean + std * torch.randn_like(mean)
        log_prob = torch.distributions.Normal(mean, std).log_prob(u).sum(-1)
        log_prob = log_prob - (2 * (math.log(2) - u - F.softplus(-2 * u))).sum(-1)
        return torch.tanh(u), log_prob

    def value(self, out):
        return (F.softmax(out, -1) * self.z).sum(-1) if self.categorical else out.squeeze(-1)

    def update(self, b: dict) -> None:
        obs, act = torch.as_tensor(b["obs"]), torch.as_tensor(b["actions"])
        next_obs, r = torch.as_tensor(b["next_obs"]), torch.as_tensor(b["rewards"])
        w = torch.as_tensor(b["weights"])
        d = self.gamma ** torch.as_tensor(b["n_steps"]).float() * (
            1 - torch.as_tensor(b["terminated"]).float())
        alpha = self.log_alpha.exp().detach()
        with torch.no_grad():
            next_act, next_logp = self.sample(next_obs)
            x = torch.cat([next_obs, next_act], -1)
            t1, t2 = self.q1_target(x), self.q2_target(x)
            if self.categorical:
                p1, p2 = F.softmax(t1, -1), F.softmax(t2, -1)
                p = torch.where(((p1 * self.z).sum(-1) <= (p2 * self.z).sum(-1))[:, None], p1, p2)
                tz = (r[:, None] + d[:, None] * (self.z - alpha * next_logp[:, None]))
                bpos = (tz.clamp(self.v_min, self.v_max) - self.v_min) / (
                    (self.v_max - self.v_min) / (self.n_atoms - 1))
                lo, hi = bpos.floor(), bpos.ceil()
                y = torch.zeros_like(p)
                y.scatter_add_(1, lo.long(), p * (hi - bpos + (lo == hi).float()))
                y.scatter_add_(1, hi.long(), p * (bpos - lo))
            else:
                y = r + d * (torch.min(t1, t2).squeeze(-1) - alpha * next_logp)
        x = torch.cat([obs, act], -1)
        if self.categorical:
            loss = sum((-(y * F.log_softmax(q(x), -1)).sum(-1) * w).mean() for q in (self.q1, self.q2))
        else:
            loss = sum(((q(x).squeeze(-1) - y) ** 2 * w).mean() for q in (self.q1, self.q2))
        self.q_opt.zero_grad()
        loss.backward()
        self.q_opt.step()

        new_act, logp = self.sample(obs)
        x = torch.cat([obs, new_act], -1)
        q_pi = torch.min(self.value(self.q1(x)), self.value(self.q2(x)))
        actor_loss = (alpha * logp - q_pi).mean()
        self.actor_opt.zero_grad()
        actor_loss.backward()
        self.actor_opt.step()

        alpha_loss = -(self.log_alpha * (logp.detach() + self.target_entropy)).mean()
        self.alpha_opt.zero_grad()
        alpha_loss.backward()
        self.alpha_opt.step()
        with torch.no_grad():
            for net, target in ((self.q1, self.q1_target), (self.q2, self.q2_target)):
                for p, tp in zip(net.parameters(), target.parameters(), strict=True):
                    tp.mul_(1 - self.tau).add_(self.tau * p)


def updates_per_second(update, batch: dict, seconds: float) -> float:
    for _ in range(3):
        update(batch)
    n, start = 0, time.perf_counter()
    while n < 5 or time.perf_counter() - start < seconds:
        update(batch)
        n += 1
    return n / (time.perf_counter() - start)


def bench_threads(threads: int, batch_size: int, seconds: float, rounds: int) -> dict:
    torch.set_num_threads(threads)
    batch = random_batch(batch_size)
    result: dict = {"threads": threads}
    for critic in ("mlp", "categorical", "quantile"):
        torch.manual_seed(0)
        cfg = load_config("pdsac", overrides={"critic": critic, "batch_size": batch_size})
        agent = Agent(cfg, OBS_DIM, ACT_DIM)
        bare = BareSAC(cfg) if critic != "quantile" else None
        best_project = best_bare = 0.0
        for _ in range(rounds):  # alternate, so both see the same machine load
            best_project = max(best_project, updates_per_second(agent.update, batch, seconds))
            if bare is not None:
                best_bare = max(best_bare, updates_per_second(bare.update, batch, seconds))
        entry = {"project_updates_per_s": round(best_project, 1)}
        if bare is not None:
            entry["bare_updates_per_s"] = round(best_bare, 1)
            entry["project_slowdown"] = round(best_bare / best_project, 3)
        result[critic] = entry
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pdsac_learner.bench",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.5, help="per measurement")
    parser.add_argument("--rounds", type=int, default=3, help="alternating rounds, best counts")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--batch", type=int, default=256)
    parser.add_argument("--replay-stored", type=int, default=131_072)
    args = parser.parse_args(argv)
    if args.seconds <= 0 or args.rounds < 1 or args.batch < 1 or min(args.threads) < 1:
        print("bench: need --seconds > 0, --rounds >= 1, --batch >= 1, --threads >= 1",
              file=sys.stderr)
        return 2
    if args.replay_stored < args.batch:
        print("bench: need --replay-stored >= --batch", file=sys.stderr)
        return 2

    started = time.perf_counter()
    updates = [bench_threads(t, args.batch, args.seconds, args.rounds) for t in args.threads]
    fastest = max(updates, key=lambda r: r["categorical"]["project_updates_per_s"])
    torch.set_num_threads(fastest["threads"])
    replay = {kind: replay_throughput(kind, args.replay_stored, args.batch, args.seconds * 2)
              for kind in ("uniform", "per")}
    update_us = 1e6 / fastest["categorical"]["project_updates_per_s"]
    per_us = 1e6 / replay["per"]["rounds_per_s"]
    report = {
        "batch": args.batch, "obs_dim": OBS_DIM, "act_dim": ACT_DIM,
        "hidden": load_config("pdsac")["critic_hidden"], "torch": torch.__version__,
        "updates": updates,
        "fastest_threads": fastest["threads"],
        "replay": replay,
        "per_round_us": round(per_us, 1),
        "categorical_update_us": round(update_us, 1),
        "per_fraction_of_update": round(per_us / update_us, 4),
        "goals": {"project_slowdown_max": 1.15, "per_fraction_max": 0.10},
        "wall_s": round(time.perf_counter() - started, 1),
    }
    print(json.dumps(report, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
