"""ROS-free mapping of the arena (paper Sec. 5.4-5.5): the per-UAV detection map (a bank of linear
Kalman filters) and the topological mapper (W channels, UAV stack, brick lines).

    from wall_building.mapping import DetectionMap, Detection, build_arena_map, load_mapping_params
    p = load_mapping_params()                          # config/mapping.yaml
    dm = DetectionMap(p.detection_map, border=arena.border)
    dm.add([Detection(WALL, [x, y, 1.7], heading, length, stamp=t)]); dm.merge()
    amap = build_arena_map(dm.objects(), p, 'uav1', [arena.takeoff_polygon()])
    save_map(amap, 'map.yaml'); amap = load_map('map.yaml')
"""
from .arena_map_io import ArenaMapError, load_map, map_from_dict, map_to_dict, merge_into_arena, save_map
from .detection_map import (BRICK_BLUE, BRICK_GREEN, BRICK_ORANGE, BRICK_RED, BRICK_TYPE_IDS, COLOUR,
                            DEPTH, FUSED, TYPE_OF_COLOUR, WALL, AddResult, Detection, DetectionMap,
                            MapObject)
from .map_types import ArenaMap, BrickLine, MapChannel, MappingError, StackMap
from .params import (BrickTopologyParams, DetectionMapParams, MappingParams, WallTopologyParams,
                     load_mapping_params, params_from_dict, with_changes)
from .topological import MapDiagnostics, build_arena_map

__all__ = ['ArenaMapError', 'load_map', 'map_from_dict', 'map_to_dict', 'merge_into_arena', 'save_map',
           'BRICK_BLUE', 'BRICK_GREEN', 'BRICK_ORANGE', 'BRICK_RED', 'BRICK_TYPE_IDS', 'COLOUR',
           'DEPTH', 'FUSED', 'TYPE_OF_COLOUR', 'WALL', 'AddResult', 'Detection', 'DetectionMap',
           'MapObject', 'ArenaMap', 'BrickLine', 'MapChannel', 'MappingError', 'StackMap',
           'BrickTopologyParams', 'DetectionMapParams', 'MappingParams', 'WallTopologyParams',
           'load_mapping_params', 'params_from_dict', 'with_changes', 'MapDiagnostics',
           'build_arena_map']
