"""Synthetic scanning flights for the mapping tests (no ROS, no simulator): detections generated
from a ground-truth arena along a zig-zag path at the scanning altitude (paper Sec. 5.1, 8.1), with
the effects the paper met: noise, wrong brick orientations (Fig. 11), blue read as green (Sec.
8.1), false positives at the take-off area and under the waiting UAV (Fig. 21), GPS drift (Sec.
5.4, 8.5), the projected 'shadow' of the 1.7 m wall (Sec. 8.1), bricks left on the wall by an
earlier restart (Sec. 8.5), a channel never detected, the low UGV wall (dropped by height).

Frame world [m], headings [rad], time [s].
"""
from dataclasses import dataclass, replace
import math

import numpy as np

from wall_building.arena import generate_arena, load_arena
from wall_building.arena.geometry import line_angle_diff, wrap_angle
from wall_building.mapping import (TYPE_OF_COLOUR, WALL, Detection, DetectionMap, build_arena_map,
                                   load_mapping_params)
from wall_building.mapping.detection_map import DEPTH


@dataclass(frozen=True)
class ScanConfig:
    altitude: float = 4.5            # [m] scanning altitude (Sec. 5.1)
    speed: float = 3.0               # [m/s] (Sec. 5.1)
    lane_spacing: float = 4.0        # [m]
    rate: float = 10.0               # [Hz] detector output rate
    brick_half_fov: tuple = (1.5, 2.5)   # [m] (along-track, across-track) robust 5 x 3 m (Sec. 8.1)
    wall_half_fov: tuple = (1.5, 2.8)    # [m] depth camera footprint at the wall top
    p_brick: float = 0.8             # detection probability per frame
    brick_sigma: float = 0.08        # [m]
    brick_heading_sigma: float = 0.08   # [rad]
    p_turned: float = 0.05           # brick heading off by 90 deg (Fig. 11)
    p_blue_as_green: float = 0.0
    p_colour_swap: float = 0.01
    p_wall: float = 0.8
    wall_sigma: float = 0.12         # [m]
    wall_heading_sigma: float = 0.03  # [rad]
    wall_length_sigma: float = 0.15  # [m]
    wall_z_sigma: float = 0.15       # [m]
    min_wall_piece: float = 0.8      # [m] shorter visible pieces are not detected
    shadow_gain: float = 0.0         # [-] wall detections move away from the UAV by gain x offset
    drift: float = 0.0               # [m] amplitude of the GPS drift
    drift_period: float = 300.0      # [s]
    takeoff_fp_rate: float = 0.0     # [1/frame] false bricks while the take-off area is in view
    waiting_uav_fp: float = 0.0      # [-] probability of a false brick under the waiting UAV2
    wall_bricks: int = 0             # bricks left on channels 0-2 by an earlier restart
    wall_bricks_depth: bool = False  # their detections carry the true height (depth) or 0.1 m
    missing_channel: int = -1        # a channel never detected (-1: none)
    ugv_stack: bool = True
    ugv_spread: float = 0.0          # [m] sigma of a UGV pillar top's displacement, one per pillar and
                                     # lane (the simulated detector's UGV hypotheses lie up to 2.4 m
                                     # from the pillars, evaluate_mapping seed 1: the UGV cluster as
                                     # wide as the UAV one)
    merge_period: float = 2.0        # [s]


def truth_arena(seed):
    return load_arena(generate_arena(seed))


def scan_path(arena, cfg):
    """(times (T,), positions (T, 2), lane headings (T,)) of a zig-zag over the border's box."""
    lo, hi = arena.border.min(axis=0) + 2.0, arena.border.max(axis=0) - 2.0
    along = 1 if hi[1] - lo[1] >= hi[0] - lo[0] else 0
    across = 1 - along
    lanes = np.arange(lo[across], hi[across] + 1e-9, cfg.lane_spacing)
    step = cfg.speed / cfg.rate
    pts, hs = [], []
    for k, c in enumerate(lanes):
        s = np.arange(lo[along], hi[along], step)
        if k % 2:
            s = s[::-1]
        p = np.zeros((len(s), 2))
        p[:, along], p[:, across] = s, c
        pts.append(p)
        h = (math.pi / 2 if along else 0.0) + (math.pi if k % 2 else 0.0)
        hs.append(np.full(len(s), h))
    P = np.concatenate(pts)
    return np.arange(len(P)) / cfg.rate, P, np.concatenate(hs)


def _local(xy, p, h):
    d = np.atleast_2d(xy) - p
    return np.stack([d @ [math.cos(h), math.sin(h)], d @ [-math.sin(h), math.cos(h)]], axis=1)


def _clip_segment(a, b, p, h, half):
    """Visible part (a', b') of segment a-b inside the footprint rectangle, or None."""
    la, lb = _local(a, p, h)[0], _local(b, p, h)[0]
    t0, t1, d = 0.0, 1.0, lb - la
    for k in range(2):
        for sgn in (1.0, -1.0):
            num, den = half[k] - sgn * la[k], sgn * d[k]
            if abs(den) < 1e-12:
                if num < 0:
                    return None
            elif den > 0:
                t1 = min(t1, num / den)
            else:
                t0 = max(t0, num / den)
    if t1 <= t0:
        return None
    return a + t0 * (b - a), a + t1 * (b - a)


def stack_bricks(arena, cfg):
    """(colour, xyz, heading) of the bricks whose top is visible: the UAV stack, the tops of the
    UGV pillars, and bricks left on the wall."""
    out = [(b.colour, np.asarray(b.center, float), b.heading) for b in arena.uav_bricks()]
    if cfg.ugv_stack:
        tops = {}
        for b in arena.ugv_bricks():
            key = (round(b.center[0], 3), round(b.center[1], 3))
            if key not in tops or b.center[2] > tops[key].center[2]:
                tops[key] = b
        out += [(b.colour, np.asarray(b.center, float), b.heading) for b in tops.values()]
    slots = [s for c in arena.channels[:3] for s in c.slots(1)]
    out += [(s.colour, np.asarray(s.center, float), s.heading) for s in slots[:cfg.wall_bricks]]
    return out


def frames(arena, cfg, seed=0):
    """Yield (t, [Detection]) frame by frame along the scan."""
    rng = np.random.default_rng(seed)
    T, P, H = scan_path(arena, cfg)
    bricks = stack_bricks(arena, cfg)
    bxyz = np.array([b[1] for b in bricks])
    n_uav = len(arena.uav_bricks())
    ugv_idx = range(n_uav, n_uav + len(stack_bricks(arena, replace(cfg, wall_bricks=0))) - n_uav)
    spread, lane, last_h = {}, 0, None
    phase = rng.uniform(0, 2 * math.pi, 2)
    ugv = [(w.center - 0.5 * w.length * np.array([math.cos(w.heading), math.sin(w.heading)]),
            w.center + 0.5 * w.length * np.array([math.cos(w.heading), math.sin(w.heading)]), 0.2)
           for w in arena.ugv_walls]
    walls = [(c.start, c.end, c.floor_z) for c in arena.channels if c.index != cfg.missing_channel]
    take = arena.takeoff_area
    wait = np.array(arena.uav_start[1][:2])
    for t, p, h in zip(T, P, H):
        if last_h is not None and h != last_h:
            lane += 1
        last_h = h
        drift = cfg.drift * np.sin(2 * math.pi * t / cfg.drift_period + phase)
        out = []
        loc = _local(bxyz[:, :2], p, h)
        vis = np.nonzero((np.abs(loc[:, 0]) <= cfg.brick_half_fov[0]) &
                         (np.abs(loc[:, 1]) <= cfg.brick_half_fov[1]))[0]
        for k in vis:
            if rng.random() > cfg.p_brick:
                continue
            colour, xyz, bh = bricks[k]
            xyz = xyz.copy()
            if cfg.ugv_spread > 0 and k in ugv_idx:    # seen displaced, the same way along a lane
                if (k, lane) not in spread:
                    spread[(k, lane)] = rng.normal(0, cfg.ugv_spread, 2)
                xyz = np.array([*(xyz[:2] + spread[(k, lane)]), 0.1])
            if xyz[2] > 1.0 and not cfg.wall_bricks_depth:      # on the wall: projected to the ground
                scale = (cfg.altitude - 0.2) / (cfg.altitude - xyz[2] - 0.1)
                xyz = np.array([*(p + (xyz[:2] - p) * scale), 0.1])
            if colour == 'BLUE' and rng.random() < cfg.p_blue_as_green:
                colour = 'GREEN'
            elif rng.random() < cfg.p_colour_swap:
                colour = str(rng.choice(['RED', 'GREEN', 'BLUE']))
            bh = bh + rng.normal(0, cfg.brick_heading_sigma)
            if rng.random() < cfg.p_turned:
                bh += math.pi / 2
            pos = xyz + np.array([*rng.normal(0, cfg.brick_sigma, 2), rng.normal(0, 0.05)])
            pos[:2] += drift
            out.append(Detection(TYPE_OF_COLOUR[colour], pos, bh, 0.0, 1.0, 0, t))
        in_take = take.contains(p, -cfg.brick_half_fov[1])
        for _ in range(rng.poisson(cfg.takeoff_fp_rate) if in_take else 0):
            q = p + rng.uniform(-1, 1, 2) * cfg.brick_half_fov
            if take.contains(q):
                out.append(Detection(int(rng.integers(1, 4)), np.array([*q, 0.1]),
                                     rng.uniform(-math.pi, math.pi), stamp=t))
        if np.all(np.abs(_local(wait, p, h)[0]) <= cfg.brick_half_fov) and rng.random() < cfg.waiting_uav_fp:
            q = wait + rng.normal(0, 0.4, 2)
            out.append(Detection(int(rng.integers(1, 4)), np.array([*q, 0.3]),
                                 rng.uniform(-math.pi, math.pi), stamp=t))
        for a, b, z in walls + ugv:
            vis = _clip_segment(np.asarray(a), np.asarray(b), p, h, cfg.wall_half_fov)
            if vis is None or rng.random() > cfg.p_wall:
                continue
            length = float(np.hypot(*(vis[1] - vis[0])))
            if length < cfg.min_wall_piece:
                continue
            c = 0.5 * (vis[0] + vis[1])
            wh = math.atan2(*(vis[1] - vis[0])[::-1])
            n = np.array([-math.sin(wh), math.cos(wh)])
            c = c + cfg.shadow_gain * float((c - p) @ n) * n + rng.normal(0, cfg.wall_sigma, 2) + drift
            out.append(Detection(WALL, np.array([*c, z + rng.normal(0, cfg.wall_z_sigma)]),
                                 wh + rng.normal(0, cfg.wall_heading_sigma),
                                 max(0.3, length + rng.normal(0, cfg.wall_length_sigma)), 1.0, DEPTH, t))
        yield t, out


def run_scan(arena, cfg=ScanConfig(), params=None, seed=0):
    """DetectionMap after the scan (merged every cfg.merge_period s) and the parameters used."""
    params = params or load_mapping_params()
    dm = DetectionMap(params.detection_map, arena.border)
    next_merge = cfg.merge_period
    for t, dets in frames(arena, cfg, seed):
        dm.add(dets)
        if cfg.merge_period > 0 and t >= next_merge:
            dm.merge()
            next_merge += cfg.merge_period
    dm.merge()
    return dm, params


def map_scan(seed, cfg=ScanConfig(), **kw):
    """(truth arena, ArenaMap) of a synthetic scan of generate_arena(seed)."""
    arena = truth_arena(seed)
    dm, params = run_scan(arena, cfg, seed=seed, **kw)
    return arena, build_arena_map(dm.objects(), params, 'uav1', [arena.takeoff_polygon()])


def evaluate(amap, arena):
    """Errors of a map against the truth: channel centre [m] / heading [rad] errors per channel,
    order_ok (the truth channel nearest to mapped channel i is
    channel i, and their directed headings agree within 20 deg), stack centre error,
    stack heading error (directed), per-colour line centre errors [m] across and along the rows,
    shape_err [m]: channel and stack centre errors after removing their common offset [m]."""
    ce = [float(np.hypot(*(m.center - t.center))) for m, t in zip(amap.channels, arena.channels)]
    he = [abs(wrap_angle(m.heading - t.heading)) for m, t in zip(amap.channels, arena.channels)]
    nearest = [int(np.argmin([np.hypot(*(m.center - t.center)) for t in arena.channels]))
               for m in amap.channels]
    order_ok = nearest == [0, 1, 2, 3] and all(h < math.radians(20) for h in he)
    st = arena.uav_stack
    lateral, along = {}, {}
    u = np.array([math.cos(st.heading), math.sin(st.heading)])
    for ln in amap.lines:
        pts = np.array([b.center[:2] for b in arena.uav_bricks() if b.colour == ln.colour])
        d = ln.center - pts.mean(axis=0)
        along[ln.colour] = abs(float(d @ u))
        lateral[ln.colour] = abs(float(d @ [-u[1], u[0]]))
    mapped = np.array([m.center for m in amap.channels] + [amap.uav_stack.center])
    truth = np.array([t.center for t in arena.channels] + [st.center])
    offset = (mapped - truth).mean(axis=0)          # common shift, e.g. GPS drift
    shape = [float(np.hypot(*e)) for e in mapped - truth - offset]
    return {'order_ok': order_ok, 'centre_err': ce, 'heading_err': he, 'shape_err': shape,
            'offset': float(np.hypot(*offset)),
            'stack_err': float(np.hypot(*(amap.uav_stack.center - st.center))),
            'stack_heading_err': abs(wrap_angle(amap.uav_stack.heading - st.heading)),
            'stack_axis_err': line_angle_diff(amap.uav_stack.heading, st.heading),
            'line_lateral_err': lateral, 'line_along_err': along}


def cfg_with(**kw):
    return replace(ScanConfig(), **kw)
