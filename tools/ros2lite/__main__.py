import sys

from ros2lite.cli import main

sys.exit(main())
