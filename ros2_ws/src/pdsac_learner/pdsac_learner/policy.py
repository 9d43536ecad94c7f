"""The policy network: a tanh-squashed Gaussian, and its flat wire format for the actors.

This is the only learner module the actor node imports, so it imports torch and numpy only.

API:
    GaussianPolicy(obs_dim, act_dim, hidden=(256, 256, 256), log_std_min=-5, log_std_max=2)
        .forward(obs) -> (mean, log_std)               raw Gaussian parameters, log-std clamped
        .sample(obs) -> (action, log_prob)             reparameterised, action in (-1, 1)
        .deterministic(obs) -> tanh(mean)              the evaluation action
        .act(obs_np, deterministic=False) -> np.float32 action(s) in [-1, 1], no gradients
    policy_architecture(policy) -> dict                what must match for weights to load
    flatten_policy(policy) -> (architecture_json: str, data: np.float32[])
    load_flat(policy, architecture_json, data)         raises ArchitectureMismatch
"""

from __future__ import annotations

import json
import math

import numpy as np
import torch
from torch import nn

_LOG_SQRT_2PI = 0.5 * math.log(2 * math.pi)
_LOG_2 = math.log(2.0)


class ArchitectureMismatch(ValueError):
    """Flat weights that do not fit this policy (other sizes, other network)."""


def mlp(in_dim: int, hidden: list[int] | tuple[int, ...], out_dim: int) -> nn.Sequential:
    """Linear + ReLU layers of the given hidden sizes, then a linear output layer."""
    layers: list[nn.Module] = []
    for width in hidden:
        layers += [nn.Linear(in_dim, width), nn.ReLU()]
        in_dim = width
    layers.append(nn.Linear(in_dim, out_dim))
    return nn.Sequential(*layers)


class GaussianPolicy(nn.Module):
    """pi(a|s) = tanh(N(mean(s), std(s))), the SAC policy; one trunk, one head for mean|log_std."""

    def __init__(
        self,
        obs_dim: int,
        act_dim: int,
        hidden: list[int] | tuple[int, ...] = (256, 256, 256),
        log_std_min: float = -5.0,
        log_std_max: float = 2.0,
    ) -> None:
        super().__init__()
        self.obs_dim, self.act_dim, self.hidden = int(obs_dim), int(act_dim), list(hidden)
        self.log_std_min, self.log_std_max = float(log_std_min), float(log_std_max)
        self.net = mlp(self.obs_dim, self.hidden, 2 * self.act_dim)

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        mean, log_std = self.net(obs).chunk(2, dim=-1)
        return mean, log_std.clamp(self.log_std_min, self.log_std_max)

    def sample(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """A reparameterised action and its log-probability under the squashed Gaussian."""
        mean, log_std = self(obs)
        noise = torch.randn_like(mean)
        pre_tanh = mean + log_std.exp() * noise
        # log N(u) minus log|d tanh(u)/du| = 2 (log 2 - u - softplus(-2u)), the stable form.
        log_prob = (-0.5 * noise.square() - log_std - _LOG_SQRT_2PI) - 2.0 * (
            _LOG_2 - pre_tanh - nn.functional.softplus(-2.0 * pre_tanh)
        )
        return torch.tanh(pre_tanh), log_prob.sum(-1)

    def deterministic(self, obs: torch.Tensor) -> torch.Tensor:
        return torch.tanh(self(obs)[0])

    @torch.no_grad()
    def act(self, obs: np.ndarray, deterministic: bool = False) -> np.ndarray:
        """Action(s) for one observation [obs_dim] or a batch [N, obs_dim], as float32 numpy."""
        obs_t = torch.as_tensor(np.asarray(obs, dtype=np.float32))
        action = self.deterministic(obs_t) if deterministic else self.sample(obs_t)[0]
        return action.numpy()


def policy_architecture(policy: GaussianPolicy) -> dict:
    return {
        "type": "GaussianPolicy",
        "obs_dim": policy.obs_dim,
        "act_dim": policy.act_dim,
        "hidden": policy.hidden,
        "log_std_min": policy.log_std_min,
        "log_std_max": policy.log_std_max,
    }


def flatten_policy(policy: GaussianPolicy) -> tuple[str, np.ndarray]:
    """(architecture as JSON, all parameters concatenated in module order as float32)."""
    with torch.no_grad():
        data = nn.utils.parameters_to_vector(policy.parameters()).to(torch.float32)
    return json.dumps(policy_architecture(policy), sort_keys=True), data.cpu().numpy()


def load_flat(policy: GaussianPolicy, architecture_json: str, data: np.ndarray) -> None:
    """Loads weights made by flatten_policy, or raises ArchitectureMismatch and changes nothing."""
    try:
        theirs = json.loads(architecture_json)
    except (TypeError, ValueError):
        raise ArchitectureMismatch("policy architecture is not valid JSON") from None
    ours = policy_architecture(policy)
    if theirs != ours:
        raise ArchitectureMismatch(
            f"policy architecture {json.dumps(theirs, sort_keys=True)} != "
            f"{json.dumps(ours, sort_keys=True)}"
        )
    data = np.asarray(data, dtype=np.float32).reshape(-1)
    expected = sum(p.numel() for p in policy.parameters())
    if data.size != expected:
        raise ArchitectureMismatch(f"policy weights have {data.size} values, expected {expected}")
    if not np.isfinite(data).all():
        raise ArchitectureMismatch("policy weights contain NaN or inf")
    with torch.no_grad():
        nn.utils.vector_to_parameters(torch.from_numpy(data.copy()), policy.parameters())
