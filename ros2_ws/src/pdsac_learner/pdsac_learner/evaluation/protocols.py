"""The two evaluation protocols and their robustness variants, as data for pdsac_learner.evaluate.

    paper       the world's four fixed targets, trials_per_target (25) trials each, every trial
                from the world's start (the paper's protocol, unchanged)
    navigation  the world's 100 committed episodes (pdsac_learner.evaluation.navigation): one
                trial each from its own start pose to its own goal
    <protocol>-noise  the same trials with lidar noise ROBUSTNESS_LIDAR_NOISE (0.02 m std)

API:
    PROTOCOLS = ("paper", "navigation"); VARIANTS: the four names above; SWEEP_VARIANTS: what
        the checkpoint sweep and scripts/reproduce.sh run (paper, navigation, navigation-noise).
    split_variant(name) -> (protocol, robustness); variant_name(protocol, robustness) -> name
    result_stem(variant, world_name) -> "eval_<world>" (paper, the old name), else
        "<variant>_<world>": the stem of the json / csv / npz that evaluate writes.
    ProtocolSpec: variant, targets (float64[n, 3] or None: the world's), starts (None or
        [(position, yaw)] per target), trials_per_target, sim_params, episodes_file, stem.
    protocol_spec(protocol, world_name, robustness=False, sim_params=None, targets=None,
                  trials_per_target=25, episodes=None) -> ProtocolSpec (ProtocolError if bad).
        world_name: the world's key (navigation.world_key: env2, heldout/room07), which finds
        its packaged episode file; the stem uses its last part (navigation_room07).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pdsac_learner.evaluation.navigation import NavigationError, episodes_path, load_episodes

PROTOCOLS = ("paper", "navigation")
ROBUSTNESS_LIDAR_NOISE = 0.02  # m, std of the Gaussian noise on every finite lidar return
VARIANTS = ("paper", "paper-noise", "navigation", "navigation-noise")
SWEEP_VARIANTS = ("paper", "navigation", "navigation-noise")


class ProtocolError(ValueError):
    """An unknown protocol, or settings that do not fit it (one-line message)."""


def split_variant(name: str) -> tuple[str, bool]:
    if name not in VARIANTS:
        raise ProtocolError(f"unknown protocol {name!r} (protocols: {', '.join(VARIANTS)})")
    protocol, _, noise = name.partition("-")
    return protocol, bool(noise)


def variant_name(protocol: str, robustness: bool) -> str:
    if protocol not in PROTOCOLS:
        raise ProtocolError(f"unknown protocol {protocol!r} (paper or navigation)")
    return f"{protocol}-noise" if robustness else protocol


def result_stem(variant: str, world_name: str) -> str:
    split_variant(variant)
    return f"eval_{world_name}" if variant == "paper" else f"{variant}_{world_name}"


@dataclass(frozen=True)
class ProtocolSpec:
    variant: str
    targets: np.ndarray | None
    starts: list | None
    trials_per_target: int
    sim_params: dict = field(default_factory=dict)
    episodes_file: str = ""
    stem: str = ""


def protocol_spec(protocol: str, world_name: str, robustness: bool = False,
                  sim_params: dict | None = None, targets: np.ndarray | None = None,
                  trials_per_target: int = 25, episodes: str | Path | None = None
                  ) -> ProtocolSpec:
    """What evaluate runs for a protocol on a world (its name: the episode file's key)."""
    variant = variant_name(protocol, robustness)
    sim_params = dict(sim_params or {})
    if robustness:
        given = sim_params.get("lidar_noise", ROBUSTNESS_LIDAR_NOISE)
        if given != ROBUSTNESS_LIDAR_NOISE:
            raise ProtocolError(f"robustness sets lidar_noise {ROBUSTNESS_LIDAR_NOISE}; the "
                                f"simulator settings ask for {given}")
        sim_params["lidar_noise"] = ROBUSTNESS_LIDAR_NOISE
    starts, episodes_file = None, ""
    if protocol == "navigation":
        if targets is not None:
            raise ProtocolError("a targets file is for the paper protocol; the navigation "
                                "protocol's goals come from its episode file")
        source = Path(episodes) if episodes else episodes_path(world_name)
        try:
            header, eps = load_episodes(source)
        except NavigationError as err:
            raise ProtocolError(str(err)) from None
        if header.get("world", world_name) != world_name:
            raise ProtocolError(f"episode file {source} is for world {header.get('world')}, "
                                f"not {world_name}")
        targets = np.array([e.goal for e in eps], dtype=np.float64)
        starts = [(np.array(e.start), e.yaw) for e in eps]
        trials_per_target, episodes_file = 1, str(source)
    elif episodes:
        raise ProtocolError("an episode file is for the navigation protocol")
    return ProtocolSpec(variant, targets, starts, trials_per_target, sim_params, episodes_file,
                        result_stem(variant, world_name.rsplit("/", 1)[-1]))
