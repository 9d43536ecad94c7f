"""One checkpoint on the generalisation suite of issue 22, in process: the rooms it was trained
in and rooms it has never seen.

    python -m pdsac_learner.evaluation.generalization --checkpoint CKPT [--out DIR]
        [--rooms N] [--seed 0] [--trials-per-target 25] [--label NAME]
        [--sim-config FILE] [--sim-param KEY:=VALUE ...] [--monitor MARGIN]
        [--room-set heldout|confirm] [--rooms-only]
    python -m pdsac_learner.evaluation.generalization --checkpoint CKPT CKPT [...] --out DIR
        [...]: several checkpoints flown as one (policies.EnsemblePolicy: the mean of their
        actions); they must share their run's settings, and DIR is required
    python -m pdsac_learner.evaluation.generalization --expert --out DIR [...]: the same
        suite flown by the privileged expert (pdsac_learner.evaluation.expert), which knows
        the map and the pose: what the drone's limits allow, not a mapless policy

Every evaluation repeats the run's drone, sensors, limits and observation (its sim_params.yaml,
--sim-config FILE, or none: config/sim.yaml; evaluation.loop.training_settings); --sim-param
goes over them. --monitor MARGIN (m) flies the policy through hydrone_sim.monitor's collision
monitor (as `imitation --monitor` flew its student).

The suite (SUITE_WORLDS; each entry one in-process evaluation through
pdsac_learner.evaluation.sweep.evaluate_variant, i.e. evaluation.loop.evaluate):
    env1, env2, env3   the paper's protocol (4 targets x 25 trials) and the navigation protocol
    env2_moved         env2 with its pillars moved 0.75 m (hydrone_sim/worlds/env2_moved.yaml),
                       both protocols
    heldout/room00..19 the held-out rooms (hydrone_sim.heldout; for scoring only), the
                       navigation protocol (100 committed episodes each); --rooms N: the first N
--room-set confirm scores the confirmation rooms (confirm/room00..19, hydrone_sim.heldout.SETS)
in their place, --rooms-only skips the four worlds. Writes DIR/generalization.json (default
DIR: <checkpoint folder>/eval), atomically: checkpoint (the first), checkpoints (all of
    them), updates, method, label, seed,
    trials_per_target, rooms, room_set, sim_params, monitor (m or null), wall_seconds, steps,
    results: [{world, protocol, trials, success_rate, collision_rate, timeout_rate,
               reward_mean, reward_std, mean_time_to_goal, arrived, collisions, timeouts,
               steps, seconds}, ...]  (rates in %, one entry per world and protocol)
    heldout: {rooms: N, success_rate_mean, collision_rate_mean, timeout_rate_mean,
              success_rate_min, by_distance, by_passage, collision_causes,
              per_room: [the held-out entries of results]}
    (each navigation entry and heldout also has by_distance: [{from_m, to_m, episodes,
    arrived, collisions, timeouts, success_rate}] per bin of DISTANCE_EDGES of the episodes'
    straight start-goal distance, and by_passage, the same per bin of PASSAGE_EDGES of their
    widest passage (outcomes.passage_bins), both pooled over the rooms in heldout; every entry
    and heldout has collision_causes: {altitude, scan, contact} counts, CAUSES, and
    timeout_kinds: {stalled, wandering} counts, outcomes.TIMEOUT_KINDS)
(heldout.success_rate_mean is the "rooms never seen" figure: the mean over rooms, each 100
episodes, so also the rate over all of them), and prints a table. Bad input: one line, exit 2.

API: SUITE_WORLDS, heldout_keys(n, room_set), suite(rooms, room_set, worlds=True) -> [(world,
     protocol)], score(policy, rooms=20, seed=0, trials_per_target=25, echo=None,
     sim_params=None, room_set="heldout", worlds=True) -> dict (results, heldout), main(argv).

Over training seeds (a reproduce.sh results folder scored with --generalization; the report's
"rooms never seen" section, pdsac_learner.evaluation.report):
     room_set_of(runs) -> the room set of a method's runs (statistics' room_set).
     collect(root) -> {trained on: {method: {seed: generalization.json}}} (eval/<world>/<method>/
         seed<N>/generalization.json; world "random" = trained on generated rooms)
     statistics(root, reps) -> {"table": {trained on: {method: {seeds, scores, means}}},
         "claims": [...]}: per suite item (ITEMS: each world and protocol, and "heldout" the
         mean over the held-out rooms) the mean success over seeds with its 95 % CI, and
         issue 22's two claims for every method trained on generated rooms, judged by
         stats.bound_verdict: the held-out mean >= HELDOUT_GOAL (90 %), and on each paper room
         r it has runs trained in r for, the loss (r-trained mean - random-trained mean, both on
         r; stats.mean_difference) <= MAX_LOSS (5 points), on each protocol.
     (evaluation.generalization_md.markdown(statistics): the section of docs/results.md)
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from pdsac_learner.evaluation import outcomes
from pdsac_learner.evaluation.outcomes import (
    distance_bins,
    format_bins,
    merge_bins,
    merge_causes,
    passage_bins,
)
from pdsac_learner.evaluation.trials import EvaluationError, one_line

PAPER_WORLDS = ("env1", "env2", "env3")
MOVED_WORLD = "env2_moved"
SUITE_WORLDS = (*PAPER_WORLDS, MOVED_WORLD)  # both protocols each; then the held-out rooms
PROTOCOLS = ("paper", "navigation")
RATES = ("success_rate", "collision_rate", "timeout_rate")
KEYS = ("trials", *RATES, "reward_mean", "reward_std", "mean_time_to_goal", "arrived",
        "collisions", "timeouts")
FILE_NAME = "generalization.json"
GENERATED = "random"  # reproduce.sh's world name of runs trained on generated rooms
HELDOUT = "heldout"  # the item of the held-out rooms' mean
ITEMS = tuple(f"{w}/{p}" for p in PROTOCOLS for w in SUITE_WORLDS) + (HELDOUT,)
HELDOUT_GOAL = 0.90  # issue 22: a policy trained on generated rooms reaches >= 90 % held out
MAX_LOSS = 0.05  # ... and loses at most 5 points on the paper's rooms against one trained there
ROOM_SET_NAMES = {HELDOUT: "held-out", "confirm": "confirmation-room"}


def heldout_keys(n: int | None = None, room_set: str = HELDOUT) -> list[str]:
    """The world keys of a room set's first n rooms (all 20 when n is None)."""
    from hydrone_sim.heldout import HELDOUT_COUNT, SETS

    n = HELDOUT_COUNT if n is None else n
    if not 0 <= n <= HELDOUT_COUNT:
        raise EvaluationError(f"--rooms must be between 0 and {HELDOUT_COUNT}, got {n}")
    if room_set not in SETS:
        raise EvaluationError(f"--room-set must be one of {', '.join(SETS)}, got {room_set!r}")
    return [f"{room_set}/room{i:02d}" for i in range(n)]


def suite(rooms: int | None = None, room_set: str = HELDOUT,
          worlds: bool = True) -> list[tuple[str, str]]:
    """(world key, protocol) of every evaluation, in the order they run."""
    return ([(w, p) for w in SUITE_WORLDS for p in PROTOCOLS if worlds]
            + [(w, "navigation") for w in heldout_keys(rooms, room_set)])


def _entry(world: str, protocol: str, ev, seconds: float) -> dict:
    summary = ev.summary
    entry = {"world": world, "protocol": protocol, **{k: summary[k] for k in KEYS},
             "steps": sum(r.steps for r in ev.results), "seconds": round(seconds, 2)}
    entry["collision_causes"] = outcomes.collision_causes(ev.results)
    entry["timeout_kinds"] = outcomes.timeout_kinds(ev)
    if protocol == "navigation":
        entry["by_distance"] = distance_bins(ev)
        entry["by_passage"] = passage_bins(ev, world)
    return entry


def heldout_summary(entries: list[dict]) -> dict:
    """The held-out rooms' mean rates, their outcomes by start-goal distance (pooled over the
    rooms) and their per-room list (NaN means with no rooms)."""
    from hydrone_sim.heldout import SETS

    rooms = [e for e in entries if e["world"].split("/")[0] in SETS]
    mean = lambda k: (sum(e[k] for e in rooms) / len(rooms)) if rooms else math.nan  # noqa: E731
    return {"rooms": len(rooms), **{f"{k}_mean": mean(k) for k in RATES},
            "success_rate_min": min((e["success_rate"] for e in rooms), default=math.nan),
            **{key: merge_bins([e[key] for e in rooms if key in e])
               for key in ("by_distance", "by_passage")},
            "collision_causes": merge_causes([e.get("collision_causes", {}) for e in rooms]),
            "timeout_kinds": merge_causes([e.get("timeout_kinds", {}) for e in rooms],
                                          outcomes.TIMEOUT_KINDS),
            "per_room": rooms}


def score(policy, rooms: int | None = None, seed: int = 0, trials_per_target: int = 25,
          echo=None, sim_params: dict | None = None, room_set: str = HELDOUT,
          worlds: bool = True) -> dict:
    """Runs the suite on a policy: {results: [...], heldout: {...}} (module docstring);
    echo(entry) is called as each evaluation is done."""
    from pdsac_learner.evaluation.sweep import evaluate_variant

    entries = []
    for world, protocol in suite(rooms, room_set, worlds):
        started = time.monotonic()
        ev = evaluate_variant(policy, world, protocol, trials_per_target, seed, sim_params)
        entries.append(_entry(world, protocol, ev, time.monotonic() - started))
        if echo:
            echo(entries[-1])
    return {"results": entries, "heldout": heldout_summary(entries)}


HEADER = (f"{'world':<16} {'protocol':<10} {'trials':>6} {'success %':>9} {'collision %':>11} "
          f"{'timeout %':>9} {'seconds':>8}")


def format_entry(e: dict) -> str:
    return (f"{e['world']:<16} {e['protocol']:<10} {e['trials']:>6} {e['success_rate']:>9.1f} "
            f"{e['collision_rate']:>11.1f} {e['timeout_rate']:>9.1f} {e['seconds']:>8.1f}")


def collect(root: str | Path) -> dict[str, dict[str, dict[int, dict]]]:
    """{trained on: {method: {seed: the run's generalization.json}}} of a results folder."""
    from pdsac_learner.evaluation.paper import seed_of

    out: dict = {}
    for path in sorted(Path(root).glob(f"eval/*/*/seed*/{FILE_NAME}")):
        world, method, seed = path.parents[2].name, path.parents[1].name, seed_of(path.parent)
        if seed is not None:
            out.setdefault(world, {}).setdefault(method, {})[seed] = json.loads(path.read_text())
    return out


def item_score(doc: dict, item: str) -> float | None:
    """One run's success fraction on a suite item (None where the run has no such entry)."""
    if item == HELDOUT:
        value = doc.get("heldout", {}).get("success_rate_mean")
    else:
        world, protocol = item.split("/")
        value = next((e.get("success_rate") for e in doc.get("results", [])
                      if e.get("world") == world and e.get("protocol") == protocol), None)
    return value / 100.0 if isinstance(value, int | float) and math.isfinite(value) else None


def _scores(runs: dict[int, dict], item: str) -> dict[int, float]:
    return {seed: v for seed, doc in sorted(runs.items())
            if (v := item_score(doc, item)) is not None}


def room_set_of(runs: dict[int, dict]) -> str:
    """The room set a method's runs were scored on ("heldout", "confirm"; "confirm+heldout")."""
    return "+".join(sorted({d.get("room_set", HELDOUT) for d in runs.values()}))


def statistics(root: str | Path, reps: int | None = None) -> dict:
    """The table and the claims of the module docstring, JSON-ready (intervals as dicts)."""
    import numpy as np

    from pdsac_learner.evaluation import stats

    reps = reps or stats.REPS
    runs = collect(root)
    table: dict = {}
    for world, by_method in runs.items():
        for method, by_seed in by_method.items():
            scores = {item: _scores(by_seed, item) for item in ITEMS}
            scores = {item: v for item, v in scores.items() if v}
            means = {item: stats.aggregates({"x": np.array(list(v.values()))}, reps)["x"]
                     ["mean"]._asdict() for item, v in scores.items()}
            bins = {key: [d["heldout"][key] for d in by_seed.values()
                          if d.get("heldout", {}).get(key)]
                    for key in ("by_distance", "by_passage")}
            causes = [d["heldout"]["collision_causes"] for d in by_seed.values()
                      if d.get("heldout", {}).get("collision_causes")]
            table.setdefault(world, {})[method] = {
                "seeds": sorted(by_seed), "scores": {i: list(v.values()) for i, v in
                                                     scores.items()}, "means": means,
                "room_set": room_set_of(by_seed),
                **{f"heldout_{key}": merge_bins(b) if b else [] for key, b in bins.items()},
                "heldout_collision_causes": merge_causes(causes) if causes else {}}
    claims = []
    for method, entry in table.get(GENERATED, {}).items():
        name = stats.NAMES.get(method, method)
        held = entry["scores"].get(HELDOUT)
        if held:
            interval = stats.Interval(**entry["means"][HELDOUT])
            claims.append({"method": method, "claim": f"{name} trained on generated rooms: "
                           f"{ROOM_SET_NAMES.get(entry['room_set'], entry['room_set'])} "
                           f"success >= {HELDOUT_GOAL:.0%}", "quantity": "mean",
                           "interval": interval._asdict(), "seeds": [len(held)],
                           "verdict": stats.bound_verdict(interval, HELDOUT_GOAL, False,
                                                          (len(held),))})
        for room in PAPER_WORLDS:
            own = table.get(room, {}).get(method)
            for protocol in PROTOCOLS:
                item = f"{room}/{protocol}"
                if not own or item not in own["scores"] or item not in entry["scores"]:
                    continue
                a, b = own["scores"][item], entry["scores"][item]
                loss = stats.mean_difference(a, b, reps)
                claims.append({"method": method, "claim": f"{name} in {room} ({protocol} "
                               f"protocol): generated rooms lose <= {MAX_LOSS * 100:.0f} points "
                               f"against {room} itself", "quantity": "loss",
                               "interval": loss._asdict(), "seeds": [len(a), len(b)],
                               "verdict": stats.bound_verdict(loss, MAX_LOSS, True,
                                                              (len(a), len(b)))})
    return {"table": table, "claims": claims}


def member_settings(checkpoints: list[Path], sim_config: str = "") -> dict:
    """The run settings every checkpoint's run shares (loop.training_settings; told once), or an
    EvaluationError naming the first checkpoint whose run was set up otherwise."""
    from pdsac_learner.evaluation.loop import training_settings

    settings = training_settings(checkpoints[0], sim_config)
    for other in checkpoints[1:]:
        if training_settings(other, sim_config, echo=lambda text: None) != settings:
            raise EvaluationError(f"checkpoint {other} was trained with other settings than "
                                  f"{checkpoints[0]} (their runs' sim_params.yaml differ)")
    return settings


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="generalization", description=__doc__.split("\n\n")[0])
    flown = parser.add_mutually_exclusive_group(required=True)
    flown.add_argument("--checkpoint", nargs="+", help="learner checkpoint (ckpt_*.pt); "
                       "several: flown as one, the mean of their actions")
    flown.add_argument("--expert", action="store_true", help="fly the privileged expert "
                       "(pdsac_learner.evaluation.expert: a bound on the drone's limits)")
    parser.add_argument("--out", type=Path, help="folder of generalization.json (default: "
                        "<checkpoint folder>/eval; with --expert required)")
    parser.add_argument("--rooms", type=int, default=None, help="score only the first N "
                        "held-out rooms (default: all 20)")
    parser.add_argument("--room-set", default=HELDOUT, help="heldout (default) | confirm: "
                        "the confirmation rooms, scored once per final method")
    parser.add_argument("--rooms-only", action="store_true", help="skip env1-3 and env2_moved")
    parser.add_argument("--seed", type=int, default=0, help="evaluation seed (per-trial seeds)")
    parser.add_argument("--trials-per-target", type=int, default=25,
                        help="the paper protocol's trials per target")
    parser.add_argument("--label", default="", help="method name in the JSON")
    parser.add_argument("--sim-param", action="append", default=[], metavar="KEY:=VALUE",
                        help="simulator setting (repeatable) over the run's own")
    parser.add_argument("--sim-config", default="", help="the run's sim_params.yaml (default: "
                        "the one of the checkpoint's run when present)")
    parser.add_argument("--monitor", type=float, default=None, metavar="MARGIN",
                        help="fly through the collision monitor with this margin (m)")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        from pdsac_learner.atomic import write_text_atomic
        from pdsac_learner.evaluation.loop import make_task, parse_sim_params
        from pdsac_learner.evaluation.policies import CheckpointPolicy, EnsemblePolicy
        from pdsac_learner.evaluation.results import json_safe

        checkpoints = [Path(c).expanduser() for c in args.checkpoint or []]
        if args.expert and not args.out:
            raise EvaluationError("--expert needs --out (the folder of its generalization.json)")
        if len(checkpoints) > 1 and not args.out:
            raise EvaluationError("several checkpoints need --out (the folder of the "
                                  "ensemble's generalization.json)")
        sim_params = {**(member_settings(checkpoints, args.sim_config) if checkpoints else {}),
                      **parse_sim_params(args.sim_param)}

        heldout_keys(args.rooms, args.room_set)  # bad --rooms / --room-set before any work
        if args.trials_per_target < 1:
            raise EvaluationError(f"--trials-per-target must be >= 1, got "
                                  f"{args.trials_per_target}")
        task = make_task(PAPER_WORLDS[0], sim_params)  # every suite world: the same obs
        if args.expert:
            from pdsac_learner.evaluation.expert import Expert

            checkpoint, policy, method = "", Expert(), Expert.label
            updates = 0
        else:
            checkpoint = checkpoints[0]
            members = [CheckpointPolicy(c, task.obs_dim, task.act_dim) for c in checkpoints]
            policy = members[0] if len(members) == 1 else EnsemblePolicy(members)
            # a checkpoint trained otherwise than by the learner (pdsac_learner.imitation) says
            # so in its extra; the learner's name their method in their config
            method = policy.extra.get("method") or policy.config.get("method", "")
            updates = policy.updates
        if args.monitor is not None:
            from hydrone_sim.monitor import CollisionMonitor, Monitored

            try:
                policy = Monitored(policy, CollisionMonitor(task, margin=args.monitor))
            except ValueError as err:
                raise EvaluationError(f"--monitor: {err}") from None
        out = args.out or checkpoint.parent / "eval"
        print(HEADER, flush=True)
        started = time.monotonic()
        scored = score(policy, args.rooms, args.seed, args.trials_per_target,
                       echo=lambda e: print(format_entry(e), flush=True), sim_params=sim_params,
                       room_set=args.room_set, worlds=not args.rooms_only)
        seconds = time.monotonic() - started
        held = scored["heldout"]
        doc = {"checkpoint": str(checkpoint), "checkpoints": [str(c) for c in checkpoints],
               "updates": updates,
               "method": method, "label": args.label or ("expert" if args.expert else ""),
               "seed": args.seed, "trials_per_target": args.trials_per_target,
               "rooms": held["rooms"], "room_set": args.room_set, "sim_params": sim_params,
               "monitor": args.monitor,
               "wall_seconds": round(seconds, 1),
               "steps": sum(e["steps"] for e in scored["results"]), **scored}
        path = write_text_atomic(out / FILE_NAME, json.dumps(json_safe(doc), indent=1) + "\n")
    except (EvaluationError, OSError) as err:
        print(f"generalization: {one_line(err)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("generalization: interrupted (nothing written)", file=sys.stderr)
        return 130
    if held["rooms"]:
        kind = "held-out" if args.room_set == HELDOUT else "confirmation"
        print(f"{kind} rooms ({held['rooms']}): success {held['success_rate_mean']:.1f} % "
              f"(min {held['success_rate_min']:.1f}), collision "
              f"{held['collision_rate_mean']:.1f} %, timeout {held['timeout_rate_mean']:.1f} %")
        print(f"{kind} rooms by start-goal distance: {format_bins(held['by_distance'])}")
        print(f"{kind} rooms by widest passage: {format_bins(held['by_passage'])}")
        print(f"{kind} collisions by cause: {outcomes.format_counts(held['collision_causes'])}")
        print(f"{kind} timeouts: {outcomes.format_counts(held['timeout_kinds'])}")
    print(f"{len(scored['results'])} evaluations, {doc['steps']} steps in {seconds:.1f} s")
    print(f"json: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
