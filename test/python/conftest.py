"""pytest setup: import wall_building from the built workspace (scripts/ros_env.sh puts its devel
space on PYTHONPATH, which also carries the generated messages), else straight from src/."""
import os
import sys

try:
    import wall_building  # noqa: F401  (the devel space's package, which includes src/)
except ImportError:
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), '..', '..', 'src'))
