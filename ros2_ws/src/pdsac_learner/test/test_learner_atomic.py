"""Atomic writes: a failed write leaves the previous file and no temp file behind."""

import stat

import pytest
from pdsac_learner.atomic import write_atomic, write_text_atomic


def test_write_replaces_and_is_readable_by_others(tmp_path):
    path = write_text_atomic(tmp_path / "sub" / "r.json", "one")
    assert path.read_text() == "one"
    write_text_atomic(path, "two")
    assert path.read_text() == "two"
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    assert sorted(p.name for p in path.parent.iterdir()) == ["r.json"]


def test_failed_write_keeps_the_old_file(tmp_path):
    path = write_text_atomic(tmp_path / "r.csv", "old")

    def broken(f):
        f.write(b"half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError, match="disk full"):
        write_atomic(path, broken)
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["r.csv"]
