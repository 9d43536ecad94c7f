from glob import glob

from setuptools import find_packages, setup

package_name = "hydrone_sim"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["worlds/*.yaml", "worlds/generators/*.yaml", "worlds/heldout/*.yaml",
                                "worlds/confirm/*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
        ("share/" + package_name + "/worlds", glob(package_name + "/worlds/*.yaml")),
        ("share/" + package_name + "/worlds/generators", glob(package_name + "/worlds/generators/*.yaml")),
        ("share/" + package_name + "/worlds/heldout", glob(package_name + "/worlds/heldout/*.yaml")),
        ("share/" + package_name + "/worlds/confirm", glob(package_name + "/worlds/confirm/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Hydrone PDSAC maintainers",
    maintainer_email="maintainers@hydrone-pdsac.org",
    description="Pybullet simulator of the Hydrone drone in the paper's three rooms: ROS-free core, gymnasium env and a ROS 2 node.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "sim = hydrone_sim.sim_node:main",
        ],
    },
)
