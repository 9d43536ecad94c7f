"""Evaluation protocol and accounting, in-process, on scripted policies whose outcome is known."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from pdsac_learner.evaluate import (
    EvaluationError,
    Policy,
    TrialResult,
    evaluate,
    format_row,
    load_targets,
    make_task,
    make_trials,
    summarize,
)
from pdsac_learner.policy import GaussianPolicy


class FlyToTarget:
    """Turns toward the goal, flies at it once facing it, and matches its altitude on the way
    (reads distance, yaw error and elevation error from the task's observation layout)."""

    def __init__(self, task) -> None:
        self.n = task.n_ranges
        # one control step of full command: 0.1 rad/s * 0.2 s of yaw, 0.25 m/s * 0.2 s of climb
        self.yaw_per_step, self.climb_per_step = 0.02, 0.05

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        distance, yaw_error, elevation = obs[self.n], obs[self.n + 1], obs[self.n + 2]
        forward = 1.0 if abs(yaw_error) < 0.3 else 0.0
        climb = distance * math.sin(elevation) / self.climb_per_step
        turn = yaw_error / self.yaw_per_step
        return np.clip([forward, turn, climb], -1.0, 1.0).astype(np.float32)


def climb_only(obs: np.ndarray) -> np.ndarray:
    return np.array([0.0, 0.0, 1.0], dtype=np.float32)


def hover(obs: np.ndarray) -> np.ndarray:
    return np.zeros(3, dtype=np.float32)


def test_policy_protocol_covers_callables_and_controllers():
    assert isinstance(climb_only, Policy)
    assert isinstance(FlyToTarget(make_task("env1")), Policy)


def test_trials_are_4_by_25_with_fixed_seeds():
    targets = make_task("env2").eval_targets
    trials = make_trials(targets, 25, seed=7)
    assert len(trials) == 100
    assert [t.index for t in trials] == list(range(100))
    assert [sum(t.target_index == k for t in trials) for k in range(4)] == [25] * 4
    assert {t.target for t in trials} == {tuple(x) for x in targets.tolist()}
    assert len({t.seed for t in trials}) == 100
    assert [t.seed for t in make_trials(targets, 25, seed=7)] == [t.seed for t in trials]
    assert [t.seed for t in make_trials(targets, 25, seed=8)] != [t.seed for t in trials]
    # A trial's seed does not depend on how many trials there are.
    assert [t.seed for t in make_trials(targets, 1, seed=7)][0] == trials[0].seed


@pytest.mark.slow
def test_flying_straight_at_the_targets_succeeds_on_all_100_in_env1():
    task = make_task("env1")
    ev = evaluate(FlyToTarget(task), "env1", trials_per_target=25, seed=0)
    s = ev.summary
    assert len(ev.results) == 100 and s["trials"] == 100
    assert [sum(r.target_index == k for r in ev.results) for k in range(4)] == [25] * 4
    assert s["success_rate"] == 100.0 and s["arrived"] == 100
    assert s["reward_mean"] == 200.0 and s["reward_std"] == 0.0
    assert s["collision_rate"] == 0.0 and s["timeout_rate"] == 0.0
    assert all(r.episode_return == 200.0 and r.final_distance < 0.85 for r in ev.results)
    # Targets at 4.36 m straight-line distance, 0.25 m/s at best: at least 17 s, far below 100 s.
    assert 17.0 < s["mean_time_to_goal"] < 100.0
    row = format_row(s, "scripted", "env1")
    assert "100.00" in row and "200.00 +- 0.00" in row


def test_climbing_only_collides_above_4_m_with_minus_20_each():
    ev = evaluate(climb_only, "env1", trials_per_target=25, seed=0)
    s = ev.summary
    assert s["trials"] == 100 and s["collision_rate"] == 100.0 and s["success_rate"] == 0.0
    assert all(r.outcome == "collision" and r.episode_return == -20.0 for r in ev.results)
    assert s["reward_mean"] == -20.0 and s["reward_std"] == 0.0
    assert math.isnan(s["mean_time_to_goal"])
    for traj in ev.trajectories:
        assert traj.positions[-1, 2] > 4.0 >= traj.positions[-2, 2]
        # 1.5 m from the start altitude 2.5 m at 0.05 m a step: the 31st step crosses 4 m.
        assert len(traj.actions) == 31


def test_hovering_times_out_after_500_steps_with_zero_reward():
    ev = evaluate(hover, "env2", trials_per_target=1, seed=0)
    assert [r.outcome for r in ev.results] == ["timeout"] * 4
    assert all(r.steps == 500 and r.episode_return == 0.0 for r in ev.results)
    assert all(r.duration == pytest.approx(100.0) for r in ev.results)
    assert ev.summary["timeout_rate"] == 100.0


def _result(outcome: str, ret: float, duration: float = 10.0) -> TrialResult:
    return TrialResult(0, 0, 0.0, 0.0, 0.0, 0, outcome, ret, 50, duration, 0.0)


def test_summary_matches_hand_computed_paper_style_numbers():
    # 50 arrivals and 50 collisions: mean 90, sample std sqrt(100 * 110^2 / 99) = 110.55,
    # the spread of the paper's SAC row in env 1.
    results = [_result("arrived", 200.0, 20.0)] * 50 + [_result("collision", -20.0)] * 50
    s = summarize(results)
    assert s["success_rate"] == 50.0 and s["collision_rate"] == 50.0
    assert s["reward_mean"] == pytest.approx(90.0)
    assert s["reward_std"] == pytest.approx(110.55, abs=0.005)
    assert s["mean_time_to_goal"] == pytest.approx(20.0)
    assert summarize([_result("timeout", 0.0)] * 3)["timeout_rate"] == 100.0


def test_targets_file_yaml_and_csv(tmp_path):
    (tmp_path / "t.yaml").write_text("targets:\n  - [1.0, 2.0, 1.5]\n  - [-1, -2, 2.5]\n")
    (tmp_path / "t.csv").write_text("x,y,z\n1.0,2.0,1.5\n")
    assert load_targets(tmp_path / "t.yaml").tolist() == [[1.0, 2.0, 1.5], [-1.0, -2.0, 2.5]]
    assert load_targets(tmp_path / "t.csv").tolist() == [[1.0, 2.0, 1.5]]
    (tmp_path / "bad.yaml").write_text("targets: [[1, 2]]\n")
    with pytest.raises(EvaluationError, match="at least one"):
        load_targets(tmp_path / "bad.yaml")
    ev = evaluate(climb_only, "env1", trials_per_target=3,
                  targets=load_targets(tmp_path / "t.yaml"))
    assert len(ev.results) == 6 and {r.target_x for r in ev.results} == {1.0, -1.0}


def test_a_gaussian_policy_is_evaluated_deterministically():
    policy = GaussianPolicy(make_task("env1").obs_dim, 3, [16])
    with torch.no_grad():  # mean (0, 0, 5): tanh gives ~(0, 0, 1), a climb; log-std is large
        policy.net[-1].weight.zero_()
        policy.net[-1].bias.copy_(torch.tensor([0.0, 0.0, 5.0, 2.0, 2.0, 2.0]))
    ev = evaluate(policy, "env1", trials_per_target=1)
    # Sampling with std e^2 would scatter the actions; the mean climbs straight up every time.
    assert [r.outcome for r in ev.results] == ["collision"] * 4
    assert all(len(t.actions) == 31 for t in ev.trajectories)
    assert np.allclose(ev.trajectories[0].actions[:, :2], 0.0)
