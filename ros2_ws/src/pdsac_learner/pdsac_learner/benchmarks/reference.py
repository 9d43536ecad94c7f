"""Reference learner updates for `make bench-learner` (pdsac_learner.benchmarks.learner), not used in training.

API:
    random_batch(batch, seed=0) -> dict        a replay-like batch of random 26-dim transitions
    BareSAC(cfg).update(batch)                 SAC / categorical DSAC written inline, CleanRL
                                               style (two nn.Sequential critics, default Adam)
    LegacyAgent(cfg, obs_dim, act_dim)         the project's Agent as it was before issue 23:
                                               foreach Adam and the pairwise O(N M) quantile
                                               Huber loss (the "today" of the speed-up ratios)
"""

from __future__ import annotations

import copy
import math

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from pdsac_learner import distributional as dist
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

    def __init__(self, cfg) -> None:  # a config.LearnerConfig
        def mlp(in_dim: int, out_dim: int) -> nn.Sequential:
            layers, width = [], in_dim
            for h in cfg.critic_hidden:
                layers += [nn.Linear(width, h), nn.ReLU()]
                width = h
            return nn.Sequential(*layers, nn.Linear(width, out_dim))

        self.categorical = cfg.critic == "categorical"
        out = cfg.n_atoms if self.categorical else 1
        self.actor = mlp(OBS_DIM, 2 * ACT_DIM)
        self.q1, self.q2 = mlp(OBS_DIM + ACT_DIM, out), mlp(OBS_DIM + ACT_DIM, out)
        self.q1_target, self.q2_target = copy.deepcopy(self.q1), copy.deepcopy(self.q2)
        self.log_alpha = torch.zeros((), requires_grad=True)
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=cfg.actor_lr)
        self.q_opt = torch.optim.Adam([*self.q1.parameters(), *self.q2.parameters()],
                                      lr=cfg.critic_lr)
        self.alpha_opt = torch.optim.Adam([self.log_alpha], lr=cfg.alpha_lr)
        self.gamma, self.tau, self.target_entropy = cfg.gamma, cfg.tau, -float(ACT_DIM)
        self.v_min, self.v_max, self.n_atoms = cfg.v_min, cfg.v_max, cfg.n_atoms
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



class LegacyAgent(Agent):
    """Agent with the pre-issue-23 optimizers (foreach Adam) and pairwise quantile loss."""

    def __init__(self, cfg, obs_dim: int, act_dim: int) -> None:
        super().__init__(cfg, obs_dim, act_dim)
        self.actor_opt = torch.optim.Adam(self.policy.parameters(), lr=cfg.actor_lr,
                                          foreach=True)
        self.critic_opt = torch.optim.Adam(self.critic.parameters(), lr=cfg.critic_lr,
                                           foreach=True)
        self.alpha_opt = torch.optim.Adam([self.log_alpha], lr=cfg.alpha_lr, foreach=True)

    def _critic_losses(self, out, target):
        if self.kind != "quantile":
            return super()._critic_losses(out, target)
        loss = dist.quantile_huber_loss_pairwise(out, target, self.taus, self.cfg.huber_kappa)
        return loss.sum(0), loss.detach().mean(0)
