"""n-step transitions: hand-computed returns, termination vs truncation, message round trip."""

import array
import subprocess
import sys

import numpy as np
import pytest
from hydrone_msgs.msg import TransitionBatch
from pdsac_learner.nstep import (
    NStepBuilder,
    Transition,
    arrays_to_flat,
    flat_to_arrays,
    transitions_to_arrays,
)

GAMMA = 0.99


def obs_at(t):
    """Observation of time t: 2 values that identify t."""
    return np.array([t, -t], np.float32)


def run_episode(builder, rewards, terminated=False, truncated=False):
    """Feed one episode of len(rewards) steps; returns the transitions in emission order."""
    out = []
    for t, reward in enumerate(rewards):
        last = t == len(rewards) - 1
        out += builder.add(obs_at(t), np.full(3, t / 10, np.float32), reward, obs_at(t + 1),
                           terminated and last, truncated and last)
    return out


def test_one_step_transitions_are_the_raw_steps():
    out = run_episode(NStepBuilder(1, GAMMA), [1.0, -2.0, 3.0])
    assert [tr.reward for tr in out] == [1.0, -2.0, 3.0]
    assert [tr.n_steps for tr in out] == [1, 1, 1]
    assert [tr.next_obs[0] for tr in out] == [1, 2, 3]
    assert [tr.terminated for tr in out] == [False, False, False]


def test_three_step_returns_match_hand_computed_values():
    builder = NStepBuilder(3, GAMMA)
    emitted = [builder.add(obs_at(t), np.zeros(3), r, obs_at(t + 1), False, False)
               for t, r in enumerate([1.0, 2.0, 3.0, 4.0, 5.0])]
    assert [len(e) for e in emitted] == [0, 0, 1, 1, 1]  # t is emitted once t+3 is reached
    out = [e[0] for e in emitted[2:]]
    # 1 + .99*2 + .9801*3, 2 + .99*3 + .9801*4, 3 + .99*4 + .9801*5
    assert [tr.reward for tr in out] == pytest.approx([5.9203, 8.8904, 11.8605], abs=1e-9)
    assert [tr.obs[0] for tr in out] == [0, 1, 2]
    assert [tr.next_obs[0] for tr in out] == [3, 4, 5]
    assert [tr.n_steps for tr in out] == [3, 3, 3]
    assert len(builder) == 2


def test_five_step_returns_with_termination_flush_short_tails_without_bootstrap():
    out = run_episode(NStepBuilder(5, GAMMA), [1.0, 0.0, 0.0, 0.0, 0.0, 2.0, -20.0],
                      terminated=True)
    assert [tr.obs[0] for tr in out] == [0, 1, 2, 3, 4, 5, 6]
    assert [tr.n_steps for tr in out] == [5, 5, 5, 4, 3, 2, 1]
    expected = [
        1.0,  # t0: 1 + 0 + 0 + 0 + 0
        0.99**4 * 2.0,  # t1: r5 = 2 at i = 4 (1.92119202)
        0.99**3 * 2.0 + 0.99**4 * -20.0,  # t2: -17.26186...
        0.99**2 * 2.0 + 0.99**3 * -20.0,  # t3
        0.99 * 2.0 + 0.99**2 * -20.0,  # t4
        2.0 + 0.99 * -20.0,  # t5: -17.8
        -20.0,  # t6
    ]
    assert [tr.reward for tr in out] == pytest.approx(expected, abs=1e-9)
    assert out[1].reward == pytest.approx(1.92119202, abs=1e-8)
    assert out[5].reward == pytest.approx(-17.8, abs=1e-9)
    # t0 and t1 end before the episode does (bootstrap); t2..t6 contain the termination.
    assert [tr.terminated for tr in out] == [False, False, True, True, True, True, True]
    assert [tr.next_obs[0] for tr in out] == [5, 6, 7, 7, 7, 7, 7]


def test_truncation_bootstraps_from_the_last_observation():
    out = run_episode(NStepBuilder(3, GAMMA), [1.0, 1.0, 1.0, 1.0], truncated=True)
    assert [tr.n_steps for tr in out] == [3, 3, 2, 1]
    assert [tr.reward for tr in out] == pytest.approx([2.9701, 2.9701, 1.99, 1.0], abs=1e-9)
    assert [tr.terminated for tr in out] == [False, False, False, False]
    assert [tr.next_obs[0] for tr in out] == [3, 4, 4, 4]


def test_termination_wins_when_both_flags_are_set():
    builder = NStepBuilder(2, GAMMA)
    builder.add(obs_at(0), np.zeros(3), 1.0, obs_at(1), False, False)
    out = builder.add(obs_at(1), np.zeros(3), 200.0, obs_at(2), True, True)
    assert [(tr.n_steps, tr.terminated) for tr in out] == [(2, True), (1, True)]
    assert out[0].reward == pytest.approx(1.0 + 0.99 * 200.0)
    assert len(builder) == 0


def test_episodes_do_not_leak_into_each_other_and_reset_drops_pending():
    builder = NStepBuilder(5, GAMMA)
    assert len(run_episode(builder, [1.0, 2.0], terminated=True)) == 2
    second = run_episode(builder, [7.0])
    assert second == [] and len(builder) == 1
    builder.reset()
    assert len(builder) == 0
    out = run_episode(builder, [3.0], truncated=True)
    assert [(tr.reward, tr.n_steps) for tr in out] == [(3.0, 1)]


def test_builder_copies_its_inputs():
    builder = NStepBuilder(2, GAMMA)
    obs = np.zeros(2, np.float32)
    builder.add(obs, np.zeros(3), 0.0, obs, False, False)
    obs[:] = 9.0  # the caller reuses its buffer
    (tr,) = builder.add(obs, np.zeros(3), 0.0, obs, False, False)
    assert tr.obs.tolist() == [0.0, 0.0] and tr.next_obs.tolist() == [9.0, 9.0]


def test_invalid_settings_are_rejected():
    with pytest.raises(ValueError, match="n-step"):
        NStepBuilder(0, GAMMA)
    with pytest.raises(ValueError, match="gamma"):
        NStepBuilder(3, 1.5)


def test_arrays_round_trip_through_a_transition_batch_message():
    rng = np.random.default_rng(0)
    transitions = [Transition(rng.standard_normal(26).astype(np.float32),
                              rng.uniform(-1, 1, 3).astype(np.float32), float(i) * 0.5,
                              rng.standard_normal(26).astype(np.float32), 1 + i % 5, i % 3 == 0)
                   for i in range(7)]
    arrays = transitions_to_arrays(transitions)
    assert arrays["obs"].shape == (7, 26) and arrays["obs"].dtype == np.float32
    assert arrays["n_steps"].tolist() == [1, 2, 3, 4, 5, 1, 2]
    assert arrays["terminated"].tolist() == [1, 0, 0, 1, 0, 0, 1]
    flat = arrays_to_flat(arrays, priorities=np.arange(7.0))
    assert (flat["batch_size"], flat["obs_dim"], flat["act_dim"]) == (7, 26, 3)
    np.testing.assert_array_equal(flat["obs"][26:52], transitions[1].obs)  # row-major

    msg = TransitionBatch(batch_size=flat["batch_size"], obs_dim=flat["obs_dim"],
                          act_dim=flat["act_dim"])
    for name, code in (("obs", "f"), ("actions", "f"), ("rewards", "f"), ("next_obs", "f"),
                       ("n_steps", "B"), ("terminated", "B"), ("priorities", "f")):
        setattr(msg, name, array.array(code, flat[name].tobytes()))
    back = flat_to_arrays(msg)
    for name in ("obs", "actions", "rewards", "next_obs", "n_steps", "terminated"):
        np.testing.assert_array_equal(back[name], arrays[name])
        assert back[name].dtype == arrays[name].dtype
    np.testing.assert_array_equal(back["priorities"], np.arange(7.0, dtype=np.float32))

    no_priorities = flat_to_arrays(arrays_to_flat(arrays) | {"n_steps": bytes(range(1, 8))})
    assert no_priorities["priorities"] is None
    assert no_priorities["n_steps"].tolist() == list(range(1, 8))


def test_inconsistent_batches_are_rejected_with_one_line():
    flat = arrays_to_flat(transitions_to_arrays(run_episode(NStepBuilder(1, GAMMA), [1.0, 2.0])))
    with pytest.raises(ValueError, match=r"obs has 3 values, expected 4 \(batch_size 2"):
        flat_to_arrays(flat | {"obs": flat["obs"][:3]})
    with pytest.raises(ValueError, match="priorities has 1 values, expected 2"):
        flat_to_arrays(flat | {"priorities": [1.0]})
    with pytest.raises(ValueError, match="no transitions"):
        transitions_to_arrays([])


def test_nstep_imports_numpy_only():
    code = ("import sys, pdsac_learner.nstep; "
            "print(sorted(m for m in ('torch', 'cpprb', 'rclpy') if m in sys.modules))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=60, check=True)
    assert result.stdout.strip() == "[]"
