"""Evaluation outputs: the CLI on a real checkpoint, results files, figures, the rosbag2, and
bad inputs (one line, non-zero exit)."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np
import pytest
from pdsac_learner.checkpoint import save_checkpoint
from pdsac_learner.config import load_config
from pdsac_learner.evaluate import evaluate, load_trajectories, main, make_task, write_results
from pdsac_learner.evaluation.bag import TOPICS, message_counts, write_bag
from pdsac_learner.evaluation.figures import (
    mean_curve,
    moving_average,
    plot_training_curves,
    plot_trajectories,
    read_eval_curve,
)
from pdsac_learner.sac import Agent
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore


def _checkpoint(path, obs_dim: int, hidden=(32, 32)) -> str:
    cfg = load_config("sac", overrides={"actor_hidden": list(hidden), "critic_hidden": [32]})
    save_checkpoint(path, Agent(cfg, obs_dim, 3), {"note": "test"})
    return str(path)


def climb_only(obs):
    return np.array([0.0, 0.0, 1.0], dtype=np.float32)


@pytest.fixture(scope="module")
def climbs():
    """One evaluation in env2 (1 trial per target) whose trajectories the tests reuse."""
    return evaluate(climb_only, "env2", trials_per_target=1, seed=3)


def _png_ok(path) -> None:
    image = mpimg.imread(path)
    assert image.ndim == 3 and image.shape[0] > 100 and image.shape[1] > 100
    assert image.std() > 0.01  # not a blank canvas


@pytest.mark.slow
def test_cli_on_a_checkpoint_writes_results_figure_and_bag(tmp_path):
    task = make_task("env1")
    ckpt = _checkpoint(tmp_path / "run" / "checkpoints" / "ckpt_000000100.pt", task.obs_dim)
    proc = subprocess.run(
        [sys.executable, "-m", "pdsac_learner.evaluate", "--checkpoint", ckpt, "--world", "env1",
         "--trials-per-target", "2", "--seed", "5", "--bag", "--label", "SAC"],
        capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    out = tmp_path / "run" / "checkpoints" / "eval"  # default: next to the checkpoint
    row = [ln for ln in proc.stdout.splitlines() if ln.startswith("SAC ")]
    assert len(row) == 1 and " env1 " in row[0] and " 8 " in row[0]
    doc = json.loads((out / "eval_env1.json").read_text())
    assert doc["summary"]["trials"] == 8 and len(doc["trials"]) == 8
    assert doc["extra"]["checkpoint"] == ckpt and doc["seed"] == 5
    rates = doc["summary"]["success_rate"] + doc["summary"]["collision_rate"]
    assert rates + doc["summary"]["timeout_rate"] == pytest.approx(100.0)
    with open(out / "eval_env1.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 8 and [int(r["target_index"]) for r in rows] == [0, 0, 1, 1, 2, 2, 3, 3]
    assert [float(r["episode_return"]) for r in rows] == [t["episode_return"]
                                                          for t in doc["trials"]]
    trajectories = load_trajectories(out / "trajectories_env1.npz")
    assert [t.trial for t in trajectories] == list(range(8))
    assert [len(t.actions) for t in trajectories] == [int(r["steps"]) for r in rows]
    _png_ok(out / "trajectories_env1.png")
    assert (out / "trajectories_env1.pdf").read_bytes()[:4] == b"%PDF"
    counts = message_counts(out / "bag_env1")
    assert counts["/hydrone/goal"] == 8 and counts["/hydrone/markers"] == 1
    assert counts["/tf"] == counts["/hydrone/odom"]
    assert counts["/hydrone/cmd_vel"] == sum(len(t.actions) for t in trajectories)
    assert counts["/hydrone/scan"] == counts["/hydrone/odom"] == counts["/hydrone/cmd_vel"] + 8
    # Another protocol into the same folder names its files after itself: nothing is overwritten.
    episodes = tmp_path / "two_episodes.yaml"
    episodes.write_text("world: env1\nepisodes:\n"
                        "  - {start: [0.3, -3.2, 3.4], yaw_deg: -122.0, goal: [3.0, -0.6, 2.6]}\n"
                        "  - {start: [2.7, -3.2, 1.2], yaw_deg: 52.0, goal: [-2.8, -2.4, 0.9]}\n")
    proc = subprocess.run(
        [sys.executable, "-m", "pdsac_learner.evaluate", "--checkpoint", ckpt, "--world", "env1",
         "--protocol", "navigation", "--episodes", str(episodes), "--bag", "--out", str(out)],
        capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads((out / "navigation_env1.json").read_text())["summary"]["trials"] == 2
    assert message_counts(out / "bag_navigation_env1")["/hydrone/goal"] == 2
    assert message_counts(out / "bag_env1")["/hydrone/goal"] == 8


def test_results_files_round_trip(climbs, tmp_path):
    paths = write_results(climbs, tmp_path)
    again = load_trajectories(paths["trajectories"])
    for a, b in zip(climbs.trajectories, again, strict=True):
        assert np.array_equal(a.positions, b.positions) and np.array_equal(a.ranges, b.ranges)
        assert np.array_equal(a.cmds, b.cmds) and a.outcome == b.outcome == "collision"
    assert not list(tmp_path.glob(".*.tmp"))  # temp files of the atomic writes are gone


def test_bag_reads_back_with_rosbags(climbs, tmp_path):
    from hydrone_sim.world import load_world

    world = load_world("env2")
    bag = write_bag(tmp_path / "bag", climbs.trajectories, world=world)
    steps = [len(t.stamps_ns) for t in climbs.trajectories]
    assert message_counts(bag) == {"/hydrone/scan": sum(steps), "/hydrone/odom": sum(steps),
                                   "/tf": sum(steps), "/hydrone/cmd_vel": sum(steps) - 4,
                                   "/hydrone/goal": 4, "/hydrone/markers": 1}
    store = get_typestore(Stores.ROS2_JAZZY)
    with Reader(bag) as reader:
        assert {c.topic: c.msgtype for c in reader.connections} == TOPICS
        scans = [(t, store.deserialize_cdr(raw, c.msgtype)) for c, t, raw in reader.messages()
                 if c.topic == "/hydrone/scan"]
        odoms = [store.deserialize_cdr(raw, c.msgtype) for c, _, raw in reader.messages()
                 if c.topic == "/hydrone/odom"]
        tfs = [store.deserialize_cdr(raw, c.msgtype) for c, _, raw in reader.messages()
               if c.topic == "/tf"]
        markers = [store.deserialize_cdr(raw, c.msgtype) for c, _, raw in reader.messages()
                   if c.topic == "/hydrone/markers"][0].markers
    # The room: 4 walls and env 2's 4 pillars (cylinders, 2 x radius across).
    assert [m.ns for m in markers] == ["walls"] * 4 + ["cylinders"] * 4
    assert markers[4].type == 3 and markers[4].scale.x == 2 * world.cylinders[0].radius
    # /tf carries each step's pose as odom -> base_link, with the odometry's stamp.
    tf = tfs[5].transforms[0]
    assert (tf.header.frame_id, tf.child_frame_id) == ("odom", "base_link")
    assert tf.transform.translation.z == odoms[5].pose.pose.position.z
    assert tf.header.stamp == odoms[5].header.stamp
    first = climbs.trajectories[0]
    assert np.array_equal(scans[0][1].ranges, first.ranges[0])
    assert len(scans[0][1].ranges) == 23 and scans[0][1].header.frame_id == "base_link"
    assert odoms[5].pose.pose.position.z == first.positions[5, 2]
    stamps = [t for t, _ in scans]
    assert stamps == sorted(stamps) and len(set(stamps)) == len(stamps)
    # The stamp inside each message is the bag's time (simulated time, one period apart).
    assert scans[1][0] - scans[0][0] == 200_000_000
    assert scans[0][1].header.stamp.sec * 10**9 + scans[0][1].header.stamp.nanosec == scans[0][0]
    write_bag(tmp_path / "bag", climbs.trajectories[:1])  # replaces the old bag
    assert message_counts(bag)["/hydrone/goal"] == 1
    assert "/hydrone/markers" not in message_counts(bag)  # no world given: no markers


def test_training_curves_from_episodes_csv(tmp_path):
    assert moving_average([1, 2, 3, 4], 2).tolist() == [1.0, 1.5, 2.5, 3.5]
    assert moving_average([0.0] * 100 + [200.0] * 100, 100)[-1] == 200.0
    runs = {}
    for k, name in enumerate(["SAC", "PDSAC-P"]):
        run = tmp_path / name
        run.mkdir()
        with open(run / "episodes.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["wall_time", "learner_updates", "actor_id", "role", "episode_return",
                        "outcome"])
            for i in range(300):
                w.writerow([i, i * 100, 0, "evaluate", 200.0 * k * (i > 150) - 20 * (i % 2), 1])
                w.writerow([i, i * 100, 1, "explore", 999.0, 1])  # not the curve
        runs[name] = read_eval_curve(run)
    updates, returns = runs["PDSAC-P"]
    assert len(updates) == 300 and returns.max() == 200.0 and 999.0 not in returns
    with open(tmp_path / "PDSAC-P" / "episodes.csv", "a") as f:
        f.write("300,30000,0,evaluate,150")  # a live run's half-written row: left out
    assert np.array_equal(read_eval_curve(tmp_path / "PDSAC-P")[0], updates)
    paths = plot_training_curves(runs, tmp_path / "fig3", title="env1")
    assert [p.suffix for p in paths] == [".png", ".pdf"]
    _png_ok(paths[0])


def test_seeds_of_a_method_give_a_mean_curve_and_band(tmp_path):
    flat = (np.arange(0, 101, 10.0), np.zeros(11))
    rising = (np.arange(50, 201, 10.0), np.arange(50, 201, 10.0))  # returns = updates
    grid, mean, low, high = mean_curve([flat, rising], window=1, points=6)
    # Only the updates both runs cover: 50 to 100.
    assert grid.tolist() == [50.0, 60.0, 70.0, 80.0, 90.0, 100.0]
    assert np.allclose(mean, grid / 2) and np.allclose(low, 0) and np.allclose(high, grid)
    assert all(a.size == 0 for a in mean_curve([(np.zeros(0), np.zeros(0))]))
    paths = plot_training_curves({"SAC": [flat, rising], "PDSAC": [rising]},
                                 tmp_path / "seeds", title="env2")
    _png_ok(paths[0])


@pytest.mark.slow
def test_trajectory_figure_one_panel_per_method(climbs, tmp_path):
    paths = plot_trajectories({"PDSAC-P": climbs.trajectories, "SAC": climbs.trajectories[:2]},
                              "env2", tmp_path / "fig4")
    _png_ok(paths[0])
    assert paths[1].stat().st_size > 1000


@pytest.mark.parametrize("case", ["missing", "architecture", "world", "targets", "truncated",
                                  "shaping"])
def test_bad_input_gives_one_line_and_exit_2(case, tmp_path, capsys):
    good = _checkpoint(tmp_path / "good.pt", make_task("env1").obs_dim)
    args = {"missing": ["--checkpoint", str(tmp_path / "nope.pt"), "--world", "env1"],
            "architecture": ["--checkpoint", _checkpoint(tmp_path / "small.pt", 10),
                             "--world", "env1"],
            "world": ["--checkpoint", good, "--world", "env9"],
            "targets": ["--checkpoint", good, "--world", "env1", "--targets",
                        str(tmp_path / "none.yaml")],
            "truncated": ["--checkpoint", str(tmp_path / "cut.pt"), "--world", "env1"],
            "shaping": ["--checkpoint", good, "--sim-param", "shaping:=1.0"]}[case]
    (tmp_path / "cut.pt").write_bytes((tmp_path / "good.pt").read_bytes()[:500])
    assert main(["evaluate", *args, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("evaluate: ")
    expected = {"missing": "does not exist", "architecture": "obs_dim 10",
                "world": "unknown world 'env9'", "targets": "cannot read targets file",
                "truncated": "truncated or corrupt",
                "shaping": "unknown simulator setting 'shaping'"}[case]
    assert expected in err
    assert not (tmp_path / "out").exists()


def test_evaluation_repeats_the_observation_settings_but_never_the_training_rewards():
    from pdsac_learner.evaluate import EvaluationError, world_configs

    _, _, task_cfg = world_configs("env1", {"observe_altitude": True, "include_prev_action": True})
    assert task_cfg.observe_altitude and task_cfg.include_prev_action
    assert (task_cfg.shaping, task_cfg.clearance_penalty) == (0.0, 0.0)
    with pytest.raises(EvaluationError, match="unknown simulator setting 'clearance_penalty'"):
        world_configs("env1", {"clearance_penalty": 1.0})


@pytest.mark.slow
def test_bad_input_in_a_real_process_has_no_traceback(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluate", "--checkpoint",
                           str(tmp_path / "nope.pt"), "--world", "env1"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    lines = [ln for ln in proc.stderr.splitlines() if "pybullet build time" not in ln]
    assert lines == [f"evaluate: checkpoint {tmp_path / 'nope.pt'} does not exist"]


def test_videos_one_per_target_read_back(climbs, tmp_path):
    """write_videos: one MP4 per target (its first trial), a frame per control step, the room
    and the moving drone in them (frames differ, none blank)."""
    import imageio.v2 as imageio
    from pdsac_learner.evaluate import world_configs
    from pdsac_learner.evaluation.video import write_videos

    world, sim_cfg, task_cfg = world_configs("env2")
    trajectories = climbs.trajectories[:2]
    paths = write_videos(trajectories, world, sim_cfg, task_cfg, tmp_path, "env2", 160, 120)
    assert [p.name for p in paths] == ["video_env2_target0.mp4", "video_env2_target1.mp4"]
    assert not list(tmp_path.glob(".*"))  # no temporary file left
    reader = imageio.get_reader(paths[0])
    frames = [frame for frame in reader]
    assert reader.get_meta_data()["fps"] == pytest.approx(10.0)
    reader.close()
    assert len(frames) == len(trajectories[0].positions)
    assert frames[0].shape == (120, 160, 3) and frames[0].std() > 5
    changed = np.abs(frames[-1].astype(int) - frames[0].astype(int)).max(axis=2) > 40
    assert changed.sum() > 20  # the drone moved and left a trail


def test_evaluate_flies_the_drone_of_the_checkpoints_run(tmp_path, capsys):
    """A run trained with the altitude input, faster turns and lidar noise (train.sh's
    sim_params.yaml next to checkpoints/): evaluate repeats the drone and its observation
    without being told, leaves the noise to the protocol, and --sim-param goes over the run."""
    from hydrone_sim.config import write_params_file

    run = tmp_path / "run"
    run.mkdir()
    write_params_file(run / "sim_params.yaml", ["observe_altitude:=true", "max_angular:=0.25",
                                                "lidar_noise:=0.05", "clearance_penalty:=1.0"])
    obs_dim = make_task("env1", {"observe_altitude": True}).obs_dim
    ckpt = _checkpoint(run / "checkpoints" / "ckpt_000000100.pt", obs_dim)
    out = tmp_path / "out"
    assert main(["evaluate", "--checkpoint", ckpt, "--world", "env1", "--trials-per-target",
                 "1", "--no-plot", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert f"settings of the run ({run / 'sim_params.yaml'}): " in err
    assert "max_angular:=0.25" in err and "observe_altitude:=true" in err
    assert "lidar_noise" not in err and "clearance_penalty" not in err
    recorded = json.loads((out / "eval_env1.json").read_text())["extra"]["sim_params"]
    assert recorded["max_angular"] == 0.25 and recorded["observe_altitude"] is True
    assert "lidar_noise" not in recorded and "clearance_penalty" not in recorded
    # --sim-param over the run's value; a settings file of another observation is refused.
    assert main(["evaluate", "--checkpoint", ckpt, "--world", "env1", "--trials-per-target",
                 "1", "--no-plot", "--out", str(out), "--sim-param", "max_angular:=0.1"]) == 0
    assert json.loads((out / "eval_env1.json").read_text())["extra"]["sim_params"][
        "max_angular"] == 0.1
    plain = tmp_path / "plain.yaml"
    write_params_file(plain, [])
    assert main(["evaluate", "--checkpoint", ckpt, "--world", "env1", "--sim-config",
                 str(plain), "--no-plot", "--out", str(tmp_path / "none")]) == 2
    assert f"obs_dim {obs_dim}" in capsys.readouterr().err
    assert main(["evaluate", "--checkpoint", ckpt, "--world", "env1", "--sim-config",
                 str(tmp_path / "missing.yaml"), "--out", str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "cannot read parameter file" in err
