"""Test helper (not shipped): several UAVs' missions on one ROS-free World, one thread each.

Every mission blocks in ``port.sleep``; when all running missions are waiting, the last one to
arrive steps the shared world by the decision period (and runs every UAV's detector model), then
all continue: the UAVs decide in lockstep, like the ROS nodes with ``~lockstep``.  Each port's
``team()`` is what the relay would deliver: the peers' estimated positions, their current targets,
their mission state, whether their mission has ended, and the channels they finished.
"""
import math
import threading

from mission_plant import DETECT_PERIOD, SimPort, make_context
from wall_building.mission.port import Peer
from wall_building.mission.top import mission_machine
from wall_building.sim.world import World


class TeamPort(SimPort):
    def __init__(self, team, arena, name, seed, time_limit):
        SimPort.__init__(self, arena, name, seed=seed, world=team.world, time_limit=time_limit)
        self.team_plant = team

    def sleep(self, dt):
        self.team_plant.sleep(self, dt)

    def team(self):
        return self.team_plant.peers_of(self.name)


class Team:
    """``wall_bricks``: bricks in the wall at t = 0 (World); ``plan_paths`` {name: plan state file}
    (PlanState.resume: the bricks a UAV has placed already); ``overrides``: mission parameters, or
    {name: overrides} per UAV.  ``close``: [(t, a, b, horizontal, vertical)] [m] of every step at
    which two flying UAVs were within ``watch_radius`` horizontally (ground truth)."""

    def __init__(self, arena, names, seed, time_limit=900.0, overrides=None, wall_bricks=None,
                 plan_paths=None, watch_radius=2.5):
        self.world = World(arena, names, seed=seed, wall_bricks=wall_bricks)
        self.ports = {n: TeamPort(self, arena, n, seed + 17 * i, time_limit)
                      for i, n in enumerate(names)}
        per = overrides if overrides and set(overrides) <= set(names) else None
        self.ctx = {n: make_context(p, per.get(n) if per else overrides,
                                    plan_path=(plan_paths or {}).get(n))
                    for n, p in self.ports.items()}
        self.watch_radius = watch_radius
        self.close = []
        self.cv = threading.Condition()
        self.active, self.arrived, self.done = set(names), set(), set()
        self.generation = 0
        self.outcomes = {}
        self.errors = []
        self.snap = {}
        self._snapshot()

    def sleep(self, port, dt):
        with self.cv:
            gen = self.generation
            self.arrived.add(port.name)
            if self.arrived >= self.active:
                self._step(dt)
                return
            while self.generation == gen:
                if not self.cv.wait(timeout=60.0):
                    raise RuntimeError('team plant: a mission stopped ticking')

    def _step(self, dt):
        w = self.world
        end = w.t + dt
        while w.t < end - 1e-9:
            w.step()
            for p in self.ports.values():
                if w.t - p._t_det >= DETECT_PERIOD - 1e-9:
                    p._t_det = w.t
                    p._detect()
        self._watch()
        self._snapshot()
        self.arrived.clear()
        self.generation += 1
        self.cv.notify_all()

    def _finish(self, name):
        with self.cv:
            self.active.discard(name)
            self.done.add(name)
            self.arrived.discard(name)
            if self.active and self.arrived >= self.active:
                self._step(self.ctx[name].p.timing.decision_period)

    def _watch(self):
        pos = {n: p.uav.truth.position for n, p in self.ports.items()
               if p.uav.diagnostics()['state'] not in ('LANDED', 'CRASHED')
               and p.uav.truth.position[2] > 0.5}
        names = sorted(pos)
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                d = pos[a] - pos[b]
                h = math.hypot(d[0], d[1])
                if h < self.watch_radius:
                    self.close.append((self.world.t, a, b, h, abs(float(d[2]))))

    def min_vertical(self, radius):
        """(vertical gap [m], t, a, b) of the closest vertical approach of two UAVs within
        ``radius`` horizontally, or None."""
        c = [(v, t, a, b) for t, a, b, h, v in self.close if h < radius]
        return min(c) if c else None

    def _snapshot(self):
        """What the relay would have delivered by now: taken once per step, so every mission reads
        the same team picture whatever the order the threads run in (a repeatable run)."""
        snap = {}
        for n, p in self.ports.items():
            ctx = self.ctx[n]
            ps = ctx.plan_state
            fin = (ctx.plan.channel,) if ps is not None and ps.done else ()
            snap[n] = Peer(n, p.uav.diagnostics()['state'] != 'CRASHED',
                           tuple(p.uav.estimate()['position'].tolist()), ctx.target,
                           ctx.status.path, n in self.done, fin)
        self.snap = snap

    def peers_of(self, name):
        return {n: peer for n, peer in self.snap.items() if n != name}

    def run(self, timeout=600.0):
        """Run every UAV's mission to its end; returns {name: outcome}."""
        def one(name):
            try:
                self.outcomes[name] = mission_machine(self.ctx[name]).execute()
            except Exception as err:          # reported by the test
                self.errors.append((name, repr(err)))
            finally:
                self._finish(name)
        threads = [threading.Thread(target=one, args=(n,), daemon=True) for n in self.ports]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout)
        return self.outcomes
