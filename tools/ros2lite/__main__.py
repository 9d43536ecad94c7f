import sys

from ros2lite import graph
from ros2lite.cli import main

graph.TEARDOWN_LIMIT_S = 10
sys.exit(main())
