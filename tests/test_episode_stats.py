"""episode_stats: outcome rates of a run's episodes.csv, overall and by corner goals."""

from __future__ import annotations

import csv

import pytest
from pdsac_learner.evaluation.episode_stats import main

FIELDS = ("wall_time,learner_updates,actor_id,role,policy_version,episode,episode_return,steps,"
          "outcome,success,final_distance,duration,goal_x,goal_y,goal_z").split(",")


def write_run(tmp_path, rows):
    run = tmp_path / "run"
    run.mkdir()
    with (run / "episodes.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, FIELDS)
        w.writeheader()
        for i, (role, outcome, gx, gy) in enumerate(rows):
            w.writerow(dict.fromkeys(FIELDS, 0) | {
                "wall_time": i, "role": role, "outcome": outcome, "success": int(outcome == 1),
                "goal_x": gx, "goal_y": gy, "goal_z": 2.5})
    return run


def table(out: str) -> dict[str, list[float]]:
    lines = out.strip().splitlines()[1:]
    return {line[:52].strip(): [float(v) for v in line[52:].split()] for line in lines}


def test_rates_overall_and_by_corner(tmp_path, capsys):
    # first half: 8 explorer episodes that the corner split ignores
    rows = [("explore", 2, 3.0, 3.0)] * 8
    # second half: corner goals 1 arrived of 4, open goals 3 arrived of 4 (1 timeout)
    rows += [("explore", 1, 3.0, -3.0), ("explore", 2, -3.0, 3.0), ("explore", 3, -3.0, -3.0),
             ("explore", 3, 3.5, 3.5)]
    rows += [("explore", 1, 0.0, 3.0)] * 3 + [("explore", 3, 1.0, 0.0)]
    rows += [("evaluate", 1, 3.75, 3.75), ("evaluate", 3, 3.75, -3.75)]
    run = write_run(tmp_path, rows)
    assert main([str(run), "--last", "8", "--corner", "2.6"]) == 0
    t = table(capsys.readouterr().out)
    assert t["explorers"] == [8, 50.0, 12.5, 37.5, 0.0]  # the last 8 explorer episodes
    assert t["evaluator"] == [1, 0.0, 0.0, 100.0, 0.0]  # the last 8 // 10 -> 1
    assert t["explorers, 2nd half, goal in a corner (> 2.6 m)"] == [4, 25.0, 25.0, 50.0, 0.0]
    assert t["explorers, 2nd half, other goals"] == [4, 75.0, 0.0, 25.0, 0.0]


def test_a_half_written_last_row_of_a_live_run_is_left_out(tmp_path, capsys):
    run = write_run(tmp_path, [("explore", 1, 0.0, 3.0), ("explore", 2, 1.0, 0.0)])
    with (run / "episodes.csv").open("a") as f:
        f.write("2,0,1,explore,0,0,0,0,3")  # the learner is writing it
    assert main([str(run)]) == 0
    assert table(capsys.readouterr().out)["explorers"] == [2, 50.0, 50.0, 0.0, 0.0]


@pytest.mark.parametrize("args, message", [
    (["missing-run"], "cannot read missing-run/episodes.csv"),
    (["RUN", "--last", "0"], "--last must be >= 1"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "RUN").mkdir()
    (tmp_path / "RUN" / "episodes.csv").write_text("role,outcome\nexplore,1\n")
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("episode_stats: error: ") and message in err[0]


def test_a_file_that_is_not_an_episodes_csv(tmp_path, capsys):
    (tmp_path / "episodes.csv").write_text("role,outcome\nexplore,1\n")
    assert main([str(tmp_path)]) == 2
    assert "is not an episodes.csv of a run" in capsys.readouterr().err
