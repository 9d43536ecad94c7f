"""HydroneNav-v0: registration, the env checker, seeding, options, episodes end as they should."""

from __future__ import annotations

import warnings

import gymnasium as gym
import hydrone_sim
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hydrone_sim.env import HydroneNavEnv


def rollout(env, seed, n_steps=150, actions_seed=1):
    actions = np.random.default_rng(actions_seed).uniform(-1, 1, (n_steps, 3)).astype(np.float32)
    obs, info = env.reset(seed=seed)
    rows = [np.concatenate([obs, info["position"], info["goal"]])]
    for action in actions:
        obs, reward, terminated, truncated, info = env.step(action)
        rows.append(np.concatenate([obs, info["position"], [reward, terminated, truncated]]))
        if terminated or truncated:
            obs, info = env.reset()
            rows.append(np.concatenate([obs, info["position"], info["goal"]]))
    return np.concatenate(rows)


def test_registered_on_import_and_made_by_id():
    assert hydrone_sim.ENV_ID in gym.registry
    env = gym.make("HydroneNav-v0", world="env2")
    assert env.unwrapped.world.name == "env2"
    assert env.observation_space.shape == (26,) and env.action_space.shape == (3,)
    env.close()


@pytest.mark.parametrize(
    "kwargs",
    [{"world": "env1"}, {"world": "env3", "eval_mode": True},
     {"world": "env2", "task_config": {"include_prev_action": True, "observe_altitude": True,
                                       "clearance_penalty": 1.0},
      "sim_config": {"vertical_rangefinders": True, "lidar_noise": 0.02, "cmd_noise": 0.1}},
     {"world": "random", "sim_config": {"randomize_lidar_noise": 0.05, "lidar_dropout": 0.1,
                                        "randomize_drone_size": 0.2}}],
    ids=["env1", "env3-eval", "env2-sensors", "random-randomised"],
)  # fmt: skip
def test_passes_the_gymnasium_env_checker_without_warnings(kwargs):
    env = HydroneNavEnv(**kwargs)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env, skip_render_check=True)
    env.close()


def test_same_seed_and_actions_give_the_same_trajectory_bit_for_bit():
    noisy = {"cmd_noise": 0.2, "lidar_noise": 0.05}
    a = rollout(HydroneNavEnv("env2", sim_config=noisy), seed=42)
    b = rollout(HydroneNavEnv("env2", sim_config=noisy), seed=42)
    c = rollout(HydroneNavEnv("env2", sim_config=noisy), seed=43)
    assert a.tobytes() == b.tobytes()
    assert a.shape != c.shape or not np.array_equal(a, c)


def test_two_envs_in_one_process_do_not_interfere():
    alone = rollout(HydroneNavEnv("env3"), seed=5)
    env_a, env_b = HydroneNavEnv("env3"), HydroneNavEnv("env1")
    env_b.reset(seed=9)
    obs, info = env_a.reset(seed=5)
    rows = [np.concatenate([obs, info["position"], info["goal"]])]
    actions = np.random.default_rng(1).uniform(-1, 1, (150, 3)).astype(np.float32)
    for action in actions:
        env_b.step(-action)  # interleaved steps of another client
        obs, reward, terminated, truncated, info = env_a.step(action)
        rows.append(np.concatenate([obs, info["position"], [reward, terminated, truncated]]))
        if terminated or truncated:
            obs, info = env_a.reset()
            rows.append(np.concatenate([obs, info["position"], info["goal"]]))
    assert np.concatenate(rows).tobytes() == alone.tobytes()


def test_options_set_goal_and_start_and_info_reports_them():
    env = HydroneNavEnv("env1")
    obs, info = env.reset(seed=0, options={"goal": [2.0, 0.0, 2.5], "start": [0.5, 0.0, 2.5]})
    np.testing.assert_array_equal(info["goal"], [2.0, 0.0, 2.5])
    np.testing.assert_array_equal(info["position"], [0.5, 0.0, 2.5])
    assert info["distance"] == pytest.approx(1.5) and obs[23] == pytest.approx(1.5)
    assert info["outcome"] == "running" and info["step"] == 0
    s = np.sqrt(0.5)
    obs, info = env.reset(options={"start": ([0.0, 0.0, 2.0], [0.0, 0.0, s, s])})
    assert env.sim.yaw == pytest.approx(np.pi / 2)
    for bad, message in [({"goal": [1.0, 2.0]}, "goal must be 3 finite"),
                         ({"goal": [np.nan, 0, 1]}, "goal must be 3 finite"),
                         ({"speed": 3}, "unknown reset option 'speed'")]:  # fmt: skip
        with pytest.raises(ValueError, match=message):
            env.reset(options=bad)


def test_eval_mode_cycles_the_four_fixed_targets():
    env = HydroneNavEnv("env2", eval_mode=True)
    goals = [env.reset(seed=0)[1]["goal"]] + [env.reset()[1]["goal"] for _ in range(4)]
    np.testing.assert_array_equal(goals[:4], env.world.eval_targets)
    np.testing.assert_array_equal(goals[4], goals[0])
    np.testing.assert_array_equal(env.reset(seed=3)[1]["goal"], goals[0])  # cycle restarts


def test_training_goals_are_sampled_from_the_seed():
    env = HydroneNavEnv("env3")
    _, info = env.reset(seed=11)
    first, start = info["goal"], info["position"]
    again = env.reset(seed=11)[1]["goal"]
    other = env.reset(seed=12)[1]["goal"]
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)
    assert env.task.goal_is_valid(first, start=start)


def test_random_starts_only_in_training_episodes():
    env = HydroneNavEnv("env2", task_config={"random_start": 0.5})
    env.reset(seed=5)
    starts = np.array([env.reset()[1]["position"] for _ in range(400)])
    at_world = np.all(starts == env.world.start_position, axis=1)
    assert 0.4 < at_world.mean() < 0.6  # about half at the world's start
    others = starts[~at_world]
    assert env.world.clearance(others).min() >= env.task_config.goal_clearance
    assert np.all((others >= env.world.goal_low) & (others <= env.world.goal_high))
    assert np.ptp(others[:, 0]) > 5.0 and np.ptp(others[:, 2]) > 2.0  # spread over the region
    yaws = []
    for _ in range(50):
        _, info = env.reset()
        if not np.array_equal(info["position"], env.world.start_position):
            yaws.append(env.sim.yaw)
    assert np.ptp(yaws) > 4.0  # uniform yaw, not the world's 0
    # A given goal, a given start or eval mode: always the world's start (or the given one).
    for _ in range(20):
        np.testing.assert_array_equal(
            env.reset(options={"goal": [3.0, 0.0, 2.0]})[1]["position"], env.world.start_position
        )
    evaluation = HydroneNavEnv("env2", eval_mode=True, task_config={"random_start": 1.0})
    for seed in range(10):
        np.testing.assert_array_equal(evaluation.reset(seed=seed)[1]["position"],
                                      evaluation.world.start_position)  # fmt: skip
    paper = HydroneNavEnv("env2", task_config={"random_start": 0.0})
    for seed in range(10):
        np.testing.assert_array_equal(paper.reset(seed=seed)[1]["position"],
                                      paper.world.start_position)  # fmt: skip


def test_flying_straight_at_the_goal_arrives_with_200():
    env = HydroneNavEnv("env1")
    env.reset(seed=0, options={"goal": [2.02, 0.0, 2.5]})
    rewards = []
    for _ in range(100):
        obs, reward, terminated, truncated, info = env.step(np.array([1.0, 0.0, 0.0], np.float32))
        rewards.append(reward)
        if terminated or truncated:
            break
    # 2.02 - 0.85 = 1.17 m at 0.05 m per step: the 24th step is the first within 0.85 m.
    assert (len(rewards), info["outcome"], terminated, truncated) == (24, "arrived", True, False)
    assert rewards[-1] == 200.0 and sum(rewards[:-1]) == 0.0


def test_flying_at_a_wall_collides_with_minus_20():
    env = HydroneNavEnv("env1")
    env.reset(seed=0, options={"goal": [-3.0, 0.0, 2.5], "start": [3.5, 0.0, 2.5]})
    for _ in range(100):
        obs, reward, terminated, truncated, info = env.step(np.array([1.0, 0.0, 0.0], np.float32))
        if terminated or truncated:
            break
    assert (info["outcome"], reward, terminated) == ("collision", -20.0, True)
    assert info["position"][0] == pytest.approx(4.9 - 0.65, abs=0.051)  # the range rule first


def test_climbing_into_the_overhead_bar_of_env3_collides():
    env = HydroneNavEnv("env3")
    env.reset(seed=0, options={"goal": [-3.0, 0.0, 2.5], "start": [2.8, 1.0, 2.85]})
    outcomes = []
    for _ in range(10):
        obs, reward, terminated, truncated, info = env.step(np.array([0.0, 0.0, 1.0], np.float32))
        outcomes.append(info["outcome"])
        if terminated:
            break
    assert outcomes[-1] == "collision" and reward == -20.0
    assert obs[:23].min() * 10.0 > 0.65  # the scan saw nothing close: contact ended it


def test_hovering_times_out_by_truncation():
    env = HydroneNavEnv("env1", task_config={"max_steps": 20})
    env.reset(seed=0, options={"goal": [3.0, 3.0, 1.5]})
    for step in range(1, 21):
        obs, reward, terminated, truncated, info = env.step(np.zeros(3, np.float32))
        assert reward == 0.0 and not terminated
        assert truncated == (step == 20)
    assert info["outcome"] == "timeout"


def test_world_and_sensor_options_reach_the_sim():
    env = HydroneNavEnv("env3", sim_config={"n_beams": 40, "range_max": 6.0})
    assert env.sim_config.world == "env3" and env.sim.scan().shape == (40,)
    assert env.observation_space.shape == (43,) and env.task.obs_dim == 43
    obs, _ = env.reset(seed=0)
    assert obs[:40].max() <= 1.0 and np.any(obs[:40] == 1.0)  # some beams see nothing in 6 m
    with pytest.raises(ValueError, match="render_mode 'human' is not supported"):
        HydroneNavEnv(render_mode="human")
    with pytest.raises(ValueError, match="unknown SimConfig setting 'beams'"):
        HydroneNavEnv(sim_config={"beams": 3})


def test_bad_world_is_a_one_line_error():
    from hydrone_sim.world import WorldError

    with pytest.raises(WorldError, match="unknown world 'nowhere'"):
        gym.make("HydroneNav-v0", world="nowhere")


def test_the_core_never_imports_rclpy_and_the_package_import_is_light():
    import subprocess
    import sys

    probe = (
        "import sys, hydrone_sim; light = 'pybullet' not in sys.modules;"
        "import hydrone_sim.env, hydrone_sim.task, hydrone_sim.physics;"
        "print(light, 'rclpy' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["True", "False"]
