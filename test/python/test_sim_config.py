"""config/sim.yaml parses and validates; bad values are refused naming the key."""
import copy

import pytest

from wall_building.sim.config import load_yaml, validate_sim_params


def test_shipped_sim_config_is_valid():
    p = validate_sim_params(load_yaml('sim.yaml'))
    assert p['physics_dt'] == pytest.approx(0.005)
    assert p['uav_names'] == ['uav1', 'uav2', 'uav3']
    assert all(r <= 1.0 / p['physics_dt'] for r in p['rates'].values())


@pytest.mark.parametrize('path,value,key', [
    (('physics_dt',), 0.0, 'physics_dt'),
    (('physics_dt',), float('nan'), 'physics_dt'),
    (('max_real_time_factor',), -1, 'max_real_time_factor'),
    (('uav_names',), [], 'uav_names'),
    (('uav_names',), ['uav1', 'uav1'], 'uav_names'),
    (('rates', 'odom'), 1000.0, 'rates.odom'),
    (('rates', 'imu'), 'fast', 'rates.imu'),
])
def test_bad_values_name_the_key(path, value, key):
    p = copy.deepcopy(load_yaml('sim.yaml'))
    d = p
    for k in path[:-1]:
        d = d[k]
    d[path[-1]] = value
    with pytest.raises(ValueError, match=key.replace('.', r'\.')):
        validate_sim_params(p)


def test_missing_file_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match='cannot read'):
        load_yaml('nope.yaml', str(tmp_path))
