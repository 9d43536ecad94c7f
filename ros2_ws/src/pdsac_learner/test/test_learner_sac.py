"""The SAC / DSAC agent: targets, temperature, Polyak, importance weights, replay ratio."""

import numpy as np
import pytest
import torch
from pdsac_learner.config import load_config
from pdsac_learner.sac import METRIC_NAMES, Agent, ReplayRatio

OBS, ACT = 6, 3


pytestmark = pytest.mark.usefixtures("one_torch_thread")


def make_agent(critic="mlp", mirror=None, **overrides):
    torch.manual_seed(0)
    cfg = load_config("sac", overrides={"critic": critic, "actor_hidden": [32, 32],
                                        "critic_hidden": [32, 32], **overrides})
    return Agent(cfg, OBS, ACT, mirror=mirror)


def random_batch(size=64, seed=0, **fields):
    rng = np.random.default_rng(seed)
    batch = {
        "obs": rng.standard_normal((size, OBS)).astype(np.float32),
        "actions": rng.uniform(-1, 1, (size, ACT)).astype(np.float32),
        "rewards": rng.standard_normal(size).astype(np.float32),
        "next_obs": rng.standard_normal((size, OBS)).astype(np.float32),
        "n_steps": np.ones(size, np.uint8),
        "terminated": np.zeros(size, np.uint8),
        "weights": np.ones(size, np.float32),
    }
    batch.update(fields)
    return batch


def constant_target_critic(agent, value):
    """Target critic whose every output is `value` (last layer: zero weights, bias = value)."""
    last = agent.critic_target.net[-1]
    with torch.no_grad():
        last.weight.zero_()
        last.bias.fill_(value)


NSTEP_BATCH = dict(
    rewards=np.array([1.0, 2.0, 3.0, 4.0], np.float32),
    n_steps=np.array([1, 3, 5, 3], np.uint8),
    terminated=np.array([0, 0, 0, 1], np.uint8),
)
# r + gamma^k (1 - terminated) * V(next) with V = 10: NOT gamma alone (the authors' bug)
NSTEP_EXPECTED = [1 + 0.99 * 10, 2 + 0.99**3 * 10, 3 + 0.99**5 * 10, 4.0]


def test_nstep_bootstrap_uses_gamma_to_the_k_and_no_bootstrap_after_termination():
    agent = make_agent("mlp", init_alpha=1e-8)  # soft term alpha * log pi negligible
    constant_target_critic(agent, 10.0)
    target = agent.bootstrap_target(random_batch(4, **NSTEP_BATCH))
    assert target.tolist() == pytest.approx(NSTEP_EXPECTED, abs=1e-4)


def test_nstep_bootstrap_categorical_target_mean():
    agent = make_agent("categorical", init_alpha=1e-8)
    constant_target_critic(agent, 0.0)  # uniform over atoms on [-20, 200]: mean 90
    target = agent.bootstrap_target(random_batch(4, **NSTEP_BATCH))
    assert target.sum(-1).tolist() == pytest.approx([1.0] * 4, abs=1e-5)
    expected = [1 + 0.99 * 90, 2 + 0.99**3 * 90, 3 + 0.99**5 * 90, 4.0]
    assert (target * agent.support).sum(-1).tolist() == pytest.approx(expected, abs=1e-3)


def test_nstep_bootstrap_quantile_target():
    agent = make_agent("quantile", init_alpha=1e-8, n_quantiles=5, top_quantiles_to_drop=2)
    constant_target_critic(agent, 10.0)
    target = agent.bootstrap_target(random_batch(4, **NSTEP_BATCH))
    assert target.shape == (4, 2 * 5 - 2)
    assert target.mean(-1).tolist() == pytest.approx(NSTEP_EXPECTED, abs=1e-4)


def test_soft_term_enters_the_target():
    agent = make_agent("mlp", init_alpha=2.0)
    constant_target_critic(agent, 0.0)
    torch.manual_seed(5)
    batch = random_batch(4, n_steps=np.full(4, 2, np.uint8), rewards=np.zeros(4, np.float32))
    target = agent.bootstrap_target(batch)
    torch.manual_seed(5)
    _, log_prob = agent.policy.sample(torch.from_numpy(batch["next_obs"]))
    torch.testing.assert_close(target, -(0.99**2) * 2.0 * log_prob.detach())


@pytest.mark.parametrize("target_per_dim, direction", [(-10.0, -1), (5.0, +1)])
def test_temperature_moves_toward_the_target_entropy(target_per_dim, direction):
    # entropy far above the target (-30) -> alpha falls; unreachable target (+15) -> alpha rises.
    # Adam moves log alpha by about lr per step while the gradient sign is constant.
    agent = make_agent("mlp", target_entropy_per_dim=target_per_dim, alpha_lr=0.01)
    batch = random_batch()
    for _ in range(20):
        metrics, _ = agent.update(batch)
    assert agent.log_alpha.item() == pytest.approx(direction * 20 * 0.01, rel=0.05)
    assert metrics["alpha"] == pytest.approx(np.exp(direction * 0.2), rel=0.05)


@pytest.mark.parametrize("critic", ["mlp", "categorical", "quantile"])
def test_updates_fit_a_fixed_batch_and_return_metrics_and_priorities(critic):
    overrides = {"v_min": -5.0, "v_max": 5.0} if critic == "categorical" else {}
    agent = make_agent(critic, critic_lr=3e-3, **overrides)
    batch = random_batch(64, terminated=np.ones(64, np.uint8))  # targets = rewards: fixed
    first, priorities = agent.update(batch)
    for _ in range(150):
        metrics, priorities = agent.update(batch)
    assert set(METRIC_NAMES) <= set(metrics) and agent.updates == 151
    assert all(np.isfinite(v) for v in metrics.values())
    # cross-entropy has the target's entropy as its floor: the categorical fit shows in the KL
    fit = "priority_mean" if critic == "categorical" else "critic_loss"
    assert metrics[fit] < 0.5 * first[fit]
    assert priorities.shape == (64,) and priorities.dtype == np.float32
    assert np.all(priorities >= -1e-6) and np.all(np.isfinite(priorities))
    assert metrics["priority_mean"] == pytest.approx(float(priorities.mean()), rel=1e-5)


def test_polyak_averaging_every_update():
    agent = make_agent("mlp")
    target_before = [p.clone() for p in agent.critic_target.parameters()]
    agent.update(random_batch())
    for before, after, online in zip(target_before, agent.critic_target.parameters(),
                                     agent.critic.parameters(), strict=True):
        torch.testing.assert_close(after, 0.999 * before + 0.001 * online)


def test_zero_importance_weights_leave_the_critic_unchanged():
    agent = make_agent("categorical")
    critic_before = [p.clone() for p in agent.critic.parameters()]
    policy_before = [p.clone() for p in agent.policy.parameters()]
    agent.update(random_batch(weights=np.zeros(64, np.float32)))
    for before, after in zip(critic_before, agent.critic.parameters(), strict=True):
        assert torch.equal(before, after)
    assert any(not torch.equal(b, a) for b, a in zip(policy_before, agent.policy.parameters(),
                                                     strict=True))


def test_replay_ratio():
    ratio = ReplayRatio(0.5, min_replay=100)
    assert ratio.owed(0, 99) == 0 and ratio.owed(0, 100) == 0
    assert ratio.owed(0, 110) == 5 and ratio.owed(5, 110) == 0
    assert ratio.owed(3, 301) == 97
    assert ReplayRatio(4.0).owed(0, 3) == 12
    with pytest.raises(ValueError, match="must be > 0"):
        ReplayRatio(0.0)


MIRROR = (np.array([2, 1, 0, 3, 4, 5]), np.array([1, 1, 1, 1, -1, 1], np.float32),
          np.array([1, -1, 1], np.float32))  # fmt: skip


def mirrored(batch):
    index, obs_sign, act_sign = MIRROR
    out = dict(batch)
    out["obs"] = batch["obs"][:, index] * obs_sign
    out["next_obs"] = batch["next_obs"][:, index] * obs_sign
    out["actions"] = batch["actions"] * act_sign
    return out


def params(agent):
    return torch.cat([p.detach().flatten() for p in
                      [*agent.policy.parameters(), *agent.critic.parameters()]])  # fmt: skip


@pytest.mark.parametrize("critic", ["mlp", "categorical"])
def test_mirror_augment_trains_on_the_mirror_images(critic):
    batch = random_batch(seed=4)
    augmented = make_agent(critic, mirror=MIRROR, mirror_augment=1.0)
    plain = make_agent(critic)
    torch.manual_seed(1)
    _, prio_aug = augmented.update(batch)
    torch.manual_seed(1)
    _, prio_plain = plain.update(mirrored(batch))  # the mirrored batch, by hand
    assert torch.equal(params(augmented), params(plain))
    np.testing.assert_array_equal(prio_aug, prio_plain)
    unmirrored = make_agent(critic)
    torch.manual_seed(1)
    unmirrored.update(batch)
    assert not torch.equal(params(augmented), params(unmirrored))  # it did change the batch
    off = make_agent(critic, mirror=MIRROR)  # mirror_augment 0: the mirror is not used
    torch.manual_seed(1)
    off.update(batch)
    assert torch.equal(params(off), params(unmirrored))


def test_mirror_augment_needs_a_mirror_of_the_right_size():
    with pytest.raises(ValueError, match="needs the task's mirror"):
        make_agent(mirror_augment=0.5)
    cfg = load_config("sac", overrides={"mirror_augment": 0.5})
    with pytest.raises(ValueError, match="obs_dim 6 / act_dim 3, the agent has 7 / 3"):
        Agent(cfg, 7, ACT, mirror=MIRROR)
    with pytest.raises(ValueError, match="mirror_augment"):
        load_config("sac", overrides={"mirror_augment": 1.5})
