"""Loading and validating the UAV parameters (config/uav_dynamics.yaml + config/control.yaml).

:func:`load_uav_params` merges the two files into one dict; :func:`validate_uav_params` checks every
key the simulated UAV reads (presence, type, range) and raises ``ValueError`` naming the first bad
key, e.g. ``"uav params: dynamics.mass: 0.0 is not a number in [0.5, 20.0]"``.
"""
import copy
import math
import os

from ..config import load_yaml

ESTIMATORS = ('GPS', 'OPTFLOW', 'BRICK')

_INF = float('inf')

# dotted key -> (lo, hi) for numbers, ('vec', n, lo, hi) for vectors, 'bool', or a tuple of strings
_SCHEMA = {
    'simulation.physics_dt': (1e-4, 0.02),
    'simulation.control_rate': (10.0, 1000.0),
    'dynamics.mass': (0.5, 20.0),
    'dynamics.inertia': ('vec', 3, 1e-4, 10.0),
    'dynamics.motor_arm': (0.05, 2.0),
    'dynamics.thrust_to_weight': (1.2, 10.0),
    'dynamics.motor_time_constant': (0.0, 0.5),
    'dynamics.idle_thrust_fraction': (0.0, 0.2),
    'dynamics.yaw_moment_coefficient': (1e-4, 0.1),
    'dynamics.drag_linear': ('vec', 3, 0.0, 10.0),
    'dynamics.drag_quadratic': (0.0, 5.0),
    'dynamics.extra_mass_arm': (0.0, 2.0),
    'dynamics.gravity': (9.0, 10.5),
    'pixhawk.rate_p': ('vec', 3, 0.1, 200.0),
    'pixhawk.rate_i': ('vec', 3, 0.0, 500.0),
    'pixhawk.rate_i_limit': ('vec', 3, 0.0, 100.0),
    'pixhawk.max_rate': ('vec', 3, 0.1, 20.0),
    'wind.mean_speed': (0.0, 20.0),
    'wind.mean_direction': (-10.0, 10.0),
    'wind.gust_sigma_horizontal': (0.0, 10.0),
    'wind.gust_sigma_vertical': (0.0, 10.0),
    'wind.gust_time_constant': (0.01, 1000.0),
    'wind.update_rate': (1.0, 1000.0),
    'ground_fallback.standalone_ground': 'bool',
    'ground_fallback.stiffness': (10.0, 1e6),
    'ground_fallback.damping': (0.0, 1e4),
    'ground_fallback.friction': (0.0, 5.0),
    'ground_fallback.friction_damping': (0.0, 1e4),
    'ground_fallback.friction_stiffness': (0.0, 1e5),
    'sensors.imu.gyro_sigma': (0.0, 1.0),
    'sensors.imu.accel_sigma': (0.0, 10.0),
    'sensors.imu.orientation_sigma': (0.0, 0.5),
    'sensors.garmin.min_range': (0.0, 10.0),
    'sensors.garmin.max_range': (0.5, 100.0),
    'sensors.garmin.sigma': (0.0, 1.0),
    'sensors.garmin.sigma_near': (0.0, 1.0),
    'sensors.garmin.rate': (0.1, 1000.0),
    'sensors.battery.cells': (1, 14),
    'sensors.battery.capacity': (0.1, 100.0),
    'sensors.battery.initial_charge': (0.0, 1.0),
    'sensors.battery.internal_resistance': (0.0, 1.0),
    'sensors.battery.avionics_power': (0.0, 1000.0),
    'sensors.battery.air_density': (0.5, 1.5),
    'sensors.battery.prop_diameter': (0.05, 2.0),
    'sensors.battery.figure_of_merit': (0.1, 1.0),
    'sensors.battery.drive_efficiency': (0.1, 1.0),
    'se3.kp_horizontal': (0.0, 50.0),
    'se3.kv_horizontal': (0.0, 50.0),
    'se3.ka_horizontal': (0.0, 2.0),
    'se3.jerk_feedforward_lead': (0.0, 1.0),
    'se3.kp_vertical': (0.0, 100.0),
    'se3.kv_vertical': (0.0, 50.0),
    'se3.ka_vertical': (0.0, 2.0),
    'se3.kq_roll_pitch': (0.1, 50.0),
    'se3.kq_yaw': (0.1, 50.0),
    'se3.kiw': (0.0, 10.0),
    'se3.kiw_limit': (0.0, 20.0),
    'se3.max_tilt': (0.05, 1.2),
    'se3.thrust_saturation': (0.3, 1.0),
    'mass_estimator.km': (0.0, 50.0),
    'mass_estimator.km_limit': (0.0, 20.0),
    'tracker.position_gain': (0.05, 20.0),
    'tracker.velocity_gain': (0.1, 100.0),
    'tracker.braking_fraction': (0.05, 1.0),
    'tracker.heading_gain': (0.05, 20.0),
    'tracker.max_trajectory_points': (1, 1000000),
    'tracker.max_trajectory_dt': (0.001, 1000.0),
    'tracker.goal_tolerance': (1e-4, 1.0),
    'landoff.takeoff_height': (0.5, 20.0),
    'landoff.takeoff_speed': (0.05, 5.0),
    'landoff.takeoff_acceleration': (0.05, 10.0),
    'landoff.rampup_time': (0.0, 10.0),
    'landoff.max_position_difference': (0.05, 5.0),
    'landoff.landing_speed': (0.05, 5.0),
    'landoff.landing_acceleration': (0.05, 10.0),
    'landoff.elanding_speed': (0.05, 5.0),
    'landoff.elanding_acceleration': (0.05, 10.0),
    'landoff.landing_reference_depth': (0.05, 5.0),
    'landoff.cutoff_mass_factor': (0.05, 0.95),
    'landoff.cutoff_timeout': (0.0, 10.0),
    'landoff.still_speed': (0.0, 1.0),
    'landoff.still_timeout': (0.1, 60.0),
    'landoff.home_tolerance': (0.01, 10.0),
    'landoff.disarm_on_touchdown': 'bool',
    'estimation.default': ('GPS', 'OPTFLOW'),
    'estimation.fallback': ('GPS', 'OPTFLOW'),
    'estimation.gps.rate': (0.1, 1000.0),
    'estimation.gps.drift_sigma': (0.0, 50.0),
    'estimation.gps.drift_tau': (0.1, 1e6),
    'estimation.gps.white_sigma': (0.0, 10.0),
    'estimation.gps.fusion_time_constant': (0.01, 100.0),
    'estimation.gps.vertical_drift_sigma': (0.0, 10.0),
    'estimation.gps.vertical_drift_tau': (0.1, 1e6),
    'estimation.gps.vertical_white_sigma': (0.0, 10.0),
    'estimation.gps.heading_sigma': (0.0, 1.0),
    'estimation.gps.heading_tau': (0.1, 1e6),
    'estimation.optflow.velocity_bias_sigma': (0.0, 5.0),
    'estimation.optflow.velocity_bias_tau': (0.1, 1e6),
    'estimation.optflow.scale_error_sigma': (0.0, 0.5),
    'estimation.optflow.velocity_white_sigma': (0.0, 5.0),
    'estimation.optflow.rate': (0.1, 1000.0),
    'estimation.brick.timeout': (0.01, 60.0),
    'estimation.brick.fusion_time_constant': (0.0, 10.0),
    'estimation.brick.heading_time_constant': (0.0, 10.0),
    'safety.min_height': (-10.0, 100.0),
    'safety.max_height': (0.0, 1000.0),
    'safety.min_height_brick': (-10.0, 100.0),
    'safety.max_height_brick': (-10.0, 1000.0),
    'safety.failsafe_tilt': (0.1, math.pi),
}

CONSTRAINT_KEYS = {
    'horizontal_speed': (0.01, 30.0), 'horizontal_acceleration': (0.01, 30.0),
    'horizontal_jerk': (0.1, 1000.0), 'ascending_speed': (0.01, 20.0),
    'ascending_acceleration': (0.01, 30.0), 'descending_speed': (0.01, 20.0),
    'descending_acceleration': (0.01, 30.0), 'vertical_jerk': (0.1, 1000.0),
    'heading_speed': (0.01, 20.0), 'heading_acceleration': (0.01, 100.0),
}


def load_uav_params(config_dir):
    """Merged dict of ``<config_dir>/uav_dynamics.yaml`` and ``<config_dir>/control.yaml``.

    Raises ValueError naming the file (unreadable) or the key (present in both files).
    """
    out = {}
    for name in ('uav_dynamics.yaml', 'control.yaml'):
        path = os.path.join(config_dir, name)
        data = load_yaml(name, config_dir)
        for k, v in data.items():
            if k in out:
                raise ValueError(f'{path}: top-level key {k!r} also defined in another UAV file')
            out[k] = v
    return out


def get(params, dotted):
    """Value at a dotted key, or raise ValueError('uav params: <key>: missing')."""
    node = params
    for part in dotted.split('.'):
        if not isinstance(node, dict) or part not in node:
            raise ValueError(f'uav params: {dotted}: missing')
        node = node[part]
    return node


def _number(key, v, lo, hi):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
            or not lo <= v <= hi:
        raise ValueError(f'uav params: {key}: {v!r} is not a number in [{lo}, {hi}]')
    return float(v)


def validate_uav_params(params):
    """Check the merged UAV parameter dict; return it unchanged.  ValueError names the bad key."""
    if not isinstance(params, dict):
        raise ValueError('uav params: expected a dict')
    for key, spec in _SCHEMA.items():
        v = get(params, key)
        if spec == 'bool':
            if not isinstance(v, bool):
                raise ValueError(f'uav params: {key}: {v!r} is not true/false')
        elif isinstance(spec[0], str) and spec[0] == 'vec':
            _, n, lo, hi = spec
            if not isinstance(v, (list, tuple)) or len(v) != n:
                raise ValueError(f'uav params: {key}: {v!r} is not a list of {n} numbers')
            for i, x in enumerate(v):
                _number(f'{key}[{i}]', x, lo, hi)
        elif isinstance(spec[0], str):
            if v not in spec:
                raise ValueError(f'uav params: {key}: {v!r} is not one of {list(spec)}')
        else:
            _number(key, v, spec[0], spec[1])
    if get(params, 'sensors.garmin.min_range') >= get(params, 'sensors.garmin.max_range'):
        raise ValueError('uav params: sensors.garmin.min_range: must be < max_range')
    if get(params, 'safety.min_height') >= get(params, 'safety.max_height'):
        raise ValueError('uav params: safety.min_height: must be < safety.max_height')
    sets = get(params, 'constraints.sets')
    if not isinstance(sets, dict) or not sets:
        raise ValueError('uav params: constraints.sets: expected a non-empty mapping of named sets')
    for name, cs in sets.items():
        if not isinstance(cs, dict):
            raise ValueError(f'uav params: constraints.sets.{name}: expected a mapping')
        for k, (lo, hi) in CONSTRAINT_KEYS.items():
            if k not in cs:
                raise ValueError(f'uav params: constraints.sets.{name}.{k}: missing')
            _number(f'constraints.sets.{name}.{k}', cs[k], lo, hi)
    default = get(params, 'constraints.default')
    if default not in sets:
        raise ValueError(f'uav params: constraints.default: {default!r} is not one of {sorted(sets)}')
    return params


def frame_mount(frames, name):
    """(xyz, rpy) of a sensor mount from the uav_frames.yaml dict (or its ``frames`` mapping)."""
    table = frames.get('frames', frames)
    if name not in table:
        raise ValueError(f'uav frames: frames.{name}: missing')
    m = table[name]
    try:
        xyz = [float(x) for x in m['xyz']]
        rpy = [float(x) for x in m['rpy']]
    except (KeyError, TypeError, ValueError) as err:
        raise ValueError(f'uav frames: frames.{name}: needs xyz and rpy lists') from err
    if len(xyz) != 3 or len(rpy) != 3 or not all(math.isfinite(x) for x in xyz + rpy):
        raise ValueError(f'uav frames: frames.{name}: xyz and rpy must be 3 finite numbers')
    return xyz, rpy


def landing_feet(frames):
    """Landing-gear feet [[x, y, z], ...] in the body frame [m] from the uav_frames.yaml dict."""
    try:
        feet = [[float(c) for c in f] for f in frames['landing_gear']['feet']]
    except (KeyError, TypeError, ValueError) as err:
        raise ValueError('uav frames: landing_gear.feet: missing or not a list of [x, y, z]') from err
    if not feet or any(len(f) != 3 or not all(math.isfinite(c) for c in f) for f in feet):
        raise ValueError('uav frames: landing_gear.feet: expected a list of [x, y, z]')
    return feet


def quiet_params(params, wind=True, gps=True, optflow=True, sensors=False):
    """Deep copy of ``params`` with noise sources switched off (for tests and debugging).

    :param wind: calm air (no mean wind, no gusts); :param gps: no GPS drift/noise (GPS and the
    shared height/heading errors); :param optflow: no optic-flow drift; :param sensors: no IMU
    and Garmin noise
    """
    p = copy.deepcopy(params)
    if wind:
        p['wind'].update(mean_speed=0.0, gust_sigma_horizontal=0.0, gust_sigma_vertical=0.0)
    if gps:
        p['estimation']['gps'].update(drift_sigma=0.0, white_sigma=0.0, vertical_drift_sigma=0.0,
                                      vertical_white_sigma=0.0, heading_sigma=0.0)
    if optflow:
        p['estimation']['optflow'].update(velocity_bias_sigma=0.0, scale_error_sigma=0.0,
                                          velocity_white_sigma=0.0)
    if sensors:
        p['sensors']['imu'].update(gyro_sigma=0.0, accel_sigma=0.0, orientation_sigma=0.0)
        p['sensors']['garmin'].update(sigma=0.0, sigma_near=0.0)
    return p
