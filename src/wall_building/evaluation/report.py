"""report.json of a trial from its record and the arena (ROS-free).  Keys: docs/trial.md.

Sources of every number: the simulator's events (/sim/events: BRICK_ATTACHED = grasped,
BRICK_ON_WALL = placed in a channel, BRICK_BOUNCED, BRICK_DROPPED = lost in flight, BRICK_RELEASED,
CRASH, BORDER, UAV_PROXIMITY), the last brick snapshot of /sim/world_state (the score, with
wall_building.scoring and the arena's pattern), the control_manager states (flight time, landing),
the mission's counters when it publishes them (grasp attempts; otherwise the number of times a
magnet was switched on, the simulator-side proxy of an attempt) and the UAVs' topological maps
against the arena (map_error).
"""
import math

from wall_building.arena import constants as K
from wall_building.scoring import score as score_bricks

from .map_error import map_error
from .record import COLOURS

AIRBORNE = ('TAKING_OFF', 'FLYING', 'LANDING', 'ELAND')
# mission counter names accepted per report field (the mission's status message; docs/trial.md)
COUNTER_NAMES = {'grasp_attempts': ('grasp_attempts', 'grasps_tried', 'grasps_attempted', 'attempts'),
                 'grasped': ('grasped', 'grasps', 'grasps_succeeded'),
                 'placed': ('placed', 'bricks_placed'),
                 'dropped': ('dropped', 'bricks_dropped'),
                 'bounced': ('bounced', 'bricks_bounced')}


def _colour_of(brick_id, colours):
    if brick_id in colours:
        return colours[brick_id]
    parts = str(brick_id).split('_')           # arena ids: uav_R_00, ugv_B_03
    if len(parts) >= 2 and parts[1] in K.LETTER_TO_COLOUR:
        return K.LETTER_TO_COLOUR[parts[1]]
    return 'UNKNOWN'


def _counter(counters, field):
    for name in COUNTER_NAMES[field]:
        v = counters.get(name)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
            return int(v)
    return None


def flight_time(states, t_end):
    """Sum [s] of the intervals spent in an airborne control state; an open one ends at t_end."""
    total, since = 0.0, None
    for t, s in states:
        if s in AIRBORNE and since is None:
            since = t
        elif s not in AIRBORNE and since is not None:
            total, since = total + t - since, None
    if since is not None:
        total += max(0.0, t_end - since)
    return total


def magnet_episodes(rows):
    """Number of off -> on switches of a magnet (rows: [(t, on)], changes only)."""
    return sum(1 for i, (_, on) in enumerate(rows) if on and (i == 0 or not rows[i - 1][1]))


def landed_reason(rec, uav, crash):
    states = [s for _, s in rec.control_states.get(uav, [])]
    mission = rec.mission_state(uav)
    tag = ' (mission: %s)' % mission if mission else ''
    if crash is not None:
        return 'crashed at %.1f s: %s' % (crash['t'], crash['text'])
    if not any(s in AIRBORNE for s in states):
        return 'never took off' + tag
    last = states[-1]
    if last == 'LANDED':
        return ('landed after an emergency landing' if 'ELAND' in states else 'landed') + tag
    return 'still %s at the end of the trial%s' % (last.lower(), tag)


def resting_bricks(rec):
    """Bricks of the last snapshot that are not carried or falling (the scoring input)."""
    if rec.bricks is None:
        return []
    return [b for b in rec.bricks['bricks'] if b['state'] not in ('ATTACHED', 'FALLING')]


def _where_on_wall(arena, center, z_tol=0.06):
    """(channel index, layer, along [m] from the start) of a brick centre resting in a channel."""
    for ch in arena.channels:
        d = (center[0] - ch.start[0], center[1] - ch.start[1])
        along = d[0] * ch.direction[0] + d[1] * ch.direction[1]
        lat = d[0] * ch.lateral[0] + d[1] * ch.lateral[1]
        if not (-1e-6 <= along <= ch.length + 1e-6 and abs(lat) <= 0.5 * ch.mouth_width):
            continue
        for L in range(1, K.N_LAYERS + 1):
            if abs(center[2] - ch.layer_z(L)) <= z_tol:
                return ch.index, L, along
    return None


def wall_bricks(rec, arena):
    """Bricks resting in a channel at the end (BRICK_ON_WALL and still there), layer 1 first:
    [{'id', 'colour', 'channel', 'layer', 'along', 'center', 'heading'}]; the file a restart
    keeps (``--resume``, sim_world ``~wall_bricks``).  Bricks that started in the wall (a resumed
    trial) are listed in ``rec.meta['kept_wall_bricks']`` (ids)."""
    on_wall = {e['other'] for e in rec.events_of('BRICK_ON_WALL')}
    on_wall |= set(rec.meta.get('kept_wall_bricks') or [])
    out = []
    for b in resting_bricks(rec):
        if b['id'] not in on_wall:
            continue
        where = _where_on_wall(arena, b['center'])
        if where is None:
            continue
        out.append({'id': b['id'], 'colour': b['colour'], 'channel': where[0], 'layer': where[1],
                    'along': round(float(where[2]), 4), 'center': [float(c) for c in b['center']],
                    'heading': float(b['heading'])})
    return sorted(out, key=lambda w: (w['layer'], w['channel'], w['along']))


def _brick_counts(rec, colours):
    kinds = {'grasped': 'BRICK_ATTACHED', 'placed': 'BRICK_ON_WALL', 'bounced': 'BRICK_BOUNCED',
             'dropped': 'BRICK_DROPPED', 'released': 'BRICK_RELEASED'}
    by_colour = {c: {k: 0 for k in list(kinds) + ['placed_correctly']} for c in COLOURS}
    per_uav = {u: {k: 0 for k in kinds} for u in rec.uavs}
    totals = {k: 0 for k in kinds}
    for key, kind in kinds.items():
        for e in rec.events_of(kind):
            totals[key] += 1
            c = _colour_of(e['other'], colours)
            by_colour.setdefault(c, {k: 0 for k in list(kinds) + ['placed_correctly']})[key] += 1
            if e['uav'] in per_uav:
                per_uav[e['uav']][key] += 1
    return totals, by_colour, per_uav


def dropped_by_cause(rec):
    """BRICK_DROPPED events by cause: 'magnet' (the simulator's in-flight detachment hazard,
    sim/gripper.py), 'crash' (the carrying UAV crashed), 'other'."""
    out = {'magnet': 0, 'crash': 0, 'other': 0}
    for e in rec.events_of('BRICK_DROPPED'):
        text = str(e.get('text', ''))
        out['magnet' if text.startswith('detached in flight') else
            'crash' if text.startswith('UAV crashed') else 'other'] += 1
    return out


def grasp_success(attempts, grasped_mission, attaches, in_progress=0):
    """{'grasped', 'attempts', 'in_progress', 'rate', 'source'}: the grasps the missions counted
    as successful (S10 ended 'grasped', per UAV, when every UAV published the counter) over the
    attempts that ended (``in_progress``: UAVs still in S10 when the trial stopped); else the
    simulator's BRICK_ATTACHED events (a brick grasped again after a drop counts twice)."""
    if grasped_mission is not None:
        n, source = int(sum(grasped_mission)), 'mission counters'
    else:
        n, source = int(attaches), 'BRICK_ATTACHED events (simulator)'
    done = max(int(attempts) - int(in_progress), 0)
    return {'grasped': n, 'attempts': int(attempts), 'in_progress': int(in_progress),
            'rate': round(min(n / done, 1.0), 4) if done else None, 'source': source}


def placement_sequence(rec, result):
    """BRICK_ON_WALL events in time order with the slot each brick occupies at the end:
    [{'t', 'uav', 'brick', 'channel', 'layer', 'slot' (None: not at a slot), 'status'}]."""
    at = {s.brick: s for s in result.slots if s.brick is not None}
    out = []
    for e in sorted(rec.events_of('BRICK_ON_WALL'), key=lambda e: e['t']):
        s = at.get(e['other'])
        out.append({'t': e['t'], 'uav': e['uav'], 'brick': e['other'],
                    'channel': s.channel if s else int(e['value'] or 0),
                    'layer': s.layer if s else None, 'slot': s.index if s else None,
                    'status': s.status if s else 'not at a pattern position'})
    return out


def pattern_order_violations(report):
    """Why the bricks were not placed in pattern order (empty list: they were).

    In pattern order means: every brick that landed in a channel rests at a slot of its colour,
    and within each channel and layer the slots were filled one after the other from one end
    (0, 1, 2, ... or n-1, n-2, ...), each layer-2 brick after the layer-1 brick under it."""
    out = []
    seq = report['placement_sequence']
    rows = {}
    for p in seq:
        if p['status'] != 'correct':
            out.append('%s (t=%.1f s, %s): %s' % (p['brick'], p['t'], p['uav'], p['status']))
            continue
        rows.setdefault((p['channel'], p['layer']), []).append(p['slot'])
    for (ch, layer), slots in sorted(rows.items()):
        up = list(range(slots[0], slots[0] + len(slots)))
        down = list(range(slots[0], slots[0] - len(slots), -1))
        end_ok = slots[0] == 0 or slots[0] == report['score']['slots_per_layer'][ch] - 1
        if not end_ok or (slots != up and slots != down):
            out.append('channel %d layer %d filled in slot order %s (not from one end, one after '
                       'the other)' % (ch, layer, slots))
    return out


def _events(rec):
    names = set(rec.uavs)
    crashes = [{'t': e['t'], 'uav': e['uav'], 'other': e['other'], 'text': e['text']}
               for e in rec.events_of('CRASH')]
    pairs = {}
    for c in crashes:
        if c['other'] in names:
            key = tuple(sorted((c['uav'], c['other'])))
            pairs.setdefault(key, c)
    collisions = [{'t': c['t'], 'uavs': list(k), 'text': c['text']} for k, c in pairs.items()]
    border = [{'t': e['t'], 'uav': e['uav'], 'outside_m': e['value'], 'text': e['text']}
              for e in rec.events_of('BORDER')]
    prox = rec.events_of('UAV_PROXIMITY')
    return {'collisions': len(collisions), 'collision_list': collisions,
            'border': len(border), 'border_list': border,
            'crashes': len(crashes), 'crash_list': crashes,
            'proximity': len(prox),
            'min_uav_distance_m': min((e['value'] for e in prox if e['value'] is not None),
                                      default=None),
            'lockstep_drops': len(rec.events_of('LOCKSTEP'))}


def build_report(rec, arena, meta=None):
    """The report dict of a trial record against its arena (a wall_building.arena.Arena)."""
    meta = dict(rec.meta, **(meta or {}))
    colours = {}
    for snap in [rec.bricks] if rec.bricks else []:
        colours.update({b['id']: b['colour'] for b in snap['bricks']})
    result = score_bricks(arena, [(b['id'], b['colour'], b['center'], b['heading'])
                                  for b in resting_bricks(rec)])
    totals, by_colour, per_uav_counts = _brick_counts(rec, colours)
    for s in result.slots:
        if s.status == 'correct':
            by_colour[s.colour]['placed_correctly'] += 1
    t_end = float(meta.get('sim_duration_s', rec.t_last))
    crash_of = {}
    for e in rec.events_of('CRASH'):
        crash_of.setdefault(e['uav'], e)
    per_uav, attempts_mission, attempts_magnet, grasped_mission = [], [], 0, []
    for u in rec.uavs:
        counters = rec.mission_status.get(u, {}).get('counters', {})
        mission_attempts = _counter(counters, 'grasp_attempts')
        if _counter(counters, 'grasped') is not None:
            grasped_mission.append(_counter(counters, 'grasped'))
        magnet = magnet_episodes(rec.magnet.get(u, []))
        attempts_magnet += magnet
        if mission_attempts is not None:
            attempts_mission.append(mission_attempts)
        c = per_uav_counts[u]
        per_uav.append({'name': u, 'placed': c['placed'], 'grasped': c['grasped'],
                        'dropped': c['dropped'], 'bounced': c['bounced'],
                        'grasp_attempts': mission_attempts if mission_attempts is not None else magnet,
                        'magnet_switched_on': magnet,
                        'flight_time_s': round(flight_time(rec.control_states.get(u, []), t_end), 2),
                        'landed_reason': landed_reason(rec, u, crash_of.get(u)),
                        'final_control_state': rec.control_state(u),
                        'final_mission_state': rec.mission_state(u),
                        'mission_counters': counters})
    mission_has_attempts = len(attempts_mission) == len(rec.uavs) and rec.uavs
    attempts = sum(attempts_mission) if mission_has_attempts else attempts_magnet
    report = {
        'seed': meta.get('seed'),
        'arena_file': meta.get('arena_file'),
        'mission': meta.get('mission'),
        'map_source': meta.get('map_source', 'scan'),
        'gps_only': bool(meta.get('gps_only', False)),
        'sim_duration_s': round(t_end, 3),
        'wall_time_s': meta.get('wall_time_s'),
        'real_time_factor': (round(t_end / meta['wall_time_s'], 3)
                             if meta.get('wall_time_s') else None),
        'score': {'points': result.points, 'max_points': result.max_points,
                  'mistakes': result.n_mistakes, 'mistake_list': result.mistakes,
                  'placed_correctly': result.n_placed,
                  'placed_by_colour_layer': {c: {str(L): n for L, n in per.items()}
                                             for c, per in result.placed.items()},
                  'slots_per_layer': [len(ch.patterns[0]) for ch in arena.channels],
                  'summary': result.summary().splitlines()},
        'bricks': {'grasp_attempts': attempts,
                   'grasp_attempts_source': 'mission counters' if mission_has_attempts
                   else 'magnet switched on (simulator)',
                   'grasped': totals['grasped'], 'placed': totals['placed'],
                   'placed_correctly': result.n_placed, 'bounced': totals['bounced'],
                   'dropped': totals['dropped'], 'released': totals['released'],
                   'by_colour': by_colour,
                   'dropped_by_cause': dropped_by_cause(rec),
                   'grasp_success': grasp_success(
                       attempts, grasped_mission if mission_has_attempts
                       and len(grasped_mission) == len(rec.uavs) else None, totals['grasped'],
                       sum(1 for u in rec.uavs
                           if str(rec.mission_state(u) or '').startswith('S10')))},
        'per_uav': per_uav,
        'events': _events(rec),
        # (the record stamps each map with when it was received: not a map key)
        'map_error': {u: map_error({k: v for k, v in m.items() if k != 'received'}, arena)
                      for u, m in sorted(rec.maps.items())} or None,
        'layers_reached': {str(ch.index): max((s.layer for s in result.slots
                                               if s.channel == ch.index and s.status == 'correct'),
                                              default=0) for ch in arena.channels},
    }
    report['placement_sequence'] = placement_sequence(rec, result)
    report['pattern_order_violations'] = pattern_order_violations(report)
    report['notes'] = list(meta.get('notes', []))
    return report
