"""The simulated world: one environment and N UAVs stepped at a fixed physics rate (ROS-free).

Order of one physics step of length ``dt`` at sim time ``t``:

1. for every UAV: ``Environment.interact`` turns the UAV's true pose into the contact and payload
   wrench it feels during this step;
2. every UAV integrates its dynamics and runs its controller/estimators (``UavSim.step``), using
   the environment's ray-cast for its altimeter;
3. ``Environment.step`` moves the bricks, runs the gripper logic and detects events at ``t + dt``;
4. a UAV the environment reports as crashed is stopped (``UavSim.crash``).

All randomness comes from one seed: a ``numpy.random.SeedSequence(seed)`` spawns one independent
stream for the environment and one per UAV, so the run is repeatable for a seed whatever the
number of UAVs, and the streams do not depend on each other's consumption.
"""
import numpy as np

from .config import CONFIG_DIR, load_yaml
from .environment import Environment
from .uav import UavSim, load_uav_params


class World:
    """Everything that is simulated, advanced by :meth:`step`.

    :param arena: a ``wall_building.arena.Arena`` (the loaded, validated arena file)
    :param uav_names: names of the UAVs, e.g. ``['uav1', 'uav2', 'uav3']``; UAV i starts at
        ``arena.uav_start[i]``
    :param seed: integer seed of the whole run
    :param dt: physics step [s]
    :param config_dir: directory with uav_frames.yaml, uav_dynamics.yaml, control.yaml and
        environment.yaml (default: the package's config/)
    :param wall_bricks: bricks already in the wall at t = 0 (Environment.place_on_wall), or None
    """

    def __init__(self, arena, uav_names, seed, dt=0.005, config_dir=None, uav_overrides=None,
                 wall_bricks=None):
        if len(uav_names) > len(arena.uav_start):
            raise ValueError(f'{len(uav_names)} UAVs requested but the arena has only '
                             f'{len(arena.uav_start)} uav_start entries')
        if not dt > 0:
            raise ValueError(f'dt: {dt!r} must be > 0')
        self.arena = arena
        self.seed = int(seed)
        self.dt = float(dt)
        self.t = 0.0             # [s] sim time = steps * dt (a counter, so it never accumulates error)
        self.steps = 0
        self.names = list(uav_names)
        streams = np.random.SeedSequence(self.seed).spawn(1 + len(self.names))
        frames = load_yaml('uav_frames.yaml', config_dir)
        params = load_uav_params(config_dir or CONFIG_DIR)
        if uav_overrides:
            params = _merged(params, uav_overrides)
        env_params = load_yaml('environment.yaml', config_dir)
        border = np.asarray(arena.border, dtype=float)
        self.uavs = {}
        for i, name in enumerate(self.names):
            self.uavs[name] = UavSim(name, params, frames, start=tuple(arena.uav_start[i]),
                                     safety_area=border, rng=np.random.default_rng(streams[1 + i]))
        self.env = Environment.from_arena(arena, self.names, frames, env_params,
                                          np.random.default_rng(streams[0]))
        if wall_bricks:
            self.env.place_on_wall(wall_bricks)
        self.events = []

    def step(self):
        """Advance the world by one physics step; return the events of this step."""
        t, dt, env = self.t, self.dt, self.env
        for name, uav in self.uavs.items():
            interaction = env.interact(name, t, uav.truth, dt)
            uav.step(t, dt, interaction, env.raycast)
        self.steps += 1
        self.t = self.steps * dt
        events = env.step(self.t, dt, {name: uav.truth for name, uav in self.uavs.items()})
        for name, uav in self.uavs.items():
            if env.crashed(name) and uav.diagnostics()['state'] != 'CRASHED':
                uav.crash('environment reported a crash')
        if events:
            self.events.extend(events)
        return events

    def run_until(self, t_end):
        """Step until sim time ``t_end`` [s]; return the events of those steps."""
        out = []
        while self.t < t_end - 1e-9:
            out.extend(self.step())
        return out


def _merged(base, override):
    out = dict(base)
    for k, v in override.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out
