"""`make results` reuses a folder's statistics.json while its inputs are unchanged
(pdsac_learner.evaluation.cache): what changes the digest, what does not, and what load keeps."""

from __future__ import annotations

import json

from pdsac_learner.evaluation import cache


def _folder(tmp_path):
    root = tmp_path / "campaign"
    (root / "eval" / "env2" / "sac" / "seed0").mkdir(parents=True)
    (root / "eval" / "env2" / "sac" / "seed0" / "navigation_env2.csv").write_text("a,b\n1,2\n")
    (root / "timing.csv").write_text("run,seconds\nx,1\n")
    return root


def test_digest_follows_the_inputs_and_ignores_the_reports_outputs(tmp_path):
    root = _folder(tmp_path)
    key = cache.inputs_digest(root, 2000)
    assert cache.inputs_digest(root, 2000) == key  # deterministic
    assert cache.inputs_digest(root, 1000) != key  # the bootstrap's resamples count
    # the report's own outputs are not inputs
    (root / "statistics.json").write_text("{}")
    (root / "report.md").write_text("# report\n")
    (root / "figures").mkdir()
    (root / "figures" / "curve.png").write_bytes(b"png")
    assert cache.inputs_digest(root, 2000) == key
    # a committed run's file is
    csv = root / "eval" / "env2" / "sac" / "seed0" / "navigation_env2.csv"
    csv.write_text("a,b\n1,3\n")
    changed = cache.inputs_digest(root, 2000)
    assert changed != key
    (root / "eval" / "env2" / "sac" / "seed1").mkdir()
    (root / "eval" / "env2" / "sac" / "seed1" / "x.csv").write_text("")
    assert cache.inputs_digest(root, 2000) not in (key, changed)


def test_the_packages_are_hashed_once_per_process(tmp_path, monkeypatch):
    calls = []
    real = cache.statistics_modules
    monkeypatch.setattr(cache, "statistics_modules", lambda: calls.append(1) or real())
    cache._packages_lines.cache_clear()
    try:
        a = cache.inputs_digest(_folder(tmp_path), 10)
        b = cache.inputs_digest(tmp_path / "campaign", 10)
    finally:
        cache._packages_lines.cache_clear()
    assert a == b and len(calls) == 1
    assert "pdsac_learner/evaluation/cache.py" not in cache._packages_lines()  # relative paths
    assert "1 evaluation/cache.py " in cache._packages_lines()


def test_load_keeps_the_built_numbers_of_the_same_inputs_only(tmp_path):
    root = _folder(tmp_path)
    doc = {"inputs": "k1", "variants": {"v": 1}, "timing": [2], "label": "mine"}
    (root / "statistics.json").write_text(json.dumps(doc))
    assert cache.load(root, "k1") == {"inputs": "k1", "variants": {"v": 1}, "timing": [2]}
    assert cache.load(root, "k2") is None
    (root / "statistics.json").write_text("{broken")
    assert cache.load(root, "k1") is None


def test_the_statistics_code_is_the_import_closure_of_make_results(tmp_path, monkeypatch):
    pkg = tmp_path / "pkga"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "entry.py").write_text(
        "from . import near\nimport json\n\ndef f():\n    from pkga.lazy import g\n")
    (pkg / "sub" / "near.py").write_text("from ..far import x\n")
    (pkg / "far.py").write_text("x = 1\n")
    (pkg / "lazy.py").write_text("def g():\n    pass\n")
    (pkg / "unused.py").write_text("import pkga.far\n")
    (pkg / "data.yaml").write_text("a: 1\n")
    monkeypatch.setattr(cache, "_package_dirs", lambda: [pkg])
    monkeypatch.setattr(cache, "ENTRY", "pkga.sub.entry")
    assert sorted(cache.statistics_modules()) == [
        "pkga", "pkga.far", "pkga.lazy", "pkga.sub", "pkga.sub.entry", "pkga.sub.near"]
    cache._packages_lines.cache_clear()
    try:
        lines = cache._packages_lines()
    finally:
        cache._packages_lines.cache_clear()
    assert "1 data.yaml " in lines and "1 lazy.py " in lines and "unused.py" not in lines


def test_code_the_statistics_never_import_is_no_input():
    modules = cache.statistics_modules()
    assert {"pdsac_learner.evaluation.stats", "pdsac_learner.evaluation.expert",
            "hydrone_sim.world"} <= set(modules)
    assert not {"pdsac_learner.imitation", "pdsac_learner.learner_node",
                "pdsac_learner.replay"} & set(modules)
