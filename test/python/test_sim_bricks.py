"""Bricks: falling, landing, stacking, the channel stay-or-bounce model and its calibration."""
import math
import os

import numpy as np
import pytest
import yaml

from wall_building.sim.bricks import (BrickField, BrickInit, ChannelGeom, bounce_probability,
                                      line_angle)
from wall_building.sim.geometry import Box, Grid, footprints_overlap

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'environment.yaml')
with open(CONFIG) as f:
    PARAMS = yaml.safe_load(f)
BP = dict(PARAMS['bricks'], gravity=9.81)
DT = 0.005
CH_HEADING = 0.3


def world(bricks, rng_seed=0, channel=True):
    grid = Grid(2.0, 1.0)
    chans = []
    if channel:
        ch = ChannelGeom(0, (0.0, 0.0), CH_HEADING, 4.0, 1.7, 0.24, 0.39, 0.1)
        grid.insert(Box('wall', 'uav_wall_block', (0.0, 0.0, 0.85), CH_HEADING, (4.0, 0.3, 1.7)))
        chans.append(ch)
    return BrickField(bricks, chans, grid, BP, np.random.default_rng(rng_seed))


def run(field, t_max=3.0):
    events, t = [], 0.0
    while t < t_max and field.falling:
        t += DT
        events += field.step(t, DT)
    return events


def in_channel(along, lat, z, heading_err=0.0, colour='RED', bid='b'):
    ch = ChannelGeom(0, (0.0, 0.0), CH_HEADING, 4.0, 1.7, 0.24, 0.39, 0.1)
    x, y = ch.point(along, lat)
    return BrickInit(bid, colour, (x, y, z), CH_HEADING + heading_err)


def drop(field, bid, v=(0.0, 0.0, 0.0)):
    field.release(field.by_id[bid], *v)


def test_release_onto_ground_falls_under_gravity_and_lands():
    f = world([BrickInit('a', 'GREEN', (5.0, 5.0, 2.0), 0.0)], channel=False)
    drop(f, 'a', (1.0, 0.0, 0.0))
    ev, t = [], 0.0
    while f.falling:
        t += DT
        ev += f.step(t, DT)
    b = f.by_id['a']
    assert b.state == 'RESTING' and b.box.cz == pytest.approx(0.1)
    assert t == pytest.approx(math.sqrt(2 * 1.9 / 9.81), abs=0.02)
    assert b.box.cx == pytest.approx(5.0 + 1.0 * t, abs=0.02)        # kept its release velocity
    assert [e.kind for e in ev] == ['BRICK_LANDED'] and ev[0].other == 'a'


def test_release_onto_another_brick_rests_on_its_top():
    f = world([BrickInit('low', 'BLUE', (0.0, 5.0, 0.1), 0.0),
               BrickInit('up', 'RED', (0.2, 5.0, 1.5), 0.5)], channel=False)
    drop(f, 'up')
    run(f)
    up = f.by_id['up']
    assert up.box.cz == pytest.approx(0.3) and up.supported_by is f.by_id['low']
    # taking the lower brick away lets the upper one fall to the ground
    f.take(f.by_id['low'], 'uav1')
    assert up.state == 'FALLING'
    run(f)
    assert up.box.cz == pytest.approx(0.1)


def test_landing_half_over_a_brick_is_pushed_out_never_inside():
    f = world([BrickInit('low', 'RED', (0.0, 5.0, 0.1), 0.0),
               BrickInit('up', 'RED', (0.25, 5.0, 1.0), 0.0)], channel=False)  # centre off it
    drop(f, 'up')
    run(f)
    up, low = f.by_id['up'], f.by_id['low']
    assert up.box.cz == pytest.approx(0.1)
    assert not footprints_overlap(up.box, low.box)
    assert up.box.cx > 0.3 - 1e-6


def test_perfect_release_stays_centred_aligned_layer_1():
    for seed in range(20):
        f = world([in_channel(0.3, 0.0, 2.0)], rng_seed=seed)
        drop(f, 'b')
        ev = run(f)
        b = f.by_id['b']
        assert [e.kind for e in ev] == ['BRICK_ON_WALL']
        assert b.state == 'ON_WALL' and b.layer == 1 and b.channel == 0
        assert b.box.cz == pytest.approx(1.8)
        assert b.along == pytest.approx(2.3)


def test_small_error_that_stays_is_snapped_into_the_channel():
    stayed = 0
    for seed in range(30):
        f = world([in_channel(-1.0, 0.06, 1.95, math.radians(6.0))], rng_seed=seed)
        drop(f, 'b')
        ev = run(f)
        b = f.by_id['b']
        if ev[0].kind == 'BRICK_ON_WALL':
            stayed += 1
            ch = f.channels[0]
            along, lat = ch.local(b.box.cx, b.box.cy)
            assert lat == pytest.approx(0.0, abs=1e-9)
            assert line_angle(b.box.heading, CH_HEADING) == pytest.approx(0.0, abs=1e-9)
        else:
            assert ev[0].kind == 'BRICK_BOUNCED'
    assert 0 < stayed < 30            # the model is random here, both outcomes occur


def test_lateral_offset_0p2_bounces_onto_the_ground_beside_the_wall():
    for seed in range(10):
        f = world([in_channel(0.5, 0.2, 2.0)], rng_seed=seed)
        drop(f, 'b')
        ev = run(f)
        kinds = [e.kind for e in ev]
        assert kinds == ['BRICK_BOUNCED', 'BRICK_LANDED']
        b = f.by_id['b']
        assert b.state == 'RESTING' and b.box.cz == pytest.approx(0.1)
        _, lat = f.channels[0].local(b.box.cx, b.box.cy)
        assert lat > 0.15 + 0.1 - 1e-6                 # on the side it leaned to, off the block
        assert lat < 1.5


def test_bounce_probability_limits():
    ch = ChannelGeom(0, (0.0, 0.0), 0.0, 4.0, 1.7, 0.24, 0.39, 0.1)
    e0, v0 = BP['bounce_overhang_scale'], BP['bounce_speed_scale']
    assert bounce_probability(0.0, 0.0, 2.0, 0.3, 0.2, 1, ch, e0, v0)[0] == 0.0
    assert bounce_probability(0.2, 0.0, 1.0, 0.3, 0.2, 1, ch, e0, v0)[0] == 1.0
    # BLUE 15 deg skewed is wider across than the 0.39 m mouth
    assert bounce_probability(0.0, math.radians(15), 1.0, 1.2, 0.2, 1, ch, e0, v0)[0] == 1.0
    p_low = bounce_probability(0.06, 0.0, 1.0, 0.3, 0.2, 1, ch, e0, v0)[0]
    p_high = bounce_probability(0.06, 0.0, 2.4, 0.3, 0.2, 1, ch, e0, v0)[0]
    p_far = bounce_probability(0.12, 0.0, 1.0, 0.3, 0.2, 1, ch, e0, v0)[0]
    assert 0.0 < p_low < p_high < 1.0 and p_low < p_far
    # on top of a brick (layer 2) there are no wings: any lateral error can tip it off
    assert bounce_probability(0.11, 0.0, 1.0, 0.3, 0.2, 2, ch, e0, v0)[0] == 1.0
    assert bounce_probability(0.04, 0.0, 1.0, 0.3, 0.2, 2, ch, e0, v0)[0] > \
        bounce_probability(0.04, 0.0, 1.0, 0.3, 0.2, 1, ch, e0, v0)[0]


def test_layer_2_on_top_of_layer_1_and_no_third_layer():
    f = world([in_channel(0.0, 0.0, 2.0, bid='l1'), in_channel(0.02, 0.0, 2.3, bid='l2'),
               in_channel(0.0, 0.0, 2.6, bid='l3')])
    for bid in ('l1', 'l2', 'l3'):
        drop(f, bid)
        run(f)
    l1, l2, l3 = (f.by_id[i] for i in ('l1', 'l2', 'l3'))
    assert (l1.state, l1.layer, l1.box.cz) == ('ON_WALL', 1, pytest.approx(1.8))
    assert (l2.state, l2.layer, l2.box.cz) == ('ON_WALL', 2, pytest.approx(2.0))
    assert l2.supported_by is l1
    assert l3.state == 'RESTING' and l3.box.cz == pytest.approx(0.1)      # bounced off


def test_slides_to_the_free_position_next_to_its_neighbour():
    f = world([in_channel(0.0, 0.0, 2.0, bid='a'), in_channel(0.25, 0.0, 2.0, bid='b')])
    drop(f, 'a')
    run(f)
    drop(f, 'b')
    ev = run(f)
    a, b = f.by_id['a'], f.by_id['b']
    assert ev[0].kind == 'BRICK_ON_WALL' and b.layer == 1
    assert b.along - a.along == pytest.approx(0.30, abs=0.005)
    assert not footprints_overlap(a.box, b.box)


def test_released_beside_the_wall_falls_to_the_ground():
    f = world([in_channel(0.0, 0.8, 3.0)])
    drop(f, 'b')
    ev = run(f)
    assert [e.kind for e in ev] == ['BRICK_LANDED'] and f.by_id['b'].box.cz == pytest.approx(0.1)


def calibration_trials(colour, n, rng_seed):
    """Monte Carlo of the calibration distribution (config/environment.yaml bricks section)."""
    rng = np.random.default_rng(rng_seed + 1000)
    bounced = 0
    for i in range(n):
        lat, psi = rng.normal(0.0, 0.08), rng.normal(0.0, math.radians(8.0))
        h = rng.uniform(0.05, 0.3)
        f = world([in_channel(rng.uniform(-1.5, 1.5), lat, 1.7 + h + 0.1, psi, colour)],
                  rng_seed=rng_seed * 100000 + i)
        drop(f, 'b')
        ev = run(f)
        bounced += ev[0].kind == 'BRICK_BOUNCED'
    return bounced / n


def test_calibrated_bounce_fraction_is_around_the_papers_7_of_17():
    red = calibration_trials('RED', 330, 1)
    green = calibration_trials('GREEN', 180, 2)
    mix = (11 * red + 6 * green) / 17.0
    assert 0.32 <= mix <= 0.52, (red, green, mix)
    assert red < green                       # longer bricks bounce more (paper: 4/11 vs 3/6)


def test_same_seed_same_outcomes():
    def outcomes(seed):
        out = []
        for k in range(15):
            f = world([in_channel(0.0, 0.03 * (k % 5), 2.0, math.radians(k), 'GREEN')],
                      rng_seed=seed * 100 + k)
            drop(f, 'b')
            run(f)
            b = f.by_id['b']
            out.append((b.state, round(b.box.cx, 9), round(b.box.cy, 9), round(b.box.heading, 9)))
        return out
    assert outcomes(3) == outcomes(3)
    assert outcomes(3) != outcomes(4)


def test_fast_fall_from_high_above_is_still_captured_by_the_channel():
    f = world([in_channel(0.0, 0.0, 15.0)])
    drop(f, 'b', (0.0, 0.0, -40.0))                 # ~43 m/s at the wall: 0.21 m per step,
    #                                                 more than the 0.15 m entry window
    ev = run(f)
    b = f.by_id['b']
    assert [e.kind for e in ev] == ['BRICK_ON_WALL']  # perfectly aligned: stays
    assert b.box.cz == pytest.approx(1.8)


def w_joint():
    """The canonical W joint: the end of channel 0 is the start of channel 1, at 90 deg (channel 1
    runs to channel 0's left).  (chans, grid, h0, h1)."""
    h0, h1 = -math.pi / 4, math.pi / 4
    joint = np.array([0.0, 0.0])
    c0 = joint - 2.0 * np.array([math.cos(h0), math.sin(h0)])
    c1 = joint + 2.0 * np.array([math.cos(h1), math.sin(h1)])
    grid = Grid(2.0, 1.0)
    chans = [ChannelGeom(0, c0, h0, 4.0, 1.7, 0.24, 0.39, 0.1),
             ChannelGeom(1, c1, h1, 4.0, 1.7, 0.24, 0.39, 0.1)]
    for ch, c, h in zip(chans, (c0, c1), (h0, h1)):
        grid.insert(Box('wall_%d' % ch.index, 'uav_wall_block', (c[0], c[1], 0.85), h,
                        (4.0, 0.3, 1.7)))
    return chans, grid, h0, h1


@pytest.mark.parametrize('lat', [-0.01, 0.0, 0.01])
def test_a_brick_at_the_start_of_the_next_channel_of_a_w_joint_stays_in_that_channel(lat):
    # a RED brick at slot 0 of channel 1 (centre 0.2 m from the joint) lies within channel 0's
    # end rectangle too; it must enter channel 1 whichever side of channel 1's axis its centre is on
    chans, grid, h0, h1 = w_joint()
    x, y = chans[1].point(-2.0 + 0.2, lat)
    f = BrickField([BrickInit('b', 'RED', (x, y, 2.1), h1)], chans, grid, BP,
                   np.random.default_rng(0))
    drop(f, 'b')
    ev = run(f)
    b = f.by_id['b']
    assert (b.state, b.channel, b.layer) == ('ON_WALL', 1, 1), [e.text for e in ev]
    assert b.along == pytest.approx(0.2, abs=0.02)


@pytest.mark.parametrize('lat', [0.06, 0.08])
def test_a_brick_at_the_end_of_a_channel_is_judged_in_its_own_channel_at_a_w_joint(lat):
    # full trial seed 5 (session 14): REDs let go at channel 1's last slot (3.8 m, 0.04-0.08 m
    # toward channel 2, aligned with channel 1) were judged against channel 2, whose slot-0 brick
    # raised its entry height: "centre 0.2 m off the axis", a certain bounce, three times.  A
    # brick is judged in the channel it lies along before a perpendicular one.
    chans, grid, h0, h1 = w_joint()
    x1, y1 = chans[1].point(-2.0 + 0.2, 0.0)
    x0, y0 = chans[0].point(2.0 - 0.2, lat)
    f = BrickField([BrickInit('first', 'RED', (x1, y1, 2.1), h1),
                    BrickInit('last', 'RED', (x0, y0, 2.1), h0 + 0.01)], chans, grid, BP,
                   np.random.default_rng(0))
    drop(f, 'first')
    run(f)
    assert (f.by_id['first'].state, f.by_id['first'].channel) == ('ON_WALL', 1)
    drop(f, 'last')
    ev = [e for e in run(f) if e.other == 'last' and e.kind in ('BRICK_ON_WALL', 'BRICK_BOUNCED')]
    assert ev and ev[0].value == 0.0, [(e.kind, e.text) for e in ev]
