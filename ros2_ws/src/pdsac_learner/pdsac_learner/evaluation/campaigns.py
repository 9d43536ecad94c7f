"""docs/results.md and the README's headline table from every campaign (results folder) a
campaigns file lists: `make results`.

    python -m pdsac_learner.evaluation.campaigns results/campaigns.yaml [--out docs/results.md]
        [--readme README.md] [--reps 2000] [--no-figures] [--force]

The campaigns file (results/campaigns.yaml; YAML):
    campaigns:                 in the order docs/results.md and the README show them
      - folder: medium-paced2  a scripts/reproduce.sh results folder, relative to the file
        title: ...             its section heading in docs/results.md
        label: 30k updates     (optional) names it in the README's verdict lines
        commands: [...]        the reproduce.sh command lines that made it (cited; a folder
                               may take several, e.g. other worlds and methods into one folder)
        headline: false        (optional, default true) false: a setting's campaign, in
                               docs/results.md and in comparisons but not a row of the README's
                               table (whose rows are the default settings)
    comparisons:               (optional) a relation between runs of two campaigns, e.g. one
      - title: ...             setting against another (the vertical rangefinders)
        better: {folder: F, world: W, method: M, name: shown as}
        worse: {folder: F, world: W, method: M, name: shown as}
        strict: true           ">" (default) or ">=" (false)
        max_loss: 5            (optional, points) instead: "better loses at most 5 points to
                               worse", judged from the CI of mean(worse) - mean(better)
                               (stats.mean_difference, stats.bound_verdict)
      judged like the paper's relations (stats.improvement, stats.verdict) on each protocol's
      final evaluations, and on the held-out rooms' mean success (HELDOUT) where either side's
      runs have a generalization.json (a side trained on world random: on HELDOUT alone);
      written to comparisons.json beside the file (each with "headline": whether its better
      side is a headline campaign's) and into docs/results.md; under the README's table one
      verdict line each for those whose better side is a headline campaign's (a setting's
      campaign, headline: false, is counted there, its lines in docs/results.md).
      A side may add `scored_in: R` (a paper room): its runs, trained in W, are scored by
      their generalisation suite's entries for R (generalization.json; paper and navigation
      protocols), and the comparison is made in R alone (e.g. runs trained on generated rooms
      against runs trained in env 2, both in env 2: issue 22's "loses at most 5 points").
Per campaign it writes what `pdsac_learner.evaluation.report FOLDER` writes beside the folder's
runs (report.md citing the campaign's commands, statistics.json, the figures), then docs/results.md (every campaign's report, one section
each) and the README's block between headline.HEADLINE_BEGIN and HEADLINE_END
(headline.headline over every campaign). Bad input (a missing folder or key, no markers in the
README) is found before anything is written: one line, exit 2. A folder whose statistics.json
was made from the same inputs (report.build_cached: its files, the code, the libraries, --reps)
is not recomputed, nor are its figures redrawn; --force recomputes every folder.

API: load(path) -> [Campaign], load_comparisons(path) -> [Comparison], side_scores(side,
variant) -> {seed: success} (what a comparison judges), compare(comparison, reps) -> dict.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path

from pdsac_learner.atomic import write_text_atomic
from pdsac_learner.evaluation import generalization, report, stats
from pdsac_learner.evaluation.headline import headline, replace_headline

TITLE = "# Results: the paper's question, with confidence intervals"


@dataclass(frozen=True)
class Campaign:
    folder: Path
    title: str
    label: str
    commands: tuple[str, ...]
    headline: bool = True


def _read(path: Path):
    import yaml

    try:
        return yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        raise ValueError(f"{path}: not YAML ({' '.join(str(err).split())})") from err


def load(path: Path, data=None) -> list[Campaign]:
    """The campaigns of a campaigns file (ValueError naming the file and entry when bad);
    data: the file already parsed."""
    data = _read(path) if data is None else data
    items = data.get("campaigns") if isinstance(data, dict) else None
    if not isinstance(items, list) or not items:
        raise ValueError(f"{path}: needs a non-empty list `campaigns:`")
    out = []
    for i, item in enumerate(items):
        where = f"{path}: campaigns[{i}]"
        if not isinstance(item, dict):
            raise ValueError(f"{where} is not a mapping")
        unknown = set(item) - {"folder", "title", "label", "commands", "headline"}
        if unknown:
            raise ValueError(f"{where}: unknown key {sorted(unknown)[0]!r}")
        for key in ("folder", "title"):
            if not isinstance(item.get(key), str) or not item[key].strip():
                raise ValueError(f"{where}: `{key}` must be a non-empty string")
        commands = item.get("commands", [])
        if not isinstance(commands, list) or not all(isinstance(c, str) for c in commands):
            raise ValueError(f"{where}: `commands` must be a list of strings")
        if not isinstance(item.get("headline", True), bool):
            raise ValueError(f"{where}: `headline` must be true or false")
        folder = path.parent / item["folder"]
        if not folder.is_dir():
            raise ValueError(f"{where}: results folder {folder} does not exist")
        out.append(Campaign(folder, item["title"].strip(), str(item.get("label", "")).strip(),
                            tuple(" ".join(c.split()) for c in commands),
                            item.get("headline", True)))
    return out


@dataclass(frozen=True)
class Side:
    folder: Path
    world: str
    method: str
    name: str
    scored_in: str = ""  # a paper room the runs are scored in by their generalisation suite


@dataclass(frozen=True)
class Comparison:
    title: str
    better: Side
    worse: Side
    strict: bool
    max_loss: float | None = None  # points: "better loses at most max_loss points to worse"

    @property
    def relation(self) -> str:
        if self.max_loss is not None:
            return (f"{self.better.name} loses at most {self.max_loss:g} points to "
                    f"{self.worse.name}")
        return f"{self.better.name} {'>' if self.strict else '>='} {self.worse.name}"

    @property
    def variants(self) -> tuple[str, ...]:
        """What it is judged on: every protocol and the held-out rooms, or, with a side
        scored_in a room, the protocols of the generalisation suite; a side trained on generated
        rooms has no room of its own to run the protocols in: the held-out rooms alone."""
        if self.better.scored_in or self.worse.scored_in:
            return generalization.PROTOCOLS
        if generalization.GENERATED in (self.better.world, self.worse.world):
            return (HELDOUT,)
        return (*report.TABLE_VARIANTS, HELDOUT)


def load_comparisons(path: Path, data=None) -> list[Comparison]:
    """The comparisons of a campaigns file (none without the key); ValueError when bad."""
    data = (_read(path) if data is None else data) or {}
    items = data.get("comparisons", []) if isinstance(data, dict) else []
    if not isinstance(items, list):
        raise ValueError(f"{path}: `comparisons` must be a list")
    out = []
    for i, item in enumerate(items):
        where = f"{path}: comparisons[{i}]"
        if not isinstance(item, dict) or not isinstance(item.get("title"), str):
            raise ValueError(f"{where}: needs a `title`")
        sides = []
        for key in ("better", "worse"):
            side = item.get(key)
            if not isinstance(side, dict) or not all(isinstance(side.get(k), str) and side[k]
                                                     for k in ("folder", "world", "method")):
                raise ValueError(f"{where}: `{key}` needs folder, world and method")
            folder = path.parent / side["folder"]
            if not folder.is_dir():
                raise ValueError(f"{where}: results folder {folder} does not exist")
            unknown = set(side) - {"folder", "world", "method", "name", "scored_in"}
            if unknown:
                raise ValueError(f"{where}: `{key}` has an unknown key {sorted(unknown)[0]!r}")
            scored_in = side.get("scored_in", "")
            if scored_in and scored_in not in generalization.PAPER_WORLDS:
                raise ValueError(f"{where}: `{key}`'s scored_in must be one of "
                                 f"{', '.join(generalization.PAPER_WORLDS)}, got {scored_in!r}")
            sides.append(Side(folder, side["world"], side["method"],
                              str(side.get("name") or f"{side['method']} ({side['folder']})"),
                              scored_in))
        strict = item.get("strict", True)
        if not isinstance(strict, bool):
            raise ValueError(f"{where}: `strict` must be true or false")
        max_loss = item.get("max_loss")
        if max_loss is not None and (isinstance(max_loss, bool) or not isinstance(
                max_loss, int | float) or not 0 <= max_loss <= 100):
            raise ValueError(f"{where}: `max_loss` must be a number of points in [0, 100], "
                             f"got {max_loss!r}")
        if max_loss is not None and "strict" in item:
            raise ValueError(f"{where}: `max_loss` and `strict` exclude each other")
        rooms = {s.scored_in or s.world for s in sides}
        if any(s.scored_in for s in sides) and len(rooms) != 1:
            raise ValueError(f"{where}: both sides must be scored in the same room, got "
                             f"{' and '.join(sorted(rooms))}")
        out.append(Comparison(item["title"], *sides, strict,
                              None if max_loss is None else float(max_loss)))
    return out


HELDOUT = "heldout"  # the comparison's variant of the held-out rooms (issue 22)


def side_scores(side: Side, variant: str) -> dict[int, float]:
    """{seed: success fraction} of one side's runs on a protocol (in its scored_in room: the
    generalisation suite's entry), or on the held-out rooms."""
    if variant == HELDOUT:
        table = report.suite_scores(side.folder)
    elif side.scored_in:
        table = report.suite_scores(side.folder, f"{side.scored_in}/{variant}")
    else:
        table = report.final_scores(side.folder, variant)
    return table.get(side.world, {}).get(side.method, {})


def compare(c: Comparison, reps: int) -> dict:
    """Per protocol and HELDOUT that either side has runs on (c.variants): each side's seeds
    and mean [CI], P(better > worse) [CI] and the verdict, or with max_loss the loss
    (mean(worse) - mean(better)) [CI] and its verdict (one side without runs: the seeds only)."""
    import numpy as np

    out = {"title": c.title, "relation": c.relation, "variants": {}}
    if c.max_loss is not None:
        out["max_loss"] = c.max_loss
    for variant in c.variants:
        scores = [side_scores(s, variant) for s in (c.better, c.worse)]
        if not any(scores):
            continue  # neither side scored on it (e.g. no generalisation suite): no row
        if variant == HELDOUT and all(scores):
            sets = [generalization.room_set_of(generalization.collect(s.folder).get(
                s.world, {}).get(s.method, {})) for s in (c.better, c.worse)]
            if sets[0] != sets[1]:  # held-out against confirmation rooms: not one measure
                raise ValueError(f"comparison {c.title!r}: its sides were scored on other "
                                 f"room sets ({' / '.join(sets)})")
        entry: dict = {"seeds": [sorted(x) for x in scores]}
        if all(scores):
            a, b = (np.array([v for _, v in sorted(x.items())]) for x in scores)
            means = stats.aggregates({"better": a, "worse": b}, reps)
            entry["means"] = [means[k]["mean"]._asdict() for k in ("better", "worse")]
            if c.max_loss is None:
                poi = stats.improvement(a, b, reps)
                entry.update(poi=poi._asdict(),
                             verdict=stats.verdict(poi, c.strict, (len(a), len(b))))
            else:
                loss = stats.mean_difference(b, a, reps)
                entry.update(loss=loss._asdict(), verdict=stats.bound_verdict(
                    loss, c.max_loss / 100, True, (len(a), len(b))))
        out["variants"][variant] = entry
    return out


def comparisons_markdown(results: list[dict]) -> list[str]:
    if not results:
        return []
    md = ["## Comparisons across campaigns", "",
          "Final evaluations of two sets of runs, judged like the paper's relations "
          "(docs/statistics.md).", "",
          "| comparison | protocol | seeds | better: mean % [CI] | worse: mean % [CI] | "
          "P(better > worse) [CI], or the loss (points) [CI] | verdict |",
          "|---|---|---|---:|---:|---:|---|"]
    for r in results:
        for key, e in r["variants"].items():
            variant = "held-out rooms" if key == HELDOUT else key
            seeds = " vs ".join(str(len(s)) for s in e["seeds"])
            if "verdict" not in e:
                md.append(f"| {r['title']}: {r['relation']} | {variant} | {seeds} | - | - | - "
                          "| no runs yet |")
                continue
            if "loss" in e:
                x = e["loss"]
                judged = (f"loss {100 * x['point']:.1f} [{100 * x['low']:.1f}, "
                          f"{100 * x['high']:.1f}]")
            else:
                x = e["poi"]
                judged = f"{x['point']:.2f} [{x['low']:.2f}, {x['high']:.2f}]"
            md.append(f"| {r['title']}: {r['relation']} | {variant} | {seeds} | "
                      f"{stats.percent(e['means'][0], len(e['seeds'][0]))} | "
                      f"{stats.percent(e['means'][1], len(e['seeds'][1]))} | "
                      f"{judged} | {e['verdict']} |")
    return md + [""]


def _made_by(commands: tuple[str, ...]) -> str:
    return " and ".join(f"`{c}`" for c in commands)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="campaigns", description=__doc__.split("\n\n")[0])
    parser.add_argument("campaigns", type=Path, help="campaigns file (results/campaigns.yaml)")
    parser.add_argument("--out", type=Path, default=Path("docs/results.md"))
    parser.add_argument("--readme", type=Path, help="a markdown file with the headline markers")
    parser.add_argument("--reps", type=int, default=stats.REPS, help="bootstrap resamples")
    parser.add_argument("--no-figures", action="store_true")
    parser.add_argument("--force", action="store_true", help="recompute every folder, even one "
                        "whose statistics.json was made from the same inputs")
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        if args.reps < 100:
            raise ValueError(f"--reps must be >= 100, got {args.reps}")
        data = _read(args.campaigns)  # parsed once for both parts
        campaigns = load(args.campaigns, data)
        comparisons = load_comparisons(args.campaigns, data)
        readme_text = None
        if args.readme is not None:
            readme_text = args.readme.read_text()
            replace_headline(readme_text, "", str(args.readme))
        reused = 0  # folders whose statistics.json was made from the same inputs
        in_headline, parts, written = [], [], []  # in_headline: the README table's docs
        for c in campaigns:
            doc, cached = report.build_cached(c.folder, args.reps, args.force)
            reused += cached
            figures = ([] if args.no_figures
                       else report.cached_figures(doc, c.folder, args.reps, cached))
            name = os.path.relpath(c.folder).replace(os.sep, "/")
            doc["source"] = f"`{name}/`" + (f", made by {_made_by(c.commands)}"
                                            if c.commands else "")
            if c.label:
                doc["label"] = c.label
            # The table's first column: rows of two campaigns can otherwise read the same.
            doc["campaign"] = os.path.relpath(c.folder, args.campaigns.parent).replace(os.sep, "/")
            if c.headline:
                in_headline.append(doc)
            # The folder's own report too, so that it never lags its statistics.json.
            written += [write_text_atomic(c.folder / "statistics.json",
                                          json.dumps(doc, indent=1)), *figures,
                        write_text_atomic(c.folder / "report.md", report.markdown(
                            doc, "` and `".join(c.commands), figures, c.folder))]
            made = (f"Made by {_made_by(c.commands)}, in `{name}/`." if c.commands
                    else f"In `{name}/`.")
            parts += [f"## {c.title}", "", made, "",
                      report.markdown(doc, "", figures, args.out.parent, depth=1)]
        front = {c.folder for c in campaigns if c.headline}
        compared = [{**compare(c, args.reps), "headline": c.better.folder in front}
                    for c in comparisons]
        if compared:
            written.append(write_text_atomic(args.campaigns.parent / "comparisons.json",
                                             json.dumps(compared, indent=1)))
        parts += comparisons_markdown(compared)
        md = [TITLE, "", f"Generated by `make results` (`python -m "
              f"pdsac_learner.evaluation.campaigns {args.campaigns.as_posix()}`) from the "
              "committed results of each campaign below; every number is in its folder's "
              "statistics.json.", "", *parts]
        written.append(write_text_atomic(args.out, "\n".join(md)))
        if readme_text is not None:
            written.append(write_text_atomic(args.readme, replace_headline(
                readme_text, headline(in_headline, compared), str(args.readme))))
    except (OSError, ValueError, KeyError) as err:
        print(f"campaigns: {' '.join(str(err).split())}", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    print(f"campaigns: {len(campaigns) - reused} folder(s) computed, {reused} unchanged "
          "(their statistics.json reused; --force recomputes)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
