"""The packages' layout rules: no import cycle inside hydrone_sim, pdsac_learner or pdsac_actor,
no module over ~400 lines without the reason in its docstring.

The import graph is static (the `ast` of every module, nothing imported): an edge A -> B for every
`import` / `from ... import` in A, at module level, inside a function or under TYPE_CHECKING,
that names a module of the package (`from pkg.mod import name` counts as pkg.mod.name where that
is a module, else pkg.mod). graphlib finds the cycle.
"""

from __future__ import annotations

import ast
import graphlib
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "ros2_ws" / "src"
PACKAGES = ("hydrone_sim", "pdsac_learner", "pdsac_actor")  # the Python packages
PACKAGE_DIR = SRC / "pdsac_learner" / "pdsac_learner"
MAX_LINES = 400
REASON = "longer than"  # the sentence a longer module's docstring gives its reason in


def module_files(package_dir: Path) -> dict[str, Path]:
    """Dotted module name -> file, for every .py under package_dir (a package's is __init__.py)."""
    root = package_dir.name
    modules = {}
    for path in sorted(package_dir.rglob("*.py")):
        parts = [root, *path.relative_to(package_dir).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        modules[".".join(parts)] = path
    return modules


def _resolve(name: str, modules: dict[str, Path]) -> str | None:
    """The longest prefix of the dotted `name` that is a module of the package, if any."""
    parts = name.split(".")
    for k in range(len(parts), 0, -1):
        candidate = ".".join(parts[:k])
        if candidate in modules:
            return candidate
    return None


def import_graph(package_dir: Path) -> dict[str, set[str]]:
    """Module -> the package's modules it imports (anywhere in its body)."""
    modules = module_files(package_dir)
    graph: dict[str, set[str]] = {}
    for module, path in modules.items():
        is_package = path.name == "__init__.py"
        deps = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:  # relative: from the module's package, `level` steps up
                    anchor = module.split(".")
                    anchor = anchor[:len(anchor) - node.level + (1 if is_package else 0)]
                    base = ".".join(anchor + ([base] if base else []))
                names = [f"{base}.{alias.name}" for alias in node.names]
            else:
                continue
            for name in names:
                target = _resolve(name, modules)
                if target is not None and target != module:
                    deps.add(target)
        graph[module] = deps
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle, each module importing the next (the first repeated at the end), or None."""
    try:
        tuple(graphlib.TopologicalSorter(graph).static_order())
    except graphlib.CycleError as err:
        return list(reversed(err.args[1]))  # graphlib follows the edges backwards
    return None


def unexplained_long_modules(package_dir: Path) -> list[str]:
    """'module (N lines)' for each module over MAX_LINES whose docstring lacks REASON."""
    out = []
    for module, path in module_files(package_dir).items():
        text = path.read_text()
        lines = len(text.splitlines())
        if lines > MAX_LINES and REASON not in (ast.get_docstring(ast.parse(text)) or ""):
            out.append(f"{module} ({lines} lines)")
    return out


def test_the_graph_sees_module_function_level_and_type_checking_imports(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from pkg.sub import b\n")
    (pkg / "sub" / "b.py").write_text("def f():\n    from pkg.sub.c import g\n    return g\n")
    (pkg / "sub" / "c.py").write_text(
        "from typing import TYPE_CHECKING\nimport numpy\nif TYPE_CHECKING:\n    from .. import a\n")
    graph = import_graph(pkg)
    assert graph == {"pkg": set(), "pkg.sub": set(), "pkg.a": {"pkg.sub.b"},
                     "pkg.sub.b": {"pkg.sub.c"}, "pkg.sub.c": {"pkg.a"}}
    cycle = find_cycle(graph)
    assert cycle is not None and cycle[0] == cycle[-1] and len(cycle) == 4
    assert all(b in graph[a] for a, b in zip(cycle, cycle[1:], strict=False))  # a imports b
    (pkg / "sub" / "c.py").write_text("import pkg.sub\n")
    assert find_cycle(import_graph(pkg)) is None


def test_the_graph_is_the_real_one():
    # the CLI's function-level imports of the evaluation tools show
    assert {"pdsac_learner.evaluation.loop", "pdsac_learner.evaluation.figures",
            "pdsac_learner.evaluation.bag"} <= import_graph(PACKAGE_DIR)["pdsac_learner.evaluate"]


@pytest.mark.parametrize("package", PACKAGES)
def test_no_import_cycle(package):
    graph = import_graph(SRC / package / package)
    assert len(graph) > 5  # the package was found
    cycle = find_cycle(graph)
    assert cycle is None, f"import cycle in {package}: " + " -> ".join(cycle)


def test_the_length_rule_wants_the_reason_in_the_docstring(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    body = "x = 1\n" * MAX_LINES
    (pkg / "short.py").write_text('"""Short."""\n' + "x = 1\n" * (MAX_LINES - 1))
    (pkg / "long.py").write_text('"""Long."""\n' + body)
    (pkg / "said.py").write_text('"""Said. It is longer than 400 lines because ..."""\n' + body)
    (pkg / "comment.py").write_text('"""Said elsewhere."""\n# longer than 400 lines\n' + body)
    assert sorted(unexplained_long_modules(pkg)) == [f"pkg.comment ({MAX_LINES + 2} lines)",
                                                     f"pkg.long ({MAX_LINES + 1} lines)"]


@pytest.mark.parametrize("package", PACKAGES)
def test_no_module_is_over_400_lines_without_a_reason(package):
    package_dir = SRC / package / package
    assert len(module_files(package_dir)) > 5  # the package was found
    unexplained = unexplained_long_modules(package_dir)
    assert not unexplained, (f"over {MAX_LINES} lines without a reason in the docstring (a "
                             f"sentence with {REASON!r}): " + ", ".join(unexplained))
