"""BatchEpisodes (ROS-free): N episodes fed by batched states give, env by env, the very
transitions and episode results of N single-env loops (HydroneNavEnv + NStepBuilder)."""


import numpy as np
import pytest
from hydrone_sim.config import make_configs
from hydrone_sim.env import HydroneNavEnv
from hydrone_sim.vector import VectorSim, env_seed
from hydrone_sim.world import load_world
from pdsac_actor.batch import BatchEpisodes
from pdsac_learner.nstep import NStepBuilder

PERIOD_NS = 200_000_000


def with_stamp(state, k: int):
    return state._replace(stamp_ns=k * PERIOD_NS)  # what the sim node's reply carries


@pytest.mark.parametrize("scan_history", [1, 3])
def test_batch_episodes_equal_single_env_loops(scan_history):
    n, seed, n_step, gamma = 3, 4, 5, 0.99
    sim_cfg, task_cfg = make_configs({"world": "env2"}, {"max_steps": 25, "shaping": 0.5,
                                                         "scan_history": scan_history})
    vec = VectorSim(load_world("env2"), sim_cfg, task_cfg, n, seed)
    envs = [HydroneNavEnv(world="env2", sim_config=sim_cfg, task_config=task_cfg)
            for _ in range(n)]
    builders = [NStepBuilder(n_step, gamma) for _ in range(n)]
    episodes = BatchEpisodes(vec.task, n, n_step, gamma)
    rng = np.random.default_rng(1)
    obs = [None] * n
    returns, lengths = np.zeros(n), np.zeros(n, int)
    got_transitions, want_transitions, got_finished, want_finished = [], [], [], []
    try:
        for k in range(150):
            reset = episodes.needs_reset()
            actions = rng.uniform(-1, 1, (n, 3)).astype(np.float32)
            first = k == 0
            state = vec.step(vec.task.action_to_cmd(actions), reset, seed=seed if first else None)
            transitions, finished = episodes.update(with_stamp(state, k), actions, reset)
            got_transitions += transitions
            got_finished += [(f.env, f.episode_return, f.steps, f.outcome) for f in finished]
            for i, env in enumerate(envs):  # the single-env actor loop, per env
                if reset[i]:
                    obs[i] = env.reset(seed=env_seed(seed, i) if first else None)[0]
                    returns[i], lengths[i] = 0.0, 0
                    continue
                next_obs, reward, terminated, truncated, info = env.step(actions[i])
                returns[i] += reward
                lengths[i] += 1
                want_transitions += builders[i].add(obs[i], actions[i], reward, next_obs,
                                                    terminated, truncated)
                obs[i] = next_obs
                if terminated or truncated:
                    want_finished.append((i, returns[i], lengths[i], info["outcome"]))
            np.testing.assert_array_equal(episodes.observations(), np.stack(obs))
    finally:
        vec.close()
        for env in envs:
            env.close()
    assert len(want_finished) >= 2 * n and len(want_transitions) > 300
    assert got_finished == want_finished
    assert len(got_transitions) == len(want_transitions)
    for got, want in zip(got_transitions, want_transitions, strict=True):
        assert got.obs.tobytes() == want.obs.tobytes()
        assert got.action.tobytes() == want.action.tobytes()
        assert got.next_obs.tobytes() == want.next_obs.tobytes()
        assert (got.reward, got.n_steps, got.terminated) == (want.reward, want.n_steps,
                                                              want.terminated)


def test_abort_all_ends_running_episodes_and_drops_their_tails():
    sim_cfg, task_cfg = make_configs({"world": "env1"}, {"random_start": 0.0})
    vec = VectorSim(load_world("env1"), sim_cfg, task_cfg, 2, 0)
    episodes = BatchEpisodes(vec.task, 2, n_step=5, gamma=0.9)
    try:
        reset = episodes.needs_reset()
        assert reset.tolist() == [True, True]
        still = np.zeros((2, 3), np.float32)
        episodes.update(with_stamp(vec.step(np.zeros((2, 3)), reset), 0), still, reset)
        for k in range(1, 4):  # 3 steps: fewer than n_step, so nothing is ready yet
            reset = episodes.needs_reset()
            out, done = episodes.update(with_stamp(vec.step(np.zeros((2, 3))), k), still, reset)
            assert out == [] and done == []
        aborted = episodes.abort_all()
        assert [(a.env, a.steps, a.outcome) for a in aborted] == [(0, 3, "aborted"),
                                                                  (1, 3, "aborted")]
        assert aborted[0].duration == pytest.approx(0.6)
        assert episodes.needs_reset().all() and all(len(b) == 0 for b in episodes.builders)
        with pytest.raises(ValueError, match="without a running episode"):
            episodes.update(with_stamp(vec.state(), 5), still, np.zeros(2, bool))
    finally:
        vec.close()
    with pytest.raises(ValueError, match="n_envs must be >= 1"):
        BatchEpisodes(vec.task, 0, 5, 0.9)
