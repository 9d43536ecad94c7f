"""Return-distribution maths for the distributional critics (pure torch, no state).

Categorical (C51, the paper's DSAC): the critic gives logits over fixed atoms z_j evenly spaced
on [v_min, v_max]. The soft distributional Bellman target of a sample is the next-state atom
distribution moved to  r + d * (z_j - alpha * log pi(a'|s')),  d = gamma^k * (1 - terminated),
i.e. the entropy term shifts every atom (as in DSAC, Ma et al. 2020, and D4PG's n-step C51),
then projected back onto the fixed atoms (Bellemare et al. 2017, Algorithm 1).

Quantile (QR / TQC): the critic gives n_quantiles values at the quantile midpoints
tau_i = (i + 0.5) / N, trained with the quantile Huber loss against target samples.

API:
    categorical_support(v_min, v_max, n_atoms) -> [n_atoms]
    project_categorical(atoms [B, N], probs [B, N], v_min, v_max, n_atoms) -> [B, n_atoms]
    categorical_target(next_probs, support, rewards, discounts, soft_shift, v_min, v_max)
        -> [B, N]
    cross_entropy(logits [..., B, N], target [B, N]) -> [..., B]   per-sample loss
    kl_divergence(logits [..., B, N], target [B, N]) -> [..., B]   per-sample loss minus H(target)
    expected_value(logits [..., N], support) -> [...]
    quantile_midpoints(n) -> [n]
    truncated_pooled_quantiles(quantiles [E, B, N], drop) -> [B, E*N - drop] (sorted)
    quantile_huber_loss(pred [E, B, N], target [B, M], taus [N], kappa) -> [E, B]
    quantile_huber_loss_pairwise(...)   the same loss by its O(N M) definition (the reference)

quantile_huber_loss never builds the [E, B, N, M] matrix of pairwise errors: per sample it sorts
the M targets once and takes prefix sums of y and y^2 (float64), so for each predicted quantile
theta the sums over the four regions y < theta - kappa, [theta - kappa, theta), [theta,
theta + kappa], > theta + kappa (linear / quadratic Huber, weight 1 - tau or tau) are closed
forms of a count and two sums found by binary search: O((N + M) log M) per sample instead of
O(N M), and autograd through theta gives exactly the pairwise gradient (the counts and sums are
piecewise constant in theta). The targets get no gradient (they are the bootstrap target).
"""

from __future__ import annotations

import torch
import torch.nn.functional as F


def categorical_support(v_min: float, v_max: float, n_atoms: int) -> torch.Tensor:
    return torch.linspace(v_min, v_max, n_atoms)


def project_categorical(
    atoms: torch.Tensor, probs: torch.Tensor, v_min: float, v_max: float, n_atoms: int
) -> torch.Tensor:
    """Mass `probs` at positions `atoms` split linearly onto the fixed support (clipped ends)."""
    delta = (v_max - v_min) / (n_atoms - 1)
    position = (atoms.clamp(v_min, v_max) - v_min) / delta  # fractional index in [0, N-1]
    lower = position.floor()
    upper = position.ceil()
    # An atom that lands exactly on a support point (lower == upper) gives it all its mass.
    lower_mass = probs * (upper - position + (lower == upper).to(probs.dtype))
    upper_mass = probs * (position - lower)
    projected = torch.zeros(atoms.shape[0], n_atoms, dtype=probs.dtype, device=probs.device)
    projected.scatter_add_(1, lower.long(), lower_mass)
    projected.scatter_add_(1, upper.long(), upper_mass)
    return projected


def categorical_target(
    next_probs: torch.Tensor,
    support: torch.Tensor,
    rewards: torch.Tensor,
    discounts: torch.Tensor,
    soft_shift: torch.Tensor,
    v_min: float,
    v_max: float,
) -> torch.Tensor:
    """Projected r + d * (z - soft_shift); soft_shift = alpha * log pi(a'|s') per sample."""
    atoms = rewards[:, None] + discounts[:, None] * (support[None, :] - soft_shift[:, None])
    return project_categorical(atoms, next_probs, v_min, v_max, support.shape[0])


def cross_entropy(logits: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    return -(target * F.log_softmax(logits, dim=-1)).sum(-1)


def kl_divergence(logits: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """KL(target || softmax(logits)): the cross-entropy minus the target's own entropy."""
    return cross_entropy(logits, target) + torch.special.xlogy(target, target).sum(-1)


def expected_value(logits: torch.Tensor, support: torch.Tensor) -> torch.Tensor:
    return (F.softmax(logits, dim=-1) * support).sum(-1)


def quantile_midpoints(n_quantiles: int) -> torch.Tensor:
    return (torch.arange(n_quantiles, dtype=torch.float32) + 0.5) / n_quantiles


def truncated_pooled_quantiles(quantiles: torch.Tensor, drop: int) -> torch.Tensor:
    """TQC: pool the members' quantiles per sample, sort, drop the `drop` largest."""
    pooled = quantiles.permute(1, 0, 2).reshape(quantiles.shape[1], -1)
    pooled = pooled.sort(dim=-1).values
    return pooled[:, : pooled.shape[1] - drop] if drop > 0 else pooled


def quantile_huber_loss(
    pred: torch.Tensor, target: torch.Tensor, taus: torch.Tensor, kappa: float = 1.0
) -> torch.Tensor:
    """Per member and sample: sum over predicted quantiles of the mean over target samples of
    |tau - 1{y < theta}| * huber_kappa(y - theta) / kappa (see the module docstring)."""
    members, batch, n = pred.shape
    m = target.shape[-1]
    y = target.detach().to(torch.float64).sort(dim=-1).values  # [B, M]
    zero = y.new_zeros(batch, 1)
    sum1 = torch.cat([zero, y.cumsum(-1)], -1)  # [B, M + 1]: sum of the k smallest targets
    sum2 = torch.cat([zero, y.square().cumsum(-1)], -1)
    theta = pred.to(torch.float64).permute(1, 0, 2).reshape(batch, members * n)  # [B, E N]
    fixed = theta.detach().contiguous()
    cut1 = torch.searchsorted(y, fixed - kappa, side="left")  # count of y < theta - kappa
    cut2 = torch.searchsorted(y, fixed, side="left")  # y < theta
    cut3 = torch.searchsorted(y, fixed + kappa, side="right")  # y <= theta + kappa
    s1 = [sum1.gather(1, cut) for cut in (cut1, cut2, cut3)] + [sum1[:, -1:]]
    s2 = [sum2.gather(1, cut) for cut in (cut1, cut2, cut3)]
    c1, c2, c3 = cut1.to(theta.dtype), cut2.to(theta.dtype), cut3.to(theta.dtype)
    half_k2 = 0.5 * kappa * kappa
    below_linear = kappa * (c1 * theta - s1[0]) - half_k2 * c1  # y < theta - kappa
    below_quad = 0.5 * ((s2[1] - s2[0]) - 2.0 * theta * (s1[1] - s1[0]) + (c2 - c1) * theta**2)
    above_quad = 0.5 * ((s2[2] - s2[1]) - 2.0 * theta * (s1[2] - s1[1]) + (c3 - c2) * theta**2)
    above_linear = kappa * ((s1[3] - s1[2]) - (m - c3) * theta) - half_k2 * (m - c3)
    tau = taus.to(torch.float64).repeat(members)[None, :]  # [1, E N], member-major like theta
    loss = ((1.0 - tau) * (below_linear + below_quad) + tau * (above_quad + above_linear))
    loss = loss / (m * kappa)
    return loss.reshape(batch, members, n).sum(-1).t().to(pred.dtype)


def quantile_huber_loss_pairwise(
    pred: torch.Tensor, target: torch.Tensor, taus: torch.Tensor, kappa: float = 1.0
) -> torch.Tensor:
    """quantile_huber_loss by its definition over the [E, B, N, M] pairwise errors: O(N M)
    memory and time per sample (the reference the fast form is tested against)."""
    error = target[None, :, None, :] - pred[..., None]  # [E, B, N, M]
    abs_error = error.abs()
    huber = torch.where(abs_error <= kappa, 0.5 * error.square(), kappa * (abs_error - 0.5 * kappa))
    weight = (taus[None, None, :, None] - (error.detach() < 0).to(pred.dtype)).abs()
    return (weight * huber / kappa).mean(-1).sum(-1)
