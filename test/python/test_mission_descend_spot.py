"""DESCEND's place spot (mission/place_rules.DescendSpot), on recorded and constructed spots: along
the channel the median of the recent complete spots near ALIGN's, across it the low-pass."""
import math

import pytest

from wall_building.mission.place_rules import DescendSpot, filter_spot

# Full trial seed 1 (session 11, its bag), uav3 over the empty channel 2 at the W joint,
# DESCEND from ALIGN's spot at 258.7 s until the body went below spot_min_height (3.5 s later):
# (s since ALIGN, along, across) [m] of each complete place spot in the placing frame (FrameWatch
# rebuilt from the GPS and optic-flow estimates), the channel along +x.  The right spot lay at
# -0.79 along; from 2.0 s on a third of the spots crept to -0.71 ... -0.39 (the start of the free
# stretch misread with the joint under the carried brick).
JOINT = [
    (0.00, -0.763, -0.082), (0.02, -0.756, -0.103), (0.05, -0.774, -0.084), (0.10, -0.752, -0.068),
    (0.11, -0.777, -0.072), (0.15, -0.763, -0.064), (1.72, -0.837, -0.054), (1.74, -0.815, -0.033),
    (1.78, -0.833, -0.051), (1.81, -0.825, -0.065), (1.84, -0.821, -0.035), (1.88, -0.784, -0.045),
    (1.92, -0.819, -0.040), (1.94, -0.792, -0.052), (1.98, -0.760, -0.037), (2.04, -0.707, -0.036),
    (2.04, -0.707, -0.045), (2.07, -0.717, -0.051), (2.11, -0.708, -0.037), (2.14, -0.696, -0.044),
    (2.18, -0.665, -0.058), (2.20, -0.705, -0.019), (2.25, -0.596, -0.076), (2.29, -0.635, -0.052),
    (2.31, -0.611, -0.056), (2.34, -0.610, -0.025), (2.37, -0.632, -0.038), (2.43, -0.639, -0.058),
    (2.44, -0.811, -0.052), (2.48, -0.838, -0.045), (2.50, -0.825, -0.067), (2.55, -0.573, -0.065),
    (2.58, -0.804, -0.060), (2.62, -0.617, -0.012), (2.64, -0.801, -0.032), (2.68, -0.794, -0.040),
    (2.72, -0.764, -0.023), (2.74, -0.760, -0.038), (2.78, -0.789, -0.024), (2.81, -0.806, -0.048),
    (2.85, -0.782, -0.062), (2.88, -0.793, -0.036), (2.92, -0.809, -0.041), (2.94, -0.554, -0.026),
    (2.98, -0.549, -0.038), (3.03, -0.805, -0.039), (3.05, -0.779, -0.029), (3.08, -0.782, -0.029),
    (3.11, -0.809, -0.028), (3.15, -0.491, -0.023), (3.18, -0.547, -0.018), (3.22, -0.824, -0.010),
    (3.24, -0.828, -0.034), (3.28, -0.827, -0.015), (3.31, -0.770, -0.018), (3.34, -0.457, -0.010),
    (3.38, -0.530, -0.006), (3.41, -0.581, -0.021), (3.44, -1.033, -0.042), (3.48, -0.799, -0.012),
]
ALIGNED = (-0.76, -0.07)          # ALIGN's median spot
RIGHT = -0.79                     # along [m]: where the many right spots lay


def descend(spots, **kw):
    est = DescendSpot(ALIGNED, 0.0, 0.1, 0.1, 2.0, 3, **kw)
    for t, a, l in spots:
        m = est.add(t, (a, l), True)
    return m


def test_a_run_of_spots_creeping_along_does_not_carry_the_spot_with_it():
    """The mean moved +0.07 m with the creeping spots (the low-pass gated around itself: +0.25 m on
    this record) and the first brick landed 0.17 m off its slot, the row after it off the pattern."""
    m = descend(JOINT)
    assert m[0] == pytest.approx(RIGHT, abs=0.03)
    old = list(ALIGNED)                # the low-pass DESCEND used before (session 11)
    for _, a, l in JOINT:
        old = filter_spot(old, (a, l), True, 0.0, 0.1, along_ok=math.hypot(a - old[0], l - old[1]) < 0.1)
    assert old[0] - RIGHT > 0.15       # what the record did to it


def test_along_it_follows_the_placing_frames_drift_within_the_spread_only():
    """The optic flow's bias moves the spot a few cm between ALIGN and the release: followed; a
    spot beyond align_spread of ALIGN's is not used along; fewer than min_spots: it stays."""
    m = descend([(0.1 * i, ALIGNED[0] + 0.04, ALIGNED[1]) for i in range(10)])
    assert m[0] == pytest.approx(ALIGNED[0] + 0.04, abs=1e-9)
    m = descend([(0.1 * i, ALIGNED[0] + 0.3, ALIGNED[1]) for i in range(10)])
    assert m[0] == pytest.approx(ALIGNED[0], abs=1e-9)
    m = descend([(0.0, ALIGNED[0] + 0.04, ALIGNED[1]), (0.1, ALIGNED[0] + 0.04, ALIGNED[1])])
    assert m[0] == pytest.approx(ALIGNED[0], abs=1e-9)
    # only the last window counts: old spots leave it
    est = DescendSpot(ALIGNED, 0.0, 0.1, 0.1, 2.0, 3)
    for i in range(5):
        est.add(0.1 * i, (ALIGNED[0] - 0.05, ALIGNED[1]), True)
    for i in range(10):
        m = est.add(3.0 + 0.1 * i, (ALIGNED[0] + 0.05, ALIGNED[1]), True)
    assert m[0] == pytest.approx(ALIGNED[0] + 0.05, abs=1e-9)


def test_across_it_is_low_passed_and_takes_incomplete_spots_when_asked():
    est = DescendSpot(ALIGNED, 0.0, 0.1, 0.1, 2.0, 3)
    m = est.add(0.0, (ALIGNED[0], ALIGNED[1] + 0.05), False)
    assert m[1] == pytest.approx(ALIGNED[1])               # incomplete: not used
    m = est.add(0.1, (ALIGNED[0], ALIGNED[1] + 0.05), True, along_ok=False)
    assert m[1] == pytest.approx(ALIGNED[1] + 0.3 * 0.05)  # complete: the low-pass's gain 0.3
    assert m[0] == pytest.approx(ALIGNED[0])
    est = DescendSpot(ALIGNED, 0.0, 0.1, 0.1, 2.0, 3, lateral_any=True)
    for i in range(30):
        m = est.add(0.1 * i, (ALIGNED[0] + 0.5, ALIGNED[1] + 0.05), False)
    assert m[1] == pytest.approx(ALIGNED[1] + 0.05, abs=1e-3) and m[0] == pytest.approx(ALIGNED[0])
    m = est.add(5.0, (ALIGNED[0], ALIGNED[1] + 0.3), False)  # beyond lateral_gate: ignored
    assert m[1] == pytest.approx(ALIGNED[1] + 0.05, abs=1e-3)
