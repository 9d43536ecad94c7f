from glob import glob

from setuptools import find_packages, setup

package_name = "pdsac_actor"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Hydrone PDSAC maintainers",
    maintainer_email="maintainers@hydrone-pdsac.org",
    description="PDSAC actor: runs episodes against its own sim on its own ROS domain and sends experience to the learner; the navigator flies an exported policy in real time.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "actor = pdsac_actor.actor_node:main",
            "navigator = pdsac_actor.navigator_node:main",
            "send_goal = pdsac_actor.goal_client:main",
        ],
    },
)
