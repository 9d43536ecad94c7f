"""Atomic file writes for every output of the project (checkpoints, CSV/JSON results, figures).

The data goes to a temporary file in the target's own folder, is flushed to disk, and
os.replace moves it into place: a reader never sees a half-written file, and a crash leaves the
previous version. Files get mode 0644 (mkstemp's 0600 would hide results from other users).
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import BinaryIO


def write_atomic(path: str | Path, write: Callable[[BinaryIO], object]) -> Path:
    """Calls write(binary_file) on a temp file next to path, then renames it to path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o644)
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Writes text (UTF-8) to path atomically."""
    return write_atomic(path, lambda f: f.write(text.encode()))


def write_csv_atomic(path: str | Path, fields: Iterable[str], rows: Iterable[Mapping],
                     ignore_extra: bool = False) -> Path:
    """rows under a header of fields (csv.DictWriter's dialect), written atomically; a row's
    keys outside fields are an error, or left out with ignore_extra."""
    import csv
    import io

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(fields),
                            extrasaction="ignore" if ignore_extra else "raise")
    writer.writeheader()
    writer.writerows(rows)
    return write_text_atomic(path, buf.getvalue())
