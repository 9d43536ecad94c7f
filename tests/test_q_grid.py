"""q_grid: the critic's Q over (linear, yaw) actions at a state of an evaluation episode."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from pdsac_learner.checkpoint import save_checkpoint
from pdsac_learner.config import load_config
from pdsac_learner.evaluate import evaluate, make_task, write_results
from pdsac_learner.evaluation.q_grid import main
from pdsac_learner.sac import Agent


def climb_only(obs):
    return np.array([0.0, 0.0, 1.0], dtype=np.float32)


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    """A checkpoint of a small mirror-trained agent and env1 trajectories (1 trial per target)."""
    root = tmp_path_factory.mktemp("qgrid")
    task = make_task("env1")
    cfg = load_config("pdsac", overrides={"actor_hidden": [16], "critic_hidden": [16],
                                          "mirror_augment": 0.5})
    torch.manual_seed(0)
    agent = Agent(cfg, task.obs_dim, 3, mirror=task.mirror())
    save_checkpoint(root / "ckpt.pt", agent)
    paths = write_results(evaluate(climb_only, "env1", trials_per_target=1), root)
    return agent, task, str(root / "ckpt.pt"), str(paths["trajectories"])


def test_grid_is_the_lower_twins_expected_q(flown, capsys):
    agent, task, ckpt, traj = flown
    assert main(["--checkpoint", ckpt, "--trajectories", traj, "--world", "env1",
                 "--trial", "2", "--step", "3", "--size", "5"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("trial 2 (collision), step 3: position (")
    header, rows = lines[2], lines[3:]
    assert header.split()[-5:] == ["-1.00", "-0.50", "0.00", "0.50", "1.00"] and len(rows) == 5
    # the state: climb_only flies straight up from the world's start, so step 3 is 3 x 0.05 m up
    data = np.load(traj)
    at = data["offsets"][2] + 3
    obs = task.observe(data["ranges"][at], data["positions"][at], data["quaternions"][at],
                       data["goal"][2], prev_action=None)
    with torch.no_grad():
        x = torch.as_tensor(obs)[None]
        vertical = float(agent.policy.deterministic(x)[0, 2])
        a = torch.tensor([[0.5, -1.0, vertical]])  # row linear 0.5, column yaw -1
        q = float(agent.q_values(agent.critic(x, a)).min(0).values[0])
    assert float(rows[3].split()[1]) == pytest.approx(q, abs=0.006)


@pytest.mark.parametrize("args, message", [
    (["--trial", "9"], "--trial 9 not in 0..3"),
    (["--step", "100000"], "--step 100000 not in 0.."),
    (["--world", "env2"], None),  # another world: fine, the state is rebuilt there
    (["--size", "1"], "--size must be >= 2"),
    (["--checkpoint", "/nonexistent.pt"], "does not exist"),
])
def test_bad_input_is_one_line_and_exit_2(flown, capsys, args, message):
    _, _, ckpt, traj = flown
    base = {"--checkpoint": ckpt, "--trajectories": traj, "--world": "env1"}
    for flag, value in zip(args[::2], args[1::2], strict=True):
        base[flag] = value
    argv = [v for kv in base.items() for v in kv]
    code = main(argv)
    err = capsys.readouterr().err
    if message is None:
        assert code == 0 and err == ""
        return
    assert code == 2 and message in err and err.count("\n") == 1


def test_a_checkpoint_of_another_observation_size_is_refused(flown, tmp_path, capsys):
    _, _, _, traj = flown
    cfg = load_config("sac", overrides={"actor_hidden": [8], "critic_hidden": [8]})
    save_checkpoint(tmp_path / "small.pt", Agent(cfg, 7, 3))
    assert main(["--checkpoint", str(tmp_path / "small.pt"), "--trajectories", traj,
                 "--world", "env1"]) == 2
    assert "checkpoint observes 7 values, env1's task 26" in capsys.readouterr().err


def test_the_runs_observation_settings_come_from_its_sim_params_yaml(flown, tmp_path, capsys):
    """A policy trained with the altitude input (obs_dim 27) is rebuilt with it from the
    run's sim_params.yaml (<run>/sim_params.yaml next to checkpoints/), and refused without."""
    from hydrone_sim.config import write_params_file

    _, _, _, traj = flown
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    task = make_task("env1", {"observe_altitude": True})
    assert task.obs_dim == 27
    cfg = load_config("sac", overrides={"actor_hidden": [8], "critic_hidden": [8]})
    ckpt = run / "checkpoints" / "ckpt_00000100.pt"
    save_checkpoint(ckpt, Agent(cfg, task.obs_dim, 3))
    argv = ["--checkpoint", str(ckpt), "--trajectories", traj, "--world", "env1", "--size", "3"]
    assert main(argv) == 2
    assert "checkpoint observes 27 values, env1's task 26 (pass its run's sim_params.yaml" in (
        capsys.readouterr().err)
    write_params_file(run / "sim_params.yaml", ["observe_altitude:=true", "clearance_penalty:=1.0"])
    assert main(argv) == 0  # the training-only clearance penalty is not an evaluation setting
    assert capsys.readouterr().out.splitlines()[2].split()[-3:] == ["-1.00", "0.00", "1.00"]
    (tmp_path / "bad.yaml").write_text("a: [\n")
    assert main([*argv, "--sim-config", str(tmp_path / "bad.yaml")]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml is not valid YAML" in err and err.count("\n") == 1


def test_a_state_with_earlier_scans_is_rebuilt_as_the_policy_saw_it():
    """scan_history 3: q_grid's observation of each step of a flown trajectory is, value for
    value, the one the evaluation loop fed the policy."""
    from pdsac_learner.evaluation.q_grid import observation

    seen = []

    def recording(obs):
        seen.append(np.array(obs))
        return np.array([1.0, 1.0, 0.2], dtype=np.float32)  # forward and turning: scans change

    ev = evaluate(recording, "env1", trials_per_target=1, sim_params={"scan_history": 3},
                  targets=np.array([[3.0, 0.0, 2.5]]))
    traj = ev.trajectories[0]
    task = make_task("env1", {"scan_history": 3})
    assert len(seen) == len(traj.actions) >= 5
    for step, obs in enumerate(seen):
        np.testing.assert_array_equal(observation(task, traj, step), obs)
    n = task.n_ranges
    assert not np.array_equal(seen[4][n + 3:2 * n + 3], seen[4][:n])  # the scans did differ
