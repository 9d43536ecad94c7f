"""Transition packing and the bounded outbox of the actor (ROS-free)."""

import numpy as np
import pytest
from pdsac_actor.experience import Outbox, TransitionPacker
from pdsac_learner.nstep import Transition


def transition(i: int, obs_dim: int = 4, act_dim: int = 3, terminated=False) -> Transition:
    return Transition(np.full(obs_dim, i, np.float32), np.full(act_dim, i / 100, np.float32),
                      float(i), np.full(obs_dim, i + 1, np.float32), 1 + i % 3, terminated)


def test_packer_emits_full_batches_in_order():
    packer = TransitionPacker(batch_size=3, obs_dim=4, act_dim=3)
    outs = [packer.add(transition(i, terminated=(i == 4)), policy_version=7 - (i == 1))
            for i in range(7)]
    full = [b for b in outs if b is not None]
    assert [len(b) for b in full] == [3, 3]
    first, second = full
    np.testing.assert_array_equal(first.obs[:, 0], [0, 1, 2])
    np.testing.assert_array_equal(first.next_obs[:, 0], [1, 2, 3])
    np.testing.assert_allclose(first.actions[2], [0.02] * 3)
    np.testing.assert_array_equal(first.rewards, [0, 1, 2])
    np.testing.assert_array_equal(first.n_steps, [1, 2, 3])
    assert first.policy_version == 6  # the oldest version among its rows
    assert second.policy_version == 7
    np.testing.assert_array_equal(second.terminated, [0, 1, 0])
    assert first.obs.dtype == np.float32 and first.n_steps.dtype == np.uint8
    # The partial rest comes out on flush, then the packer is empty.
    rest = packer.flush()
    assert len(rest) == 1 and rest.obs[0, 0] == 6
    assert packer.flush() is None


def test_packer_batches_do_not_share_buffers():
    packer = TransitionPacker(batch_size=1, obs_dim=4, act_dim=3)
    a = packer.add(transition(1), 1)
    b = packer.add(transition(2), 1)
    assert a.obs[0, 0] == 1 and b.obs[0, 0] == 2


def test_outbox_drops_oldest_beyond_capacity():
    box = Outbox(capacity=3)
    for i in range(5):
        box.push(i)
    assert len(box) == 3 and box.dropped == 2
    assert box.pop(2) == [2, 3] and len(box) == 1  # oldest first, at most n
    assert box.pop(5) == [4]
    assert len(box) == 0 and box.pop(5) == []


def test_bad_sizes_are_refused():
    with pytest.raises(ValueError):
        TransitionPacker(0, 4, 3)
    with pytest.raises(ValueError):
        Outbox(0)


def test_latest_slot_keeps_only_the_newest():
    from pdsac_actor.actor_node import LatestSlot

    slot = LatestSlot()
    assert slot.take() is None
    for version in (1, 2, 3):
        slot.put(version)
    assert slot.take() == 3  # never an older, queued one
    assert slot.take() is None


def test_the_evaluator_scores_unshaped_and_explorers_with_the_run_settings(tmp_path):
    from hydrone_sim.config import write_params_file
    from pdsac_actor.actor_node import actor_task

    run = write_params_file(tmp_path / "sim_params.yaml", ["shaping:=10", "max_steps:=80"])
    explorer, evaluator = (actor_task("env2", str(run), role) for role in ("explore", "evaluate"))
    assert explorer.config.shaping == 10.0 and evaluator.config.shaping == 0.0
    assert explorer.config.max_steps == evaluator.config.max_steps == 80
    assert actor_task("env1", "", "explore").config.shaping == 0.0  # the installed sim.yaml
