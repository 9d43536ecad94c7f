"""The ROS-free batched core (hydrone_sim.vector): N envs stepped together equal N separate
HydroneNavEnv instances bit for bit, with the same seeds, resets and actions."""

from __future__ import annotations

import numpy as np
import pytest
from hydrone_sim.config import make_configs
from hydrone_sim.env import HydroneNavEnv
from hydrone_sim.vector import VectorSim, env_seed
from hydrone_sim.world import load_world


def test_env_seed_keeps_env0_and_separates_the_others():
    assert env_seed(7, 0) == 7
    seeds = {env_seed(s, i) for s in range(20) for i in range(1, 20)}
    assert len(seeds) == 19 * 20  # all distinct
    assert not seeds & set(range(40))  # no env i > 0 repeats another node's env 0 (seed + i)
    assert all(0 <= s < 2**63 for s in seeds)
    # env 0 of a node is the node seed's own stream: the single-env sim's numbers.
    a = np.random.default_rng(env_seed(3, 0)).integers(2**63, size=4)
    assert a.tolist() == np.random.default_rng(3).integers(2**63, size=4).tolist()


@pytest.mark.parametrize("world, sim_overrides, start_radius", [
    ("env2", {}, 0.0),
    ("env2", {}, 2.5),
    ("env3", {"cmd_noise": 0.05, "lidar_noise": 0.02, "vertical_rangefinders": True}, 0.0),
    ("env3", {"randomize_lidar_noise": 0.05, "lidar_dropout": 0.05, "randomize_cmd_noise": 0.1,
              "randomize_response_lag": 0.5, "randomize_drone_size": 0.2}, 0.0),
])
def test_vector_equals_separate_envs_bit_for_bit(world, sim_overrides, start_radius):
    n, seed, steps = 3, 11, 120
    sim_cfg, task_cfg = make_configs(
        dict(sim_overrides, world=world),
        {"max_steps": 40, "random_start": 0.5, "start_radius": start_radius})
    vec = VectorSim(load_world(world), sim_cfg, task_cfg, n, seed)
    envs = [HydroneNavEnv(world=world, sim_config=sim_cfg, task_config=task_cfg)
            for _ in range(n)]
    rng = np.random.default_rng(5)
    try:
        reset = np.ones(n, bool)
        cmds = np.zeros((n, 3))
        state = vec.step(cmds, reset, seed=seed)
        obs = [env.reset(seed=env_seed(seed, i))[0] for i, env in enumerate(envs)]
        resets = 0
        actions = np.zeros((n, 3), np.float32)
        for k in range(steps):
            for i, env in enumerate(envs):
                where = f"step {k} env {i}"
                assert state.ranges[i].tobytes() == env.sim.ranges().tobytes(), where
                assert state.positions[i].tobytes() == env.sim.pose[0].tobytes(), where
                assert state.quaternions[i].tobytes() == env.sim.pose[1].tobytes(), where
                assert bool(state.in_contact[i]) == env.sim.in_contact(), where
                assert state.goals[i].tobytes() == env.goal.tobytes(), where
                assert state.steps[i] == env._steps, where
                # the task on the vector's numbers gives the env's observation
                prev = None if state.steps[i] == 0 else actions[i]
                vec_obs = vec.task.observe(state.ranges[i], state.positions[i],
                                           state.quaternions[i], state.goals[i], prev)
                assert vec_obs.tobytes() == obs[i].tobytes(), where
            actions = rng.uniform(-1, 1, (n, 3)).astype(np.float32)
            # every 7th step and at episode ends an env is reset: resets inside a batch
            reset = np.zeros(n, bool)
            for i, env in enumerate(envs):
                if (k + i) % 7 == 0 or env._steps >= 40:
                    reset[i] = True
                    obs[i] = env.reset()[0]
                else:
                    obs[i] = env.step(actions[i])[0]
            resets += int(reset.sum())
            state = vec.step(vec.task.action_to_cmd(actions), reset)
        assert resets > 20 and (vec.episodes > 3).all()
        assert vec.episodes.tolist() == [env._resets - 1 for env in envs]
    finally:
        vec.close()
        for env in envs:
            env.close()


def test_given_goals_and_bad_input():
    sim_cfg, task_cfg = make_configs({"world": "env1"}, {"random_start": 0.0})
    vec = VectorSim(load_world("env1"), sim_cfg, task_cfg, 2, seed=0)
    try:
        goals = np.array([[1.0, 2.0, 1.5], [np.nan, 0.0, 0.0]])  # env 1: sampled
        state = vec.step(np.zeros((2, 3)), np.ones(2, bool), goals)
        assert state.goals[0].tolist() == [1.0, 2.0, 1.5]
        assert np.isfinite(state.goals[1]).all() and state.goals[1].tolist() != [1.0, 2.0, 1.5]
        assert state.positions.tolist() == [[0.0, 0.0, 2.5]] * 2 and state.steps.tolist() == [0, 0]
        state = vec.step(np.array([[0.25, 0.0, 0.0], [0.0, 0.0, -0.25]]))
        assert state.positions[0].tolist() == pytest.approx([0.05, 0.0, 2.5])
        assert state.positions[1].tolist() == pytest.approx([0.0, 0.0, 2.45])
        assert state.steps.tolist() == [1, 1]
        with pytest.raises(ValueError, match=r"shape \(2, 3\)"):
            vec.step(np.zeros((3, 3)))
    finally:
        vec.close()
    with pytest.raises(ValueError, match="n_envs must be an integer >= 1"):
        VectorSim(load_world("env1"), sim_cfg, task_cfg, 0)
