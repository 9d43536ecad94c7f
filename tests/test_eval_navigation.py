"""The navigation protocol: the committed episode files are valid and regenerate from their seed,
and both protocols run from evaluate and eval_run."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from pdsac_learner.evaluate import evaluate, main, make_task
from pdsac_learner.evaluation import navigation as nav
from pdsac_learner.evaluation.protocols import ProtocolError, protocol_spec, result_stem

WORLDS = ("env1", "env2", "env3")


def _dilation_reach(world, start):
    """An independent flood fill (6-neighbour dilation, like test_sim_task's check of the
    paper's targets) of the free cells reachable from start: the oracle for nav.Reach."""
    reach = nav.reach_labels(world)  # only its grid geometry is reused
    axes = [reach.origin[i] + nav.REACH_CELL * np.arange(reach.shape[i]) for i in range(3)]
    free = world.clearance(np.stack(np.meshgrid(*axes, indexing="ij"), -1)) >= nav.REACH_CLEARANCE
    index = tuple(np.round((np.asarray(start) - reach.origin) / nav.REACH_CELL).astype(int))
    reached = np.zeros_like(free)
    reached[index] = True
    while True:
        grown = reached.copy()
        for axis in range(3):
            lo, hi = [slice(None)] * 3, [slice(None)] * 3
            lo[axis], hi[axis] = slice(1, None), slice(None, -1)
            grown[tuple(lo)] |= reached[tuple(hi)]
            grown[tuple(hi)] |= reached[tuple(lo)]
        grown &= free
        if np.array_equal(grown, reached):
            return reached, reach
        reached = grown


@pytest.mark.parametrize("world", WORLDS)
@pytest.mark.slow  # regenerates each world's 100 episodes (flood fills): 4-18 s of CPU each
def test_committed_episodes_are_valid_and_regenerate_from_their_seed(world):
    header, episodes = nav.load_episodes(world)
    assert header["world"] == world and header["seed"] == nav.NAV_SEED
    assert len(episodes) == 100
    task = nav.navigation_task(world)
    starts = np.array([e.start for e in episodes])
    goals = np.array([e.goal for e in episodes])
    clearance = task.config.goal_clearance
    assert clearance == 0.8  # config/sim.yaml's goal clearance
    assert task.world.clearance(starts).min() >= clearance
    assert task.world.clearance(goals).min() >= clearance
    for points in (starts, goals):
        assert np.all(points >= task.world.goal_low) and np.all(points <= task.world.goal_high)
    assert np.linalg.norm(goals - starts, axis=1).min() >= 3.0
    yaws = np.array([e.yaw for e in episodes])
    assert np.abs(yaws).max() <= math.pi and yaws.std() > 1.0  # any yaw, not one heading
    assert nav.validate(world, episodes) == []
    assert nav.generate(world, nav.NAV_SEED) == episodes  # the file is what the seed draws
    assert nav.generate(world, nav.NAV_SEED + 1)[:3] != episodes[:3]
    # Reachable by an independent flood fill from each of a few starts.
    for e in episodes[:5]:
        reached, reach = _dilation_reach(task.world, e.start)
        index = tuple(np.round((np.array(e.goal) - reach.origin) / nav.REACH_CELL).astype(int))
        assert reached[index], f"{world}: {e} is not reachable"


def test_validate_names_each_kind_of_bad_episode(tmp_path):
    good = nav.load_episodes("env2")[1]
    e = good[0]
    bad = [nav.Episode((2.0, 2.0, 1.0), e.yaw, e.goal),  # start inside a pillar
           nav.Episode(e.start, e.yaw, tuple(np.add(e.start, [1.0, 0.0, 0.0]))),  # too close
           nav.Episode(e.start, 7.0, e.goal)]
    problems = nav.validate("env2", good[:97] + bad)
    assert any("episode 97: start [2.0, 2.0, 1.0] is outside the goal region or closer" in p
               for p in problems)
    assert any(p.startswith("episode 98: goal") and "from the start (< 3.0 m)" in p
               for p in problems)
    assert any("episode 99: start yaw 7.0" in p for p in problems)
    assert nav.validate("env2", good[:99]) == ["99 episodes, expected 100"]


def test_a_goal_in_a_sealed_chamber_fails_the_flood_fill(tmp_path):
    """A world with a closed box chamber: a goal inside it keeps its clearance but cannot be
    reached from a start outside, and the generator never draws such a pair."""
    wall = "{center: [%s], size: [%s]}"
    room = [wall % (c, s) for c, s in (("0, 5.1, 2", "10.4, 0.2, 4"), ("0, -5.1, 2", "10.4, 0.2, 4"),
                                       ("5.1, 0, 2", "0.2, 10.4, 4"), ("-5.1, 0, 2", "0.2, 10.4, 4"))]
    chamber = [wall % (c, s) for c, s in (("2.5, 0.9, 1.6", "3.4, 0.2, 3.2"),
                                          ("2.5, 4.1, 1.6", "3.4, 0.2, 3.2"),
                                          ("0.9, 2.5, 1.6", "0.2, 3.4, 3.2"),
                                          ("4.1, 2.5, 1.6", "0.2, 3.4, 3.2"),
                                          ("2.5, 2.5, 3.3", "3.4, 3.4, 0.2"))]
    path = tmp_path / "sealed.yaml"
    path.write_text("start: {position: [-3, -3, 2]}\n"
                    "goal_region: {x: [-4, 4], y: [-4, 4], z: [0.5, 3.5]}\n"
                    "eval_targets: [[-3, 3, 2]]\n"
                    f"walls: [{', '.join(room)}]\nboxes: [{', '.join(chamber)}]\n")
    inside, outside = (2.5, 2.5, 1.5), (-3.0, -3.0, 1.5)
    task = nav.navigation_task(str(path))
    assert task.goal_is_valid(inside) and task.goal_is_valid(inside, start=outside)
    reach = nav.reach_labels(str(path))
    assert not reach.same_component(outside, inside)
    assert reach.same_component(outside, (-3.0, 3.0, 2.5))
    problems = nav.episode_problems(task, reach, nav.Episode(outside, 0.0, inside))
    assert problems == [f"goal {list(inside)} is not reachable from start {list(outside)} by "
                        "the flood fill"]
    for e in nav.generate(str(path), seed=1, n=40):
        assert reach.same_component(e.start, e.goal)
        assert not (1.0 < e.goal[0] < 4.0 and 1.0 < e.goal[1] < 4.0)


def test_widest_passage_is_the_gap_an_episode_must_fly_through(tmp_path):
    """A room split by a full-height wall with a 2.1 m gap (clearance 1.05 m at its middle):
    across it the way is 0.9 m wide (connected at 0.9, not at 1.1); on one side 1.5 m; a point
    inside the wall connects at no level. passage_bins counts each episode in its bin."""
    from types import SimpleNamespace

    from pdsac_learner.evaluation import outcomes

    wall = "{center: [%s], size: [%s]}"
    room = [wall % (c, s) for c, s in (("0, 5.1, 2", "10.4, 0.2, 4"), ("0, -5.1, 2", "10.4, 0.2, 4"),
                                       ("5.1, 0, 2", "0.2, 10.4, 4"), ("-5.1, 0, 2", "0.2, 10.4, 4"))]
    split = [wall % ("0, 3.025, 2", "0.2, 3.95, 4"), wall % ("0, -3.025, 2", "0.2, 3.95, 4")]
    path = tmp_path / "split.yaml"
    path.write_text("start: {position: [-2.5, 0, 2]}\n"
                    "goal_region: {x: [-4, 4], y: [-4, 4], z: [0.5, 3.5]}\n"
                    "eval_targets: [[2.5, 0, 2]]\n"
                    f"walls: [{', '.join(room)}]\nboxes: [{', '.join(split)}]\n")
    west, east, north_west = (-2.5, 0.0, 2.0), (2.5, 0.0, 2.0), (-2.5, 2.5, 2.0)
    assert nav.widest_passage(str(path), west, east) == 0.9
    assert nav.widest_passage(str(path), west, north_west) == 1.5
    assert nav.widest_passage(str(path), west, (0.0, 3.0, 2.0)) == 0.0  # inside the wall
    assert nav.widest_passage(str(path), west, east, levels=(0.7, 1.0)) == 1.0
    assert nav.reach_labels(str(path), 1.1).count == 2  # the two halves, apart

    import numpy as np

    ev = SimpleNamespace(
        results=[SimpleNamespace(outcome=o) for o in ("collision", "arrived", "arrived")],
        trajectories=[SimpleNamespace(positions=np.array([west]), goal=np.array(g))
                      for g in (east, north_west, east)])
    bins = outcomes.passage_bins(ev, str(path))
    assert [(b["from_m"], b["to_m"]) for b in bins] == [(0.7, 0.9), (0.9, 1.1), (1.1, 1.5),
                                                        (1.5, None)]
    assert [b["episodes"] for b in bins] == [0, 2, 0, 1]
    assert bins[1]["collisions"] == 1 and bins[1]["success_rate"] == 50.0
    assert outcomes.format_bins(bins) == "0.9-1.1 m 50 % (2), >= 1.5 m 100 % (1)"


def test_episode_files_bad_input_is_one_line(tmp_path):
    (tmp_path / "a.yaml").write_text("episodes:\n  - {start: [0, 0], yaw_deg: 0, goal: [1, 1, 1]}\n")
    with pytest.raises(nav.NavigationError, match=r"episodes\[0\]\.start: expected \[x, y, z\]"):
        nav.load_episodes(tmp_path / "a.yaml")
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.navigation", "check",
                           str(tmp_path / "missing.yaml")], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "cannot read episode file" in proc.stderr and "generate --world missing" in proc.stderr
    out = tmp_path / "e.yaml"
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.navigation",
                           "generate", "--world", "env1", "--seed", "5", "--episodes", "7",
                           "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    header, episodes = nav.load_episodes(out)
    assert header["seed"] == 5 and episodes == nav.generate("env1", 5, 7)
    assert "generate --world env1 --seed 5" in out.read_text()


class FlyToGoal:
    """Turns toward the goal and flies at it, matching its altitude (the paper protocol's
    scripted controller of test_eval_protocol)."""

    def __init__(self, task) -> None:
        self.n = task.n_ranges

    def __call__(self, obs):
        distance, yaw_error, elevation = obs[self.n], obs[self.n + 1], obs[self.n + 2]
        forward = 1.0 if abs(yaw_error) < 0.3 else 0.0
        return np.clip([forward, yaw_error / 0.02, distance * math.sin(elevation) / 0.05],
                       -1.0, 1.0).astype(np.float32)


def test_navigation_protocol_starts_each_trial_at_its_episode():
    spec = protocol_spec("navigation", "env1")
    assert spec.trials_per_target == 1 and len(spec.starts) == 100 and spec.stem == \
        "navigation_env1"
    _, episodes = nav.load_episodes("env1")
    first = 10
    ev = evaluate(FlyToGoal(make_task("env1")), "env1", trials_per_target=1, seed=0,
                  targets=spec.targets[:first], starts=spec.starts[:first])
    assert len(ev.results) == first
    for e, traj, res in zip(episodes, ev.trajectories, ev.results, strict=False):
        np.testing.assert_allclose(traj.positions[0], e.start, atol=1e-9)
        yaw = math.atan2(2 * traj.quaternions[0][3] * traj.quaternions[0][2],
                         1 - 2 * traj.quaternions[0][2] ** 2)
        assert yaw == pytest.approx(e.yaw, abs=1e-9)
        assert (res.target_x, res.target_y, res.target_z) == e.goal
    # env1 is an empty room: flying straight at each goal arrives every time.
    assert ev.summary["success_rate"] == 100.0
    with pytest.raises(ProtocolError, match="targets file is for the paper protocol"):
        protocol_spec("navigation", "env1", targets=np.zeros((1, 3)))
    with pytest.raises(ProtocolError, match="robustness sets lidar_noise 0.02"):
        protocol_spec("navigation", "env1", True, {"lidar_noise": 0.1})
    assert result_stem("paper", "env2") == "eval_env2"
    assert protocol_spec("paper", "env2", True).sim_params == {"lidar_noise": 0.02}


@pytest.mark.slow  # two 100-episode evaluations in a subprocess
def test_evaluate_cli_runs_the_navigation_protocol_with_noise(tmp_path, capsys):
    from pdsac_learner.checkpoint import save_checkpoint
    from pdsac_learner.config import load_config
    from pdsac_learner.sac import Agent

    cfg = load_config("pdsac-p", overrides={"actor_hidden": [16], "critic_hidden": [16]})
    agent = Agent(cfg, make_task("env1").obs_dim, 3)
    import torch

    with torch.no_grad():  # climbs into the ceiling: a collision within ~31 steps
        agent.policy.net[-1].weight.zero_()
        agent.policy.net[-1].bias.copy_(torch.tensor([0.0, 0.0, 5.0, 0.0, 0.0, 0.0]))
    ckpt = tmp_path / "ckpt_000000005.pt"
    save_checkpoint(ckpt, agent)
    common = ["evaluate", "--checkpoint", str(ckpt), "--world", "env1", "--no-plot",
              "--out", str(tmp_path / "out")]
    assert main([*common, "--protocol", "navigation"]) == 0
    assert main([*common, "--protocol", "navigation", "--robustness"]) == 0
    docs = {s: json.loads((tmp_path / "out" / f"{s}_env1.json").read_text())
            for s in ("navigation", "navigation-noise")}
    for stem, doc in docs.items():
        assert doc["summary"]["trials"] == 100 and doc["trials_per_target"] == 1
        assert doc["extra"]["protocol"] == stem
        assert doc["extra"]["episodes"].endswith("episodes/env1.yaml")
        assert (tmp_path / "out" / f"trajectories_{stem}_env1.npz").is_file()
    from pdsac_learner.evaluate import load_trajectories

    clean, noisy = (load_trajectories(tmp_path / "out" / f"trajectories_{s}_env1.npz")
                    for s in ("navigation", "navigation-noise"))
    finite = np.isfinite(clean[0].ranges[0])
    diff = np.abs(clean[0].ranges[0][finite] - noisy[0].ranges[0][finite])
    assert 0.0 < diff.max() < 0.2  # noise of 0.02 m std on the same pose
    assert main([*common, "--protocol", "navigation", "--targets", "x.yaml"]) == 2
    assert "evaluate:" in capsys.readouterr().err


def test_narrow_fraction_draws_the_episodes_widest_passage_calls_narrow():
    """The curriculum (TaskConfig.narrow_fraction) draws its starts on a 0.2 m grid; the
    evaluation's widest_passage measures on a 0.1 m one. Every narrow episode must be narrow
    by that measure (connected at 0.7 m, not at 1.1 m) and keep the sampling rules; without the
    curriculum a good part of env 2's episodes is not. A room without such a start gives None,
    and sample_episode falls back to an ordinary random start."""
    from hydrone_sim.config import make_configs
    from hydrone_sim.task import NavTask
    from hydrone_sim.world import load_world

    world = load_world("env2")

    def task(**kw):
        sim_cfg, task_cfg = make_configs(task={"random_start": 1.0, **kw})
        return NavTask(world, task_cfg, sim_cfg)

    rng = np.random.default_rng(5)
    narrow, plain = task(narrow_fraction=1.0), task()
    drawn = [narrow.sample_episode(rng) for _ in range(60)]
    for (start, quaternion), goal in drawn:
        assert narrow.goal_is_valid(start) and narrow.goal_is_valid(goal, start=start)
        assert np.linalg.norm(start - goal) <= narrow.config.start_radius
        assert quaternion[0] == 0.0 and quaternion[1] == 0.0
    widths = nav.widest_passages(world, [(s[0], g) for s, g in drawn])
    assert all(0.7 <= w < 1.1 for w in widths), widths
    assert {0.7, 0.9} <= set(widths)  # both bins of the narrow ways, not one kind of pocket
    others = nav.widest_passages(world, [(s[0], g) for s, g in
                                         (plain.sample_episode(rng) for _ in range(30))])
    assert sum(w >= 1.1 for w in others) >= 5, others  # the ordinary draw has wide ways too
    # Wider than 1.1 m counts too with narrow_width 1.5: ways of 1.1 m are drawn then.
    wider = task(narrow_fraction=1.0, narrow_width=1.5)
    widths = nav.widest_passages(world, [(s[0], g) for s, g in
                                         (wider.sample_narrow(rng) for _ in range(30))])
    assert max(widths) == 1.1 and all(w < 1.5 for w in widths)
    # No start within 1 m of the goal keeps min_goal_distance 1.2 m: no narrow episode.
    cramped = task(narrow_fraction=1.0, start_radius=1.0, min_goal_distance=1.2)
    assert cramped.sample_narrow(rng) is None
    (start, _), goal = cramped.sample_episode(rng)
    assert cramped.goal_is_valid(goal, start=start)
    for bad, message in (({"narrow_width": 0.7}, "narrow_width must be > 0.7"),
                         ({"narrow_fraction": 1.5}, "narrow_fraction must be in")):
        with pytest.raises(ValueError, match=message):
            make_configs(task=bad)
