"""docs/results.md from a results folder's small committed files, with rliable's statistics.

    python -m pdsac_learner.evaluation.report results/medium-paced2 [--out docs/results.md]
        [--readme README.md] [--reps 20000] [--no-figures] [--force]
        [--command "scripts/reproduce.sh ..."]

Reads, under the results folder (scripts/reproduce.sh's layout):
    eval/<world>/<method>/seed<N>/<stem>.json    each run's final policy on a protocol
        (stems: eval_<world> the paper's, navigation_<world>, navigation-noise_<world>)
    runs/<world>/<method>/seed<N>/eval/checkpoints[_<variant>]_<world>.csv   every kept
        checkpoint (pdsac_learner.evaluation.sweep)
and writes the report (default RESULTS/report.md), RESULTS/statistics.json (every number of
the report) and the figures in RESULTS/figures (performance profiles, success over updates
with CI bands). Tables: the paper's protocol next to the paper's numbers, the navigation
protocol with its lidar-noise column, and the verdict on each relation of the paper's ordering
(pdsac_learner.evaluation.stats: rule and intervals). A relation between methods with fewer
than stats.MIN_SEEDS seeds gets no verdict ("too few seeds"), and a single seed's number shows
no interval.

Runs scored with reproduce.sh --generalization (eval/.../generalization.json) add a "rooms
never seen" column: the mean success over the 20 held-out rooms, per training world.

--readme FILE replaces FILE's headline block, the lines between HEADLINE_BEGIN and HEADLINE_END
(markers in the file), with the headline table: per world and method the paper's number, ours
on the paper's protocol and on the navigation protocol, the seeds, and the verdicts; so the
README's table comes from the same committed files as the report.

statistics.json records the digest of what it was made from (cache.inputs_digest); when the
folder, the code, the libraries and --reps are unchanged it is reused instead of recomputed
(build_cached), with its figures; --force recomputes.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
from pathlib import Path

import numpy as np

from pdsac_learner.atomic import write_text_atomic
from pdsac_learner.evaluation import cache, generalization, generalization_md, stats, timing
from pdsac_learner.evaluation.headline import (  # noqa: F401 (HEADLINE_*: the markers)
    HEADLINE_BEGIN,
    HEADLINE_END,
    headline,
    replace_headline,
)
from pdsac_learner.evaluation.paper import (
    PAPER_NAMES,
    paper_row,
    seed_of,
    sorted_methods,
    sorted_worlds,
)
from pdsac_learner.evaluation.protocols import SWEEP_VARIANTS, result_stem

TABLE_VARIANTS = SWEEP_VARIANTS  # paper, navigation, navigation-noise


def final_scores(root: Path, variant: str) -> dict[str, dict[str, dict[int, float]]]:
    """{world: {method: {seed: success fraction}}} of the runs' final evaluations."""
    out: dict = {}
    for path in root.glob("eval/*/*/seed*/*.json"):
        world, method, seed = path.parents[2].name, path.parents[1].name, seed_of(path.parent)
        if seed is None or path.stem != result_stem(variant, world):
            continue
        doc = json.loads(path.read_text())
        out.setdefault(world, {}).setdefault(method, {})[seed] = (
            doc["summary"]["success_rate"] / 100.0)
    return out


def suite_scores(root: Path, item: str = generalization.HELDOUT
                 ) -> dict[str, dict[str, dict[int, float]]]:
    """{trained on: {method: {seed: fraction}}}: each run's success on one item of the
    generalisation suite (generalization.ITEMS: "env2/navigation", ...; by default the mean over
    the held-out rooms), from eval/<world>/<method>/seed<N>/generalization.json
    (pdsac_learner.evaluation.generalization; reproduce.sh --generalization), where a run has
    one and it has the item."""
    out: dict = {}
    for world, by_method in generalization.collect(root).items():
        for method, by_seed in by_method.items():
            for seed, run in by_seed.items():
                value = generalization.item_score(run, item)
                if value is not None:
                    out.setdefault(world, {}).setdefault(method, {})[seed] = value
    return out


def final_updates(root: Path) -> dict[str, dict[str, list[int]]]:
    """{world: {method: sorted update counts}} of the final evaluations (one per seed, usually
    all equal)."""
    out: dict = {}
    for path in root.glob("eval/*/*/seed*/*.json"):
        world, method = path.parents[2].name, path.parents[1].name
        if path.stem != result_stem("paper", world):
            continue
        updates = json.loads(path.read_text()).get("extra", {}).get("updates")
        if isinstance(updates, int):
            out.setdefault(world, {}).setdefault(method, set()).add(updates)
    for world, by_method in generalization.collect(root).items():  # runs with no paper room
        for method, by_seed in by_method.items():
            if method not in out.get(world, {}):
                found = {d["updates"] for d in by_seed.values() if isinstance(d.get("updates"), int)}
                if found:
                    out.setdefault(world, {})[method] = found
    return {w: {m: sorted(u) for m, u in ms.items()} for w, ms in out.items()}


def sweep_scores(root: Path, variant: str) -> dict[str, dict[int, dict[str, dict[int, float]]]]:
    """{world: {updates: {method: {seed: success fraction}}}} of every evaluated checkpoint."""
    out: dict = {}
    for path in root.glob("runs/*/*/seed*/eval/checkpoints_*.csv"):
        world, method, seed = path.parents[3].name, path.parents[2].name, seed_of(path.parents[1])
        name = (f"checkpoints_{world}" if variant == "paper"
                else f"checkpoints_{variant}_{world}")
        if seed is None or path.stem != name:
            continue
        with path.open(newline="") as f:
            for row in csv.DictReader(f):
                out.setdefault(world, {}).setdefault(int(row["updates"]), {}).setdefault(
                    method, {})[seed] = float(row["success_rate"]) / 100.0
    return out


def _arrays(by_method: dict[str, dict[int, float]]) -> dict[str, np.ndarray]:
    return {m: np.array([v for _, v in sorted(by_method[m].items())])
            for m in sorted_methods(by_method)}


def build(root: str | Path, reps: int = stats.REPS) -> dict:
    """Every number of the report: per variant and world, each method's seeds, mean and IQM
    with CIs, the relations with their verdicts, and the curves over updates."""
    root = Path(root)
    doc: dict = {"variants": {}, "updates": final_updates(root), "timing": timing.summary(root)}
    for variant in TABLE_VARIANTS:
        finals, sweeps = final_scores(root, variant), sweep_scores(root, variant)
        worlds = {}
        for world in sorted_worlds(set(finals) | set(sweeps)):
            scores = _arrays(finals.get(world, {}))
            entry = {"seeds": {m: sorted(finals[world][m]) for m in scores},
                     "scores": {m: v.tolist() for m, v in scores.items()}}
            if scores:
                entry["aggregates"] = {m: {k: i._asdict() for k, i in a.items()}
                                       for m, a in stats.aggregates(scores, reps).items()}
                entry["relations"] = [{**r, "poi": r["poi"]._asdict()}
                                      for r in stats.relations(scores, reps)]
            by_updates = {u: _arrays(c) for u, c in sweeps.get(world, {}).items()}
            if by_updates:
                entry["curve"] = {m: {"updates": u.tolist(), "iqm": c.tolist()}
                                  for m, (u, c) in stats.curve(by_updates, reps).items()}
                entry["at_updates"] = [  # every evaluated checkpoint: the ordering along the way
                    {"updates": u, "seeds": {m: len(v) for m, v in by_updates[u].items()},
                     "means": {m: a["mean"]._asdict()
                               for m, a in stats.aggregates(by_updates[u], reps).items()},
                     "relations": [{**r, "poi": r["poi"]._asdict()}
                                   for r in stats.relations(by_updates[u], reps)]}
                    for u in sorted(by_updates)]
            worlds[world] = entry
        doc["variants"][variant] = worlds
    heldout = {}
    for world, by_method in suite_scores(root).items():
        scores = _arrays(by_method)
        heldout[world] = {"seeds": {m: sorted(by_method[m]) for m in scores},
                          "scores": {m: v.tolist() for m, v in scores.items()},
                          "aggregates": {m: {k: i._asdict() for k, i in a.items()}
                                         for m, a in stats.aggregates(scores, reps).items()}}
    doc["heldout"] = heldout  # trained on `world`, scored on the rooms it never saw
    doc["generalization"] = generalization.statistics(root, reps)  # the whole suite, the claims
    return doc



def build_cached(root: str | Path, reps: int = stats.REPS, force: bool = False
                 ) -> tuple[dict, bool]:
    """build(root, reps) with "inputs" (cache.inputs_digest), or root/statistics.json when it
    was made from the same inputs (the folder's files, the code, the libraries, reps): True."""
    key = cache.inputs_digest(root, reps)
    old = None if force else cache.load(root, key)
    return (old, True) if old is not None else ({**build(root, reps), "inputs": key}, False)


def cached_figures(doc: dict, root: Path, reps: int, cached: bool) -> list[Path]:
    """write_figures into root/figures, unless doc came from the cache and every figure it
    lists is still there; doc["figures"] gets the PNGs' names (last: the same key order)."""
    paths = cache.figures_there(root, doc.pop("figures", None)) if cached else None
    if paths is None:
        paths = write_figures(doc, root / "figures", reps)
    doc["figures"] = [p.relative_to(root).as_posix() for p in paths]
    return paths


_ci = stats.percent


def _table_rows(worlds: dict, world: str):
    entry = worlds.get(world, {})
    for method in sorted_methods(entry.get("aggregates", {})):
        yield method, entry["seeds"][method], entry["aggregates"][method]


def _section(heading: str, head: list[str], rows: list[str]) -> list[str]:
    """A heading, its table's head and rows, and a blank line; nothing without rows."""
    return [heading, "", *head, *rows, ""] if rows else []


def _over_updates(v: dict, h: str) -> list[str]:
    """Per world and protocol, every evaluated checkpoint: each method's mean [CI] and the
    verdicts of the relations (the comparison at equal updates along the way)."""
    md = []
    for variant in TABLE_VARIANTS:
        for world in sorted_worlds(v.get(variant, {})):
            rows = v[variant][world].get("at_updates", [])
            if not rows:
                continue
            methods = sorted_methods({m for r in rows for m in r["means"]})
            relations = list(dict.fromkeys(x["relation"] for r in rows for x in r["relations"]))
            if not md:
                md += [f"{h} Over updates: every kept checkpoint", "",
                       "Mean success % over seeds [95 % CI] of each method's checkpoints at "
                       "equal updates, and the verdict of each relation there (same rule).", ""]
            md += [f"{world}, {variant} protocol:", "",
                   "| updates | " + " | ".join(PAPER_NAMES.get(m, m) for m in methods)
                   + "".join(f" | {r}" for r in relations) + " |",
                   "|---:|" + "---:|" * len(methods) + "---|" * len(relations)]
            for r in rows:
                verdicts = {x["relation"]: x["verdict"] for x in r["relations"]}
                md.append(f"| {r['updates']} | " + " | ".join(
                    _ci(r["means"].get(m), r["seeds"].get(m, 0)) for m in methods)
                    + "".join(f" | {verdicts.get(x, '-')}" for x in relations) + " |")
            md.append("")
    return md


def markdown(doc: dict, command: str = "", figures: list[Path] | None = None,
             md_dir: Path | None = None, depth: int = 0) -> str:
    """The report of one results folder; depth 1: its sections one level down and no title
    (a campaign's part of docs/results.md, pdsac_learner.evaluation.campaigns)."""
    v = doc["variants"]
    h = "#" * (2 + depth)
    md = [] if depth else ["# Results: the paper's question, with confidence intervals", ""]
    if command:
        md += [f"Made by `{command}`; regenerate this file from the committed results with "
               "`python -m pdsac_learner.evaluation.report RESULTS` (`make results` makes "
               "docs/results.md from every campaign).", ""]
    md += timing.cost_lines(doc.get("timing") or {})
    md += ["Success % over training seeds: the mean and the IQM (interquartile mean) with 95 % "
           "stratified bootstrap confidence intervals (rliable; docs/statistics.md). ", ""]
    paper = v.get("paper", {})
    rows = []
    for world in sorted_worlds(paper):
        for method, seeds, agg in _table_rows(paper, world):
            row = paper_row(world, method)
            rows.append(f"| {world} | {PAPER_NAMES.get(method, method)} | "
                        f"{', '.join(map(str, seeds))} | {_ci(agg['mean'], len(seeds))} | "
                        f"{_ci(agg['iqm'], len(seeds))} | "
                        f"{'-' if row is None else f'{row.success_rate:.2f}'} |")
    md += _section(f"{h} The paper's protocol, next to the paper", [
        "| world | method | seeds | mean success % [95 % CI] | IQM % [95 % CI] | paper % |",
        "|---|---|---|---:|---:|---:|"], rows)
    nav, noisy = v.get("navigation", {}), v.get("navigation-noise", {})
    rows = []
    for world in sorted_worlds(nav):
        for method, seeds, agg in _table_rows(nav, world):
            n = noisy.get(world, {}).get("aggregates", {}).get(method, {})
            k = len(seeds)
            rows.append(f"| {world} | {PAPER_NAMES.get(method, method)} | "
                        f"{', '.join(map(str, seeds))} | {_ci(agg['mean'], k)} | "
                        f"{_ci(agg['iqm'], k)} | {_ci(n.get('mean'), k)} | "
                        f"{_ci(n.get('iqm'), k)} |")
    md += _section(f"{h} The navigation protocol (100 episodes per world)", [
        "| world | method | seeds | mean success % [95 % CI] | IQM % [95 % CI] | "
        "lidar noise 0.02 m: mean % [CI] | noise: IQM % [CI] |",
        "|---|---|---|---:|---:|---:|---:|"], rows)
    if doc.get("generalization", {}).get("table"):
        md += [*generalization_md.markdown(doc["generalization"], h), ""]
    rows = []
    for variant in TABLE_VARIANTS:
        for world in sorted_worlds(v.get(variant, {})):
            for r in v[variant][world].get("relations", []):
                p, (a, b) = r["poi"], r["seeds"]
                rows.append(f"| {world} | {variant} | {r['relation']} | {a} vs {b} | "
                            f"{p['point']:.2f} [{p['low']:.2f}, {p['high']:.2f}] | "
                            f"{r['verdict']} |")
    md += _section(f"{h} Verdicts on the paper's ordering", [
        "P(better > worse): rliable's probability of improvement over seeds, with its 95 % "
        "CI; the rule (holds / refuted / inconclusive; too few seeds below "
        f"{stats.MIN_SEEDS} per method) is in docs/statistics.md.", "",
        "| world | protocol | relation | seeds | P(better > worse) [95 % CI] | verdict |",
        "|---|---|---|---|---:|---|"], rows)
    md += _over_updates(v, h)
    if figures:
        md += [f"{h} Figures", ""]
        base = md_dir or Path(".")
        for path in figures:
            if path.suffix == ".png":
                md.append(f"![{path.stem}]({os.path.relpath(path, base)})")
    return "\n".join(md) + "\n"


def write_figures(doc: dict, out_dir: Path, reps: int = stats.REPS) -> list[Path]:
    """Per world: the performance profile of each protocol's final scores and success (IQM)
    over updates with its CI band."""
    from pdsac_learner.evaluation.figures import plt, save_figure

    paths: list[Path] = []
    taus = np.linspace(0.0, 1.0, 101)
    worlds = sorted_worlds({w for ws in doc["variants"].values() for w in ws})
    for world in worlds:
        entries = {v: ws[world] for v, ws in doc["variants"].items() if world in ws}
        finals = {v: e for v, e in entries.items() if e.get("scores")}
        if finals:
            fig, axes = plt.subplots(1, len(finals), figsize=(4.5 * len(finals), 3.5),
                                     squeeze=False)
            for ax, (variant, e) in zip(axes[0], finals.items(), strict=True):
                dists, cis = stats.profile({m: np.array(s) for m, s in e["scores"].items()},
                                           taus, reps)
                for method in sorted_methods(dists):
                    line, = ax.plot(taus * 100, dists[method], label=PAPER_NAMES.get(method,
                                                                                      method))
                    ax.fill_between(taus * 100, cis[method][0], cis[method][1], alpha=0.2,
                                    color=line.get_color())
                ax.set(xlabel="success % threshold tau", ylabel="fraction of runs > tau",
                       title=f"{world}: {variant}", ylim=(-0.03, 1.03))
                ax.grid(alpha=0.3)
            axes[0][-1].legend(loc="upper right")
            fig.tight_layout()
            paths += [p for p in save_figure(fig, out_dir / f"profiles_{world}") if p.suffix == ".png"]
        curves = {v: e["curve"] for v, e in entries.items() if e.get("curve")}
        if curves:
            fig, axes = plt.subplots(1, len(curves), figsize=(4.5 * len(curves), 3.5),
                                     squeeze=False)
            for ax, (variant, c) in zip(axes[0], curves.items(), strict=True):
                for method in sorted_methods(c):
                    u = np.array(c[method]["updates"]) / 1000
                    point, low, high = (np.array(r) * 100 for r in c[method]["iqm"])
                    line, = ax.plot(u, point, "o-", ms=3, label=PAPER_NAMES.get(method, method))
                    ax.fill_between(u, low, high, alpha=0.2, color=line.get_color())
                ax.set(xlabel="learner updates (thousands)", ylabel="success % (IQM, 95 % CI)",
                       title=f"{world}: {variant}", ylim=(-3, 103))
                ax.grid(alpha=0.3)
            axes[0][-1].legend(loc="lower right")
            fig.tight_layout()
            paths += [p for p in save_figure(fig, out_dir / f"curves_ci_{world}") if p.suffix == ".png"]
    return paths


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="report", description=__doc__.split("\n\n")[0])
    parser.add_argument("results", type=Path, help="results folder (scripts/reproduce.sh)")
    parser.add_argument("--out", type=Path, help="markdown file (default RESULTS/report.md)")
    parser.add_argument("--reps", type=int, default=stats.REPS, help="bootstrap resamples")
    parser.add_argument("--no-figures", action="store_true")
    parser.add_argument("--force", action="store_true",
                        help="recompute even when statistics.json was made from the same inputs")
    parser.add_argument("--command", default="", help="the command line to cite")
    parser.add_argument("--readme", type=Path,
                        help="a markdown file whose headline block gets the headline table")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    root = args.results
    try:
        if not root.is_dir():
            raise ValueError(f"results folder {root} does not exist")
        if args.reps < 100:
            raise ValueError(f"--reps must be >= 100, got {args.reps}")
        readme_text = None
        if args.readme is not None:  # its markers are checked before the long part
            readme_text = args.readme.read_text()
            replace_headline(readme_text, "", str(args.readme))
        doc, cached = build_cached(root, args.reps, args.force)
        if not any(doc["variants"].values()) and not doc["generalization"]["table"]:
            raise ValueError(f"no evaluations in {root} (eval/<world>/<method>/seed<N>/*.json "
                             "or runs/.../eval/checkpoints_*.csv)")
        out = args.out or root / "report.md"
        doc["source"] = (f"`{root.as_posix()}/`, made by `{args.command}`" if args.command
                         else f"`{root.as_posix()}/`")
        readme = None
        if args.readme is not None:  # checked before anything is written
            readme = replace_headline(readme_text, headline(doc), str(args.readme))
        figures = [] if args.no_figures else cached_figures(doc, root, args.reps, cached)
        numbers = write_text_atomic(root / "statistics.json", json.dumps(doc, indent=1))
        write_text_atomic(out, markdown(doc, args.command, figures, out.parent))
        if readme is not None:
            write_text_atomic(args.readme, readme)
    except (OSError, ValueError, KeyError) as err:
        print(f"report: {' '.join(str(err).split())}", file=sys.stderr)
        return 2
    for path in (out, numbers, *figures, *([args.readme] if args.readme else [])):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
