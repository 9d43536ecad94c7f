"""docs/results.md and the README's headline table from every campaign (results folder) a
campaigns file lists: `make results`.

    python -m pdsac_learner.evaluation.campaigns results/campaigns.yaml [--out docs/results.md]
        [--readme README.md] [--reps 2000] [--no-figures]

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
      judged like the paper's relations (stats.improvement, stats.verdict) on each protocol's
      final evaluations, and on the held-out rooms' mean success (HELDOUT) where either side's
      runs have a generalization.json; written to comparisons.json beside the file, into
      docs/results.md, and as one verdict line each under the README's table.
Per campaign it writes what `pdsac_learner.evaluation.report FOLDER` writes beside the folder's
runs (report.md citing the campaign's commands, statistics.json, the figures), then docs/results.md (every campaign's report, one section
each) and the README's block between headline.HEADLINE_BEGIN and HEADLINE_END
(headline.headline over every campaign). Bad input (a missing folder or key, no markers in the
README) is found before anything is written: one line, exit 2.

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
from pdsac_learner.evaluation import report, stats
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


@dataclass(frozen=True)
class Comparison:
    title: str
    better: Side
    worse: Side
    strict: bool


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
            sides.append(Side(folder, side["world"], side["method"],
                              str(side.get("name") or f"{side['method']} ({side['folder']})")))
        strict = item.get("strict", True)
        if not isinstance(strict, bool):
            raise ValueError(f"{where}: `strict` must be true or false")
        out.append(Comparison(item["title"], *sides, strict))
    return out


HELDOUT = "heldout"  # the comparison's variant of the held-out rooms (issue 22)


def side_scores(side: Side, variant: str) -> dict[int, float]:
    """{seed: success fraction} of one side's runs on a protocol, or on the held-out rooms."""
    table = (report.heldout_scores(side.folder) if variant == HELDOUT
             else report.final_scores(side.folder, variant))
    return table.get(side.world, {}).get(side.method, {})


def compare(c: Comparison, reps: int) -> dict:
    """Per protocol and HELDOUT that either side has runs on: each side's seeds and mean [CI],
    P(better > worse) [CI] and the verdict (one side without runs: the seeds only)."""
    import numpy as np

    out = {"title": c.title, "relation": f"{c.better.name} {'>' if c.strict else '>='} "
           f"{c.worse.name}", "variants": {}}
    for variant in (*report.TABLE_VARIANTS, HELDOUT):
        scores = [side_scores(s, variant) for s in (c.better, c.worse)]
        if not any(scores):
            continue  # neither side scored on it (e.g. no generalisation suite): no row
        entry: dict = {"seeds": [sorted(x) for x in scores]}
        if all(scores):
            a, b = (np.array([v for _, v in sorted(x.items())]) for x in scores)
            means = stats.aggregates({"better": a, "worse": b}, reps)
            poi = stats.improvement(a, b, reps)
            entry.update({"means": [means[k]["mean"]._asdict() for k in ("better", "worse")],
                          "poi": poi._asdict(),
                          "verdict": stats.verdict(poi, c.strict, (len(a), len(b)))})
        out["variants"][variant] = entry
    return out


def comparisons_markdown(results: list[dict]) -> list[str]:
    if not results:
        return []
    md = ["## Comparisons across campaigns", "",
          "Final evaluations of two sets of runs, judged like the paper's relations "
          "(docs/statistics.md).", "",
          "| comparison | protocol | seeds | better: mean % [CI] | worse: mean % [CI] | "
          "P(better > worse) [CI] | verdict |", "|---|---|---|---:|---:|---:|---|"]
    for r in results:
        for key, e in r["variants"].items():
            variant = "held-out rooms" if key == HELDOUT else key
            seeds = " vs ".join(str(len(s)) for s in e["seeds"])
            if "poi" not in e:
                md.append(f"| {r['title']}: {r['relation']} | {variant} | {seeds} | - | - | - "
                          "| no runs yet |")
                continue
            p = e["poi"]
            md.append(f"| {r['title']}: {r['relation']} | {variant} | {seeds} | "
                      f"{stats.percent(e['means'][0], len(e['seeds'][0]))} | "
                      f"{stats.percent(e['means'][1], len(e['seeds'][1]))} | "
                      f"{p['point']:.2f} [{p['low']:.2f}, {p['high']:.2f}] | {e['verdict']} |")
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
        in_headline, parts, written = [], [], []  # in_headline: the README table's docs
        for c in campaigns:
            doc = report.build(c.folder, args.reps)
            name = os.path.relpath(c.folder).replace(os.sep, "/")
            doc["source"] = f"`{name}/`" + (f", made by {_made_by(c.commands)}"
                                            if c.commands else "")
            if c.label:
                doc["label"] = c.label
            if c.headline:
                in_headline.append(doc)
            figures = ([] if args.no_figures
                       else report.write_figures(doc, c.folder / "figures", args.reps))
            # The folder's own report too, so that it never lags its statistics.json.
            written += [write_text_atomic(c.folder / "statistics.json",
                                          json.dumps(doc, indent=1)), *figures,
                        write_text_atomic(c.folder / "report.md", report.markdown(
                            doc, "` and `".join(c.commands), figures, c.folder))]
            made = (f"Made by {_made_by(c.commands)}, in `{name}/`." if c.commands
                    else f"In `{name}/`.")
            parts += [f"## {c.title}", "", made, "",
                      report.markdown(doc, "", figures, args.out.parent, depth=1)]
        compared = [compare(c, args.reps) for c in comparisons]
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
    return 0


if __name__ == "__main__":
    sys.exit(main())
