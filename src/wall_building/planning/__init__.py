"""ROS-free planning of the wall-building mission (paper Sec. 4.2 and 5.1).

* ``scan_planner``: zig-zag coverage path over the arena for the scanning UAV, with turns of radius
  rho = v_t^2 / a_max, a speed profile and sampling as a time-parametrised trajectory.
* ``task_split``: the deterministic split of the wall and the UAV brick stack among the three UAVs
  (channels, stack parts, flight altitudes) and each UAV's brick plan.
* ``plan_state``: execution state of one UAV's plan (failed grasps, dropped bricks) and its
  persistence to a YAML file for restarts.

    from wall_building.planning import ScanParams, plan_scan, map_from_arena, split_tasks
"""
from .scan_planner import ScanParams, ScanPlan, coverage, plan_scan, shrink_convex
from .task_split import (MapLine, MissionMap, PlanItem, SplitParams, TeamPlan, UavPlan,
                         map_from_arena, split_tasks)
from .plan_state import PlanState

__all__ = ['ScanParams', 'ScanPlan', 'coverage', 'plan_scan', 'shrink_convex', 'MapLine',
           'MissionMap', 'PlanItem', 'SplitParams', 'TeamPlan', 'UavPlan', 'map_from_arena',
           'split_tasks', 'PlanState', 'load_planning_config']


def load_planning_config(path=None):
    """(ScanParams, SplitParams, plan_state kwargs) from a planning YAML file (default: the
    package's config/planning.yaml); unknown sections or keys raise ValueError."""
    import os
    import yaml
    if path is None:
        path = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', '..',
                            'config', 'planning.yaml')
    with open(path) as f:
        d = yaml.safe_load(f) or {}
    bad = set(d) - {'scan', 'split', 'plan_state'}
    if bad:
        raise ValueError('%s: unknown section(s) %s' % (path, sorted(bad)))
    st = dict(d.get('plan_state') or {})
    if set(st) - {'ban_time', 'max_attempts'}:
        raise ValueError('%s: unknown plan_state key(s) %s' % (path, sorted(set(st) - {'ban_time', 'max_attempts'})))
    return ScanParams.from_dict(d.get('scan')), SplitParams.from_dict(d.get('split')), st
