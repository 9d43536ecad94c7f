"""Helpers shared by the tests/test_graph_*.py files, and the tests of those helpers."""

from __future__ import annotations

import csv
import os
import signal
from pathlib import Path

from pdsac_learner.rogue import peer  # noqa: F401  (the tests import it from here)
from pdsac_learner.run_dir import run_processes  # noqa: F401  (the tests import it from here)

REPO = Path(__file__).resolve().parent.parent
TRAIN_SH = REPO / "scripts" / "train.sh"
INSTALL = REPO / "ros2_ws" / "install"

# Small and fast: tiny networks, a small replay warm-up, frequent weights and checkpoints.
FAST_PARAMS = ("actor_hidden:=[32,32]", "critic_hidden:=[32,32]", "min_replay:=300",
               "replay_ratio:=1.0", "weights_every:=25", "checkpoint_every:=50",
               "log_every:=1.0", "batch_size:=64")


def executable(package: str, name: str) -> str:
    return str(INSTALL / package / "lib" / package / name)


def short_episode_config(folder: Path, max_steps: int = 60) -> Path:
    """A copy of the installed sim.yaml with short episodes (tests see many of them)."""
    from hydrone_sim.config import default_params_path

    text = default_params_path().read_text()
    lines = [f"    max_steps: {max_steps}" if line.strip().startswith("max_steps:") else line
             for line in text.splitlines()]
    path = folder / "sim_short.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def train_args(out: Path, domain: int, actors: int, updates: int, *extra: str) -> list[str]:
    out.parent.mkdir(parents=True, exist_ok=True)
    # 60-step episodes through --sim-param: train.sh hands the one file to sims, actors and
    # the learner (OUT/sim_params.yaml).
    args = ["bash", str(TRAIN_SH), "--actors", str(actors), "--updates", str(updates),
            "--out", str(out), "--learner-domain", str(domain),
            "--sim-domain-base", str(domain + 1), "--no-final-eval",
            "--sim-param", "max_steps:=60"]
    for param in FAST_PARAMS:
        args += ["--param", param]
    for param in ("step_timeout:=2.0", "max_backoff:=1.0", "log_every:=2.0"):
        args += ["--actor-param", param]
    return args + list(extra)


def read_csv(path: Path) -> list[dict]:
    """Rows of a CSV that may be appended to right now (a partial last line is skipped)."""
    if not path.exists():
        return []
    lines = path.read_text().splitlines()
    if not lines:
        return []
    header = lines[0].split(",")
    rows = list(csv.DictReader(lines[1:], fieldnames=header))
    return [r for r in rows if None not in r.values() and r[header[0]] != header[0]]


def metrics(out: Path) -> list[dict]:
    return read_csv(out / "metrics.csv")


def last_metric(out: Path, key: str, default: float = -1.0) -> float:
    rows = metrics(out)
    return float(rows[-1][key]) if rows else default


def pid_of(out: Path, name: str) -> int | None:
    try:
        return int((out / "logs" / f"{name}.pid").read_text())
    except (OSError, ValueError):
        return None


def alive(pid: int | None) -> bool:
    if pid is None:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie still answers kill(0): look at its state.
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def supervisors(out: Path) -> list[int]:
    """pids of train.sh processes started with --out `out` (their environ predates the
    marker, so run_processes cannot see them)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            argv = (entry / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if any(a.endswith(b"train.sh") for a in argv) and str(out).encode() in argv:
            found.append(int(entry.name))
    return found


def kill_run(out: Path) -> None:
    """SIGKILLs whatever is left of a run (test cleanup after a failure): train.sh first, so it
    cannot restart what is killed next, then every process of the run."""
    for pid in supervisors(out) + run_processes(out):
        try:
            os.killpg(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def starts(out: Path, name: str) -> int:
    """How many times train.sh started the process `name`."""
    log = out / "logs" / f"{name}.log"
    if not log.exists():
        return 0
    return sum(1 for line in log.read_text(errors="replace").splitlines()
               if line.startswith("=== ") and " start: " in line)


def test_read_csv_skips_a_partial_last_line(tmp_path):
    path = tmp_path / "m.csv"
    path.write_text("a,b\n1,2\n3,4\n5")  # a writer killed mid-row
    assert read_csv(path) == [{"a": "1", "b": "2"}, {"a": "3", "b": "4"}]
    assert read_csv(tmp_path / "missing.csv") == []


def test_run_processes_finds_marked_children(tmp_path, wait_for):
    import subprocess

    env = dict(os.environ, HYDRONE_RUN_DIR=str(tmp_path))
    child = subprocess.Popen(["sleep", "30"], env=env)
    try:
        wait_for(lambda: child.pid in run_processes(tmp_path), 5, "the marked child")
    finally:
        child.kill()
        child.wait()
    assert child.pid not in run_processes(tmp_path)
