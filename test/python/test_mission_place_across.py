"""ALIGN when the map is off the wall (the scan's GPS frame has drifted): across the channel
it centres over the detected wall, and it looks across when no wall is in view at all."""
import dataclasses
import math

import pytest

from mission_plant import SimPort, airborne, make_context, visited, with_plan
from test_mission_placing import (arena, assert_placed_or_rightly_judged,  # noqa: F401 (fixture)
                                  held_brick, released_at)
from wall_building.mission.grasping import grasping_machine
from wall_building.mission.placing import placing_machine


def place_with_map_off_across(arena, seed, off, off_along=0.0, **faults):
    """One grasp and placing with the planned place ``off`` [m] across the channel from the wall
    (and ``off_along`` [m] along it) and the plant's ``faults``: (port, lateral [m] of the released
    brick); no DISCARD."""
    port = SimPort(arena, 'uav1', seed=seed, time_limit=300.0)
    for k, v in faults.items():
        setattr(port, k, v)
    ctx = with_plan(make_context(port))
    it = ctx.item
    n = (-math.sin(it.place_heading), math.cos(it.place_heading))
    u = (math.cos(it.place_heading), math.sin(it.place_heading))
    ctx.item = dataclasses.replace(it, place=(it.place[0] + off * n[0] + off_along * u[0],
                                              it.place[1] + off * n[1] + off_along * u[1],
                                              it.place[2]))
    return port, grasp_and_place(port, ctx)[1]


def grasp_and_place(port, ctx):
    """One grasp and the placing of ctx.item: (along, lateral) [m] of the released brick; no
    DISCARD, the release check right."""
    airborne(port)
    assert grasping_machine(ctx).execute() == 'grasped'
    bid = held_brick(port)
    out = placing_machine(ctx).execute()
    assert 'S12_PLACING/DISCARD' not in visited(ctx)
    assert_placed_or_rightly_judged(port, ctx, bid, out)
    return released_at(port, ctx, bid)


@pytest.mark.parametrize('seed', [11, 12])
def test_align_centres_over_the_detected_wall_when_the_map_is_off_across_it(arena, seed):
    """ROS trial seed 31 (session 7): the map in the scan's GPS frame 0.4 m across the channel from
    where the wall now is; the D435's 58 deg axis across the channel put the wall at the image's
    edge, where no spot was complete, and ALIGN searched along the mapped line until it timed out.
    The detections (incomplete ones too) show the wall's axis: ALIGN moves onto it."""
    _, lat = place_with_map_off_across(arena, seed, 0.45, edge_view=True)
    assert abs(lat) < 0.12          # over the channel's axis, not 0.45 m off (bench_placing: max 0.11 m)


@pytest.mark.parametrize('seed', [11, 13])   # (seed 12's GPS error brings the wall into view)
def test_align_looks_across_the_channel_when_no_wall_is_in_view(arena, seed):
    """Full trial seed 1 (session 11): the map 0.5-1.1 m across the channel from where the wall
    now was (uav1's GPS frame had drifted since its scan); with the wall beside the depth image no
    place detection came, ALIGN searched along the mapped line only, and twice the BLUE brick was
    let go beside the wall.  With no place detection at all, the search looks across first."""
    port, lat = place_with_map_off_across(arena, seed, 1.0, edge_view=True, out_of_view=True)
    assert abs(lat) < 0.12
    # (the search's own line: 'across the channel' alone also matched the release's log line)
    assert any('across the channel from the planned place' in t for _, _, t in port.log)


@pytest.mark.parametrize('seed', [11, 12])
def test_align_looks_along_the_channel_when_looking_across_found_nothing(arena, seed):
    """Full trial seed 2 (session 12): uav3's map 1.1 m short of channel 2's start (and 0.6 m
    across): from the view point the depth camera saw only the ground before the channel, no place
    detection came, the search across found nothing, and after the re-alignment it searched across
    again: the BLUE brick was let go beside the wall twice.  The re-alignment searches along."""
    port, lat = place_with_map_off_across(arena, seed, 0.3, off_along=-1.1, out_of_view=True)
    assert abs(lat) < 0.12
    assert any('along the channel' in t for _, _, t in port.log)


@pytest.mark.parametrize('seed', [11, 12])
def test_align_is_not_drawn_back_to_the_channels_start_when_the_row_runs_beyond_the_view(arena, seed):
    """Full trial seed 2 (session 12): four bricks on channel 0 up to 2.6 m, uav1 with the next RED
    and its map 1 m short: no free wall in view, the detector published the wall's leftmost
    visible point, the channel's start, as an incomplete spot, ALIGN took it for the free wall's
    left end behind the body (move left) and flew back to it; twice the brick was let go there,
    onto the first brick.  With no free stretch in view the search looks farther on."""
    from wall_building.sim.world import World
    ctx0 = with_plan(make_context(SimPort(arena, 'uav1', seed=seed)))
    row = sorted((o for o in ctx0.plan.items if o.channel == ctx0.item.channel and o.layer == 1),
                 key=lambda o: o.slot)
    ch0 = ctx0.port.env.channels[ctx0.item.channel]
    ids = {'RED': iter(['uav_R_23', 'uav_R_22']), 'GREEN': iter(['uav_G_11']), 'BLUE': iter(['uav_B_05'])}
    wall = [{'id': next(ids[o.colour]), 'channel': ch0.index, 'layer': 1,
             'along': ch0.local(*o.place[:2])[0] + ch0.half} for o in row[:4]]
    port = SimPort(arena, 'uav1', seed=seed, time_limit=300.0,
                   world=World(arena, ['uav1'], seed=seed, wall_bricks=wall))
    port.start_when_full = True
    ctx = with_plan(make_context(port))
    for o in row[:4]:
        ctx.plan_state.report_place(o.id, True)
    ctx.item = ctx.plan_state.next_item(port.now())
    assert ctx.item.id == row[4].id
    it = ctx.item
    u = (math.cos(it.place_heading), math.sin(it.place_heading))
    ctx.item = dataclasses.replace(it, place=(it.place[0] - 1.0 * u[0], it.place[1] - 1.0 * u[1], it.place[2]))
    along = grasp_and_place(port, ctx)[0]
    own = ch0.local(*it.place[:2])[0] + ch0.half
    assert along == pytest.approx(own - 0.01, abs=0.1)     # its slot (aim_gap 0.04), not the start


@pytest.mark.parametrize('seed', [11, 12])
def test_complete_spots_seen_from_aside_do_not_set_the_place_along(arena, seed):
    """Full trial seed 4 (session 13, replayed with replay_place_view.py): uav3, 0.28 m beside
    channel 2 while ALIGN brought it over the axis, saw complete spots 0.29 m too far along (the row
    and the carried brick shadow the cross-sections); ALIGN settled on them, the RED landed 0.23 m
    past its slot and the rest of the row followed it.  Complete spots count along only with the
    body over their axis (place.spot_body_gate)."""
    port = SimPort(arena, 'uav1', seed=seed, time_limit=300.0)
    port.aside_creep = 0.3
    ctx = with_plan(make_context(port))
    it = ctx.item
    n = (-math.sin(it.place_heading), math.cos(it.place_heading))
    ctx.item = dataclasses.replace(it, place=(it.place[0] + 0.4 * n[0], it.place[1] + 0.4 * n[1], it.place[2]))
    ch = port.env.channels[it.channel]
    own = ch.local(*it.place[:2])[0] + ch.half
    along, lat = grasp_and_place(port, ctx)
    assert abs(along - own) < 0.1, (along, own)
    assert abs(lat) < 0.12
