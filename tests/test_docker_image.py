"""docker/Dockerfile against requirements.lock and the workspace's sources (no Docker needed).

The lock file is the project's single source of versions; inside the image ROS comes from apt, so
the lock's ROS wheels and build tools are expected to be absent there and everything else the
nodes need at run time must be pinned, at the lock's version. Which packages are needed is derived
from requirements.in, the packages' imports and their package.xml files, so a new dependency that
the image lacks fails here instead of at `docker run`.
"""

from __future__ import annotations

import ast
import functools
import importlib.metadata
import json
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCKERFILE = ROOT / "docker" / "Dockerfile"
LOCK = ROOT / "requirements.lock"
REQUIREMENTS_IN = ROOT / "requirements.in"
SRC = ROOT / "ros2_ws" / "src"

# Lock entries the image takes from apt instead (ROS wheels, colcon, cmake) and development-only
# tools that the image does not ship.
APT_PROVIDED = re.compile(r"^(ros-.*|colcon-.*|cmake)$")
DEV_ONLY = {"pytest", "pytest-timeout", "pytest-xdist", "ruff"}
PIN = re.compile(r"(?<![\w.-])([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s\\\"';&|]+)")
ROS_PACKAGE_DEPENDS = ("depend", "build_depend", "buildtool_depend", "exec_depend")


def canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def read_lock(path: Path) -> dict[str, str]:
    pins = {}
    for line in path.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            name, _, version = line.partition("==")
            pins[canonical(name)] = version.strip()
    return pins


def read_requirement_names(path: Path) -> set[str]:
    names = set()
    for line in path.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            names.add(canonical(re.split(r"[\[=<>!~; ]", line, maxsplit=1)[0]))
    return names


def dockerfile_instructions(path: Path) -> list[tuple[str, str]]:
    """(INSTRUCTION, arguments) with line continuations joined and comment lines dropped."""
    instructions, current = [], ""
    for raw in path.read_text().splitlines():
        line = raw.strip()
        if line.startswith("#") or (not line and not current):
            continue
        if line.endswith("\\"):
            current += line[:-1] + " "
            continue
        current += line
        keyword, _, args = current.partition(" ")
        instructions.append((keyword.upper(), args.strip()))
        current = ""
    return instructions


def run_commands(path: Path) -> list[str]:
    return [args for keyword, args in dockerfile_instructions(path) if keyword == "RUN"]


def pip_pins(path: Path) -> dict[str, str]:
    pins = {}
    for command in run_commands(path):
        for part in command.split("&&"):
            if "pip install" in part:
                pins.update({canonical(n): v for n, v in PIN.findall(part)})
    return pins


def apt_packages(path: Path) -> set[str]:
    packages = set()
    for command in run_commands(path):
        for part in command.split("&&"):
            if "apt-get install" in part:
                words = part.split("apt-get install", 1)[1].split()
                packages.update(w for w in words if not w.startswith("-"))
    return packages


@functools.cache
def distributions() -> dict[str, list[str]]:
    """Top-level module -> the installed distributions providing it (in the project's venv)."""
    return importlib.metadata.packages_distributions()


def workspace_packages(src: Path) -> set[str]:
    return {p.parent.name for p in src.glob("*/package.xml")}


@functools.cache
def imported_modules(src: Path) -> dict[str, Path]:
    """Top-level module -> first file importing it, over the packages' code (tests excluded)."""
    found: dict[str, Path] = {}
    for package in sorted(workspace_packages(src)):
        for path in sorted((src / package).rglob("*.py")):
            relative = path.relative_to(src / package)
            if path.name == "setup.py" or "test" in relative.parts[:-1]:
                continue
            for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
                if isinstance(node, ast.Import):
                    names = [alias.name for alias in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    names = [node.module]
                else:
                    continue
                for name in names:
                    found.setdefault(name.split(".")[0], path)
    return found


def package_xml_ros_keys(src: Path) -> dict[str, str]:
    """ROS dependency key -> package.xml naming it (python3-* keys are pip's, in the venv)."""
    keys = {}
    for xml_path in sorted(src.glob("*/package.xml")):
        root = ET.parse(xml_path).getroot()
        for tag in ROS_PACKAGE_DEPENDS:
            for element in root.iter(tag):
                key = (element.text or "").strip()
                if key and not key.startswith("python3-"):
                    keys.setdefault(key, xml_path.parent.name)
    return keys


def ros_apt_name(key: str) -> str:
    return "ros-jazzy-" + key.replace("_", "-")


def pin_problems(dockerfile: Path, lock: Path, requirements_in: Path, src: Path) -> list[str]:
    """Every way the Dockerfile's pip pins and the lock file disagree (empty when they agree)."""
    locked = read_lock(lock)
    pins = pip_pins(dockerfile)
    problems = []
    for name, version in sorted(pins.items()):
        if APT_PROVIDED.match(name):
            problems.append(f"{name}=={version} is pip-installed, but apt provides it in the image")
        elif name not in locked:
            problems.append(f"{name}=={version} is pinned but is not in requirements.lock")
        elif locked[name] != version:
            problems.append(f"{name}=={version} differs from requirements.lock ({locked[name]})")
    needed = {n for n in read_requirement_names(requirements_in) if not APT_PROVIDED.match(n)}
    for name in sorted(needed - DEV_ONLY - set(pins)):
        problems.append(f"{name} (requirements.in) is not pinned in the Dockerfile")
    own = workspace_packages(src)
    vendored = workspace_packages(src.parent / "vendor")  # pip-only stand-ins for apt packages
    for module, path in sorted(imported_modules(src).items()):
        if module in sys.stdlib_module_names or module in own or module == "__future__":
            continue
        dists = {canonical(d) for d in distributions().get(module, [])}
        if any(d.startswith("ros-") for d in dists) or module in vendored:
            continue  # a ROS package (a wheel, or ros2_ws/vendor's): apt's, see apt_problems
        if not dists:
            problems.append(f"{path.relative_to(src)} imports {module}, which nothing installs")
        elif not dists & set(pins):
            problems.append(
                f"{path.relative_to(src)} imports {module} ({', '.join(sorted(dists))}), "
                "which the Dockerfile does not pin"
            )
    constraint = re.compile(r"(?:-c|--constraint)[ =](\S+)")
    copied = {
        args.split()[-1]
        for keyword, args in dockerfile_instructions(dockerfile)
        if keyword == "COPY" and "requirements.lock" in args.split()[:-1]
    }
    for command in run_commands(dockerfile):
        if "pip install" in command and not set(constraint.findall(command)) & copied:
            problems.append("a pip install does not constrain its dependencies with -c LOCK")
    return problems


def apt_problems(dockerfile: Path, src: Path) -> list[str]:
    """ROS packages the workspace needs (package.xml, imports) that the apt list lacks."""
    installed = apt_packages(dockerfile)
    own = workspace_packages(src)
    needed = {k: f"{pkg}/package.xml" for k, pkg in package_xml_ros_keys(src).items()}
    for module, path in imported_modules(src).items():
        if any(canonical(d).startswith("ros-") for d in distributions().get(module, [])):
            needed.setdefault(module, str(path.relative_to(src)))
    return [
        f"{ros_apt_name(key)} (needed by {where}) is not apt-installed"
        for key, where in sorted(needed.items())
        if key not in own and ros_apt_name(key) not in installed
    ]


def test_base_image_is_official_jazzy_ros_base():
    froms = [args for keyword, args in dockerfile_instructions(DOCKERFILE) if keyword == "FROM"]
    assert froms == ["ros:jazzy-ros-base"]


def test_pins_match_the_lock_file():
    assert pin_problems(DOCKERFILE, LOCK, REQUIREMENTS_IN, SRC) == []
    # torch is the one pin whose build matters: the CPU index must be consulted for it.
    assert pip_pins(DOCKERFILE)["torch"] == read_lock(LOCK)["torch"]
    assert any("download.pytorch.org/whl/cpu" in c for c in run_commands(DOCKERFILE))


def test_apt_list_covers_the_workspace_dependencies():
    assert apt_problems(DOCKERFILE, SRC) == []
    # The ROS part of the image really is apt's: the lock's ROS wheels are never pip-installed.
    assert not [n for n in pip_pins(DOCKERFILE) if APT_PROVIDED.match(n)]


def test_workspace_is_built_by_the_venv_python_and_entrypoint_sources_the_overlay():
    runs = run_commands(DOCKERFILE)
    assert any("python3 -m venv --system-site-packages" in c for c in runs)
    # colcon started by the venv's python (its sys.executable) writes venv shebangs.
    colcon_by_venv = 'python "$(command -v colcon)" build'
    assert any(colcon_by_venv in c and "/opt/ros/jazzy/setup.bash" in c for c in runs)
    entrypoint_path = ROOT / "docker" / "entrypoint.sh"
    syntax = subprocess.run(["bash", "-n", str(entrypoint_path)], capture_output=True, text=True)
    assert syntax.returncode == 0, syntax.stderr
    assert os.access(entrypoint_path, os.X_OK)
    entrypoint = entrypoint_path.read_text()
    assert "source /opt/ros/jazzy/setup.bash" in entrypoint
    assert "source /opt/hydrone/ws/install/local_setup.bash" in entrypoint
    assert entrypoint.rstrip().endswith('exec "$@"')
    copies = {
        args.split()[-1]: args.split()[-2]
        for keyword, args in dockerfile_instructions(DOCKERFILE)
        if keyword == "COPY"
    }
    assert copies["/opt/hydrone/entrypoint.sh"] == "docker/entrypoint.sh"
    entry = [
        args for keyword, args in dockerfile_instructions(DOCKERFILE) if keyword == "ENTRYPOINT"
    ]
    assert json.loads(entry[-1])[-1] == "/opt/hydrone/entrypoint.sh"


def test_dockerignore_keeps_every_copied_path():
    """Each COPY source is re-included by Dockerfile.dockerignore (else the build fails)."""
    ignore = (ROOT / "docker" / "Dockerfile.dockerignore").read_text().splitlines()
    kept = {line[1:] for line in ignore if line.startswith("!")}
    for keyword, args in dockerfile_instructions(DOCKERFILE):
        if keyword == "COPY":
            sources = [a for a in args.split()[:-1] if not a.startswith("--")]
            for source in sources:
                assert source in kept, f"COPY {source} is excluded by Dockerfile.dockerignore"
                assert (ROOT / source).exists(), f"COPY {source}: no such path"


def _broken_copy(tmp_path: Path, replacements: list[tuple[str, str]]) -> Path:
    text = DOCKERFILE.read_text()
    for old, new in replacements:
        assert old in text, f"test fixture out of date: {old!r} not in the Dockerfile"
        text = text.replace(old, new)
    path = tmp_path / "Dockerfile"
    path.write_text(text)
    return path


def test_checks_catch_a_drifted_dockerfile(tmp_path):
    torch_version = read_lock(LOCK)["torch"]
    broken = _broken_copy(
        tmp_path,
        [
            (f"torch=={torch_version}", "torch==0.0.1"),
            (f"gymnasium=={read_lock(LOCK)['gymnasium']} \\\n", ""),
            ("        ros-jazzy-nav-msgs \\\n", ""),
            ("-c /opt/hydrone/requirements.lock", "-c /elsewhere.txt"),
        ],
    )
    problems = "\n".join(pin_problems(broken, LOCK, REQUIREMENTS_IN, SRC))
    assert f"torch==0.0.1 differs from requirements.lock ({torch_version})" in problems
    assert "gymnasium (requirements.in) is not pinned" in problems
    assert "does not constrain its dependencies" in problems
    assert "ros-jazzy-nav-msgs (needed by" in "\n".join(apt_problems(broken, SRC))

    wheel = _broken_copy(tmp_path, [("pyyaml==", "ros-jazzy-rclpy==7.1.6 pyyaml==")])
    assert any(
        p.startswith("ros-jazzy-rclpy==7.1.6 is pip-installed")
        for p in pin_problems(wheel, LOCK, REQUIREMENTS_IN, SRC)
    )


def test_checks_catch_an_import_the_image_lacks(tmp_path):
    src = tmp_path / "src"
    shutil.copytree(SRC, src, ignore=shutil.ignore_patterns("__pycache__"))
    module = src / "pdsac_learner" / "pdsac_learner" / "extra.py"
    module.write_text("import pytest\nimport no_such_module_anywhere\nimport sensor_msgs.msg\n")
    (src / "pdsac_learner" / "package.xml").write_text(
        (src / "pdsac_learner" / "package.xml")
        .read_text()
        .replace("<exec_depend>rclpy</exec_depend>", "<exec_depend>tf2_ros</exec_depend>")
    )
    problems = "\n".join(pin_problems(DOCKERFILE, LOCK, REQUIREMENTS_IN, src))
    assert "pdsac_learner/extra.py imports pytest (pytest), which the Dockerfile does not pin" in (
        problems
    )
    assert "imports no_such_module_anywhere, which nothing installs" in problems
    assert "sensor_msgs" not in problems  # a ROS module: apt's, not a pin
    apt = apt_problems(DOCKERFILE, src)
    assert apt == ["ros-jazzy-tf2-ros (needed by pdsac_learner/package.xml) is not apt-installed"]


def test_dockerfile_parser_joins_continuations_and_drops_comments(tmp_path):
    path = tmp_path / "Dockerfile"
    path.write_text("RUN pip install \\\n  # a comment\n  numpy==1.0 \\\n  x==2\n")
    assert dockerfile_instructions(path) == [("RUN", "pip install  numpy==1.0  x==2")]
    assert pip_pins(path) == {"numpy": "1.0", "x": "2"}
