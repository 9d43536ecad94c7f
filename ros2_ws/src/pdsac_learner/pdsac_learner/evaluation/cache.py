"""A results folder's statistics.json reused while what it was made from is unchanged, so that
`make results` recomputes only the folders whose inputs changed (a campaign of 40 runs takes
minutes of bootstraps; the numbers are deterministic: stats fixes the bootstrap's seed).

    inputs_digest(root, reps) -> str: sha256 over the bootstrap resamples, every file under
        root except the report's own outputs (OUTPUTS and the figures folder), the code the
        statistics run (statistics_modules: the modules of pdsac_learner and hydrone_sim that
        `make results`, ENTRY, imports, directly or through others, at any depth, lazily
        too), the two packages' data files (configs, worlds: the passage widths are measured
        in hydrone_sim's) and the versions of the numeric libraries.

        A change to any of them (a committed run, a change to that code, a new rliable)
        changes it; a change to code the statistics never import (the learner node, the
        actors, imitation, the replay) does not.
    statistics_modules() -> {module name: Path}: that import closure.
    load(root, key) -> dict | None: root/statistics.json's numbers when made from inputs key.
    figures_there(root, listed) -> [Path] | None: the figures a cached doc lists, if all there.
report.build_cached and report.cached_figures use them.
"""

from __future__ import annotations

import ast
import hashlib
import importlib.metadata
import json
from functools import lru_cache
from pathlib import Path

OUTPUTS = ("statistics.json", "report.md")  # written by the report, at the folder's top
FIGURES = "figures"  # the report's figures folder, at the folder's top
LIBRARIES = ("rliable", "numpy", "scipy", "matplotlib")
ENTRY = "pdsac_learner.evaluation.campaigns"  # `make results`


def _package_dirs() -> list[Path]:
    import hydrone_sim

    import pdsac_learner

    return [Path(pdsac_learner.__file__).parent, Path(hydrone_sim.__file__).parent]


def statistics_modules() -> dict[str, Path]:
    """The modules of the two packages ENTRY imports, followed through every import statement
    (function-level ones too) of every module reached. Read from the source with ast because
    modulefinder would follow torch and numpy as well and take seconds."""
    tops = {d.name: d for d in _package_dirs()}

    def source(name: str) -> Path | None:
        top, *rest = name.split(".")
        if top not in tops:
            return None
        base = tops[top].joinpath(*rest)
        for path in (base / "__init__.py", base.with_suffix(".py")):
            if path.is_file():
                return path
        return None

    found: dict[str, Path] = {}
    todo = [ENTRY]
    while todo:
        name = todo.pop()
        path = None if name in found else source(name)
        if path is None:
            continue
        found[name] = path
        parts = name.split(".")
        here = parts if path.name == "__init__.py" else parts[:-1]  # its package
        todo += [".".join(parts[:i]) for i in range(1, len(parts))]  # the parents run first
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                todo += [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                pkg = here[:len(here) - node.level + 1] if node.level else []
                module = ".".join(pkg + ([node.module] if node.module else []))
                todo += [module] + [f"{module}.{a.name}" for a in node.names]
    return dict(sorted(found.items()))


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
    h.update("".join(_line(0, rel, path) for rel, path in _files(Path(root), True)).encode())
    h.update(_packages_lines().encode())
    return h.hexdigest()


def _line(i: int, rel: Path, path: Path) -> str:
    return f"{i} {rel.as_posix()} {hashlib.sha256(path.read_bytes()).hexdigest()}\n"


@lru_cache(maxsize=1)
def _packages_lines() -> str:
    """The packages' part of every digest: the statistics' modules and the packages' data
    files. They do not change during one process (`make results` digests every campaign
    folder with it)."""
    used = set(statistics_modules().values())
    return "".join(_line(i, rel, path) for i, top in enumerate(_package_dirs(), start=1)
                   for rel, path in _files(top, False) if rel.suffix != ".py" or path in used)


BUILT = ("variants", "updates", "timing", "heldout", "generalization", "inputs", "figures")


def load(root: str | Path, key: str) -> dict | None:
    """root/statistics.json's numbers (the keys report.build and this module write, in the
    file's order) when its "inputs" is key; None when it is another or the file is unreadable.
    What else a caller put in that file (a campaign's label, source) is dropped."""
    try:
        old = json.loads((Path(root) / "statistics.json").read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(old, dict) or old.get("inputs") != key:
        return None
    return {k: v for k, v in old.items() if k in BUILT}


def figures_there(root: str | Path, listed: list[str] | None) -> list[Path] | None:
    """The figures a cached doc lists (PNG names; each with its PDF beside it) when every one
    is still there, else None (they must be drawn)."""
    if listed is None:
        return None
    paths = [Path(root) / name for name in listed]
    there = all(p.is_file() and p.with_suffix(".pdf").is_file() for p in paths)
    return paths if there else None
