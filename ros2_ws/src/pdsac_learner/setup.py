from glob import glob

from setuptools import find_packages, setup

package_name = "pdsac_learner"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["evaluation/episodes/*.yaml", "evaluation/episodes/heldout/*.yaml",
                                "evaluation/episodes/confirm/*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Hydrone PDSAC maintainers",
    maintainer_email="maintainers@hydrone-pdsac.org",
    description="PDSAC learner: SAC with distributional critics and prioritized replay, the learner node, local training and evaluation.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "learner = pdsac_learner.learner_node:main",
            "train_local = pdsac_learner.train_local:main",
            "evaluate = pdsac_learner.evaluate:main",
            "eval_run = pdsac_learner.evaluation.sweep:main",
            "generalization = pdsac_learner.evaluation.generalization:main",
            "episode_stats = pdsac_learner.evaluation.episode_stats:main",
            "q_grid = pdsac_learner.evaluation.q_grid:main",
            "export = pdsac_learner.export:main",
        ],
    },
)
