"""Checkpoints: exact round trip, identical continuation, clear one-line errors."""

import numpy as np
import pytest
import torch
from pdsac_learner.checkpoint import (
    CheckpointError,
    agent_from_checkpoint,
    agent_from_payload,
    load_checkpoint,
    load_policy,
    save_checkpoint,
)
from pdsac_learner.config import load_config
from pdsac_learner.sac import Agent

OBS, ACT = 8, 3


pytestmark = pytest.mark.usefixtures("one_torch_thread")


def make_agent(critic="categorical", hidden=(32, 32), **overrides):
    cfg = load_config("pdsac", overrides={"critic": critic, "actor_hidden": list(hidden),
                                          "critic_hidden": list(hidden), **overrides})
    return Agent(cfg, OBS, ACT)


def batches(n, seed=0):
    rng = np.random.default_rng(seed)
    return [{
        "obs": rng.standard_normal((32, OBS)).astype(np.float32),
        "actions": rng.uniform(-1, 1, (32, ACT)).astype(np.float32),
        "rewards": rng.standard_normal(32).astype(np.float32),
        "next_obs": rng.standard_normal((32, OBS)).astype(np.float32),
        "n_steps": rng.integers(1, 4, 32).astype(np.uint8),
        "terminated": (rng.random(32) < 0.1).astype(np.uint8),
        "weights": rng.uniform(0.5, 1, 32).astype(np.float32),
    } for _ in range(n)]


def run(agent, data):
    """Metrics of each update, then a stochastic and a deterministic action (global RNG)."""
    metrics = [agent.update(b)[0] for b in data]
    obs = data[0]["obs"]
    return metrics, agent.act(obs), agent.act(obs, deterministic=True)


@pytest.mark.parametrize("critic", ["mlp", "categorical", "quantile"])
def test_round_trip_continues_identically(tmp_path, critic):
    torch.manual_seed(0)
    agent = make_agent(critic)
    data = batches(6)
    for b in data[:3]:
        agent.update(b)
    path = save_checkpoint(tmp_path / "ckpt.pt", agent, {"env_steps": 123})
    expected = run(agent, data[3:])  # continues after the save, RNG included

    torch.manual_seed(99)  # a different RNG state and fresh weights: all must be restored
    restored = make_agent(critic)
    payload = load_checkpoint(path, restored)
    assert payload["extra"] == {"env_steps": 123} and restored.updates == 3
    assert payload["config"]["critic"] == critic
    got = run(restored, data[3:])
    assert got[0] == expected[0]  # identical losses, alpha, entropy, ... (bitwise floats)
    np.testing.assert_array_equal(got[1], expected[1])
    np.testing.assert_array_equal(got[2], expected[2])
    for a, b in zip(agent.critic_target.parameters(), restored.critic_target.parameters(),
                    strict=True):
        assert torch.equal(a, b)
    assert restored.updates == agent.updates == 6
    assert [p.name for p in tmp_path.iterdir()] == ["ckpt.pt"]  # no temporary file left


def test_agent_from_checkpoint_rebuilds_the_agent(tmp_path):
    agent = make_agent("quantile", hidden=(16,))
    save_checkpoint(tmp_path / "c.pt", agent)
    rebuilt, payload = agent_from_checkpoint(tmp_path / "c.pt")
    obs = np.ones((2, OBS), np.float32)
    np.testing.assert_array_equal(rebuilt.act(obs, True), agent.act(obs, True))
    assert rebuilt.architecture() == payload["architecture"]
    from_payload = agent_from_payload(load_checkpoint(tmp_path / "c.pt"), tmp_path / "c.pt")
    np.testing.assert_array_equal(from_payload.act(obs, True), agent.act(obs, True))


def test_agent_from_checkpoint_of_a_mirror_trained_agent(tmp_path):
    cfg = load_config("pdsac", overrides={"actor_hidden": [16], "critic_hidden": [16],
                                          "mirror_augment": 0.5})
    mirror = (np.arange(OBS)[::-1].copy(), np.ones(OBS, np.float32),
              np.array([1.0, -1.0, 1.0], np.float32))
    save_checkpoint(tmp_path / "m.pt", Agent(cfg, OBS, ACT, mirror=mirror))
    with pytest.raises(CheckpointError) as err:
        agent_from_checkpoint(tmp_path / "m.pt")
    assert "mirror_augment 0.5" in str(err.value) and "\n" not in str(err.value)
    rebuilt, _ = agent_from_checkpoint(tmp_path / "m.pt", mirror=mirror)
    assert rebuilt.mirror_p == 0.5 and rebuilt.mirror is not None

# The config dict of a checkpoint written by the first learner (commit 70a9931): no profile,
# mirror_augment, explorer_steps_per_update, precision or compile; small networks here.
FIRST_CONFIG = {
    "method": "pdsac", "critic": "quantile", "prioritized": False, "n_explorers": 4,
    "actor_hidden": [16], "critic_hidden": [16], "log_std_min": -5.0, "log_std_max": 2.0,
    "actor_lr": 0.0005, "critic_lr": 0.0005, "alpha_lr": 0.0005, "batch_size": 256,
    "gamma": 0.99, "tau": 0.001, "init_alpha": 1.0, "target_entropy_per_dim": -1.0, "n_step": 3,
    "n_atoms": 51, "v_min": -20.0, "v_max": 200.0, "n_quantiles": 25,
    "top_quantiles_to_drop": 2, "huber_kappa": 1.0, "replay_capacity": 1000000,
    "per_alpha": 0.6, "per_beta0": 0.4, "per_eps": 0.0001, "max_updates": 500000,
    "replay_ratio": 1.0, "min_replay": 5000, "torch_threads": 1, "seed": 0,
    "env": "HydroneNav-v0", "world": "env2", "max_episode_steps": 0, "checkpoint_every": 10000,
    "retired_key": 1,  # a key this code no longer has: dropped
}


def test_checkpoint_stores_the_config_as_a_plain_dict(tmp_path):
    agent = make_agent("quantile", hidden=(16,))
    payload = load_checkpoint(save_checkpoint(tmp_path / "c.pt", agent))
    assert payload["config"] == agent.cfg.to_dict()
    assert payload["config"]["actor_hidden"] == [16]  # a list, as torch.load(weights_only) reads


def test_a_checkpoint_with_an_old_style_dict_config_still_loads(tmp_path):
    from pdsac_learner.config import stored_config

    cfg = stored_config(FIRST_CONFIG)
    assert (cfg.method, cfg.critic, cfg.n_quantiles, cfg.world) == ("pdsac", "quantile", 25, "env2")
    # keys the file predates: the paper's values (features off)
    assert (cfg.profile, cfg.mirror_augment, cfg.explorer_steps_per_update) == ("paper", 0.0, 0.0)
    assert (cfg.precision, cfg.compile) == ("fp32", False)
    agent = Agent(cfg, OBS, ACT)
    agent.update(batches(1)[0])
    path = save_checkpoint(tmp_path / "old.pt", agent)
    payload = torch.load(path, weights_only=True)
    payload["config"] = dict(FIRST_CONFIG)  # as the old code stored it
    torch.save(payload, path)
    rebuilt, loaded = agent_from_checkpoint(path)
    assert loaded["config"] == FIRST_CONFIG and rebuilt.updates == 1
    assert (rebuilt.kind, rebuilt.drop, rebuilt.cfg.n_step) == ("quantile", 2, 3)
    obs = np.ones((2, OBS), np.float32)
    np.testing.assert_array_equal(rebuilt.act(obs, True), agent.act(obs, True))
    resumed = Agent(cfg, OBS, ACT)  # the learner's resume: its own config, the file's state
    load_checkpoint(path, resumed)
    np.testing.assert_array_equal(resumed.act(obs, True), agent.act(obs, True))
    # a stored value that breaks a rule is one clear line, not a traceback
    payload["config"] = dict(FIRST_CONFIG, gamma=2.0)
    torch.save(payload, path)
    with pytest.raises(CheckpointError) as err:
        agent_from_checkpoint(path)
    assert "unusable config" in str(err.value) and "gamma" in str(err.value)
    assert "\n" not in str(err.value)


def one_line_error(path, agent=None) -> str:
    with pytest.raises(CheckpointError) as err:
        load_checkpoint(path, agent)
    message = str(err.value)
    assert "\n" not in message and str(path) in message
    return message


def test_architecture_mismatch_is_one_clear_line(tmp_path):
    save_checkpoint(tmp_path / "c.pt", make_agent("categorical", hidden=(32, 32)))
    message = one_line_error(tmp_path / "c.pt", make_agent("categorical", hidden=(64, 64)))
    assert "does not match this agent" in message and "critic_hidden" in message
    message = one_line_error(tmp_path / "c.pt", make_agent("mlp", hidden=(32, 32)))
    assert "critic: 'categorical' vs 'mlp'" in message


def test_truncated_corrupt_foreign_and_missing_files(tmp_path):
    path = save_checkpoint(tmp_path / "c.pt", make_agent())
    data = path.read_bytes()
    (tmp_path / "half.pt").write_bytes(data[: len(data) // 2])
    assert "truncated or corrupt" in one_line_error(tmp_path / "half.pt", make_agent())
    (tmp_path / "junk.pt").write_bytes(b"not a checkpoint at all")
    assert "truncated or corrupt" in one_line_error(tmp_path / "junk.pt")
    torch.save({"weights": torch.zeros(3)}, tmp_path / "foreign.pt")
    assert "not a PDSAC checkpoint" in one_line_error(tmp_path / "foreign.pt")
    assert "does not exist" in one_line_error(tmp_path / "missing.pt")


def _same(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


def test_load_policy_takes_the_policy_alone(tmp_path):
    torch.manual_seed(0)
    trained = make_agent("mlp")  # another critic: only the policies must match
    for b in batches(3):
        trained.update(b)
    save_checkpoint(tmp_path / "c.pt", trained)
    torch.manual_seed(1)
    fresh = make_agent("categorical")
    critic = {k: v.clone() for k, v in fresh.critic.state_dict().items()}
    alpha = fresh.alpha
    load_policy(tmp_path / "c.pt", fresh)
    assert _same(fresh.policy.state_dict(), trained.policy.state_dict())
    assert _same(fresh.critic.state_dict(), critic) and fresh.alpha == alpha
    assert fresh.updates == 0 and trained.updates == 3
    with pytest.raises(CheckpointError) as err:
        load_policy(tmp_path / "c.pt", make_agent(hidden=(64, 64)))
    message = str(err.value)
    assert "\n" not in message and "does not match" in message and "hidden" in message


def test_critic_warmup_holds_the_policy_and_temperature(tmp_path):
    torch.manual_seed(0)
    agent = make_agent(critic_warmup=2)
    policy, alpha = {k: v.clone() for k, v in agent.policy.state_dict().items()}, agent.alpha
    critic = {k: v.clone() for k, v in agent.critic.state_dict().items()}
    data = batches(3)
    metrics = [agent.update(b)[0] for b in data[:2]]
    assert _same(agent.policy.state_dict(), policy) and agent.alpha == alpha
    assert not _same(agent.critic.state_dict(), critic)  # the critics learn meanwhile
    assert all(np.isfinite(m["actor_loss"]) and np.isfinite(m["entropy"]) for m in metrics)
    agent.update(data[2])  # update 3: past the warm-up
    assert not _same(agent.policy.state_dict(), policy) and agent.alpha != alpha
