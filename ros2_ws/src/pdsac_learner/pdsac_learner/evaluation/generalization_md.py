"""The "rooms never seen" section of docs/results.md (pdsac_learner.evaluation.report) from
generalization.statistics: every suite item per training world and method, the held-out (or
confirmation) rooms' outcomes by distance, passage and collision cause, then issue 22's claims.

API: markdown(statistics, heading="##") -> list of lines.
"""

from __future__ import annotations

from pdsac_learner.evaluation import outcomes
from pdsac_learner.evaluation.generalization import GENERATED, HELDOUT, ITEMS, PAPER_WORLDS
from pdsac_learner.evaluation.outcomes import bin_name


def markdown(statistics: dict, heading: str = "##") -> list[str]:
    """The "rooms never seen" section (a markdown heading of level `heading`): every suite
    item per training world and method, then the claims."""
    from pdsac_learner.evaluation.stats import NAMES
    from pdsac_learner.evaluation.stats import percent as _cell

    worlds_first = (*PAPER_WORLDS, GENERATED)
    by_world = lambda w: (worlds_first.index(w) if w in worlds_first else 9, w)  # noqa: E731
    by_method = lambda m: (list(NAMES).index(m) if m in NAMES else 9, m)  # noqa: E731

    table = statistics.get("table", {})
    if not table:
        return []
    items = [i for i in ITEMS if any(i in e["means"] for ms in table.values()
                                     for e in ms.values())]
    sets = {e.get("room_set", HELDOUT) for ms in table.values() for e in ms.values()}
    rooms = "confirmation" if sets == {"confirm"} else "held-out"  # generalization.ROOM_SET_NAMES
    heads = [(f"{rooms} rooms (mean)" if i == HELDOUT else i.replace("/", ", ")) for i in items]
    md = [f"{heading} Rooms never seen: the generalisation suite (issue 22)", "",
          "Each run's final policy on the paper's rooms, env 2 with its pillars moved "
          f"(env2_moved) and the 20 {rooms} rooms (navigation protocol, 100 episodes each); "
          "mean success % over training seeds [95 % CI] (docs/worlds.md). \"trained on "
          f"{GENERATED}\": a fresh generated room per episode.", "",
          "| trained on | method | seeds | " + " | ".join(heads) + " |",
          "|---|---|---|" + "---:|" * len(items)]
    for world in sorted(table, key=by_world):
        for method in sorted(table[world], key=by_method):
            e = table[world][method]
            cells = [_cell(e["means"].get(i), len(e["scores"].get(i, []))) for i in items]
            md.append(f"| {world} | {NAMES.get(method, method)} | "
                      f"{', '.join(map(str, e['seeds']))} | " + " | ".join(cells) + " |")
    tables = (
        ("heldout_by_distance", outcomes.CAUSES, "Held-out success by the straight start-goal "
         "distance, success % (episodes), and the held-out collisions by cause, % of the "
         "collisions (altitude: outside [z_min, z_max]; scan: an obstacle in the horizontal "
         "scan; contact: a shape the scan does not see); pooled over the 20 rooms and the seeds."),
        ("heldout_by_passage", (), "Held-out success by the widest passage of the episode's "
         "way, success % (episodes): the largest clearance (m) at which start and goal connect "
         "through cells that far from every obstacle (navigation.widest_passage; a drone nearer "
         "than 0.65 m to an obstacle has collided, so 0.7-0.9 m is a gap of 1.4-1.8 m); pooled "
         "over the 20 rooms and the seeds that were scored with it."))
    for key, causes_too, text in tables:
        rows = [(w, m, table[w][m]) for w in sorted(table, key=by_world)
                for m in sorted(table[w], key=by_method) if table[w][m].get(key)]
        if not rows:
            continue
        names = ([bin_name(b) for b in rows[0][2][key]]
                 + [f"collisions: {c}" for c in causes_too])
        md += ["", text, "", "| trained on | method | " + " | ".join(names) + " |",
               "|---|---|" + "---:|" * len(names)]
        for world, method, e in rows:
            cells = [f"{b['success_rate']:.1f} ({b['episodes']})" if b["episodes"] else "-"
                     for b in e[key]]
            causes = e.get("heldout_collision_causes") or {}
            total = sum(causes.values())
            cells += [f"{100.0 * causes[c] / total:.0f} ({causes[c]})" if total else "-"
                      for c in causes_too]
            md.append(f"| {world} | {NAMES.get(method, method)} | " + " | ".join(cells) + " |")
    if statistics.get("claims"):
        md += ["", "Issue 22's claims (holds: the whole 95 % CI meets the bound; refuted: none "
               "of it; docs/statistics.md):", "",
               "| claim | seeds | estimate % [95 % CI] | verdict |", "|---|---|---:|---|"]
        for c in statistics["claims"]:
            seeds = " vs ".join(map(str, c["seeds"]))
            md.append(f"| {c['claim']} | {seeds} | {c['quantity']} "
                      f"{_cell(c['interval'], min(c['seeds']))} | {c['verdict']} |")
    return md
