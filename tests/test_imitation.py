"""DAgger from the privileged expert (pdsac_learner.imitation): its rooms, its files, its resume,
its errors, and that its checkpoints are ordinary learner checkpoints the suite scores."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import numpy as np
import pytest
from pdsac_learner import imitation, imitation_capacity, imitation_fit

pytestmark = pytest.mark.usefixtures("one_torch_thread")


def _rows(out):
    with (out / "imitation.csv").open() as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("dagger") / "seed0"
    rows = imitation.train(out, seed=0, n_rooms=2, episodes=2, iterations=2, epochs=1,
                           echo=lambda text: None)
    return out, rows


def test_rooms_are_seeded_and_not_the_held_out_ones():
    from hydrone_sim.heldout import heldout_world

    a, b = imitation.rooms(0, 2), imitation.rooms(0, 2)
    assert [r.name for r in a] == ["train00", "train01"]
    assert repr(a[1].obstacles) == repr(b[1].obstacles)  # the same seed, the same rooms
    assert repr(imitation.rooms(1, 1)[0].obstacles) != repr(a[0].obstacles)
    assert repr(heldout_world(0).obstacles) != repr(a[0].obstacles)


def test_a_run_writes_its_iterations(small_run):
    out, rows = small_run
    assert [p.name for p in sorted((out / "checkpoints").glob("*.pt"))] == ["ckpt_0.pt",
                                                                           "ckpt_1.pt"]
    on_disk = _rows(out)
    assert [r["iteration"] for r in on_disk] == ["0", "1"]
    assert on_disk[0]["flown_by"] == "expert" and on_disk[1]["flown_by"] == "student"
    assert on_disk[0]["episodes"] == "4" and on_disk[0]["success_rate"] == "100.0"
    assert int(on_disk[1]["frames"]) > int(on_disk[0]["frames"]) > 100  # the aggregate grows
    with np.load(out / "frames.npz") as data:
        assert data["observations"].shape == (int(on_disk[1]["frames"]), 26)
        assert data["labels"].shape == (int(on_disk[1]["frames"]), 3)
        assert np.abs(data["labels"]).max() <= 1.0
    assert json.loads((out / "config.json").read_text())["rooms"] == 2
    assert rows[-1]["frames"] == int(on_disk[1]["frames"])


def test_its_checkpoints_are_learner_checkpoints(small_run):
    from pdsac_learner.evaluation.policies import CheckpointPolicy

    out, _ = small_run
    policy = CheckpointPolicy(out / "checkpoints" / "ckpt_1.pt", 26, 3)
    assert policy.extra["method"] == "dagger" and policy.extra["iteration"] == 1
    assert policy.config["method"] == "pdsac-p" and policy.updates > 0
    action = policy(np.zeros(26, dtype=np.float32))
    assert action.shape == (3,) and np.all(np.abs(action) <= 1.0)


def test_a_rerun_continues_after_the_last_iteration(small_run, tmp_path):
    import shutil

    out = tmp_path / "again"
    shutil.copytree(small_run[0], out)
    before = _rows(out)
    lines = []
    imitation.train(out, seed=0, n_rooms=2, episodes=2, iterations=3, epochs=1,
                    echo=lines.append)
    after = _rows(out)
    assert len(lines) == 1 and lines[0].startswith("iteration 2 (student)")
    assert after[:2] == before and after[2]["iteration"] == "2"
    assert int(after[2]["frames"]) > int(before[1]["frames"])
    with pytest.raises(imitation.ImitationError, match="other arguments"):
        imitation.train(out, seed=1, n_rooms=2, episodes=2, iterations=3, epochs=1)
    # ... exactly as the uninterrupted run: the same flights, losses and weights.
    import torch
    from pdsac_learner.checkpoint import load_checkpoint

    whole = tmp_path / "whole"
    imitation.train(whole, seed=0, n_rooms=2, episodes=2, iterations=3, epochs=1,
                    echo=lambda text: None)
    drop = lambda rows: [{k: v for k, v in r.items() if k != "seconds"} for r in rows]  # noqa: E731
    assert drop(_rows(whole)) == drop(after)
    a, b = (load_checkpoint(d / "checkpoints" / "ckpt_2.pt")["agent"]["policy"]
            for d in (whole, out))
    assert all(torch.equal(a[k], b[k]) for k in a)


def test_fit_lowers_the_error_on_the_aggregate():
    import torch
    from pdsac_learner.policy import GaussianPolicy

    rng = np.random.default_rng(0)
    x = rng.uniform(0, 1, (2048, 26)).astype(np.float32)
    y = np.tanh(x[:, :3] * 2 - 1).astype(np.float32)
    torch.manual_seed(0)
    policy = GaussianPolicy(26, 3, [64, 64])
    g = torch.Generator().manual_seed(0)
    first = imitation_fit.fit(policy, x, y, 1, g)
    later = imitation_fit.fit(policy, x, y, 20, g)
    assert later < 0.2 * first


def test_l1_fits_the_labels_median_mse_their_mean():
    """--loss l1: where 70 % of the same-looking frames turn left and 30 % right, the student
    turns left (the median); the squared error's student turns at 0.7 - 0.3 = 0.4 (the mean)."""
    import torch
    from pdsac_learner.policy import GaussianPolicy

    x = np.zeros((1000, 26), dtype=np.float32)
    y = np.zeros((1000, 3), dtype=np.float32)
    y[:700, 1], y[700:, 1] = 1.0, -1.0
    turns = {}
    for loss in ("mse", "l1"):
        torch.manual_seed(0)
        policy = GaussianPolicy(26, 3, [32, 32])
        imitation_fit.fit(policy, x, y, 300, torch.Generator().manual_seed(0), loss)
        with torch.no_grad():
            turns[loss] = float(policy.deterministic(torch.as_tensor(x[:1]))[0, 1])
    assert abs(turns["mse"] - 0.4) < 0.08, turns
    assert turns["l1"] > 0.8, turns


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "pdsac_learner.imitation", *args],
                          capture_output=True, text=True, timeout=300)


def test_bad_input_is_one_line(tmp_path):
    for args, text in ((["--out", str(tmp_path / "a"), "--rooms", "0"], "--rooms must be >= 1"),
                       (["--out", str(tmp_path / "b"), "--sim-param", "nope:=1"],
                        "unknown simulator/task setting 'nope'"),
                       (["--out", str(tmp_path / "c"), "--method", "ppo"], "unknown method")):
        done = _cli(*args)
        assert done.returncode == 2, done.stderr
        assert done.stderr.startswith("imitation: ") and text in done.stderr
        assert len(done.stderr.strip().splitlines()) == 1
    (tmp_path / "d" / "checkpoints").mkdir(parents=True)
    done = _cli("--out", str(tmp_path / "d"))
    assert done.returncode == 2 and "not an imitation folder" in done.stderr


def test_the_suite_names_an_imitation_checkpoint_dagger(small_run, tmp_path, monkeypatch):
    from pdsac_learner.evaluation import generalization as gen

    monkeypatch.setattr(gen, "SUITE_WORLDS", ("env1",))
    monkeypatch.setattr(gen, "PROTOCOLS", ("paper",))
    ckpt = small_run[0] / "checkpoints" / "ckpt_1.pt"
    assert gen.main(["--checkpoint", str(ckpt), "--out", str(tmp_path), "--rooms", "0",
                     "--trials-per-target", "1"]) == 0
    doc = json.loads((tmp_path / "generalization.json").read_text())
    assert doc["method"] == "dagger" and [e["world"] for e in doc["results"]] == ["env1"]
    assert doc["results"][0]["trials"] == 4


def test_a_fixed_world_gets_all_the_flights(tmp_path):
    assert [w.name for w in imitation.rooms(0, 3, "env2")] == ["env2"]
    rows = imitation.train(tmp_path / "env2", seed=0, n_rooms=3, episodes=1, iterations=1,
                           epochs=1, echo=lambda text: None, world="env2")
    assert rows[0]["episodes"] == 3 and rows[0]["success_rate"] == 100.0
    with pytest.raises(imitation.ImitationError, match="nowhere"):
        imitation.rooms(0, 1, "nowhere")


def test_its_sensors_and_teacher_are_the_run_settings(tmp_path):
    from pdsac_learner.evaluation.loop import training_settings

    out = tmp_path / "altitude"
    imitation.train(out, seed=0, n_rooms=1, episodes=1, iterations=1, epochs=1,
                    sim_params={"observe_altitude": True}, echo=lambda text: None,
                    expert_reverse=False, expert_turn_scale=0.3)
    with np.load(out / "frames.npz") as data:
        assert data["observations"].shape[1] == 27  # the altitude joined the input
        assert data["labels"][:, 0].min() >= 0.0  # a forward-only teacher
    # evaluation (and export, the navigator) read the run's sim_params.yaml, as train.sh's
    settings = training_settings(out / "checkpoints" / "ckpt_0.pt", echo=lambda text: None)
    assert settings["observe_altitude"] is True
    config = json.loads((out / "config.json").read_text())
    assert config["expert_reverse"] is False and config["expert_turn_scale"] == 0.3
    with pytest.raises(imitation.ImitationError, match="other arguments"):
        imitation.train(out, seed=0, n_rooms=1, episodes=1, iterations=2, epochs=1,
                        sim_params={"observe_altitude": True}, echo=lambda text: None)
    with pytest.raises(imitation.ImitationError, match="turn_scale must be >= 0"):
        imitation.train(tmp_path / "bad", expert_turn_scale=-0.1)


def test_capacity_scores_fresh_students_on_held_out_blocks(tmp_path):
    """imitation_capacity: labels that are a function of the observation are fit far better by the
    bigger student, scored on the tenth blocks it never saw; too few frames are one line."""
    rng = np.random.default_rng(0)
    x = rng.standard_normal((10 * imitation_capacity.BLOCK, 5)).astype(np.float32)
    y = np.tanh(np.stack([x[:, 0], 2 * x[:, 1] * x[:, 2], -x[:, 3]], 1)).astype(np.float32)
    imitation._write_npz(tmp_path / "frames.npz", observations=x, labels=y)
    rows = imitation_capacity.capacity(tmp_path, [(1,), (64, 64)], epochs=20, echo=lambda t: None)
    assert [r["hidden"] for r in rows] == ["1", "64x64"]
    block = imitation_capacity.BLOCK
    assert all(r["heldout_frames"] == block and r["fit_frames"] == 9 * block
               for r in rows)
    assert rows[1]["heldout_loss"] < 0.5 * rows[0]["heldout_loss"]
    total = sum(rows[1][f"heldout_mse_{i}"] for i in range(3))
    assert abs(total - rows[1]["heldout_loss"]) < 1e-3
    with (tmp_path / "capacity.csv").open() as f:
        assert [r["hidden"] for r in csv.DictReader(f)] == ["1", "64x64"]
    imitation._write_npz(tmp_path / "few" / "frames.npz", observations=x[:50], labels=y[:50])
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.imitation_capacity", "--out",
                           str(tmp_path / "few"), "8,8"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "has 50 frames: too few to hold out a block" in proc.stderr


def test_mirror_fits_every_frame_and_its_mirror_image(tmp_path):
    """--mirror: each frame's mirror image (scan reversed, yaw error and turn negated) joins the
    fit, so the student fits twice the frames; the setting is part of the run's config."""
    from hydrone_sim.config import load_sim_params
    from hydrone_sim.task import NavTask
    from pdsac_learner.checkpoint import load_checkpoint

    task = NavTask(None, *reversed(load_sim_params()))
    rng = np.random.default_rng(0)
    x = rng.random((3, task.obs_dim)).astype(np.float32)
    y = rng.uniform(-1, 1, (3, 3)).astype(np.float32)
    mx, my = imitation_fit.mirrored(x, y, task.mirror())
    b = task.n_beams
    np.testing.assert_array_equal(mx[:3], x)
    np.testing.assert_array_equal(mx[3:, :b], x[:, :b][:, ::-1])
    np.testing.assert_array_equal(mx[3:, task.n_ranges + 1], -x[:, task.n_ranges + 1])
    np.testing.assert_array_equal(my[3:], y * [1, -1, 1])
    out = tmp_path / "m"
    imitation.train(out, n_rooms=1, episodes=1, iterations=1, epochs=1, mirror=True,
                    echo=lambda text: None)
    frames = int(_rows(out)[0]["frames"])
    ckpt = load_checkpoint(out / "checkpoints" / "ckpt_0.pt")
    assert ckpt["agent"]["updates"] == -(-2 * frames // imitation_fit.BATCH)
    assert json.loads((out / "config.json").read_text())["mirror"] is True


def test_a_recurrent_student_remembers_what_a_reactive_one_cannot():
    """fit_sequences runs each flight from its start: labels that turn the way a cue shown only
    in a flight's first frame said are fit by the GRU student (its memory) and not by the
    method's reactive policy, which sees the same zeros after the first frame either way."""
    import torch
    from pdsac_learner.policy import GaussianPolicy, RecurrentPolicy

    rng = np.random.default_rng(0)
    flights, steps = 32, 12  # small: about 8 s here (a loaded CI machine may take 10 x)
    cue = rng.choice([-1.0, 1.0], flights).astype(np.float32)
    x = np.zeros((flights * steps, 26), dtype=np.float32)
    x[::steps, 0] = cue  # the first frame of each flight
    y = np.zeros((flights * steps, 3), dtype=np.float32)
    y[:, 1] = np.repeat(cue, steps) * 0.9
    lengths = np.full(flights, steps, dtype=np.int64)
    torch.manual_seed(0)
    gru = RecurrentPolicy(26, 3, hidden=16, encoder=16)
    loss = imitation_fit.fit_sequences(gru, x, y, lengths, 100, torch.Generator().manual_seed(0))
    mlp = GaussianPolicy(26, 3, [32, 32])
    reactive = imitation_fit.fit(mlp, x, y, 100, torch.Generator().manual_seed(0))
    assert loss < 0.05 and reactive > 0.6, (loss, reactive)  # 0.81 * 11/12: the frames after
    gru.reset()  # flown step by step, as the suite flies it: the last step turns the cue's way
    turns = [gru.act(x[i])[1] for i in range(steps)]
    assert np.sign(turns[-1]) == cue[0] and abs(turns[-1]) > 0.7, turns


def test_a_gru_run_keeps_its_flights_and_scores_with_its_memory(tmp_path):
    """--student gru: frames.npz keeps each flight's length; the checkpoints hold a
    RecurrentPolicy that the suite's CheckpointPolicy flies with a memory, reset between
    episodes (run_trial); a rerun continues it exactly; export writes its memory."""
    import torch
    from pdsac_learner.checkpoint import load_checkpoint
    from pdsac_learner.evaluation.policies import CheckpointPolicy
    from pdsac_learner.export import build_metadata

    out = tmp_path / "gru"
    imitation.train(out, seed=0, n_rooms=2, episodes=1, iterations=2, epochs=1, mirror=True,
                    student="gru", echo=lambda text: None)
    rows = _rows(out)
    with np.load(out / "frames.npz") as data:
        lengths = data["lengths"]
        assert len(lengths) == 4 and lengths.sum() == int(rows[1]["frames"])
        assert len(data["observations"]) == int(rows[1]["frames"])
    ckpt = load_checkpoint(out / "checkpoints" / "ckpt_1.pt")
    assert ckpt["architecture"]["policy"]["type"] == "RecurrentPolicy"
    assert ckpt["agent"]["updates"] == -(-2 * 2 // imitation_fit.SEQUENCES) + -(-2 * 4 //
                                                                           imitation_fit.SEQUENCES)
    policy = CheckpointPolicy(out / "checkpoints" / "ckpt_1.pt", 26, 3)
    obs = np.full(26, 0.5, dtype=np.float32)
    first, second = policy(obs), policy(obs)
    assert policy.recurrent and not np.allclose(first, second)  # it remembers the first call
    policy.reset()
    np.testing.assert_array_equal(policy(obs), first)
    meta, _ = build_metadata(out / "checkpoints" / "ckpt_1.pt")  # export keeps its memory
    assert (meta["version"], meta["memory"]["shape"]) == (2, [1, 128])
    # the same suite entry twice: identical (each episode starts from a reset memory)
    from pdsac_learner.evaluation.backends import InProcessSim
    from pdsac_learner.evaluation.loop import run_trial
    from pdsac_learner.evaluation.navigation import navigation_task
    from pdsac_learner.evaluation.trials import Trial

    world = imitation.rooms(0, 1)[0]
    task = navigation_task(world, {"shaping": 0.0})
    sim = InProcessSim(world, task.sim_config)
    try:
        trial = Trial(0, 0, (4.0, 0.0, 2.0), 7, (0.0, 0.0, 2.0), 0.0)
        a, b = (run_trial(sim, task, policy, trial)[1].actions for _ in range(2))
    finally:
        sim.close()
    np.testing.assert_array_equal(a, b)
    # resumed after iteration 1: the same as a run of three iterations at once
    again = tmp_path / "again"
    import shutil

    shutil.copytree(out, again)
    imitation.train(again, seed=0, n_rooms=2, episodes=1, iterations=3, epochs=1, mirror=True,
                    student="gru", echo=lambda text: None)
    whole = tmp_path / "whole"
    imitation.train(whole, seed=0, n_rooms=2, episodes=1, iterations=3, epochs=1, mirror=True,
                    student="gru", echo=lambda text: None)
    a, b = (load_checkpoint(d / "checkpoints" / "ckpt_2.pt")["agent"]["policy"]
            for d in (whole, again))
    assert all(torch.equal(a[k], b[k]) for k in a)
    with pytest.raises(imitation.ImitationError, match="other arguments"):
        imitation.train(again, seed=0, n_rooms=2, episodes=1, iterations=3, epochs=1,
                        mirror=True, echo=lambda text: None)  # the mlp student: another run


def test_monitor_flies_the_student_through_the_collision_monitor(tmp_path):
    """--monitor: the untrained student's flights that end at a wall without it go on (as
    timeouts) with it; the run's config says so, and a run made without it is not continued."""
    runs = {m: imitation.train(tmp_path / f"m{m}", seed=0, n_rooms=2, episodes=4, iterations=2,
                               epochs=1, echo=lambda text: None, monitor=m)
            for m in (None, 0.05)}
    bare, monitored = runs[None][1], runs[0.05][1]
    assert bare["collisions"] == 8  # every flight of the untrained student
    assert monitored["collisions"] < bare["collisions"] and monitored["timeouts"] > 0
    same = lambda row: {k: v for k, v in row.items() if k != "seconds"}  # noqa: E731
    assert same(runs[None][0]) == same(runs[0.05][0])  # the expert's iteration 0: unmonitored
    assert json.loads((tmp_path / "m0.05" / "config.json").read_text())["monitor"] == 0.05
    with pytest.raises(imitation.ImitationError, match="other arguments"):
        imitation.train(tmp_path / "mNone", seed=0, n_rooms=2, episodes=4, iterations=3,
                        epochs=1, echo=lambda text: None, monitor=0.05)
    with pytest.raises(imitation.ImitationError, match="margin must be >= 0"):
        imitation.train(tmp_path / "bad", monitor=-1.0)
