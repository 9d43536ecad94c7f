"""DroneSim without pybullet's banner: importing pybullet prints "pybullet build time: ..." from
C straight to file descriptor 2, which would precede the one-line error of a failing command."""

from __future__ import annotations

import os
import sys


def import_drone_sim():
    """hydrone_sim.physics.DroneSim, imported with fd 2 pointed at /dev/null meanwhile."""
    sys.stderr.flush()
    saved, devnull = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        from hydrone_sim.physics import DroneSim
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)
    return DroneSim
