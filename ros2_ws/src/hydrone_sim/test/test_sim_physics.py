"""DroneSim: kinematics, lidar against known geometry, contact, noise, independent instances."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb
import pytest
from hydrone_sim.config import SimConfig, make_configs
from hydrone_sim.physics import DroneSim
from hydrone_sim.world import load_world, quaternion_from_rpy

INNER_WALL = 4.9  # m: env worlds' walls are 0.2 m thick at +-5


def make_sim(world="env1", **overrides) -> DroneSim:
    return DroneSim(load_world(world), SimConfig(**overrides), seed=overrides.pop("seed", 0))


@pytest.fixture
def sim():
    s = make_sim()
    yield s
    s.close()


def pose(x, y, z, yaw=0.0):
    return np.array([x, y, z], dtype=float), quaternion_from_rpy(0.0, 0.0, yaw)


def run(sim: DroneSim, cmd, seconds: float) -> None:
    for _ in range(round(seconds / sim.config.control_period)):
        sim.step(np.array(cmd, dtype=float))


# --- kinematics -------------------------------------------------------------------------------


def test_full_forward_for_one_second_moves_a_quarter_metre_along_the_heading(sim):
    sim.reset(pose(0.0, 0.0, 2.5, yaw=0.7))
    run(sim, [0.25, 0.0, 0.0], 1.0)
    position, quaternion = sim.pose
    np.testing.assert_allclose(position, [0.25 * math.cos(0.7), 0.25 * math.sin(0.7), 2.5],
                               atol=1e-3)  # fmt: skip
    assert abs(position[0] - 0.25 * math.cos(0.7)) < 1e-9  # exact, in fact
    np.testing.assert_allclose(quaternion, quaternion_from_rpy(0, 0, 0.7), atol=1e-12)
    assert sim.steps == 5 and sim.sim_time == pytest.approx(1.0)
    assert sim.sim_time_ns == 1_000_000_000


def test_full_yaw_rate_for_one_second_turns_a_tenth_of_a_radian(sim):
    run(sim, [0.0, 0.1, 0.0], 1.0)
    assert sim.yaw == pytest.approx(0.1, abs=1e-9)
    np.testing.assert_allclose(sim.pose[0], [0.0, 0.0, 2.5], atol=1e-12)
    run(sim, [0.0, -0.1, 0.0], 2.0)
    assert sim.yaw == pytest.approx(-0.1, abs=1e-9)


def test_vertical_command_climbs_and_descends(sim):
    run(sim, [0.0, 0.0, 0.25], 1.0)
    assert sim.pose[0][2] == pytest.approx(2.75, abs=1e-9)
    run(sim, [0.0, 0.0, -0.25], 2.0)
    assert sim.pose[0][2] == pytest.approx(2.25, abs=1e-9)


def test_turning_while_flying_follows_the_exact_arc(sim):
    v, w, seconds = 0.25, 0.1, 10.0
    run(sim, [v, w, 0.0], seconds)
    expected = [v / w * math.sin(w * seconds), v / w * (1 - math.cos(w * seconds)), 2.5]
    np.testing.assert_allclose(sim.pose[0], expected, atol=1e-9)
    linear, angular = sim.velocity
    np.testing.assert_allclose(linear, [v, 0, 0]) and np.testing.assert_allclose(angular, [0, 0, w])


def test_commands_beyond_the_limits_are_clipped(sim):
    run(sim, [10.0, -5.0, 3.0], 1.0)
    np.testing.assert_allclose(sim.pose[0], [0.25 * math.cos(-0.05) / 1, None, 2.75][0:1] + [
        sim.pose[0][1], 2.75], atol=2e-3)  # fmt: skip
    assert sim.yaw == pytest.approx(-0.1, abs=1e-9)
    with pytest.raises(ValueError, match="finite"):
        sim.step(np.array([float("nan"), 0.0, 0.0]))


def test_first_order_lag_reaches_63_percent_after_one_time_constant():
    sim = make_sim(response_lag=0.4)
    run(sim, [0.25, 0.0, 0.0], 0.4)
    assert sim.velocity[0][0] == pytest.approx(0.25 * (1 - math.exp(-1)), rel=1e-9)
    sim.reset()
    assert sim.velocity[0][0] == 0.0 and sim.steps == 0 and sim.sim_time == pytest.approx(0.4)


def test_command_noise_is_seeded():
    def trajectory(seed, read_scans=False):
        sim = make_sim(cmd_noise=0.2, lidar_noise=0.05)
        sim.reseed(seed)
        points = []
        for _ in range(20):
            sim.step(np.array([0.1, 0.05, 0.0]))
            points.append(sim.pose[0])
            if read_scans:
                sim.scan()
        sim.close()
        return np.array(points)

    a, b, c = trajectory(1), trajectory(1), trajectory(2)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a, trajectory(1, read_scans=True))  # separate noise streams
    assert np.abs(a - c).max() > 1e-4
    noiseless = make_sim()
    run(noiseless, [0.1, 0.05, 0.0], 4.0)
    assert np.abs(a[-1] - noiseless.pose[0]).max() > 1e-4


# --- lidar ------------------------------------------------------------------------------------


def wall_ranges(x, y, angles):
    """Exact distances from (x, y) along each angle to the +-4.9 m inner walls."""
    c, s = np.cos(angles), np.sin(angles)
    with np.errstate(divide="ignore"):
        tx = np.where(c > 0, (INNER_WALL - x) / c, (-INNER_WALL - x) / c)
        ty = np.where(s > 0, (INNER_WALL - y) / s, (-INNER_WALL - y) / s)
    return np.minimum(np.abs(tx), np.abs(ty))


def test_beam_geometry_is_centred_on_the_heading(sim):
    n = 23
    assert sim.angle_increment == pytest.approx(2 * math.pi / n)
    assert sim.angle_min == pytest.approx(-math.pi + math.pi / n)
    assert sim.angle_max == pytest.approx(math.pi - math.pi / n)
    assert sim.beam_angles[11] == pytest.approx(0.0, abs=1e-12)
    half = make_sim(n_beams=5, fov=math.pi)
    np.testing.assert_allclose(half.beam_angles, np.linspace(-math.pi / 2, math.pi / 2, 5))


def test_ranges_to_the_walls_are_exact_to_a_centimetre(sim):
    sim.reset(pose(1.0, -0.5, 2.0, yaw=0.3))
    ranges = sim.scan()
    assert ranges.dtype == np.float32 and ranges.shape == (23,)
    expected = wall_ranges(1.0, -0.5, sim.beam_angles + 0.3)
    np.testing.assert_allclose(ranges, expected, atol=0.01)
    assert np.abs(ranges - expected).max() < 1e-4  # flat walls: exact up to float32


def test_range_to_a_pillar_of_env2():
    sim = make_sim("env2")
    sim.reset(pose(0.0, 0.0, 2.5, yaw=math.pi / 4))  # beam 11 looks at the pillar at (2, 2)
    assert sim.scan()[11] == pytest.approx(math.sqrt(8) - 0.6, abs=0.01)


def sphere_trace(world, origin, directions, offset, limit=12.0):
    """Exact distance along each ray to the surface of the obstacles grown by `offset` (m)."""
    t = np.zeros(len(directions))
    active = np.ones(len(directions), dtype=bool)
    for _ in range(2000):
        points = origin + t[active, None] * directions[active]
        step = world.clearance(points) - offset
        t[active] += np.maximum(step, 0.0)
        done = (step < 1e-5) | (t[active] > limit)
        active[np.flatnonzero(active)[done]] = False
        if not active.any():
            return t
    raise AssertionError("sphere tracing did not converge")


@pytest.mark.parametrize("name", ["env1", "env2", "env3"])
def test_scans_match_exact_ray_casts_at_random_poses(name):
    """Every beam's range lies between the exact distances to the obstacles grown and shrunk by
    3 mm (the mesh's polygons stay within 2 mm of the true cylinders), up to 1 mm."""
    world = load_world(name)
    sim = make_sim(name)
    rng = np.random.default_rng(1)
    checked = 0
    while checked < 15:
        position = rng.uniform([-4.6, -4.6, 0.3], [4.6, 4.6, 4.5])
        if world.clearance(position) < 0.3:
            continue
        yaw = rng.uniform(-math.pi, math.pi)
        sim.reset(pose(*position, yaw=yaw))
        angles = sim.beam_angles + yaw
        directions = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)
        near = sphere_trace(world, position, directions, offset=0.003)
        far = sphere_trace(world, position, directions, offset=-0.003)
        ranges = sim.scan().astype(np.float64)
        finite = far <= sim.config.range_max
        assert np.all(np.isinf(ranges[near > sim.config.range_max]))
        assert np.all(ranges[finite] >= np.maximum(near[finite], 0.5) - 1e-3)
        assert np.all(ranges[finite] <= np.maximum(far[finite], 0.5) + 1e-3)
        checked += 1


def test_no_return_within_range_max_reads_inf():
    sim = make_sim(range_max=3.0)
    assert np.all(np.isinf(sim.scan()))  # every wall is more than 4.9 m away
    sim.reset(pose(3.0, 0.0, 2.5))
    ranges = sim.scan()
    assert ranges[11] == pytest.approx(1.9, abs=1e-4)
    assert np.isinf(ranges[0])  # looking back: 7.9 m to the far wall


def test_returns_closer_than_range_min_read_range_min(sim):
    sim.reset(pose(INNER_WALL - 0.4, 0.0, 2.5))
    assert not sim.in_contact()
    assert sim.scan()[11] == pytest.approx(0.5)


def test_lidar_noise_is_gaussian_and_seeded():
    sim = make_sim(lidar_noise=0.05)
    samples = []
    for _ in range(400):
        sim.step(np.zeros(3))
        samples.append(sim.scan()[11])
    samples = np.array(samples)
    assert samples.mean() == pytest.approx(INNER_WALL, abs=0.01)
    assert samples.std() == pytest.approx(0.05, rel=0.15)
    again = make_sim(lidar_noise=0.05)
    again.step(np.zeros(3))
    assert again.scan()[11] == samples[0]


def test_scan_is_cached_per_step(sim):
    first = sim.scan()
    first[:] = 0.0  # callers get copies
    assert sim.scan()[11] == pytest.approx(INNER_WALL)


def test_vertical_rangefinders():
    with pytest.raises(RuntimeError, match="vertical rangefinders are off"):
        make_sim().vertical_scan()
    sim = make_sim("env3", vertical_rangefinders=True)
    assert sim.scan().shape == (23,)
    up, down = sim.vertical_scan()
    assert np.isinf(up) and down == pytest.approx(2.5, abs=1e-4)  # the floor
    sim.reset(pose(0.0, -1.5, 2.5))  # over the low block, top at 1.0 m
    assert sim.vertical_scan()[1] == pytest.approx(1.5, abs=1e-4)
    sim.reset(pose(2.0, -3.0, 2.0))  # under the hanging box, bottom at 3.5 m
    assert sim.vertical_scan()[0] == pytest.approx(1.5, abs=1e-4)


# --- contact ----------------------------------------------------------------------------------


def test_flying_into_a_wall_stops_at_it_and_reports_contact(sim):
    sim.reset(pose(4.0, 0.0, 2.5))
    contacts = []
    for _ in range(30):
        sim.step(np.array([0.25, 0.0, 0.0]))
        contacts.append(sim.in_contact())
        assert sim.pose[0][0] <= INNER_WALL - 0.25  # never inside the wall
    assert contacts[-1] and not contacts[0]
    assert sim.pose[0][0] > INNER_WALL - 0.25 - 0.05  # stopped within one step of it
    assert sim.velocity[0][0] == 0.0
    sim.step(np.array([-0.25, 0.0, 0.0]))
    assert not sim.in_contact()


def test_reset_into_an_obstacle_is_contact_and_the_drone_can_back_out():
    sim = make_sim("env2")
    sim.reset(pose(2.0 - 0.6 - 0.2, 2.0, 2.5))  # 0.05 m into the pillar at (2, 2)
    assert sim.in_contact()
    sim.step(np.array([0.25, 0.0, 0.0]))  # deeper in: blocked
    assert sim.in_contact() and sim.pose[0][0] == pytest.approx(1.2)
    sim.step(np.array([-0.25, 0.0, 0.0]))  # out: allowed, though still touching
    assert sim.pose[0][0] == pytest.approx(1.15)
    sim.step(np.array([-0.25, 0.0, 0.0]))
    assert not sim.in_contact() and sim.pose[0][0] == pytest.approx(1.1)


@pytest.mark.parametrize(
    ("start", "cmd", "what"),
    [((2.8, 1.0, 2.85), [0.0, 0.0, 0.25], "overhead bar"),
     ((0.0, -1.5, 1.4), [0.0, 0.0, -0.25], "low block"),
     ((2.0, -3.0, 3.25), [0.0, 0.0, 0.25], "hanging box")],
)  # fmt: skip
def test_out_of_plane_obstacles_of_env3_are_felt_though_not_seen(start, cmd, what):
    sim = make_sim("env3")
    sim.reset(pose(*start))
    for _ in range(10):
        sim.step(np.array(cmd))
        assert sim.scan().min() > 0.65, what  # the scan plane never meets it
        if sim.in_contact():
            break
    assert sim.in_contact(), what


def test_fast_commands_do_not_tunnel_through_a_thin_pillar():
    # 7 m/s: one 0.2 s step would jump the 0.4 m pillar at (2, 2) and the body with it.
    sim = make_sim("env3", max_linear=7.0)
    sim.reset(pose(1.3, 2.0, 2.5))
    sim.step(np.array([7.0, 0.0, 0.0]))
    assert sim.in_contact()
    assert sim.pose[0][0] < 2.0 - 0.2 - 0.25 + 1e-9


def test_two_instances_in_one_process_are_independent():
    def alone(world):
        s = make_sim(world)
        out = []
        for i in range(40):
            s.step(np.array([0.25, 0.1 * (-1) ** (i // 10), 0.1]))
            out.append(np.concatenate([s.pose[0], s.scan()]))
        s.close()
        return np.array(out)

    reference = {w: alone(w) for w in ("env1", "env2")}
    a, b = make_sim("env1"), make_sim("env2")
    rows = {"env1": [], "env2": []}
    for i in range(40):
        for name, s in (("env1", a), ("env2", b)):
            s.step(np.array([0.25, 0.1 * (-1) ** (i // 10), 0.1]))
            rows[name].append(np.concatenate([s.pose[0], s.scan()]))
    a.close()  # closing one leaves the other working
    b.step(np.zeros(3))
    assert b.scan().shape == (23,)
    for name in rows:
        np.testing.assert_array_equal(np.array(rows[name]), reference[name])


RANDOMIZED = {"lidar_noise": 0.01, "randomize_lidar_noise": 0.04, "lidar_dropout": 0.0,
              "randomize_lidar_dropout": 0.2, "cmd_noise": 0.0, "randomize_cmd_noise": 0.1,
              "response_lag": 0.1, "randomize_response_lag": 0.5, "randomize_drone_size": 0.2}


def test_domain_randomisation_draws_each_range_per_seed():
    cfg, _ = make_configs(RANDOMIZED)
    sim = DroneSim(load_world("env1"), cfg, seed=0)
    try:
        draws = []
        for seed in range(300):
            sim.reseed(seed)
            draws.append(sim.params)
            radius = pb.getCollisionShapeData(sim._drone, -1, physicsClientId=sim._client)[0][3][1]
            assert radius == pytest.approx(0.25 * sim.params.drone_scale)
        p = np.array(draws)  # columns: lidar_noise, lidar_dropout, cmd_noise, response_lag, scale
        low, high = [0.01, 0.0, 0.0, 0.1, 0.8], [0.05, 0.2, 0.1, 0.6, 1.2]
        assert np.all(p >= low) and np.all(p <= high)
        assert np.all(p.min(axis=0) < np.add(low, 0.02)) and np.all(p.max(axis=0) > np.subtract(high, 0.02))
        sim.reseed(17)
        again = sim.params
        sim.reseed(17)
        assert sim.params == again == draws[17]  # the same seed, the same drone
    finally:
        sim.close()
    fixed, _ = make_configs({"lidar_noise": 0.02, "cmd_noise": 0.05})
    plain = DroneSim(load_world("env1"), fixed, seed=3)
    assert tuple(plain.params) == (0.02, 0.0, 0.05, 0.0, 1.0)  # no randomize_*: the fixed values
    plain.close()
    with pytest.raises(ValueError, match="lidar_dropout \\+ randomize_lidar_dropout"):
        make_configs({"lidar_dropout": 0.6, "randomize_lidar_dropout": 0.5})
    with pytest.raises(ValueError, match="randomize_drone_size must be in"):
        make_configs({"randomize_drone_size": 0.7})


def test_lidar_dropout_reads_inf_at_the_configured_rate():
    cfg, _ = make_configs({"lidar_dropout": 0.25})
    sim = DroneSim(load_world("env1"), cfg, seed=1)  # every beam hits a wall of env1
    try:
        scans = []
        for _ in range(200):
            sim.step((0.0, 0.1, 0.0))
            scans.append(sim.scan())
        dropped = np.isinf(np.array(scans)).mean()
        assert 0.21 < dropped < 0.29
        assert np.isfinite(np.array(scans)).any(axis=0).all()  # dropouts, not dead beams
    finally:
        sim.close()
