"""A results folder's statistics.json reused while what it was made from is unchanged, so that
`make results` recomputes only the folders whose inputs changed (a campaign of 40 runs takes
minutes of bootstraps; the numbers are deterministic: stats fixes the bootstrap's seed).

    inputs_digest(root, reps) -> str: sha256 over the bootstrap resamples, every file under
        root except the report's own outputs (OUTPUTS and the figures folder), the source and
        data files of the two packages the statistics read (pdsac_learner; hydrone_sim, whose
        worlds the passage widths are measured in) and the versions of the numeric libraries.

        A change to any of them (a committed run, a code change, a new rliable) changes it.
    build_cached(root, reps, force) -> (doc, cached): report.build's doc with "inputs" (the
        digest), or root/statistics.json's when its "inputs" is today's digest (cached True).
    cached_figures(doc, root, reps, cached) -> [Path]: report.write_figures, or the figures
        doc["figures"] names when doc came from the cache and they are all still there.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
from pathlib import Path

OUTPUTS = ("statistics.json", "report.md")  # written by the report, at the folder's top
FIGURES = "figures"  # the report's figures folder, at the folder's top
LIBRARIES = ("rliable", "numpy", "scipy", "matplotlib")


def _package_dirs() -> list[Path]:
    import hydrone_sim

    import pdsac_learner

    return [Path(pdsac_learner.__file__).parent, Path(hydrone_sim.__file__).parent]


def _files(top: Path, skip_outputs: bool):
    for path in sorted(top.rglob("*")):
        rel = path.relative_to(top)
        if not path.is_file() or "__pycache__" in rel.parts or rel.name.endswith(".pyc"):
            continue
        if skip_outputs and (rel.parts[0] == FIGURES or (len(rel.parts) == 1
                                                         and rel.name in OUTPUTS)):
            continue
        yield rel, path


def inputs_digest(root: str | Path, reps: int) -> str:
    h = hashlib.sha256(f"reps {reps}\n".encode())
    for name in LIBRARIES:
        try:
            version = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            version = "absent"
        h.update(f"{name} {version}\n".encode())
    tops = [(Path(root), True)] + [(d, False) for d in _package_dirs()]
    for i, (top, skip) in enumerate(tops):
        for rel, path in _files(top, skip):
            h.update(f"{i} {rel.as_posix()} {hashlib.sha256(path.read_bytes()).hexdigest()}\n"
                     .encode())
    return h.hexdigest()


BUILT = ("variants", "updates", "timing", "heldout", "generalization", "inputs", "figures")


def build_cached(root: str | Path, reps: int, force: bool = False) -> tuple[dict, bool]:
    """report.build(root, reps), or root/statistics.json when it was made from the same inputs
    (inputs_digest: the folder's files, the code, the libraries, reps); True if so.
    What else a caller put in that file (a campaign's label, source) is dropped."""
    from pdsac_learner.evaluation import report  # (report imports this module)

    root = Path(root)
    key = inputs_digest(root, reps)
    if not force:
        try:
            old = json.loads((root / "statistics.json").read_text())
        except (OSError, ValueError):
            old = {}
        if isinstance(old, dict) and old.get("inputs") == key:
            return {k: v for k, v in old.items() if k in BUILT}, True  # in its order
    return {**report.build(root, reps), "inputs": key}, False


def cached_figures(doc: dict, root: Path, reps: int, cached: bool) -> list[Path]:
    """write_figures into root/figures, unless doc came from the cache with every figure it
    lists (a PNG, and the PDF beside it) still there; doc["figures"] gets the PNGs' names."""
    from pdsac_learner.evaluation import report

    listed = doc.pop("figures", None)  # put back last: statistics.json's key order is the same
    paths = [root / name for name in listed or []]  # whether drawn now or reused
    there = all(p.is_file() and p.with_suffix(".pdf").is_file() for p in paths)  # PNG + PDF
    if not (cached and listed is not None and there):
        paths = report.write_figures(doc, root / "figures", reps)
    doc["figures"] = [p.relative_to(root).as_posix() for p in paths]
    return paths
