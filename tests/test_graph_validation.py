"""The learner node's ROS-free parts: experience validation, reward bounds, checkpoint files."""

import array
import json

import numpy as np
import pytest
from hydrone_msgs.msg import TransitionBatch
from hydrone_sim.config import make_configs
from pdsac_learner.learner_node import (
    BatchValidator,
    CheckpointStore,
    InvalidBatch,
    reward_bounds,
    success_summary,
    write_json_atomic,
)

D, A, N_STEP = 26, 3, 5


def f32(values) -> array.array:
    out = array.array("f")
    out.frombytes(np.asarray(values, np.float32).tobytes())
    return out


def good_batch(n: int = 4, actor_id: int = 1) -> TransitionBatch:
    rng = np.random.default_rng(0)
    msg = TransitionBatch(actor_id=actor_id, policy_version=3, sequence=0, batch_size=n,
                          obs_dim=D, act_dim=A)
    msg.obs, msg.next_obs = f32(rng.normal(size=n * D)), f32(rng.normal(size=n * D))
    msg.actions = f32(rng.uniform(-1, 1, n * A))
    msg.rewards = f32([0.0, 200.0, -20.0, 0.0][:n] + [0.0] * max(0, n - 4))
    msg.n_steps = array.array("B", [1, 5, 3, 2][:n] + [1] * max(0, n - 4))
    msg.terminated = array.array("B", [0, 1, 1, 0][:n] + [0] * max(0, n - 4))
    return msg


@pytest.fixture
def validator() -> BatchValidator:
    sim_cfg, task_cfg = make_configs()
    return BatchValidator(D, A, N_STEP, reward_bounds(task_cfg, sim_cfg, N_STEP, 0.99),
                          explorer_ids=range(1, 5), max_rows=100)


def test_reward_bounds_of_the_paper_task():
    sim_cfg, task_cfg = make_configs()  # 200 / -20 / 0, no shaping
    low, high = reward_bounds(task_cfg, sim_cfg, N_STEP, 0.99)
    assert low.shape == high.shape == (N_STEP + 1,)
    np.testing.assert_allclose(low[1:], -20.0, atol=0.05)
    np.testing.assert_allclose(high[1:], 200.0, atol=0.05)
    # With a step reward of -1 the k-step floor grows with the discounted step count.
    sim_cfg, task_cfg = make_configs(task={"step_reward": -1.0})
    low, _ = reward_bounds(task_cfg, sim_cfg, 2, 0.5)
    np.testing.assert_allclose(low[1:], [-21.0, -21.5], atol=0.05)
    # The clearance penalty: at most clearance_penalty * clearance_margin per step.
    sim_cfg, task_cfg = make_configs(task={"clearance_penalty": 2.0, "clearance_margin": 1.5})
    low, high = reward_bounds(task_cfg, sim_cfg, 2, 0.5)
    np.testing.assert_allclose(low[1:], [-23.0, -24.5], atol=0.05)
    np.testing.assert_allclose(high[1:], 200.0, atol=0.05)


def test_good_batch_becomes_rows(validator):
    rows = validator(good_batch())
    assert rows["obs"].shape == (4, D) and rows["actions"].shape == (4, A)
    np.testing.assert_array_equal(rows["rewards"], [0, 200, -20, 0])
    np.testing.assert_array_equal(rows["n_steps"], [1, 5, 3, 2])
    assert "priorities" not in rows


def corrupt(field, value):
    def apply(msg):
        setattr(msg, field, value)
        return msg
    return apply


def set_value(field, index, value):
    def apply(msg):
        getattr(msg, field)[index] = value
        return msg
    return apply


BAD = {
    "unknown actor": corrupt("actor_id", 9),
    "evaluator sends experience": corrupt("actor_id", 0),
    "obs_dim": corrupt("obs_dim", D + 1),
    "act_dim": corrupt("act_dim", 2),
    "empty": corrupt("batch_size", 0),
    "too many rows": corrupt("batch_size", 1000),
    "short obs": corrupt("obs", f32(np.zeros(4 * D - 1))),
    "short rewards": corrupt("rewards", f32([0, 0, 0])),
    "long n_steps": corrupt("n_steps", array.array("B", [1] * 5)),
    "nan obs": set_value("obs", 7, float("nan")),
    "inf next_obs": set_value("next_obs", 0, float("inf")),
    "action above 1": set_value("actions", 2, 1.5),
    "nan reward": set_value("rewards", 0, float("nan")),
    "reward above arrival": set_value("rewards", 1, 200.5),
    "reward below collision": set_value("rewards", 2, -25.0),
    "n_steps 0": set_value("n_steps", 0, 0),
    "n_steps above n": set_value("n_steps", 0, N_STEP + 1),
    "terminated 2": set_value("terminated", 0, 2),
    "priorities wrong length": corrupt("priorities", f32([1.0])),
    "negative priority": corrupt("priorities", f32([1.0, -1.0, 1.0, 1.0])),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_batches_are_rejected(validator, case):
    with pytest.raises(InvalidBatch):
        validator(BAD[case](good_batch()))


def test_checkpoint_store_orders_and_prunes(tmp_path):
    store = CheckpointStore(tmp_path, keep=2)
    assert store.latest() is None
    for updates in (100, 2000, 300):
        store.path_for(updates).write_bytes(b"x")
    (store.dir / "notes.txt").write_text("not a checkpoint")
    assert store.latest().name == "ckpt_000002000.pt"
    store.prune()
    assert [p.name for p in store.paths()] == ["ckpt_000000300.pt", "ckpt_000002000.pt"]
    assert (store.dir / "notes.txt").exists()


def test_success_summary_and_atomic_json(tmp_path):
    summary = success_summary([200.0, -20.0, 200.0, 0.0], [True, False, True, False])
    assert summary["episodes"] == 4 and summary["success_rate"] == 50.0
    assert summary["return_mean"] == pytest.approx(95.0)
    path = tmp_path / "final_eval.json"
    write_json_atomic(path, summary)
    assert json.loads(path.read_text())["success_rate"] == 50.0
    assert [p.name for p in tmp_path.iterdir()] == ["final_eval.json"]  # no temp file left
