"""plan_scan: plan the scan of an arena file, print its figures against the lower bound, check
the coverage, optionally write the sampled trajectory (YAML) and a PNG plot.  ROS-free.

    plan_scan --arena config/arenas/default.yaml --plot build/scan.png [--trajectory traj.yaml]
"""
import argparse
import os
import sys

import numpy as np
import yaml

from ..arena import load_arena
from . import load_planning_config
from .scan_planner import coverage, plan_scan


def plot_scan(plan, arena, path, title=''):
    """PNG of the path (coloured by speed) over the arena: border, the margin the path keeps,
    the region that must be seen, the W channels, the stacks and the take-off area."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    def closed(p):
        p = np.asarray(p)
        return np.vstack([p, p[:1]])
    fig, ax = plt.subplots(figsize=(7.5, 8.5))
    b = closed(arena.border)
    ax.plot(b[:, 0], b[:, 1], 'k-', lw=1.5, label='net')
    m = closed(plan.margin_polygon)
    ax.plot(m[:, 0], m[:, 1], 'r--', lw=0.8, label='safety margin %.1f m' % plan.params.safety_margin)
    c = closed(plan.coverage_polygon)
    ax.plot(c[:, 0], c[:, 1], 'c:', lw=0.8, label='must be seen at %.1f m' % plan.params.coverage_height)
    t = closed(arena.takeoff_polygon())
    ax.fill(t[:, 0], t[:, 1], color='0.9', ec='0.6', label='take-off area')
    for st, col, name in ((arena.uav_stack, 'tab:orange', 'UAV stack'), (arena.ugv_stack, 'tab:purple', 'UGV stack')):
        s = closed(st.corners())
        ax.fill(s[:, 0], s[:, 1], color=col, alpha=0.4, label=name)
    for ch in arena.channels:
        ax.plot([ch.start[0], ch.end[0]], [ch.start[1], ch.end[1]], '-', lw=3,
                color='tab:orange' if ch.index == 3 else 'tab:blue')
        ax.annotate(str(ch.index), ch.center, fontsize=8, ha='center', va='center', color='w')
    for w in arena.ugv_walls:
        s = closed(w.corners())
        ax.fill(s[:, 0], s[:, 1], color='0.5')
    pts = plan.points
    seg = np.stack([pts[:-1], pts[1:]], axis=1)
    lc = LineCollection(seg, cmap='viridis', linewidths=1.6)
    lc.set_array(0.5 * (plan.v[:-1] + plan.v[1:]))
    ax.add_collection(lc)
    fig.colorbar(lc, ax=ax, fraction=0.04, label='speed [m/s]')
    ax.plot(*pts[0], 'g^', ms=9, label='start')
    ax.plot(*pts[-1], 'rs', ms=8, label='end')
    ax.set_aspect('equal')
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.set_title(title, fontsize=9)
    ax.legend(loc='upper center', bbox_to_anchor=(0.5, -0.07), ncol=4, fontsize=7)
    ax.grid(alpha=0.3)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=120, bbox_inches='tight')
    plt.close(fig)


def report_lines(plan, cov_wall, cov_ground):
    s = plan.summary()
    return [
        'scan plan: %d lanes along %.1f deg, spacing %.2f m (swath %.2f m = footprint %.2f m x (1 - overlap %.2f))'
        % (s['lanes'], s['sweep_heading_deg'], s['lane_spacing_m'], s['swath_m'],
           s['footprint_at_coverage_height_m'][1], plan.params.overlap),
        'turn radius rho = v_t^2 / a_max = %.3f m' % s['turn_radius_m'],
        'path length %.1f m   (lower bound area / swath = %.1f m, ratio %.3f)'
        % (s['length_m'], s['lower_bound_length_m'], s['length_m'] / s['lower_bound_length_m']),
        'duration    %.1f s   (lower bound area / swath / v_scan = %.1f s, ratio %.3f)'
        % (s['duration_s'], s['lower_bound_duration_s'], s['duration_ratio']),
        'coverage: %.2f %% of the arena minus %.1f m at the wall top (z = %.1f m), %.2f %% of the whole arena on the ground'
        % (100 * cov_wall, plan.params.coverage_inset, plan.params.coverage_height, 100 * cov_ground),
        'trajectory: %d points every %.2f s' % (s['trajectory_points'], plan.params.dt),
    ]


def main(argv=None):
    ap = argparse.ArgumentParser(prog='plan_scan', description=__doc__.split('\n')[0])
    ap.add_argument('--arena', required=True, help='arena YAML file')
    ap.add_argument('--config', default=None, help='planning YAML (default: config/planning.yaml)')
    ap.add_argument('--uav', type=int, default=1, help='start near this UAV\'s take-off spot (1..3)')
    ap.add_argument('--plot', default='', help='write a PNG of the path')
    ap.add_argument('--trajectory', default='', help='write the sampled trajectory (YAML)')
    a = ap.parse_args(argv)
    try:
        arena = load_arena(a.arena)
        scan, _, _ = load_planning_config(a.config)
        if not 1 <= a.uav <= len(arena.uav_start):
            raise ValueError('--uav must be in 1..%d' % len(arena.uav_start))
        plan = plan_scan(arena.border, scan, start=arena.uav_start[a.uav - 1][:2])
    except (OSError, ValueError) as e:
        print('plan_scan: %s' % e, file=sys.stderr)
        return 2
    cw, _ = coverage(plan, plan.coverage_polygon)
    cg, _ = coverage(plan, arena.border, z=0.0)
    lines = report_lines(plan, cw, cg)
    for line in lines:
        print(line)
    if a.trajectory:
        tt, xyz, hh = plan.sample()
        with open(a.trajectory, 'w') as f:
            yaml.safe_dump({'dt': plan.params.dt, 'frame': 'world',
                            'points': [[round(float(x), 4) for x in (*p, h)] for p, h in zip(xyz, hh)]},
                           f, default_flow_style=None)
        print('trajectory written: %s' % a.trajectory)
    if a.plot:
        s = plan.summary()
        plot_scan(plan, arena, a.plot,
                  '%s: %d lanes, %.0f m, %.0f s (lower bound %.0f s), rho %.2f m, alt %.1f m'
                  % (arena.name or os.path.basename(a.arena), s['lanes'], s['length_m'],
                     s['duration_s'], s['lower_bound_duration_s'], s['turn_radius_m'],
                     plan.params.altitude))
        print('plot written: %s' % a.plot)
    return 0 if min(cw, cg) >= 1.0 - 1e-9 else 1


if __name__ == '__main__':
    sys.exit(main())
