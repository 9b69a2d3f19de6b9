"""Issue-2 trial: every UAV takes off, flies a square at its own altitude and lands at home; prints
a per-UAV summary (position errors against ground truth, flight time) and writes it as JSON.

Parameters: ~arena (str, required), ~num_uavs (int, 3), ~side [m] (4.0), ~altitudes [m]
([3.0, 4.0, 5.0], paper Sec. 4.2), ~timeout [s sim] (600), ~report (str, JSON path, '' = none).
"""
import json
import os

import rospy

from wall_building.arena import load_arena

from .flight import UavClient, fly_all, square

UAV_NAMES = ('uav1', 'uav2', 'uav3')


def summary_lines(records, seed):
    lines = [f'trial_flight summary (seed {seed}, sim time; errors vs. ground truth):',
             f'{"uav":6} {"flight[s]":>9} {"wp truth err mean/max [m]":>26} {"wp z err max":>13}'
             f' {"landing err xy":>15} {"est-truth xy":>13}']
    for name, r in sorted(records.items()):
        errs = [w['truth_error'] for w in r['waypoints']] or [float('nan')]
        zerr = max((w['truth_vertical_error'] for w in r['waypoints']), default=float('nan'))
        lines.append(f'{name:6} {r["flight_time"]:9.1f} {sum(errs) / len(errs):13.2f} /{max(errs):6.2f}     '
                     f'{zerr:13.2f} {r["landing_truth_error_xy"]:15.2f} {r["estimate_vs_truth_xy"]:13.2f}')
    return lines


def main():
    rospy.init_node('trial_flight')
    arena = load_arena(rospy.get_param('~arena'))
    n = int(rospy.get_param('~num_uavs', 3))
    side = float(rospy.get_param('~side', 4.0))
    altitudes = rospy.get_param('~altitudes', [3.0, 4.0, 5.0])
    report = rospy.get_param('~report', '')
    seed = rospy.get_param('/sim_world/seed', '?')
    clients = [UavClient(name) for name in UAV_NAMES[:n]]
    for c in clients:
        c.wait_ready(timeout=60.0)
    plans = {}
    for i, c in enumerate(clients):
        x, y, h = arena.uav_start[i]
        plans[c.name] = (square((x, y), h, altitudes[i % len(altitudes)], side,
                                 inside=lambda p: arena.contains(p, margin=1.5)), h)
    records = fly_all(clients, plans, timeout_sim=float(rospy.get_param('~timeout', 600.0)))
    for line in summary_lines(records, seed):
        print(line, flush=True)
    if report:
        os.makedirs(os.path.dirname(os.path.abspath(report)), exist_ok=True)
        with open(report, 'w') as f:
            json.dump({'seed': seed, 'uavs': records}, f, indent=2)
        print(f'report written to {report}', flush=True)
