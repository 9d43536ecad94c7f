"""Configuration: the YAML defaults, method presets, overrides and their validation."""

from pathlib import Path

import pytest
import yaml
from pdsac_learner.config import METHODS, default_config_path, load_config, parse_value

SOURCE_YAML = Path(__file__).resolve().parent.parent / "config" / "pdsac.yaml"


def test_yaml_is_a_ros_parameter_file_with_the_paper_settings():
    document = yaml.safe_load(SOURCE_YAML.read_text())
    params = document["/**"]["ros__parameters"]
    assert params["actor_lr"] == params["critic_lr"] == params["alpha_lr"] == 0.0005
    assert (params["batch_size"], params["gamma"], params["tau"]) == (256, 0.99, 0.001)
    assert params["actor_hidden"] == params["critic_hidden"] == [256, 256, 256]
    assert (params["n_atoms"], params["v_min"], params["v_max"]) == (51, -20.0, 200.0)
    assert (params["per_alpha"], params["per_beta0"], params["per_eps"]) == (0.6, 0.4, 0.0001)
    assert params["replay_capacity"] == 1_000_000 and params["n_step"] == 1
    assert default_config_path().read_text() == SOURCE_YAML.read_text()


@pytest.mark.parametrize("method, critic, prioritized, explorers", [
    ("sac", "mlp", False, 1), ("sac-p", "mlp", True, 1),
    ("pdsac", "categorical", False, 4), ("pdsac-p", "categorical", True, 4),
])
def test_method_presets(method, critic, prioritized, explorers):
    cfg = load_config(method)
    assert (cfg["method"], cfg["critic"], cfg["prioritized"], cfg["n_explorers"]) == (
        method, critic, prioritized, explorers)
    assert cfg["target_entropy_per_dim"] * 3 == -3.0
    assert "presets" not in cfg


def test_method_from_overrides_and_overrides_win_over_the_preset():
    cfg = load_config(overrides={"method": "pdsac", "critic": "quantile", "gamma": 1})
    assert (cfg["method"], cfg["critic"], cfg["prioritized"]) == ("pdsac", "quantile", False)
    assert cfg["gamma"] == 1.0 and isinstance(cfg["gamma"], float)
    assert load_config()["method"] == "pdsac-p" and set(METHODS) == {
        "sac", "sac-p", "pdsac", "pdsac-p"}


@pytest.mark.parametrize("overrides, message", [
    ({"learning_rate": 1.0}, "unknown config key 'learning_rate'"),
    ({"method": "ppo"}, "unknown method 'ppo'"),
    ({"batch_size": 2.5}, "'batch_size' must be int"),
    ({"prioritized": "yes"}, "'prioritized' must be bool"),
    ({"gamma": 1.5}, "'gamma' must be in (0, 1]"),
    ({"n_step": 21}, "'n_step' must be an integer in 1..20"),
    ({"explorer_steps_per_update": -0.5}, "'explorer_steps_per_update' must be >= 0"),
    ({"critic": "gaussian"}, "'critic' must be one of mlp, categorical, quantile"),
    ({"actor_hidden": [256, 0]}, "'actor_hidden' must be a non-empty list"),
    ({"v_min": 10.0, "v_max": 0.0}, "v_min < v_max"),
    ({"top_quantiles_to_drop": 102}, "top_quantiles_to_drop"),
])
def test_bad_values_give_one_line_value_errors(overrides, message):
    with pytest.raises(ValueError) as err:
        load_config("sac", overrides=overrides)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def test_custom_file_and_missing_file(tmp_path):
    params = yaml.safe_load(SOURCE_YAML.read_text())
    params["/**"]["ros__parameters"]["batch_size"] = 32
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(params))
    assert load_config("sac", path)["batch_size"] == 32
    with pytest.raises(ValueError, match="cannot read config"):
        load_config("sac", tmp_path / "missing.yaml")
    (tmp_path / "flat.yaml").write_text("batch_size: 3\n")
    with pytest.raises(ValueError, match="ros__parameters"):
        load_config("sac", tmp_path / "flat.yaml")


def test_parse_value_reads_ros_style_values():
    assert parse_value("5") == 5 and parse_value("0.5") == 0.5 and parse_value("true") is True
    assert parse_value("[64, 64]") == [64, 64] and parse_value("Pendulum-v1") == "Pendulum-v1"


def test_profiles_paper_and_tuned_and_one_default_for_every_entry_point():
    """pdsac.yaml holds the paper's values and the tuned profile's changes; train_local and
    the graph (learner node, actors, benchmarks.graph) all default to DEFAULT_PROFILE."""
    from pdsac_learner.benchmarks.graph import node_settings
    from pdsac_learner.config import DEFAULT_PROFILE, PROFILES
    from pdsac_learner.train_local import parse_args

    paper, tuned = load_config("pdsac-p"), load_config("pdsac-p", profile="tuned")
    assert (paper["profile"], tuned["profile"]) == ("paper", "tuned") and DEFAULT_PROFILE in PROFILES
    assert (paper["gamma"], paper["n_step"], paper["tau"], paper["actor_hidden"]) == (
        0.99, 1, 0.001, [256, 256, 256])
    assert (tuned["gamma"], tuned["n_step"], tuned["tau"], tuned["actor_hidden"]) == (
        0.995, 10, 0.005, [256, 256])
    assert tuned["critic"] == paper["critic"] == "categorical"  # the method preset still applies
    # An override beats the profile; a profile given as an override key works like -p profile:=.
    assert load_config("sac", profile="tuned", overrides={"gamma": 0.9})["gamma"] == 0.9
    assert load_config("sac", overrides={"profile": "tuned"})["n_step"] == 10
    cfg, _, _ = parse_args(["--no-progress"])
    assert cfg == load_config(profile=DEFAULT_PROFILE) == node_settings("pdsac-p")
    with pytest.raises(ValueError, match="unknown profile 'x'"):
        load_config(profile="x")
