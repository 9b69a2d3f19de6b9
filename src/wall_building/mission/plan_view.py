"""What a user sees of one UAV's mission in rviz and on /diagnostics (ROS-free).

``plan_markers`` turns the UAV's plan and its execution state into plain marker specs (the ROS
adapter ``ros/mission_viz.py`` makes a visualization_msgs/MarkerArray of them):

* ns ``plan_bricks``: one box per planned brick at its place (brick size, along the channel),
  in its colour; pending bricks translucent, the current one opaque, placed ones opaque with a
  white label, abandoned ones grey;
* ns ``plan_grasp``: the grasp candidates of the current brick's colour (small discs; used or
  banned ones grey);
* ns ``plan_target``: the current target (grasp or place point) as a sphere;
* ns ``plan_path``: the predicted path of the last reference (the scan path in S5) as a line;
* ns ``plan_label``: the UAV name, its state and counters above the channel's start.

``mission_diagnostic`` is the mission's diagnostic status: level OK / WARN / ERROR with a short
message and key-value pairs (state, item, counters, plan progress, peers alive).

Units: metres, radians; frame: world.
"""
import math

from ..arena import constants as K
from ..planning.plan_state import ABANDONED, PENDING, PLACED

OK, WARN, ERROR = 0, 1, 2
RGB = {'RED': (0.85, 0.1, 0.1), 'GREEN': (0.1, 0.7, 0.2), 'BLUE': (0.1, 0.3, 0.9),
       'ORANGE': (1.0, 0.5, 0.0)}
GREY = (0.5, 0.5, 0.5)
ALPHA = {PENDING: 0.25, PLACED: 1.0, ABANDONED: 0.6}
CANDIDATE_SIZE = (0.15, 0.15, 0.02)   # [m] a flat disc on the stack line
TARGET_SIZE = (0.25, 0.25, 0.25)      # [m]


def _finite(p):
    return p is not None and all(isinstance(v, (int, float)) and math.isfinite(v) for v in p)


def plan_markers(name, plan, state, target=None, status=None, predicted=None):
    """Marker specs: [{'ns', 'id', 'shape' ('cube' | 'cylinder' | 'sphere' | 'text' | 'line'),
    'center' (x, y, z), 'heading', 'size' (x, y, z), 'rgba', 'text'}]; a 'line' also has
    'points' [(x, y, z)] (its center is the origin).

    :param plan: planning.task_split.UavPlan or None (no plan yet: only the label)
    :param state: planning.plan_state.PlanState or None
    :param target: (x, y, z) [m] or None / NaN
    :param status: mission.base.MissionStatus (path, item, counters) or None
    :param predicted: (dt, [(position (3,), heading)]) of the last reference or None
    """
    out = []
    current = state.current if state is not None else None
    if plan is not None:
        for i, it in enumerate(plan.items):
            st = state.status.get(it.id, PENDING) if state is not None else PENDING
            rgb = GREY if st == ABANDONED else RGB.get(it.colour, GREY)
            alpha = 0.9 if it.id == current and st == PENDING else ALPHA.get(st, 0.25)
            out.append({'ns': 'plan_bricks', 'id': i, 'shape': 'cube',
                        'center': tuple(float(v) for v in it.place), 'heading': float(it.place_heading),
                        'size': (float(it.length), K.BRICK_WIDTH, K.BRICK_HEIGHT),
                        'rgba': rgb + (alpha,), 'text': '%s %s' % (it.id, st)})
        colour = None
        if current is not None:
            colour = plan.item(current).colour
        elif state is not None and state.pending():
            colour = state.pending()[0].colour
        if colour is not None:
            used = state.used.get(colour, set()) if state is not None else set()
            banned = {j for (c, j) in (state.bans if state is not None else {}) if c == colour}
            for j, (x, y) in enumerate(plan.candidates.get(colour, [])):
                rgb = GREY if (j in used or j in banned) else RGB.get(colour, GREY)
                out.append({'ns': 'plan_grasp', 'id': j, 'shape': 'cylinder',
                            'center': (float(x), float(y), 0.01),
                            'heading': float(plan.grasp_heading.get(colour, 0.0)),
                            'size': CANDIDATE_SIZE, 'rgba': rgb + (0.8,), 'text': colour})
    if _finite(target):
        out.append({'ns': 'plan_target', 'id': 0, 'shape': 'sphere',
                    'center': tuple(float(v) for v in target), 'heading': 0.0,
                    'size': TARGET_SIZE, 'rgba': (1.0, 1.0, 0.0, 0.7), 'text': 'target'})
    pts = [tuple(float(v) for v in p) for p, _h in (predicted[1] if predicted else [])
           if _finite(tuple(p))]
    if len(pts) >= 2:
        out.append({'ns': 'plan_path', 'id': 0, 'shape': 'line', 'center': (0.0, 0.0, 0.0),
                    'heading': 0.0, 'size': (0.05, 0.0, 0.0), 'rgba': (1.0, 1.0, 1.0, 0.8),
                    'text': 'predicted path', 'points': pts})
    label = name
    if status is not None:
        label += '\n%s' % (status.path or '-')
        c = status.counters
        label += '\nplaced %d grasped %d/%d dropped %d bounced %d' % (
            c.get('placed', 0), c.get('grasped', 0), c.get('grasps_tried', 0), c.get('dropped', 0),
            c.get('bounced', 0))
    anchor = (0.0, 0.0, 3.0)
    if plan is not None and plan.items:
        x, y, _ = plan.items[0].place
        anchor = (float(x), float(y), 3.0 + 0.5 * plan.index)
    out.append({'ns': 'plan_label', 'id': 0, 'shape': 'text', 'center': anchor, 'heading': 0.0,
                'size': (0.0, 0.0, 0.3), 'rgba': (1.0, 1.0, 1.0, 1.0), 'text': label})
    return out


def mission_diagnostic(name, status, state=None, peers=None, hard_failure=None):
    """(level, message, [(key, value)]) of the mission of ``name``.

    ERROR: a hard failure (the UAV lands where it is) or the emergency landing state; WARN: a
    peer of the team is gone, or the mission landed with planned bricks left; OK otherwise.

    :param status: the mission status (path, item, counters, message)
    :param state: PlanState or None
    :param peers: {name: port.Peer-like with .alive, .landed} or None
    :param hard_failure: reason string or None
    """
    path = status.path or ''
    values = [('state', path or '-'), ('item', status.item or '-'),
              ('message', status.message or '')]
    values += [(k, str(int(v))) for k, v in sorted(status.counters.items())]
    if state is not None:
        prog = state.progress()
        values += [('placed (plan)', str(len(prog['placed']))),
                   ('abandoned (plan)', str(len(prog['abandoned']))),
                   ('remaining (plan)', str(prog['remaining']))]
    gone = []
    for p in sorted(peers or {}):
        peer = peers[p]
        alive = bool(getattr(peer, 'alive', False))
        landed = bool(getattr(peer, 'landed', False))
        values.append(('peer %s' % p, 'landed' if landed else ('alive' if alive else 'gone')))
        if not alive and not landed:
            gone.append(p)
    if hard_failure or path.split('/')[0] in ('ELAND', 'elanded'):
        return ERROR, 'hard failure: %s' % (hard_failure or path), values
    if gone:
        return WARN, 'peer(s) gone: %s (state %s)' % (', '.join(gone), path or '-'), values
    if path == 'landed' and state is not None and state.pending():
        return WARN, 'landed with %d planned bricks left' % len(state.pending()), values
    return OK, path or 'starting', values
