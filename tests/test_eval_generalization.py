"""Issue 22's scoring: the navigation episodes of env2_moved and the held-out rooms (valid,
packaged, equal to a regeneration), their world keys, and the generalisation suite's command."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from pdsac_learner.evaluation import generalization as gen
from pdsac_learner.evaluation import navigation as nav
from pdsac_learner.evaluation import outcomes
from pdsac_learner.evaluation.protocols import protocol_spec
from pdsac_learner.evaluation.trials import EvaluationError

HELDOUT = [f"heldout/room{i:02d}" for i in range(20)]
CONFIRM = [f"confirm/room{i:02d}" for i in range(20)]
NEW_WORLDS = ["env2_moved", *HELDOUT, *CONFIRM]
# Regenerating a room's 100 episodes takes ~1 s on the 2-core machine: the test regenerates
# env2_moved and three held-out rooms (first, a middle one, last) and two confirmation rooms;
# validity is checked for every held-out room and every fifth confirmation room.
REGENERATED = ["env2_moved", "heldout/room00", "heldout/room07", "heldout/room19",
               "confirm/room00", "confirm/room19"]


def test_every_new_world_has_its_packaged_episode_file():
    assert set(NEW_WORLDS) <= set(nav.packaged_keys())
    for key in NEW_WORLDS:
        path = nav.episodes_path(key)
        assert path.is_file() and path.relative_to(nav.EPISODES_DIR).as_posix() == f"{key}.yaml"
        assert nav.world_key(key) == key  # the key the file is found by is the world's
    # Loaded by an absolute path, a bundled world still has its key; a user's file its name.
    from hydrone_sim.world import WORLDS_DIR

    assert nav.world_key(str(WORLDS_DIR / "heldout" / "room03.yaml")) == "heldout/room03"
    assert nav.world_key("env2") == "env2"


@pytest.mark.parametrize("key", ["env2_moved", *HELDOUT, *CONFIRM[::5]])
@pytest.mark.slow  # a flood fill per room: ~3 s of CPU each, 25 rooms
def test_new_episode_files_are_valid(key):
    header, episodes = nav.load_episodes(key)
    assert header["world"] == key and header["seed"] == nav.NAV_SEED
    assert len(episodes) == nav.N_EPISODES
    assert nav.validate(key, episodes) == []


@pytest.mark.parametrize("key", REGENERATED)
@pytest.mark.slow  # a flood fill per room: ~3 s of CPU each, 21 rooms
def test_new_episode_files_equal_a_regeneration(key):
    _, episodes = nav.load_episodes(key)
    assert nav.generate(key, nav.NAV_SEED) == episodes
    text = nav.episodes_path(key).read_text()
    assert text == nav.episode_text(key, episodes, nav.NAV_SEED)  # byte for byte
    assert f"generate --world {key} --seed {nav.NAV_SEED}" in text


def test_protocol_spec_finds_a_held_out_rooms_episodes():
    spec = protocol_spec("navigation", "heldout/room07")
    assert spec.stem == "navigation_room07" and len(spec.starts) == 100
    assert spec.episodes_file.endswith("episodes/heldout/room07.yaml")
    _, episodes = nav.load_episodes("heldout/room07")
    np.testing.assert_array_equal(spec.targets, [e.goal for e in episodes])


@pytest.mark.slow  # whole evaluations / a regeneration: 15-20 s of CPU
def test_navigation_check_validates_a_held_out_file_and_generate_takes_a_key(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.navigation", "check",
                           "heldout/room01", "env2_moved"], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == ["heldout/room01: valid", "env2_moved: valid"]
    out = tmp_path / "r.yaml"
    proc = subprocess.run([sys.executable, "-m", "pdsac_learner.evaluation.navigation",
                           "generate", "--world", "heldout/room02", "--episodes", "5",
                           "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    header, episodes = nav.load_episodes(out)
    assert header["world"] == "heldout/room02"
    assert episodes == nav.load_episodes("heldout/room02")[1][:5]  # same seed, same draws


def test_suite_lists_the_papers_rooms_the_moved_one_and_the_held_out_ones():
    assert gen.suite(2) == [("env1", "paper"), ("env1", "navigation"), ("env2", "paper"),
                            ("env2", "navigation"), ("env3", "paper"), ("env3", "navigation"),
                            ("env2_moved", "paper"), ("env2_moved", "navigation"),
                            ("heldout/room00", "navigation"), ("heldout/room01", "navigation")]
    assert [w for w, _ in gen.suite()[8:]] == HELDOUT
    # The confirmation set in the held-out rooms' place, with or without the four worlds.
    assert [w for w, _ in gen.suite(None, "confirm")[8:]] == CONFIRM
    assert gen.suite(2, "confirm", worlds=False) == [("confirm/room00", "navigation"),
                                                     ("confirm/room01", "navigation")]
    with pytest.raises(EvaluationError, match="--room-set must be one of heldout, confirm"):
        gen.heldout_keys(2, "train")
    summary = gen.heldout_summary([
        {"world": "env2", "success_rate": 0.0, "collision_rate": 100.0, "timeout_rate": 0.0},
        {"world": "heldout/room00", "success_rate": 90.0, "collision_rate": 10.0,
         "timeout_rate": 0.0},
        {"world": "heldout/room01", "success_rate": 70.0, "collision_rate": 20.0,
         "timeout_rate": 10.0}])
    assert summary["rooms"] == 2 and summary["success_rate_mean"] == 80.0
    assert summary["collision_rate_mean"] == 15.0 and summary["timeout_rate_mean"] == 5.0
    assert summary["success_rate_min"] == 70.0
    assert [e["world"] for e in summary["per_room"]] == ["heldout/room00", "heldout/room01"]
    confirm = gen.heldout_summary([{"world": "confirm/room03", "success_rate": 60.0,
                                    "collision_rate": 40.0, "timeout_rate": 0.0}])
    assert confirm["rooms"] == 1 and confirm["success_rate_mean"] == 60.0


def _climbing_checkpoint(path, mean=(0.0, 0.0, 5.0)) -> str:
    """A small PDSAC-P policy that climbs into the ceiling: every episode a quick collision
    (mean: the pre-tanh action it always takes; (5, 0, 0) flies straight ahead)."""
    import torch
    from pdsac_learner.checkpoint import save_checkpoint
    from pdsac_learner.config import load_config
    from pdsac_learner.evaluation.loop import make_task
    from pdsac_learner.sac import Agent

    cfg = load_config("pdsac-p", overrides={"actor_hidden": [16], "critic_hidden": [16]})
    agent = Agent(cfg, make_task("env1").obs_dim, 3)
    with torch.no_grad():
        agent.policy.net[-1].weight.zero_()
        agent.policy.net[-1].bias.copy_(torch.tensor([*mean, 0.0, 0.0, 0.0]))
    save_checkpoint(path, agent)
    return str(path)


@pytest.mark.slow  # whole evaluations / a regeneration: 15-20 s of CPU
def test_suite_command_scores_a_checkpoint_and_writes_one_json(tmp_path, capsys):
    ckpt = _climbing_checkpoint(tmp_path / "ckpt_000000005.pt")
    out = tmp_path / "out"
    assert gen.main(["--checkpoint", ckpt, "--out", str(out), "--rooms", "2",
                     "--trials-per-target", "2", "--label", "climber"]) == 0
    doc = json.loads((out / "generalization.json").read_text())
    assert list(out.iterdir()) == [out / "generalization.json"]  # one file, no temporaries
    assert doc["checkpoint"] == ckpt and doc["label"] == "climber" and doc["rooms"] == 2
    assert doc["method"] == "pdsac-p" and doc["trials_per_target"] == 2
    assert [(e["world"], e["protocol"]) for e in doc["results"]] == gen.suite(2)
    for e in doc["results"]:
        assert e["trials"] == (8 if e["protocol"] == "paper" else 100)
        # Climbing straight up hits the ceiling: a collision in every room, never an arrival.
        assert e["collision_rate"] == 100.0 and e["success_rate"] == 0.0, e
        assert e["collisions"] == e["trials"] and e["steps"] > 0
        # Every collision has one cause: the ceiling in the empty env1; elsewhere an overhead
        # shape may come first, seen by the scan or not (a bar above the scan plane).
        assert sum(e["collision_causes"].values()) == e["trials"]
        if e["world"] == "env1":
            assert e["collision_causes"] == {"altitude": e["trials"], "scan": 0, "contact": 0}
    for e in doc["results"]:
        bins = e.get("by_distance")
        assert (bins is not None) == (e["protocol"] == "navigation"), e["world"]
        if bins:  # every episode in one bin of its start-goal distance, outcomes summed
            assert [b["from_m"] for b in bins] == list(outcomes.DISTANCE_EDGES)
            assert sum(b["episodes"] for b in bins) == sum(b["collisions"] for b in bins) == 100
            assert all(b["success_rate"] in (0.0, None) for b in bins)
    held = doc["heldout"]
    pooled = [sum(b["episodes"] for b in bins) for bins in
              zip(*(e["by_distance"] for e in held["per_room"]), strict=True)]
    assert [b["episodes"] for b in held["by_distance"]] == pooled and sum(pooled) == 200
    for key, edges in (("by_distance", outcomes.DISTANCE_EDGES),
                       ("by_passage", outcomes.PASSAGE_EDGES)):  # each episode in one bin
        for e in held["per_room"]:
            assert [b["from_m"] for b in e[key]] == list(edges)
            assert sum(b["episodes"] for b in e[key]) == 100
        assert sum(b["episodes"] for b in held[key]) == 200
    # The first two held-out rooms' ways are not all wide open: some need a passage under 1.5 m.
    assert 0 < sum(b["episodes"] for b in held["by_passage"][:-1]) < 200
    assert held["rooms"] == 2 and held["success_rate_mean"] == 0.0
    assert held["collision_rate_mean"] == 100.0
    assert held["per_room"] == doc["results"][-2:]
    assert doc["steps"] == sum(e["steps"] for e in doc["results"])
    printed = capsys.readouterr().out
    assert "heldout/room01   navigation    100       0.0       100.0" in printed
    assert "held-out rooms (2): success 0.0 %" in printed
    assert "held-out rooms by start-goal distance: 3-4 m 0 % (" in printed
    causes = held["collision_causes"]
    assert causes == {c: sum(e["collision_causes"][c] for e in held["per_room"])
                      for c in ("altitude", "scan", "contact")}
    assert (f"held-out collisions by cause: altitude {causes['altitude']}, scan "
            f"{causes['scan']}, contact {causes['contact']} of 200") in printed
    # No timeouts, so none of either kind, in every entry and pooled.
    assert all(e["timeout_kinds"] == {"stalled": 0, "wandering": 0} for e in doc["results"])
    assert "held-out timeouts: stalled 0, wandering 0 of 0" in printed
    assert f"json: {out / 'generalization.json'}" in printed


def test_timeouts_are_stalled_or_wandering_by_the_last_20_s():
    """A timeout is stalled when the drone's last 20 s stay in a 0.5 m box; a hovering policy's
    are, a drone that drifted 1 m in them is not; arrivals and collisions are no timeouts."""
    from types import SimpleNamespace

    from pdsac_learner.evaluation.loop import evaluate

    ev = evaluate(lambda obs: np.zeros(3, dtype=np.float32), "env1", trials_per_target=1)
    assert [r.outcome for r in ev.results] == ["timeout"] * 4
    assert outcomes.timeout_kinds(ev) == {"stalled": 4, "wandering": 0}

    def traj(xs):  # one position a second for 100 s
        xs = np.asarray(xs, dtype=np.float64)
        return SimpleNamespace(stamps_ns=np.arange(len(xs)) * 10**9,
                               positions=np.stack([xs, np.zeros_like(xs), np.ones_like(xs)], 1))
    still, drift = np.zeros(101), np.r_[np.zeros(80), np.linspace(0, 1, 21)]
    late = np.r_[np.linspace(0, 5, 70), np.full(31, 5.0)]  # flew, then stalled for 30 s
    fake = SimpleNamespace(
        results=[SimpleNamespace(outcome=o) for o in ("timeout", "timeout", "timeout",
                                                      "arrived", "collision")],
        trajectories=[traj(still), traj(drift), traj(late), traj(still), traj(still)])
    assert outcomes.timeout_kinds(fake) == {"stalled": 2, "wandering": 1}
    assert outcomes.merge_causes([{"stalled": 2}, {"stalled": 1, "wandering": 4}],
                                 outcomes.TIMEOUT_KINDS) == {"stalled": 3, "wandering": 4}
    assert outcomes.format_counts({"stalled": 3, "wandering": 4}) == "stalled 3, wandering 4 of 7"


def test_monitor_flies_the_suite_through_the_collision_monitor(tmp_path, monkeypatch):
    """A policy that flies straight ahead hits env1's walls; through the monitor it stops
    short of them (timeouts), and the JSON says which margin flew."""
    monkeypatch.setattr(gen, "SUITE_WORLDS", ("env1",))
    monkeypatch.setattr(gen, "PROTOCOLS", ("paper",))
    ckpt = _climbing_checkpoint(tmp_path / "c.pt", mean=(5.0, 0.0, 0.0))
    docs = {}
    for name, extra in (("bare", []), ("monitored", ["--monitor", "0.05"])):
        assert gen.main(["--checkpoint", ckpt, "--out", str(tmp_path / name), "--rooms", "0",
                         "--trials-per-target", "1", *extra]) == 0
        docs[name] = json.loads((tmp_path / name / "generalization.json").read_text())
    bare, monitored = docs["bare"]["results"][0], docs["monitored"]["results"][0]
    assert bare["collision_causes"]["scan"] >= 3 and monitored["collision_causes"]["scan"] == 0
    assert monitored["timeouts"] >= 3
    assert docs["bare"]["monitor"] is None and docs["monitored"]["monitor"] == 0.05


@pytest.mark.slow  # one evaluation: ~3 s of CPU
def test_suite_command_scores_the_confirmation_rooms_alone(tmp_path, capsys):
    ckpt = _climbing_checkpoint(tmp_path / "c.pt")
    assert gen.main(["--checkpoint", ckpt, "--out", str(tmp_path), "--rooms", "1",
                     "--room-set", "confirm", "--rooms-only"]) == 0
    doc = json.loads((tmp_path / "generalization.json").read_text())
    assert [(e["world"], e["protocol"], e["trials"]) for e in doc["results"]] == [
        ("confirm/room00", "navigation", 100)]
    assert doc["room_set"] == "confirm" and doc["heldout"]["rooms"] == 1
    assert doc["heldout"]["collision_rate_mean"] == 100.0  # it climbs into the ceiling
    printed = capsys.readouterr().out
    assert "confirmation rooms (1): success 0.0 % (min 0.0), collision 100.0 %" in printed
    # Every summary line names the set it pooled, none calls the confirmation rooms held-out.
    causes = doc["heldout"]["collision_causes"]
    assert (f"confirmation collisions by cause: altitude {causes['altitude']}, scan "
            f"{causes['scan']}, contact {causes['contact']} of 100") in printed
    assert "confirmation timeouts: stalled 0, wandering 0 of 0" in printed
    assert "held-out" not in printed


@pytest.mark.parametrize("case", ["missing", "rooms", "room-set", "trials", "run-settings",
                                  "monitor"])
def test_suite_command_bad_input_is_one_line_and_exit_2(case, tmp_path, capsys):
    from hydrone_sim.config import write_params_file

    ckpt = _climbing_checkpoint(tmp_path / "c.pt")
    if case == "run-settings":  # the run's sim_params.yaml next to the checkpoint is read
        write_params_file(tmp_path / "sim_params.yaml", ["observe_altitude:=true"])
    args = {"missing": ["--checkpoint", str(tmp_path / "nope.pt")],
            "rooms": ["--checkpoint", ckpt, "--rooms", "21"],
            "room-set": ["--checkpoint", ckpt, "--room-set", "heldout/room00"],
            "trials": ["--checkpoint", ckpt, "--trials-per-target", "0"],
            "run-settings": ["--checkpoint", ckpt],  # 27 inputs: not this policy's 26
            "monitor": ["--checkpoint", ckpt, "--monitor", "-0.1"]}[case]
    assert gen.main([*args, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") <= 2 and err.startswith(("generalization: ", "settings of the run"))
    assert {"missing": "does not exist", "rooms": "--rooms must be between 0 and 20, got 21",
            "room-set": "--room-set must be one of heldout, confirm, got 'heldout/room00'",
            "trials": "--trials-per-target must be >= 1, got 0",
            "run-settings": "obs_dim 26",
            "monitor": "--monitor: the collision monitor's margin must be >= 0 m"}[case] in err
    assert not (tmp_path / "out").exists()


def test_an_ensemble_flies_the_mean_of_its_members_actions(tmp_path, monkeypatch):
    """Two checkpoints, one flying full ahead and one full astern: alone the first hits env1's
    walls; as one they cancel out and hover (stalled timeouts), and the JSON names both."""
    from pdsac_learner.evaluation.policies import CheckpointPolicy, EnsemblePolicy

    ahead = _climbing_checkpoint(tmp_path / "ahead.pt", mean=(5.0, 0.0, 0.0))
    astern = _climbing_checkpoint(tmp_path / "astern.pt", mean=(-5.0, 0.0, 0.0))
    members = [CheckpointPolicy(ahead), CheckpointPolicy(astern)]
    obs = np.zeros(members[0].policy.obs_dim, dtype=np.float32)
    actions = [m(obs) for m in members]
    assert actions[0][0] > 0.99 and actions[1][0] < -0.99
    ensemble = EnsemblePolicy(members)
    np.testing.assert_allclose(ensemble(obs), (actions[0] + actions[1]) / 2, atol=1e-7)
    assert abs(ensemble(obs)[0]) < 1e-6 and ensemble.path == members[0].path

    monkeypatch.setattr(gen, "SUITE_WORLDS", ("env1",))
    monkeypatch.setattr(gen, "PROTOCOLS", ("paper",))
    docs = {}
    for name, ckpts in (("alone", [ahead]), ("both", [ahead, astern])):
        assert gen.main(["--checkpoint", *ckpts, "--out", str(tmp_path / name), "--rooms", "0",
                         "--trials-per-target", "1"]) == 0
        docs[name] = json.loads((tmp_path / name / "generalization.json").read_text())
    alone, both = docs["alone"]["results"][0], docs["both"]["results"][0]
    assert alone["collision_causes"]["scan"] >= 3 and alone["timeouts"] <= 1
    assert both["collisions"] == 0 and both["timeout_kinds"] == {"stalled": 4, "wandering": 0}
    assert docs["alone"]["checkpoints"] == [ahead]
    assert docs["both"]["checkpoints"] == [ahead, astern] and docs["both"]["checkpoint"] == ahead
    assert docs["both"]["method"] == "pdsac-p"


def test_an_ensemble_needs_an_out_folder_and_one_set_of_run_settings(tmp_path, capsys):
    from hydrone_sim.config import write_params_file

    for name in ("a", "b"):
        (tmp_path / name).mkdir()
    a = _climbing_checkpoint(tmp_path / "a" / "c.pt")
    b = _climbing_checkpoint(tmp_path / "b" / "c.pt")
    assert gen.main(["--checkpoint", a, b]) == 2
    assert capsys.readouterr().err == ("generalization: several checkpoints need --out (the "
                                       "folder of the ensemble's generalization.json)\n")
    write_params_file(tmp_path / "b" / "sim_params.yaml", ["observe_altitude:=true"])
    assert gen.main(["--checkpoint", a, b, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err == (f"generalization: checkpoint {b} was trained with other settings than {a} "
                   "(their runs' sim_params.yaml differ)\n")
    assert not (tmp_path / "out").exists() and not (tmp_path / "a" / "eval").exists()
    with pytest.raises(gen.EvaluationError, match="at least 2"):
        from pdsac_learner.evaluation.policies import CheckpointPolicy, EnsemblePolicy

        EnsemblePolicy([CheckpointPolicy(a)])
