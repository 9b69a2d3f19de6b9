"""Parameters of the mission state machines (config/mission.yaml), validated once (ROS-free).

    params = load_mission_params()                 # the package's config/mission.yaml
    params = load_mission_params(overrides={'strategy': {'uav2_waits': True}})
    params.grasp.align_tolerance                   # 0.2 [m]

Every key of the file is required to be known; a missing, unknown, mistyped or out-of-range key
raises ValueError naming it (``grasp.align_tolerance: -1 must be > 0``).
"""
import math
import os
from types import SimpleNamespace

import yaml

CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..', 'config',
                      'mission.yaml')

POS, NONNEG, FRAC, BOOL, STR, COUNT, COUNT0 = 'pos', 'nonneg', 'frac', 'bool', 'str', 'count', 'count0'

# section -> key -> kind (pos: float > 0, nonneg: float >= 0, frac: 0 < x <= 1, count: int >= 1,
# count0: int >= 0)
SCHEMA = {
    'strategy': {'uav2_waits': BOOL, 'scanner': STR, 'scan': BOOL, 'scan_attempts': COUNT,
                 'max_items': COUNT0, 'wait_start': BOOL},
    'timing': {'decision_period': POS, 'takeoff_timeout': POS, 'goto_speed_estimate': POS,
               'goto_margin': NONNEG, 'land_timeout': POS, 'odom_timeout': POS,
               'map_timeout': NONNEG, 'map_grace': NONNEG},
    'check': {'min_battery_voltage': NONNEG, 'stream_timeout': POS},
    'safety': {'hard_tilt_error': POS, 'hard_tilt_time': NONNEG},
    'altitudes': {'search_height': POS, 'place_height': POS, 'wait_offset': NONNEG,
                  'arrive_tolerance': POS},
    'grasp': {'align_tolerance': POS, 'align_heading_tolerance': POS, 'descend_height': POS,
              'break_distance': POS, 'lost_timeout': POS, 'max_alignment_failures': COUNT,
              'detection_timeout': POS, 'search_radius': POS, 'brick_align_tolerance': POS,
              'brick_align_relax': NONNEG, 'brick_align_max': POS, 'brick_align_timeout': POS,
              'touch_height': POS, 'descend_overshoot': NONNEG, 'descend_speed': POS,
              'grasp_constraints': STR, 'transfer_constraints': STR, 'mass_drop_factor': FRAC,
              'grasp_tilt_abort': POS, 'bottom_timeout': POS, 'max_grasp_attempts': COUNT,
              'ascend_height': POS, 'hall_confirm_time': NONNEG, 'axis_gate': POS,
              'descend_break_distance': POS, 'gps_min_height': POS, 'brick_estimator': BOOL,
              'abort_hall_grace': NONNEG, 'no_target_wait': NONNEG},
    'place': {'align_tolerance': POS, 'spot_gate': POS, 'spot_lateral_gate': POS, 'spot_body_gate': POS, 'turn_after': COUNT,
              'spot_timeout': POS, 'spot_retries': COUNT0, 'align_timeout': POS, 'release_gap': NONNEG,
              'carried_drop': POS, 'release_tolerance': POS,
              'release_lateral_tolerance': POS,
              'release_settle_timeout': POS, 'max_realigns': COUNT0, 'lateral_gate': POS, 'release_wait': NONNEG, 'check_timeout': POS,
              'check_frames': COUNT, 'stay_margin': NONNEG, 'check_dead_zone': NONNEG, 'check_view_ahead': NONNEG, 'check_view_behind': NONNEG, 'check_view_tan_forward': POS,
              'check_view_tan_backward': POS,
              'check_back': NONNEG,
              'check_camera_offset': NONNEG, 'check_camera_below': NONNEG,
              'spot_gap': NONNEG, 'aim_gap': NONNEG, 'release_along_realign': POS, 'align_above_layer': POS, 'spot_min_height': POS, 'spot_lateral_min_height': POS, 'spot_lateral_max_length': POS,
              'view_row_end': NONNEG, 'align_window': POS, 'align_min_spots': COUNT,
              'align_spread': POS, 'incomplete_behind': NONNEG, 'release_settle_radius': POS,
              'release_speed': POS, 'aim_brick': BOOL, 'check_min_bounced': COUNT, 'lateral_from_incomplete': BOOL, 'descend_along': BOOL, 'blind_estimator': STR, 'hold_margin': NONNEG, 'over_radius': POS, 'axis_gain': FRAC, 'axis_step': POS, 'frame_smoothing': NONNEG, 'search_dwell': POS,
              'search_step': POS, 'search_steps': COUNT0},
    'team': {'lock_radius': POS, 'lock_timeout': POS, 'place_lock_timeout': POS, 'layer_margin': NONNEG,
             'vertical_clearance': POS, 'hold_margin': NONNEG, 'hold_timeout': POS,
             'lock_confirm': NONNEG, 'yield_after': POS},
}


def _value(name, kind, v):
    if kind == BOOL:
        if not isinstance(v, bool):
            raise ValueError('%s: %r must be true or false' % (name, v))
        return v
    if kind == STR:
        if not isinstance(v, str) or not v:
            raise ValueError('%s: %r must be a non-empty string' % (name, v))
        return v
    if kind in (COUNT, COUNT0):
        if isinstance(v, bool) or not isinstance(v, int) or v < (1 if kind == COUNT else 0):
            raise ValueError('%s: %r must be an integer >= %d' % (name, v, 1 if kind == COUNT else 0))
        return v
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ValueError('%s: %r must be a finite number' % (name, v))
    v = float(v)
    if kind == POS and not v > 0.0:
        raise ValueError('%s: %r must be > 0' % (name, v))
    if kind == NONNEG and v < 0.0:
        raise ValueError('%s: %r must be >= 0' % (name, v))
    if kind == FRAC and not 0.0 < v <= 1.0:
        raise ValueError('%s: %r must be in (0, 1]' % (name, v))
    return v


def _merge(base, over, where=''):
    out = dict(base)
    for k, v in (over or {}).items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v, where + k + '.')
        else:
            out[k] = v
    return out


def validate(d, source='mission parameters'):
    """Namespace of the validated dict ``d`` (sections and keys of SCHEMA, all required)."""
    if not isinstance(d, dict):
        raise ValueError('%s: expected a mapping of sections' % source)
    unknown = set(d) - set(SCHEMA)
    if unknown:
        raise ValueError('%s: unknown section(s) %s' % (source, sorted(unknown)))
    out = {}
    for sec, keys in SCHEMA.items():
        s = d.get(sec)
        if not isinstance(s, dict):
            raise ValueError('%s: section %s missing or not a mapping' % (source, sec))
        bad = set(s) - set(keys)
        if bad:
            raise ValueError('%s: unknown key(s) %s' % (source, ', '.join('%s.%s' % (sec, k)
                                                                       for k in sorted(bad))))
        vals = {}
        for k, kind in keys.items():
            if k not in s:
                raise ValueError('%s: %s.%s is missing' % (source, sec, k))
            vals[k] = _value('%s.%s' % (sec, k), kind, s[k])
        out[sec] = SimpleNamespace(**vals)
    g = out['grasp']
    if g.brick_align_max < g.brick_align_tolerance:
        raise ValueError('%s: grasp.brick_align_max %.3f < grasp.brick_align_tolerance %.3f'
                         % (source, g.brick_align_max, g.brick_align_tolerance))
    if g.break_distance <= g.align_tolerance:
        raise ValueError('%s: grasp.break_distance must exceed grasp.align_tolerance' % source)
    if g.touch_height - g.descend_overshoot < 0.0:
        raise ValueError('%s: grasp.touch_height - grasp.descend_overshoot < 0 (BRICK frame '
                         'references must stay >= 0)' % source)
    if out['place'].blind_estimator not in ('GPS', 'OPTFLOW'):
        raise ValueError('%s: place.blind_estimator %r must be GPS or OPTFLOW'
                         % (source, out['place'].blind_estimator))
    pl = out['place']
    if pl.spot_lateral_min_height > pl.spot_min_height:
        raise ValueError('%s: place.spot_lateral_min_height %.2f > place.spot_min_height %.2f'
                         % (source, pl.spot_lateral_min_height, pl.spot_min_height))
    t = out['team']
    if t.yield_after >= t.hold_timeout:
        raise ValueError('%s: team.yield_after %.1f s must be < team.hold_timeout %.1f s'
                         % (source, t.yield_after, t.hold_timeout))
    if t.layer_margin >= 0.5 * t.vertical_clearance:
        raise ValueError('%s: team.layer_margin %.2f must be < half team.vertical_clearance %.2f '
                         '(a UAV on its layer must not claim the next one)'
                         % (source, t.layer_margin, t.vertical_clearance))
    return SimpleNamespace(**out)


def load_mission_params(path=None, overrides=None):
    """Validated parameters of ``path`` (default config/mission.yaml) with ``overrides`` (a nested
    dict, e.g. from ROS parameters) merged in."""
    path = path or CONFIG
    with open(path) as f:
        d = yaml.safe_load(f) or {}
    return validate(_merge(d, overrides), '%s' % os.path.basename(path))
