"""Stall harness of the relay (issue 6; a tool, not collected by pytest): start uav2, then uav1
publishing the latched map, SIGSTOP one process (relay1, probe1, relay2, probe2, master) for a
random time around uav1's start, and check that the map still reaches uav2 within 40 s of the
resume; a loss prints the hop report of test_relay_multimaster.

    STOP_LO=10.5 STOP_HI=13 BEFORE_LO=0 BEFORE_HI=0.8 \\
      scripts/ros_env.sh python3 test/integration/relay_stall.py 12 single relay1,relay2 3

(N runs, mode single|masters, victims cycled, seed of the stall times.)  Stalling the receiving
relay longer than max_age (10 s) lost the map on the code before the latched acknowledgements.
"""
import json
import os
import random
import shutil
import signal
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_relay_multimaster as T  # noqa: E402

VICTIMS = {'relay1': ('uav1', 'relay'), 'probe1': ('uav1', 'probe'), 'relay2': ('uav2', 'relay'),
           'probe2': ('uav2', 'probe')}


def run(victim, t_before, t_stop, mode):
    """One stall: victim stopped t_stop [s] from t_before [s] after uav1's start."""
    from wall_building.arena import load_arena
    from wall_building.planning import map_from_arena
    import yaml
    tmp = tempfile.mkdtemp(prefix='wb_stall_')
    team = T.Team(tmp, single=(mode == 'single'))
    res = {'victim': victim, 'before': t_before, 'stop': t_stop, 'mode': mode}
    try:
        mf = os.path.join(tmp, 'map.yaml')
        with open(mf, 'w') as f:
            arena = load_arena(os.path.join(T.ROOT, 'config', 'arenas', 'default.yaml'))
            yaml.safe_dump(map_from_arena(arena).to_dict(), f)
        p2 = team.start_uav('uav2')
        T.wait_for(lambda: T.events(p2, 'ready') and T.events(p2, 'stats'), 30, 'uav2')
        p1 = team.start_uav('uav1', publish=mf)
        key = VICTIMS.get(victim) or (('uav2' if mode == 'single' else 'uav1'), 'master')
        pid = team.procs[key].p.pid
        time.sleep(t_before)
        os.kill(pid, signal.SIGSTOP)
        time.sleep(t_stop)
        os.kill(pid, signal.SIGCONT)
        t_res = time.monotonic()
        try:
            got = T.wait_for(lambda: T.events(p2, 'map', src='uav1'), 40, 'map')
            res['ok'] = True
            res['after_resume'] = round(got[0]['t'] - t_res, 2)
        except AssertionError:
            res['ok'] = False
            res['p1'] = [e['ev'] for e in p1.events if e['ev'] != 'stats' and e['ev'] != 'team']
            res['s1'] = (T.events(p1, 'stats') or [None])[-1]
            res['s2'] = (T.events(p2, 'stats') or [None])[-1]
            res['tmp'] = tmp
            res['report'] = T.hop_report(team, 'map', 'uav1', 'uav2', 'mapping/arena_map', 'map',
                                         'map_published')
        return res
    finally:
        team.stop()
        if res.get('ok'):
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == '__main__':
    n, mode = int(sys.argv[1]), sys.argv[2]
    victims = sys.argv[3].split(',')
    seed = int(sys.argv[4]) if len(sys.argv) > 4 else 1
    rng = random.Random(seed)
    print('stall times from seed %d' % seed, flush=True)
    lo, hi = float(os.environ.get('STOP_LO', 1)), float(os.environ.get('STOP_HI', 6))
    bl, bh = float(os.environ.get('BEFORE_LO', 0)), float(os.environ.get('BEFORE_HI', 2.5))
    lost = 0
    for i in range(n):
        r = run(victims[i % len(victims)], round(rng.uniform(bl, bh), 2), round(rng.uniform(lo, hi), 2), mode)
        lost += not r['ok']
        print(json.dumps(r), flush=True)
    print('%d runs, map lost in %d' % (n, lost))
