"""Every value bounded (issue 21 part 1): the task's observation bounds are tight and what the
learner enforces; sim states and commands outside what the world can produce are refused."""

import math

import numpy as np
import pytest
from hydrone_sim.config import make_configs
from hydrone_sim.env import HydroneNavEnv
from hydrone_sim.task import NavTask, OutOfBounds
from hydrone_sim.world import load_world
from pdsac_learner.learner_node import BatchValidator, InvalidBatch, reward_bounds
from pdsac_learner.rogue import batch

N_STEP = 5


def task_of(world="env1", **task):
    sim_cfg, task_cfg = make_configs(task=task)
    return NavTask(load_world(world), task_cfg, sim_cfg)


@pytest.mark.parametrize("prev_action", [False, True])
@pytest.mark.parametrize("altitude", [False, True])
def test_observation_bounds_are_the_documented_ranges(prev_action, altitude):
    task = task_of(include_prev_action=prev_action, observe_altitude=altitude)
    low, high = task.observation_bounds()
    n = task.n_ranges
    assert low.dtype == high.dtype == np.float32 and low.shape == (task.obs_dim,)
    assert (low[:n] == 0).all() and (high[:n] == 1).all()
    assert low[n] == 0 and high[n] == pytest.approx(task.world.extent_diagonal())
    wlow, whigh = task.world.extent()
    assert high[n] == pytest.approx(float(np.linalg.norm(whigh - wlow)), rel=1e-6)
    assert high[n] < 20.0  # a 10 x 10 x 5 m room: not some loose 1e3
    np.testing.assert_allclose(low[n + 1:n + 3], -math.pi, rtol=1e-6)
    np.testing.assert_allclose(high[n + 1:n + 3], math.pi, rtol=1e-6)
    if altitude:
        assert (low[n + 3], high[n + 3]) == (0, 1)
    if prev_action:
        assert (low[n + 3 + altitude:] == -1).all() and (high[n + 3 + altitude:] == 1).all()
    assert task.obs_dim == n + 3 + altitude + 3 * prev_action


@pytest.mark.parametrize("world", ["env1", "env3"])
def test_observations_of_real_episodes_stay_inside_the_bounds(world):
    """Random-action episodes of the gym env (the actors' code): every observation is inside
    the bounds, so the learner's check never refuses genuine experience."""
    env = HydroneNavEnv(world=world)
    low, high = env.task.observation_bounds()
    rng = np.random.default_rng(3)
    seen = []
    try:
        for episode in range(3):
            obs, _ = env.reset(seed=episode)
            seen.append(obs)
            for _ in range(150):
                obs, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 3))
                seen.append(obs)
                env.task.check_state(env.sim.scan(), *env.sim.pose, env.goal)
                if terminated or truncated:
                    break
    finally:
        env.close()
    seen = np.array(seen)
    assert (seen >= low).all() and (seen <= high).all()


@pytest.fixture
def validator():
    task = task_of()
    sim_cfg, task_cfg = make_configs()
    return BatchValidator(task.obs_dim, task.act_dim, N_STEP,
                          reward_bounds(task_cfg, sim_cfg, N_STEP, 0.99), range(1, 5), 100,
                          obs_bounds=task.observation_bounds())


@pytest.mark.parametrize("kind, column", [("huge_obs", 0), ("negative_range", 2),
                                          ("far_distance", 23), ("angle_range", 24)])
def test_impossible_observations_are_rejected(validator, kind, column):
    msg = batch(kind)
    with pytest.raises(InvalidBatch, match=f"obs outside the task's observation bounds "
                                           f"\\(column {column}:"):
        validator(msg)
    # The same values in next_obs are refused too.
    msg = batch("valid")
    msg.next_obs, msg.obs = batch(kind).obs, msg.next_obs
    with pytest.raises(InvalidBatch, match="next_obs outside"):
        validator(msg)


def test_valid_batch_and_edges_of_the_bounds_pass(validator):
    assert len(validator(batch("valid"))["rewards"]) == 4
    msg = batch("valid")
    low, high = task_of().observation_bounds()
    obs = np.frombuffer(msg.obs, np.float32).reshape(4, -1).copy()
    obs[0], obs[1] = low, high  # exactly on the bounds (float32 pi included)
    msg.obs = obs.ravel().tolist()
    assert len(validator(msg)["obs"]) == 4


def test_check_state_refuses_what_the_world_cannot_produce():
    task = task_of()
    ranges = np.full(task.n_ranges, 5.0, np.float32)
    ranges[[0, 1]] = np.inf, np.nan  # no return / too close: both legal (observe handles them)
    pos, quat, goal = np.array([0.0, 0.0, 2.5]), np.array([0.0, 0.0, 0.0, 1.0]), np.ones(3)
    task.check_state(ranges, pos, quat, goal)
    bad = [
        ("a range is negative", (np.where(np.arange(task.n_ranges) == 3, -1.0, ranges), pos,
                                 quat, goal)),
        ("position lies outside", (ranges, np.array([1e30, 0, 2]), quat, goal)),
        ("position has NaN", (ranges, np.array([np.nan, 0, 2]), quat, goal)),
        ("goal lies outside", (ranges, pos, quat, np.array([0, 0, 100.0]))),
        ("not a unit quaternion", (ranges, pos, np.array([0, 0, 0, 2.0]), goal)),
        ("expected 23 ranges", (ranges[:5], pos, quat, goal)),
    ]
    for message, args in bad:
        with pytest.raises(OutOfBounds, match=message):
            task.check_state(*args)
    # A batch of envs: one bad row refuses the batch.
    positions = np.tile(pos, (3, 1))
    task.check_state(np.tile(ranges, (3, 1)), positions, np.tile(quat, (3, 1)),
                     np.tile(goal, (3, 1)))
    positions[2, 2] = -50.0
    with pytest.raises(OutOfBounds, match="position"):
        task.check_state(np.tile(ranges, (3, 1)), positions, np.tile(quat, (3, 1)),
                         np.tile(goal, (3, 1)))


def test_check_commands_takes_what_action_to_cmd_gives():
    task = task_of()
    extremes = np.array([[1, 1, 1], [-1, -1, -1], [0.3, -0.2, 1]], np.float32)
    task.check_commands(task.action_to_cmd(extremes))
    for cmd, message in (([1e30, 0, 0], "exceeds the velocity limits"),
                         ([0, 0.2, 0], "exceeds"), ([0, 0, np.inf], "NaN or inf")):
        with pytest.raises(OutOfBounds, match=message):
            task.check_commands(np.array([[0, 0, 0], cmd]))
    task.check_goals(task.eval_targets)
    with pytest.raises(OutOfBounds, match="goal lies outside"):
        task.check_goals(np.array([[0.0, 0.0, -3.0]]))
