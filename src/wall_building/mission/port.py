"""What the mission's states read and command (ROS-free): the port interface and its data types.

The states never talk to ROS or to the simulator directly: they call a :class:`MissionPort`.
``wall_building.ros.mission_node`` implements it with topics and services (paper: the MRS UAV
System and the detectors); the tests implement it on the ROS-free simulator ``sim.world.World``.

Frames: positions of :meth:`MissionPort.odometry` and every command are in the frame of the ACTIVE
estimator (GPS ~ world + drift; BRICK = the tracked brick's frame, brick centre at the origin, its
long axis +x).  Detections (:class:`BrickSeen`, :class:`PlaceSpot`) and the map are in the world
frame as the UAV knows it (the GPS frame: the detector places them with the GPS pose).  Headings
[rad] ccw from +x, SI units, times [s] on the port's clock (ROS time; sim time in simulation).
"""
from dataclasses import dataclass, field
from typing import Optional, Tuple

GPS, OPTFLOW, BRICK = 'GPS', 'OPTFLOW', 'BRICK'
# detector modes (wall_building/SetDetectorMode)
DET_OFF, DET_SCAN, DET_GRASP, DET_PLACE = 0, 1, 2, 3


@dataclass
class Odom:
    """State estimate: position (3,) [m], velocity (3,) [m/s], heading [rad], frame (estimator
    name), stamp [s]."""
    position: Tuple[float, float, float]
    velocity: Tuple[float, float, float]
    heading: float
    frame: str
    stamp: float


@dataclass
class UavStatus:
    """Control-manager diagnostics: state (LANDED, TAKING_OFF, FLYING, LANDING, ELAND, CRASHED),
    flying_normally, has_goal (a reference is still being tracked), active_estimator."""
    state: str
    flying_normally: bool
    has_goal: bool
    active_estimator: str


@dataclass
class Gripper:
    """magnet_on, hall (two Hall sensors), gripping (a plate is held)."""
    magnet_on: bool
    hall: Tuple[bool, bool]
    gripping: bool


@dataclass
class BrickSeen:
    """The latest detection of a brick of the wanted colour: position (3,) [m] world (its centre),
    heading [rad] (mod pi), stamp [s]."""
    position: Tuple[float, float, float]
    heading: float
    stamp: float


@dataclass
class PlaceSpot:
    """The latest place detection: position (3,) [m] world of the free spot's centre when
    ``complete`` (the channel's left end is in view), else the leftmost visible wall point;
    heading [rad] of the channel; stamp [s].  ``free`` (incomplete ones): a free stretch was seen
    whose left border is not (move left, Sec. 7.1); False: no free stretch in view at all, the
    bricks run on beyond the view (the free wall lies farther on, not behind)."""
    position: Tuple[float, float, float]
    heading: float
    complete: bool
    stamp: float
    free: bool = True


@dataclass
class Health:
    """Inputs of S9 (check UAV): the age [s] of the newest colour image, depth image and altimeter
    reading (inf = never), gripper state received, battery voltage [V] (nan = unknown)."""
    colour_age: float
    depth_age: float
    altimeter_age: float
    gripper_ok: bool
    battery_voltage: float


@dataclass
class Peer:
    """Another UAV as known through the relay: alive (heartbeat fresh), position (3,) [m] world or
    None, target (3,) [m] (its current grasp / place position) or None, mission state, transit
    altitude [m] (from the split) and the channels it has finished."""
    name: str
    alive: bool
    position: Optional[Tuple[float, float, float]] = None
    target: Optional[Tuple[float, float, float]] = None
    state: str = ''
    landed: bool = False
    finished_channels: Tuple[int, ...] = field(default_factory=tuple)


class MissionPort:
    """Interface of the mission to its UAV.  Commands return (success, message) like the MRS
    services; reads return None while nothing was received.  Every method must be cheap and must
    not raise on bad input (an implementation reports it and returns a failure)."""

    name = 'uav'

    # --- time --------------------------------------------------------------------------------
    def now(self):
        """Current time [s]."""
        raise NotImplementedError

    def sleep(self, dt):
        """Let ``dt`` [s] pass (the simulated plant advances, or the node waits in lockstep)."""
        raise NotImplementedError

    def shutdown_requested(self):
        """True when the mission must stop (node shutdown, test end)."""
        return False

    def start_requested(self):
        """True once the start signal was given (S1)."""
        return True

    # --- reads -------------------------------------------------------------------------------
    def odometry(self):
        raise NotImplementedError

    def optflow_position(self):
        """(x, y, z) [m] of the optic-flow estimator (running beside the active one, in its own
        frame) and its stamp [s], or None: the placing measures the GPS frame's motion with it
        (mission/placing.py FrameWatch)."""
        return None

    def uav_status(self):
        raise NotImplementedError

    def gripper(self):
        raise NotImplementedError

    def mass(self):
        """(estimated mass, nominal mass) [kg] or None."""
        raise NotImplementedError

    def tilt_error(self):
        """Attitude (tilt) control error [rad] or None."""
        raise NotImplementedError

    def brick(self):
        """Latest :class:`BrickSeen` of the colour the detector was set to (GRASP mode) or None."""
        raise NotImplementedError

    def place_spot(self):
        """Latest :class:`PlaceSpot` (PLACE mode) or None."""
        raise NotImplementedError

    def health(self):
        raise NotImplementedError

    def arena_map(self):
        """The shared MissionMap (planning.task_split) or None."""
        raise NotImplementedError

    def arena_border(self):
        """(N, 2) border polygon [m] of the arena (known before the trial) or None."""
        return None

    def team(self):
        """{name: :class:`Peer`} of the other UAVs."""
        return {}

    # --- commands ----------------------------------------------------------------------------
    def takeoff(self):
        raise NotImplementedError

    def goto(self, position, heading):
        raise NotImplementedError

    def trajectory(self, dt, points):
        """Follow [(position (3,), heading)] sampled every dt [s]."""
        raise NotImplementedError

    def hover(self):
        raise NotImplementedError

    def land_home(self):
        raise NotImplementedError

    def eland(self):
        raise NotImplementedError

    def set_magnet(self, on):
        raise NotImplementedError

    def set_estimator(self, name):
        raise NotImplementedError

    def set_constraints(self, name):
        raise NotImplementedError

    def set_detector(self, mode, colour=0, channel=0, layer=1, carried=0, heading=None):
        """Detector mode (DET_*) with the wanted colour / channel / layer / carried brick type
        (wall_building/Detection BRICK_* numbers); PLACE: ``heading`` [rad] the mapped channel's
        direction from its start end (None: the detector's own image rule), along which the
        detector orients its place output and from whose start end it measures the spot."""
        raise NotImplementedError

    def build_map(self):
        """After the scanning flight: build and share the map; (MissionMap or None, message)."""
        return None, 'this port cannot build a map'

    # --- outputs -----------------------------------------------------------------------------
    def publish(self, status, target, plan_progress, predicted):
        """Status (MissionStatus), target (3,) or None, plan progress (PlanState.progress() dict
        with 'channel') or None, predicted trajectory (dt, [(position, heading)]) or None."""
