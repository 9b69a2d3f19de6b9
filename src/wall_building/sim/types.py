"""Plain data passed between the simulator's parts (ROS-free).

The simulator core is split in two halves that meet only through these types:

* ``sim.uav`` (one multirotor: dynamics, tracking controller, estimators, on-board sensors) and
* ``sim.environment`` (static structures, bricks, the magnet gripper, contacts, events).

``sim.world.World`` owns one environment and N UAVs and steps them in a fixed order each physics
step (see its docstring).  All vectors are numpy float arrays in SI units; the world frame is
``world`` (x east, y north, z up); the body frame is FLU (x forward, y left, z up).
"""
from dataclasses import dataclass, field
from typing import Optional

import numpy as np


@dataclass
class RigidState:
    """Ground-truth state of a UAV body.

    position: (3,) world [m] of the body-frame origin (``uavN/fcu``).
    velocity: (3,) world [m/s].
    rotation: (3, 3) rotation matrix body -> world.
    omega: (3,) body angular rate [rad/s], body frame.
    """
    position: np.ndarray
    velocity: np.ndarray
    rotation: np.ndarray
    omega: np.ndarray

    def copy(self):
        return RigidState(self.position.copy(), self.velocity.copy(), self.rotation.copy(),
                          self.omega.copy())

    def point_to_world(self, p_body):
        """World coordinates [m] of a point given in the body frame."""
        return self.position + self.rotation @ np.asarray(p_body, dtype=float)

    def point_velocity(self, p_body):
        """World velocity [m/s] of a body-fixed point given in the body frame."""
        r = self.rotation @ np.asarray(p_body, dtype=float)
        return self.velocity + np.cross(self.rotation @ self.omega, r)


@dataclass
class Interaction:
    """What the environment does to one UAV during one physics step.

    force: (3,) world [N], the sum of all external forces except gravity on the UAV's own mass,
        rotor thrust and aerodynamic drag: contact forces on the feet, the gripper and a carried
        brick, plus the weight of a carried brick.
    torque: (3,) body frame [N m] of those forces about the body-frame origin.
    extra_mass: [kg] mass rigidly attached to the UAV (a carried brick); it adds to the inertia
        the UAV accelerates, while its weight is already in ``force``.
    contact: True when anything (feet, gripper, carried brick) touches a surface.
    """
    force: np.ndarray = field(default_factory=lambda: np.zeros(3))
    torque: np.ndarray = field(default_factory=lambda: np.zeros(3))
    extra_mass: float = 0.0
    contact: bool = False


@dataclass
class GripperState:
    """State of one UAV's magnet gripper (mirrors msg/GripperState)."""
    magnet_on: bool = False
    hall: tuple = (False, False)     # the two Hall sensors of the two magnets
    gripping: bool = False           # a brick is attached
    brick_id: Optional[str] = None   # ground truth only: which brick (not published to the UAV)


@dataclass
class SimEvent:
    """Something the trial records (mirrors msg/SimEvent); ``kind`` is a SimEvent constant name."""
    stamp: float          # sim time [s]
    kind: str             # e.g. 'UAV_PROXIMITY', 'CRASH', 'BORDER', 'BRICK_ATTACHED', ...
    uav: str = ''
    other: str = ''
    value: float = 0.0
    text: str = ''
