"""Checkpoints: exact round trip, identical continuation, clear one-line errors."""

import numpy as np
import pytest
import torch
from pdsac_learner.checkpoint import (
    CheckpointError,
    agent_from_checkpoint,
    agent_from_payload,
    load_checkpoint,
    save_checkpoint,
)
from pdsac_learner.config import load_config
from pdsac_learner.sac import Agent

OBS, ACT = 8, 3


@pytest.fixture(autouse=True)
def one_torch_thread():
    """Two torch threads on two shared, busy cores crawl (make bench-learner): tests use one."""
    previous = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(previous)


def make_agent(critic="categorical", hidden=(32, 32)):
    cfg = load_config("pdsac", overrides={"critic": critic, "actor_hidden": list(hidden),
                                          "critic_hidden": list(hidden)})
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
