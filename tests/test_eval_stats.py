"""Statistics over seeds (rliable) on synthetic scores with known answers, the verdict rule, and
the report built from a results folder's small files."""

from __future__ import annotations

import csv
import json
import re
import subprocess
import sys

import numpy as np
import pytest
from pdsac_learner.evaluation import report, stats
from pdsac_learner.evaluation.stats import Interval, verdict

REPS = 2000  # enough for the known cases; the report's default is stats.REPS


def test_mean_and_iqm_with_intervals_on_a_known_case():
    scores = {"a": np.array([0.0, 0.1, 0.2, 0.3, 1.0]), "b": np.full(5, 0.5)}
    est = stats.aggregates(scores, REPS)
    assert est["a"]["mean"].point == pytest.approx(0.32)
    assert est["a"]["iqm"].point == pytest.approx(0.2)  # the middle three of five
    assert 0.0 <= est["a"]["mean"].low < 0.32 < est["a"]["mean"].high <= 1.0
    assert est["b"]["mean"] == Interval(0.5, 0.5, 0.5)  # no spread, no interval
    again = stats.aggregates(scores, REPS)
    assert again == est  # a fixed random state: a report regenerates to the same digits


def test_probability_of_improvement_counts_pairs_and_half_ties():
    # pairs (1,0) (1,2) (2,0) (2,2) (3,0) (3,2): wins 1 + 0 + 1 + 0.5 + 1 + 1 = 4.5 of 6
    assert stats.improvement([1, 2, 3], [0, 2], REPS).point == pytest.approx(0.75)
    assert stats.improvement([1, 1, 1], [0, 0, 0], REPS) == Interval(1.0, 1.0, 1.0)
    assert stats.improvement([0.5] * 5, [0.5] * 5, REPS) == Interval(0.5, 0.5, 0.5)


@pytest.mark.parametrize("interval, strict, expected", [
    (Interval(0.9, 0.6, 1.0), True, "holds"),
    (Interval(0.9, 0.6, 1.0), False, "holds"),
    (Interval(0.5, 0.5, 0.5), False, "holds"),  # a tie in every resample: >= holds
    (Interval(0.5, 0.5, 0.5), True, "refuted"),  # ... and > never does
    (Interval(0.2, 0.0, 0.45), False, "refuted"),
    (Interval(0.4, 0.1, 0.5), True, "refuted"),
    (Interval(0.4, 0.1, 0.5), False, "inconclusive"),
    (Interval(0.6, 0.3, 0.9), True, "inconclusive"),
    (Interval(0.6, 0.5, 0.9), True, "inconclusive"),
])  # fmt: skip
def test_verdict_rule(interval, strict, expected):
    assert verdict(interval, strict) == expected
    # Below three seeds of either method no interval is trusted, however certain it looks.
    assert verdict(interval, strict, (1, 5)) == verdict(interval, strict, (2, 2)) == \
        "too few seeds"


def test_one_or_two_seeds_get_no_verdict():
    scores = {"pdsac-p": np.ones(1), "pdsac": np.zeros(1), "sac-p": np.ones(2), "sac": np.zeros(2)}
    out = {r["relation"]: (r["verdict"], r["seeds"]) for r in stats.relations(scores, 200)}
    assert out == {"PDSAC-P >= PDSAC": ("too few seeds", [1, 1]),
                   "PDSAC > SAC-P": ("too few seeds", [1, 2]),
                   "SAC-P >= SAC": ("too few seeds", [2, 2]),
                   "PDSAC-P > SAC": ("too few seeds", [1, 2])}


@pytest.mark.slow  # rliable bootstraps in subprocesses: ~20 s of CPU each
def test_relations_follow_the_papers_ordering():
    scores = {"pdsac-p": np.ones(5), "pdsac": np.ones(5), "sac-p": np.array([0, .25, 0, .5, 0]),
              "sac": np.array([0.0, 0.5, 0.25, 0.0, 0.0])}
    out = {r["relation"]: r["verdict"] for r in stats.relations(scores, REPS)}
    assert out == {"PDSAC-P >= PDSAC": "holds", "PDSAC > SAC-P": "holds",
                   "SAC-P >= SAC": "inconclusive", "PDSAC-P > SAC": "holds"}
    assert [r["relation"] for r in stats.relations({"sac": np.ones(2)}, REPS)] == []


def test_performance_profile_is_the_fraction_of_runs_above_tau():
    dists, cis = stats.profile({"m": np.array([0.2, 0.6, 1.0, 1.0])}, np.array([0.0, 0.5, 0.9]),
                               REPS)
    np.testing.assert_allclose(dists["m"], [1.0, 0.75, 0.5])
    assert cis["m"].shape == (2, 3) and np.all(cis["m"][0] <= dists["m"] + 1e-12)


def _fake_results(root):
    """Two methods, three seeds, both protocols: PDSAC-P always 90-100 %, SAC 0-10 %."""
    for method, base in (("pdsac-p", 90.0), ("sac", 0.0)):
        for seed in range(3):
            folder = root / "eval" / "env2" / method / f"seed{seed}"
            folder.mkdir(parents=True)
            for stem, extra in (("eval_env2", 0.0), ("navigation_env2", 5.0),
                                ("navigation-noise_env2", 2.0)):
                s = {"success_rate": base + extra + seed, "trials": 100}
                (folder / f"{stem}.json").write_text(json.dumps({"summary": s}))
            run = root / "runs" / "env2" / method / f"seed{seed}" / "eval"
            run.mkdir(parents=True)
            for name in ("checkpoints_env2.csv", "checkpoints_navigation_env2.csv"):
                with (run / name).open("w", newline="") as f:
                    w = csv.writer(f)
                    w.writerow(["checkpoint", "updates", "success_rate"])
                    w.writerows([["a", 10000, base / 2 + seed], ["b", 20000, base + seed]])


@pytest.mark.slow  # rliable bootstraps in subprocesses: ~20 s of CPU each
def test_report_from_a_results_folder(tmp_path):
    _fake_results(tmp_path)
    (tmp_path / "timing.csv").write_text(
        "world,method,seed,stage,updates,seconds\n"
        "env2,sac,0,train,30000,600\nenv2,sac,0,evaluate,30000,60\n"
        "env2,sac,1,train,20000,300\nenv2,sac,1,train,30000,240\n"  # resumed: both parts
        "env2,pdsac-p,0,train,30000,1200\nenv2,pdsac-p,0,checkpoints,30000,120\nenv2,sac,2,tr")
    out = tmp_path / "docs" / "results.md"
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.report",
                           str(tmp_path), "--out", str(out), "--reps", "500",
                           "--command", "scripts/reproduce.sh --seeds 0,1,2"],
                          capture_output=True, text=True, timeout=170)
    assert proc.returncode == 0, proc.stderr
    md = out.read_text()
    # Paper protocol: PDSAC-P seeds 90, 91, 92 -> mean 91; the paper's 100.00 beside it.
    assert "| env2 | PDSAC-P | 0, 1, 2 | 91.0 [90.0, 92.0] | 91.0 [90.0, 92.0] | 100.00 |" in md
    assert "| env2 | SAC | 0, 1, 2 | 1.0 [0.0, 2.0] |" in md
    # Navigation with its noise column: 95-97 % and 92-94 %.
    assert "| env2 | PDSAC-P | 0, 1, 2 | 96.0 [95.0, 97.0] | 96.0 [95.0, 97.0] | " \
        "93.0 [92.0, 94.0] | 93.0 [92.0, 94.0] |" in md
    for variant in ("paper", "navigation", "navigation-noise"):
        assert f"| env2 | {variant} | PDSAC-P > SAC | 3 vs 3 | 1.00 [1.00, 1.00] | holds |" in md
    assert "scripts/reproduce.sh --seeds 0,1,2" in md
    assert "Cost here (timing.csv): 3 runs, 39 min of training (9-20 min a run, median 10) and " \
           "3 min of evaluation" in md
    # Every checkpoint at equal updates, with the verdict there: 0-2 % against 45-47 % at 10k.
    over = md[md.index("## Over updates"):]
    assert "env2, navigation protocol:\n\n| updates | SAC | PDSAC-P | PDSAC-P > SAC |" in over
    assert "| 10000 | 1.0 [0.0, 2.0] | 46.0 [45.0, 47.0] | holds |" in over
    assert "| 20000 | 1.0 [0.0, 2.0] | 91.0 [90.0, 92.0] | holds |" in over
    doc = json.loads((tmp_path / "statistics.json").read_text())
    curve = doc["variants"]["navigation"]["env2"]["curve"]["pdsac-p"]
    assert curve["updates"] == [10000, 20000]
    assert curve["iqm"][0] == pytest.approx([0.46, 0.91])  # IQM of 45, 46, 47 then 90, 91, 92
    for name in ("profiles_env2", "curves_ci_env2"):
        png = tmp_path / "figures" / f"{name}.png"
        assert png.stat().st_size > 1000 and f"](../figures/{name}.png)" in md


def _headline_block(readme_text: str) -> str:
    begin = readme_text.index(report.HEADLINE_BEGIN) + len(report.HEADLINE_BEGIN) + 1
    return readme_text[begin:readme_text.index(report.HEADLINE_END)]


@pytest.mark.slow  # rliable bootstraps in subprocesses: ~20 s of CPU each
def test_report_writes_the_readme_headline(tmp_path):
    _fake_results(tmp_path)
    # One more PDSAC-P seed without a SAC partner changes nothing below; a lone method's single
    # seed shows no interval.
    lone = tmp_path / "eval" / "env2" / "pdsac" / "seed0"
    lone.mkdir(parents=True)
    (lone / "eval_env2.json").write_text(json.dumps(
        {"summary": {"success_rate": 75.0}, "extra": {"updates": 30000}}))
    readme = tmp_path / "README.md"
    readme.write_text(f"# X\n\nabove\n{report.HEADLINE_BEGIN}\nold table\n{report.HEADLINE_END}\n"
                      "below\n")
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.report",
                           str(tmp_path), "--out", str(tmp_path / "r.md"), "--reps", "300",
                           "--no-figures", "--readme", str(readme), "--command", "make x"],
                          capture_output=True, text=True, timeout=170)
    assert proc.returncode == 0, proc.stderr
    text = readme.read_text()
    assert text.startswith("# X\n\nabove\n") and text.endswith(f"{report.HEADLINE_END}\nbelow\n")
    block = _headline_block(text)
    assert "old table" not in block
    row = next(line for line in block.splitlines() if line.startswith("| env2 | PDSAC-P |"))
    assert re.fullmatch(r"\| env2 \| PDSAC-P \| - \| 100\.00 \| 91\.0 \[9[0-9.]+, 9[0-9.]+\] \| "
                        r"96\.0 \[9[0-9.]+, 9[0-9.]+\] \| 3 \(0, 1, 2\) \|", row), row
    assert "| env2 | PDSAC | 30k | 81.81 | 75.0 (1 seed) | - | 1 (0) |" in block
    assert "Verdicts in env2 (navigation protocol): PDSAC-P > SAC: holds." in block
    assert "rooms never seen" not in block  # no run was scored on the held-out rooms
    # Runs scored on the held-out rooms (reproduce.sh --generalization) add the column.
    for seed, mean in enumerate((40.0, 50.0, 60.0)):
        (tmp_path / "eval" / "env2" / "pdsac-p" / f"seed{seed}" / "generalization.json"
         ).write_text(json.dumps({"heldout": {"rooms": 20, "success_rate_mean": mean}}))
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.report",
                           str(tmp_path), "--out", str(tmp_path / "r.md"), "--reps", "300",
                           "--no-figures", "--readme", str(readme), "--command", "make x"],
                          capture_output=True, text=True, timeout=170)
    assert proc.returncode == 0, proc.stderr
    block = _headline_block(readme.read_text())
    assert "rooms never seen (20 held-out rooms, navigation)" in block.splitlines()[0]
    row = next(line for line in block.splitlines() if line.startswith("| env2 | PDSAC-P |"))
    assert re.search(r"\| 50\.0 \[4[0-9.]+, 6[0-9.]+\] \| 3 \(0, 1, 2\) \|$", row), row
    sac = next(line for line in block.splitlines() if line.startswith("| env2 | SAC |"))
    assert sac.endswith("| - | 3 (0, 1, 2) |"), sac
    assert "## Rooms never seen" in (tmp_path / "r.md").read_text()
    assert f"Source: `{tmp_path.as_posix()}/`, made by `make x`" in block
    # the block is what headline() makes of the statistics.json written beside it
    doc = json.loads((tmp_path / "statistics.json").read_text())
    assert report.headline(doc) == block


def test_report_without_readme_markers_writes_nothing(tmp_path):
    _fake_results(tmp_path)
    readme = tmp_path / "README.md"
    readme.write_text("# no markers\n")
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.report",
                           str(tmp_path), "--reps", "200", "--no-figures", "--readme",
                           str(readme)], capture_output=True, text=True, timeout=170)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "has no headline markers" in proc.stderr
    assert not (tmp_path / "statistics.json").exists() and not (tmp_path / "report.md").exists()
    assert readme.read_text() == "# no markers\n"


def test_report_bad_input_is_one_line(tmp_path):
    for args, message in (([str(tmp_path / "nope")], "does not exist"),
                          ([str(tmp_path)], "no evaluations in")):
        proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.report", *args],
                              capture_output=True, text=True, timeout=60)
        assert proc.returncode == 2 and proc.stderr.count("\n") == 1
        assert message in proc.stderr
    assert report.final_scores(tmp_path, "paper") == {}
