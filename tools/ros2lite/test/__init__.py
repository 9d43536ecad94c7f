"""Tests of ros2lite (a package so that pytest puts tools/ on sys.path)."""
