"""Sharing the arena among the UAVs (ROS-free; paper Sec. 4.2, issue 7 "Shared among the UAVs").

Two rules, both computed by every UAV from what the relay shares (heartbeats with positions and
targets, plan progress), with no negotiation round trip:

1. Altitude separation.  Each UAV flies every transfer (stack <-> wall, wait positions, home) at its
   own transit altitude (3.0 / 4.0 / 5.0 m for UAV1..3, the split's ``altitudes``).  Transfer paths
   of two UAVs may cross in plan view but never at the same height.
2. Area locks for working low.  Before a UAV leaves its transit altitude to grasp or to place at a
   point p (its *target*, published on ``mission/target``), it waits while a live peer

   * is working low (more than ``low_margin`` below its own transit altitude) within
     ``lock_radius`` of p (horizontal distance of the peer's position or target), or
   * has a lower index (UAV1 < UAV2 < UAV3) and a target within ``lock_radius`` of p.

   * (2b) is below this UAV's transit altitude (by more than ``low_margin``) within
     ``lock_radius`` of p, even at its own transit altitude: the descent would cross its layer.

   A lower-index UAV thus wins a tie; a higher-index UAV that is already low keeps its area until
   it climbs back.  Rule 2b only ever makes a UAV wait for a peer below it, so it adds no cycle.  No deadlock: the lower index only waits for a peer that is already low, which
   climbs back without waiting for anyone.  Waiting longer than ``lock_timeout`` fails the attempt
   softly (the next brick is tried).  Dead peers (no heartbeat) and landed peers are ignored.
"""
from .base import dist2


def lock_blockers(me_index, target, peers, transit_altitudes, radius, low_margin, my_altitude=None):
    """Names of the peers that keep this UAV (index ``me_index``) from working low at ``target``.

    :param target: (x, y[, z]) [m] world
    :param peers: {name: port.Peer}
    :param transit_altitudes: {name: (index, transit altitude [m])} of every team member
    :param my_altitude: [m] this UAV's transit altitude: a peer within ``radius`` of the target
        below it (by more than ``low_margin``) blocks too, even at its own transit altitude, since
        the descent would cross its layer (rule 2b: in a simulated trial uav2 descended onto uav1
        passing at 3 m under it)
    """
    out = []
    for name in sorted(peers):
        peer = peers[name]
        if not peer.alive or peer.landed or name not in transit_altitudes:
            continue
        idx, alt = transit_altitudes[name]
        low = peer.position is not None and peer.position[2] < alt - low_margin
        if my_altitude is not None and peer.position is not None:
            low = low or peer.position[2] < my_altitude - low_margin
        near_pos = peer.position is not None and dist2(peer.position, target) < radius
        near_tgt = peer.target is not None and dist2(peer.target, target) < radius
        if low and (near_pos or near_tgt):
            out.append(name)
        elif idx < me_index and near_tgt:
            out.append(name)
    return out


def finished_channels(peers, team_plan=None):
    """Channels the team members report finished, plus the channel of every dead or landed peer
    (given up: the ORANGE prerequisite must not wait for it forever); team_plan: the TeamPlan
    that gives each peer's channel."""
    out = set()
    for name, peer in peers.items():
        out.update(peer.finished_channels)
        if (not peer.alive or peer.landed) and team_plan is not None and name in team_plan.uavs:
            out.add(team_plan.uavs[name].channel)
    return out
