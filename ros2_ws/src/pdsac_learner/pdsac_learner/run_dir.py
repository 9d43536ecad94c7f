"""A scripts/train.sh run directory read while it runs (its logs, pid files, metrics and the
learner's ingest files), for the chaos run (pdsac_learner.chaos) and the graph tests:

    Run(out)                 pid(name), log(name), starts(name), rows(csv), newest_checkpoint(),
                             sessions(), accepted(actor), ingest_files()
    run_processes(out)       live processes of the run (train.sh exports HYDRONE_RUN_DIR)
    actor_sessions(log)      per session of an actor's log: [(wall time, batches sent)]
    actor_accounting(run, actors, outages)
                             per explorer: batches sent, accepted, rejected, lost (by cause)
    default_sim_config(checkpoint)  <run>/sim_params.yaml of a checkpoint's run, when present
    run_settings(checkpoint, sim_config=None, fields=None) -> ({field: value}, source): what
                             an evaluation repeats of the run (hydrone_sim.config.RUN_FIELDS)
    changed_settings(settings) the entries that differ from config/sim.yaml
"""

from __future__ import annotations

import csv
import json
import os
import re
from pathlib import Path

START_LINE = re.compile(r"=== \d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ start: ")


class Run:
    """The files of a train.sh run directory, read while it runs."""

    def __init__(self, out: Path) -> None:
        self.out = out

    def pid(self, name: str) -> int | None:
        try:
            return int((self.out / "logs" / f"{name}.pid").read_text())
        except (OSError, ValueError):
            return None

    def log(self, name: str) -> str:
        try:
            return (self.out / "logs" / f"{name}.log").read_text(errors="replace")
        except OSError:
            return ""

    def starts(self, name: str) -> int:
        # Anywhere in a line: a SIGKILLed process may leave its last line without a newline.
        return len(START_LINE.findall(self.log(name)))

    def rows(self, name: str) -> list[dict]:
        try:
            lines = (self.out / name).read_text().splitlines()
        except OSError:
            return []
        if not lines:
            return []
        header = lines[0].split(",")  # a partial last line (written right now) is skipped
        rows = csv.DictReader(lines[1:], fieldnames=header)
        return [r for r in rows if None not in r.values() and r[header[0]] != header[0]]

    def newest_checkpoint(self) -> int:
        found = [int(m.group(1)) for p in (self.out / "checkpoints").glob("ckpt_*.pt")
                 if (m := re.match(r"ckpt_(\d+)\.pt", p.name))]
        return max(found, default=0)

    def sessions(self) -> dict[tuple[int, str], dict]:
        """Authentic batches per (actor, session), merged over the learner's incarnations:
        accepted, rejected and the runs of sequences seen."""
        merged: dict[tuple[int, str], dict] = {}
        for data in self.ingest_files():
            for s in data["sessions"]:
                m = merged.setdefault((s["actor_id"], s["session"]),
                                      {"accepted": 0, "rejected": 0, "runs": []})
                m["accepted"] += s["accepted"]
                m["rejected"] += s["rejected"]
                m["runs"] += s["runs"]
        return merged

    def accepted(self, actor: int) -> int:
        return sum(v["accepted"] for (a, _), v in self.sessions().items() if a == actor)

    def ingest_files(self) -> list[dict]:
        docs = []
        for path in sorted((self.out / "ingest").glob("*.json")):
            try:
                docs.append(json.loads(path.read_text()))
            except (OSError, ValueError):
                pass
        return docs


def run_processes(out: Path) -> list[int]:
    """Live processes marked as part of the run (train.sh exports HYDRONE_RUN_DIR)."""
    marker, found = f"HYDRONE_RUN_DIR={out}".encode(), []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit() and int(entry.name) != os.getpid():
            try:
                if marker in (entry / "environ").read_bytes().split(b"\0"):
                    state = (entry / "stat").read_text().rsplit(")", 1)[1].split()[0]
                    if state != "Z":
                        found.append(int(entry.name))
            except OSError:
                continue
    return found


LOG_LINE = re.compile(r"^\[\w+\] \[(\d+\.\d+)\] \[actor_\d+\]: (.*)$")


def actor_sessions(log: str) -> dict[str, list[tuple[float, int]]]:
    """Per session of an actor's log (one per process): [(wall time, batches sent)]."""
    sessions: dict[str, list[tuple[float, int]]] = {}
    current = None
    for line in log.splitlines():
        if START_LINE.search(line):
            current = None
        elif (m := LOG_LINE.match(line)):
            if (s := re.search(r"session ([0-9a-f]{16})", m.group(2))):
                current = s.group(1)
                sessions[current] = [(float(m.group(1)), 0)]
            elif current and (s := re.search(r"sent (\d+) batches", m.group(2))):
                sessions[current].append((float(m.group(1)), int(s.group(1))))
    return sessions


def actor_accounting(run: Run, actors: int, outages: list[tuple[float, float]]) -> dict:
    """Per explorer: batches sent, accepted, rejected and lost; each lost one (a sequence the
    learner never saw) by cause: learner_down (sent while a killed learner was away or had not
    yet recorded it: see outages), learner_finished (flushed by an actor stopping after the
    learner's last update), actor_killed (queued when its actor was SIGKILLed: the session's
    tail) or other."""
    seen = run.sessions()
    files = list((run.out / "ingest").glob("*.json"))
    finished = max((p.stat().st_mtime for p in files), default=float("inf"))  # written at close
    report = {}
    for i in range(1, actors):
        logged = actor_sessions(run.log(f"actor{i}"))
        keys = set(logged) | {s for a, s in seen if a == i}
        totals = {"sessions": len(keys), "sent": 0, "accepted": 0, "rejected": 0, "lost": 0,
                  "lost_by_cause": {"learner_down": 0, "learner_finished": 0,
                                    "actor_killed": 0, "other": 0}}
        for key in keys:
            entry = seen.get((i, key), {"accepted": 0, "rejected": 0, "runs": []})
            times = logged.get(key, [])
            got = set()
            for first, last in entry["runs"]:
                got.update(range(first, last + 1))
            sent = max([n for _, n in times] + [max(got, default=-1) + 1])
            for sequence in sorted(set(range(sent)) - got):
                later = [t for t, n in times if n > sequence]  # logged after it was queued
                earlier = [t for t, n in times if n <= sequence]
                lo = earlier[-1] if earlier else (later[0] - 5.0 if later else 0.0)
                if lo >= finished - 1.0:
                    cause = "learner_finished"
                elif not later:
                    cause = "actor_killed"
                else:
                    down = any(lo <= end and later[0] >= begin for begin, end in outages)
                    cause = "learner_down" if down else "other"
                totals["lost_by_cause"][cause] += 1
            totals["sent"] += sent
            totals["accepted"] += entry["accepted"]
            totals["rejected"] += entry["rejected"]
            totals["lost"] += sent - len(got)
        report[f"actor{i}"] = totals
    return report


def default_sim_config(checkpoint: Path) -> Path | None:
    """<run>/sim_params.yaml for runs/<run>/checkpoints/ckpt_*.pt (or a file next to the
    checkpoint), when it exists."""
    run = checkpoint.parent.parent if checkpoint.parent.name == "checkpoints" else checkpoint.parent
    for candidate in (run / "sim_params.yaml", checkpoint.parent / "sim_params.yaml"):
        if candidate.is_file():
            return candidate
    return None


def run_settings(checkpoint: str | Path, sim_config: str | Path | None = None,
                 fields: tuple[str, ...] | None = None) -> tuple[dict, Path | None]:
    """({field: value}, source): the settings of the checkpoint's run that an evaluation repeats
    (hydrone_sim.config.RUN_FIELDS, or `fields`), from sim_config or else the run's
    sim_params.yaml (default_sim_config); ({}, None) when the run has none (it trained on
    config/sim.yaml). ValueError with one line when the file cannot be read."""
    from hydrone_sim.config import RUN_FIELDS, read_param_file

    source = Path(sim_config).expanduser() if sim_config else default_sim_config(Path(checkpoint))
    if source is None:
        return {}, None
    params = read_param_file(source)
    keep = RUN_FIELDS if fields is None else fields
    return {k: v for k, v in params.items() if k in keep}, source


def changed_settings(settings: dict) -> dict:
    """The entries of settings that differ from config/sim.yaml's defaults."""
    from hydrone_sim.config import default_params_path, read_param_file

    defaults = read_param_file(default_params_path())
    return {k: v for k, v in settings.items() if defaults.get(k) != v}
