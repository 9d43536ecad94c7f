"""The policy network: a tanh-squashed Gaussian, and its flat wire format for the actors.

This is the only learner module the actor node imports, so it imports torch and numpy only.

API:
    GaussianPolicy(obs_dim, act_dim, hidden=(256, 256, 256), log_std_min=-5, log_std_max=2)
        .forward(obs) -> (mean, log_std)               raw Gaussian parameters, log-std clamped
        .sample(obs) -> (action, log_prob)             reparameterised, action in (-1, 1)
        .deterministic(obs) -> tanh(mean)              the evaluation action
        .act(obs_np, deterministic=False) -> np.float32 action(s) in [-1, 1], no gradients
    RecurrentPolicy(obs_dim, act_dim, hidden=128, encoder=256)  a deterministic student with
        a memory (pdsac_learner.imitation --student gru): encoder MLP -> GRU -> head on the GRU
        state and the encoding, tanh; .forward(obs[B, T, obs], state) -> (action, state),
        .reset() at an episode's start, .act(obs_np) one step with the kept state
    build_policy(architecture) -> the untrained policy of policy_architecture's dict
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


class RecurrentPolicy(nn.Module):
    """a = tanh(head([GRU(enc(o_1..o_t)), enc(o_t)])): a deterministic policy that remembers what
    it saw earlier in the episode. The head sees the encoding of this step too, so the memory
    adds to a reactive policy rather than replacing it. Not a SAC policy (no log-probability);
    pdsac_learner.imitation fits it to the expert's labels along whole flights."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: int = 128, encoder: int = 256) -> None:
        super().__init__()
        self.obs_dim, self.act_dim = int(obs_dim), int(act_dim)
        self.hidden_size, self.encoder_size = int(hidden), int(encoder)
        self.encoder = nn.Sequential(nn.Linear(self.obs_dim, self.encoder_size), nn.ReLU(),
                                     nn.Linear(self.encoder_size, self.hidden_size), nn.ReLU())
        self.gru = nn.GRU(self.hidden_size, self.hidden_size, batch_first=True)
        self.head = mlp(2 * self.hidden_size, [self.encoder_size], self.act_dim)
        self.state: torch.Tensor | None = None  # act()'s memory; None: an episode's start

    def forward(self, obs: torch.Tensor, state: torch.Tensor | None = None
                ) -> tuple[torch.Tensor, torch.Tensor]:
        """obs [B, T, obs_dim] (from each sequence's start, or continuing `state` [1, B, hidden])
        -> (actions [B, T, act_dim] in (-1, 1), the state after step T)."""
        enc = self.encoder(obs)
        out, state = self.gru(enc, state)
        return torch.tanh(self.head(torch.cat([out, enc], dim=-1))), state

    def reset(self) -> None:
        self.state = None

    @torch.no_grad()
    def act(self, obs: np.ndarray, deterministic: bool = True) -> np.ndarray:
        """The action for one observation [obs_dim] (or one step of a batch [N, obs_dim]),
        carrying the state from the step before; reset() between episodes."""
        obs_t = torch.as_tensor(np.asarray(obs, dtype=np.float32))
        batch = obs_t.reshape(-1, 1, self.obs_dim)
        if self.state is not None and self.state.shape[1] != batch.shape[0]:
            raise ValueError(f"RecurrentPolicy holds the state of {self.state.shape[1]} "
                             f"episode(s), got {batch.shape[0]} observation(s): reset() first")
        action, self.state = self(batch, self.state)
        return action.reshape(*obs_t.shape[:-1], self.act_dim).numpy()


def build_policy(arch: dict) -> nn.Module:
    """The (untrained) policy of an architecture dict (policy_architecture's)."""
    if arch.get("type", "GaussianPolicy") == "RecurrentPolicy":
        return RecurrentPolicy(arch["obs_dim"], arch["act_dim"], arch["hidden"], arch["encoder"])
    return GaussianPolicy(arch["obs_dim"], arch["act_dim"], arch["hidden"], arch["log_std_min"],
                          arch["log_std_max"])


def policy_architecture(policy: GaussianPolicy | RecurrentPolicy) -> dict:
    if isinstance(policy, RecurrentPolicy):
        return {"type": "RecurrentPolicy", "obs_dim": policy.obs_dim,
                "act_dim": policy.act_dim, "hidden": policy.hidden_size,
                "encoder": policy.encoder_size}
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
