"""The navigator's ROS-free core: stale data, NaN, preemption, cancel, scan mismatch, arrival,
collision, timeout, speed scale, and the observations it feeds the policy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hydrone_sim.config import make_configs
from hydrone_sim.task import NavTask
from pdsac_actor.navigation_core import NavigationCore, ScanMismatch
from pdsac_learner.export import lidar_fan

START = np.array([0.0, 0.0, 2.5])
LEVEL = np.array([0.0, 0.0, 0.0, 1.0])  # facing +x
FAR = np.full(23, np.inf, dtype=np.float32)  # an empty room: no returns
RATE = 5.0  # Hz, the trained control period 0.2 s


class Recorder:
    """A policy that records its observations and returns a fixed action."""

    def __init__(self, action=(1.0, 0.5, -0.5)) -> None:
        self.action = np.array(action, dtype=np.float32)
        self.seen: list[np.ndarray] = []

    def __call__(self, obs):
        self.seen.append(np.array(obs))
        return self.action


def make_core(policy=None, task_overrides=None, **kwargs):
    sim_cfg, task_cfg = make_configs(task=task_overrides or {})
    task = NavTask(None, task_cfg, sim_cfg)
    angle_min, increment = lidar_fan(sim_cfg.n_beams, sim_cfg.fov)
    observation = {"n_beams": sim_cfg.n_beams, "fov": sim_cfg.fov, "angle_min": angle_min,
                   "angle_increment": increment}
    return NavigationCore(task, policy or Recorder(), observation, RATE, **kwargs), task


def frame(core, t, stamp=None, position=START, quaternion=LEVEL, ranges=FAR):
    """The sim's order: scan first, then the odometry of the same stamp."""
    stamp = t if stamp is None else stamp
    first = core.on_scan(ranges, stamp, t)
    second = core.on_odom(position, quaternion, stamp, t + 0.001)
    return first, second


def test_one_control_step_per_scan_and_odometry_pair_with_the_tasks_observation():
    policy = Recorder()
    core, task = make_core(policy)
    goal = np.array([3.0, 3.0, 1.5])
    goal_id, out = core.set_goal(goal, 0.0)
    assert out.cmd is None and not out.ended and core.active_goal == goal_id
    scan_out, odom_out = frame(core, 0.1)
    assert scan_out.cmd is None  # the scan waits for its odometry
    assert odom_out.cmd is not None
    expected = task.action_to_cmd(policy.action)
    assert np.allclose(odom_out.cmd, expected)
    assert np.array_equal(policy.seen[0], task.observe(FAR, START, LEVEL, goal, np.zeros(3)))
    assert odom_out.feedback.goal_id == goal_id
    assert odom_out.feedback.distance == pytest.approx(task.distance(START, goal))
    # The next step feeds the previous action only when the task was trained with it: here not.
    frame(core, 0.3, stamp=0.3)
    assert len(policy.seen) == 2 and core.steps == 2
    # Odometry already newer than the scan: the scan acts at once.
    core.on_odom(START, LEVEL, 0.6, 0.55)
    out = core.on_scan(FAR, 0.5, 0.6)
    assert out.cmd is not None and core.steps == 3
    assert out.feedback.time_flown == pytest.approx(0.4)  # sensor stamps since the first step


def test_scan_history_feeds_the_earlier_scans_of_this_goal_only():
    policy = Recorder()
    core, task = make_core(policy, {"scan_history": 2})
    near = np.full(23, 2.0, dtype=np.float32)
    core.set_goal(np.array([3.0, 3.0, 1.5]), 0.0)
    frame(core, 0.1)
    frame(core, 0.3, ranges=near)
    n = task.n_ranges
    assert len(policy.seen) == 2 and policy.seen[0].shape == (2 * n + 3,)
    np.testing.assert_array_equal(policy.seen[1][:n], near / 10.0)  # this scan (range_max 10)
    np.testing.assert_array_equal(policy.seen[1][n + 3:], policy.seen[0][:n])  # the one before
    # A new goal starts afresh: its first input repeats its own scan, not the last goal's.
    core.set_goal(np.array([-3.0, 3.0, 1.5]), 0.4)
    frame(core, 0.5)
    np.testing.assert_array_equal(policy.seen[2][n + 3:], np.ones(n, np.float32))


def test_a_scan_newer_than_the_odometry_waits_and_time_flown_uses_stamps():
    core, _ = make_core()
    core.set_goal([3.0, 3.0, 1.5], 0.0)
    frame(core, 0.1, stamp=10.0)
    assert core.on_scan(FAR, 10.2, 0.3).cmd is None  # odometry of 10.0 is older: wait
    out = core.on_odom(START, LEVEL, 10.2, 0.301)
    assert out.cmd is not None and out.feedback.time_flown == pytest.approx(0.2)


def test_a_burst_pairs_the_newest_scan_with_its_own_odometry():
    """Late: scans k and k+1 are both taken before their odometry (the spinner drains each
    topic in turn). The step waits for odometry k+1 rather than pair scan k+1 with pose k."""
    policy = Recorder()
    core, task = make_core(policy)
    goal = np.array([3.0, 3.0, 1.5])
    core.set_goal(goal, 0.0)
    moved = START + [0.05, 0.0, 0.0]
    assert core.on_scan(FAR, 0.2, 0.1).cmd is None
    assert core.on_scan(FAR, 0.4, 0.1).cmd is None
    assert core.on_odom(START, LEVEL, 0.2, 0.1).cmd is None  # pose of 0.2: not scan 0.4's
    out = core.on_odom(moved, LEVEL, 0.4, 0.1)
    assert out.cmd is not None and core.steps == 1
    assert np.array_equal(policy.seen[0], task.observe(FAR, moved, LEVEL, goal, np.zeros(3)))


def test_odometry_on_another_clock_does_not_stall_the_scan():
    """Odometry stamps that never reach the scan's: after half a period the scan acts."""
    core, _ = make_core()  # 5 Hz: half a period is 0.1 s
    core.set_goal([3.0, 3.0, 1.5], 0.0)
    assert core.on_scan(FAR, 1000.0, 0.0).cmd is None
    assert core.on_odom(START, LEVEL, 5.0, 0.05).cmd is None  # waited 0.05 s: still waits
    core.tick(0.08)
    assert core.steps == 0
    out = core.tick(0.11)
    assert core.steps == 1 and np.any(out.cmd != 0) and out.feedback is not None
    assert core.on_scan(FAR, 1000.2, 0.2).cmd is None
    assert core.on_odom(START, LEVEL, 5.2, 0.31).cmd is not None and core.steps == 2


def test_speed_scale_scales_every_command_and_is_checked():
    policy = Recorder((1.0, -1.0, 1.0))
    core, task = make_core(policy, speed_scale=0.5)
    core.set_goal([3.0, 0.0, 2.5], 0.0)
    _, out = frame(core, 0.1)
    assert np.allclose(out.cmd, 0.5 * task.action_to_cmd(policy.action))
    assert np.allclose(out.cmd, [0.125, -0.05, 0.125])
    for bad in (0.0, 1.5, -0.1):
        with pytest.raises(ValueError, match="speed_scale"):
            make_core(speed_scale=bad)


def test_arrival_stops_the_drone_and_ends_the_goal():
    core, _ = make_core()
    goal_id, _ = core.set_goal([0.5, 0.0, 2.5], 0.0)  # 0.5 m < arrival radius 0.85
    _, out = frame(core, 0.1)
    assert np.array_equal(out.cmd, np.zeros(3))
    (end,) = out.ended
    assert (end.goal_id, end.outcome) == (goal_id, "arrived")
    assert end.distance == pytest.approx(0.5)
    assert core.active_goal is None
    assert frame(core, 0.3)[1].cmd is None  # no goal: nothing more is commanded
    assert core.tick(0.4).cmd is None


def test_collision_range_and_altitude_limits_end_the_goal_as_the_task_decides():
    near = FAR.copy()
    near[5] = 0.6  # < collision_range 0.65
    core, task = make_core()
    core.set_goal([3.0, 3.0, 1.5], 0.0)
    _, out = frame(core, 0.1, ranges=near)
    assert [e.outcome for e in out.ended] == ["collision"] and np.all(out.cmd == 0)
    assert task.outcome(near, START, LEVEL, [3.0, 3.0, 1.5], False, 1).outcome == "collision"
    # exactly the collision range is no collision (float32 comparison, as in training)
    edge = FAR.copy()
    edge[0] = 0.65
    core.set_goal([3.0, 3.0, 1.5], 1.0)
    _, out = frame(core, 1.1, stamp=1.1, ranges=edge)
    assert not out.ended and out.cmd is not None
    _, out = frame(core, 1.3, stamp=1.3, position=np.array([0.0, 0.0, 4.1]))  # z > z_max
    assert [e.outcome for e in out.ended] == ["collision"]


def test_timeout_after_the_tasks_max_steps():
    core, _ = make_core(task_overrides={"max_steps": 3})
    core.set_goal([3.0, 3.0, 1.5], 0.0)
    outcomes = []
    for k in range(5):
        _, out = frame(core, 0.1 + 0.2 * k)
        outcomes += [e.outcome for e in out.ended]
    assert outcomes == ["timeout"]
    assert core.active_goal is None


def test_stale_scan_or_odometry_zeroes_the_command_and_aborts():
    core, _ = make_core(stale_timeout=0.5)
    goal_id, _ = core.set_goal([3.0, 3.0, 1.5], 0.0)
    _, out = frame(core, 0.1)
    held = out.cmd
    assert core.tick(0.2).cmd is None  # a step published 0.1 s ago: nothing to repeat
    repeated = core.tick(0.45)  # 1.5 periods (0.3 s) without a step: the command is repeated
    assert np.array_equal(repeated.cmd, held) and not repeated.ended
    core.on_odom(START, LEVEL, 0.5, 0.5)  # odometry keeps coming, the scan does not
    out = core.tick(0.65)
    (end,) = out.ended
    assert (end.goal_id, end.outcome) == (goal_id, "aborted")
    assert "scan" in end.message and "stale_timeout 0.5 s" in end.message
    assert np.array_equal(out.cmd, np.zeros(3)) and core.active_goal is None


def test_no_data_at_all_aborts_after_stale_timeout_from_the_goals_start():
    core, _ = make_core(stale_timeout=0.5)
    core.set_goal([3.0, 3.0, 1.5], 10.0)
    assert not core.tick(10.4).ended
    (end,) = core.tick(10.6).ended
    assert end.outcome == "aborted" and end.message.startswith("no scan for 0.60 s")
    assert math.isnan(end.distance)


def test_nan_in_the_scan_or_the_odometry_aborts_at_once():
    core, _ = make_core()
    core.set_goal([3.0, 3.0, 1.5], 0.0)
    frame(core, 0.1)
    bad = FAR.copy()
    bad[3] = np.nan
    out = core.on_scan(bad, 0.3, 0.3)
    assert [e.outcome for e in out.ended] == ["aborted"] and "NaN" in out.ended[0].message
    assert np.array_equal(out.cmd, np.zeros(3))
    core.set_goal([3.0, 3.0, 1.5], 1.0)
    out = core.on_odom(np.array([np.nan, 0.0, 2.5]), LEVEL, 1.1, 1.1)
    assert [e.outcome for e in out.ended] == ["aborted"]
    assert "odometry" in out.ended[0].message


def test_impossible_sensor_values_abort_through_the_tasks_bounds():
    """NavTask.check_state, the bounds the learner and the actor use: a negative range or an
    orientation that is no unit quaternion aborts the goal with a zero command."""
    core, _ = make_core()
    core.set_goal([3.0, 3.0, 1.5], 0.0)
    frame(core, 0.1)
    bad = FAR.copy()
    bad[0] = -1.0
    out = frame(core, 0.3, ranges=bad)[1]  # the step runs on the odometry
    assert [e.outcome for e in out.ended] == ["aborted"]
    assert "a range is negative" in out.ended[0].message and np.array_equal(out.cmd, np.zeros(3))
    core.set_goal([3.0, 3.0, 1.5], 1.0)
    out = frame(core, 1.1, quaternion=np.array([0.0, 0.0, 0.0, 2.0]))[1]
    assert "not a unit quaternion" in out.ended[0].message


def test_a_new_goal_preempts_the_running_one_and_cancel_stops_the_drone():
    core, _ = make_core()
    first, _ = core.set_goal([3.0, 3.0, 1.5], 0.0)
    frame(core, 0.1)
    second, out = core.set_goal([-3.0, 3.0, 1.5], 0.2)
    assert second != first and core.active_goal == second
    (end,) = out.ended
    assert (end.goal_id, end.outcome, end.message) == (first, "aborted", "preempted by a new goal")
    assert np.array_equal(out.cmd, np.zeros(3))
    assert not core.cancel(first, 0.3).ended  # an ended goal: nothing to cancel
    _, out = frame(core, 0.4, stamp=0.4)
    assert out.cmd is not None and np.any(out.cmd != 0)
    out = core.cancel(second, 0.5)
    assert [(e.goal_id, e.outcome) for e in out.ended] == [(second, "canceled")]
    assert np.array_equal(out.cmd, np.zeros(3)) and core.active_goal is None
    with pytest.raises(ValueError, match="NaN"):
        core.set_goal([np.nan, 0.0, 1.0], 0.6)


class Remembering:
    """A policy with a memory: its action grows with the steps since its last reset()."""

    def __init__(self) -> None:
        self.steps, self.resets = 0, 0

    def reset(self) -> None:
        self.steps, self.resets = 0, self.resets + 1

    def __call__(self, obs):
        self.steps += 1
        return np.array([0.1 * self.steps, 0.0, 0.0], dtype=np.float32)


def test_each_goal_starts_a_policy_with_a_memory_from_empty():
    """A recurrent policy (OnnxPolicy of a version-2 file) is reset at each goal's start, so
    every goal is flown as the episodes it was trained on, preempted or not."""
    policy = Remembering()
    core, _ = make_core(policy)
    firsts = []
    for k, t in enumerate((0.0, 1.0, 2.0)):
        core.set_goal([3.0, 3.0, 1.5], t)
        _, out = frame(core, t + 0.1, stamp=t + 0.1)
        firsts.append(out.cmd.copy())
        frame(core, t + 0.3, stamp=t + 0.3)  # one more step: the memory moves on
        assert policy.resets == k + 1
    assert all(np.array_equal(c, firsts[0]) for c in firsts)


def test_shutdown_commands_zero_and_aborts():
    core, _ = make_core()
    assert np.array_equal(core.shutdown(0.0).cmd, np.zeros(3))  # even without a goal
    goal_id, _ = core.set_goal([3.0, 3.0, 1.5], 0.0)
    frame(core, 0.1)
    out = core.shutdown(0.2)
    assert [(e.goal_id, e.outcome) for e in out.ended] == [(goal_id, "aborted")]
    assert np.array_equal(out.cmd, np.zeros(3))


def test_a_non_finite_action_aborts():
    core, _ = make_core(Recorder((np.nan, 0.0, 0.0)))
    core.set_goal([3.0, 3.0, 1.5], 0.0)
    _, out = frame(core, 0.1)
    assert [e.outcome for e in out.ended] == ["aborted"] and np.all(out.cmd == 0)


def test_scan_geometry_must_fit_the_training():
    core, _ = make_core()
    angle_min, increment = lidar_fan(23, 2 * math.pi)
    core.check_scan(23, np.float32(angle_min), np.float32(increment))  # float32 as LaserScan
    with pytest.raises(ScanMismatch, match="the scan has 20 beams, the policy was trained "
                                           "with 23"):
        core.check_scan(20, *lidar_fan(20, 2 * math.pi))
    with pytest.raises(ScanMismatch, match="covers 180.0 deg"):
        core.check_scan(23, *lidar_fan(23, math.pi))
    with pytest.raises(ScanMismatch, match="from 0.0 deg"):  # a fan that starts at the heading
        core.check_scan(23, 0.0, increment)
