"""The replay benchmark measures real rounds and its cpprb comparison does the same work."""

import json

import numpy as np
from pdsac_learner.benchmarks.replay import compare, main, make_filled, replay_throughput


def test_replay_throughput_reports_measured_rounds():
    result = replay_throughput("per", 4096, batch=64, seconds=0.2)
    assert result["kind"] == "per" and result["stored"] == 4096 and result["batch"] == 64
    assert result["rounds"] >= 20 and result["rounds_per_s"] > 0
    per_round_us = 1e6 / result["rounds_per_s"]
    assert abs(result["sample_us"] + result["update_us"] - per_round_us) < 0.01 * per_round_us


def test_compare_interleaves_every_kind():
    results = compare(["uniform", "per", "cpprb"], 2048, 64, 0.3, slices=3)
    assert [r["kind"] for r in results] == ["uniform", "per", "cpprb"]
    assert all(r["rounds"] >= 15 for r in results)


def test_cpprb_comparison_drops_stale_updates_like_the_memory():
    replay = make_filled("cpprb", 256)
    batch = replay.sample(64)
    replay.add(*[np.zeros((256,) + shape, np.float32) for shape in ((26,), (3,), (), (26,))],
               np.ones(256, np.uint8), np.zeros(256, np.uint8))
    assert replay.update_priorities(batch["indexes"], np.ones(64)) == 0


def test_main_prints_json_and_rejects_bad_sizes(capsys):
    assert main(["--stored", "1024", "--seconds", "0.1", "--batch", "32"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert {r["kind"] for r in report["replay"]} == {"uniform", "per", "cpprb"}
    assert report["per_over_cpprb_speed"]["1024"] > 0
    assert main(["--stored", "16", "--batch", "32"]) == 2
    assert "need --stored >= --batch" in capsys.readouterr().err
