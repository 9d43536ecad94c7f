"""Issue 22's statistics over seeds (the generalisation suite's JSON of each run), its claims,
the README's headline with a "rooms never seen" column and a generated-rooms row, and
docs/results.md made from several campaigns (pdsac_learner.evaluation.campaigns)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from pdsac_learner.evaluation import (
    campaigns,
    generalization,
    generalization_md,
    headline,
    outcomes,
    report,
    stats,
)
from pdsac_learner.evaluation.stats import Interval

REPS = 300


def test_mean_difference_of_two_groups_of_seeds():
    assert stats.mean_difference([1.0, 1.0, 1.0], [0.5, 0.5], REPS) == Interval(0.5, 0.5, 0.5)
    d = stats.mean_difference([1.0, 0.5, 0.75], [0.25, 0.25, 0.25], REPS)
    assert d.point == pytest.approx(0.5) and 0.25 <= d.low < 0.5 < d.high <= 0.75


@pytest.mark.parametrize("interval, bound, at_most, expected", [
    (Interval(0.94, 0.92, 0.96), 0.9, False, "holds"),
    (Interval(0.90, 0.90, 0.95), 0.9, False, "holds"),  # the bound itself meets ">="
    (Interval(0.80, 0.70, 0.89), 0.9, False, "refuted"),
    (Interval(0.90, 0.85, 0.95), 0.9, False, "inconclusive"),
    (Interval(-0.08, -0.25, 0.0), 0.05, True, "holds"),
    (Interval(0.23, 0.18, 0.28), 0.05, True, "refuted"),
    (Interval(0.05, 0.00, 0.10), 0.05, True, "inconclusive"),
])  # fmt: skip
def test_bound_verdict(interval, bound, at_most, expected):
    assert stats.bound_verdict(interval, bound, at_most) == expected
    assert stats.bound_verdict(interval, bound, at_most, (3, 2)) == "too few seeds"


def _suite_json(folder, paper_env2, nav_env2, heldout, updates=100000):
    folder.mkdir(parents=True)
    results = [{"world": "env2", "protocol": "paper", "success_rate": paper_env2},
               {"world": "env2", "protocol": "navigation", "success_rate": nav_env2},
               {"world": "heldout/room00", "protocol": "navigation", "success_rate": heldout}]
    (folder / "generalization.json").write_text(json.dumps({
        "updates": updates, "results": results,
        "heldout": {"rooms": 1, "success_rate_mean": heldout}}))


def _fake_suite(root):
    """PDSAC-P trained in env2 (paper 100/100/75, navigation 30-40, held out 40-60) and on
    generated rooms (paper 100, navigation 10-14, held out 92-96), three seeds each."""
    for seed in range(3):
        _suite_json(root / "eval" / "env2" / "pdsac-p" / f"seed{seed}",
                    (100.0, 100.0, 75.0)[seed], 30.0 + 5 * seed, 40.0 + 10 * seed)
        _suite_json(root / "eval" / "random" / "pdsac-p" / f"seed{seed}",
                    100.0, 10.0 + 2 * seed, 92.0 + 2 * seed)


def test_statistics_and_claims_from_the_suite_of_each_run(tmp_path):
    _fake_suite(tmp_path)
    doc = generalization.statistics(tmp_path, REPS)
    env2 = doc["table"]["env2"]["pdsac-p"]
    assert env2["seeds"] == [0, 1, 2] and env2["scores"]["env2/paper"] == [1.0, 1.0, 0.75]
    assert env2["means"]["heldout"]["point"] == pytest.approx(0.5)
    assert "env3/paper" not in env2["scores"]  # no such entry: no number, not a zero
    claims = {c["claim"]: c for c in doc["claims"]}
    held = claims["PDSAC-P trained on generated rooms: held-out success >= 90%"]
    assert held["verdict"] == "holds" and held["interval"]["low"] >= 0.92 - 1e-9
    paper = claims["PDSAC-P in env2 (paper protocol): generated rooms lose <= 5 points against "
                   "env2 itself"]
    assert paper["interval"]["point"] == pytest.approx(-1 / 12) and paper["verdict"] == "holds"
    nav = claims["PDSAC-P in env2 (navigation protocol): generated rooms lose <= 5 points "
                 "against env2 itself"]
    assert nav["interval"]["point"] == pytest.approx(0.23) and nav["verdict"] == "refuted"
    assert len(claims) == 3  # env1 / env3: no run trained there, so no comparison
    md = "\n".join(generalization_md.markdown(doc))
    assert "| trained on | method | seeds | env2, paper | env2, navigation | held-out rooms " \
           "(mean) |" in md
    assert "| random | PDSAC-P | 0, 1, 2 | 100.0 [100.0, 100.0] | 12.0 [10.0, 14.0] | " \
           "94.0 [92.0, 96.0] |" in md
    assert "| loss 23.0 [" in md and "| refuted |" in md
    # Runs scored on the confirmation rooms say so in the claim and the table.
    for seed in range(3):
        path = tmp_path / "eval" / "random" / "pdsac-p" / f"seed{seed}" / "generalization.json"
        path.write_text(json.dumps({**json.loads(path.read_text()), "room_set": "confirm"}))
    doc = generalization.statistics(tmp_path, REPS)
    assert doc["table"]["random"]["pdsac-p"]["room_set"] == "confirm"
    assert doc["table"]["env2"]["pdsac-p"]["room_set"] == "heldout"
    assert [c["verdict"] for c in doc["claims"] if c["claim"] == "PDSAC-P trained on generated "
            "rooms: confirmation-room success >= 90%"] == ["holds"]
    shutil.rmtree(tmp_path / "eval" / "env2")
    md = "\n".join(generalization_md.markdown(generalization.statistics(tmp_path, REPS)))
    assert "| confirmation rooms (mean) |" in md and "the 20 confirmation rooms" in md


def test_headline_has_a_row_for_generated_rooms_and_the_claims(tmp_path):
    _fake_suite(tmp_path)
    doc = report.build(tmp_path, REPS)
    doc["source"] = "`x/`"
    block = headline.headline(doc)
    lines = block.splitlines()
    assert "rooms never seen (20 held-out rooms, navigation)" in lines[0]
    assert "| random | PDSAC-P | 100k | - | - | - | 94.0 [92.0, 96.0] | 3 (0, 1, 2) |" in lines
    assert any(line.startswith("Rooms never seen (issue 22): PDSAC-P trained on generated "
                               "rooms: held-out success >= 90%: holds;") for line in lines)
    doc["label"] = "100k updates"  # tells campaigns apart, as in the verdict lines
    assert "Rooms never seen (issue 22, 100k updates): PDSAC-P trained" in headline.headline(doc)
    for seed in range(3):  # scored on the confirmation rooms: the cell says so
        path = tmp_path / "eval" / "random" / "pdsac-p" / f"seed{seed}" / "generalization.json"
        path.write_text(json.dumps({**json.loads(path.read_text()), "room_set": "confirm"}))
    doc = report.build(tmp_path, REPS)
    assert ("| random | PDSAC-P | 100k | - | - | - | 94.0 [92.0, 96.0] (confirmation rooms) | "
            "3 (0, 1, 2) |") in headline.headline(doc).splitlines()


def test_a_comparison_with_generated_rooms_is_judged_on_the_held_out_rooms_alone():
    """A run trained on generated rooms has no room of its own (no paper or navigation protocol
    to compare): not "no runs yet" there, only the held-out rooms."""
    def side(world, scored_in=""):
        return campaigns.Side(Path("f"), world, "pdsac-p", world, scored_in)

    assert campaigns.Comparison("t", side("random"), side("env3"), True).variants == (
        campaigns.HELDOUT,)
    assert campaigns.Comparison("t", side("env2"), side("random"), True).variants == (
        campaigns.HELDOUT,)
    assert campaigns.Comparison("t", side("env2"), side("env3"), True).variants == (
        *report.TABLE_VARIANTS, campaigns.HELDOUT)
    assert campaigns.Comparison("t", side("random", "env3"), side("env3"), True,
                                5.0).variants == generalization.PROTOCOLS


def test_a_comparison_across_room_sets_is_refused_in_one_line(tmp_path):
    """Held-out rooms against confirmation rooms are two measures: no verdict, an error."""
    for name in ("a", "b"):
        _fake_suite(tmp_path / name)
    side = lambda name: campaigns.Side(tmp_path / name, "random", "pdsac-p", name)  # noqa: E731
    same = campaigns.compare(campaigns.Comparison("t", side("a"), side("b"), True), REPS)
    assert same["variants"][campaigns.HELDOUT]["verdict"] == "inconclusive"  # equal scores
    for seed in range(3):
        path = tmp_path / "b" / "eval" / "random" / "pdsac-p" / f"seed{seed}" / "generalization.json"
        path.write_text(json.dumps({**json.loads(path.read_text()), "room_set": "confirm"}))
    with pytest.raises(ValueError, match=r"comparison 't': its sides were scored on other room "
                                         r"sets \(heldout / confirm\)"):
        campaigns.compare(campaigns.Comparison("t", side("a"), side("b"), True), REPS)


def _campaign_folder(root, world_seeds, success=lambda seed: 25.0 * seed, method="sac"):
    for seed in world_seeds:
        folder = root / "eval" / "env2" / method / f"seed{seed}"
        folder.mkdir(parents=True)
        for stem in ("eval_env2", "navigation_env2"):
            (folder / f"{stem}.json").write_text(json.dumps(
                {"summary": {"success_rate": success(seed)}, "extra": {"updates": 30000}}))


def test_campaigns_make_one_results_page_and_one_headline(tmp_path):
    _campaign_folder(tmp_path / "results" / "a", [0, 1, 2])
    _fake_suite(tmp_path / "results" / "b")
    _campaign_folder(tmp_path / "results" / "c", [0, 1, 2], lambda seed: 100.0)
    spec = tmp_path / "results" / "campaigns.yaml"
    spec.write_text("campaigns:\n"
                    "  - {folder: a, title: Campaign A, label: 30k, commands: [make a]}\n"
                    "  - folder: b\n    title: Campaign B\n    label: 100k\n"
                    "    commands: [make b1, make   b2]\n"
                    "  - {folder: c, title: Setting C, headline: false}\n"
                    "comparisons:\n"
                    "  - title: Setting C\n"
                    "    better: {folder: c, world: env2, method: sac, name: SAC with C}\n"
                    "    worse: {folder: a, world: env2, method: sac, name: SAC}\n"
                    "  - title: Generated rooms\n"
                    "    better: {folder: b, world: random, method: pdsac-p, name: random}\n"
                    "    worse: {folder: b, world: env2, method: pdsac-p, name: env2}\n"
                    "  - title: Not run\n"
                    "    better: {folder: c, world: env3, method: sac}\n"
                    "    worse: {folder: a, world: env2, method: sac}\n    strict: false\n")
    readme = tmp_path / "README.md"
    readme.write_text(f"top\n{headline.HEADLINE_BEGIN}\nold\n{headline.HEADLINE_END}\nend\n")
    out = tmp_path / "docs" / "results.md"
    assert campaigns.main([str(spec), "--out", str(out), "--readme", str(readme), "--reps",
                           str(REPS), "--no-figures"]) == 0
    md = out.read_text()
    assert md.index("## Campaign A") < md.index("## Campaign B")
    assert "Made by `make b1` and `make b2`," in md
    assert "### The paper's protocol, next to the paper" in md
    assert "### Rooms never seen: the generalisation suite (issue 22)" in md
    # C (100 % in all three seeds) beats A (0, 25, 50 %) in every pairing: the relation holds.
    row = next(line for line in md.splitlines() if line.startswith("| Setting C: SAC with C > "
                                                                   "SAC | paper |"))
    assert row.startswith("| Setting C: SAC with C > SAC | paper | 3 vs 3 | 100.0 [100.0, "
                          "100.0] | 25.0 [0.0, ") and row.endswith("| 1.00 [1.00, 1.00] | holds |")
    assert "| Not run: sac (c) >= sac (a) | paper | 0 vs 3 | - | - | - | no runs yet |" in md
    compared = json.loads((tmp_path / "results" / "comparisons.json").read_text())
    assert compared[0]["variants"]["navigation"]["verdict"] == "holds"
    assert "heldout" not in compared[0]["variants"]  # no generalisation suite on either side
    # On the held-out rooms: 92-96 % against 40-60 %, three seeds each.
    held = compared[1]["variants"]["heldout"]
    assert held["seeds"] == [[0, 1, 2], [0, 1, 2]] and held["verdict"] == "holds"
    assert held["means"][0]["point"] == pytest.approx(0.94)
    row = next(line for line in md.splitlines() if line.startswith("| Generated rooms:"))
    assert row.startswith("| Generated rooms: random > env2 | held-out rooms | 3 vs 3 | 94.0 "
                          "[92.0, 96.0] | 50.0 [40.0, ") and row.endswith("| holds |")
    assert len(compared[1]["variants"]) == 1  # no paper or navigation runs on either side
    docs = [json.loads((tmp_path / "results" / n / "statistics.json").read_text())
            for n in ("a", "b")]
    text = readme.read_text()
    block = text[text.index(headline.HEADLINE_BEGIN) + len(headline.HEADLINE_BEGIN) + 1:
                 text.index(headline.HEADLINE_END)]
    # c (headline: false) is a section of results.md, not rows of the README's table; the
    # comparisons are one verdict line each under it.
    assert "## Setting C" in md and "| `c` |" not in block
    # Each row names its campaign (the folder in campaigns.yaml) in a first column.
    assert block.startswith("| campaign | world | method | updates |")
    assert "\n| `a` | env2 | SAC | 30k | 0.00 | 25.0 [0.0, " in block
    assert "\n| `b` | random | PDSAC-P |" in block
    assert block == headline.headline(docs, compared)
    assert text.endswith(f"{headline.HEADLINE_END}\nend\n")
    # under it, the comparisons of headline campaigns (b) only; c's two are counted
    assert [r["headline"] for r in compared] == [False, True, False]
    assert "- Generated rooms: random > env2: held-out rooms holds." in block
    assert "Setting C: SAC with C" not in block and "Not run:" not in block
    assert ("- 2 more of campaigns not in this table (settings and methods tried on the way): "
            "docs/results.md.") in block
    assert "| Setting C: SAC with C > SAC | paper |" in md  # results.md has them all
    assert "| env2 | SAC | 30k | 0.00 | 25.0 [0.0, 50.0] |" in block
    assert "Verdicts in" not in block  # one method: no relation
    assert "made by `make a`; `" in block and "made by `make b1` and `make b2`;" in block
    # Each folder's report.md is rewritten from the same numbers, citing its commands.
    own = (tmp_path / "results" / "b" / "report.md").read_text()
    assert own.startswith("# Results: the paper's question") and "Made by `make b1` and `make " \
        "b2`; regenerate" in own
    assert report.markdown(docs[1], "make b1` and `make b2", [], tmp_path / "results" / "b") == own



def test_campaigns_recompute_only_the_folders_whose_inputs_changed(tmp_path, monkeypatch, capsys):
    _campaign_folder(tmp_path / "results" / "a", [0, 1, 2])
    _campaign_folder(tmp_path / "results" / "b", [0, 1, 2], lambda seed: 100.0)
    spec = tmp_path / "results" / "campaigns.yaml"
    spec.write_text("campaigns:\n  - {folder: a, title: A}\n  - {folder: b, title: B}\n")
    out, readme = tmp_path / "docs" / "results.md", tmp_path / "README.md"
    readme.write_text(f"{headline.HEADLINE_BEGIN}\n{headline.HEADLINE_END}\n")
    args = [str(spec), "--out", str(out), "--readme", str(readme), "--reps", str(REPS)]
    outputs = [out, readme, *(tmp_path / "results" / n / f for n in "ab"
                              for f in ("statistics.json", "report.md"))]

    def run(*extra):
        built, drawn = [], []
        real_build, real_draw = report.build, report.write_figures
        monkeypatch.setattr(report, "build", lambda root, reps: built.append(root.name)
                            or real_build(root, reps))
        monkeypatch.setattr(report, "write_figures", lambda doc, d, reps: drawn.append(
            d.parent.name) or real_draw(doc, d, reps))
        assert campaigns.main([*args, *extra]) == 0
        return built, drawn, [p.read_bytes() for p in outputs]

    assert run()[:2] == (["a", "b"], ["a", "b"])
    first = run()  # nothing changed: nothing rebuilt or redrawn, the same bytes written
    assert first[:2] == ([], []) and "0 folder(s) computed, 2 unchanged" in capsys.readouterr().err
    figures = sorted((tmp_path / "results" / "a" / "figures").iterdir())
    assert figures, "no figure to reuse"
    assert [f.suffix for f in figures] == [".pdf", ".png"]
    figures[0].unlink()  # a lost figure (its PDF) is redrawn, the statistics not recomputed
    assert run()[:2] == ([], ["a"]) and all(f.is_file() for f in figures)
    # One run's result changes: only its folder is recomputed, and the page shows it.
    _campaign_folder(tmp_path / "results" / "a", [3], lambda seed: 100.0)
    built, drawn, after = run()
    assert built == ["a"] and drawn == ["a"] and after[0] != first[2][0]
    assert "| env2 | SAC | 0, 1, 2, 3 |" in out.read_text()
    assert run("--reps", str(REPS + 100))[0] == ["a", "b"]  # other resamples: other numbers
    assert run("--reps", str(REPS), "--force")[0] == ["a", "b"]
    assert run()[2] == after  # what --force recomputed is what the cache held


def test_a_comparison_in_one_room_of_runs_trained_elsewhere_with_a_loss_bound(tmp_path):
    # Trained in env 2 (its final evaluations: 30 / 35 / 40 % on both protocols) against
    # trained on generated rooms and scored in env 2 by the suite (paper 100 %, navigation
    # 10 / 12 / 14 %): on the paper's protocol generated rooms lose nothing (-65 points), on
    # the navigation protocol 23 points, more than the 5 allowed.
    _campaign_folder(tmp_path / "own", [0, 1, 2], lambda seed: 30.0 + 5 * seed, "pdsac-p")
    _fake_suite(tmp_path / "gen")
    spec = tmp_path / "campaigns.yaml"
    spec.write_text("campaigns:\n  - {folder: own, title: Own}\n"
                    "comparisons:\n  - title: Generated rooms in env 2\n"
                    "    better: {folder: gen, world: random, method: pdsac-p, scored_in: env2,"
                    " name: generated}\n"
                    "    worse: {folder: own, world: env2, method: pdsac-p, name: env2}\n"
                    "    max_loss: 5\n")
    (c,) = campaigns.load_comparisons(spec)
    assert c.relation == "generated loses at most 5 points to env2"
    assert campaigns.side_scores(c.better, "navigation") == pytest.approx(
        {0: 0.10, 1: 0.12, 2: 0.14})
    assert campaigns.side_scores(c.better, "heldout") == pytest.approx(
        {0: 0.92, 1: 0.94, 2: 0.96})  # the suite's held-out mean, not asked for in a room
    r = campaigns.compare(c, REPS)
    assert set(r["variants"]) == {"paper", "navigation"}  # in env 2 alone: no held-out rooms
    nav, paper = r["variants"]["navigation"], r["variants"]["paper"]
    assert nav["loss"]["point"] == pytest.approx(0.23) and nav["verdict"] == "refuted"
    assert paper["loss"]["point"] == pytest.approx(-0.65) and paper["verdict"] == "holds"
    assert "poi" not in nav and r["max_loss"] == 5.0
    md = "\n".join(campaigns.comparisons_markdown([r]))
    assert "| Generated rooms in env 2: generated loses at most 5 points to env2 | navigation " \
           "| 3 vs 3 | 12.0 [10.0, 14.0] | 35.0 [30.0, " in md and "| loss 23.0 [" in md
    assert headline.comparison_line(r) == ("Generated rooms in env 2: generated loses at most 5 "
                                           "points to env2: paper holds, navigation refuted.")
    few = {"title": "One seed", "relation": "a > b",
           "variants": {"heldout": {"verdict": "too few seeds"}}}
    open_ = {"title": "Open", "relation": "a > b",
             "variants": {"heldout": {"verdict": "inconclusive"},
                          "paper": {"verdict": "too few seeds"}}}
    block = headline.headline([], [r, few, open_, few])
    assert "- Generated rooms in env 2: generated loses at most 5 points" in block
    assert "One seed" not in block and "Open" not in block
    assert "- 1 more inconclusive (their intervals allow either order): docs/results.md." \
        in block
    assert "- 2 more with too few seeds for a verdict (anecdotes): docs/results.md." in block


_SIDES = ("campaigns:\n  - {folder: a, title: T}\ncomparisons:\n  - title: X\n"
          "    better: {folder: a, world: random, method: sac, scored_in: %s}\n"
          "    worse: {folder: a, world: %s, method: sac}\n")


@pytest.mark.parametrize("text, message", [
    ("campaigns: []\n", "needs a non-empty list `campaigns:`"),
    ("campaigns:\n  - {folder: a}\n", "campaigns[0]: `title` must be a non-empty string"),
    ("campaigns:\n  - {folder: nope, title: T}\n", "results folder"),
    ("campaigns:\n  - {folder: a, title: T, colour: red}\n", "unknown key 'colour'"),
    ("campaigns:\n  - {folder: a, title: T, headline: 3}\n", "`headline` must be true or false"),
    ("campaigns: [\n", "not YAML"),
    ("campaigns:\n  - {folder: a, title: T}\ncomparisons:\n  - title: X\n"
     "    better: {folder: a, world: env2}\n    worse: {folder: a, world: env2, method: sac}\n",
     "comparisons[0]: `better` needs folder, world and method"),
    (_SIDES % ("env9", "env2"), "`better`'s scored_in must be one of env1, env2, env3"),
    (_SIDES % ("env2", "env3"), "both sides must be scored in the same room, got env2 and env3"),
    (_SIDES % ("env2", "env2") + "    max_loss: -1\n", "`max_loss` must be a number of points"),
    (_SIDES % ("env2", "env2") + "    max_loss: 5\n    strict: false\n",
     "`max_loss` and `strict` exclude each other"),
    ((_SIDES % ("env2", "env2")).replace("method: sac}", "method: sac, colour: red}"),
     "`worse` has an unknown key 'colour'"),
])
def test_campaigns_bad_file_is_one_line(tmp_path, text, message):
    (tmp_path / "a").mkdir()
    spec = tmp_path / "campaigns.yaml"
    spec.write_text(text)
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.campaigns",
                           str(spec), "--out", str(tmp_path / "r.md")],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
    assert proc.stderr.startswith("campaigns: ") and message in proc.stderr
    assert not (tmp_path / "r.md").exists()


def _binned_eval(episodes):
    """A stand-in Evaluation: [(start-goal distance m, outcome)] along x from the origin."""
    from types import SimpleNamespace

    import numpy as np

    return SimpleNamespace(
        results=[SimpleNamespace(outcome=o) for _, o in episodes],
        trajectories=[SimpleNamespace(goal=np.array([d, 0.0, 2.0]),
                                      positions=np.array([[0.0, 0.0, 2.0], [0.1, 0.0, 2.0]]))
                      for d, _ in episodes])


def test_outcomes_by_start_goal_distance_are_binned_pooled_and_tabled(tmp_path):
    bins = outcomes.distance_bins(_binned_eval(
        [(3.2, "arrived"), (3.9, "collision"), (4.0, "arrived"), (6.5, "timeout"),
         (12.0, "collision"), (2.5, "arrived")]))  # 2.5 m: below the first edge, first bin
    assert [(b["from_m"], b["to_m"]) for b in bins] == [(3, 4), (4, 5), (5, 6), (6, 7), (7, None)]
    assert [b["episodes"] for b in bins] == [3, 1, 0, 1, 1]
    assert [b["success_rate"] for b in bins] == [pytest.approx(200 / 3), 100.0, None, 0.0, 0.0]
    assert bins[0]["collisions"] == 1 and bins[3]["timeouts"] == 1 and bins[4]["collisions"] == 1
    assert outcomes.format_bins(bins) == \
        "3-4 m 67 % (3), 4-5 m 100 % (1), 6-7 m 0 % (1), >= 7 m 0 % (1)"
    twice = outcomes.merge_bins([bins, bins])
    assert [b["episodes"] for b in twice] == [6, 2, 0, 2, 2]
    assert twice[0]["success_rate"] == pytest.approx(200 / 3)

    # Over seeds: the statistics pool each run's held-out bins; the page shows one row per
    # training world and method (a run without bins, written before they existed, adds none).
    _fake_suite(tmp_path)
    for seed in (0, 1):
        path = tmp_path / "eval" / "random" / "pdsac-p" / f"seed{seed}" / "generalization.json"
        doc = json.loads(path.read_text())
        doc["heldout"]["by_distance"] = bins
        doc["heldout"]["collision_causes"] = {"altitude": 1, "scan": 2 + seed, "contact": 0}
        if seed == 0:  # by passage: one run scored with it, one from before it existed
            doc["heldout"]["by_passage"] = [
                {"from_m": lo, "to_m": hi, "episodes": n, "arrived": a, "collisions": n - a,
                 "timeouts": 0, "success_rate": 100.0 * a / n if n else None}
                for lo, hi, n, a in ((0.7, 0.9, 4, 1), (0.9, 1.1, 0, 0), (1.1, 1.5, 2, 2),
                                     (1.5, None, 10, 9))]
        path.write_text(json.dumps(doc))
    stats_doc = generalization.statistics(tmp_path, REPS)
    pooled = stats_doc["table"]["random"]["pdsac-p"]["heldout_by_distance"]
    assert [b["episodes"] for b in pooled] == [6, 2, 0, 2, 2]
    assert stats_doc["table"]["env2"]["pdsac-p"]["heldout_by_distance"] == []
    md = "\n".join(generalization_md.markdown(stats_doc))
    assert stats_doc["table"]["random"]["pdsac-p"]["heldout_collision_causes"] == {
        "altitude": 2, "scan": 5, "contact": 0}
    assert ("| trained on | method | 3-4 m | 4-5 m | 5-6 m | 6-7 m | >= 7 m | collisions: "
            "altitude | collisions: scan | collisions: contact |") in md
    assert ("| random | PDSAC-P | 66.7 (6) | 100.0 (2) | - | 0.0 (2) | 0.0 (2) | 29 (2) | "
            "71 (5) | 0 (0) |") in md
    assert [b["episodes"] for b in stats_doc["table"]["random"]["pdsac-p"]
            ["heldout_by_passage"]] == [4, 0, 2, 10]
    assert stats_doc["table"]["env2"]["pdsac-p"]["heldout_by_passage"] == []
    assert "| trained on | method | 0.7-0.9 m | 0.9-1.1 m | 1.1-1.5 m | >= 1.5 m |" in md
    assert "| random | PDSAC-P | 25.0 (4) | - | 100.0 (2) | 90.0 (10) |" in md
    assert "| env2 | PDSAC-P | 25.0" not in md  # no run of env2 has the bins: no row
    assert "| env2 | PDSAC-P | 66.7" not in md
