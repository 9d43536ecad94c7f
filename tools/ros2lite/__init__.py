"""ros2lite: the part of the `ros2` command (ros2cli) this project's users need.

ros2cli has no wheels for the pip-installed ROS 2 Jazzy used here, so scripts/bootstrap.sh
installs this as `ros2` in the venv, and only when no real ros2cli is on PATH. Same verbs,
options and output as ros2cli for what it implements; see README.md. Run `python -m ros2lite`.
"""
