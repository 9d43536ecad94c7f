"""The learner's CSV logs (metrics.csv, episodes.csv): written one flushed row at a time, read
by the tools while a run may still be appending to them or after it was killed mid-row."""

from __future__ import annotations

import csv
from pathlib import Path


class CsvLog:
    """Append-only CSV with a fixed header (written when the file is new), flushed per row. A
    resumed run appends to its log; a row the last run left cut short is ended first, so that
    the new rows stay whole (a row cut before its last field reads as short: read_rows leaves
    it out)."""

    def __init__(self, path: Path, fields) -> None:
        new = not path.exists() or path.stat().st_size == 0
        cut = not new and not _ends_with_newline(path)
        self._file = path.open("a", newline="")
        self._writer = csv.DictWriter(self._file, fieldnames=list(fields), extrasaction="ignore")
        if new:
            self._writer.writeheader()
        if cut:
            self._file.write("\r\n")  # csv's own line ending
        self._file.flush()

    def write(self, row: dict) -> None:
        self._writer.writerow(row)
        self._file.flush()

    def close(self) -> None:
        self._file.close()


def _ends_with_newline(path: Path) -> bool:
    with path.open("rb") as f:
        f.seek(-1, 2)
        return f.read(1) == b"\n"


def is_number(text: str) -> bool:
    """Whether float() reads the text (a CSV cell)."""
    try:
        float(text)
    except ValueError:
        return False
    return True


def read_rows(path: Path, numeric: tuple[str, ...] = (), missing_ok: bool = True) -> list[dict]:
    """The whole rows of a CSV log, in file order; [] when the file is missing and missing_ok
    (else the OSError). A row with fewer or more fields than the header (a row cut short by a
    kill, or still being written) is left out, and so is one whose `numeric` columns are absent
    or not numbers (another log's layout, e.g. train_local's metrics.csv has no wall_time)."""
    try:
        text = Path(path).read_text()
    except FileNotFoundError:
        if missing_ok:
            return []
        raise
    return [row for row in csv.DictReader(text.splitlines())
            if None not in row and None not in row.values()
            and all(is_number(row.get(key) or "") for key in numeric)]
