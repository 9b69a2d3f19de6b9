"""pytest setup of the integration tests (each starts its own ROS masters; run them with
``scripts/ros_env.sh python3 -m pytest test/integration -q`` after ``make build``)."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), '..', 'python'))   # shared helpers


def pytest_configure(config):
    config.addinivalue_line('markers', 'integration: starts ROS masters and nodes (slow, < 2 min)')
