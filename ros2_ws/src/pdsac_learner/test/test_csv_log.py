"""The learner's CSV logs: written row by row, read back while a run appends or after a kill."""

from pdsac_learner.csv_log import CsvLog, read_rows
from pdsac_learner.evaluation.paper import steps_per_update
from pdsac_learner.evaluation.sweep import _metrics_times

FIELDS = ("wall_time", "updates", "env_steps")


def _log(path, rows):
    log = CsvLog(path, FIELDS)
    for row in rows:
        log.write(row)
    log.close()


def test_rows_written_are_read_back_and_a_reopened_log_keeps_one_header(tmp_path):
    path = tmp_path / "metrics.csv"
    _log(path, [{"wall_time": 10.5, "updates": 100, "env_steps": 400}])
    _log(path, [{"wall_time": 20.0, "updates": 200, "env_steps": 900, "extra": 1}])
    assert path.read_text().count("wall_time") == 1
    assert read_rows(path) == [{"wall_time": "10.5", "updates": "100", "env_steps": "400"},
                               {"wall_time": "20.0", "updates": "200", "env_steps": "900"}]


def test_a_row_cut_short_or_too_long_is_left_out(tmp_path):
    path = tmp_path / "metrics.csv"
    _log(path, [{"wall_time": 10.0, "updates": 100, "env_steps": 400}])
    with path.open("a") as f:
        f.write("11.0,150,500,7\n12.0,17")  # a stray field, then a kill mid-row
    assert [r["updates"] for r in read_rows(path)] == ["100"]
    assert _metrics_times(tmp_path) == [(100, 10.0)]


def test_a_resumed_log_ends_the_row_a_kill_cut_short(tmp_path):
    path = tmp_path / "metrics.csv"
    _log(path, [{"wall_time": 10.0, "updates": 100, "env_steps": 400}])
    with path.open("a") as f:
        f.write("12.0,17")  # killed mid-row
    _log(path, [{"wall_time": 30.0, "updates": 300, "env_steps": 1200}])
    assert [r["updates"] for r in read_rows(path)] == ["100", "300"]
    assert _metrics_times(tmp_path) == [(100, 10.0), (300, 30.0)]


def test_numeric_columns_must_be_present_and_numbers(tmp_path):
    path = tmp_path / "metrics.csv"
    path.write_text("episode,env_steps,updates,wall_s\n1,50,0,1.0\n2,120,,2.0\n3,300,60,3.0\n")
    assert [r["episode"] for r in read_rows(path, ("updates",))] == ["1", "3"]
    assert read_rows(path, ("wall_time",)) == []  # train_local's layout has no wall_time
    assert _metrics_times(tmp_path) == []
    assert steps_per_update(tmp_path) == 5.0  # the last row with updates > 0: 300 / 60


def test_a_missing_log_reads_as_empty(tmp_path):
    assert read_rows(tmp_path / "metrics.csv") == []
    assert _metrics_times(tmp_path) == []
    assert steps_per_update(tmp_path) is None
