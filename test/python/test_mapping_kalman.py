"""LKF primitives of the detection map: angle wrapping, pi-ambiguous headings, the filter itself,
and the mapping parameters file."""
import math
import re

import numpy as np
import pytest

from wall_building.mapping import load_mapping_params, params_from_dict, with_changes
from wall_building.mapping.kalman import (ANGLE, AXIAL, LinearKalman, axial_diff, axial_mean,
                                          axial_median, weighted_state_mean, wrap_angle, wrap_axial)
from wall_building.mapping.params import CONFIG_FILE, SECTIONS

D = math.radians


def test_wrap_angle_and_axial_ranges():
    assert wrap_angle(math.pi) == pytest.approx(-math.pi)
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap_axial(D(100)) == pytest.approx(D(-80))
    assert wrap_axial(D(-91)) == pytest.approx(D(89))
    a = np.array([D(179), D(-181), D(270)])
    assert np.allclose(wrap_axial(a), [D(-1), D(-1), D(-90)])


def test_axial_diff_treats_half_turns_as_equal():
    assert axial_diff(D(10), D(190)) == pytest.approx(0.0, abs=1e-12)
    assert axial_diff(D(89), D(-89)) == pytest.approx(D(2))
    assert axial_diff(D(0), D(90)) == pytest.approx(D(90))


def test_axial_mean_across_the_wrap_is_not_zero():
    # +89 and -89 deg are 2 deg apart as lines: the mean is 90 deg, not 0
    assert axial_diff(axial_mean([D(89), D(-89)]), D(90)) < 1e-9
    assert axial_mean([D(10), D(20)], [3, 1]) == pytest.approx(D(12.5), abs=D(0.1))
    with pytest.raises(ValueError):
        axial_mean([D(0), D(90)])            # perpendicular lines: no mean
    with pytest.raises(ValueError):
        axial_mean([])


def test_axial_median_ignores_turned_outliers():
    hs = [D(88), D(-89), D(90), D(87), D(0), D(-88)]   # one detection turned by 90 deg
    assert axial_diff(axial_median(hs), D(89.5)) < D(1.5)


def test_kalman_converges_to_mean_and_wraps_axial_innovation():
    kf = LinearKalman([0.0, 0.0, D(89)], np.diag([1.0, 1.0, 0.1]), (None, None, AXIAL), [0, 0, 0])
    rng = np.random.default_rng(3)
    zs = []
    for _ in range(200):
        z = np.array([1.0, -2.0, D(-89)]) + rng.normal(0, [0.1, 0.1, 0.0])
        zs.append(z)
        kf.correct(z, [0.01, 0.01, 0.01])
    assert kf.x[:2] == pytest.approx(np.mean(zs, axis=0)[:2], abs=0.02)
    assert axial_diff(kf.x[2], D(-89)) < D(0.1)    # went through +90, never through 0
    assert -math.pi / 2 <= kf.x[2] < math.pi / 2
    assert np.allclose(kf.P, kf.P.T) and np.all(np.linalg.eigvalsh(kf.P) > 0)


def test_kalman_directed_angle_wraps_at_pi():
    kf = LinearKalman([D(179)], [[0.1]], (ANGLE,), [0.0])
    y = kf.correct([D(-179)], [0.1])
    assert y[0] == pytest.approx(D(2))
    assert abs(wrap_angle(kf.x[0] - D(180))) < D(0.01)


def test_kalman_partial_update_and_predict():
    kf = LinearKalman([0.0, 0.0], np.eye(2), (None, None), [0.5, 0.0], t=1.0)
    kf.correct([2.0], [1.0], idx=[1])
    assert kf.x[0] == 0.0 and kf.x[1] == pytest.approx(1.0)
    p00 = kf.P[0, 0]
    kf.predict(3.0)
    assert kf.P[0, 0] == pytest.approx(p00 + 1.0) and kf.t == 3.0
    kf.predict(2.0)                              # out of order: no change
    assert kf.P[0, 0] == pytest.approx(p00 + 1.0)
    with pytest.raises(ValueError):
        LinearKalman([float('nan')], [[1.0]], (None,), [0.0])


def test_weighted_state_mean_kinds():
    x = weighted_state_mean([[0.0, D(179), D(89)], [1.0, D(-179), D(-89)]], [1, 3], (None, ANGLE, AXIAL))
    assert x[0] == pytest.approx(0.75)
    assert abs(wrap_angle(x[1] - D(-179.5))) < D(0.1)
    assert axial_diff(x[2], D(-89.5)) < D(0.1)


# --- parameters ------------------------------------------------------------------------------

def test_config_file_loads_and_documents_every_key():
    p = load_mapping_params()
    assert p.detection_map.other_target_radius == 5.0            # Sec. 5.4
    assert (p.detection_map.wall_height_min, p.detection_map.wall_height_max) == (1.0, 2.3)
    assert p.bricks.min_corrections == 6 and p.bricks.keep_distance == 6.0
    assert p.bricks.median_outlier_distance == 8.0 and p.bricks.median_max_iterations == 10
    assert p.walls.median_outlier_distance == 10.0 and p.walls.cluster_distance == 3.0
    assert p.walls.cluster_heading == 0.5 and p.walls.intersection_max_distance == 6.0
    assert p.walls.intersection_min_angle == 0.7 and p.walls.min_corrections == 1
    with open(CONFIG_FILE) as f:
        lines = [ln for ln in f if re.match(r'^  [a-z_]+:\s*\S', ln)]
    assert len(lines) == sum(len(cls.__dataclass_fields__) for _, cls in SECTIONS)
    for ln in lines:
        assert re.search(r'#\s*\[[^\]]+\]', ln), 'no [unit] comment: ' + ln
        assert re.search(r'Sec\. \d|project|issue', ln), 'no source: ' + ln


def _raw():
    import yaml
    with open(CONFIG_FILE) as f:
        return yaml.safe_load(f)


@pytest.mark.parametrize('section,key,value,match', [
    ('bricks', 'min_corrections', 2.5, 'integer'),
    ('walls', 'cluster_heading', 4.0, r'not in \[0.01'),
    ('detection_map', 'ban_radius', True, 'expected a number'),
    ('detection_map', 'wall_height_min', 3.0, 'below wall_height_max'),
])
def test_params_reject_bad_values_naming_the_key(section, key, value, match):
    d = _raw()
    d[section][key] = value
    with pytest.raises(ValueError, match=match) as e:
        params_from_dict(d)
    assert '%s.%s' % (section, key) in str(e.value)


def test_params_reject_missing_and_unknown_keys():
    d = _raw()
    del d['walls']['cluster_distance']
    with pytest.raises(ValueError, match=r'walls.cluster_distance: missing'):
        params_from_dict(d)
    d = _raw()
    d['bricks']['min_corection'] = 6
    with pytest.raises(ValueError, match='min_corection: unknown'):
        params_from_dict(d)


def test_with_changes_copies():
    p = load_mapping_params()
    q = with_changes(p, bricks={'min_bricks': 3})
    assert q.bricks.min_bricks == 3 and p.bricks.min_bricks == 10
