"""Plots of a trial like the paper's figures (matplotlib, Agg backend; ROS-free).

* ``scan_path.png`` (Fig. 21): the scanning UAV's path (the part of its trajectory whose mission
  state contains SCAN; the whole trajectory of the first UAV when no mission state says so) with
  the raw detections it made meanwhile, bricks coloured by colour, wall segments black.
* ``topological_map.png`` (Fig. 22): each mapped channel (numbered) over the true W, the mapped
  UAV stack and brick lines over the true stack.
* ``trajectories.png`` (Fig. 25): every UAV's ground-truth path, thicker while carrying a brick
  (BRICK_ATTACHED to BRICK_RELEASED / BRICK_DROPPED), grasp points (o) and release points (x).

All in the world frame, metres, equal axes.
"""
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from wall_building.arena.geometry import rect_corners  # noqa: E402

TYPE_COLOUR = {1: 'tab:red', 2: 'tab:green', 3: 'tab:blue', 4: 'tab:orange', 10: 'black'}
UAV_COLOUR = ('tab:purple', 'tab:cyan', 'tab:brown', 'tab:olive')


def _closed(poly):
    p = np.asarray(poly, float)
    return np.vstack([p, p[:1]])


def draw_arena(ax, arena, truth_style=None):
    """Border, take-off area, the W, the stacks and the UGV wall, thin grey."""
    st = dict(color='0.6', lw=1.0)
    st.update(truth_style or {})
    b = _closed(arena.border)
    ax.plot(b[:, 0], b[:, 1], color='0.3', lw=1.0)
    for rect in [arena.takeoff_area, arena.uav_stack, arena.ugv_stack] + list(arena.ugv_walls):
        c = _closed(rect.corners())
        ax.plot(c[:, 0], c[:, 1], **st)
    for ch in arena.channels:
        ax.plot([ch.start[0], ch.end[0]], [ch.start[1], ch.end[1]], color='0.5', lw=4.0,
                solid_capstyle='butt', alpha=0.6)
    ax.set_aspect('equal')
    ax.set_xlabel('x [m] (east)')
    ax.set_ylabel('y [m] (north)')


def _segments_where(times, mask_fn):
    """Index ranges [(i0, i1)] of consecutive samples where mask_fn(t) is true."""
    out, start = [], None
    for i, t in enumerate(times):
        on = mask_fn(t)
        if on and start is None:
            start = i
        elif not on and start is not None:
            out.append((start, i))
            start = None
    if start is not None:
        out.append((start, len(times)))
    return out


def _state_at(rows, t):
    s = ''
    for tt, v in rows:
        if tt > t:
            break
        s = v
    return s


def scan_path(rec):
    """(uav, (N, 4) [t, x, y, z] of the scanning part) of the record."""
    for u in rec.uavs:
        rows = rec.mission_states.get(u, [])
        if any('SCAN' in str(s).upper() for _, s in rows):
            tr = np.asarray(rec.trajectories.get(u) or np.zeros((0, 4)), float).reshape(-1, 4)
            keep = [i for i, t in enumerate(tr[:, 0]) if 'SCAN' in _state_at(rows, t).upper()]
            return u, tr[keep]
    u = rec.uavs[0]
    return u, np.asarray(rec.trajectories.get(u) or np.zeros((0, 4)), float).reshape(-1, 4)


def plot_scan(rec, arena, path):
    fig, ax = plt.subplots(figsize=(8, 9))
    draw_arena(ax, arena)
    u, tr = scan_path(rec)
    if len(tr):
        ax.plot(tr[:, 1], tr[:, 2], color='tab:purple', lw=1.2, label='%s scan path' % u)
    n = 0
    d = np.asarray(rec.detections.get(u) or np.zeros((0, 5)), float).reshape(-1, 5)
    if len(tr):                            # the scanning UAV's detections made during the scan
        d = d[(d[:, 0] >= tr[0, 0]) & (d[:, 0] <= tr[-1, 0])]
    for typ, colour in TYPE_COLOUR.items():
        sel = d[d[:, 1] == typ]
        if len(sel):
            ax.scatter(sel[:, 2], sel[:, 3], s=3, color=colour, alpha=0.5)
            n += len(sel)
    ax.set_title('Scan path and detections (%d shown)' % n)
    ax.legend(loc='upper right', fontsize=8)
    fig.savefig(path, dpi=110, bbox_inches='tight')
    plt.close(fig)
    return path


def plot_map(rec, arena, path):
    fig, ax = plt.subplots(figsize=(8, 9))
    draw_arena(ax, arena)
    if not rec.maps:
        ax.set_title('Topological map: no map was produced in this trial')
    for k, (u, m) in enumerate(sorted(rec.maps.items())):
        col = UAV_COLOUR[k % len(UAV_COLOUR)]
        lengths = m.get('channel_lengths') or [4.0] * len(m['uav_wall'])
        for i, ch in enumerate(m['uav_wall']):
            c, h, ln = np.asarray(ch['center'], float), float(ch['heading']), float(lengths[i])
            d = 0.5 * ln * np.array([np.cos(h), np.sin(h)])
            ax.plot([c[0] - d[0], c[0] + d[0]], [c[1] - d[1], c[1] + d[1]], color=col, lw=1.5)
            ax.annotate(str(i), c, color=col, fontsize=9, ha='center', va='bottom')
        st = m['uav_stack']
        size = m.get('uav_stack_size') or [8.0, 4.0]
        cor = _closed(rect_corners(st['center'], float(st['heading']), size[0], size[1]))
        ax.plot(cor[:, 0], cor[:, 1], color=col, lw=1.2, ls='--', label='%s map' % u)
        for colour, ln in (m.get('brick_lines') or {}).items():
            c, h, L = np.asarray(ln['center'], float), float(ln['heading']), float(ln['length'])
            d = 0.5 * L * np.array([np.cos(h), np.sin(h)])
            ax.plot([c[0] - d[0], c[0] + d[0]], [c[1] - d[1], c[1] + d[1]], lw=2.5,
                    color={'RED': 'tab:red', 'GREEN': 'tab:green', 'BLUE': 'tab:blue',
                           'ORANGE': 'tab:orange'}.get(colour, 'k'))
        ax.set_title('Topological map (colour) against the truth (grey)')
        ax.legend(loc='upper right', fontsize=8)
    fig.savefig(path, dpi=110, bbox_inches='tight')
    plt.close(fig)
    return path


def carrying_intervals(rec, uav):
    """[(t_attach, t_release or None)] of a UAV from its brick events."""
    out, since = [], None
    for e in sorted((e for e in rec.events if e['uav'] == uav), key=lambda e: e['t']):
        if e['kind'] == 'BRICK_ATTACHED' and since is None:
            since = e['t']
        elif e['kind'] in ('BRICK_RELEASED', 'BRICK_DROPPED') and since is not None:
            out.append((since, e['t']))
            since = None
    if since is not None:
        out.append((since, None))
    return out


def position_at(tr, t):
    """Linear interpolation of a trajectory (N, 4) at time t; None when empty."""
    if not len(tr):
        return None
    return np.array([np.interp(t, tr[:, 0], tr[:, k]) for k in (1, 2, 3)])


def plot_trajectories(rec, arena, path):
    fig, ax = plt.subplots(figsize=(8, 9))
    draw_arena(ax, arena)
    for k, u in enumerate(rec.uavs):
        col = UAV_COLOUR[k % len(UAV_COLOUR)]
        tr = np.asarray(rec.trajectories.get(u) or np.zeros((0, 4)), float).reshape(-1, 4)
        if not len(tr):
            continue
        ax.plot(tr[:, 1], tr[:, 2], color=col, lw=0.8, label=u)
        for t0, t1 in carrying_intervals(rec, u):
            hi = tr[:, 0][-1] if t1 is None else t1
            sel = (tr[:, 0] >= t0) & (tr[:, 0] <= hi)
            ax.plot(tr[sel, 1], tr[sel, 2], color=col, lw=3.0)
        for kind, marker in (('BRICK_ATTACHED', 'o'), ('BRICK_RELEASED', 'x')):
            pts = [position_at(tr, e['t']) for e in rec.events_of(kind) if e['uav'] == u]
            pts = np.array([p for p in pts if p is not None]).reshape(-1, 3)
            if len(pts):
                ax.scatter(pts[:, 0], pts[:, 1], marker=marker, s=40, color=col, zorder=5)
    ax.set_title('Trajectories: thick = carrying a brick, o = grasp, x = release')
    ax.legend(loc='upper right', fontsize=8)
    fig.savefig(path, dpi=110, bbox_inches='tight')
    plt.close(fig)
    return path


def write_plots(rec, arena, folder):
    """Write the three figures into folder; returns {name: path}."""
    os.makedirs(folder, exist_ok=True)
    return {'scan_path': plot_scan(rec, arena, os.path.join(folder, 'scan_path.png')),
            'topological_map': plot_map(rec, arena, os.path.join(folder, 'topological_map.png')),
            'trajectories': plot_trajectories(rec, arena, os.path.join(folder, 'trajectories.png'))}
