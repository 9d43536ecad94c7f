"""The distributed graph end to end through scripts/train.sh: a short run to max_updates, and the
fault drills (kill -9 of an actor, a sim and the learner; Ctrl-C) with no orphans left."""

import json
import os
import signal
import subprocess

import pytest
from test_graph_common import (
    TRAIN_SH,
    alive,
    executable,
    kill_run,
    last_metric,
    metrics,
    pid_of,
    read_csv,
    run_processes,
    starts,
    train_args,
)

pytestmark = [pytest.mark.ros, pytest.mark.slow]


@pytest.fixture
def run_dir(tmp_path):
    out = tmp_path / "run"
    yield out
    kill_run(out)  # only acts when a test failed half-way


def test_train_sh_rejects_bad_arguments(tmp_path):
    for args, message in ((["--method", "ppo"], "unknown method"),
                          (["--actors", "one"], "--actors"),
                          (["--updates", "-5"], "--updates"),
                          (["--world", "env9"], "unknown world"),
                          (["--envs-per-actor", "0"], "--envs-per-actor"),
                          (["--seed", "x"], "--seed must be a non-negative integer"),
                          (["--bogus"], "unknown argument"),
                          (["--sim-param", "shaping:=fast"], "shaping must be"),
                          (["--sim-param", "z_min:=9.0"], "z_min must be below z_max"),
                          (["--init-policy", str(tmp_path / "no.pt")], "no.pt' does not exist")):
        done = subprocess.run(["bash", str(TRAIN_SH), *args, "--out", str(tmp_path / "x")],
                              capture_output=True, text=True, timeout=30)
        assert done.returncode == 2, args
        assert message in done.stderr and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert "usage" in subprocess.run(["bash", str(TRAIN_SH), "--help"], capture_output=True,
                                     text=True, timeout=30).stdout


def test_train_sh_refuses_to_mix_with_an_earlier_run(tmp_path):
    out = tmp_path / "run"
    (out / "checkpoints").mkdir(parents=True)
    logs = "wall_time,updates\n1.0,100\n"
    (out / "metrics.csv").write_text(logs)

    def refused() -> str:
        done = subprocess.run(["bash", str(TRAIN_SH), "--out", str(out)], capture_output=True,
                              text=True, timeout=30)
        assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr
        return done.stderr

    # Stopped before its first checkpoint: a new run would append to its logs.
    assert "holds the logs of an earlier run but no checkpoint to resume" in refused()
    (out / "checkpoints" / "ckpt_000000100.pt").write_bytes(b"x")
    assert "already holds a run; pass --resume" in refused()
    assert (out / "metrics.csv").read_text() == logs  # untouched


def test_short_run_to_max_updates(procs, ros_env, ros_domain, run_dir):
    """The explorer runs 3 envs through its sim's batched lockstep (the evaluator one). 600
    updates: the 3 envs fill the replay fast, and the learner stops itself at max_updates."""
    train = procs.start(train_args(run_dir, ros_domain, 2, 600, "--envs-per-actor", "3",
                                   "--seed", "3"), env=ros_env)
    output, _ = train.communicate(timeout=170)
    assert train.returncode == 0, output[-3000:]
    rows = metrics(run_dir)
    assert rows, output[-2000:]
    # Replay filled past the warm-up, updates went to max_updates.
    assert int(rows[-1]["replay_size"]) >= 300
    assert [int(r["updates"]) for r in rows] == sorted(int(r["updates"]) for r in rows)
    assert int(rows[-1]["rejected_batches"]) == 0
    # Weights: 600 updates / weights_every 25 = 24 versions, + 1 final publication.
    versions = [int(r["policy_version"]) for r in rows]
    assert versions == sorted(versions) and versions[-1] >= 4
    # Checkpoints: the final one (600) and the newest others, atomically named.
    names = sorted(p.name for p in (run_dir / "checkpoints").iterdir())
    assert "ckpt_000000600.pt" in names and len(names) <= 3
    assert not [n for n in names if not n.startswith("ckpt_")]  # no temp files left
    # The actors ran with the learner's weights (episode stats carry their version).
    episodes = read_csv(run_dir / "episodes.csv")  # 60-step episodes
    assert {r["role"] for r in episodes} <= {"explore", "evaluate"}
    # --sim-param max_steps:=60 reached the actors (they end the episodes), via the run's file.
    assert max(int(r["steps"]) for r in episodes) == 60
    assert "max_steps: 60" in (run_dir / "sim_params.yaml").read_text()
    # That explorer episodes end with the learner's weights is waited for, not assumed, in
    # test_kill_actor_sim_learner_then_ctrl_c: 600 updates end when the explorer's 300th step
    # per env arrives, and on a loaded machine (actors at nice 19) its weights came later.
    # The batched explorer's experience was accepted, and its 3 envs' episodes all arrived.
    # 50 transitions per env in each batch: 150 rows (the last row may miss one batch's count)
    accepted, steps = int(rows[-1]["accepted_batches"]), int(rows[-1]["env_steps"])
    assert accepted >= 2 and abs(steps - 150 * accepted) <= 150, (steps, accepted)
    explore = [r for r in episodes if r["role"] == "explore"]
    assert len(explore) >= 3 and {r["outcome"] for r in explore} <= {"1", "2", "3", "4"}
    logs = run_dir / "logs"
    assert "3 env(s)" in (logs / "actor1.log").read_text()
    assert "3 env(s)" in (logs / "sim1.log").read_text()
    assert "1 env(s)" in (logs / "actor0.log").read_text()
    assert "stopped at 600 updates" in (run_dir / "logs" / "learner.log").read_text()
    assert run_processes(run_dir) == []  # every sim and actor is gone too
    # --seed 3 seeded the learner and both actors (actor i uses 3 + i).
    assert json.loads((run_dir / "config.json").read_text())["learner"]["seed"] == 3
    for i in (0, 1):
        assert "-p seed:=3" in (logs / f"actor{i}.log").read_text().splitlines()[0]


def test_vertical_rangefinders_train_through_the_graph(procs, ros_env, ros_domain, run_dir,
                                                       wait_for):
    """The issue's broken run: vertical rangefinders on, single-env actors (the evaluator and
    an explorer), a few hundred updates. Every actor builds the 25-range observation the gym
    env builds (range/up, range/down through ROS), so no batch is rejected and both train."""
    # The run stops on Ctrl-C once both roles have shown up, not at a fixed update count: on a
    # loaded machine the evaluator's first episode can come after 300 updates (CI saw it).
    train = procs.start(train_args(run_dir, ros_domain, 2, 100000, "--sim-param",
                                   "vertical_rangefinders:=true", "--seed", "4"), env=ros_env)

    def roles() -> set:
        return {r["role"] for r in read_csv(run_dir / "episodes.csv")}

    wait_for(lambda: last_metric(run_dir, "updates") >= 300 and "evaluate" in roles(), 150,
             "300 updates and an evaluator episode")
    procs.signal_group(train, signal.SIGINT)
    output, _ = train.communicate(timeout=60)
    assert train.returncode == 130, output[-3000:]
    rows = metrics(run_dir)
    assert int(rows[-1]["updates"]) >= 300 and int(rows[-1]["accepted_batches"]) >= 2
    assert int(rows[-1]["rejected_batches"]) == 0
    logs = run_dir / "logs"
    for i in (0, 1):
        log = (logs / f"actor{i}.log").read_text()
        assert "obs_dim 28" in log and "Traceback" not in log, log[-2000:]
    # The explorer's batches were accepted (above); both roles finished episodes.
    assert roles() == {"explore", "evaluate"}
    assert run_processes(run_dir) == []


def test_paced_explorer_gives_its_steps_per_update(procs, ros_env, ros_domain, run_dir):
    """explorer_steps_per_update 0.25 (train.sh hands it to the actors too): an explorer that
    alone would give several steps per update waits for the learner, so from the cap's start
    the replay grows by a quarter of a transition per update (the learner's own limit, 1 / (K x
    D) = 4 updates per transition, only ever makes it wait for data). The cap is an upper bound
    whatever the load; it is reached (and the explorer reports its waits) when the explorer is
    the faster side, which a loaded machine can prevent (a CI run at load 9 gave 0.16 steps per
    update and no wait), so the lower bound is asserted only where the explorer waited. The
    explorer runs at nice 0 here to give it its share of the CPU."""
    args = train_args(run_dir, ros_domain, 2, 1200, "--param", "explorer_steps_per_update:=0.25",
                      "--param", "actor_hidden:=[256,256]", "--param", "critic_hidden:=[256,256]",
                      "--param", "batch_size:=256", "--nice", "0")
    train = procs.start(args, env=ros_env)
    output, _ = train.communicate(timeout=240)
    assert train.returncode == 0, output[-3000:]
    rows = [r for r in metrics(run_dir) if int(r["updates"]) >= 400]
    first, last = rows[0], rows[-1]
    per_update = ((int(last["env_steps"]) - int(first["env_steps"]))
                  / (int(last["updates"]) - int(first["updates"])))
    assert per_update <= 0.25 * 1.3, (per_update, first, last)  # never ahead of the cap
    logs = run_dir / "logs"
    actor_log = (logs / "actor1.log").read_text()
    assert "-p explorer_steps_per_update:=0.25" in actor_log
    if "waited" in actor_log:  # its progress line says how long: the cap was what held it
        assert per_update >= 0.25 * 0.7, (per_update, first, last)
    assert "replay ratio 4 (explorers paced to 0.25 steps per update each)" in (
        logs / "learner.log").read_text()


def test_kill_actor_sim_learner_then_ctrl_c(procs, ros_env, ros_domain, run_dir, wait_for):
    """The explorer runs 2 batched envs, the evaluator the single-env topics."""
    train = procs.start(train_args(run_dir, ros_domain, 2, 1_000_000, "--envs-per-actor", "2"),
                        env=ros_env)
    wait_for(lambda: last_metric(run_dir, "updates") >= 100, 150, "100 updates")
    # The batched explorer plays with the learner's weights: an episode of it ends with a
    # version >= 1 (the version it held when the episode ended; 0 = random actions).
    wait_for(lambda: any(r["role"] == "explore" and int(r["policy_version"]) >= 1
                         for r in read_csv(run_dir / "episodes.csv")), 120,
             "an explorer episode played with the learner's weights")

    # kill -9 of the exploring actor and of the evaluator's sim: both come back, the evaluator
    # (whose sim vanished) keeps running in the same process, and training goes on.
    actor1, sim0, actor0 = (pid_of(run_dir, n) for n in ("actor1", "sim0", "actor0"))
    os.kill(actor1, signal.SIGKILL)
    os.kill(sim0, signal.SIGKILL)
    wait_for(lambda: starts(run_dir, "actor1") == 2 and starts(run_dir, "sim0") == 2, 30,
             "train.sh to restart actor1 and sim0")
    accepted = last_metric(run_dir, "accepted_batches")
    wait_for(lambda: last_metric(run_dir, "accepted_batches") > accepted + 5, 60,
             "experience from the restarted actor")
    eval_rows = len([r for r in read_csv(run_dir / "episodes.csv") if r["actor_id"] == "0"])
    wait_for(lambda: len([r for r in read_csv(run_dir / "episodes.csv")
                          if r["actor_id"] == "0"]) > eval_rows, 90,
             "an evaluator episode on the restarted sim")
    assert pid_of(run_dir, "actor0") == actor0 and alive(actor0)

    # kill -9 of the learner: restarted with resume:=true, the update counter continues from
    # the newest checkpoint, and the actors reconnect without being restarted.
    wait_for(lambda: (run_dir / "checkpoints").is_dir()
             and any((run_dir / "checkpoints").iterdir()), 60, "a checkpoint")
    learner = pid_of(run_dir, "learner")
    newest = max(int(p.name[5:14]) for p in (run_dir / "checkpoints").glob("ckpt_*.pt"))
    os.kill(learner, signal.SIGKILL)
    log = run_dir / "logs" / "learner.log"
    wait_for(lambda: "resumed from ckpt_" in log.read_text(errors="replace"), 60,
             "the learner to resume")
    resumed_line = next(line for line in log.read_text().splitlines() if "resumed from" in line)
    resumed_at = int(resumed_line.split(": ")[-1].split(" updates")[0])
    assert resumed_at >= newest and resumed_at % 50 == 0  # a checkpoint_every multiple
    wait_for(lambda: last_metric(run_dir, "updates") > resumed_at + 50, 120,
             "updates after the resume")
    assert starts(run_dir, "learner") == 2
    assert starts(run_dir, "actor1") == 2 and starts(run_dir, "actor0") == 1
    assert int(metrics(run_dir)[-1]["replay_size"]) > 0  # refilled by the same actors

    # kill -9 of the batched explorer's sim: the same actor process aborts its 2 episodes,
    # finds the restarted sim with backoff and sends experience again.
    actor1 = pid_of(run_dir, "actor1")
    os.kill(pid_of(run_dir, "sim1"), signal.SIGKILL)
    wait_for(lambda: starts(run_dir, "sim1") == 2, 30, "train.sh to restart sim1")
    accepted = last_metric(run_dir, "accepted_batches")
    wait_for(lambda: last_metric(run_dir, "accepted_batches") > accepted + 5, 90,
             "experience from the batched explorer on its restarted sim")
    assert pid_of(run_dir, "actor1") == actor1 and alive(actor1)
    assert "episodes aborted" in (run_dir / "logs" / "actor1.log").read_text()

    # Ctrl-C: train.sh stops everything and leaves no process behind.
    procs.signal_group(train, signal.SIGINT)
    train.wait(timeout=60)
    assert train.returncode == 130
    assert run_processes(run_dir) == []
    assert log.read_text().count("stopped at") == 1  # the killed learner never got that far


@pytest.mark.parametrize("node, params, message", [
    ("learner", ["method:=ppo"], "unknown method"),
    ("learner", ["weights_every:=0"], "weights_every"),
    ("actor", ["role:=watch"], "role must be"),
    ("actor", ["world:=env9"], "env9"),
    ("actor", ["n_envs:=0"], "n_envs must be >= 1"),
    ("actor", ["explorer_steps_per_update:=-1.0"], "'explorer_steps_per_update' must be >= 0"),
    ("learner", ["n_actors:=1", "explorer_steps_per_update:=1.0"],
     "explorer_steps_per_update needs >= 1 explorer, got 0"),
    ("actor", ["role:=evaluate", "n_envs:=3"], "n_envs must be 1 for the evaluate role"),
])
def test_nodes_refuse_bad_parameters_in_one_line(ros_env, tmp_path, node, params, message):
    package = {"learner": "pdsac_learner", "actor": "pdsac_actor"}[node]
    args = [executable(package, node), "--ros-args", "-p", f"run_dir:={tmp_path / 'run'}"]
    for param in params:
        args += ["-p", param]
    done = subprocess.run(args, env=ros_env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 2
    assert message in done.stderr and len(done.stderr.strip().splitlines()) == 1, done.stderr
