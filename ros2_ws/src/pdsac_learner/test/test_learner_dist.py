"""Distributional maths against hand-computed numbers."""

import pytest
import torch
from pdsac_learner import distributional as dist

SUPPORT = dist.categorical_support(0.0, 4.0, 5)  # atoms 0, 1, 2, 3, 4
PROBS = torch.tensor([[0.1, 0.2, 0.3, 0.3, 0.1]])


def project(rewards, discounts, shift):
    return dist.categorical_target(
        PROBS, SUPPORT, torch.tensor([rewards]), torch.tensor([discounts]),
        torch.tensor([shift]), 0.0, 4.0,
    )[0]


def test_support_is_evenly_spaced():
    assert SUPPORT.tolist() == [0.0, 1.0, 2.0, 3.0, 4.0]


def test_projection_splits_mass_between_neighbours_and_clips_the_top():
    # atoms move to 0.5, 1.5, 2.5, 3.5, 4.5 (clipped to 4: exactly on a support point)
    expected = [0.05, 0.15, 0.25, 0.30, 0.25]
    assert project(0.5, 1.0, 0.0).tolist() == pytest.approx(expected, abs=1e-6)


def test_soft_term_shifts_the_atoms_before_discounting():
    # r + d (z - alpha log pi) = 1 + 0.5 (z - 2) -> 0, 0.5, 1, 1.5, 2
    expected = [0.2, 0.55, 0.25, 0.0, 0.0]
    assert project(1.0, 0.5, 2.0).tolist() == pytest.approx(expected, abs=1e-6)


def test_terminal_target_is_the_reward_alone():
    assert project(2.25, 0.0, 5.0).tolist() == pytest.approx([0, 0, 0.75, 0.25, 0], abs=1e-6)
    assert project(-3.0, 0.0, 0.0).tolist() == pytest.approx([1, 0, 0, 0, 0], abs=1e-6)


def test_projection_keeps_the_mean_inside_the_support():
    torch.manual_seed(0)
    support = dist.categorical_support(-20.0, 200.0, 51)
    probs = torch.softmax(torch.randn(64, 51), -1)
    rewards, discounts = torch.rand(64) * 5, torch.full((64,), 0.9)
    shift = torch.zeros(64)
    target = dist.categorical_target(probs, support, rewards, discounts, shift, -20.0, 200.0)
    assert torch.allclose(target.sum(-1), torch.ones(64), atol=1e-5)
    expected_mean = rewards + 0.9 * (probs * support).sum(-1)
    assert torch.allclose((target * support).sum(-1), expected_mean, atol=1e-3)


def test_kl_is_zero_for_a_perfect_fit_and_cross_entropy_is_the_entropy():
    target = torch.tensor([[0.2, 0.55, 0.25, 0.0, 0.0]])
    logits = torch.log(target.clamp_min(1e-30))
    entropy = -(0.2 * torch.log(torch.tensor(0.2)) + 0.55 * torch.log(torch.tensor(0.55))
                + 0.25 * torch.log(torch.tensor(0.25)))
    assert dist.kl_divergence(logits, target).item() == pytest.approx(0.0, abs=1e-6)
    assert dist.cross_entropy(logits, target).item() == pytest.approx(entropy.item(), abs=1e-6)


def test_expected_value_of_logits():
    logits = torch.log(PROBS)
    assert dist.expected_value(logits, SUPPORT).item() == pytest.approx(2.1, abs=1e-6)


def test_quantile_huber_loss_hand_computed():
    pred = torch.tensor([[[0.0, 1.0]]])  # one member, one sample, quantiles at tau .25, .75
    target = torch.tensor([[0.5, 3.0]])
    taus = dist.quantile_midpoints(2)
    assert taus.tolist() == [0.25, 0.75]
    # q0: u = .5, 3 -> huber .125, 2.5, weight .25 -> mean .328125
    # q1: u = -.5, 2 -> huber .125, 1.5, weights .25, .75 -> mean .578125
    loss = dist.quantile_huber_loss(pred, target, taus, kappa=1.0)
    assert loss.shape == (1, 1)
    assert loss.item() == pytest.approx(0.90625, abs=1e-6)


def test_truncated_pooled_quantiles_drop_the_largest():
    quantiles = torch.tensor([[[1.0, 5.0, 9.0]], [[2.0, 4.0, 8.0]]])  # 2 members, 1 sample
    assert dist.truncated_pooled_quantiles(quantiles, 0).tolist() == [[1, 2, 4, 5, 8, 9]]
    assert dist.truncated_pooled_quantiles(quantiles, 2).tolist() == [[1, 2, 4, 5]]
