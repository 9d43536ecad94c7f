"""The learner's account of the experience it received (ROS-free): per (actor_id, actor_session)
the authentic batches accepted and rejected and the runs of consecutive sequences seen, so that
a gap (a lost batch) can be told from a refused one; written to run_dir/ingest/<nonce>.json,
one file per learner process, which pdsac_learner.chaos merges over learner restarts.

    log = IngestLog(run_dir / "ingest", nonce, signed)
    entry = log.seen(actor_id, session, sequence)    # an authentic batch (any thread)
    log.count(entry, accepted=True)                  # or False: refused by the validator
    log.write(rejected, reject_kinds, rejected_episodes)   # atomically; maybe_write: every 2 s

File: {"nonce": hex, "signed": bool, "rejected_batches": n, "reject_kinds": {kind: n},
"rejected_episodes": n, "sessions": [{"actor_id", "session" (hex), "accepted", "rejected",
"runs": [[first, last], ...]}]}. At most max_sessions sessions (oldest forgotten: a graph
without a key takes any session id) and max_runs runs each (oldest forgotten) are kept.
"""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path

from pdsac_learner.atomic import write_text_atomic


class IngestLog:
    def __init__(self, folder: Path, nonce: int, signed: bool, max_sessions: int = 4096,
                 max_runs: int = 256) -> None:
        self.path = Path(folder) / f"{nonce:016x}.json"
        self.nonce, self.signed = nonce, signed
        self.max_sessions, self.max_runs = max_sessions, max_runs
        self._sessions: dict[tuple[int, int], dict] = {}
        self._lock = threading.Lock()
        self._written = 0.0

    def seen(self, actor_id: int, session: int, sequence: int) -> dict:
        key, sequence = (int(actor_id), int(session)), int(sequence)
        with self._lock:
            entry = self._sessions.get(key)
            if entry is None:
                if len(self._sessions) >= self.max_sessions:
                    self._sessions.pop(next(iter(self._sessions)))
                entry = self._sessions[key] = {"accepted": 0, "rejected": 0, "runs": []}
            runs = entry["runs"]
            if runs and runs[-1][1] + 1 == sequence:
                runs[-1][1] = sequence
            else:
                runs.append([sequence, sequence])
                del runs[:-self.max_runs]
        return entry

    def count(self, entry: dict, accepted: bool) -> None:
        with self._lock:
            entry["accepted" if accepted else "rejected"] += 1

    def snapshot(self, rejected: int, reject_kinds: dict, rejected_episodes: int) -> dict:
        with self._lock:
            sessions = [{"actor_id": a, "session": f"{s:016x}", "accepted": v["accepted"],
                         "rejected": v["rejected"], "runs": [list(r) for r in v["runs"]]}
                        for (a, s), v in self._sessions.items()]
        return {"nonce": f"{self.nonce:016x}", "signed": self.signed,
                "rejected_batches": rejected, "reject_kinds": dict(reject_kinds),
                "rejected_episodes": rejected_episodes, "sessions": sessions}

    def write(self, rejected: int, reject_kinds: dict, rejected_episodes: int) -> None:
        self._written = time.monotonic()
        data = self.snapshot(rejected, reject_kinds, rejected_episodes)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(self.path, json.dumps(data, indent=1) + "\n")

    def due(self, every: float = 2.0) -> bool:
        return time.monotonic() - self._written >= every
