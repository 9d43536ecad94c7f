"""The collision monitor (hydrone_sim.monitor): the scan's outline, the limited forward command,
and in the sim, a drone that flies at a wall stops short of a collision."""

from __future__ import annotations

import numpy as np
import pytest
from hydrone_sim.config import SimConfig, TaskConfig, beam_angles
from hydrone_sim.monitor import CollisionMonitor, Monitored
from hydrone_sim.physics import DroneSim
from hydrone_sim.task import NavTask
from hydrone_sim.world import load_world, quaternion_from_rpy

TASK = NavTask(None, TaskConfig(), SimConfig())
BOUND = TaskConfig().collision_range + 0.05  # the default margin


def scan_of_walls(ahead=np.inf, left=np.inf) -> np.ndarray:
    """The observation of a drone with a flat wall `ahead` m in front (x = ahead) and one
    `left` m to its left (y = left), the goal anywhere."""
    angles = beam_angles(TASK.sim_config.n_beams, TASK.sim_config.fov)
    c, s = np.cos(angles), np.sin(angles)
    with np.errstate(divide="ignore"):
        r = np.minimum(np.where(c > 1e-9, ahead / c, np.inf), np.where(s > 1e-9, left / s, np.inf))
    obs = np.zeros(TASK.obs_dim, dtype=np.float32)
    obs[: len(r)] = np.minimum(r, TASK.sim_config.range_max) / TASK.sim_config.range_max
    obs[TASK.n_beams] = 3.0  # the goal's distance: not the monitor's business
    return obs


def test_the_outline_of_a_flat_wall_is_the_wall():
    monitor = CollisionMonitor(TASK)
    shifts = np.array([-0.5, 0.0, 0.3, 0.7])
    np.testing.assert_allclose(monitor.clearance(scan_of_walls(ahead=1.0), shifts),
                               1.0 - shifts, atol=1e-5)  # between beams too: segments, not points
    assert monitor.clearance(scan_of_walls(), [0.0])[0] == np.inf  # no return: nothing near


def test_a_command_toward_a_wall_is_cut_to_what_keeps_the_margin():
    monitor = CollisionMonitor(TASK, margin=0.05, horizon=0.4)
    way = TASK.sim_config.max_linear * 0.4  # 0.1 m at full forward over the horizon
    free = monitor.limit(scan_of_walls(ahead=BOUND + way + 0.01), [1.0, 0.3, -0.2])
    np.testing.assert_array_equal(free, np.float32([1.0, 0.3, -0.2]))  # room enough: unchanged
    cut = monitor.limit(scan_of_walls(ahead=BOUND + 0.05), [1.0, 0.3, -0.2])
    assert 0.0 < cut[0] < 1.0 and cut[0] * way <= 0.05 + 1e-6  # never nearer than the bound
    assert (cut[1], cut[2]) == (np.float32(0.3), np.float32(-0.2))  # turn and climb pass
    back = monitor.limit(scan_of_walls(ahead=BOUND + 0.05), [-1.0, 0.0, 0.0])
    assert back[0] == -1.0  # away from the wall
    assert monitor.interventions == 1


def test_inside_the_margin_it_may_not_come_nearer_but_may_go_along_or_away():
    monitor = CollisionMonitor(TASK, margin=0.05)
    near = scan_of_walls(ahead=0.68)  # already inside the bound (0.70)
    assert monitor.limit(near, [1.0, 0.0, 0.0])[0] == 0.0
    assert monitor.limit(near, [-0.5, 0.0, 0.0])[0] == -0.5
    beside = scan_of_walls(left=0.68)  # a wall along the way: flying beside it keeps 0.68
    assert monitor.limit(beside, [1.0, 0.0, 0.0])[0] == 1.0


def test_bad_settings_are_refused():
    for kwargs, text in (({"margin": -0.1}, "margin must be >= 0"),
                         ({"horizon": 0.0}, "horizon must be > 0"),
                         ({"margin": float("nan")}, "margin must be >= 0")):
        with pytest.raises(ValueError, match=text):
            CollisionMonitor(TASK, **kwargs)


class _Forward:
    """Full speed ahead, always; counts its resets."""

    def __init__(self) -> None:
        self.resets = 0

    def reset(self) -> None:
        self.resets += 1

    def __call__(self, obs):
        return np.array([1.0, 0.0, 0.0], dtype=np.float32)


def _fly_at_the_wall(policy, steps=120):
    """Flies from 3.2 m before env1's east wall (inner face at x = 4.9) toward it; returns the
    outcomes and the nearest range seen."""
    world = load_world("env1")
    sim = DroneSim(world, TASK.sim_config, seed=0)
    task = NavTask(world, TASK.config, TASK.sim_config)
    goal = np.array([-4.0, 0.0, 1.0])  # behind: the flight never arrives
    try:
        sim.reset((np.array([1.7, 0.0, 1.0]), quaternion_from_rpy(0.0, 0.0, 0.0)))
        outcomes, nearest = [], np.inf
        for step in range(1, steps + 1):
            obs = task.observe(sim.ranges(), *sim.pose, goal)
            sim.step(task.action_to_cmd(policy(obs)))
            ranges = sim.ranges()
            result = task.outcome(ranges, *sim.pose, goal, sim.in_contact(), step)
            outcomes.append(result.outcome)
            nearest = min(nearest, float(np.min(ranges)))
            if result.terminated:
                break
        return outcomes, nearest
    finally:
        sim.close()


def test_in_the_sim_a_drone_flown_at_a_wall_stops_short_of_it():
    bare, _ = _fly_at_the_wall(_Forward())
    assert bare[-1] == "collision" and len(bare) < 60  # 2.6 m at 0.25 m/s: about 52 steps
    inner = _Forward()
    monitored = Monitored(inner, CollisionMonitor(TASK, margin=0.05))
    outcomes, nearest = _fly_at_the_wall(monitored)
    assert set(outcomes) == {"running"} and len(outcomes) == 120
    assert BOUND - 0.01 <= nearest < BOUND + 0.06  # it came close, then held
    monitored.reset()
    assert inner.resets == 1  # reset reaches the policy (a recurrent one forgets)
