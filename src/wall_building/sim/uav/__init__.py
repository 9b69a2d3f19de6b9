"""One simulated multirotor with an MRS-UAV-System-shaped interface (ROS-free core).

Public: :class:`UavSim` (see :mod:`.uav` and :mod:`.commands`), :func:`load_uav_params`,
:func:`validate_uav_params`, :func:`quiet_params`, :data:`STATES`, :data:`ESTIMATORS`.
"""
from .params import ESTIMATORS, load_uav_params, quiet_params, validate_uav_params
from .uav import STATES, UavSim

__all__ = ["UavSim", "load_uav_params", "validate_uav_params", "quiet_params", "STATES", "ESTIMATORS"]
