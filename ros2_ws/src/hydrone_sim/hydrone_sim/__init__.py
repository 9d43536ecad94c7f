"""hydrone_sim: the Hydrone drone in pybullet (ROS-free core), its gymnasium env and ROS node.

Importing the package registers the gymnasium env `HydroneNav-v0` (hydrone_sim.env.HydroneNavEnv)
and nothing heavier: pybullet loads only when an env or DroneSim is built. Modules: config,
world, physics, task, env (ROS-free); sim_node (the only one that imports rclpy).
"""

ENV_ID = "HydroneNav-v0"

try:
    import gymnasium
except ImportError:  # the core works without gymnasium; only the env needs it
    gymnasium = None

if gymnasium is not None and ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="hydrone_sim.env:HydroneNavEnv")
