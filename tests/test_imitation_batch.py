"""The GRU student's batch of flights (imitation --fit-flights, imitation_fit's sequences) and
its benchmark (make bench-imitation): steps per pass, the run's record of it, the resume's
guard, the anneal's reuse of it, and the benchmark's figures and errors."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from pdsac_learner import imitation, imitation_anneal, imitation_fit
from pdsac_learner.benchmarks import imitation as bench

pytestmark = pytest.mark.usefixtures("one_torch_thread")


def test_fit_sequences_steps_once_per_group_of_that_many_flights(monkeypatch):
    import torch
    from pdsac_learner.policy import RecurrentPolicy

    made = []
    real = imitation_fit._optimiser
    monkeypatch.setattr(imitation_fit, "_optimiser",
                        lambda *args: made.append(real(*args)) or made[-1])
    rng = np.random.default_rng(0)
    lengths = rng.integers(5, 40, size=15).astype(np.int64)
    x = rng.uniform(0, 1, (int(lengths.sum()), 6)).astype(np.float32)
    y = rng.uniform(-1, 1, (len(x), 3)).astype(np.float32)
    found, padded = imitation_fit._batches(x, y, lengths, 4)
    groups = [padded(g) for g in range(len(found))]
    assert [len(g[0]) for g in groups] == [4, 4, 4, 3]
    assert int(sum(g[2].sum() for g in groups)) == lengths.sum()  # every real frame, once
    assert [g[0].shape[1] for g in groups] == sorted(lengths)[3::4] + [max(lengths)]
    for sequences, steps in ((4, 4), (imitation_fit.SEQUENCES, 2), (15, 1)):
        torch.manual_seed(0)
        imitation_fit.fit_sequences(RecurrentPolicy(6, 3, hidden=8, encoder=16), x, y, lengths,
                                    3, torch.Generator().manual_seed(0), sequences=sequences)
        assert made[-1][1].last_epoch == 3 * steps
        assert imitation_fit.fit_batches(lengths, len(x), "gru", sequences) == steps


def test_mirror_images_made_batch_by_batch_fit_exactly_as_the_copied_aggregate():
    """fit_sequences(mirror=...) pads each batch's mirror images when it uses them (no copy of
    the aggregate); the student, its loss and the batches are bit for bit those of a fit to
    mirrored(...) with the lengths twice, and sequence_loss agrees with the same."""
    import torch
    from hydrone_sim.config import load_sim_params
    from hydrone_sim.task import NavTask
    from pdsac_learner.policy import RecurrentPolicy

    sim, task_cfg = load_sim_params(overrides={"scan_grid": 5})
    task = NavTask(None, task_cfg, sim)
    mirror = task.mirror()
    rng = np.random.default_rng(1)
    lengths = rng.integers(3, 30, size=9).astype(np.int64)
    x = rng.uniform(0, 1, (int(lengths.sum()), task.obs_dim)).astype(np.float32)
    y = rng.uniform(-1, 1, (len(x), 3)).astype(np.float32)
    mx, my = imitation_fit.mirrored(x, y, mirror)
    twice = np.concatenate([lengths, lengths])
    lazy, padded_lazy = imitation_fit._batches(x, y, lengths, 4, mirror)
    copied, padded_copied = imitation_fit._batches(mx, my, twice, 4)
    assert lazy == copied and len(lazy) == 5  # 18 flights in groups of 4
    for g in range(len(lazy)):
        for a, b in zip(padded_lazy(g), padded_copied(g), strict=True):
            assert torch.equal(a, b)
    students, losses = [], []
    for args in ((x, y, lengths, mirror), (mx, my, twice, None)):
        torch.manual_seed(0)
        students.append(RecurrentPolicy(task.obs_dim, 3, hidden=8, encoder=16))
        losses.append(imitation_fit.fit_sequences(students[-1], *args[:3], 2,
                                                  torch.Generator().manual_seed(0),
                                                  sequences=4, mirror=args[3]))
    assert losses[0] == losses[1]
    for a, b in zip(students[0].parameters(), students[1].parameters(), strict=True):
        assert torch.equal(a, b)
    assert (imitation_fit.sequence_loss(students[0], x, y, lengths, mirror=mirror)
            == imitation_fit.sequence_loss(students[0], mx, my, twice))


def test_a_run_records_its_batch_resumes_only_with_it_and_the_anneal_reuses_it(tmp_path):
    from pdsac_learner.checkpoint import load_checkpoint

    out = tmp_path / "gru"
    imitation.train(out, seed=0, n_rooms=1, episodes=3, iterations=1, epochs=2, student="gru",
                    fit_flights=2, echo=lambda text: None)
    assert json.loads((out / "config.json").read_text())["fit_flights"] == 2
    ckpt = load_checkpoint(out / "checkpoints" / "ckpt_0.pt")
    assert ckpt["agent"]["updates"] == 2 * 2  # 3 flights in batches of 2: 2 steps per pass
    with pytest.raises(imitation.ImitationError, match="other arguments"):
        imitation.train(out, seed=0, n_rooms=1, episodes=3, iterations=2, epochs=2,
                        student="gru", echo=lambda text: None)  # the default batch: refused
    imitation_anneal.anneal(out, epochs=3, echo=lambda text: None)
    annealed = load_checkpoint(out / "checkpoints" / "annealed_0.pt")
    assert annealed["agent"]["updates"] == 2 * 2 + 3 * 2


def test_a_run_from_before_the_option_resumes_with_the_default_batch(tmp_path):
    out = tmp_path / "old"
    imitation.train(out, seed=0, n_rooms=1, episodes=2, iterations=1, epochs=1, student="gru",
                    echo=lambda text: None)
    config = json.loads((out / "config.json").read_text())
    del config["fit_flights"]
    (out / "config.json").write_text(json.dumps(config))
    rows = imitation.train(out, seed=0, n_rooms=1, episodes=2, iterations=2, epochs=1,
                           student="gru", echo=lambda text: None)
    assert [int(r["iteration"]) for r in rows] == [0, 1]


def _cli(module, *args):
    return subprocess.run([sys.executable, "-m", module, *args], capture_output=True, text=True,
                          timeout=120)


def test_fit_flights_bad_input_is_one_line(tmp_path):
    for args, text in ((["--fit-flights", "0", "--student", "gru"], "--fit-flights must be >= 1"),
                       (["--fit-flights", "4"], "use it with --student gru")):
        done = _cli("pdsac_learner.imitation", "--out", str(tmp_path / "x"), *args)
        assert done.returncode == 2, done.stderr
        assert done.stderr.startswith("imitation: ") and text in done.stderr
        assert len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()


def test_the_benchmark_prints_each_batch_rate_and_steps(capsys, tmp_path):
    assert bench.main(["--flights", "6", "--batches", "2", "8", "--rounds", "1",
                       "--obs-dim", "10"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["source"] == "synthetic" and result["obs_dim"] == 10
    assert 600 <= result["frames"] <= 1800 and result["flights"] == 6
    two, eight = result["batches"]["2"], result["batches"]["8"]
    assert (two["steps_per_pass"], eight["steps_per_pass"]) == (3, 1)
    assert eight["speedup_vs_8"] == 1.0 and two["frames_per_cpu_s"] > 0
    assert result["aggregate_mb"] == round(result["frames"] * 13 * 4 / 2**20, 1)
    assert result["fit_peak_extra_mb"] >= 0
    assert two["speedup_vs_8"] == pytest.approx(two["frames_per_cpu_s"]
                                                / eight["frames_per_cpu_s"], rel=1e-2)
    lengths = np.array([30, 20, 50], dtype=np.int64)
    np.savez(tmp_path / "frames.npz", observations=np.zeros((100, 7), np.float32),
             labels=np.zeros((100, 3), np.float32), lengths=lengths)
    assert bench.main(["--frames", str(tmp_path / "frames.npz"), "--flights", "2",
                       "--batches", "1", "--rounds", "1"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert (result["frames"], result["flights"], result["obs_dim"]) == (50, 2, 7)
    assert result["batches"]["1"]["speedup_vs_8"] is None  # 8 not timed: no ratio


def test_the_benchmark_bad_input_is_one_line(tmp_path):
    for args, text in ((["--batches", "0"], "must be >= 1"),
                       (["--frames", str(tmp_path / "none.npz")], "not a DAgger run's frames")):
        done = _cli("pdsac_learner.benchmarks.imitation", *args)
        assert done.returncode == 2, done.stderr
        assert done.stderr.startswith("bench-imitation: ") and text in done.stderr
        assert len(done.stderr.strip().splitlines()) == 1
