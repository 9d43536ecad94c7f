"""Soft actor-critic with a plain, categorical or quantile twin critic (cfg.critic).

API:
    agent = Agent(cfg, obs_dim, act_dim, mirror=None, log=None)   cfg: config.LearnerConfig;
                                                  log(line): where a compile failure is told
    metrics, priorities = agent.update(batch)     one critic, actor and temperature step + Polyak
    agent.act(obs, deterministic=False) -> np     actions in [-1, 1]
    agent.policy (GaussianPolicy), agent.critic, agent.critic_target, agent.updates
    agent.bootstrap_target(batch) -> the critic's target for a batch (for tests, diagnostics)
    agent.architecture() -> dict; agent.state_dict() / agent.load_state_dict(state)
    ReplayRatio(updates_per_transition, min_replay).owed(updates_done, transitions_inserted)
    updates_per_transition(cfg, n_explorers) -> the learner's ratio (replay_ratio, or paced)

`batch` is the dict of numpy arrays that replay.sample returns: obs, actions, rewards (the
n-step discounted sum), next_obs, n_steps (k), terminated, and optionally weights (importance
weights; all ones when absent). The bootstrap factor is d = gamma^k * (1 - terminated): a
time-limit truncation is not a termination, so it bootstraps.

Mirror augmentation (cfg.mirror_augment = p > 0, with `mirror` = hydrone_sim's
NavTask.mirror(): obs_index, obs_sign, act_sign): each sample of a batch is replaced by its
left-right mirror image with probability p before the update (obs and next_obs permuted and
signed, actions signed; rewards and discounts unchanged). A mapless policy cannot tell a world
from its mirror, so this is valid experience; it doubles the data and teaches the policy the
same skill turning either way. Priorities are those of the samples as used.

`metrics` (floats, one tensor-to-list sync per update): critic_loss, actor_loss, alpha_loss,
alpha, entropy (-mean log pi), q_mean (the policy's min-twin Q), priority_mean.
`priorities` (float32 [B]): the per-sample critic loss for PER, before importance weighting:
|TD error| (mlp), KL(target || prediction) (categorical: the cross-entropy minus the target's
entropy, so a perfect fit gives 0), quantile Huber loss (quantile); averaged over the twins.

Speed (cfg.precision, cfg.compile; pdsac_learner.accel): precision bf16 runs the policy's
and the critics' layer stacks under CPU bf16 autocast (fp32 weights, gradients, optimizer
state; targets, projection, softmax, losses and priorities in fp32), "auto" only where the CPU
has AMX / AVX-512-bf16. compile wraps the two loss functions (_critic_loss: target + critic
loss + priorities; _actor_loss) in torch.compile, falling back to eager with one log line; the
optimizer steps, the Polyak average and the temperature step stay eager (fused Adam).

Critics (all twins, n_members=2, one TwinCritic):
- mlp (SAC): target r + d (min_i Q'_i(s', a') - alpha log pi(a'|s')), MSE per twin.
- categorical (the paper's DSAC): logits over n_atoms on [v_min, v_max]; the target is the
  next-state distribution of the target twin with the lower mean, atoms shifted to
  r + d (z - alpha log pi) and projected (distributional.categorical_target); cross-entropy per
  twin. The policy maximises the lower of the twins' means.
- quantile: n_quantiles per twin, quantile Huber loss. With top_quantiles_to_drop = 0 the
  target is the lower-mean target twin's quantiles and the policy uses the lower twin mean (as
  above); with top_quantiles_to_drop > 0 it is TQC: the target is the pooled sorted quantiles
  of both target twins minus the top ones, and the policy uses the mean over all quantiles.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import torch

from pdsac_learner import accel
from pdsac_learner import distributional as dist
from pdsac_learner.config import LearnerConfig
from pdsac_learner.networks import TwinCritic
from pdsac_learner.policy import GaussianPolicy, policy_architecture

ADAM = dict(fused=True)
METRIC_NAMES = (
    "critic_loss", "actor_loss", "alpha_loss", "alpha", "entropy", "q_mean", "priority_mean",
)


class Agent:
    def __init__(self, cfg: LearnerConfig, obs_dim: int, act_dim: int, mirror=None,
                 log=None) -> None:
        self.cfg = cfg
        self.obs_dim, self.act_dim = int(obs_dim), int(act_dim)
        self.mirror_p = cfg.mirror_augment
        self.mirror = None
        if self.mirror_p > 0.0:
            if mirror is None:
                raise ValueError("mirror_augment > 0 needs the task's mirror (NavTask.mirror())")
            index, obs_sign, act_sign = (np.asarray(v) for v in mirror)
            if index.shape != (self.obs_dim,) or act_sign.shape != (self.act_dim,):
                raise ValueError(f"the mirror maps obs_dim {index.shape[0]} / act_dim "
                                 f"{act_sign.shape[0]}, the agent has {obs_dim} / {act_dim}")
            self.mirror = (torch.as_tensor(index, dtype=torch.int64),
                           torch.as_tensor(obs_sign, dtype=torch.float32),
                           torch.as_tensor(act_sign, dtype=torch.float32))
        self.kind = cfg.critic
        self.gamma = float(cfg.gamma)
        self.tau = float(cfg.tau)
        self.target_entropy = float(cfg.target_entropy_per_dim) * self.act_dim
        critic_out = {"mlp": 1, "categorical": cfg.n_atoms, "quantile": cfg.n_quantiles}
        if self.kind not in critic_out:
            raise ValueError(f"unknown critic '{self.kind}' (mlp, categorical or quantile)")

        self.policy = GaussianPolicy(
            obs_dim, act_dim, cfg.actor_hidden, cfg.log_std_min, cfg.log_std_max
        )
        self.critic = TwinCritic(obs_dim, act_dim, cfg.critic_hidden, critic_out[self.kind])
        self.critic_target = copy.deepcopy(self.critic).requires_grad_(False)
        self.log_alpha = torch.tensor(math.log(cfg.init_alpha), requires_grad=True)
        self.support = dist.categorical_support(cfg.v_min, cfg.v_max, cfg.n_atoms)
        self.taus = dist.quantile_midpoints(cfg.n_quantiles)
        self.drop = int(cfg.top_quantiles_to_drop)

        # Fused Adam: one pass over each parameter instead of foreach's ~10 element-wise ops;
        # the same algorithm, it differs from foreach Adam by float rounding only.
        self.actor_opt = torch.optim.Adam(self.policy.parameters(), lr=cfg.actor_lr, **ADAM)
        self.critic_opt = torch.optim.Adam(self.critic.parameters(), lr=cfg.critic_lr, **ADAM)
        self.alpha_opt = torch.optim.Adam([self.log_alpha], lr=cfg.alpha_lr, **ADAM)
        self._critic_params = list(self.critic.parameters())
        self._target_params = list(self.critic_target.parameters())
        self.updates = 0

        self.precision = accel.resolve_precision(cfg.precision)
        if self.precision == "bf16":
            for net in (self.policy.net, self.critic.net, self.critic_target.net):
                accel.autocast_outputs(net, torch.bfloat16)
        self.compiler = accel.Compiler(cfg.compile, log=log)
        self._critic_step = self.compiler.wrap(self._critic_loss)
        self._actor_step = self.compiler.wrap(self._actor_loss)

    # -- acting -------------------------------------------------------------------------------

    @property
    def alpha(self) -> float:
        return float(self.log_alpha.detach().exp())

    def act(self, obs: np.ndarray, deterministic: bool = False) -> np.ndarray:
        return self.policy.act(obs, deterministic)

    # -- learning -----------------------------------------------------------------------------

    def q_values(self, out: torch.Tensor) -> torch.Tensor:
        """Expected Q of each twin, [2, B], from the critic's output [2, B, out]."""
        if self.kind == "mlp":
            return out.squeeze(-1)
        if self.kind == "categorical":
            return dist.expected_value(out, self.support)
        return out.mean(-1)

    def policy_q(self, out: torch.Tensor) -> torch.Tensor:
        """The Q the actor maximises, [B]: the lower twin's expected Q, or TQC's mean below."""
        if self.kind == "quantile" and self.drop > 0:
            return out.mean((0, 2))  # TQC: mean over all quantiles of all members
        return self.q_values(out).min(0).values

    @torch.no_grad()
    def _target(self, next_obs, rewards, discounts, alpha) -> torch.Tensor:
        next_action, next_log_prob = self.policy.sample(next_obs)
        out = self.critic_target(next_obs, next_action)
        soft_shift = alpha * next_log_prob
        if self.kind == "mlp":
            return rewards + discounts * (out.squeeze(-1).min(0).values - soft_shift)
        if self.kind == "quantile" and self.drop > 0:
            quantiles = dist.truncated_pooled_quantiles(out, self.drop)
        else:
            lower = self.q_values(out).argmin(0)  # per sample: the twin with the lower mean
            chosen = out[lower, torch.arange(out.shape[1])]
            if self.kind == "categorical":
                probs = torch.softmax(chosen, dim=-1)
                return dist.categorical_target(
                    probs, self.support, rewards, discounts, soft_shift,
                    self.cfg.v_min, self.cfg.v_max,
                )
            quantiles = chosen
        return rewards[:, None] + discounts[:, None] * (quantiles - soft_shift[:, None])

    def _critic_losses(self, out: torch.Tensor, target: torch.Tensor):
        """(per-sample loss summed over the twins [B], per-sample priority [B])."""
        if self.kind == "mlp":
            td = out.squeeze(-1) - target
            return td.square().sum(0), td.detach().abs().mean(0)
        if self.kind == "categorical":
            ce = dist.cross_entropy(out, target)
            target_entropy = torch.special.xlogy(target, target).sum(-1)
            return ce.sum(0), (ce.detach() + target_entropy).mean(0)
        loss = dist.quantile_huber_loss(out, target, self.taus, self.cfg.huber_kappa)
        return loss.sum(0), loss.detach().mean(0)

    def _tensors(self, batch: dict) -> dict[str, torch.Tensor]:
        """Batch arrays as tensors (zero-copy) plus the bootstrap factors gamma^k (1 - term)."""
        t = {k: torch.as_tensor(batch[k], dtype=torch.float32)
             for k in ("obs", "actions", "rewards", "next_obs")}
        n_steps = torch.as_tensor(batch["n_steps"]).to(torch.float32)
        not_terminated = 1.0 - torch.as_tensor(batch["terminated"]).to(torch.float32)
        t["discounts"] = torch.pow(self.gamma, n_steps) * not_terminated
        weights = batch.get("weights")
        t["weights"] = None if weights is None else torch.as_tensor(weights, dtype=torch.float32)
        return t

    def _mirrored(self, t: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        """t with each sample mirrored with probability mirror_p (all of them when it is 1)."""
        index, obs_sign, act_sign = self.mirror
        n = t["obs"].shape[0]
        flip = (torch.ones(n, dtype=torch.bool) if self.mirror_p >= 1.0
                else torch.rand(n) < self.mirror_p)[:, None]  # fmt: skip
        t = dict(t)
        for key in ("obs", "next_obs"):
            t[key] = torch.where(flip, t[key][:, index] * obs_sign, t[key])
        t["actions"] = torch.where(flip, t["actions"] * act_sign, t["actions"])
        return t

    def bootstrap_target(self, batch: dict) -> torch.Tensor:
        """The critic's regression target for a batch: [B] (mlp), [B, n_atoms] probabilities
        (categorical) or [B, M] target quantiles (quantile)."""
        t = self._tensors(batch)
        return self._target(t["next_obs"], t["rewards"], t["discounts"], self.log_alpha.exp())

    def _critic_loss(self, obs, actions, next_obs, rewards, discounts, weights, alpha):
        """(importance-weighted critic loss, per-sample priorities [B]); compiled if asked."""
        target = self._target(next_obs, rewards, discounts, alpha)
        per_sample, priorities = self._critic_losses(self.critic(obs, actions), target)
        critic_loss = (per_sample * weights).mean() if weights is not None else per_sample.mean()
        return critic_loss, priorities

    def _actor_loss(self, obs, alpha):
        """(actor loss, log pi of the new actions [B], the Q they get [B]); compiled if asked."""
        new_actions, log_prob = self.policy.sample(obs)
        q = self.policy_q(self.critic(obs, new_actions))
        return (alpha * log_prob - q).mean(), log_prob, q

    def update(self, batch: dict) -> tuple[dict[str, float], np.ndarray]:
        t = self._tensors(batch)
        if self.mirror is not None:
            t = self._mirrored(t)
        obs, weights = t["obs"], t["weights"]
        alpha = self.log_alpha.detach().exp()

        # critic
        critic_loss, priorities = self._critic_step(
            obs, t["actions"], t["next_obs"], t["rewards"], t["discounts"], weights, alpha)
        self.critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        self.critic_opt.step()

        # actor (critic weights frozen: their gradients are not needed here); during the
        # critic warm-up the policy and the temperature are held (their losses still logged)
        hold = self.updates < self.cfg.critic_warmup
        for p in self._critic_params:
            p.requires_grad_(False)
        with torch.set_grad_enabled(not hold):
            actor_loss, log_prob, q = self._actor_step(obs, alpha)
        if not hold:
            self.actor_opt.zero_grad(set_to_none=True)
            actor_loss.backward()
            self.actor_opt.step()
        for p in self._critic_params:
            p.requires_grad_(True)

        # temperature: raise alpha when the entropy is below its target, lower it when above
        log_prob = log_prob.detach()
        alpha_loss = -(self.log_alpha * (log_prob + self.target_entropy)).mean()
        if not hold:
            self.alpha_opt.zero_grad(set_to_none=True)
            alpha_loss.backward()
            self.alpha_opt.step()

        with torch.no_grad():
            torch._foreach_lerp_(self._target_params, self._critic_params, self.tau)
        self.updates += 1

        values = torch.stack([
            critic_loss.detach(), actor_loss.detach(), alpha_loss.detach(), alpha,
            -log_prob.mean(), q.detach().mean(), priorities.mean(),
        ]).tolist()  # the update's one tensor-to-Python conversion
        return dict(zip(METRIC_NAMES, values, strict=True)), priorities.numpy()

    # -- state ----------------------------------------------------------------------------------

    def architecture(self) -> dict:
        """What a checkpoint must match to be loaded into this agent."""
        return {
            "obs_dim": self.obs_dim,
            "act_dim": self.act_dim,
            "critic": self.kind,
            "critic_hidden": self.critic.hidden,
            "critic_out": self.critic.out_dim,
            "v_min": float(self.cfg.v_min) if self.kind == "categorical" else None,
            "v_max": float(self.cfg.v_max) if self.kind == "categorical" else None,
            "policy": policy_architecture(self.policy),
        }

    def state_dict(self) -> dict:
        return {
            "policy": self.policy.state_dict(),
            "critic": self.critic.state_dict(),
            "critic_target": self.critic_target.state_dict(),
            "log_alpha": self.log_alpha.detach().clone(),
            "actor_opt": self.actor_opt.state_dict(),
            "critic_opt": self.critic_opt.state_dict(),
            "alpha_opt": self.alpha_opt.state_dict(),
            "updates": self.updates,
        }

    def load_state_dict(self, state: dict) -> None:
        self.policy.load_state_dict(state["policy"])
        self.critic.load_state_dict(state["critic"])
        self.critic_target.load_state_dict(state["critic_target"])
        with torch.no_grad():
            self.log_alpha.copy_(state["log_alpha"])
        self.actor_opt.load_state_dict(state["actor_opt"])
        self.critic_opt.load_state_dict(state["critic_opt"])
        self.alpha_opt.load_state_dict(state["alpha_opt"])
        for opt in (self.actor_opt, self.critic_opt, self.alpha_opt):
            for group in opt.param_groups:  # a checkpoint's own foreach / fused flags
                group.update(foreach=None, **ADAM)
        self.updates = int(state["updates"])


class ReplayRatio:
    """Rate limiter: at most updates_per_transition updates per transition after min_replay.

    owed(updates_done, inserted) is how many more updates may run now; 0 until `inserted`
    reaches min_replay, then floor(ratio * (inserted - min_replay)) in total, so a learner that
    obeys it never runs ahead of its actors (and no burst follows the warm-up).
    """

    def __init__(self, updates_per_transition: float, min_replay: int = 0) -> None:
        if updates_per_transition <= 0:
            raise ValueError(f"updates_per_transition must be > 0, got {updates_per_transition}")
        self.ratio = float(updates_per_transition)
        self.min_replay = int(min_replay)

    def allowed(self, inserted: int) -> int:
        return max(0, math.floor(self.ratio * (inserted - self.min_replay) + 1e-9))

    def owed(self, updates_done: int, inserted: int) -> int:
        return max(0, self.allowed(inserted) - updates_done)


def updates_per_transition(cfg: LearnerConfig, n_explorers: int) -> float:
    """The learner's replay ratio: cfg.replay_ratio, or 1 / (n_explorers * D) when
    cfg.explorer_steps_per_update = D > 0, where every explorer is held to D env steps per
    update (pdsac_actor.pacing): K explorers then give K * D transitions per update."""
    d = cfg.explorer_steps_per_update
    if d <= 0.0:
        return float(cfg.replay_ratio)
    if n_explorers < 1:
        raise ValueError(f"explorer_steps_per_update needs >= 1 explorer, got {n_explorers}")
    return 1.0 / (n_explorers * d)
