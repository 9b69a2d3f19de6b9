#!/usr/bin/env python3
"""Milliseconds per frame of the simulated depth and fish-eye cameras (issue 3), one core.

Builds the default arena (config/arenas/default.yaml: wall blocks and wings, UGV walls, both brick
stacks, the take-off area, three UAVs) with the camera models of config/cameras.yaml,
config/bluefox_ocam.yaml and config/uav_frames.yaml, writes it as a scene file for the C++
executable `render_bench` (src/render/bench/render_bench.cpp) and runs it over representative views
of uav1: scanning at 4.5 m, grasping with the camera ~0.2 m above a brick, carrying an orange brick
over the wall, over the take-off area among the other UAVs, beside the UGV stack pillars.
Figures: render_depth_ms, render_fisheye_ms (mean over the views; scene building included).
Usage: bench_render.py [--dump DIR] (writes the rendered images as PNG)
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results import record  # noqa: E402

from wall_building.arena import brick_box, load_arena  # noqa: E402

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
CONFIG = os.path.join(ROOT, 'config')
EXE = os.environ.get('RENDER_BENCH', os.path.join(ROOT, 'build', 'ws', 'devel', 'lib', 'wall_building', 'render_bench'))
TYPES = {'UAV': 0, 'RED': 1, 'GREEN': 2, 'BLUE': 3, 'ORANGE': 4, 'uav_wall_block': 10,
         'uav_wall_wing': 11, 'ugv_wall': 12, 'takeoff_area': 13}
FRAMES = 40


def quat_rz_rx(yaw, roll=0.0):
    """(x, y, z, w) of Rz(yaw) Rx(roll)."""
    cy, sy, cr, sr = math.cos(yaw / 2), math.sin(yaw / 2), math.cos(roll / 2), math.sin(roll / 2)
    return (cy * sr, sy * sr, sy * cr, cy * cr)


def body_line(kind, name, c, yaw, size, roll=0.0):
    q = quat_rz_rx(yaw, roll)
    return 'body %d %s %s %s %s' % (TYPES[kind], name, ' '.join('%.6f' % v for v in c),
                                    ' '.join('%.9f' % v for v in q), ' '.join('%.6f' % v for v in size))


def load(name):
    with open(os.path.join(CONFIG, name)) as f:
        return yaml.safe_load(f)


def static_lines(arena):
    """Camera models, UAV model and every static body and brick of the arena."""
    cams, ocam, frames = load('cameras.yaml'), load('bluefox_ocam.yaml'), load('uav_frames.yaml')
    d, n = cams['depth'], cams['depth']['noise']
    out = ['depth %d %d %r %r %r %r' % (d['width'], d['height'], d['fx'], d['fy'], d['cx'], d['cy']),
           'noise %r %r %d %r %d %r %r %r' % (n['subpixel'], n['baseline'], n['correlation_px'],
                                              n['dropout_fraction'], n['dropout_blob_px'], n['min_range'],
                                              n['max_range'], d['wing_visible_prob']),
           'ocam %d %d %r %r %r %r %r %r %d %s %d %s' % (
               ocam['width'], ocam['height'], ocam['fov_deg'], ocam['xc'], ocam['yc'], ocam['c'], ocam['d'],
               ocam['e'], len(ocam['pol']), ' '.join(map(repr, ocam['pol'])), len(ocam['invpol']),
               ' '.join(map(repr, ocam['invpol'])))]
    for cam in ('depth', 'fisheye'):
        m = frames['frames'][cams[cam]['mount']]
        out.append('mount %s %s' % (cam, ' '.join(repr(float(v)) for v in m['xyz'] + m['rpy'])))
    for top, foot in zip(cams['scene']['uav_model']['leg_tops'], frames['landing_gear']['feet']):
        out.append('leg %s' % ' '.join(repr(float(v)) for v in top + foot))
    for b in arena.static_boxes() + arena.ground_markings():
        out.append(body_line(b.kind, b.name, b.center, b.heading, b.size, b.roll))
    for br in arena.bricks():
        bx = brick_box(br)
        out.append(body_line(br.colour, br.id, bx.center, bx.heading, bx.size))
    return out


def view_lines(view):
    """The UAVs (and a carried brick) of one view, rendered from uav1."""
    label, uavs, extra = view
    out = list(extra)
    for name, (x, y, z, yaw) in uavs.items():
        out.append(body_line('UAV', name, (x, y, z), yaw, (0.65, 0.65, 0.45)))
    return out + ['view %s uav1' % label]


def views(arena):
    """(label, {uav: (x, y, z, yaw)}, extra body lines) of uav1's representative situations."""
    st = arena.uav_stack.center
    stack_brick = arena.uav_bricks()[30]          # a green brick inside the stack
    ugv = arena.ugv_stack.center
    ch = arena.channels[0]
    (x2, y2, _), (x3, y3, _) = arena.uav_start[1], arena.uav_start[2]
    others = {'uav2': (x2, y2, 0.42, 1.57), 'uav3': (x3, y3, 0.42, 1.57)}
    carried = body_line('ORANGE', 'carried', (ch.center[0], ch.center[1], 3.0 - 0.32 - 0.1), ch.heading,
                        (1.8, 0.2, 0.2))
    grasp_z = 0.2 + 0.006 + 0.2 + 0.10             # bluefox (body z - 0.10) 0.2 m above the plate
    return [
        ('scan_4.5m', dict(uav1=(st[0], st[1], 4.5, 0.0), **others), []),
        ('grasp_0.2m', dict(uav1=(stack_brick.center[0], stack_brick.center[1] - 0.17, grasp_z,
                                  stack_brick.heading), **others), []),
        ('carry_over_wall', dict(uav1=(ch.center[0], ch.center[1], 3.0, ch.heading), **others), [carried]),
        ('takeoff_1m', dict(uav1=(arena.uav_start[0][0], arena.uav_start[0][1], 1.0, 1.57),
                            uav2=(x2, y2, 1.5, 1.0), uav3=(x3, y3, 2.0, 0.3)), []),
        ('ugv_stack_0.6m', dict(uav1=(ugv[0] + 1.0, ugv[1], 0.6, 3.14), **others), []),
    ]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--dump', help='directory for the rendered images (PNG)')
    args = ap.parse_args()
    if not os.path.exists(EXE):
        print('render_bench not built: run make build', file=sys.stderr)
        return 1
    arena = load_arena(os.path.join(CONFIG, 'arenas', 'default.yaml'))
    lines = static_lines(arena)
    results = {}
    for v in views(arena):   # one scene file per view (the UAV bodies differ)
        with tempfile.NamedTemporaryFile('w', suffix='.scene', delete=False) as f:
            f.write('\n'.join(lines + view_lines(v)) + '\n')
            path = f.name
        cmd = ['taskset', '-c', '0', EXE, path, str(FRAMES)] + (['--dump', args.dump] if args.dump else [])
        out = subprocess.run(cmd, capture_output=True, text=True)
        os.unlink(path)
        if out.returncode != 0:
            print(out.stdout + out.stderr, file=sys.stderr)
            return 1
        line = next(ln for ln in out.stdout.splitlines() if ln.startswith('view '))
        print(line, flush=True)
        f = line.split()
        results[v[0]] = (float(f[f.index('depth_ms') + 1]), float(f[f.index('fisheye_ms') + 1]))
    depth = sum(r[0] for r in results.values()) / len(results)
    fish = sum(r[1] for r in results.values()) / len(results)
    print('worst view: depth %.2f ms, fish-eye %.2f ms' % (max(r[0] for r in results.values()),
                                                          max(r[1] for r in results.values())))
    record('render_depth_ms', depth, 'ms/frame (848x480, 1 core, mean of %d views)' % len(results),
           'C++ prototype: 2.5-4.2 ms; budget 33 ms at 30 Hz')
    record('render_fisheye_ms', fish, 'ms/frame (752x480, 1 core, mean of %d views)' % len(results),
           'C++ prototype: 3.3-6.2 ms; budget 50 ms at 20 Hz')
    return 0


if __name__ == '__main__':
    sys.exit(main())
