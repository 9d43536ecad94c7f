"""The privileged expert (pdsac_learner.evaluation.expert): it flies the navigation protocol's
episodes within the drone's limits, only through run_trial's frames, with a planning grid per
room, and the generalisation command flies it."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from pdsac_learner.evaluation import expert as ex
from pdsac_learner.evaluation.loop import evaluate
from pdsac_learner.evaluation.protocols import protocol_spec
from pdsac_learner.evaluation.trials import EvaluationError


def _navigation(world: str, n: int):
    spec = protocol_spec("navigation", world)
    return evaluate(ex.Expert(), world, trials_per_target=1, targets=spec.targets[:n],
                    starts=spec.starts[:n])


@pytest.mark.parametrize("world", ["env2", "heldout/room00"])
def test_expert_arrives_in_navigation_episodes_within_the_limits(world):
    ev = _navigation(world, 12)
    outcomes = [r.outcome for r in ev.results]
    assert outcomes == ["arrived"] * 12, outcomes
    cmds = np.abs(np.concatenate([t.cmds for t in ev.trajectories]))
    # the drone's limits (config/sim.yaml): 0.25 m/s, 0.1 rad/s, 0.25 m/s; never beyond
    assert cmds[:, 0].max() <= 0.25 + 1e-9 and cmds[:, 1].max() <= 0.1 + 1e-9
    assert cmds[:, 2].max() <= 0.25 + 1e-9
    # a bound, not a timid crawl: 0.15 m/s on average here (it stops to turn at 0.1 rad/s),
    # about 30 s an episode, none near the 100 s (500 steps) of the protocol
    assert cmds[:, 0].mean() > 0.12
    assert max(len(t.actions) for t in ev.trajectories) < 400
    assert np.mean([r.duration for r in ev.results]) < 45.0


def test_expert_uses_reverse_when_the_way_lies_behind():
    # env1 is empty: a goal straight behind the start is flown backwards, not turned to.
    from pdsac_learner.evaluation.trials import Trial

    trial = [Trial(0, 0, (-3.0, 0.0, 2.0), 1, (1.0, 0.0, 2.0), 0.0)]
    ev = evaluate(ex.Expert(), "env1", trials_per_target=1, targets=np.array([trial[0].target]),
                  starts=[(np.array(trial[0].start), 0.0)])
    traj = ev.trajectories[0]
    assert ev.results[0].outcome == "arrived"
    assert (traj.cmds[:, 0] < 0).mean() > 0.9  # backwards nearly all the way
    assert ev.results[0].duration < 4.0 / 0.25 + 2.0  # 3.15 m to the arrival radius at 0.25 m/s


def test_expert_forward_only_turns_on_the_spot_and_a_turn_scale_is_proportional():
    # the same goal behind the start, forward only: it turns about pi at 0.1 rad/s first
    from pdsac_learner.evaluation.trials import Trial

    trial = Trial(0, 0, (-3.0, 0.0, 2.0), 1, (1.0, 0.0, 2.0), 0.0)
    ev = evaluate(ex.Expert(reverse=False, turn_scale=0.3), "env1", trials_per_target=1,
                  targets=np.array([trial.target]), starts=[(np.array(trial.start), 0.0)])
    traj = ev.trajectories[0]
    assert ev.results[0].outcome == "arrived"
    assert (traj.cmds[:, 0] >= 0).all()  # never backwards
    assert ev.results[0].duration > np.pi / 0.1 - 2.0  # the turn on the spot
    turn = np.abs(traj.actions[:, 1])
    assert turn[:20].min() > 0.99  # far off heading: full turn rate
    assert ((turn > 0.01) & (turn < 0.9)).sum() >= 3  # near the heading: proportionally less
    with pytest.raises(EvaluationError, match="turn_scale"):
        ex.Expert(turn_scale=-1.0)


def test_expert_refuses_to_fly_blind():
    with pytest.raises(EvaluationError, match="see_frame"):
        ex.Expert()(np.zeros(26, dtype=np.float32))


def test_planning_grids_are_per_room_content_not_name():
    from hydrone_sim.generator import generate, load_spec

    spec = load_spec("random")
    a = generate(spec, np.random.default_rng(1), "random")
    b = generate(spec, np.random.default_rng(2), "random")
    assert (a.name, a.path) == (b.name, b.path)  # the same name and spec path
    ga, gb = ex._grid(a), ex._grid(b)
    assert ga is not gb and ga is ex._grid(a)
    assert ga.points.shape != gb.points.shape or not np.array_equal(ga.points, gb.points)
    # every free cell keeps the planner's clearance from the room's obstacles
    assert (a.clearance(ga.points) >= ex.MIN_CLEARANCE - 1e-9).all()


def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.generalization",
                           *args], capture_output=True, text=True, cwd=cwd, timeout=600)


def test_generalization_command_flies_the_expert(tmp_path, monkeypatch, capsys):
    from pdsac_learner.evaluation import generalization as gen

    monkeypatch.setattr(gen, "SUITE_WORLDS", ("env1",))  # the suite's first room only
    out = tmp_path / "expert"
    assert gen.main(["--expert", "--out", str(out), "--rooms", "1",
                     "--trials-per-target", "2"]) == 0
    doc = json.loads((out / "generalization.json").read_text())
    assert doc["label"] == "expert" and doc["method"] == "expert" and doc["checkpoint"] == ""
    by = {(e["world"], e["protocol"]): e for e in doc["results"]}
    assert set(by) == {("env1", "paper"), ("env1", "navigation"),
                       ("heldout/room00", "navigation")}
    assert by[("env1", "paper")]["trials"] == 8 and by[("env1", "paper")]["success_rate"] == 100
    assert by[("env1", "navigation")]["success_rate"] == 100.0
    assert doc["heldout"]["rooms"] == 1 and doc["heldout"]["success_rate_mean"] >= 95.0
    assert "held-out rooms (1): success" in capsys.readouterr().out


def test_generalization_command_expert_errors_are_one_line(tmp_path):
    done = _cli("--expert", cwd=tmp_path)
    assert done.returncode == 2
    assert done.stderr.strip() == ("generalization: --expert needs --out (the folder of its "
                                   "generalization.json)")
    done = _cli("--expert", "--checkpoint", "x.pt", "--out", str(tmp_path), cwd=tmp_path)
    assert done.returncode == 2 and "not allowed with argument" in done.stderr
    assert "Traceback" not in done.stderr
