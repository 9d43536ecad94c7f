"""One checkpoint on the generalisation suite of issue 22, in process: the rooms it was trained
in and rooms it has never seen.

    python -m pdsac_learner.evaluation.generalization --checkpoint CKPT [--out DIR]
        [--rooms N] [--seed 0] [--trials-per-target 25] [--label NAME]

The suite (SUITE_WORLDS; each entry one in-process evaluation through
pdsac_learner.evaluation.sweep.evaluate_variant, i.e. evaluation.loop.evaluate):
    env1, env2, env3   the paper's protocol (4 targets x 25 trials) and the navigation protocol
    env2_moved         env2 with its pillars moved 0.75 m (hydrone_sim/worlds/env2_moved.yaml),
                       both protocols
    heldout/room00..19 the held-out rooms (hydrone_sim.heldout; for scoring only), the
                       navigation protocol (100 committed episodes each); --rooms N: the first N
Writes DIR/generalization.json (default DIR: <checkpoint folder>/eval), atomically:
    checkpoint, updates, method, label, seed, trials_per_target, rooms, wall_seconds, steps,
    results: [{world, protocol, trials, success_rate, collision_rate, timeout_rate,
               reward_mean, reward_std, mean_time_to_goal, arrived, collisions, timeouts,
               steps, seconds}, ...]  (rates in %, one entry per world and protocol)
    heldout: {rooms: N, success_rate_mean, collision_rate_mean, timeout_rate_mean,
              success_rate_min, per_room: [the held-out entries of results]}
(heldout.success_rate_mean is the "rooms never seen" figure: the mean over rooms, each 100
episodes, so also the rate over all of them), and prints a table. Bad input: one line, exit 2.

API: SUITE_WORLDS, heldout_keys(n), suite(rooms) -> [(world, protocol)],
     score(policy, rooms=20, seed=0, trials_per_target=25, echo=None) -> dict (the JSON's
     results and heldout), main(argv).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from pdsac_learner.evaluation.trials import EvaluationError, one_line

PAPER_WORLDS = ("env1", "env2", "env3")
MOVED_WORLD = "env2_moved"
SUITE_WORLDS = (*PAPER_WORLDS, MOVED_WORLD)  # both protocols each; then the held-out rooms
PROTOCOLS = ("paper", "navigation")
RATES = ("success_rate", "collision_rate", "timeout_rate")
KEYS = ("trials", *RATES, "reward_mean", "reward_std", "mean_time_to_goal", "arrived",
        "collisions", "timeouts")
FILE_NAME = "generalization.json"


def heldout_keys(n: int | None = None) -> list[str]:
    """The world keys of the first n held-out rooms (all 20 when n is None)."""
    from hydrone_sim.heldout import HELDOUT_COUNT

    n = HELDOUT_COUNT if n is None else n
    if not 0 <= n <= HELDOUT_COUNT:
        raise EvaluationError(f"--rooms must be between 0 and {HELDOUT_COUNT}, got {n}")
    return [f"heldout/room{i:02d}" for i in range(n)]


def suite(rooms: int | None = None) -> list[tuple[str, str]]:
    """(world key, protocol) of every evaluation, in the order they run."""
    return ([(w, p) for w in SUITE_WORLDS for p in PROTOCOLS]
            + [(w, "navigation") for w in heldout_keys(rooms)])


def _entry(world: str, protocol: str, ev, seconds: float) -> dict:
    summary = ev.summary
    return {"world": world, "protocol": protocol, **{k: summary[k] for k in KEYS},
            "steps": sum(r.steps for r in ev.results), "seconds": round(seconds, 2)}


def heldout_summary(entries: list[dict]) -> dict:
    """The held-out rooms' mean rates and their per-room list (NaN means with no rooms)."""
    rooms = [e for e in entries if e["world"].startswith("heldout/")]
    mean = lambda k: (sum(e[k] for e in rooms) / len(rooms)) if rooms else math.nan  # noqa: E731
    return {"rooms": len(rooms), **{f"{k}_mean": mean(k) for k in RATES},
            "success_rate_min": min((e["success_rate"] for e in rooms), default=math.nan),
            "per_room": rooms}


def score(policy, rooms: int | None = None, seed: int = 0, trials_per_target: int = 25,
          echo=None) -> dict:
    """Runs the suite on a policy: {results: [...], heldout: {...}} (module docstring);
    echo(entry) is called as each evaluation is done."""
    from pdsac_learner.evaluation.sweep import evaluate_variant

    entries = []
    for world, protocol in suite(rooms):
        started = time.monotonic()
        ev = evaluate_variant(policy, world, protocol, trials_per_target, seed)
        entries.append(_entry(world, protocol, ev, time.monotonic() - started))
        if echo:
            echo(entries[-1])
    return {"results": entries, "heldout": heldout_summary(entries)}


def _json_safe(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_json_safe(v) for v in value]
    return value


HEADER = (f"{'world':<16} {'protocol':<10} {'trials':>6} {'success %':>9} {'collision %':>11} "
          f"{'timeout %':>9} {'seconds':>8}")


def format_entry(e: dict) -> str:
    return (f"{e['world']:<16} {e['protocol']:<10} {e['trials']:>6} {e['success_rate']:>9.1f} "
            f"{e['collision_rate']:>11.1f} {e['timeout_rate']:>9.1f} {e['seconds']:>8.1f}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="generalization", description=__doc__.split("\n\n")[0])
    parser.add_argument("--checkpoint", required=True, help="learner checkpoint (ckpt_*.pt)")
    parser.add_argument("--out", type=Path, help="folder of generalization.json (default: "
                        "<checkpoint folder>/eval)")
    parser.add_argument("--rooms", type=int, default=None, help="score only the first N "
                        "held-out rooms (default: all 20)")
    parser.add_argument("--seed", type=int, default=0, help="evaluation seed (per-trial seeds)")
    parser.add_argument("--trials-per-target", type=int, default=25,
                        help="the paper protocol's trials per target")
    parser.add_argument("--label", default="", help="method name in the JSON")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        from pdsac_learner.atomic import write_text_atomic
        from pdsac_learner.evaluation.loop import make_task
        from pdsac_learner.evaluation.policies import CheckpointPolicy

        heldout_keys(args.rooms)  # bad --rooms before any work
        if args.trials_per_target < 1:
            raise EvaluationError(f"--trials-per-target must be >= 1, got "
                                  f"{args.trials_per_target}")
        checkpoint = Path(args.checkpoint).expanduser()
        task = make_task(PAPER_WORLDS[0])  # every suite world has the same observation
        policy = CheckpointPolicy(checkpoint, task.obs_dim, task.act_dim)
        out = args.out or checkpoint.parent / "eval"
        print(HEADER, flush=True)
        started = time.monotonic()
        scored = score(policy, args.rooms, args.seed, args.trials_per_target,
                       echo=lambda e: print(format_entry(e), flush=True))
        seconds = time.monotonic() - started
        held = scored["heldout"]
        doc = {"checkpoint": str(checkpoint), "updates": policy.updates,
               "method": policy.config.get("method", ""), "label": args.label,
               "seed": args.seed, "trials_per_target": args.trials_per_target,
               "rooms": held["rooms"], "wall_seconds": round(seconds, 1),
               "steps": sum(e["steps"] for e in scored["results"]), **scored}
        path = write_text_atomic(out / FILE_NAME, json.dumps(_json_safe(doc), indent=1) + "\n")
    except (EvaluationError, OSError) as err:
        print(f"generalization: {one_line(err)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("generalization: interrupted (nothing written)", file=sys.stderr)
        return 130
    if held["rooms"]:
        print(f"held-out rooms ({held['rooms']}): success {held['success_rate_mean']:.1f} % "
              f"(min {held['success_rate_min']:.1f}), collision "
              f"{held['collision_rate_mean']:.1f} %, timeout {held['timeout_rate_mean']:.1f} %")
    print(f"{len(scored['results'])} evaluations, {doc['steps']} steps in {seconds:.1f} s")
    print(f"json: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
