"""Parameters of the detection map and the topological mapper, with units and valid ranges.

The values live in one place, ``config/mapping.yaml`` (each with the paper section it comes from);
this module only declares each parameter's unit and range and validates a parsed mapping::

    params = load_mapping_params()                   # config/mapping.yaml of the package
    params.detection_map.other_target_radius          # 5.0 [m]
    p = params_from_dict(yaml_dict)                   # ValueError naming the first bad key
"""
from dataclasses import dataclass, field, fields, replace
import math
import os

import yaml

CONFIG_FILE = os.path.normpath(os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config',
                                            'mapping.yaml'))


def _p(unit, lo, hi, kind=float):
    """Field metadata: unit string, inclusive range [lo, hi], python type (float, int or bool)."""
    return field(metadata={'unit': unit, 'lo': lo, 'hi': hi, 'kind': kind})


@dataclass(frozen=True)
class DetectionMapParams:
    """Detection map: preconditions, association gates, noise and merging (paper Sec. 5.4)."""
    other_target_radius: float = _p('m', 0.0, 50.0)
    other_target_timeout: float = _p('s', 0.0, 600.0)
    border_margin: float = _p('m', -10.0, 10.0)
    ban_radius: float = _p('m', 0.0, 5.0)
    wall_height_min: float = _p('m', 0.0, 10.0)
    wall_height_max: float = _p('m', 0.0, 10.0)
    brick_gate_xy: float = _p('m', 0.01, 5.0)
    brick_gate_z: float = _p('m', 0.01, 5.0)
    brick_heading_gate: float = _p('rad', 0.0, math.pi / 2)
    wall_gate_lateral: float = _p('m', 0.01, 5.0)
    wall_gate_heading: float = _p('rad', 0.01, math.pi / 2)
    wall_min_overlap: float = _p('-', 0.0, 1.0)
    wall_max_length: float = _p('m', 0.1, 50.0)
    brick_sigma_xy: float = _p('m', 1e-3, 10.0)
    brick_sigma_z: float = _p('m', 1e-3, 10.0)
    brick_sigma_heading: float = _p('rad', 1e-3, 3.2)
    wall_sigma_xy: float = _p('m', 1e-3, 10.0)
    wall_sigma_z: float = _p('m', 1e-3, 10.0)
    wall_sigma_heading: float = _p('rad', 1e-3, 3.2)
    wall_sigma_length: float = _p('m', 1e-3, 10.0)
    min_weight: float = _p('-', 1e-3, 1.0)
    process_noise_xy: float = _p('m^2/s', 0.0, 10.0)
    process_noise_z: float = _p('m^2/s', 0.0, 10.0)
    process_noise_heading: float = _p('rad^2/s', 0.0, 10.0)
    process_noise_length: float = _p('m^2/s', 0.0, 10.0)
    merge_period: float = _p('s', 0.0, 600.0)
    brick_merge_distance: float = _p('m', 0.0, 5.0)
    brick_merge_dz: float = _p('m', 0.0, 5.0)
    max_hypotheses: int = _p('-', 10, 1000000, int)


@dataclass(frozen=True)
class BrickTopologyParams:
    """Brick part of the topological mapper (paper Sec. 5.5 and 8.1)."""
    min_corrections: int = _p('-', 0, 100000, int)
    same_brick_distance: float = _p('m', 0.0, 5.0)
    max_height: float = _p('m', 0.0, 10.0)
    wall_clearance: float = _p('m', 0.0, 20.0)
    exclusion_margin: float = _p('m', 0.0, 20.0)
    min_bricks: int = _p('-', 3, 100000, int)
    keep_distance: float = _p('m', 0.1, 100.0)
    median_outlier_distance: float = _p('m', 0.1, 100.0)
    median_max_iterations: int = _p('-', 1, 1000, int)
    median_tolerance: float = _p('m', 1e-6, 10.0)
    stack_size_ratio: float = _p('-', 1.0, 100.0)
    stack_layout_margin: float = _p('-', 0.0, 2.0)
    stack_colour_margin: float = _p('nats', 0.0, 5.0)
    stack_cue_min_bricks: int = _p('-', 1, 1000, int)
    stack_layout_weight: float = _p('-', 0.0, 10.0)
    min_stack_gap: float = _p('m', 0.0, 50.0)
    stack_size_tolerance: float = _p('m', 0.0, 50.0)
    stack_pad: float = _p('m', 0.0, 5.0)
    row_gap: float = _p('m', 0.01, 5.0)
    row_sigma: float = _p('m', 0.01, 5.0)
    row_label_error: float = _p('-', 0.001, 0.75)
    row_max_shift: float = _p('m', 0.0, 10.0)
    row_flip_margin: float = _p('nats', 0.0, 1000.0)
    min_line_bricks: int = _p('-', 1, 1000, int)
    gmm_seed: int = _p('-', 0, 2 ** 31 - 1, int)
    gmm_inits: int = _p('-', 1, 100, int)


@dataclass(frozen=True)
class WallTopologyParams:
    """Wall part of the topological mapper (paper Sec. 5.5)."""
    min_corrections: int = _p('-', 0, 100000, int)
    median_outlier_distance: float = _p('m', 0.1, 100.0)
    median_max_iterations: int = _p('-', 1, 1000, int)
    median_tolerance: float = _p('m', 1e-6, 10.0)
    cluster_distance: float = _p('m', 0.1, 50.0)
    cluster_heading: float = _p('rad', 0.01, math.pi / 2)
    intersection_max_distance: float = _p('m', 0.1, 100.0)
    intersection_min_angle: float = _p('rad', 0.0, math.pi / 2)
    length_tolerance: float = _p('m', 0.0, 10.0)
    weak_cluster_ratio: float = _p('-', 0.0, 1.0)
    fallback_min_corrections: int = _p('-', 0, 100000, int)


@dataclass(frozen=True)
class MappingParams:
    detection_map: DetectionMapParams
    bricks: BrickTopologyParams
    walls: WallTopologyParams


SECTIONS = (('detection_map', DetectionMapParams), ('bricks', BrickTopologyParams),
            ('walls', WallTopologyParams))


def section_from_dict(cls, d, where):
    """An instance of a parameter dataclass from a dict; ValueError '<where>.<key>: ...' on a
    missing, unknown, mistyped or out-of-range key."""
    if not isinstance(d, dict):
        raise ValueError('%s: expected a mapping, got %r' % (where, type(d).__name__))
    names = [f.name for f in fields(cls)]
    unknown = sorted(set(d) - set(names))
    if unknown:
        raise ValueError('%s.%s: unknown parameter (expected one of %s)'
                         % (where, unknown[0], ', '.join(names)))
    out = {}
    for f in fields(cls):
        m, key = f.metadata, '%s.%s' % (where, f.name)
        if f.name not in d:
            raise ValueError('%s: missing (%s in [%g, %g])' % (key, m['unit'], m['lo'], m['hi']))
        v = d[f.name]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError('%s: expected a number [%s], got %r' % (key, m['unit'], v))
        if m['kind'] is int and float(v) != int(v):
            raise ValueError('%s: expected an integer, got %r' % (key, v))
        v = m['kind'](v)
        if not math.isfinite(v) or not m['lo'] <= v <= m['hi']:
            raise ValueError('%s: %r [%s] not in [%g, %g]' % (key, v, m['unit'], m['lo'], m['hi']))
        out[f.name] = v
    obj = cls(**out)
    if cls is DetectionMapParams and obj.wall_height_min >= obj.wall_height_max:
        raise ValueError('%s.wall_height_min: %g m must be below wall_height_max %g m'
                         % (where, obj.wall_height_min, obj.wall_height_max))
    return obj


def params_from_dict(d, where='mapping'):
    """MappingParams from a dict with the sections detection_map, bricks and walls."""
    if not isinstance(d, dict):
        raise ValueError('%s: expected a mapping with %s' % (where, ', '.join(s for s, _ in SECTIONS)))
    extra = sorted(set(d) - {s for s, _ in SECTIONS})
    if extra:
        raise ValueError('%s.%s: unknown section' % (where, extra[0]))
    return MappingParams(**{s: section_from_dict(cls, d.get(s), '%s.%s' % (where, s))
                            for s, cls in SECTIONS})


def load_mapping_params(path=None, overrides=None):
    """MappingParams from a YAML file (default config/mapping.yaml), then per-section overrides
    {'bricks': {'min_corrections': 3}, ...}.  Raises ValueError naming the file and key."""
    path = path or CONFIG_FILE
    try:
        with open(path) as f:
            d = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise ValueError('%s: cannot read: %s' % (path, e)) from e
    if overrides:
        d = {k: dict(v) for k, v in d.items()} if isinstance(d, dict) else d
        for sec, vals in overrides.items():
            if not isinstance(d, dict) or sec not in d:
                raise ValueError('%s: unknown section %r in overrides' % (path, sec))
            d[sec].update(vals)
    return params_from_dict(d, os.path.basename(path))


def with_changes(params, **sections):
    """Copy of MappingParams with some fields changed: with_changes(p, bricks={'min_bricks': 5})."""
    return replace(params, **{s: replace(getattr(params, s), **v) for s, v in sections.items()})
