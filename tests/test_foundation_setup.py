"""The foundation: bootstrap is a quick no-op when up to date, setup.bash gives a working shell,
the packages follow the ROS conventions, and hydrone_msgs serializes straight from numpy."""

from __future__ import annotations

import array
import shutil
import subprocess
import time
import xml.etree.ElementTree as ET
from configparser import ConfigParser
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
PY_PACKAGES = ["hydrone_sim", "pdsac_learner", "pdsac_actor"]


def test_bootstrap_is_a_fast_noop_when_up_to_date():
    subprocess.run(["scripts/bootstrap.sh"], cwd=ROOT, check=True, capture_output=True)
    start = time.monotonic()
    out = subprocess.run(["scripts/bootstrap.sh"], cwd=ROOT, check=True, capture_output=True,
                         text=True)
    elapsed = time.monotonic() - start
    assert elapsed < 10.0, f"second bootstrap took {elapsed:.1f} s"
    assert "installing" not in out.stdout and "colcon build" not in out.stdout


def test_setup_bash_gives_venv_overlay_ros2_and_domain():
    script = ("source setup.bash && command -v python && command -v ros2 && "
              "echo domain=$ROS_DOMAIN_ID range=$ROS_AUTOMATIC_DISCOVERY_RANGE && "
              "python -c 'import hydrone_msgs.msg, rclpy; print(\"imports-ok\")'")
    out = subprocess.run(["bash", "-c", script], cwd=ROOT, capture_output=True, text=True,
                         env={"PATH": "/usr/bin:/bin", "HOME": str(Path.home())}, timeout=60)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0] == str(ROOT / ".venv/bin/python")
    assert lines[1].endswith("ros2")
    assert "domain=17 range=LOCALHOST" in out.stdout
    assert "imports-ok" in out.stdout


@pytest.mark.slow
def test_bootstrap_reports_an_unavailable_package_in_one_line(tmp_path):
    # A copy of the bootstrap against a lock that names a package no index has.
    work = tmp_path / "repo"
    (work / "scripts").mkdir(parents=True)
    for name in ("bootstrap.sh", "env.sh"):
        (work / "scripts" / name).write_bytes((ROOT / "scripts" / name).read_bytes())
        (work / "scripts" / name).chmod(0o755)
    (work / "requirements.lock").write_text("no-such-package-hydrone-xyz==9.9.9\n")
    out = subprocess.run(["bash", "scripts/bootstrap.sh"], cwd=work, capture_output=True,
                         text=True, timeout=300)
    assert out.returncode != 0
    errors = [line for line in out.stderr.splitlines() if line.startswith("bootstrap:")]
    assert len(errors) == 1 and "no-such-package-hydrone-xyz" in errors[0], out.stderr
    assert "Traceback" not in out.stderr


@pytest.mark.slow
def test_bootstrap_refills_a_recreated_venv(tmp_path):
    # The lock's stamp must go with the venv: a deleted .venv is refilled, not trusted.
    work = tmp_path / "repo"
    (work / "scripts").mkdir(parents=True)
    for name in ("bootstrap.sh", "env.sh"):
        (work / "scripts" / name).write_bytes((ROOT / "scripts" / name).read_bytes())
    (work / "requirements.lock").write_text("# nothing pinned\n")

    def bootstrap() -> str:  # it stops later (no colcon in this venv); the pip step is ours
        return subprocess.run(["bash", "scripts/bootstrap.sh"], cwd=work, capture_output=True,
                              text=True, timeout=300).stdout

    assert "installing the pinned packages" in bootstrap()
    assert (work / ".venv" / "hydrone-lock.sha").is_file()
    assert "installing the pinned packages" not in bootstrap()
    shutil.rmtree(work / ".venv")
    assert "installing the pinned packages" in bootstrap()


@pytest.mark.parametrize("pkg", PY_PACKAGES)
def test_ament_python_package_conventions(pkg):
    src = ROOT / "ros2_ws/src" / pkg
    manifest = ET.parse(src / "package.xml").getroot()
    assert manifest.get("format") == "3"
    assert manifest.findtext("export/build_type") == "ament_python"
    assert "@" in manifest.find("maintainer").get("email")
    cfg = ConfigParser()
    cfg.read(src / "setup.cfg")
    assert cfg["develop"]["script_dir"] == f"$base/lib/{pkg}"
    assert cfg["install"]["install_scripts"] == f"$base/lib/{pkg}"
    assert (src / "resource" / pkg).exists()
    # Installed: the ament index marker and the config YAMLs under share/<pkg>/config.
    install = ROOT / "ros2_ws/install" / pkg
    assert (install / "share/ament_index/resource_index/packages" / pkg).exists()
    for yaml_file in (src / "config").glob("*.yaml"):
        assert (install / "share" / pkg / "config" / yaml_file.name).exists()


def test_hydrone_msgs_fields_and_numpy_fast_path():
    from hydrone_msgs.msg import EpisodeStats, PolicyWeights, SimStatus, TransitionBatch
    from hydrone_msgs.srv import ResetSim
    from rclpy.serialization import deserialize_message, serialize_message

    fields = TransitionBatch.get_fields_and_field_types()
    for name in ("actor_id", "policy_version", "obs", "actions", "rewards", "next_obs",
                 "n_steps", "terminated", "priorities"):
        assert name in fields
    assert fields["obs"] == "sequence<float>"
    assert "architecture" in PolicyWeights.get_fields_and_field_types()
    assert EpisodeStats.OUTCOME_ARRIVED == 1 and EpisodeStats.OUTCOME_COLLISION == 2
    # episode_stats reads episodes.csv without ROS, so it keeps a copy of the codes: keep it equal
    from pdsac_learner.evaluation.episode_stats import OUTCOMES
    assert OUTCOMES == {getattr(EpisodeStats, f"OUTCOME_{name.upper()}"): name
                        for name in ("arrived", "collision", "timeout", "aborted")}
    assert "in_contact" in SimStatus.get_fields_and_field_types()
    assert "seed" in ResetSim.Request.get_fields_and_field_types()

    n, d = 50, 26
    obs = np.random.default_rng(0).standard_normal((n, d)).astype(np.float32)
    msg = TransitionBatch(actor_id=3, batch_size=n, obs_dim=d, act_dim=3)
    msg.obs = array.array("f", obs.tobytes())
    msg.n_steps = bytes([1] * n)
    back = deserialize_message(serialize_message(msg), TransitionBatch)
    assert back.actor_id == 3
    np.testing.assert_array_equal(np.frombuffer(back.obs, dtype=np.float32).reshape(n, d), obs)
    assert bytes(back.n_steps) == bytes([1] * n)
