"""The topological mapper (paper Sec. 5.5, 8.1), ROS-free: detection-map objects in, ArenaMap out.

    from wall_building.mapping import build_arena_map, load_mapping_params
    amap = build_arena_map(detection_map.objects(), load_mapping_params(),
                           source_uav='uav1', exclusions=[arena.takeoff_polygon()])

Walls are mapped first (walls_topology), then the bricks (bricks_topology), which drop bricks
lying on the mapped channels.  Any step that cannot give a trustworthy result raises
MappingError(reason, stage) instead of returning a guess.
"""
from dataclasses import dataclass, field

from .bricks_topology import BrickDiagnostics, map_bricks
from .map_types import ArenaMap, MappingError  # noqa: F401  (re-exported)
from .walls_topology import WallDiagnostics, map_walls


@dataclass
class MapDiagnostics:
    """Intermediate results of both parts (what Fig. 22 of the paper plots)."""
    walls: WallDiagnostics = field(default_factory=WallDiagnostics)
    bricks: BrickDiagnostics = field(default_factory=BrickDiagnostics)


def build_arena_map(objects, params, source_uav='', exclusions=(), diag=None):
    """ArenaMap from detection-map objects (MapObject-like: type, position (3,), heading, length,
    corrections, stamp).  params: mapping.params.MappingParams; exclusions: (N, 2) polygons [m] of
    known false-positive areas for bricks (the take-off area); diag: optional MapDiagnostics.
    Raises MappingError with the reason."""
    objects = list(objects)
    diag = MapDiagnostics() if diag is None else diag
    channels = map_walls(objects, params.walls, diag.walls)
    stack, lines = map_bricks(objects, params.bricks, channels, exclusions, diag.bricks)
    stamp = max((float(getattr(o, 'stamp', 0.0)) for o in objects), default=0.0)
    return ArenaMap(channels, lines, stack, source_uav, stamp,
                    diag.walls.warnings + diag.bricks.warnings)
