"""A real-time flight: the sim node stepping in real time (x4), the navigator flying an exported
ONNX policy, and the world's four targets sent through the NavigateToPoint action one after
another; the outcomes equal those of the lockstep in-process evaluation of the same policy.

The policy is the hand-weighted steering policy (pdsac_actor.steering_policy: a fresh clone has
no trained checkpoint), saved as a learner checkpoint and exported like any other."""

from __future__ import annotations

import subprocess

import pytest
from pdsac_actor.flight_check import fly_realtime, lockstep_outcomes, markdown_table
from pdsac_actor.onnx_policy import OnnxPolicy
from pdsac_actor.steering_policy import save_steering_checkpoint
from pdsac_learner.evaluate import make_task
from pdsac_learner.export import export_policy

REAL_TIME_FACTOR = 4.0  # 50 ms of wall time per control step: the navigator needs ~2 ms


@pytest.mark.ros
@pytest.mark.slow
def test_real_time_flights_match_the_lockstep_evaluation(tmp_path, procs, ros_domain):
    ckpt = save_steering_checkpoint(tmp_path / "steering.pt", "env1")
    onnx_path, meta = export_policy(ckpt, tmp_path / "steering.onnx")
    task = make_task("env1")
    targets = task.eval_targets
    lockstep = lockstep_outcomes(OnnxPolicy(onnx_path), "env1", targets, {}, seed=0)

    def start(args, env, log_path):  # the fixture's process group: nothing outlives the test
        return procs.start(args, env=env, stdout=open(log_path, "w"), stderr=subprocess.STDOUT)

    realtime = fly_realtime(onnx_path, "env1", targets, {}, REAL_TIME_FACTOR, ros_domain,
                            seed=0, start_process=start, log_dir=tmp_path)
    assert [r["outcome"] for r in lockstep] == ["arrived"] * 4
    assert [r["outcome"] for r in realtime] == [r["outcome"] for r in lockstep]
    for r in realtime:  # the action's result: within the arrival radius, after a real flight
        assert r["distance"] < task.config.arrival_radius and r["time_flown"] > 5.0
    assert all(p.poll() is not None for p in procs.procs)  # sim and navigator were stopped
    report = {"targets": targets.tolist(), "real_time_factor": REAL_TIME_FACTOR,
              "scenarios": {"clean": {"lockstep": lockstep, "realtime": realtime}}}
    table = markdown_table(report).splitlines()
    assert table[2].startswith("| clean | lockstep, in-process | arrived (")
    assert table[3].startswith("| clean | real time x4, ROS | arrived (")
    assert table[3].endswith("| 4/4 |")
