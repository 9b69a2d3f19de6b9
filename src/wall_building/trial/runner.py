"""``run_trial``: one complete simulated trial on its own ROS master, then its report (docs/trial.md).

    rosrun wall_building run_trial --seed N [--arena FILE] [--duration S] [--report DIR]
                                   [--resume DIR] [--uav2-waits] [--gps-only] [--no-cameras]
                                   [--bag-cameras]

Steps: pick the arena (``--arena``, the previous trial's with ``--resume``, else a random one from
the seed, wall_building.arena.generator), write it into the report folder; start
``roslaunch trial.launch`` on a free port (simulator, the UAVs, the mission when
launch/mission.launch exists or else the take-off/square/landing flight ``trial_flight``, rosbag);
record the trial (trial.recorder) printing a progress line at most once per wall second; stop at
the duration or when every UAV finished (evaluation.progress); write report.json, record.json,
the plots and the files a restart needs (wall_bricks.yaml; the missions write plan_<uav>.yaml and
the scanning UAV's mapper arena_map_<uav>.yaml there during the trial: ``state_dir``).  With
``--resume DIR`` those files of DIR are copied into the new report folder first, so the missions
resume their plans and the mapper republishes its map (no second scan); DIR stays as it was.
Exit codes: 0 complete, 1 the trial failed (simulator died or stalled, flight node failed),
2 bad arguments or files, 130 interrupted.
"""
import argparse
import datetime
import glob
import json
import os
import shutil
import signal
import sys
import time

import rosgraph
import rospkg
import yaml

from wall_building.arena import ArenaError, GenerationError, dump_arena_yaml, generate_arena, load_arena
from wall_building.evaluation import (ProgressTracker, TrialRecord, build_report, format_progress,
                                      wall_bricks)
from wall_building.scoring import score

from .session import LaunchSession, launch_args_declared

UAV_NAMES = ('uav1', 'uav2', 'uav3')
MISSION_ARGS = ('UAV_NAME', 'arena', 'lockstep', 'autostart', 'uav2_waits', 'state_dir')  # simulation.launch passes them
CAMERA_TOPICS = r'.*/(image_raw|image_rect_raw|camera_info|debug)(/.*)?|.*/compressed.*'
NEVER_BAGGED = r"/sim/world_state|/sim/markers|/clock|/rosout_agg"
OUTPUTS = ('report.json', 'record.json', 'trial_flight.json', 'trial.bag', 'trial.bag.active',
           'scan_path.png', 'topological_map.png', 'trajectories.png', 'wall_bricks.yaml',
           'arena_map.yaml', 'plan_progress.yaml', 'launch.log')
STATE_FILES = ('plan_*.yaml', 'arena_map_*.yaml')   # the missions' plans, the mappers' maps (state_dir)
STALL_S = 90.0                   # [s wall] without sim time progress = the simulator stalled


class Interrupted(Exception):
    """SIGINT / SIGTERM: stop the trial, still write the report."""


def _on_signal(signum, frame):
    raise Interrupted(signal.Signals(signum).name)


class TrialError(RuntimeError):
    """Bad arguments or input files (exit 2)."""


def parse_args(argv):
    p = argparse.ArgumentParser(prog='run_trial', description=__doc__.split('\n')[0])
    p.add_argument('--seed', type=int, help='seed of the arena, pattern and simulation '
                   '(required unless --resume)')
    p.add_argument('--arena', help='arena YAML file (default: random from the seed)')
    p.add_argument('--duration', type=float, default=1500.0, help='[s sim] (default 1500 = 25 min)')
    p.add_argument('--report', help='report folder (default ./trial_seed<N>_<date-time>)')
    p.add_argument('--resume', metavar='DIR', help='report folder of a trial to continue')
    p.add_argument('--uav2-waits', action='store_true', help="the paper's strategy: UAV2 waits")
    p.add_argument('--no-cameras', action='store_true', help='no simulated cameras / detectors')
    p.add_argument('--bag-cameras', action='store_true', help='record camera topics in the bag')
    p.add_argument('--no-bag', action='store_true', help='no rosbag')
    p.add_argument('--map-from-arena', action='store_true',
                   help='diagnostic: the missions plan on the arena file\'s ground-truth map (no scan); '
                        'the report says so (map_source: ground_truth)')
    p.add_argument('--gps-only', action='store_true',
                   help='ablation: the missions grasp in the GPS frame, without the BRICK '
                        'estimator (grasp.brick_estimator false); the report says so (gps_only)')
    p.add_argument('--num-uavs', type=int, default=3, choices=(1, 2, 3))
    p.add_argument('--rtf', type=float, default=0.0, help='max real-time factor, 0 = fastest')
    p.add_argument('--lockstep-wait-for', default=None,
                   help="nodes the world waits for at t=0 (default: /trial_flight without the "
                        "mission, /uavN/mission with it)")
    p.add_argument('--print-period', type=float, default=1.0, help='[s wall] progress line period')
    a = p.parse_args(argv)
    if a.seed is None and not a.resume:
        p.error('--seed is required (unless --resume)')
    if not a.duration > 0:
        p.error('--duration must be > 0')
    return a


def package_path():
    return rospkg.RosPack().get_path('wall_building')


def mission_launch():
    """(path or None, problem or None) of launch/mission.launch and its argument contract."""
    path = os.path.join(package_path(), 'launch', 'mission.launch')
    if not os.path.isfile(path):
        return None, None
    try:
        declared = launch_args_declared(path)
    except Exception as e:          # unreadable XML: roslaunch would fail the same way
        return path, '%s: cannot parse: %s' % (path, e)
    missing = [a for a in MISSION_ARGS if a not in declared]
    required = [a for a, has_default in declared.items() if not has_default and a not in MISSION_ARGS]
    if missing or required:
        return path, ('%s must declare the args %s (missing %s) and give every other arg a default '
                      '(no default: %s); see docs/trial.md' % (path, list(MISSION_ARGS), missing,
                                                                required))
    return path, None


def prepare(a):
    """Report folder, arena file and seed; the files of a resumed trial.  Raises TrialError."""
    resume = None
    if a.resume:
        resume = os.path.abspath(a.resume)
        old = os.path.join(resume, 'report.json')
        if not os.path.isfile(old):
            raise TrialError('--resume %s: no report.json there' % resume)
        with open(old) as f:
            resume_report = json.load(f)
        if a.seed is None:
            a.seed = int(resume_report['seed'])
        if not a.arena:
            a.arena = os.path.join(resume, 'arena.yaml')
    stamp = datetime.datetime.now().strftime('%Y%m%d-%H%M%S')
    out = os.path.abspath(a.report or 'trial_seed%d_%s' % (a.seed, stamp))
    if resume and os.path.realpath(out) == os.path.realpath(resume):
        raise TrialError('--report must differ from --resume (the old trial stays as it was)')
    os.makedirs(out, exist_ok=True)
    for name in OUTPUTS:                # a previous trial's files in the same folder
        if os.path.isfile(os.path.join(out, name)):
            os.remove(os.path.join(out, name))
    for pattern in STATE_FILES:         # never resume a previous trial by accident
        for path in glob.glob(os.path.join(out, pattern)):
            os.remove(path)
    arena_copy = os.path.join(out, 'arena.yaml')
    if a.arena:
        try:
            arena = load_arena(a.arena)
        except ArenaError as e:
            raise TrialError('invalid arena %s:\n%s' % (a.arena, e))
        if os.path.realpath(a.arena) != os.path.realpath(arena_copy):
            shutil.copyfile(a.arena, arena_copy)
        source = os.path.abspath(a.arena)
    else:
        try:
            d = generate_arena(a.seed)
        except GenerationError as e:
            raise TrialError(str(e))
        with open(arena_copy, 'w') as f:
            f.write(dump_arena_yaml(d, 'random arena of run_trial --seed %d' % a.seed))
        arena, source = load_arena(arena_copy), arena_copy
    walls, kept = '', []
    if resume:
        walls = os.path.join(resume, 'wall_bricks.yaml')
        try:
            with open(walls) as f:
                kept = [str(w['id']) for w in (yaml.safe_load(f) or {}).get('wall_bricks') or []]
        except (OSError, yaml.YAMLError, KeyError, TypeError, AttributeError) as e:
            raise TrialError('--resume %s: unreadable wall_bricks.yaml: %s' % (resume, e))
        for pattern in STATE_FILES:     # the plans and maps continue in the new folder
            for path in sorted(glob.glob(os.path.join(resume, pattern))):
                shutil.copyfile(path, os.path.join(out, os.path.basename(path)))
    return out, arena, source, arena_copy, resume, walls, kept


def launch_args(a, arena_file, out, mission, resume, walls):
    cams = not a.no_cameras
    exclude = NEVER_BAGGED if a.bag_cameras else NEVER_BAGGED + '|' + CAMERA_TOPICS
    default = ' '.join('/%s/mission' % u for u in UAV_NAMES[:a.num_uavs]) if mission else '/trial_flight'
    wait = a.lockstep_wait_for if a.lockstep_wait_for is not None else default
    return {'arena': arena_file, 'seed': a.seed, 'num_uavs': a.num_uavs, 'rtf': a.rtf,
            'cameras': str(cams).lower(), 'mission': str(bool(mission)).lower(),
            'state_dir': out if mission else '', 'uav2_waits': str(a.uav2_waits).lower(),
            'wall_bricks': walls, 'report_dir': out, 'duration': a.duration,
            'bag': str(not a.no_bag).lower(), 'bag_exclude': "'%s'" % exclude,
            'lockstep_wait_for': wait,
            'mission_map_from_arena': str(bool(a.map_from_arena and mission)).lower(),
            'mission_gps_only': str(bool(a.gps_only and mission)).lower()}


def progress_line(rec_snapshot, arena, duration, rtf, uavs, use_mission):
    t, control, mission, _, bricks = rec_snapshot
    resting = [(b['id'], b['colour'], b['center'], b['heading']) for b in bricks
               if b['state'] not in ('ATTACHED', 'FALLING')]
    res = score(arena, resting)
    on_wall = res.n_placed + res.n_mistakes      # bricks on the wall (right or wrong)
    states = [(u, (mission[u] if use_mission and mission.get(u) else control.get(u, ''))) for u in uavs]
    return format_progress(t, duration, rtf, states, res.n_placed, on_wall, res.points, res.n_mistakes)


def run(a):
    out, arena, source, arena_copy, resume, walls, kept = prepare(a)
    mission, problem = mission_launch()
    if problem:
        raise TrialError(problem)
    uavs = list(UAV_NAMES[:a.num_uavs])
    notes = []
    if not mission:
        notes.append('the mission is not available (no launch/mission.launch): the UAVs fly the '
                     'take-off / square / landing check of trial_flight and build nothing')
    if a.map_from_arena:
        notes.append('diagnostic run: the missions plan on the ground-truth map of the arena, no scan')
    if a.gps_only:
        notes.append('ablation: GPS-only grasping (no BRICK estimator, '
                     'grasp.brick_estimator false)')
    if resume:
        notes.append('resumed from %s with %d bricks kept in the wall' % (resume, len(kept)))
    say = lambda s: print('[trial] ' + s, flush=True)   # noqa: E731
    say('seed %d, arena %s, report %s' % (a.seed, source, out))
    for n in notes:
        say(n.upper() if n.startswith('the mission') else n)
    session = LaunchSession(os.path.join(package_path(), 'launch', 'trial.launch'),
                            launch_args(a, arena_copy, out, mission, resume, walls),
                            os.path.join(out, 'launch.log'))
    meta = {'seed': a.seed, 'arena_file': source, 'mission': bool(mission), 'report_dir': out,
            'resumed_from': resume, 'duration_s': a.duration, 'cameras': not a.no_cameras,
            'uav2_waits': a.uav2_waits, 'notes': notes, 'kept_wall_bricks': kept,
            'map_source': 'ground_truth' if a.map_from_arena else 'scan',
            'gps_only': bool(a.gps_only and mission)}
    rec = TrialRecord(uavs, meta)
    failure, recorder, reason, interrupted = None, None, None, False
    wall0 = time.monotonic()
    for sig in (signal.SIGINT, signal.SIGTERM):    # also when started in the background
        signal.signal(sig, _on_signal)
    try:
        session.start()
        say('ROS master %s (simulator log %s)' % (session.uri, session.log_path))
        if not session.wait_master():
            raise RuntimeError('the simulation did not start:\n' + session.log_tail())
        os.environ['ROS_MASTER_URI'] = session.uri
        import rospy
        from .recorder import Recorder
        rospy.init_node('trial_runner', disable_signals=True)
        recorder = Recorder(rec, uavs, detections=not a.no_cameras)
        tracker = ProgressTracker(uavs, a.duration)
        master = rosgraph.Master('/trial_runner')
        last_print, last_t, last_wall, moved_wall = 0.0, 0.0, time.monotonic(), time.monotonic()
        flight_seen, flight_gone = False, None
        while True:
            time.sleep(0.05)
            if not session.alive():
                raise RuntimeError('the simulation ended unexpectedly (exit code %s):\n%s'
                                   % (session.proc.returncode, session.log_tail()))
            snap = recorder.snapshot()
            t = snap[0]
            tracker.update(t, snap[1], snap[2], snap[3])
            now = time.monotonic()
            if t > last_t:
                moved_wall = now
            elif now - moved_wall > STALL_S:
                raise RuntimeError('the simulation stalled at t = %.2f s (no progress for %.0f s '
                                   'wall):\n%s' % (t, STALL_S, session.log_tail()))
            if now - last_print >= a.print_period:
                rtf = (t - last_t) / (now - last_wall) if last_print else None
                print(progress_line(snap, arena, a.duration, rtf, uavs, bool(mission)), flush=True)
                last_print, last_t, last_wall = now, t, now
                topics = master.getPublishedTopics('/')
                recorder.find_status_topics(topics)
                nodes = {n for _, ns in master.getSystemState()[0] for n in ns}
                if not mission:         # the fallback flight node failed before the landings
                    # seen, or given 60 s wall to start (it may die before it registers)
                    flight_seen = flight_seen or '/trial_flight' in nodes or now - wall0 > 60.0
                    if flight_seen and '/trial_flight' not in nodes and not tracker.all_finished():
                        flight_gone = t if flight_gone is None else flight_gone
                        if t - flight_gone > 10.0:
                            raise RuntimeError('trial_flight ended before every UAV landed; see '
                                               '%s' % session.log_path)
            reason = tracker.stop_reason()
            if reason:
                break
    except Interrupted as e:
        interrupted, reason = True, 'interrupted (%s)' % e
    except RuntimeError as e:
        failure = str(e)
    for sig in (signal.SIGINT, signal.SIGTERM):    # the shutdown below runs to its end
        signal.signal(sig, signal.SIG_IGN)
    if recorder is not None:
        recorder.sample_world()
        recorder.close()
    session.stop()
    wall = time.monotonic() - wall0
    return finish(rec, recorder, arena, out, wall, reason, failure, interrupted, say)


def finish(rec, recorder, arena, out, wall, reason, failure, interrupted, say):
    from wall_building.evaluation.plots import write_plots
    meta = {'wall_time_s': round(wall, 2), 'sim_duration_s': rec.t_last,
            'stop_reason': reason, 'failure': failure}
    rec.meta.update(meta)
    rep = build_report(rec, arena, meta)
    rep.update(stop_reason=reason, failure=failure, complete=failure is None and not interrupted,
               resumed_from=rec.meta.get('resumed_from'),
               kept_bricks=len(rec.meta['kept_wall_bricks']) if rec.meta.get('resumed_from') else None)
    walls = wall_bricks(rec, arena)
    with open(os.path.join(out, 'wall_bricks.yaml'), 'w') as f:
        yaml.safe_dump({'wall_bricks': walls}, f, sort_keys=False)
    if rec.maps:
        save_latest_map(rec, out)
    if recorder is not None and recorder.plan:
        with open(os.path.join(out, 'plan_progress.yaml'), 'w') as f:
            yaml.safe_dump(recorder.plan, f, sort_keys=True)
    flight = os.path.join(out, 'trial_flight.json')
    if os.path.isfile(flight):
        with open(flight) as f:
            rep['trial_flight'] = json.load(f).get('uavs')
    rep['plots'] = write_plots(rec, arena, out)
    bag = os.path.join(out, 'trial.bag')
    rep['bag'] = bag if os.path.isfile(bag) else None
    rec.save(os.path.join(out, 'record.json'))
    with open(os.path.join(out, 'report.json'), 'w') as f:
        json.dump(rep, f, indent=1)
    for line in summary(rep):
        say(line)
    say('report %s' % os.path.join(out, 'report.json'))
    if failure:
        print('[trial] FAILED: %s' % failure, file=sys.stderr, flush=True)
        return 1
    return 130 if interrupted else 0


def save_latest_map(rec, out):
    """arena_map.yaml (arena_map_io format) of the newest map any UAV received."""
    from wall_building.mapping.arena_map_io import ArenaMapError, map_from_dict, save_map
    _, m = max(rec.maps.items(), key=lambda kv: kv[1].get('received', 0.0))
    try:
        save_map(map_from_dict({k: v for k, v in m.items() if k != 'received'}),
                 os.path.join(out, 'arena_map.yaml'))
    except ArenaMapError as e:
        print('[trial] the received map cannot be saved for a restart: %s' % e, flush=True)


def summary(rep):
    s, b = rep['score'], rep['bricks']
    lines = ['finished: %s; %.1f s sim in %.1f s wall' % (rep.get('failure') or rep['stop_reason'],
                                                          rep['sim_duration_s'], rep['wall_time_s']),
             'score %d / %d points, %d mistakes; bricks: %d grasped, %d in the wall (%d correct), '
             '%d bounced, %d dropped' % (s['points'], s['max_points'], s['mistakes'], b['grasped'],
                                         b['placed'], b['placed_correctly'], b['bounced'], b['dropped'])]
    for u in rep['per_uav']:
        lines.append('%s: %d placed, %d grasped, flight %.1f s, %s'
                     % (u['name'], u['placed'], u['grasped'], u['flight_time_s'], u['landed_reason']))
    e = rep['events']
    lines.append('events: %d collisions, %d border violations, %d crashes, %d proximity warnings'
                 % (e['collisions'], e['border'], e['crashes'], e['proximity']))
    return lines


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        return run(a)
    except TrialError as e:
        print('[trial] error: %s' % e, file=sys.stderr, flush=True)
        return 2
