"""The documentation against the repository: README size, links, and the commands it shows.

README.md stays a five-minute read (at most 250 lines); every relative link of README.md,
docs/*.md, docker/README.md and tools/ros2lite/README.md points at a file that exists and, with a
#fragment, at one of that file's headings (GitHub's anchor rules); and the commands that README.md
and the docs this test owns show (`make T`, `python -m M`, `scripts/S.sh --option`, `ros2 run ...`)
name targets, modules, options, executables and parameters that exist. No ROS, no network.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from test_docker_compose import SRC, load_workspace, parse_ros2_run, readme_ros2_runs

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
README_MAX_LINES = 250
LINKED_DOCS = sorted(
    [README, ROOT / "docker" / "README.md", ROOT / "tools" / "ros2lite" / "README.md"]
    + list((ROOT / "docs").glob("*.md"))
)
# The pages whose commands are checked here (other docs/ pages carry their own tests).
COMMAND_DOCS = [README] + [
    ROOT / "docs" / name for name in ("guide.md", "experiments.md", "benchmarks.md")
]
LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)")


def prose_lines(path: Path) -> list[str]:
    """The lines of a Markdown file outside fenced code blocks."""
    lines, fenced = [], False
    for line in path.read_text().splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
        elif not fenced:
            lines.append(line)
    return lines


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"`|\*\*|\*|_(?=\W)|\[([^\]]*)\]\([^)]*\)", r"\1", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(path: Path) -> set[str]:
    seen: dict[str, int] = {}
    found = set()
    for line in prose_lines(path):
        match = re.match(r"#{1,6}\s+(.*)", line)
        if not match:
            continue
        base = slug(match.group(1))
        count = seen.get(base, 0)
        seen[base] = count + 1
        found.add(base if count == 0 else f"{base}-{count}")
    return found


def broken_links(path: Path) -> list[str]:
    problems = []
    for line in prose_lines(path):
        for target in LINK.findall(line):
            if re.match(r"[a-z]+:", target):
                continue  # http(s), mailto: not checked offline
            file_part, _, fragment = target.partition("#")
            linked = (path.parent / file_part).resolve() if file_part else path
            where = f"{path.relative_to(ROOT)}: ({target})"
            if not linked.exists():
                problems.append(f"{where}: no file {file_part}")
            elif fragment and linked.suffix == ".md" and fragment not in anchors(linked):
                problems.append(f"{where}: no heading #{fragment} in {linked.relative_to(ROOT)}")
    return problems


def shell_commands(path: Path) -> list[str]:
    """Commands in code: fenced shell blocks (continuations joined) and inline `code` spans."""
    commands, fenced, text = [], False, ""
    for line in path.read_text().splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        if fenced:
            text += line.rstrip("\\") + " " if line.endswith("\\") else line + "\n"
    commands += text.splitlines()
    prose = " ".join(prose_lines(path))  # inline spans may wrap over a line break
    commands += re.findall(r"`([^`]+)`", prose)
    return commands


def module_file(module: str) -> Path | None:
    """The source file of a workspace module (`pkg.mod` -> ros2_ws/src/*/pkg/mod.py)."""
    parts = module.split(".")
    for package_dir in SRC.glob(f"*/{parts[0]}"):
        candidate = package_dir.joinpath(*parts[1:])
        for path in (candidate.with_suffix(".py"), candidate / "__init__.py"):
            if path.is_file():
                return path
    return None


def test_readme_is_a_five_minute_read():
    lines = README.read_text().splitlines()
    assert len(lines) <= README_MAX_LINES, f"README.md has {len(lines)} lines"


@pytest.mark.parametrize("path", LINKED_DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve(path):
    assert broken_links(path) == []


def test_slug_follows_githubs_rules():
    assert slug("E6. Env 2, PDSAC-P: from 0 % to 100 % on the corner targets") == (
        "e6-env-2-pdsac-p-from-0--to-100--on-the-corner-targets"
    )
    assert slug("Learner: `make bench-learner`") == "learner-make-bench-learner"
    assert slug("E7. Env 3, PDSAC-P: above the paper's 61.61 %") == (
        "e7-env-3-pdsac-p-above-the-papers-6161-"
    )


def test_a_broken_link_is_reported(tmp_path, monkeypatch):
    monkeypatch.setattr(f"{__name__}.ROOT", tmp_path)
    (tmp_path / "a.md").write_text("# Top\n\n## Two words\n")
    page = tmp_path / "b.md"
    page.write_text("[ok](a.md#two-words) [bad](a.md#three) [gone](c.md)\n```\n[x](d.md)\n```\n")
    assert broken_links(page) == [
        "b.md: (a.md#three): no heading #three in a.md",
        "b.md: (c.md): no file c.md",
    ]


def mentions(text: str, option: str) -> bool:
    """Whether a script's text names `option` as a whole word (`--seed` is not `--seeds`)."""
    return re.search(re.escape(option) + r"(?![\w-])", text) is not None


def command_problems(path: Path) -> list[str]:
    """What is wrong with the `make`, `python -m` and `scripts/*.sh` commands of a page."""
    makefile = (ROOT / "Makefile").read_text()
    targets = set(re.findall(r"^([a-z][\w-]*):", makefile, re.MULTILINE))
    script_text = {s.name: s.read_text() for s in (ROOT / "scripts").glob("*.sh")}
    problems = []
    for command in shell_commands(path):
        for target in re.findall(r"(?:^|[\s;&(])make ([a-z][\w-]*)", command):
            if target not in targets:
                problems.append(f"make {target}: no such Makefile target")
        for module in re.findall(r"python -m ((?:hydrone_sim|pdsac_\w+)[\w.]*)", command):
            if module_file(module) is None:
                problems.append(f"python -m {module}: no such module")
        for script, rest in re.findall(r"scripts/(\w+\.sh)((?:\s+[^|;&]*)?)", command):
            if script not in script_text:
                problems.append(f"scripts/{script}: no such script")
                continue
            known = script_text[script] + script_text["train.sh"]  # reproduce forwards to it
            for option in re.findall(r"(?<![\w-])(--[a-z][\w-]*)", rest):
                if not mentions(known, option):
                    problems.append(f"scripts/{script} {option}: not an option of the script")
        if "make reproduce" in command:
            for option in re.findall(r"(?<![\w-])(--[a-z][\w-]*)", command):
                if not mentions(script_text["reproduce.sh"] + script_text["train.sh"], option):
                    problems.append(f"make reproduce {option}: not an option of reproduce.sh")
    return problems


@pytest.mark.parametrize("path", COMMAND_DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_commands_name_real_targets_modules_and_options(path):
    assert command_problems(path) == []


def test_a_wrong_command_is_reported(tmp_path):
    page = tmp_path / "page.md"
    page.write_text(
        "```bash\nmake trian\npython -m pdsac_learner.nonexistent\n"
        "scripts/train.sh --world env2 --bogus-opt 3\n```\n"
        "Inline: `make reproduce ARGS=\"--budget medium --nope\"`, `make train`.\n"
    )
    assert command_problems(page) == [
        "make trian: no such Makefile target",
        "python -m pdsac_learner.nonexistent: no such module",
        "scripts/train.sh --bogus-opt: not an option of the script",
        "make reproduce --nope: not an option of reproduce.sh",
    ]


@pytest.mark.parametrize("path", COMMAND_DOCS, ids=lambda p: str(p.relative_to(ROOT)))
def test_ros2_run_commands_name_real_executables_and_parameters(path):
    packages = load_workspace(SRC)
    problems = [p for argv in readme_ros2_runs(path) for p in parse_ros2_run(argv, packages)[1]]
    assert problems == []


def test_readme_shows_the_two_commands_and_ros2_runs():
    commands = shell_commands(README)
    assert "make train" in " ".join(commands) and "make test" in " ".join(commands)
    assert readme_ros2_runs(README), "README.md shows no `ros2 run` command"


CAMPAIGNS = ROOT / "results" / "campaigns.yaml"  # the folders the README's table is made from


def test_readme_headline_is_generated_from_the_committed_results():
    """The README's table is headline() of the committed statistics.json of every campaign, and
    each of those files covers exactly its folder's committed evaluations: a run committed
    without `make results` fails here."""
    import json

    from pdsac_learner.evaluation import campaigns, report

    text = README.read_text()
    begin = text.index(report.HEADLINE_BEGIN) + len(report.HEADLINE_BEGIN) + 1
    block = text[begin:text.index(report.HEADLINE_END)]
    listed = campaigns.load(CAMPAIGNS)
    folders = [c.folder for c in listed]
    docs = [json.loads((f / "statistics.json").read_text()) for f in folders]
    compared_file = CAMPAIGNS.parent / "comparisons.json"
    compared = json.loads(compared_file.read_text()) if compared_file.exists() else []
    for c, r in zip(campaigns.load_comparisons(CAMPAIGNS), compared, strict=True):
        assert r["title"] == c.title  # and its seeds are those committed on each side:
        for variant, e in r["variants"].items():
            assert e["seeds"] == [sorted(campaigns.side_scores(side, variant))
                                  for side in (c.better, c.worse)], (c.title, variant)
    assert block == report.headline(
        [d for d, c in zip(docs, listed, strict=True) if c.headline], compared)
    for folder, doc in zip(folders, docs, strict=True):
        for variant, worlds in doc["variants"].items():
            committed = report.final_scores(folder, variant)
            assert {w: {m: sorted(s) for m, s in ms.items()} for w, ms in committed.items()} == {
                w: e["seeds"] for w, e in worlds.items() if e.get("seeds")}, (folder, variant)
        held = report.suite_scores(folder)
        assert {w: {m: sorted(s) for m, s in ms.items()} for w, ms in held.items()} == {
            w: e["seeds"] for w, e in doc["heldout"].items()}, folder
    results_md = (ROOT / "docs" / "results.md").read_text()
    for doc in docs:
        for world, entry in doc["variants"]["paper"].items():
            for method, seeds in entry["seeds"].items():
                name = report.PAPER_NAMES.get(method, method)
                assert f"| {world} | {name} | {', '.join(map(str, seeds))} |" in results_md
