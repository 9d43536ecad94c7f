"""Configuration: the typed LearnerConfig, the YAML defaults, profiles, method presets,
overrides and their validation."""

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
    assert (cfg.method, cfg.critic, cfg.prioritized, cfg.n_explorers) == (
        method, critic, prioritized, explorers)
    assert cfg.target_entropy_per_dim * 3 == -3.0
    assert "presets" not in cfg.to_dict() and "profiles" not in cfg.to_dict()


def test_method_from_overrides_and_overrides_win_over_the_preset():
    cfg = load_config(overrides={"method": "pdsac", "critic": "quantile", "gamma": 1})
    assert (cfg.method, cfg.critic, cfg.prioritized) == ("pdsac", "quantile", False)
    assert cfg.gamma == 1.0 and isinstance(cfg.gamma, float)
    assert load_config().method == "pdsac-p" and set(METHODS) == {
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
    assert load_config("sac", path).batch_size == 32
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
    assert (paper.profile, tuned.profile) == ("paper", "tuned") and DEFAULT_PROFILE in PROFILES
    assert (paper.gamma, paper.n_step, paper.tau, paper.actor_hidden) == (
        0.99, 1, 0.001, (256, 256, 256))
    assert (tuned.gamma, tuned.n_step, tuned.tau, tuned.actor_hidden) == (
        0.995, 10, 0.005, (256, 256))
    assert tuned.critic == paper.critic == "categorical"  # the method preset still applies
    # An override beats the profile; a profile given as an override key works like -p profile:=.
    assert load_config("sac", profile="tuned", overrides={"gamma": 0.9}).gamma == 0.9
    assert load_config("sac", overrides={"profile": "tuned"}).n_step == 10
    cfg, _, _ = parse_args(["--no-progress"])
    assert cfg == load_config(profile=DEFAULT_PROFILE) == node_settings("pdsac-p")
    with pytest.raises(ValueError, match="unknown profile 'x'"):
        load_config(profile="x")


# --- LearnerConfig: the typed config -----------------------------------------------------------

def test_learner_config_has_one_typed_field_per_yaml_key_and_no_python_defaults():
    import dataclasses

    from pdsac_learner.config import FIELDS, LearnerConfig

    params = yaml.safe_load(SOURCE_YAML.read_text())["/**"]["ros__parameters"]
    keys = set(params) - {"profiles", "presets"}
    assert set(FIELDS) == keys | {"profile"}  # profile: the choice among `profiles`
    assert all(f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
               for f in dataclasses.fields(LearnerConfig))  # the values live in the YAML only
    cfg = load_config("pdsac-p")
    assert isinstance(cfg, LearnerConfig)
    assert (FIELDS["gamma"], FIELDS["n_step"], FIELDS["prioritized"], FIELDS["critic"]) == (
        float, int, bool, str)
    assert isinstance(cfg.actor_hidden, tuple) and isinstance(cfg.v_min, float)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.gamma = 0.5


@pytest.mark.parametrize("changes, message", [
    ({"gamma": "0.99"}, "config key 'gamma' must be float, got '0.99'"),
    ({"gamma": True}, "config key 'gamma' must be float"),
    ({"n_step": 3.0}, "config key 'n_step' must be int"),
    ({"n_explorers": True}, "config key 'n_explorers' must be int"),
    ({"compile": 1}, "config key 'compile' must be bool"),
    ({"world": 2}, "config key 'world' must be str"),
    ({"actor_hidden": [64.0, 64]}, "config key 'actor_hidden' must be a list of int"),
    ({"critic_hidden": 256}, "config key 'critic_hidden' must be a list of int"),
    ({"v_max": float("inf")}, "config key 'v_max' must be finite"),
])
def test_wrong_types_are_one_line_errors(changes, message):
    cfg = load_config("sac")
    for attempt in (lambda: cfg.replace(**changes), lambda: load_config("sac", overrides=changes)):
        with pytest.raises(ValueError) as err:
            attempt()
        assert message in str(err.value) and "\n" not in str(err.value)


def test_types_follow_the_annotations():
    cfg = load_config("sac", overrides={"gamma": 1, "actor_hidden": [64, 32]})
    assert cfg.gamma == 1.0 and type(cfg.gamma) is float  # an int is a fine float
    assert cfg.actor_hidden == (64, 32)  # a list becomes the field's tuple


def test_replace_validates_like_a_new_config():
    cfg = load_config("pdsac", profile="tuned")
    changed = cfg.replace(gamma=0.9, n_step=5)
    assert (changed.gamma, changed.n_step, changed.profile) == (0.9, 5, "tuned")
    assert (cfg.gamma, cfg.n_step) == (0.995, 10)  # the original is unchanged
    assert changed == cfg.replace(n_step=5).replace(gamma=0.9) and changed != cfg
    for changes, message in [({"tau": 0.0}, "'tau' must be in (0, 1]"),
                             ({"v_min": 300.0}, "v_min < v_max"),
                             ({"log_std_min": 3.0}, "log_std_min < log_std_max"),
                             ({"method": "ppo"}, "'method' must be one of sac, sac-p"),
                             ({"profile": "fast"}, "'profile' must be one of paper, tuned"),
                             ({"learning_rate": 0.1}, "unknown config key 'learning_rate'")]:
        with pytest.raises(ValueError) as err:
            cfg.replace(**changes)
        assert message in str(err.value) and "\n" not in str(err.value)


def test_to_dict_round_trip_through_json_and_yaml():
    import json

    from pdsac_learner.config import FIELDS, LearnerConfig

    cfg = load_config("pdsac-p", profile="tuned")
    data = cfg.to_dict()
    assert list(data) == list(FIELDS) and data["actor_hidden"] == [256, 256]
    assert data["gamma"] == 0.995 and data["profile"] == "tuned"
    assert LearnerConfig.from_dict(data) == cfg
    assert LearnerConfig.from_dict(json.loads(json.dumps(data))) == cfg
    assert LearnerConfig.from_dict(yaml.safe_load(yaml.safe_dump(data))) == cfg
    with pytest.raises(ValueError, match="config has no 'gamma'"):
        LearnerConfig.from_dict({k: v for k, v in data.items() if k != "gamma"})
    with pytest.raises(ValueError, match="unknown config key 'extra'"):
        LearnerConfig.from_dict({**data, "extra": 1})


def test_yaml_with_a_key_that_is_no_field_or_without_a_field_is_one_line(tmp_path):
    document = yaml.safe_load(SOURCE_YAML.read_text())
    extra = tmp_path / "extra.yaml"
    document["/**"]["ros__parameters"]["learning_rate"] = 0.1
    extra.write_text(yaml.safe_dump(document))
    with pytest.raises(ValueError) as err:
        load_config(path=extra)
    assert "has key 'learning_rate', which is no LearnerConfig field" in str(err.value)
    assert "\n" not in str(err.value)
    del document["/**"]["ros__parameters"]["learning_rate"]
    del document["/**"]["ros__parameters"]["huber_kappa"]
    missing = tmp_path / "missing.yaml"
    missing.write_text(yaml.safe_dump(document))
    with pytest.raises(ValueError) as err:
        load_config(path=missing)
    assert "has no 'huber_kappa' (a LearnerConfig field)" in str(err.value)
    assert "\n" not in str(err.value)


def test_the_yaml_sections_are_no_config_keys():
    for key in ("presets", "profiles"):
        with pytest.raises(ValueError, match=f"unknown config key '{key}'"):
            load_config("sac", overrides={key: {}})


def test_field_docs_are_the_yaml_comments():
    from pdsac_learner.config import FIELDS, field_docs

    docs = field_docs()
    assert docs["tau"].startswith("Polyak factor") and "mlp (SAC)" in docs["critic"]
    assert "tuned" in docs["profile"]
    assert set(docs) == set(FIELDS)  # every setting says what it means (the descriptions)
    assert field_docs(SOURCE_YAML)["gamma"] == "discount per control step (0.2 s)"


class FakeNode:
    """What read_parameters needs of an rclpy node: declare_parameter with -p overrides."""

    def __init__(self, overrides=None):
        self.overrides, self.declared = dict(overrides or {}), {}

    def declare_parameter(self, name, default, descriptor):
        assert name not in self.declared, f"{name} declared twice"
        self.declared[name] = (default, descriptor)
        return type("P", (), {"value": self.overrides.get(name, default)})()


def test_train_local_and_the_learner_node_get_the_same_settings():
    from pdsac_learner.config import FIELDS
    from pdsac_learner.learner_node import TRAIN_LOCAL_ONLY, read_parameters
    from pdsac_learner.train_local import parse_args

    node = FakeNode()
    node_cfg, node_params = read_parameters(node)
    local_cfg, _, _ = parse_args(["--no-progress"])
    assert node_cfg == local_cfg and node_cfg.profile == "tuned" and node_cfg.n_step == 10
    # one read-only, described parameter per field (the node does not use env ones)
    assert set(FIELDS) - set(TRAIN_LOCAL_ONLY) <= set(node.declared)
    default, descriptor = node.declared["tau"]
    assert default == 0.005 and descriptor.read_only and descriptor.description.startswith("Polyak")
    assert node.declared["actor_hidden"][0] == [256, 256] and node_params["weights_every"] == 100
    # -p overrides: method preset + profile + ROS-typed values, as train_local's --set
    node = FakeNode({"method": "sac", "profile": "paper", "gamma": 1, "actor_hidden": [64]})
    node_cfg, _ = read_parameters(node)
    local_cfg, _, _ = parse_args(["--method", "sac", "--profile", "paper", "--set", "gamma=1",
                                  "--set", "actor_hidden=[64]"])
    assert node_cfg == local_cfg and (node_cfg.critic, node_cfg.gamma) == ("mlp", 1.0)
    with pytest.raises(ValueError, match="config key 'n_step' must be an integer in 1..20"):
        read_parameters(FakeNode({"n_step": 0}))


@pytest.mark.slow
def test_the_graph_benchmark_runs_the_node_settings_mirror_included():
    """benchmarks.graph's bare update rate uses the node's config (tuned: mirror_augment 0.5),
    so it needs the task's mirror as the node has it (it failed without one)."""
    from pdsac_learner.benchmarks.graph import bare_update_rate, node_settings

    cfg = node_settings("pdsac-p").replace(actor_hidden=[16], critic_hidden=[16])
    assert cfg.mirror_augment == 0.5
    assert bare_update_rate(cfg, 0.2) > 0
