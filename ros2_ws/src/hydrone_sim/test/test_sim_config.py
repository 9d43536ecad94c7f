"""config/sim.yaml and the SimConfig / TaskConfig dataclasses agree; bad settings are refused."""

from __future__ import annotations

import dataclasses

import pytest
from hydrone_sim.config import (
    SIM_FIELDS,
    TASK_FIELDS,
    SimConfig,
    TaskConfig,
    default_params_path,
    load_sim_params,
    make_configs,
    read_param_file,
)


def test_yaml_holds_exactly_the_dataclass_defaults():
    params = read_param_file(default_params_path())
    assert set(params) == set(SIM_FIELDS) | set(TASK_FIELDS)
    sim, task = load_sim_params()
    assert sim == SimConfig() and task == TaskConfig()


def test_paper_settings_are_the_defaults():
    sim, task = load_sim_params()
    assert (sim.max_linear, sim.max_angular, sim.max_vertical) == (0.25, 0.1, 0.25)
    assert (sim.control_period, sim.n_beams, sim.range_max) == (0.2, 23, 10.0)
    assert (task.arrival_radius, task.collision_range, task.z_min, task.z_max) == (
        0.85, 0.65, 0.2, 4.0)  # fmt: skip
    assert (task.arrival_reward, task.collision_reward, task.step_reward) == (200, -20, 0)
    assert task.max_steps == 500 and task.shaping == 0.0


def test_overrides_apply_and_ints_become_floats():
    sim, task = load_sim_params(overrides={"n_beams": 40, "max_linear": 1, "shaping": 0.5})
    assert sim.n_beams == 40 and task.shaping == 0.5
    assert sim.max_linear == 1.0 and isinstance(sim.max_linear, float)
    sim, task = make_configs(SimConfig(n_beams=7), {"max_steps": 10})
    assert sim.n_beams == 7 and task.max_steps == 10


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"n_beam": 3}, "unknown simulator/task setting 'n_beam'"),
        ({"n_beams": 2.5}, "n_beams must be an integer"),
        ({"n_beams": 0}, "n_beams must be an integer >= 1"),
        ({"max_linear": "fast"}, "max_linear must be a float"),
        ({"vertical_rangefinders": 1}, "vertical_rangefinders must be true or false"),
        ({"control_period": 0.0}, "control_period must be > 0"),
        ({"range_min": 20.0}, "range_min must be below range_max"),
        ({"fov": 7.0}, "fov must be in (0, 2*pi]"),
        ({"lidar_noise": float("nan")}, "lidar_noise must be finite"),
    ],
)
def test_bad_settings_raise_one_line(overrides, message):
    with pytest.raises(ValueError) as err:
        load_sim_params(overrides=overrides)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_bad_parameter_files(tmp_path):
    (tmp_path / "flat.yaml").write_text("world: env2\n")
    (tmp_path / "broken.yaml").write_text("/**: {ros__parameters: [\n")
    for name, message in [("flat.yaml", "expected 'ros__parameters:'"),
                          ("broken.yaml", "is not valid YAML"),
                          ("missing.yaml", "cannot read parameter file")]:  # fmt: skip
        with pytest.raises(ValueError, match=message) as err:
            load_sim_params(tmp_path / name)
        assert "\n" not in str(err.value)


def test_node_parameters_in_the_file_are_left_to_the_node(tmp_path):
    path = tmp_path / "sim.yaml"
    path.write_text("/**:\n  ros__parameters:\n    mode: lockstep\n    world: env3\n")
    sim, _ = load_sim_params(path)
    assert sim.world == "env3"


def test_every_field_has_a_description():
    for table in (SIM_FIELDS, TASK_FIELDS):
        for name, (kind, doc) in table.items():
            assert kind in (int, float, bool, str) and len(doc) > 3, name
    assert dataclasses.fields(SimConfig)[0].name == "world"


def test_write_params_file_applies_checks_and_reads_back(tmp_path):
    import subprocess
    import sys

    from hydrone_sim.config import load_sim_params, read_param_file, write_params_file

    path = write_params_file(tmp_path / "run.yaml",
                             ["shaping:=10", "max_steps:=60", "stepping:=realtime"])
    sim_cfg, task_cfg = load_sim_params(path)
    assert task_cfg.shaping == 10.0 and isinstance(task_cfg.shaping, float)  # int -> float
    assert task_cfg.max_steps == 60 and sim_cfg.n_beams == 23  # the rest: sim.yaml's
    assert read_param_file(path)["stepping"] == "realtime"  # node parameters pass through
    for bad, message in (["shaping:=fast"], "shaping must be"), (["nokey"], "KEY:=VALUE"):
        with pytest.raises(ValueError, match=message):
            write_params_file(tmp_path / "bad.yaml", bad)
    assert not (tmp_path / "bad.yaml").exists()
    done = subprocess.run([sys.executable, "-m", "hydrone_sim.config", "write",
                           str(tmp_path / "x.yaml"), "random_start:=2"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and done.stderr.count("\n") == 1
    assert "random_start must be in [0, 1]" in done.stderr


def test_an_evaluation_repeats_the_sensors_and_the_input_but_not_the_rewards(capsys):
    from hydrone_sim.config import main

    run = ["lidar_noise:=0.02", "observe_altitude:=true", "shaping:=10", "start_radius:=0.0",
           "include_prev_action:=true", "clearance_penalty:=1", "world:=env2",
           "vertical_rangefinders:=true"]
    assert main(["eval-params", *run]) == 0  # what train.sh's final evaluation passes on
    assert capsys.readouterr().out.split() == [
        "lidar_noise:=0.02", "observe_altitude:=true", "include_prev_action:=true",
        "vertical_rangefinders:=true"]
