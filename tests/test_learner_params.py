"""The learner node's parameters: it joins the domain of its ROS_DOMAIN_ID, and a key it does not
declare (a typo, or the former learner_domain) is one line and exit 2, never silently ignored;
pdsac.yaml itself still works as its --params-file."""

import subprocess

import pytest
from pdsac_learner.config import default_config_path
from test_graph_common import FAST_PARAMS, executable, metrics

pytestmark = pytest.mark.ros


def _learner(*params: str, extra: tuple = ()) -> list[str]:
    args = [executable("pdsac_learner", "learner"), "--ros-args", *extra]
    for param in params:
        args += ["-p", param]
    return args


@pytest.mark.parametrize(("param", "message"), [
    ("max_update:=5", "learner: unknown parameter 'max_update'"),
    ("learner_domain:=10", "learner: parameter 'learner_domain' is gone: the learner joins the "
                           "domain of its ROS_DOMAIN_ID environment variable"),
])
def test_undeclared_parameter_is_one_line(ros_env, tmp_path, param, message):
    proc = subprocess.run(_learner(f"run_dir:={tmp_path / 'run'}", param), env=ros_env,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().splitlines() == [message]
    assert not (tmp_path / "run").exists()


def test_pdsac_yaml_as_params_file_is_accepted(procs, ros_env, tmp_path, wait_for):
    run_dir = tmp_path / "run"
    learner = procs.start(_learner(*FAST_PARAMS, f"run_dir:={run_dir}",
                                   extra=("--params-file", str(default_config_path()))),
                          env=ros_env)
    wait_for(lambda: metrics(run_dir), 60, "the learner's first metrics row")
    assert learner.poll() is None
