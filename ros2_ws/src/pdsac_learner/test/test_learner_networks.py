"""Policy and critic networks: shapes, log-probabilities, the flat wire format."""

import json
import math

import numpy as np
import pytest
import torch
from pdsac_learner.networks import TwinCritic
from pdsac_learner.policy import (
    ArchitectureMismatch,
    GaussianPolicy,
    flatten_policy,
    load_flat,
    policy_architecture,
)
from torch.distributions import Normal, TanhTransform, TransformedDistribution


def test_policy_actions_are_squashed_and_deterministic_is_tanh_mean():
    torch.manual_seed(0)
    policy = GaussianPolicy(26, 3, [32, 32])
    obs = np.random.default_rng(0).standard_normal((100, 26)).astype(np.float32) * 10
    actions = policy.act(obs)
    assert actions.shape == (100, 3) and actions.dtype == np.float32
    assert np.all(np.abs(actions) <= 1.0)
    mean, _ = policy(torch.from_numpy(obs))
    np.testing.assert_allclose(policy.act(obs, deterministic=True), torch.tanh(mean).detach(),
                               rtol=0, atol=1e-6)
    assert policy.act(obs[0], deterministic=True).shape == (3,)


def test_log_prob_matches_torch_distributions_tanh_gaussian():
    torch.manual_seed(1)
    policy = GaussianPolicy(5, 3, [16])
    obs = torch.randn(64, 5)
    torch.manual_seed(2)
    action, log_prob = policy.sample(obs)
    mean, log_std = policy(obs)
    reference = TransformedDistribution(Normal(mean, log_std.exp()), [TanhTransform()])
    expected = reference.log_prob(action.clamp(-1 + 1e-6, 1 - 1e-6)).sum(-1)
    ok = action.abs().max(-1).values < 0.999  # atanh is ill-conditioned at the edges
    assert ok.sum() > 32
    torch.testing.assert_close(log_prob[ok], expected[ok], rtol=1e-3, atol=1e-3)


def test_log_std_is_clamped():
    policy = GaussianPolicy(2, 1, [4], log_std_min=-3.0, log_std_max=1.0)
    with torch.no_grad():
        policy.net[-1].bias.fill_(100.0)
    _, log_std = policy(torch.zeros(1, 2))
    assert log_std.item() == 1.0


def test_flat_round_trip_and_mismatch():
    torch.manual_seed(3)
    source, target = GaussianPolicy(26, 3, [64, 64]), GaussianPolicy(26, 3, [64, 64])
    arch, data = flatten_policy(source)
    assert data.dtype == np.float32
    assert data.size == sum(p.numel() for p in source.parameters())
    assert json.loads(arch) == policy_architecture(source)
    load_flat(target, arch, data)
    obs = np.ones((4, 26), np.float32)
    np.testing.assert_array_equal(target.act(obs, True), source.act(obs, True))

    other = GaussianPolicy(26, 3, [64, 32])
    before = flatten_policy(other)[1]
    with pytest.raises(ArchitectureMismatch, match="architecture"):
        load_flat(other, arch, data)
    with pytest.raises(ArchitectureMismatch, match="values, expected"):
        load_flat(target, arch, data[:-1])
    np.testing.assert_array_equal(flatten_policy(other)[1], before)  # unchanged on failure


def test_twin_critic_members_are_independent_mlps():
    torch.manual_seed(4)
    critic = TwinCritic(6, 2, [8, 8], out_dim=5)
    obs, act = torch.randn(10, 6), torch.randn(10, 2)
    out = critic(obs, act)
    assert out.shape == (2, 10, 5)
    x = torch.cat([obs, act], -1)
    for member in range(2):
        h = x
        layers = [m for m in critic.net if hasattr(m, "weight")]
        for i, layer in enumerate(layers):
            h = h @ layer.weight[member] + layer.bias[member]
            h = torch.relu(h) if i < len(layers) - 1 else h
        torch.testing.assert_close(out[member], h)
    assert not torch.allclose(out[0], out[1])
    first = [m for m in critic.net if hasattr(m, "weight")][0]
    assert first.weight.abs().max() <= 1 / math.sqrt(8)
