"""docker/compose.yaml and the `ros2 run` lines of docker/README.md, against the workspace.

No Docker engine is needed: the files are parsed, and each `ros2 run` is checked against what the
packages offer, derived from their sources (setup.py entry points, config/*.yaml, the node
modules' parameter declarations), so renaming an executable or a parameter without updating
docker/ fails here. The pairs' ROS domains are checked the way the nodes compute them.
"""

from __future__ import annotations

import ast
import functools
import re
import shlex
import shutil
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
DOCKER = ROOT / "docker"
COMPOSE = DOCKER / "compose.yaml"
HOSTS_OVERRIDE = DOCKER / "compose.hosts.yaml"
README = DOCKER / "README.md"
SRC = ROOT / "ros2_ws" / "src"

# Parameters every rclpy node has besides its own.
BUILTIN_PARAMETERS = {"use_sim_time", "start_type_description_service"}
LEARNER, SIM, ACTOR = ("pdsac_learner", "learner"), ("hydrone_sim", "sim"), ("pdsac_actor", "actor")
# --ros-args flags that take a value (besides -p / --param).
ROS_ARG_FLAGS_WITH_VALUE = {"-r", "--remap", "--params-file", "--log-level", "-e", "--enclave"}
INTERPOLATION = re.compile(r"\$\{([A-Za-z_][A-Za-z0-9_]*)(?::?-([^}]*))?\}")


def domain_problem(domain: int) -> str | None:
    # ROS 2 docs: on Linux 0..101 and 215..232 stay clear of the ephemeral port range.
    if 0 <= domain <= 101 or 215 <= domain <= 232:
        return None
    return f"domain {domain} is outside 0..101 and 215..232"


@dataclass
class Package:
    name: str
    executables: set[str]
    parameters: set[str]
    defaults: dict[str, object] = field(default_factory=dict)


def _flatten(params: dict, prefix: str = "") -> dict[str, object]:
    flat = {}
    for key, value in params.items():
        if isinstance(value, dict):
            flat.update(_flatten(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def config_defaults(package_dir: Path) -> dict[str, object]:
    """Every ros__parameters entry of the package's config/*.yaml (nested keys joined by '.')."""
    defaults: dict[str, object] = {}
    for path in sorted((package_dir / "config").glob("*.yaml")):
        for section in (yaml.safe_load(path.read_text()) or {}).values():
            if isinstance(section, dict) and isinstance(section.get("ros__parameters"), dict):
                for key, value in _flatten(section["ros__parameters"]).items():
                    defaults.setdefault(key, value)
    return defaults


def console_scripts(setup_py: Path) -> set[str]:
    """Executable names of setup(entry_points={"console_scripts": [...]}) (parsed, not run)."""
    for node in ast.walk(ast.parse(setup_py.read_text())):
        if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "setup":
            for keyword in node.keywords:
                if keyword.arg == "entry_points":
                    scripts = ast.literal_eval(keyword.value).get("console_scripts", [])
                    return {script.split("=", 1)[0].strip() for script in scripts}
    return set()


def _string_literals(tree: ast.AST) -> set[str]:
    return {
        n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str)
    }


def declared_in_code(tree: ast.AST) -> set[str]:
    """Names the code declares: declare_parameter("name", ...) and the keys of module-level
    dicts whose name says they hold parameters (e.g. NODE_PARAMS = {"stepping": ...})."""
    names = set()
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Call)
            and getattr(node.func, "attr", None) == "declare_parameter"
            and node.args
            and isinstance(node.args[0], ast.Constant)
        ):
            names.add(node.args[0].value)
    for node in getattr(tree, "body", []):
        target = node.target if isinstance(node, ast.AnnAssign) else None
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            target = node.targets[0]
        if (
            isinstance(target, ast.Name)
            and "PARAM" in target.id.upper()
            and isinstance(node.value, ast.Dict)
        ):
            names |= {k.value for k in node.value.keys if isinstance(k, ast.Constant)}
    return names


@functools.cache
def load_workspace(src: Path) -> dict[str, Package]:
    """Each package's executables and parameter names, derived from its sources:
    its own config/*.yaml entries, names declared in its code, and the config entries of the
    workspace packages it depends on that its code names (e.g. the actor's pdsac.yaml keys)."""
    package_dirs = {p.parent.name: p.parent for p in src.glob("*/package.xml")}
    configs = {name: config_defaults(path) for name, path in package_dirs.items()}
    packages = {}
    for name, path in package_dirs.items():
        if not (path / "setup.py").is_file():
            continue  # ament_cmake interface package: no executables
        trees = [
            ast.parse(py.read_text(), filename=str(py))
            for py in sorted(path.rglob("*.py"))
            if py.name != "setup.py" and "test" not in py.relative_to(path).parts[:-1]
        ]
        literals = set().union(*(_string_literals(t) for t in trees))
        parameters = set(configs[name]) | BUILTIN_PARAMETERS
        parameters |= set().union(*(declared_in_code(t) for t in trees))
        root = ET.parse(path / "package.xml").getroot()
        for dependency in {(e.text or "").strip() for e in root.iter("exec_depend")}:
            parameters |= set(configs.get(dependency, {})) & literals
        packages[name] = Package(
            name, console_scripts(path / "setup.py"), parameters, configs[name]
        )
    return packages


@dataclass
class RosRun:
    package: str
    executable: str
    parameters: dict[str, str]


def interpolate(text: str) -> str:
    """Compose's ${VAR:-default} / ${VAR-default} / ${VAR} with every variable unset."""
    return INTERPOLATION.sub(lambda m: m.group(2) or "", text).replace("$$", "$")


# Executables whose own command line takes plain arguments (argparse), not only --ros-args.
PLAIN_ARGUMENTS = {("pdsac_actor", "send_goal")}


def parse_ros2_run(
    argv: list[str], packages: dict[str, Package]
) -> tuple[RosRun | None, list[str]]:
    """The package, executable and -p parameters of `ros2 run PKG EXE [--ros-args ...]`, and
    what is wrong with them."""
    if argv[:2] != ["ros2", "run"] or len(argv) < 4:
        return None, [f"command {shlex.join(argv)!r} is not `ros2 run PACKAGE EXECUTABLE ...`"]
    package, executable, rest = argv[2], argv[3], argv[4:]
    problems = []
    if package not in packages:
        return None, [f"package {package} is not in the workspace ({', '.join(sorted(packages))})"]
    if executable not in packages[package].executables:
        problems.append(
            f"{package} has no executable {executable} "
            f"({', '.join(sorted(packages[package].executables))})"
        )
    parameters: dict[str, str] = {}
    in_ros_args, i = False, 0
    while i < len(rest):
        word = rest[i]
        if word == "--ros-args":
            in_ros_args = True
        elif word == "--" and in_ros_args:
            in_ros_args = False
        elif not in_ros_args and (package, executable) not in PLAIN_ARGUMENTS:
            problems.append(f"argument {word!r} is not a ROS argument (use --ros-args -p k:=v)")
        elif word in ("-p", "--param"):
            i += 1
            name, sep, value = (rest[i] if i < len(rest) else "").partition(":=")
            if not sep or not name:
                problems.append(f"-p {name!r} is not name:=value")
            elif name not in packages[package].parameters:
                problems.append(f"{package}/{executable} has no parameter {name}")
            else:
                parameters[name] = value
        elif word in ROS_ARG_FLAGS_WITH_VALUE:
            i += 1
        i += 1
    return RosRun(package, executable, parameters), problems


def service_command(service: dict) -> list[str]:
    command = service.get("command") or []
    argv = shlex.split(command) if isinstance(command, str) else [str(c) for c in command]
    return [interpolate(word) for word in argv]


def service_environment(service: dict) -> dict[str, str]:
    environment = service.get("environment") or {}
    if isinstance(environment, list):
        environment = dict(entry.partition("=")[::2] for entry in environment)
    return {k: interpolate(str(v)) for k, v in environment.items() if v is not None}


def parameter(run: RosRun, packages: dict[str, Package], name: str) -> str:
    """The value a node sees: the -p override, else its package's YAML default."""
    return run.parameters.get(name, str(packages[run.package].defaults.get(name, "")))


def as_int(text: str, what: str, problems: list[str]) -> int | None:
    try:
        return int(text)
    except ValueError:
        problems.append(f"{what} is {text!r}, not an integer")
        return None


def compose_problems(compose_path: Path, src: Path) -> list[str]:
    """Everything wrong with a compose file of the learner + sim/actor pairs (empty: none)."""
    packages = load_workspace(src)
    document = yaml.safe_load(compose_path.read_text())
    services = document.get("services") or {}
    problems: list[str] = []
    runs: dict[str, RosRun] = {}
    for name, service in services.items():
        run, errors = parse_ros2_run(service_command(service), packages)
        problems += [f"{name}: {e}" for e in errors]
        if run:
            runs[name] = run
        environment = service_environment(service)
        # rcl takes an unset range as LOCALHOST: it must be set, and reach other containers.
        if environment.get("ROS_AUTOMATIC_DISCOVERY_RANGE") not in (
            "SUBNET",
            "SYSTEM_DEFAULT",
        ):
            problems.append(f"{name}: ROS_AUTOMATIC_DISCOVERY_RANGE must reach other containers")
        for volume in service.get("volumes") or []:
            source = str(volume).split(":", 1)[0]
            if not source.startswith((".", "/", "~")) and source not in (
                document.get("volumes") or {}
            ):
                problems.append(f"{name}: volume {source} is not declared under volumes:")

    def domain_of(name: str) -> int | None:
        value = service_environment(services[name]).get("ROS_DOMAIN_ID")
        if value is None:
            problems.append(f"{name}: no ROS_DOMAIN_ID")
            return None
        return as_int(value, f"{name}: ROS_DOMAIN_ID", problems)

    learners = [n for n, r in runs.items() if (r.package, r.executable) == LEARNER]
    sims = [n for n, r in runs.items() if (r.package, r.executable) == SIM]
    actors = [n for n, r in runs.items() if (r.package, r.executable) == ACTOR]
    if len(learners) != 1:
        return problems + [f"expected one learner service, found {len(learners)}"]
    learner = learners[0]
    learner_run = runs[learner]
    learner_domain = domain_of(learner)  # the learner joins its ROS_DOMAIN_ID
    run_dir = parameter(learner_run, packages, "run_dir")
    mounts = [str(v).split(":")[1] for v in services[learner].get("volumes") or [] if ":" in str(v)]
    if not any(run_dir == m or run_dir.startswith(m.rstrip("/") + "/") for m in mounts):
        problems.append(f"{learner}: run_dir {run_dir!r} is not on a volume ({mounts or 'none'})")

    sim_domains: dict[int, str] = {}
    for name in sims:
        domain = domain_of(name)
        if domain is None:
            continue
        if domain in sim_domains:
            problems.append(f"{name} and {sim_domains[domain]} share domain {domain}")
        sim_domains[domain] = name
    actor_ids: dict[int, str] = {}
    served: set[int] = set()
    for name in actors:
        run = runs[name]
        actor_id = as_int(parameter(run, packages, "actor_id"), f"{name}: actor_id", problems)
        base = as_int(
            parameter(run, packages, "sim_domain_base"), f"{name}: sim_domain_base", problems
        )
        joins = as_int(
            parameter(run, packages, "learner_domain"), f"{name}: learner_domain", problems
        )
        if None in (actor_id, base, joins):
            continue
        if actor_id in actor_ids:
            problems.append(f"{name} and {actor_ids[actor_id]} have the same actor_id {actor_id}")
        actor_ids[actor_id] = name
        if joins != learner_domain:
            problems.append(f"{name}: learner_domain {joins} is not the learner's {learner_domain}")
        sim_domain = base + actor_id
        if sim_domain not in sim_domains:
            problems.append(f"{name}: no sim service on its domain {sim_domain}")
        elif sim_domain in served:
            problems.append(f"{name}: another actor already uses the sim on domain {sim_domain}")
        served.add(sim_domain)
        env_domain = service_environment(services[name]).get("ROS_DOMAIN_ID")
        if env_domain is not None and env_domain not in (str(sim_domain), str(joins)):
            problems.append(f"{name}: ROS_DOMAIN_ID {env_domain} is neither of its domains")
    for domain, name in sim_domains.items():
        if domain not in served:
            problems.append(f"{name}: no actor drives the sim on domain {domain}")
    if learner_domain in sim_domains:
        problems.append(f"{sim_domains[learner_domain]}: on the learner's domain {learner_domain}")
    for domain in {learner_domain, *sim_domains} - {None}:
        if (why := domain_problem(domain)) is not None:
            problems.append(why)
    roles = {parameter(runs[n], packages, "role") for n in actors}
    if actors and roles != {"evaluate", "explore"}:
        problems.append(f"actors need one evaluator and explorers, roles are {sorted(roles)}")

    n_actors = as_int(
        parameter(learner_run, packages, "n_actors") or "0", f"{learner}: n_actors", problems
    )
    if n_actors is not None and actor_ids and sorted(actor_ids) != list(range(n_actors or 0)):
        problems.append(
            f"{learner}: n_actors {n_actors}, but the actor ids are {sorted(actor_ids)}"
        )
    return problems


def readme_ros2_runs(readme: Path) -> list[list[str]]:
    """Each `ros2 run ...` command of the README's shell code blocks (continuations joined)."""
    commands, in_block, in_shell, text = [], False, False, ""
    for line in readme.read_text().splitlines():
        if line.startswith("```"):
            in_block = not in_block
            in_shell = in_block and line.strip() in ("```bash", "```sh", "```")
            continue
        if not in_shell:
            continue
        text += line.rstrip("\\") + " " if line.endswith("\\") else line + "\n"
    for line in text.splitlines():
        words = shlex.split(line, comments=True)
        for start in range(len(words) - 1):
            if words[start : start + 2] == ["ros2", "run"]:
                end = next(
                    (i for i in range(start, len(words)) if words[i] in ("&&", "|", ";")), None
                )
                commands.append(words[start:end])
    return commands


def test_compose_file_matches_the_workspace():
    assert compose_problems(COMPOSE, SRC) == []


def test_compose_starts_a_learner_and_two_pairs_on_distinct_domains():
    services = yaml.safe_load(COMPOSE.read_text())["services"]
    packages = load_workspace(SRC)
    domains = {n: service_environment(s)["ROS_DOMAIN_ID"] for n, s in services.items()}
    runs = {n: parse_ros2_run(service_command(s), packages)[0] for n, s in services.items()}
    kinds = sorted((r.package, r.executable) for r in runs.values())
    assert kinds == sorted([LEARNER, SIM, SIM, ACTOR, ACTOR])
    sim_domains = [domains[n] for n, r in runs.items() if (r.package, r.executable) == SIM]
    assert len(set(sim_domains)) == 2 and domains["learner"] not in sim_domains


def test_every_container_uses_the_udp_profile_the_image_ships():
    services = yaml.safe_load(COMPOSE.read_text())["services"]
    dockerfile = (DOCKER / "Dockerfile").read_text()
    copied = re.search(r"^COPY docker/fastdds_udp.xml (\S+)$", dockerfile, re.MULTILINE)
    assert copied, "the Dockerfile does not copy docker/fastdds_udp.xml"
    for name, service in services.items():
        assert service_environment(service)["FASTRTPS_DEFAULT_PROFILES_FILE"] == copied.group(1), (
            name
        )
    profiles = ET.parse(DOCKER / "fastdds_udp.xml").getroot()
    ns = {"f": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
    participant = profiles.find("f:participant[@is_default_profile='true']", ns)
    assert participant.findtext("f:rtps/f:useBuiltinTransports", namespaces=ns) == "false"
    used = {t.text for t in participant.findall("f:rtps/f:userTransports/f:transport_id", ns)}
    types = {
        d.findtext("f:type", namespaces=ns)
        for d in profiles.findall("f:transport_descriptors/f:transport_descriptor", ns)
        if d.findtext("f:transport_id", namespaces=ns) in used
    }
    assert types == {"UDPv4"}


def test_hosts_override_puts_every_service_on_the_host_network():
    services = yaml.safe_load(COMPOSE.read_text())["services"]
    override = yaml.safe_load(HOSTS_OVERRIDE.read_text())["services"]
    assert set(override) == set(services)
    assert {s.get("network_mode") for s in override.values()} == {"host"}


def test_readme_commands_name_real_executables_and_parameters():
    packages = load_workspace(SRC)
    commands = readme_ros2_runs(README)
    assert len(commands) >= 4
    problems = [p for argv in commands for p in parse_ros2_run(argv, packages)[1]]
    assert problems == []


def test_readme_recipe_for_a_third_pair_gives_a_valid_compose_file(tmp_path):
    """The README's "Scale K" blocks, appended to compose.yaml with n_actors:=3, check clean."""
    readme = README.read_text()
    section = readme[readme.index("## Scale K") :]
    block = section[section.index("```yaml\n") + len("```yaml\n") : section.index("\n```\n")]
    text = COMPOSE.read_text()
    assert "\nvolumes:\n" in text and "n_actors:=2" in text
    text = text.replace("\nvolumes:\n", "\n" + block + "\n\nvolumes:\n")
    scaled = tmp_path / "compose.yaml"
    scaled.write_text(text.replace("n_actors:=2", "n_actors:=3"))
    assert compose_problems(scaled, SRC) == []
    assert {"sim_2", "actor_2"} <= set(yaml.safe_load(scaled.read_text())["services"])
    scaled.write_text(text)  # the recipe says to raise n_actors: forgetting it is caught
    assert compose_problems(scaled, SRC) == ["learner: n_actors 2, but the actor ids are [0, 1, 2]"]


def _broken_compose(tmp_path: Path, replacements: list[tuple[str, str]]) -> list[str]:
    text = COMPOSE.read_text()
    for old, new in replacements:
        assert old in text, f"test fixture out of date: {old!r} not in compose.yaml"
        text = text.replace(old, new)
    broken = tmp_path / "compose.yaml"
    broken.write_text(text)
    return compose_problems(broken, SRC)


def test_checks_catch_a_drifted_compose_file(tmp_path):
    problems = _broken_compose(
        tmp_path,
        [
            ("role:=evaluate", "rol:=evaluate"),  # parameter misspelt
            (
                'ROS_DOMAIN_ID: "12"\n    command: [ros2, run, hydrone_sim',
                'ROS_DOMAIN_ID: "11"\n    command: [ros2, run, hydrone_sim',
            ),  # two sims, one domain
            ("      - runs:/runs\n", ""),  # run directory off the volume
            ("n_actors:=2", "n_actors:=5"),
            ("ROS_AUTOMATIC_DISCOVERY_RANGE: SUBNET", "ROS_AUTOMATIC_DISCOVERY_RANGE: LOCALHOST"),
        ],
    )
    assert "sim_0: ROS_AUTOMATIC_DISCOVERY_RANGE must reach other containers" in problems
    assert "actor_0: pdsac_actor/actor has no parameter rol" in problems
    assert "sim_1 and sim_0 share domain 11" in problems
    assert "actor_1: another actor already uses the sim on domain 12" not in problems
    assert "actor_1: no sim service on its domain 12" in problems
    assert "learner: run_dir '/runs/compose' is not on a volume (none)" in problems
    assert "learner: n_actors 5, but the actor ids are [0, 1]" in problems

    renamed = _broken_compose(
        tmp_path, [("- learner\n      - --ros-args", "- learnr\n      - --ros-args")]
    )
    assert "learner: pdsac_learner has no executable learnr (episode_stats, eval_run, evaluate, export, generalization, learner, q_grid, train_local)" in (
        renamed
    )
    same_domain = _broken_compose(
        tmp_path,
        [
            (
                'ROS_DOMAIN_ID: "10"\n    volumes:\n      - runs:/runs',
                'ROS_DOMAIN_ID: "11"\n    volumes:\n      - runs:/runs',
            )
        ],
    )
    assert "actor_0: learner_domain 10 is not the learner's 11" in same_domain
    assert "sim_0: on the learner's domain 11" in same_domain
    # The learner's domain is its ROS_DOMAIN_ID; the old parameter is caught as unknown.
    old_param = _broken_compose(
        tmp_path, [("      - -p\n      - n_actors:=2\n",
                    "      - -p\n      - learner_domain:=10\n      - -p\n      - n_actors:=2\n")])
    assert "learner: pdsac_learner/learner has no parameter learner_domain" in old_param


def test_checks_catch_a_parameter_renamed_in_a_package(tmp_path):
    src = tmp_path / "src"
    shutil.copytree(SRC, src, ignore=shutil.ignore_patterns("__pycache__"))
    actor_yaml = src / "pdsac_actor" / "config" / "actor.yaml"
    assert "    sim_domain_base:" in actor_yaml.read_text()
    actor_yaml.write_text(
        actor_yaml.read_text().replace("    sim_domain_base:", "    sim_domain_first:")
    )
    setup_py = src / "hydrone_sim" / "setup.py"
    setup_py.write_text(setup_py.read_text().replace('"sim = ', '"simulator = '))
    problems = compose_problems(COMPOSE, src)
    assert "actor_0: pdsac_actor/actor has no parameter sim_domain_base" in problems
    assert "sim_0: hydrone_sim has no executable sim (simulator)" in problems


def test_parser_reads_compose_interpolation_and_readme_continuations(tmp_path):
    assert interpolate("world:=${HYDRONE_WORLD:-env2}") == "world:=env2"
    assert interpolate("x${UNSET}y$$z") == "xy$z"
    readme = tmp_path / "README.md"
    readme.write_text(
        "```bash\ndocker run IMAGE \\\n  ros2 run a b --ros-args \\\n  -p x:=1\n```\n"
        "```yaml\ncommand: ros2 run c d\n```\n"
    )
    assert readme_ros2_runs(readme) == [["ros2", "run", "a", "b", "--ros-args", "-p", "x:=1"]]
