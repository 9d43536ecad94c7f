"""NavTask: observation layout, every reward case, goal sampling, evaluation targets."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb
import pytest
from hydrone_sim.config import SimConfig, TaskConfig, beam_angles, make_configs
from hydrone_sim.task import NavTask
from hydrone_sim.world import available_worlds, load_world, quaternion_from_rpy, reachable

IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])
FAR = np.full(23, np.inf, dtype=np.float32)  # nothing in sight


def make_task(world="env1", sim=None, **task) -> NavTask:
    return NavTask(load_world(world), TaskConfig(**task), sim or SimConfig())


def outcome(task, position, goal=(3.0, 3.0, 1.5), ranges=FAR, contact=False, step=1, **kw):
    return task.outcome(ranges, np.array(position, float), IDENTITY, np.array(goal, float),
                        contact, step, **kw)  # fmt: skip


# --- observation ------------------------------------------------------------------------------


def test_observation_layout_and_normalisation():
    task = make_task()
    assert task.obs_dim == 26 and task.act_dim == 3
    ranges = np.full(23, np.inf, dtype=np.float32)
    ranges[:3] = [2.5, 0.5, 10.0]
    position = np.array([1.0, 1.0, 2.0])
    goal = np.array([4.0, 5.0, 7.0])  # dx 3, dy 4, dz 5: horizontal distance 5
    yaw = 0.5
    obs = task.observe(ranges, position, quaternion_from_rpy(0, 0, yaw), goal)
    assert obs.dtype == np.float32 and obs.shape == (26,)
    np.testing.assert_allclose(obs[:3], [0.25, 0.05, 1.0])
    assert np.all(obs[3:23] == 1.0)  # +inf: no return
    assert obs[23] == pytest.approx(math.sqrt(50), rel=1e-6)
    assert obs[24] == pytest.approx(math.atan2(4, 3) - yaw, rel=1e-6)
    assert obs[25] == pytest.approx(math.pi / 4, rel=1e-6)  # atan2(dz, horizontal), not dx


def test_yaw_error_wraps_and_pitch_is_subtracted():
    task = make_task()
    behind_left = task.observe(FAR, np.zeros(3), quaternion_from_rpy(0, 0, -3.0), [-1.0, 0.1, 0])
    expected = math.remainder(math.atan2(0.1, -1.0) + 3.0, 2 * math.pi)
    assert behind_left[24] == pytest.approx(expected, rel=1e-6) and abs(expected) <= math.pi
    pitched = task.observe(FAR, np.zeros(3), quaternion_from_rpy(0, 0.2, 0), [1.0, 0.0, 1.0])
    assert pitched[25] == pytest.approx(math.pi / 4 - 0.2, rel=1e-6)


def test_nan_ranges_read_range_min_without_touching_the_input():
    task = make_task()
    ranges = FAR.copy()
    ranges[5] = np.nan
    obs = task.observe(ranges, np.zeros(3), IDENTITY, [1.0, 0, 0])
    assert obs[5] == pytest.approx(0.05) and np.isnan(ranges[5])
    assert outcome(task, (0, 0, 2.5), ranges=ranges).outcome == "collision"


def test_previous_action_and_vertical_ranges_extend_the_observation():
    sim = SimConfig(vertical_rangefinders=True)
    task = make_task(sim=sim, include_prev_action=True)
    assert task.n_ranges == 25 and task.obs_dim == 31
    ranges = np.concatenate([FAR, [np.inf, 2.5]]).astype(np.float32)
    obs = task.observe(ranges, np.zeros(3), IDENTITY, [1.0, 0, 0], [0.5, -2.0, 0.0])
    assert obs[24] == pytest.approx(0.25)  # down rangefinder
    np.testing.assert_array_equal(obs[-3:], [0.5, -1.0, 0.0])  # clipped
    first = task.observe(ranges, np.zeros(3), IDENTITY, [1.0, 0, 0], None)
    np.testing.assert_array_equal(first[-3:], 0.0)
    with pytest.raises(ValueError, match="expected 25 ranges"):
        task.observe(FAR, np.zeros(3), IDENTITY, [1.0, 0, 0])
    # A collision needs the horizontal beams: the down rangefinder at 0.3 m is not one.
    low = ranges.copy()
    low[-1] = 0.3
    assert outcome(task, (0, 0, 0.5), ranges=low).outcome == "running"


def test_altitude_joins_the_observation_before_the_previous_action():
    task = make_task(observe_altitude=True, include_prev_action=True)
    assert task.obs_dim == 30
    for z, expected in ((2.1, 0.5), (0.2, 0.0), (4.0, 1.0), (5.0, 1.0), (-1.0, 0.0)):
        obs = task.observe(FAR, np.array([0.0, 0.0, z]), IDENTITY, [1.0, 0, 0], [0.5, 0, 0])
        assert obs[26] == pytest.approx(expected)  # (z - 0.2) / (4.0 - 0.2), clipped
        np.testing.assert_array_equal(obs[27:], [0.5, 0.0, 0.0])
    # the blocks before it are the plain observation's
    plain = make_task().observe(FAR, np.array([0.0, 0.0, -1.0]), IDENTITY, [1.0, 0, 0])
    np.testing.assert_array_equal(obs[:26], plain)


def test_clearance_penalty_costs_each_m_inside_the_margin_and_is_off_by_default():
    near = FAR.copy()
    near[4] = 0.8
    assert outcome(make_task(), (0, 0, 2.5), ranges=near).reward == 0.0
    task = make_task(clearance_penalty=5.0, clearance_margin=1.0)
    assert outcome(task, (0, 0, 2.5), ranges=near).reward == pytest.approx(-1.0)
    assert outcome(task, (0, 0, 2.5)).reward == 0.0  # nothing within the margin
    vertical = make_task(sim=SimConfig(vertical_rangefinders=True), clearance_penalty=5.0)
    low = np.concatenate([FAR, [np.inf, 0.3]]).astype(np.float32)  # the floor is not an obstacle
    assert outcome(vertical, (0, 0, 2.5), ranges=low).reward == 0.0
    near[4] = np.nan  # too close to measure: range_min 0.5, a collision, and the penalty
    hit = outcome(task, (0, 0, 2.5), ranges=near)
    assert hit.outcome == "collision" and hit.reward == pytest.approx(-20.0 - 2.5)
    with pytest.raises(ValueError, match="clearance_penalty must be >= 0"):
        make_configs(task={"clearance_penalty": -1.0})


def test_observation_bounds_hold_the_observations():
    task = make_task("env3", include_prev_action=True, observe_altitude=True, scan_history=2,
                     scan_grid=5)
    low, high = task.observation_bounds()
    rng = np.random.default_rng(0)
    obs = None
    for _ in range(200):
        position = rng.uniform([-4.9, -4.9, 0], [4.9, 4.9, 4.5])
        goal = task.sample_goal(rng)
        q = quaternion_from_rpy(0, 0, rng.uniform(-4, 4))
        ranges = rng.uniform(0.0, 12.0, task.n_ranges).astype(np.float32)
        obs = task.observe(ranges, position, q, goal, rng.uniform(-1, 1, 3), obs)
        assert np.all(obs >= low) and np.all(obs <= high)


def test_scan_history_appends_the_earlier_scans_newest_first():
    task = make_task(include_prev_action=True, scan_history=3)
    n = task.n_ranges
    assert task.obs_dim == n + 3 + 3 + 2 * n
    scans = [np.full(n, r, np.float32) for r in (1.0, 2.0, 3.0, 4.0)]  # / range_max 10 m
    goal, act = [1.0, 0, 0], np.array([0.5, 0.0, 0.0], np.float32)
    obs = task.observe(scans[0], np.zeros(3), IDENTITY, goal)  # a reset: this scan repeated
    np.testing.assert_allclose(obs[n + 6:], np.full(2 * n, 0.1), rtol=1e-6)
    for k in (1, 2, 3):
        obs = task.observe(scans[k], np.zeros(3), IDENTITY, goal, act, obs)
    # step 3: its own scan first, then those of steps 2 and 1; step 0's has dropped out
    np.testing.assert_allclose(obs[:n], 0.4, rtol=1e-6)
    np.testing.assert_allclose(obs[n + 6:n + 6 + n], 0.3, rtol=1e-6)
    np.testing.assert_allclose(obs[n + 6 + n:], 0.2, rtol=1e-6)
    np.testing.assert_array_equal(obs[n + 3:n + 6], act)  # the blocks before stay in place
    plain = make_task(include_prev_action=True).observe(scans[3], np.zeros(3), IDENTITY, goal,
                                                        act)
    np.testing.assert_array_equal(obs[:n + 6], plain)
    with pytest.raises(ValueError, match="expected a previous observation of 75 values"):
        task.observe(scans[0], np.zeros(3), IDENTITY, goal, act, plain)
    with pytest.raises(ValueError, match="scan_history must be an integer >= 1"):
        make_configs(task={"scan_history": 0})


def test_scan_grid_is_the_outlines_clearance_around_the_drone():
    """A wall 1 m ahead, seen by three beams: the grid's cells read their distance to it / 0.6
    m (clipped to 1), x-major from behind-right to ahead-left; the blocks before stay."""
    task = make_task(include_prev_action=True, scan_history=2, scan_grid=11)
    n, n_grid = task.n_ranges, 11
    assert task.obs_dim == n + 3 + 3 + n + 121
    angles = beam_angles(23, 2 * math.pi)  # beam 11 straight ahead
    ranges = FAR.copy()
    for i in (10, 11, 12):  # the beams ahead: a wall across x = 1 m
        ranges[i] = 1.0 / math.cos(angles[i])
    obs = task.observe(ranges, np.zeros(3), IDENTITY, [3.0, 0, 0])
    grid = obs[2 * n + 6:].reshape(n_grid, n_grid)  # [x index, y index], 0.3 m apart
    axis = np.linspace(-1.5, 1.5, n_grid)
    wall_y = math.tan(angles[12])  # the outline spans y in [-wall_y, wall_y] at x = 1
    for i, x in enumerate(axis):
        for j, y in enumerate(axis):
            d = math.hypot(x - 1.0, max(abs(y) - wall_y, 0.0))
            assert grid[i, j] == pytest.approx(min(d / 0.6, 1.0), abs=1e-5), (x, y)
    assert grid[8, 5] == pytest.approx(0.1 / 0.6, abs=1e-5)  # 0.9 m ahead: 0.1 m from it
    assert grid[:6].min() == 1.0  # nothing behind or beside within 0.6 m
    plain = make_task(include_prev_action=True, scan_history=2).observe(
        ranges, np.zeros(3), IDENTITY, [3.0, 0, 0])
    np.testing.assert_array_equal(obs[:2 * n + 6], plain)
    assert (task.observe(FAR, np.zeros(3), IDENTITY, [3.0, 0, 0])[2 * n + 6:] == 1.0).all()
    with pytest.raises(ValueError, match="scan_grid must be an integer >= 0"):
        make_configs(task={"scan_grid": -1})
    with pytest.raises(ValueError, match="scan_grid_range must be > 0"):
        make_configs(task={"scan_grid_range": 0.0})


def test_action_to_cmd_scales_in_the_pinned_order():
    task = make_task()
    np.testing.assert_allclose(task.action_to_cmd([1.0, -1.0, 0.5]), [0.25, -0.1, 0.125])
    np.testing.assert_allclose(task.action_to_cmd([3.0, 0.0, -7.0]), [0.25, 0.0, -0.25])


# --- rewards ----------------------------------------------------------------------------------


def test_arrival():
    task = make_task()
    result = outcome(task, (3.0, 3.0, 2.3))  # 0.8 m from the goal
    assert result == (200.0, True, False, "arrived")
    assert outcome(task, (3.0, 3.0, 2.4)).outcome == "running"  # 0.9 m


def test_arrival_with_a_collision_is_a_collision():
    task = make_task()
    assert outcome(task, (3.0, 3.0, 2.0), contact=True) == (-20.0, True, False, "collision")


@pytest.mark.parametrize(
    ("position", "nearest", "contact", "cause"),
    [((0, 0, 2.5), 0.64, False, "scan"), ((0, 0, 0.19), 5.0, False, "altitude"),
     ((0, 0, 4.01), 5.0, False, "altitude"), ((0, 0, 2.5), 5.0, True, "contact"),
     ((0, 0, 4.01), 0.6, True, "altitude"), ((0, 0, 2.5), 0.6, True, "scan")],
    ids=["min-range", "too-low", "too-high", "contact", "all-three", "scan-and-contact"],
)  # fmt: skip
def test_each_collision_rule_and_its_cause(position, nearest, contact, cause):
    task = make_task()
    ranges = FAR.copy()
    ranges[7] = nearest
    assert outcome(task, position, ranges=ranges, contact=contact) == (-20.0, True, False,
                                                                       "collision")  # fmt: skip
    assert task.collision_cause(ranges, np.array(position, float), contact) == cause


def test_the_edges_of_the_collision_rules_are_not_collisions():
    task = make_task()
    ranges = FAR.copy()
    ranges[7] = 0.65
    for position in [(0, 0, 0.2), (0, 0, 4.0), (0, 0, 2.5)]:
        assert outcome(task, position, ranges=ranges).outcome == "running"
        assert task.collision_cause(ranges, np.array(position, float), False) is None


def test_timeout_is_truncation_not_termination():
    task = make_task()
    assert outcome(task, (0, 0, 2.5), step=499) == (0.0, False, False, "running")
    assert outcome(task, (0, 0, 2.5), step=500) == (0.0, False, True, "timeout")
    assert outcome(task, (3.0, 3.0, 1.5), step=500).outcome == "arrived"


def test_shaping_is_off_by_default_and_rewards_progress_when_on():
    off = make_task()
    assert outcome(off, (0, 0, 2.5), prev_distance=9.0).reward == 0.0
    on = make_task(shaping=2.0)
    here = math.dist((0, 0, 2.5), (3, 3, 1.5))
    assert outcome(on, (0, 0, 2.5), prev_distance=here + 0.1).reward == pytest.approx(0.2)
    assert outcome(on, (0, 0, 2.5)).reward == 0.0  # no previous distance: nothing to shape
    assert outcome(on, (3, 3, 2), prev_distance=1.0).reward == pytest.approx(201.0)


# --- goals and targets ------------------------------------------------------------------------


def _touches_sphere(world, goals: np.ndarray, radius: float) -> np.ndarray:
    """Independent check in pybullet: does a sphere at each goal touch any obstacle?"""
    client = pb.connect(pb.DIRECT)
    try:
        bodies = []
        for o in world.obstacles:
            if hasattr(o, "size"):
                shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=(o.size / 2).tolist(),
                                                physicsClientId=client)  # fmt: skip
            else:
                shape = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=o.radius,
                                                height=o.length, physicsClientId=client)  # fmt: skip
            bodies.append(pb.createMultiBody(0, shape, basePosition=o.center.tolist(),
                          baseOrientation=o.quaternion.tolist(), physicsClientId=client))  # fmt: skip
        probe = pb.createMultiBody(
            0,
            pb.createCollisionShape(pb.GEOM_SPHERE, radius=radius, physicsClientId=client),
            physicsClientId=client,
        )
        hits = []
        for goal in goals:
            pb.resetBasePositionAndOrientation(probe, goal.tolist(), [0, 0, 0, 1],
                                               physicsClientId=client)  # fmt: skip
            hits.append(any(pb.getClosestPoints(probe, b, 0.0, physicsClientId=client)
                            for b in bodies))  # fmt: skip
        return np.array(hits)
    finally:
        pb.disconnect(client)


@pytest.mark.slow
@pytest.mark.parametrize("name", available_worlds())
def test_ten_thousand_goals_keep_clear_of_every_obstacle(name):
    task = make_task(name)
    world = task.world
    rng = np.random.default_rng(7)
    start = world.start_position
    goals = np.array([task.sample_goal(rng, start=start) for _ in range(10_000)])
    assert np.all(goals >= world.goal_low) and np.all(goals <= world.goal_high)
    assert world.clearance(goals).min() >= task.config.goal_clearance
    assert np.linalg.norm(goals - start, axis=1).min() >= task.config.min_goal_distance
    # The region is covered, not just a corner of it.
    assert np.all(goals.min(axis=0) < world.goal_low + 0.3)
    assert np.all(goals.max(axis=0) > world.goal_high - 0.3)
    assert not _touches_sphere(world, goals[:2000], task.config.goal_clearance - 0.01).any()


def test_goal_sampling_is_seeded_and_rejects_bad_goals():
    task = make_task("env2")
    a = [task.sample_goal(np.random.default_rng(3)) for _ in range(2)]
    np.testing.assert_array_equal(a[0], a[1])
    assert not task.goal_is_valid([2.0, 2.0, 1.0])  # inside a pillar
    assert not task.goal_is_valid([2.0, 2.0 - 0.6 - 0.5, 1.0])  # too close to it
    assert task.goal_is_valid([0.0, 0.0, 1.0]) and not task.goal_is_valid([0, 0, 2.5], [0, 0, 2])
    blocked = make_task("env2", goal_clearance=5.0)
    with pytest.raises(RuntimeError, match="no goal in the goal region"):
        blocked.sample_goal(np.random.default_rng(0))


EVAL_TARGETS = {
    "env1": [(3, 3, 1.5), (-3, 3, 1.5), (-3, -3, 1.5), (3, -3, 1.5)],
    "env2": [(3.75, 3.75, 2.5), (-3.75, 3.75, 2.5), (-3.75, -3.75, 2.5), (3.75, -3.75, 2.5)],
    "env3": [(-3.5, 0, 1.5), (0, 3.5, 1.5), (0, -3.5, 1.5), (3.5, 3.0, 1.5)],
}
EVAL_TARGETS["env2_moved"] = EVAL_TARGETS["env2"]  # env2 with its pillars moved: its targets


@pytest.mark.parametrize("name", available_worlds())
def test_eval_targets_are_the_papers_clear_and_reachable(name):
    task = make_task(name)
    targets = task.eval_targets
    np.testing.assert_array_equal(targets, EVAL_TARGETS[name])
    assert task.world.clearance(targets).min() >= task.config.goal_clearance
    # Reachable along a path that never comes within 0.7 m of any obstacle (so neither the
    # 0.65 m range rule nor the body's contact can end it) between z 0.5 and 3.5.
    assert task.world.clearance(task.world.start_position) > 0.7, "the start is not free"
    axes, reached = reachable(task.world, clearance=0.7, z_range=(0.5, 3.5))
    for target in targets:
        index = tuple(int(round((target[i] - axes[i][0]) / 0.1)) for i in range(3))
        assert reached[index], f"{name}: target {target} cannot be reached"
    assert task.world.clearance(task.world.start_position) > 0.65 + 0.25


def test_sample_episode_draws_only_the_goal_when_off_and_a_valid_pose_when_on():
    rng, twin = np.random.default_rng(3), np.random.default_rng(3)
    paper = make_task("env3", random_start=0.0)
    start, goal = paper.sample_episode(rng)
    assert start is None  # the world's start
    np.testing.assert_array_equal(goal, paper.sample_goal(twin, start=paper.world.start_position))
    assert rng.random() == twin.random()  # off: nothing else drawn
    task = make_task("env3", random_start=1.0)
    for _ in range(50):
        (position, quaternion), goal = task.sample_episode(rng)
        assert task.goal_is_valid(position)
        assert task.goal_is_valid(goal, start=position)
        assert np.linalg.norm(quaternion) == pytest.approx(1.0)
        assert quaternion[0] == 0.0 and quaternion[1] == 0.0  # yaw only
    with pytest.raises(ValueError, match="random_start"):
        from hydrone_sim.config import make_configs

        make_configs(task={"random_start": 1.5})


def test_start_radius_puts_random_starts_near_the_goal():
    rng = np.random.default_rng(4)
    near = make_task("env2", random_start=1.0, start_radius=2.0)
    far = make_task("env2", random_start=1.0, start_radius=0.0)
    gaps = {}
    for name, task in (("near", near), ("far", far)):
        pairs = [task.sample_episode(rng) for _ in range(300)]
        starts = np.array([start[0] for start, _ in pairs])
        goals = np.array([goal for _, goal in pairs])
        assert task.world.clearance(starts).min() >= task.config.goal_clearance
        assert all(task.goal_is_valid(g, start=s) for s, g in zip(starts, goals, strict=True))
        gaps[name] = np.linalg.norm(starts - goals, axis=1)
    assert gaps["near"].max() <= 2.0 and gaps["near"].min() >= near.config.min_goal_distance
    assert np.mean(gaps["far"] > 2.0) > 0.5  # without it, most starts are farther
    with pytest.raises(ValueError, match="start_radius"):
        from hydrone_sim.config import make_configs

        make_configs(task={"start_radius": -1.0})


@pytest.mark.parametrize("sim_kw, task_kw", [
    ({}, {}),
    ({"vertical_rangefinders": True, "n_beams": 16, "fov": 3.0}, {"include_prev_action": True}),
    ({}, {"observe_altitude": True, "include_prev_action": True}),
    ({"vertical_rangefinders": True}, {"include_prev_action": True, "scan_history": 3}),
    ({}, {"scan_history": 2, "scan_grid": 7}),
])
def test_mirror_maps_a_state_to_its_mirror_image_in_a_symmetric_world(sim_kw, task_kw):
    """env2 is symmetric under y -> -y: the mirrored observation of a pose must be what the
    drone senses at the mirrored pose, before and after mirrored actions."""
    from hydrone_sim.physics import DroneSim

    world, sim_cfg = load_world("env2"), SimConfig(**sim_kw)
    task = NavTask(world, TaskConfig(**task_kw), sim_cfg)
    m = task.mirror()
    assert sorted(m.obs_index.tolist()) == list(range(task.obs_dim))  # a permutation
    sims = [DroneSim(world, sim_cfg, seed=0) for _ in range(2)]
    rng = np.random.default_rng(8)

    def observe(sim, goal, prev, prev_obs):
        position, quaternion = sim.pose
        return task.observe(sim.ranges(), position, quaternion, goal, prev, prev_obs)

    checked = 0
    for _ in range(6):
        (position, quaternion), goal = NavTask(world, TaskConfig(random_start=1.0),
                                               sim_cfg).sample_episode(rng)  # fmt: skip
        yaw = rng.uniform(-math.pi, math.pi)
        flip = np.array([1.0, -1.0, 1.0])
        sims[0].reset((position, quaternion_from_rpy(0, 0, yaw)))
        sims[1].reset((position * flip, quaternion_from_rpy(0, 0, -yaw)))
        prev, obs, mirrored = np.zeros(3, np.float32), None, None
        for _ in range(15):
            obs, mirrored = (observe(sims[0], goal, prev, obs),
                             observe(sims[1], goal * flip, prev * m.act_sign, mirrored))
            np.testing.assert_allclose(obs[m.obs_index] * m.obs_sign, mirrored, atol=2e-4)
            action = rng.uniform(-1, 1, 3).astype(np.float32)
            sims[0].step(task.action_to_cmd(action))
            sims[1].step(task.action_to_cmd(action * m.act_sign))
            prev = action
            checked += 1
    assert checked == 90
    # the map is not the identity: beams reverse and the yaw error changes sign
    assert m.obs_index[0] == task.n_beams - 1 and m.obs_sign[task.n_ranges + 1] == -1.0
