"""Critic networks: twin Q networks evaluated as one batched ensemble.

API:
    EnsembleLinear(n_members, in_dim, out_dim): x [B, in] or [E, B, in] -> [E, B, out]
    TwinCritic(obs_dim, act_dim, hidden, out_dim, n_members=2)
        forward(obs [B, obs_dim], action [B, act_dim]) -> [n_members, B, out_dim]
        out_dim is 1 for the SAC critic, n_atoms (logits) for the categorical critic and
        n_quantiles for the quantile critic.

Hand-written ensemble layer (batched matmul) because the twins then cost one kernel per layer
instead of two; the bench compares it with two nn.Sequential critics (the bare loop).
"""

from __future__ import annotations

import math

import torch
from torch import nn


class EnsembleLinear(nn.Module):
    """n_members independent linear layers applied in one torch.baddbmm."""

    def __init__(self, n_members: int, in_dim: int, out_dim: int) -> None:
        super().__init__()
        self.weight = nn.Parameter(torch.empty(n_members, in_dim, out_dim))
        self.bias = nn.Parameter(torch.empty(n_members, 1, out_dim))
        bound = 1.0 / math.sqrt(in_dim)  # nn.Linear's default initialisation, per member
        nn.init.uniform_(self.weight, -bound, bound)
        nn.init.uniform_(self.bias, -bound, bound)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        if x.dim() == 2:
            x = x.unsqueeze(0).expand(self.weight.shape[0], -1, -1)
        return torch.baddbmm(self.bias, x, self.weight)


class TwinCritic(nn.Module):
    """Q(s, a) (or its distribution) from n_members independent MLPs on concat(obs, action)."""

    def __init__(
        self,
        obs_dim: int,
        act_dim: int,
        hidden: list[int] | tuple[int, ...],
        out_dim: int,
        n_members: int = 2,
    ) -> None:
        super().__init__()
        self.obs_dim, self.act_dim, self.hidden = int(obs_dim), int(act_dim), list(hidden)
        self.out_dim, self.n_members = int(out_dim), int(n_members)
        layers: list[nn.Module] = []
        in_dim = self.obs_dim + self.act_dim
        for width in self.hidden:
            layers += [EnsembleLinear(self.n_members, in_dim, width), nn.ReLU()]
            in_dim = width
        layers.append(EnsembleLinear(self.n_members, in_dim, self.out_dim))
        self.net = nn.Sequential(*layers)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.net(torch.cat([obs, action], dim=-1))
