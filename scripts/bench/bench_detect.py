#!/usr/bin/env python3
"""Latency and accuracy of the detectors (issue 4) on rendered images with ground truth.

Builds the default arena (config/arenas/default.yaml) with the camera models (the scene file of
bench_render.py), adds views of uav1 and runs the C++ `vision_bench`
(src/vision/bench/vision_bench.cpp): depth (RealSense) and colour (fish-eye) images rendered with
noise, the detector pipeline of the nodelet in the view's mode, CPU time per call on one core.

Views: scanning at 4.5 m over the UAV stack, the UGV pillars, the take-off area and the wall (all
bricks + walls); grasp approach at 2.0 m and 0.8 m above bricks of every colour (one colour); the
wall at 4.5 m along each channel; placing above each channel's left end with a carried brick,
empty and with bricks already in layer 1.
Figures: detect_scan_ms, detect_brick_ms, detect_place_ms (medians over >= 200 frames) and an
accuracy table (recall, false positives per frame, position / heading errors) next to the targets.
Usage: bench_detect.py [--quick] [--only PREFIX] [--list-fp] [--arena-seed N]
  --only PREFIX  only the views whose label starts with PREFIX (diagnosis; figures not recorded)
  --arena-seed N the same views over a generated arena (wall_building.arena.generate_arena(N))
                 instead of config/arenas/default.yaml: a check on layouts the figures were not
                 measured on (figures not recorded)
  --list-fp      print every scanning false positive (with the brick on its camera ray: UGV pillar
                 top / lower brick, UAV stack brick; the nearest wall and take-off rectangle) and missed brick,
                 and a count of the false positives by nearest object (diagnosis)
  BENCH_STDERR=1 (environment): print vision_bench's standard error per view (diagnosis)
  BENCH_WRONG=1 (environment): print each complete place spot on a wrong slot (and every one of the
                 view BENCH_LABEL=LABEL): label, frame, signed along error, the raw result (diagnosis)
"""
import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results import record  # noqa: E402
from bench_render import CONFIG, ROOT, body_line, load, static_lines  # noqa: E402

from wall_building.arena import load_arena  # noqa: E402
from wall_building.arena.generator import generate_arena  # noqa: E402
from wall_building.arena.loader import parse_arena  # noqa: E402
from wall_building.arena import constants as K  # noqa: E402

EXE = os.environ.get('VISION_BENCH', os.path.join(ROOT, 'build', 'ws', 'devel', 'lib', 'wall_building', 'vision_bench'))
TYPE = {'RED': 1, 'GREEN': 2, 'BLUE': 3, 'ORANGE': 4}
MATCH = 0.3          # [m] a detection within this of a brick of its type is a true positive
SWATH = 4.5          # [m] scanning recall counts bricks this close (horizontally) to the UAV: the
                     # swath of the scanning path at 4.5 m with the RealSense's ~90 deg FOV (Sec. 5.1)


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def depth_x_yaw():
    """Yaw [rad] of the depth camera's image x axis in the body frame."""
    m = load('uav_frames.yaml')['frames'][load('cameras.yaml')['depth']['mount']]
    x = rpy_matrix(*m['rpy'])[:, 0]
    return math.atan2(x[1], x[0])


def uav(x, y, z, yaw):
    return body_line('UAV', 'uav1', (x, y, z), yaw, (0.65, 0.65, 0.45))


def views(arena, quick, grasp_alts=(2.0, 0.8), grasp_offset=0.15):
    """[(label, mode, colour, layer, carried, repeats, [extra body lines], uav line, extra gt)]"""
    rep = 2 if quick else 6
    out = []
    # Scanning at 4.5 m: a lawn-mower grid over the stacks, the take-off area and the wall.
    st, ugv = arena.uav_stack.center, arena.ugv_stack.center
    spots = [(st[0] + dx, st[1] + dy) for dx in (-4.5, -1.5, 1.5, 4.5) for dy in (-2.0, 0.0, 2.0)]
    spots += [(ugv[0] + dx, ugv[1] + dy) for dx in (-1.5, 1.5) for dy in (-2.0, 0.0, 2.0)]
    spots += [(arena.takeoff_area.center[0] + dx, arena.takeoff_area.center[1]) for dx in (-6.0, 0.0, 6.0)]
    spots += [(c.center[0], c.center[1]) for c in arena.channels]
    for i, (x, y) in enumerate(spots):
        out.append(('scan%02d' % i, 'scan', 0, 1, 0, rep, [], uav(x, y, 4.5, 0.3 * (i % 4)), None))
    # Walls at 4.5 m: the image's wide axis along each channel.
    off = depth_x_yaw()
    for c in arena.channels:
        for k, d in enumerate((-0.4, 0.0, 0.4)):
            xy = c.center + d * c.direction
            out.append(('wall%d_%d' % (c.index, k), 'scan', 0, 1, 0, rep, [], uav(xy[0], xy[1], 4.5, c.heading - off), None))
    # Grasp approach: the UAV body above a brick, heading along it (gripper over the plate).
    bricks = arena.uav_bricks()
    chosen = [b for b in bricks if b.colour == 'RED'][3:6] + [b for b in bricks if b.colour == 'GREEN'][2:4] + \
        [b for b in bricks if b.colour == 'BLUE'][2:4] + [b for b in bricks if b.colour == 'ORANGE'][1:2]
    for alt in grasp_alts:
        for i, b in enumerate(chosen):
            dx, dy = (grasp_offset * math.cos(i), grasp_offset * math.sin(i))   # not exactly centred
            out.append(('grasp%.1f_%d' % (alt, i), 'grasp', TYPE[b.colour], 1, 0, 2 * rep + 1, [],
                        uav(b.center[0] + dx, b.center[1] + dy, alt, b.heading + 0.05 * (i - 3)), None))
    # Placing as the mission flies it (docs/mission.md, mission.yaml place.align_above_layer): the
    # body 1.5 m above the layer surface, facing the channel's end (+u), over the slot it places
    # and 0.15 / 0.3 m before it, a RED brick carried under the body (place.carried_drop: bottom
    # 0.526 m below the body), the channel empty or with two or three bricks in layer 1 (a GREEN
    # brick carried over three: open-ended spots, detection.yaml place.open_end).  Static views: the
    # leg and the carried brick hide the channel right under the body, which the detector's memory
    # of earlier frames (a flight) would fill; here such a spot is rightly not complete.
    for c in arena.channels[:3]:
        for filled, carried in ((0, 'RED'), (2, 'RED'), (3, 'RED'), (3, 'GREEN')):
            L = K.BRICK_TYPES[carried].length
            slots = c.slots(1)
            extra, s = [], 0.05
            for k in range(filled):
                sl = slots[k]
                extra.append(body_line(sl.colour, 'placed%d' % k, tuple(sl.center), sl.heading,
                                       (K.BRICK_TYPES[sl.colour].length, 0.2, 0.2)))
                s = sl.along + 0.5 * sl.length + 0.05
            gt = c.start + (s + 0.5 * L) * c.direction
            z = c.floor_z + 1.5
            for k, d in enumerate((-0.9, -0.75, -0.6, -0.45, -0.3, -0.15, 0.0)):
                xy = gt + d * c.direction
                brick = body_line(carried, 'carried', (xy[0], xy[1], z - 0.526 + 0.1), c.heading, (L, 0.2, 0.2))
                out.append(('place%d_%d%s_%d' % (c.index, filled, carried[0], k), 'place', 0, 1, TYPE[carried], 2 * rep,
                            extra + [brick], uav(xy[0], xy[1], z, c.heading), (gt, c.heading)))
    return out


def _rect_distance(xy, center, heading, length, width):
    """Horizontal distance [m] from xy to an oriented rectangle (0 inside)."""
    d = np.asarray(xy[:2], dtype=float) - np.asarray(center[:2], dtype=float)
    u = np.array([math.cos(heading), math.sin(heading)])
    a, b = abs(float(d @ u)), abs(float(d @ np.array([-u[1], u[0]])))
    return math.hypot(max(0.0, a - 0.5 * length), max(0.0, b - 0.5 * width))


class ArenaObjects:
    """What a scanning false positive lies next to: every brick of the arena described by where
    it stands (UGV pillar lane and level, UAV stack), the wall blocks, UGV walls and the take-off
    rectangle (diagnosis only, --list-fp)."""

    def __init__(self, arena):
        self.bricks = []
        columns = {}
        for b in arena.bricks():
            columns.setdefault((round(b.center[0], 2), round(b.center[1], 2)), []).append(b)
        for col in columns.values():
            col.sort(key=lambda b: b.center[2])
            for i, b in enumerate(col):
                if b.id.startswith('ugv'):
                    where = 'UGV pillar %s (%d of %d)' % ('top' if i == len(col) - 1 else 'lower brick', i + 1, len(col))
                else:
                    where = 'UAV stack brick'
                self.bricks.append((b, where))
        self.boxes = [(bx.name, bx.kind, bx.center, bx.heading, bx.size) for bx in arena.static_boxes()
                      if bx.kind in ('uav_wall_block', 'ugv_wall')]
        self.takeoff = arena.takeoff_area

    def nearest(self, p, cam):
        """(category, text) of the object nearest to detection position p (x, y, z) seen from
        cam (x, y, z): the brick whose top centre lies nearest to the camera ray through the
        detection's top (a plate put on the wrong layer slides along that ray)."""
        cam = np.asarray(cam, dtype=float)
        ray = np.array([p[0], p[1], p[2] + 0.5 * K.BRICK_HEIGHT]) - cam
        ray /= np.linalg.norm(ray)

        def off_ray(b):
            q = np.array([b.center[0], b.center[1], b.center[2] + 0.5 * K.BRICK_HEIGHT]) - cam
            return float(np.linalg.norm(q - (q @ ray) * ray))
        b, where = min(self.bricks, key=lambda bw: off_ray(bw[0]))
        dxy = math.hypot(b.center[0] - p[0], b.center[1] - p[1])
        text = 'brick on its ray %s %s %s at (%.2f, %.2f, %.2f) (%.2f m off the ray): %.2f m horizontally, dz %+.2f m' % (
            b.id, b.colour, where, b.center[0], b.center[1], b.center[2], off_ray(b), dxy, p[2] - b.center[2])
        cat = where.split(' (')[0] if dxy < 1.0 else None
        t = self.takeoff
        dt = _rect_distance(p, t.center, t.heading, t.size[0], t.size[1])
        text += '; take-off rectangle %s' % ('inside' if dt == 0 else '%.2f m' % dt)
        if cat is None and dt < 0.5:
            cat = 'take-off rectangle'
        name, kind, c, h, size = min(self.boxes, key=lambda x: _rect_distance(p, x[2], x[3], x[4][0], x[4][1]))
        dw = _rect_distance(p, c, h, size[0], size[1])
        text += '; %s %.2f m' % (name, dw)
        if cat is None and dw < 0.5:
            cat = 'UAV wall' if kind == 'uav_wall_block' else 'UGV wall'
        return cat or 'nothing within 1 m', text


def parse(text):
    frames, dets, gts, places = [], {}, {}, {}
    for ln in text.splitlines():
        f = ln.split()
        if not f:
            continue
        if f[0] == 'frame':
            frames.append((f[1], int(f[2]), float(f[3]), float(f[4])))
        elif f[0] == 'det':
            dets.setdefault((f[1], int(f[2])), []).append((int(f[3]),) + tuple(map(float, f[4:10])) + (int(f[10]),))
        elif f[0] == 'gt':
            gts.setdefault(f[1], []).append((f[2], int(f[3])) + tuple(map(float, f[4:8])) + (int(f[8]),))
        elif f[0] == 'place':
            places[(f[1], int(f[2]))] = tuple(map(float, f[3:]))
    return frames, dets, gts, places


def hdiff(a, b):
    d = (a - b) % math.pi
    return min(d, math.pi - d)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--quick', action='store_true', help='fewer frames (not for the recorded figures)')
    ap.add_argument('--only', default='', help='views whose label starts with this (not recorded)')
    ap.add_argument('--list-fp', action='store_true', help='print scanning false positives and misses')
    ap.add_argument('--grasp-alts', default='2.0,0.8',
                    help='body altitudes [m] of the grasp views, comma separated (other than 2.0,0.8: not recorded)')
    ap.add_argument('--grasp-offset', type=float, default=0.15,
                    help='[m] horizontal offset of the body from the brick in the grasp views (other than 0.15: not recorded)')
    ap.add_argument('--arena-seed', type=int, default=None, help='a generated arena instead of the default (not recorded)')
    args = ap.parse_args()
    if not os.path.exists(EXE):
        print('vision_bench not built: run make build', file=sys.stderr)
        return 1
    if args.arena_seed is None:
        arena = load_arena(os.path.join(CONFIG, 'arenas', 'default.yaml'))
    else:
        arena = parse_arena(generate_arena(args.arena_seed))[0]
    static = static_lines(arena)
    alts = [float(a) for a in args.grasp_alts.split(',')]
    vs = [v for v in views(arena, args.quick, alts, args.grasp_offset) if v[0].startswith(args.only)]
    out_text = []
    for label, mode, colour, layer, carried, rep, extra, uav_line, gt in vs:
        # PLACE: the mapped channel direction, as the mission sends it (SetDetectorMode.heading)
        hint = ' %r' % gt[1] if mode == 'place' else ''
        with tempfile.NamedTemporaryFile('w', suffix='.scene', delete=False) as f:
            f.write('\n'.join(static + extra + [uav_line, 'view %s uav1 %s %d %d %d %d%s' % (
                label, mode, colour, layer, carried, rep, hint)]) + '\n')
            path = f.name
        res = subprocess.run(['taskset', '-c', '0', EXE, path], capture_output=True, text=True)
        os.unlink(path)
        if os.environ.get('BENCH_STDERR'):   # the detectors' own diagnosis output (e.g. WB_LAYER_DEBUG)
            sys.stderr.write(''.join('%s %s\n' % (label, ln) for ln in res.stderr.splitlines()))
        if res.returncode != 0:
            print(res.stdout[-2000:] + res.stderr, file=sys.stderr)
            return 1
        out_text.append(res.stdout)
    frames, dets, gts, places = parse('\n'.join(out_text))
    info = {v[0]: v for v in vs}
    objects = ArenaObjects(arena) if args.list_fp else None
    fp_by_object = {}

    # ---- latency ----
    def med(prefixes, col):
        xs = [fr[2] + fr[3] if col == 'both' else fr[2] for fr in frames if fr[0].startswith(prefixes)]
        return (statistics.median(xs) if xs else float('nan')), len(xs)
    scan_ms, n_scan = med(('scan', 'wall'), 'both')
    brick_ms, n_brick = med(('grasp',), 'both')
    place_ms, n_place = med(('place',), 'depth')

    # ---- accuracy ----
    rows = []
    # scanning: recall of bricks whose plates are fully in view, false positives per frame
    tp = fn = fp = nfr = 0
    perr = []
    for (label, r), _ in [((fr[0], fr[1]), None) for fr in frames if fr[0].startswith('scan')]:
        nfr += 1
        ds = [d for d in dets.get((label, r), []) if d[0] != 10]
        # Bricks with visible plates first: the hidden bricks of a pillar lie under the visible top
        # one and must not take its detection.  Distances in 3-D (a pillar's bricks differ in z).
        gt = sorted((g for g in gts.get(label, []) if g[1] in (1, 2, 3, 4)), key=lambda g: -g[6])
        used = set()
        ux, uy = map(float, info[label][7].split()[3:5])
        for g in gt:
            best, bd = None, MATCH
            for i, d in enumerate(ds):
                e = math.sqrt((d[1] - g[2]) ** 2 + (d[2] - g[3]) ** 2 + (d[3] - g[4]) ** 2)
                if d[0] == g[1] and e < bd and i not in used:
                    best, bd = i, e
            if g[6] and math.hypot(g[2] - ux, g[3] - uy) <= SWATH:
                if best is None:
                    fn += 1
                    if args.list_fp:
                        print('miss %s %d: type %d at (%.2f, %.2f, %.2f)' % (label, r, g[1], g[2], g[3], g[4]))
                else:
                    tp += 1
                    perr.append(bd)
            if best is not None:
                used.add(best)
        for i, d in enumerate(ds):
            if i not in used:
                near = any(math.sqrt((d[1] - g[2]) ** 2 + (d[2] - g[3]) ** 2 + (d[3] - g[4]) ** 2) < MATCH for g in gt)
                fp += 0 if near else 1
                if args.list_fp and not near:
                    cat, text = objects.nearest(d[1:4], (ux, uy, 4.5))
                    fp_by_object[cat] = fp_by_object.get(cat, 0) + 1
                    print('fp %s %d: type %d at (%.2f, %.2f, %.2f) source %d weight %.2f, %.2f m from the nadir; %s' % (
                        label, r, d[0], d[1], d[2], d[3], d[7], d[6], math.hypot(d[1] - ux, d[2] - uy), text))
    if args.list_fp:
        print('false positives by nearest object: %s' % (', '.join(
            '%s %d' % kv for kv in sorted(fp_by_object.items(), key=lambda kv: -kv[1])) or 'none'))
    recall = tp / max(1, tp + fn)
    rows.append(('scan 4.5 m: recall (plate fully in view)', '%.1f %% (%d/%d)' % (100 * recall, tp, tp + fn), '>= 90 %'))
    rows.append(('scan 4.5 m: false positives / frame', '%.1f %% (%d in %d frames)' % (100 * fp / max(1, nfr), fp, nfr), '<= 2 %'))
    rows.append(('scan 4.5 m: median position error', '%.3f m' % (statistics.median(perr) if perr else float('nan')), '<= 0.10 m'))
    # grasp approach
    for alt in ['%.1f' % a for a in alts]:
        pe, he, found, total = [], [], 0, 0
        body_err = []      # detection - truth in the body frame (x forward, y left) [m]
        for fr in frames:
            if not fr[0].startswith('grasp%s_' % alt):
                continue
            total += 1
            colour = info[fr[0]][2]
            ux, uy = map(float, info[fr[0]][7].split()[3:5])
            g = min((g for g in gts[fr[0]] if g[1] == colour), key=lambda g: math.hypot(g[2] - ux, g[3] - uy))
            ds = [d for d in dets.get((fr[0], fr[1]), []) if d[0] == colour]
            if not ds:
                continue
            d = min(ds, key=lambda d: math.hypot(d[1] - g[2], d[2] - g[3]))
            found += 1
            pe.append(math.hypot(d[1] - g[2], d[2] - g[3]))
            he.append(hdiff(d[4], g[5]))
            qz, qw = map(float, info[fr[0]][7].split()[8:10])
            yaw = 2.0 * math.atan2(qz, qw)
            ex, ey = d[1] - g[2], d[2] - g[3]
            body_err.append((math.cos(yaw) * ex + math.sin(yaw) * ey, -math.sin(yaw) * ex + math.cos(yaw) * ey))
        rows.append(('grasp %s m: detected' % alt, '%d/%d frames' % (found, total), ''))
        rows.append(('grasp %s m: median position error' % alt, '%.3f m' % (statistics.median(pe) if pe else float('nan')), '<= 0.03 m'))
        if body_err:
            bx, by = zip(*body_err)
            rows.append(('grasp %s m: median error body x / y' % alt, '%+.3f / %+.3f m' % (
                statistics.median(bx), statistics.median(by)), ''))
        rows.append(('grasp %s m: median heading error' % alt, '%.3f rad' % (statistics.median(he) if he else float('nan')), '<= 0.05 rad'))
    # walls at 4.5 m: every fully visible block found
    wfound = wtotal = 0
    ce, hw = [], []
    for fr in frames:
        if not fr[0].startswith('wall'):
            continue
        for g in gts[fr[0]]:
            if g[1] != 10 or not g[6]:
                continue
            wtotal += 1
            ds = [d for d in dets.get((fr[0], fr[1]), []) if d[0] == 10 and hdiff(d[4], g[5]) < 0.3 and
                  math.hypot(d[1] - g[2], d[2] - g[3]) < 1.0]
            if ds:
                wfound += 1
                d = min(ds, key=lambda d: math.hypot(d[1] - g[2], d[2] - g[3]))
                ce.append(math.hypot(d[1] - g[2], d[2] - g[3]))
                hw.append(hdiff(d[4], g[5]))
            if args.list_fp and (not ds or ce[-1] > 0.3):
                print('wall %s %d: %s at (%.2f, %.2f) %.2f rad: %s' % (fr[0], fr[1], g[0], g[2], g[3], g[5], ' '.join(
                    '(%.2f, %.2f) %.2f rad %.2f m' % (d[1], d[2], d[4], d[5]) for d in dets.get((fr[0], fr[1]), [])
                    if d[0] == 10)))
    rows.append(('walls 4.5 m: fully visible channels found', '%d/%d' % (wfound, wtotal), 'all'))
    rows.append(('walls 4.5 m: max centre error', '%.3f m' % (max(ce) if ce else float('nan')), '<= 0.3 m'))
    rows.append(('walls 4.5 m: max heading error', '%.3f rad' % (max(hw) if hw else float('nan')), '<= 0.05 rad'))
    # place spot along the channel: the mission uses only complete spots (their left neighbour in
    # view); a complete spot more than half a RED brick off would put the brick on a wrong slot
    pe, le, nspot, ncomp, ntot, wrong = [], [], 0, 0, 0, 0
    split = {'_0R_': [], '_2R_': [], '_3R_': [], '_3G_': []}
    for (label, r), p in places.items():
        ntot += 1
        gt, heading = info[label][8]
        if p[1] < 0.5:
            continue
        nspot += 1
        if p[9] < 0.5:
            continue
        ncomp += 1
        u = np.array([math.cos(heading), math.sin(heading)])
        pe.append(abs(float(np.dot(np.array([p[3], p[4]]) - gt, u))))
        le.append(float(np.dot(np.array([p[3], p[4]]) - gt, np.array([-u[1], u[0]]))))
        wrong += pe[-1] > 0.15
        if (pe[-1] > 0.15 or label == os.environ.get('BENCH_LABEL')) and os.environ.get('BENCH_WRONG'):
            print('wrong slot: %s frame %d, %+.3f m along, spot %s' % (label, r, float(np.dot(np.array([p[3], p[4]]) - gt, u)), p), file=sys.stderr)
        for key, e in split.items():
            if key in label:
                e.append(pe[-1])
        if args.list_fp and pe[-1] > 0.05:
            print('place %s %d: spot (%.2f, %.2f) heading %.2f, truth (%.2f, %.2f) %.2f: %.3f m along' % (
                label, r, p[3], p[4], p[8], gt[0], gt[1], heading, pe[-1]))
    if args.list_fp:     # per view: frames, spots, complete, median error of the complete ones
        for label in sorted({lb for lb, _ in places}):
            ps = [p for (lb, _), p in places.items() if lb == label]
            gt, heading = info[label][8]
            u = np.array([math.cos(heading), math.sin(heading)])
            ce = sorted(abs(float(np.dot(np.array([p[3], p[4]]) - gt, u))) for p in ps if p[1] > 0.5 and p[9] > 0.5)
            print('place view %-12s %2d frames, %2d spots, %2d complete, median error %s' % (
                label, len(ps), sum(p[1] > 0.5 for p in ps), len(ce), '%.3f m' % ce[len(ce) // 2] if ce else '-'))
    rows.append(('place: spot found / complete', '%d / %d of %d frames' % (nspot, ncomp, ntot), ''))
    rows.append(('place: median complete spot error along', '%.3f m' % (statistics.median(pe) if pe else float('nan')), '<= 0.05 m'))
    for name, key in (('empty channel', '_0R_'), ('2 bricks in layer 1', '_2R_'),
                      ('3 bricks in layer 1', '_3R_'), ('3 bricks, GREEN carried', '_3G_')):
        e = split[key]
        rows.append(('place: median complete spot error, %s' % name, '%.3f m (%d frames)' % (
            statistics.median(e) if e else float('nan'), len(e)), '<= 0.05 m'))
    rows.append(('place: complete spots > 0.15 m off (wrong slot)', '%d' % wrong, '0'))
    rows.append(('place: complete spot lateral error (left +), median / max |.|', '%s m' % (
        '%+.3f / %.3f' % (statistics.median(le), max(map(abs, le))) if le else 'nan'), '|median| <= 0.02 m'))
    # heading: along the mapped channel direction (the request's), never reversed
    he = [abs(math.remainder(p[8] - info[label][8][1], 2 * math.pi)) for (label, r), p in places.items() if p[0] > 0.5]
    rows.append(('place: max heading error (from the start end)', '%.3f rad (%d frames)' % (max(he) if he else float('nan'), len(he)), 'never reversed'))
    print('\n%-48s %-28s %s' % ('accuracy (rendered, ground truth)', 'measured', 'target'))
    for r in rows:
        print('%-48s %-28s %s' % r)
    print()
    custom = args.grasp_alts != '2.0,0.8' or args.grasp_offset != 0.15
    if args.only or args.arena_seed is not None or custom:
        print('latency (not recorded: --only / --arena-seed / --grasp-*): scan %.3f ms (%d), brick %.3f ms (%d), place %.3f ms (%d)' % (
            scan_ms, n_scan, brick_ms, n_brick, place_ms, n_place))
        return 0
    record('detect_scan_ms', scan_ms, 'ms/frame (depth walls + colour all bricks, median of %d)' % n_scan,
           'target <= 3 ms; paper 15 ms on i7-8559U')
    record('detect_brick_ms', brick_ms, 'ms/frame (one colour + depth bricks + fusion, median of %d)' % n_brick,
           'target <= 1.5 ms; paper 5 ms')
    record('detect_place_ms', place_ms, 'ms/frame (place detection, median of %d)' % n_place,
           'target <= 2 ms; paper 10 ms')
    return 0


if __name__ == '__main__':
    sys.exit(main())
