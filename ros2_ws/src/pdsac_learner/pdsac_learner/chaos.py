"""Chaos run: distributed training (scripts/train.sh, signed with a fresh key) under a seeded
schedule of faults, then one JSON report on stdout (and in OUT/chaos.json).

    python -m pdsac_learner.chaos [--seed 0] [--updates 16000] [--actors 5] [--out DIR]
    python -m pdsac_learner.chaos --short      (~1.5 min: tiny networks, 1 explorer; make test)
    make chaos ARGS="..."

Faults, from one seeded stream: SIGKILL of a random sim or actor every 20-40 s of wall time
(--short: 8-14 s) while the learner is below 85 % of --updates, and of one at 15 % and one at
75 % of --updates; at fixed fractions of --updates:
floods of malformed, unsigned and forged TransitionBatch messages from a rogue node
(pdsac_learner.rogue; forged = signed with a wrong key for the run's nonce, sniffed from
/pdsac/policy) at 20 % and 50 %, SIGKILL of the learner at 30 % and 60 % (train.sh restarts it
with resume:=true from its newest checkpoint; checkpoint_every 1000 here), SIGSTOP of one sim
for 10 s (5 s with --short) at 45 %. The run goes on to --updates, then train.sh's final
evaluation and the paper's protocol on the final checkpoint (not with --short).

Report: restarts per process; each fault with its time to recover (s; null when it did not
within --recover-timeout; superseded_by instead when the same actor or its sim was hit again
before it recovered): learner = training again past its checkpoint, explorer = batches of
its new session accepted, sim = its actor's data (explorer: accepted batches, evaluator:
episodes) flowing again, evaluator = its next episode; per actor the batches sent (its log and
the learner's sequences), accepted, rejected (authentic but invalid) and lost (sent, neither
accepted nor rejected: sequence gaps and tails, e.g. batches delivered to a learner killed
before it recorded them or signed for its nonce: see rejected "stale"); the rejections by kind;
updates done; the final checkpoint's success rate; orphan processes left (must be []).
"""

from __future__ import annotations

import argparse
import json
import os
import random
import re
import signal
import sys
import time
from pathlib import Path

from hydrone_sim.ros_util import start_group, stop_group

from pdsac_learner.auth import Signer, write_key
from pdsac_learner.rogue import KINDS, batch, flood
from pdsac_learner.run_dir import Run, actor_accounting, run_processes

REPO = Path(os.environ.get("HYDRONE_ROOT") or Path(__file__).resolve().parents[4])
# --short: tiny networks, data-bound at replay_ratio 0.1 (1 explorer): on an idle machine the
# learner waits for data, so the faults still fall a few seconds apart (at the tuned 0.25 an idle
# run outpaced train.sh's restarts); on a busy one it is slower, not different.
SHORT_PARAMS = ("actor_hidden:=[32,32]", "critic_hidden:=[32,32]", "min_replay:=300",
                "replay_ratio:=0.1", "weights_every:=25", "checkpoint_every:=50", "batch_size:=64")


def schedule(seed: int, actors: int, short: bool) -> tuple[list[tuple], random.Random, str]:
    """(events, the seeded stream, paused sim): events [(progress, action, target)] fire when the
    learner's updates reach that fraction of --updates; random kills come on top, every
    U(gap) s of wall time while progress < 0.85 (drawn from the same seeded stream)."""
    rng = random.Random(seed)
    paused = f"sim{rng.randrange(actors)}"
    # Two kills of a sim or actor at fixed fractions too, so a run fast enough to outpace the
    # wall-clock kills still has them (never the paused sim).
    victims = [f"{kind}{i}" for i in range(actors) for kind in ("sim", "actor")
               if f"{kind}{i}" != paused]
    early, late = rng.sample(victims, 2)
    events = [(0.15, "kill", early), (0.2, "flood", "rogue"), (0.3, "kill", "learner"),
              (0.45, "stop", paused), (0.5, "flood", "rogue"), (0.6, "kill", "learner"),
              (0.75, "kill", late)]
    return events, rng, paused


def due_now(events: list[tuple], progress: float, rng: random.Random | None,
            victims: list[str], stopped: str | None) -> list[tuple[str, str]]:
    """The faults due at this progress: the scheduled events reached (popped from events), and
    a random kill when rng is given, of a victim neither stopped nor killed by one of those
    events in the same tick (two SIGKILLs of one process are one fault and one restart)."""
    due = []
    while events and events[0][0] <= progress:
        due.append(events.pop(0)[1:])
    if rng is not None:
        busy = {target for action, target in due if action == "kill"} | {stopped}
        due.append(("kill", rng.choice([v for v in victims if v not in busy])))
    return due


def rogue_messages(nonce: int, n_each: int = 10) -> list:
    """Malformed kinds (unsigned), valid but unsigned, and valid ones signed for the run's
    nonce (sniffed from /pdsac/policy) with a wrong key."""
    messages = [batch(KINDS[i % len(KINDS)]) for i in range(n_each * len(KINDS))]
    messages += [batch("valid") for _ in range(n_each)]
    wrong = Signer(os.urandom(32))
    for i in range(n_each):
        msg = batch("valid")
        msg.sequence, msg.auth_nonce, msg.actor_session = i, nonce, 1
        wrong.sign(msg)
        messages.append(msg)
    return messages

class Recovery:
    """A fault waiting for its process's function to come back."""

    def __init__(self, run: Run, event: dict) -> None:
        self.run, self.event, self.t0 = run, event, event["wall"]
        name = event["target"]
        self.kind, self.index = re.match(r"([a-z]+)(\d*)", name).groups()
        self.index = int(self.index or 0)
        self.explorer = self.index >= 1
        self.baseline_sessions = set(run.sessions())
        self.baseline_accepted = run.accepted(self.index) if self.explorer else 0
        self.checkpoint = run.newest_checkpoint()

    def done(self) -> bool:
        run = self.run
        if self.kind == "learner":
            return any(float(r["wall_time"]) > self.t0 and int(r["updates"]) > self.checkpoint
                       for r in run.rows("metrics.csv")[-5:])
        if self.explorer and self.kind == "actor":
            return any(a == self.index and key not in self.baseline_sessions and v["accepted"]
                       for key, v in run.sessions().items() for a in [key[0]])
        if self.explorer:  # its sim: the actor's data flows again
            return run.accepted(self.index) >= self.baseline_accepted + 2
        return any(r["actor_id"] == "0" and float(r["wall_time"]) > self.t0
                   for r in run.rows("episodes.csv")[-20:])


def signal_target(run: Run, name: str, sig: int) -> int | None:
    pid = run.pid(name)
    if pid is None:
        return None
    try:
        os.killpg(pid, sig)  # train.sh gives each process its own group
        return pid
    except (ProcessLookupError, PermissionError):
        return None


def supersede(pending: list, target: str, t: float) -> None:
    """A new fault on an actor or its sim (one unit: the actor's data needs both) ends the wait
    for the unit's earlier unrecovered faults: their recovery can no longer be seen (a loaded
    machine can take longer to restart than the gap between two kills). They get
    superseded_by, the new fault's time, in place of a recover_s."""
    unit = re.match(r"(?:actor|sim)(\d+)$", target)
    if unit is None:
        return
    for item in list(pending):
        recovery, event = item
        if recovery.kind in ("actor", "sim") and recovery.index == int(unit.group(1)):
            event["superseded_by"] = t
            pending.remove(item)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pdsac_learner.chaos",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--short", action="store_true", help="~90 s version (make test)")
    parser.add_argument("--updates", type=int, help="default 16000, train.sh's (--short: "
                        "1500)")
    parser.add_argument("--actors", type=int, help="default 5 (--short: 2)")
    parser.add_argument("--out", type=Path, help="run dir (default runs/chaos-<time>)")
    parser.add_argument("--learner-domain", type=int, default=int(os.environ.get(
        "HYDRONE_CHAOS_DOMAIN", "60")))
    parser.add_argument("--recover-timeout", type=float, default=180.0)
    parser.add_argument("--timeout", type=float, default=2400.0,
                        help="s before the run is stopped (default 2400)")
    a = parser.parse_args(argv)
    updates = a.updates or (1500 if a.short else 16000)
    actors = a.actors or (2 if a.short else 5)
    out = (a.out or REPO / "runs" / time.strftime("chaos-%Y%m%d-%H%M%S")).resolve()
    if (out / "checkpoints").exists() or (out / "metrics.csv").exists():
        print(f"chaos: {out} already holds a run; choose another --out", file=sys.stderr)
        return 2
    if not 0 <= a.learner_domain <= 232 - actors:
        print(f"chaos: --learner-domain must be in 0..{232 - actors}", file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    key = out / "auth.key"
    if not key.exists():
        write_key(key)
    cmd = ["bash", str(REPO / "scripts" / "train.sh"), "--method", "pdsac-p", "--world",
           "env1", "--actors", str(actors), "--updates", str(updates), "--out", str(out),
           "--learner-domain", str(a.learner_domain), "--sim-domain-base",
           str(a.learner_domain + 1), "--seed", str(a.seed), "--auth-key-file", str(key),
           "--param", "log_every:=2.0", "--actor-param", "log_every:=2.0",
           "--actor-param", "step_timeout:=2.0", "--actor-param", "max_backoff:=1.0"]
    if a.short:
        cmd += ["--no-final-eval", "--sim-param", "max_steps:=60"]
        for param in SHORT_PARAMS:
            cmd += ["--param", param]
    else:
        cmd += ["--param", "checkpoint_every:=1000"]  # a learner kill loses <= 1000 updates
    events, rng, paused = schedule(a.seed, actors, a.short)
    gap = (8.0, 14.0) if a.short else (20.0, 40.0)
    pause = 5.0 if a.short else 10.0
    victims = [f"{kind}{i}" for i in range(actors) for kind in ("sim", "actor")]
    with open(out / "train.log", "a") as log:
        train = start_group(cmd, None, log, cwd=REPO)
    run, t_start, done_events, pending = Run(out), time.time(), [], []
    next_kill, resume_at = rng.uniform(*gap), None
    deadline = t_start + a.timeout
    try:
        while train.poll() is None and time.time() < deadline:
            now = time.time() - t_start
            rows = run.rows("metrics.csv")
            progress = int(rows[-1]["updates"]) / updates if rows else 0.0
            kill_due = progress < 0.85 and now >= next_kill
            due = due_now(events, progress, rng if kill_due else None, victims,
                          paused if resume_at is not None else None)
            if kill_due:
                next_kill = now + rng.uniform(*gap)
            if resume_at is not None and now >= resume_at:
                due.append(("cont", paused))
                resume_at = None
            for action, target in due:
                event = {"t": round(now, 1), "progress": round(progress, 3), "action": action,
                         "target": target, "wall": time.time()}
                if action in ("kill", "stop"):
                    supersede(pending, target, event["t"])
                if action == "flood":
                    event["messages"] = flood(a.learner_domain, rogue_messages, timeout=10.0)
                else:
                    sig = {"kill": signal.SIGKILL, "stop": signal.SIGSTOP,
                           "cont": signal.SIGCONT}[action]
                    event["pid"] = signal_target(run, target, sig)
                    if action == "stop":
                        resume_at = now + pause
                    elif event["pid"]:
                        event["recover_s"] = None
                        pending.append((Recovery(run, event), event))
                done_events.append(event)
            for item in list(pending):
                recovery, event = item
                if recovery.done():
                    event["recover_s"] = round(time.time() - event["wall"], 1)
                    pending.remove(item)
                elif time.time() - event["wall"] > a.recover_timeout:
                    pending.remove(item)
            time.sleep(0.5)
        timed_out = train.poll() is None
    finally:
        stop_group(train, timeout=120.0)  # SIGINT (train.sh stops its graph), then SIGKILL
        for name in [f"sim{i}" for i in range(actors)]:
            signal_target(run, name, signal.SIGCONT)  # nothing stays stopped
    time.sleep(1.0)
    metrics = run.rows("metrics.csv")
    ingest = run.ingest_files()
    kinds: dict[str, int] = {}
    for doc in ingest:
        for kind, n in doc["reject_kinds"].items():
            kinds[kind] = kinds.get(kind, 0) + n
    evaluation = out / "eval" / "eval_env1.json"
    success = (json.loads(evaluation.read_text())["summary"]["success_rate"]
               if evaluation.exists() else None)
    names = ["learner"] + [f"{k}{i}" for i in range(actors) for k in ("sim", "actor")]
    # A killed learner: away from its kill (less the 2 s its ingest file may lag) until it
    # trained again (or 60 s when it never did).
    outages = [(e["wall"] - 3.0, e["wall"] + (e.get("recover_s") or 60.0))
               for e in done_events if e["target"] == "learner" and e["action"] == "kill"]
    report = {
        "command": " ".join(["python -m pdsac_learner.chaos", *(argv or sys.argv[1:])]),
        "seed": a.seed, "out": str(out), "train_rc": train.returncode, "timed_out": timed_out,
        "wall_s": round(time.time() - t_start, 1),
        "updates": int(metrics[-1]["updates"]) if metrics else 0, "updates_target": updates,
        "restarts": {n: max(0, run.starts(n) - 1) for n in names},
        "faults": [{k: v for k, v in e.items() if k != "wall"} for e in done_events],
        "batches": actor_accounting(run, actors, outages),
        "rejected_batches_by_kind": kinds,
        "rejected_episodes": sum(d["rejected_episodes"] for d in ingest),
        "learner_runs": len(ingest),
        "final_success_rate": success,
        "orphans": run_processes(out),
    }
    print(json.dumps(report, indent=1))
    (out / "chaos.json").write_text(json.dumps(report, indent=1) + "\n")
    return 0 if train.returncode == 0 and not report["orphans"] else 1


if __name__ == "__main__":
    sys.exit(main())
