"""Evaluation videos: one MP4 per target of the first trial that flew to it, rendered by
pybullet's software renderer (hydrone_sim.render; headless) and encoded by imageio's ffmpeg
plugin (the imageio-ffmpeg wheel ships the encoder).

    write_videos(trajectories, world, sim_config, task_config, out_dir, stem) -> [Path]

Frames are the trajectory's control steps, played at SPEEDUP x real time (control_period 0.2 s:
10 frames per second). Each file is written next to its target name and moved into place.
"""

from __future__ import annotations

import os
from pathlib import Path

SPEEDUP = 2.0


def write_videos(trajectories, world, sim_config, task_config, out_dir: str | Path,
                 stem: str, width: int = 480, height: int = 360) -> list[Path]:
    import imageio.v2 as imageio
    from hydrone_sim.render import SceneRenderer

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    fps = SPEEDUP / sim_config.control_period
    firsts = {}
    for traj in trajectories:
        firsts.setdefault(int(traj.target_index), traj)
    paths = []
    with SceneRenderer(world, sim_config.drone_radius, task_config.arrival_radius, width,
                       height) as renderer:
        for index, traj in sorted(firsts.items()):
            path = out / f"video_{stem}_target{index}.mp4"
            tmp = out / f".{path.stem}.tmp.mp4"
            renderer.reset_trail()
            writer = imageio.get_writer(tmp, fps=fps, codec="libx264", quality=7,
                                        macro_block_size=8)
            try:
                for position, quaternion in zip(traj.positions, traj.quaternions, strict=True):
                    writer.append_data(renderer.frame(position, quaternion, traj.goal))
            finally:
                writer.close()
            os.replace(tmp, path)
            paths.append(path)
    return paths
