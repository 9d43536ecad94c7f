"""How a set of evaluation episodes went, broken down: success by the straight start-goal
distance and collisions by cause (the generalisation suite's by_distance and collision_causes,
pdsac_learner.evaluation.generalization).

    distance_bins(ev) -> [{from_m, to_m, episodes, arrived, collisions, timeouts, success_rate}]
    merge_bins([bins, ...]) -> the bins summed;  format_bins(bins) -> '3-4 m 70 % (154), ...'
    collision_causes(results) -> {altitude, scan, contact: collisions}; merge_causes([...])
"""

from __future__ import annotations

# m: the bins [3, 4), [4, 5), ... [7, inf) of the straight start-goal distance of navigation
# episodes (their goals lie >= 3 m from the start), where a policy's failures are counted.
DISTANCE_EDGES = (3.0, 4.0, 5.0, 6.0, 7.0)
_OUTCOME_KEYS = {"arrived": "arrived", "collision": "collisions", "timeout": "timeouts"}
# Why an episode collided: its altitude left [z_min, z_max]; an obstacle in the horizontal scan
# came nearer than collision_range; or it touched a shape the scan does not see.
CAUSES = ("altitude", "scan", "contact")


def distance_bins(ev) -> list[dict]:
    """Episodes and outcomes per bin of DISTANCE_EDGES (from_m, to_m: None = no upper end) of
    an Evaluation's start-goal distances (a distance below the first edge counts in the first
    bin); success_rate in %, None for an empty bin."""
    import bisect

    import numpy as np

    uppers = (*DISTANCE_EDGES[1:], None)
    bins = [{"from_m": lo, "to_m": hi, "episodes": 0, "arrived": 0, "collisions": 0,
             "timeouts": 0} for lo, hi in zip(DISTANCE_EDGES, uppers, strict=True)]
    for result, trajectory in zip(ev.results, ev.trajectories, strict=True):
        distance = float(np.linalg.norm(trajectory.goal - trajectory.positions[0]))
        b = bins[max(0, bisect.bisect_right(DISTANCE_EDGES, distance) - 1)]
        b["episodes"] += 1
        b[_OUTCOME_KEYS[result.outcome]] += 1
    return merge_bins([bins])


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


def format_bins(bins: list[dict]) -> str:
    """'3-4 m 70 % (154), ..., >= 7 m 20 % (101)': success % (episodes) per non-empty bin."""
    return ", ".join(f"{bin_name(b)} {b['success_rate']:.0f} % ({b['episodes']})"
                     for b in bins if b["episodes"])


def bin_name(b: dict) -> str:
    return f"{b['from_m']:g}-{b['to_m']:g} m" if b["to_m"] is not None else f">= {b['from_m']:g} m"


def merge_causes(counts: list[dict]) -> dict[str, int]:
    """collision_causes of several evaluations summed (a missing cause counts 0)."""
    return {c: sum(x.get(c, 0) for x in counts) for c in CAUSES}
