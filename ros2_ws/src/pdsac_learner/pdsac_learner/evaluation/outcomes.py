"""How a set of evaluation episodes went, broken down: success by the straight start-goal
distance, success by the widest passage the episode's way allows, and collisions by cause (the
generalisation suite's by_distance, by_passage and collision_causes,
pdsac_learner.evaluation.generalization).

    distance_bins(ev) -> [{from_m, to_m, episodes, arrived, collisions, timeouts, success_rate}]
    passage_bins(ev, world) -> the same per bin of PASSAGE_EDGES of each episode's widest
        passage (navigation.widest_passage: the largest clearance, m, at which its start and
        goal connect through cells that far from every obstacle)
    merge_bins([bins, ...]) -> the bins summed;  format_bins(bins) -> '3-4 m 70 % (154), ...'
    collision_causes(results) -> {altitude, scan, contact: collisions}; merge_causes([...])
    timeout_kinds(ev) -> {stalled, wandering: timeouts}; merge_causes([...], TIMEOUT_KINDS)
    format_counts(counts) -> 'altitude 1, scan 2, contact 0 of 3'
"""

from __future__ import annotations

from pdsac_learner.evaluation.navigation import PASSAGE_LEVELS, widest_passages

# m: the bins [3, 4), [4, 5), ... [7, inf) of the straight start-goal distance of navigation
# episodes (their goals lie >= 3 m from the start), where a policy's failures are counted.
DISTANCE_EDGES = (3.0, 4.0, 5.0, 6.0, 7.0)
# m: the bins [0.7, 0.9), ... [1.5, inf) of an episode's widest passage (clearance), the levels
# navigation.widest_passage tests: a way through cells 0.7-0.9 m from the obstacles is a gap of
# 1.4-1.8 m for a drone whose episode ends nearer than 0.65 m to one.
PASSAGE_EDGES = PASSAGE_LEVELS
_OUTCOME_KEYS = {"arrived": "arrived", "collision": "collisions", "timeout": "timeouts"}
# Why an episode collided: its altitude left [z_min, z_max]; an obstacle in the horizontal scan
# came nearer than collision_range; or it touched a shape the scan does not see.
CAUSES = ("altitude", "scan", "contact")
# What a timeout was: the drone stalled (in its last STALL_WINDOW s it stayed inside a box
# STALL_EXTENT m wide on every axis: a fixed point of the policy, e.g. a turn that cancels
# itself) or it kept wandering (moved farther, yet did not arrive).
TIMEOUT_KINDS = ("stalled", "wandering")
STALL_WINDOW = 20.0  # s of simulated time, the end of the episode (100 s in all)
STALL_EXTENT = 0.5  # m (the drone flies 0.25 m/s: 5 m in STALL_WINDOW)


def _bins(values, results, edges) -> list[dict]:
    """Episodes and outcomes per bin of edges (from_m, to_m: None = no upper end); a value
    below the first edge counts in the first bin; success_rate in %, None for an empty bin."""
    import bisect

    uppers = (*edges[1:], None)
    bins = [{"from_m": lo, "to_m": hi, "episodes": 0, "arrived": 0, "collisions": 0,
             "timeouts": 0} for lo, hi in zip(edges, uppers, strict=True)]
    for value, result in zip(values, results, strict=True):
        b = bins[max(0, bisect.bisect_right(edges, value) - 1)]
        b["episodes"] += 1
        b[_OUTCOME_KEYS[result.outcome]] += 1
    return merge_bins([bins])


def distance_bins(ev) -> list[dict]:
    """_bins of an Evaluation's start-goal distances over DISTANCE_EDGES."""
    import numpy as np

    return _bins([float(np.linalg.norm(t.goal - t.positions[0])) for t in ev.trajectories],
                 ev.results, DISTANCE_EDGES)


def passage_bins(ev, world) -> list[dict]:
    """_bins of the widest passage of each episode of an Evaluation in world (its start: the
    trajectory's first position) over PASSAGE_EDGES."""
    pairs = [(t.positions[0], t.goal) for t in ev.trajectories]
    return _bins(widest_passages(world, pairs, PASSAGE_EDGES), ev.results, PASSAGE_EDGES)


def merge_bins(lists: list[list[dict]]) -> list[dict]:
    """distance_bins of several evaluations summed (the same edges), success_rate anew."""
    counts = ("episodes", *_OUTCOME_KEYS.values())
    merged = [{"from_m": b["from_m"], "to_m": b["to_m"], **dict.fromkeys(counts, 0)}
              for b in lists[0]] if lists else []
    for bins in lists:
        for total, b in zip(merged, bins, strict=True):
            for key in counts:
                total[key] += b[key]
    for b in merged:
        b["success_rate"] = 100.0 * b["arrived"] / b["episodes"] if b["episodes"] else None
    return merged


def collision_causes(results) -> dict[str, int]:
    """Collisions per cause (CAUSES: hydrone_sim.task.NavTask.collision_cause) of TrialResults."""
    counts = dict.fromkeys(CAUSES, 0)
    for r in results:
        if r.outcome == "collision":
            counts[r.collision_cause] += 1
    return counts


def timeout_kinds(ev) -> dict[str, int]:
    """Timeouts of an Evaluation per kind (TIMEOUT_KINDS) from their trajectories."""
    import numpy as np

    counts = dict.fromkeys(TIMEOUT_KINDS, 0)
    for r, t in zip(ev.results, ev.trajectories, strict=True):
        if r.outcome == "timeout":
            last = t.positions[t.stamps_ns >= t.stamps_ns[-1] - int(STALL_WINDOW * 1e9)]
            counts["stalled" if np.ptp(last, axis=0).max() < STALL_EXTENT else "wandering"] += 1
    return counts


def format_counts(counts: dict[str, int]) -> str:
    """'altitude 1, scan 2, contact 0 of 3'."""
    return ", ".join(f"{k} {v}" for k, v in counts.items()) + f" of {sum(counts.values())}"


def format_bins(bins: list[dict]) -> str:
    """'3-4 m 70 % (154), ..., >= 7 m 20 % (101)': success % (episodes) per non-empty bin."""
    return ", ".join(f"{bin_name(b)} {b['success_rate']:.0f} % ({b['episodes']})"
                     for b in bins if b["episodes"])


def bin_name(b: dict) -> str:
    return f"{b['from_m']:g}-{b['to_m']:g} m" if b["to_m"] is not None else f">= {b['from_m']:g} m"


def merge_causes(counts: list[dict], keys: tuple = CAUSES) -> dict[str, int]:
    """collision_causes (or timeout_kinds, keys TIMEOUT_KINDS) of several evaluations summed
    (a missing key counts 0)."""
    return {c: sum(x.get(c, 0) for x in counts) for c in keys}
