"""pytest setup: import wall_building from the built workspace (scripts/ros_env.sh puts its devel
space on PYTHONPATH, which also carries the generated messages), else straight from src/."""
import os
import sys

try:
    import wall_building  # noqa: F401  (the devel space's package, which includes src/)
except ImportError:
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), '..', '..', 'src'))


import pytest  # noqa: E402
import yaml  # noqa: E402

CONFIG_DIR = os.path.join(os.path.dirname(__file__), '..', '..', 'config')


@pytest.fixture(scope='module')
def params():
    """The UAV parameters of config/ (uav_dynamics.yaml + control.yaml, validated)."""
    from wall_building.sim.uav import load_uav_params
    return load_uav_params(CONFIG_DIR)


@pytest.fixture(scope='module')
def frames():
    """config/uav_frames.yaml."""
    with open(os.path.join(CONFIG_DIR, 'uav_frames.yaml')) as f:
        return yaml.safe_load(f)
