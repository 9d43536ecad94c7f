"""The held-out rooms (for scoring only) and the generator's command line.

API:
    HELDOUT_SEED, HELDOUT_COUNT (20), SETS: {"heldout": its folder, "confirm": its folder}.
    heldout_world(i, spec=None, room_set="heldout") -> World: room i of a set, generate(spec or
        "random", default_rng([HELDOUT_SEED, i + offset])) (offset 0 for heldout, 20 for
        confirm), named room<ii>; load_world("<set>/room<ii>") reads the committed one.
    write_heldout(folder=None, room_set="heldout") -> list[Path]: a set's rooms 00..19 as
        world files (atomic; default: the set's bundled folder).
The confirmation set (worlds/confirm) is scored once per final method, never while choosing
one: the held-out set has served that choice since E29 (docs/worlds.md).
    bench_reset(n=50) -> dict: what a generated room per episode costs (ms, medians).
CLI (one-line errors, exit 2):
    python -m hydrone_sim.heldout write [FOLDER]         the held-out set (default: the bundled)
    python -m hydrone_sim.heldout write-confirm [FOLDER] the confirmation set, the same way
    python -m hydrone_sim.heldout sample SPEC SEED PATH  one room of a spec as a world file
    python -m hydrone_sim.heldout preview WORLD PATH     a spec's preview room (WorldSource's
        initial) as a world file, exit 0; exit 1 (nothing written) when WORLD is no spec:
        how train.sh gives its evaluator a fixed room to score training on
    python -m hydrone_sim.heldout bench [N]              bench_reset as JSON

HELDOUT_SEED is used nowhere else: training rooms are drawn from each env's own seeded stream
(after the seed's other draws), never from default_rng([HELDOUT_SEED, i]).
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from hydrone_sim.generator import (
    PREVIEW_SEED,
    GeneratorSpec,
    generate,
    is_generator_spec,
    load_spec,
    world_source,
)
from hydrone_sim.world import WORLDS_DIR, World, WorldError, write_world

HELDOUT_DIR = WORLDS_DIR / "heldout"
HELDOUT_SEED = 22_000_022  # issue 22; no training seed: docs/worlds.md
HELDOUT_COUNT = 20  # rooms per set
SETS = {"heldout": HELDOUT_DIR, "confirm": WORLDS_DIR / "confirm"}
_OFFSET = {"heldout": 0, "confirm": HELDOUT_COUNT}  # the confirmation rooms: draws 20..39
_HEADER = {"heldout": ("Held-out room, for scoring only (docs/worlds.md); regenerate: "
                       "python -m hydrone_sim.heldout write"),
           "confirm": ("Confirmation room, scored once per final method (docs/worlds.md); "
                       "regenerate: python -m hydrone_sim.heldout write-confirm")}


def heldout_world(i: int, spec: GeneratorSpec | None = None,
                  room_set: str = "heldout") -> World:
    spec = spec or load_spec("random")
    draw = i + _OFFSET[room_set]
    rng = np.random.default_rng([HELDOUT_SEED, draw])
    kind = "held-out" if room_set == "heldout" else "confirmation"
    return generate(spec, rng, f"room{i:02d}", f"{kind} room {i} (seed [{HELDOUT_SEED}, {draw}])")


def write_heldout(folder: str | Path | None = None, room_set: str = "heldout") -> list[Path]:
    folder = Path(folder) if folder else SETS[room_set]
    return [write_world(heldout_world(i, room_set=room_set), folder / f"room{i:02d}.yaml",
                        _HEADER[room_set]) for i in range(HELDOUT_COUNT)]


def _median_ms(fn, n: int) -> float:
    times = []
    for _ in range(n):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return round(1e3 * float(np.median(times)), 2)


def _rss_kb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 1024


def bench_reset(n: int = 50) -> dict:
    """Median ms of: drawing a room; DroneSim.set_world (same client) and the memory each one
    keeps (kB of resident set); a new DroneSim (a new client, the alternative);
    HydroneNavEnv.reset in env3 and with world=random."""
    from hydrone_sim.env import HydroneNavEnv
    from hydrone_sim.physics import DroneSim

    spec, rng = load_spec("random"), np.random.default_rng(0)
    rooms = [generate(spec, rng) for _ in range(n)]
    sim = DroneSim(rooms[0])
    cycle = iter(rooms * 2)
    out = {"generate_ms": _median_ms(lambda: generate(spec, rng), n)}
    before = _rss_kb()
    out["set_world_ms"] = _median_ms(lambda: sim.set_world(next(cycle)), n)
    out["set_world_kb_kept"] = round((_rss_kb() - before) / n, 1)  # pybullet's unfreed meshes
    out["new_drone_sim_ms"] = _median_ms(lambda: DroneSim(next(cycle)).close(), n)
    sim.close()
    for world in ("env3", "random"):
        env = HydroneNavEnv(world=world)
        env.reset(seed=0)
        out[f"env_reset_{world}_ms"] = _median_ms(env.reset, n)
        env.close()
    out["random_over_env3_reset"] = round(out["env_reset_random_ms"] / out["env_reset_env3_ms"], 1)
    out["n"] = n
    return out


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    try:
        if args[:1] in (["write"], ["write-confirm"]) and len(args) <= 2:
            room_set = "heldout" if args[0] == "write" else "confirm"
            for path in write_heldout(*args[1:], room_set=room_set):
                print(path)
            return 0
        if args[:1] == ["sample"] and len(args) == 4 and args[2].isdigit():
            world = generate(load_spec(args[1]), np.random.default_rng(int(args[2])))
            print(write_world(world, args[3], f"{args[1]}, seed {args[2]}"))
            return 0
        if args[:1] == ["preview"] and len(args) == 3:
            if not is_generator_spec(args[1]):
                return 1
            preview = world_source(args[1]).initial
            print(write_world(preview, args[2], f"preview room of {args[1]} (seed {PREVIEW_SEED})"))
            return 0
        if args[:1] == ["bench"] and len(args) <= 2 and all(a.isdigit() for a in args[1:]):
            print(json.dumps(bench_reset(*map(int, args[1:]))))
            return 0
    except (WorldError, OSError) as err:
        print(f"hydrone_sim.heldout: {' '.join(str(err).split())}", file=sys.stderr)
        return 2
    print("usage: python -m hydrone_sim.heldout write [FOLDER] | write-confirm [FOLDER] | "
          "sample SPEC SEED PATH | preview WORLD PATH | bench [N]", file=sys.stderr)  # fmt: skip
    return 2


if __name__ == "__main__":
    sys.exit(main())
