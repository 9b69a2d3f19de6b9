"""Loading and validating the simulator's YAML configuration (ROS-free)."""
import math
import os

import yaml

CONFIG_DIR = os.path.normpath(os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config'))

_RATE_KEYS = ('clock', 'world_state', 'odom', 'ground_truth', 'tf', 'imu', 'garmin',
              'diagnostics', 'gripper', 'battery')


def load_yaml(name, config_dir=None):
    """Read ``<config_dir>/<name>``; raise ValueError naming the file on a syntax error."""
    path = os.path.join(config_dir or CONFIG_DIR, name)
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as err:
        raise ValueError(f'{path}: cannot read: {err}') from err
    if not isinstance(data, dict):
        raise ValueError(f'{path}: expected a mapping at the top level')
    return data


def validate_sim_params(p):
    """Check the world-node parameters of config/sim.yaml (after overrides); return them.

    Raises ValueError naming the first offending key.
    """
    def number(key, value, lo, hi):
        if not isinstance(value, (int, float)) or not math.isfinite(value) or not lo <= value <= hi:
            raise ValueError(f'{key}: {value!r} is not a number in [{lo}, {hi}]')
        return float(value)

    out = dict(p)
    out['physics_dt'] = number('physics_dt', p.get('physics_dt'), 1e-4, 0.02)
    out['max_real_time_factor'] = number('max_real_time_factor', p.get('max_real_time_factor'), 0.0, 1e4)
    out['lockstep_timeout'] = number('lockstep_timeout', p.get('lockstep_timeout', 20.0), 0.1, 3600.0)
    names = p.get('uav_names')
    if not isinstance(names, list) or not names or not all(isinstance(n, str) and n for n in names):
        raise ValueError(f'uav_names: {names!r} is not a non-empty list of names')
    if len(set(names)) != len(names):
        raise ValueError(f'uav_names: duplicate names in {names}')
    rates = p.get('rates') or {}
    out['rates'] = {}
    for k in _RATE_KEYS:
        if k not in rates:
            raise ValueError(f'rates.{k}: missing')
        out['rates'][k] = number(f'rates.{k}', rates[k], 0.0, 1.0 / out['physics_dt'] + 1e-9)
    return out
