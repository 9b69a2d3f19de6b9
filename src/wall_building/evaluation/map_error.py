"""Error of a topological map (a dict in the map-file format of mapping.arena_map_io) against the
arena's ground truth, for the trial report: mapping.evaluation.evaluate_map (the one definition
of the map errors, also used by evaluate_mapping) on the parsed map, as a JSON-ready dict.
Metres and radians; a malformed map gives {'map_ok': False, 'failure': why, ...}."""
from wall_building.mapping.arena_map_io import ArenaMapError, map_from_dict
from wall_building.mapping.evaluation import evaluate_map, failed_evaluation


def map_error(amap, arena, offset=None):
    """evaluate_map(map_from_dict(amap), arena, offset).to_dict(), with the source UAV and stamp
    of the map; a map that does not parse is a failed evaluation naming its problems."""
    try:
        parsed = map_from_dict(amap)
    except ArenaMapError as e:
        ev = failed_evaluation(arena, 'malformed map: %s' % e)
    else:
        ev = evaluate_map(parsed, arena, offset)
    out = {'source_uav': amap.get('source_uav', '') if isinstance(amap, dict) else '',
           'stamp': amap.get('stamp') if isinstance(amap, dict) else None}
    out.update(ev.to_dict())
    return out
