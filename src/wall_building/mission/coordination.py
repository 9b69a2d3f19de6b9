"""Sharing the arena among the UAVs (ROS-free; paper Sec. 4.2, issue 7 "Shared among the UAVs").

Every UAV applies the rules below to what the relay shares (heartbeats with position, target and
mission state path; plan progress), with no negotiation round trip.  Names: R = ``lock_radius``
(horizontal), c = ``vertical_clearance``, m = ``layer_margin``, H = ``hold_margin``; z_i is UAV
i's transit altitude ("layer": 3 / 4 / 5 m, the split's ``altitudes``), W = ``place_height``
(the highest working height).

The separation invariant: two flying UAVs closer than R horizontally are at least c apart
vertically.  (The simulator's collision is < 1.04 m horizontally and < 0.3 m vertically.)

1. **Layers.**  Every transfer (stack <-> wall, wait positions, home) is flown level at z_i; the
   layers are 1 m = c apart, so level transfers never conflict with each other.
2. **Vertical altitude changes.**  A transfer changes altitude only vertically: to its layer at
   its start point, to the goal's altitude at its end point (:func:`transfer_legs`).  A diagonal climb sweeps a
   lower layer over a long distance (ROS trial seed 31: uav3 climbed from channel 2 through the
   4 m layer into uav2).
3. **Claims.**  A live, not landed peer P at altitude z with layer z_P claims a vertical band over
   the discs of radius R around its position (and, while it works, its target) (:func:`claim`):
   working (a grasping/placing state after its area lock, ``WORKING``): [0, top] with top = z_P
   when grasping, max(z_P, W) when placing (all it sweeps until it is back on its layer;
   :func:`work_top`), or [0, z] when it is more than m above top; off its layer by more than m
   (climbing, descending, taking off): [min(z, z_P), max(z, z_P)]; on its layer (within m):
   [z_P, z_P].  A grasping peer whose position is farther than s (``excursion``, the grasp's
   search radius) + 0.5 m from its target is not believed (its heartbeat carries the BRICK
   frame's position during the close grasp, near (0, 0)): it claims R + s around its target.
   The layer, not the altitude: two UAVs on their layers are >= c - 2m = 0.5 m apart
   (> the 0.3 m collision height), and with the altitude a peer hovering at 3.95 m on the 4 m
   layer conflicted with the 3 m layer (strict test below): ROS trial seed 31 (1500 s), every UAV
   held ~60 % of its flight for peers that were only flying their own layers.
3b. **Anticipated claims** (:func:`anticipated`).  A peer waiting in an area lock (rule 6) for
   its target p may take the lock and leave its layer at any tick, its claim of [0, top] around
   p (rule 3) then known to the others a relay period later: for level legs (rule 5) it claims
   that band around p already while it waits.  ROS trial seed 33: uav3 waited in its grasp lock
   at 5 m; uav2's own lock had timed out and it flew level at 4 m toward a brick 1.6 m from
   uav3's; uav3 took its lock when uav2 was 3.2 m away (> R) and descended, and they collided
   1.2 s later.  Not for the vertical moves (rule 4: the waiter may be waiting for that move) and
   not the claim of a waiter that gives way to this UAV by rule 6 (b) (:func:`deferring`: this
   UAV waits in an area lock too and gets back to its own target past it), nor of a waiter whose
   lock this working UAV's target holds by rule 6 (a, d) (seed 1, session 11: a 180 s mutual
   hold).
4. **Vertical moves** (:func:`column_blockers`): before and during a vertical move at q through
   [a, b], a UAV waits (hovers) while a claim within R of q has a band within c of [a, b].
   (4b) The climb out of a grasp (S10 ASCEND, RECOVER) waits while a peer is physically above it
   in that column (:func:`above_blockers`), at most ``hold_timeout``.
   (4c) A transfer's vertical move held ``yield_after`` by a *working* peer whose claim centre is
   within R of it (it stands in that peer's column, and the peer's own descent waits for it by
   rule 4) backs away R + H straight from that centre at its altitude (:func:`yield_point`, only
   when the way leads away from every claim), then plans its legs again (seed 33, session 10:
   uav2 climbing to its layer 2.1 m from uav3's place and uav3 descending onto it held for
   each other 180 s).
5. **Level legs** (:func:`level_leg`): a level leg at z_i is blocked while the rest of the leg
   comes within R + H of a claim whose band is within c of z_i, unless the leg leads away from it
   (never nearer than the UAV already is).  Blocked, the UAV flies on along the leg to its last
   point R + H outside every blocking claim and holds there (it used to hover where it was: seed
   31, uav1 hovered at the stack for 130 s for a peer working 15 m away at the wall); standing
   within R + H/2 of a blocking claim (the claim came to it: a neighbour's ALIGN / CHECK moves
   along its channel, a climb started beside it) it backs away, straight from that claim to
   R + H (all the way, however short the step: seed 1, session 11), unless that runs toward
   another claim.  Where it can, it flies round the blocking
   claims instead (:func:`detour`): via a point R + H + 0.5 m from their centres, the first leg
   kept R + H/2 clear (it starts from the R + H edge), the second R + H, at most 15 m longer
   (seed 31: uav2's legs from channel 1 to the stack crossed channel 2 while uav3 placed there).
   H covers a relay period, a decision period and the braking distance at transfer speed.
6. **Area locks** (:func:`lock_blockers`).  Before leaving its layer to grasp or to place at its
   target p (published before the flight there, ``mission/target``), a UAV waits while a peer
   (a) is working or off its layer with its position or target within R of p, or (b) has a lower
   index (UAV1 < UAV2 < UAV3), a target within R of p and waits in an area lock itself (the tie;
   a lower-index peer still on its way does not hold the area: seed 31, uav3 waited 310 s at the
   stack for uav2 flying or held elsewhere), or (c) claims a band within c of this
   UAV's working band [0, max(z_i, W)] within R of p (rule 4 for the whole descent: e.g. uav2
   hovering at 4.0 m while uav1 would place at 3.5 m under it, trial_short seed 5); the working
   band is [0, z_i] for a grasp, [0, max(z_i, W)] for a placing; or (d) blocks its level leg to
   above p (rule 5: the lock is not held hovering on the way, blocking the others).  With a
   peer's target within R of p (:func:`tie_partners`) the lock is taken only after nothing
   blocked it for ``lock_confirm`` (> twice a peer state's latency): two UAVs entering AREA_LOCK
   at once then both see the other waiting before either leaves its layer, and (b) lets one go.
   (e) The lock covers R around p, but the grasp follows the brick it sees up to s from p
   (:func:`busy_near`): it does not follow one within R of a peer working or off its layer (a
   brick 2.7 m from p toward the next stack part, where a peer may work 3.5 m from p).
7. **Waiting out of the way** (:func:`clear_point`).  The wait position beside the channel is on
   the side whose distance from the other UAVs' channels is at least R (at the W joint the UAV's
   own side can be right above the neighbouring channel: trial_short seed 5); while the area
   lock is refused, a UAV that stands within R + H of a blocker's position or target in a layer
   within c of the blocker's working band (rule 3) moves (a level leg, rule 5) to a point R + H
   clear of them, so it never stands in the column the lock holder will sweep.
8. **Where a UAV came down** (:func:`landed_points`).  A landed peer (an emergency landing, a
   crash) stays where it is, on the ground: no UAV grasps a brick within R of it.  Rules 3-6
   ignore landed peers (they fly no more), so without this a UAV descended to grasp next to a
   peer that had elanded at the stack and hit it (ROS trial seed 31: uav1 elanded at t = 46 s,
   uav2 crashed into it at t = 311 s).

No deadlock (waits end anyway after ``lock_timeout`` / ``hold_timeout`` with a soft failure,
but they do not form cycles): a wait by rules 4-6 is always on a peer that is inside the waiter's
swept space.  A working UAV (the lock holder) waits only for peers physically above it in its own
column (4b); waiters of rule 6 have moved out of it (rule 7), level legs hold R + H outside every
claim and back away from one that reaches them (rule 5), and a peer in a vertical move started
only with the column free (rule 4), so nobody the holder waits for waits for the holder; it
finishes and climbs back.  Rule 6 (b) orders the remaining ties by index (acyclic), among UAVs
that wait in a lock only, so a waiter never waits for a peer that is itself held on its way.  A
level leg waits only for working or off-layer peers (on-layer peers claim their layer, rule 3),
which never wait for a UAV outside their column; a level UAV inside a vertical mover's column
(which waits for it by rule 4) backs away out of it instead of waiting for it (seed 31: uav3's
climb from the wall and uav2's level leg past it waited for each other 180 s).  Two UAVs that
start in the same relay period stop each other where they are (both hover: safe) and the one in
a level leg can always back away; a vertical mover in a working peer's column backs away from it
(4c).  Left to the timeouts: two vertical movers within R of each other, neither working
(each waits for the other's claim), and a backing away that would run toward another claim
(the UAV hovers).  Anticipated claims (3b) hold level legs only, and those stay R + H outside
the waiter's target, where the waiter's lock (rule 6 a, c: within R) does not wait for them; a
waiter that gives way to this UAV (6 b) is not anticipated by it.  Dead peers (no heartbeat) and
landed peers are ignored by rules 3-7.
"""
import math

from .base import dist2

WORKING = frozenset(
    ['S10_GRASPING/' + s for s in ('ALIGN_GPS', 'DESCEND_GPS', 'REALIGN', 'ALIGN_BRICK',
                                   'DESCEND_MAGNET', 'ASCEND', 'RECOVER_FAILED',
                                   'RECOVER_ABANDONED')] +
    ['S12_PLACING/' + s for s in ('ABOVE_CHANNEL', 'ALIGN', 'DESCEND', 'RELEASE', 'CHECK')])
# not S12 DISCARD: it flies back to the wait position by the transfer rules 4 and 5 and claims
# what a transfer claims (rule 3); as working it claimed [0, layer] around the place all the way


class Team:
    """The team rules' parameters: ``layers`` {name: (index, transit altitude [m])}; radius R,
    clearance c, margin m, hold H [m]; work_top W [m] (the place height); excursion s [m] (the
    grasp's search radius: how far from its target a grasping UAV may be)."""

    def __init__(self, layers, radius, clearance, margin, hold, work_top, excursion=0.0):
        self.layers = dict(layers)
        self.radius, self.clearance, self.margin = float(radius), float(clearance), float(margin)
        self.hold, self.work_top = float(hold), float(work_top)
        self.excursion = float(excursion)    # [m] how far a grasp may work from its target


def working(state):
    return state in WORKING


def work_top(state, layer, team):
    """[m] Highest altitude a UAV working in ``state`` sweeps: its layer when grasping (S10 never
    rises above it), max(layer, W) when placing."""
    return layer if state.startswith('S10_') else max(layer, team.work_top)


def claim(peer, team):
    """(centres [(x, y)], lo, hi) [m] of the space a peer holds (rule 3), or None (dead, landed,
    nothing known).  A peer within m of its layer counts as at its layer (the layer discipline,
    rule 1): its hover error (3.95 m on the 4 m layer) must not make it claim the next layer."""
    if not peer.alive or peer.landed:
        return None
    layer = team.layers.get(peer.name, (None, None))[1]
    pos, tgt = peer.position, peer.target
    if working(peer.state):
        if pos is not None and tgt is not None and peer.state.startswith('S10_') and \
                dist2(pos, tgt) > team.excursion + 0.5:
            # not where it can be: a position in the BRICK frame (the estimator of the close
            # grasp, origin at the brick; ROS trial seed 31: uav2 took its lock 2.7 m from uav1
            # ascending, seen at (0.0, 0.0), and they collided): the disc of R + s around the
            # target, as the target and 12 points at s around it
            ring = [(tgt[0] + team.excursion * math.cos(k * math.pi / 6.0),
                     tgt[1] + team.excursion * math.sin(k * math.pi / 6.0)) for k in range(12)]
            pos, centres = None, [tgt[:2]] + (ring if team.excursion > 0.0 else [])
        else:
            centres = [p[:2] for p in (pos, tgt) if p is not None]
        if not centres:
            return None
        top = work_top(peer.state, layer or 0.0, team)
        z = pos[2] if pos is not None else 0.0
        return centres, 0.0, top if z <= top + team.margin else z
    if pos is None:
        return None
    z = float(pos[2])
    if layer is None:
        return [pos[:2]], z, z
    if abs(z - layer) > team.margin:
        return [pos[:2]], min(z, layer), max(z, layer)
    return [pos[:2]], layer, layer


def anticipated(peer, team):
    """(centres [(x, y)], lo, hi) [m] a peer waiting in an area lock claims for level legs
    (rule 3b): the working band [0, top] around its target; None when it does not wait."""
    if not peer.alive or peer.landed or peer.target is None or \
            not waiting_for_lock(peer.state) or peer.name not in team.layers:
        return None
    return [peer.target[:2]], 0.0, work_top(peer.state, team.layers[peer.name][1], team)


def deferring(me_index, state, target, peers, team, here=None):
    """Peers waiting in an area lock whose anticipated claims (rule 3b) do not hold this UAV's
    legs (index ``me_index``, in ``state``, for ``target``, at ``here`` (x, y, z) [m] when
    given), since they wait for it: (i) the tie of rule 6 (b): this UAV waits in an area lock
    too, their targets within R, the peer's index higher; (ii) this UAV works (it holds its lock)
    and its target alone keeps the peer out of its lock: within R of the peer's target (6 a), or
    within R + H of it and nearer to it than the peer stands (its level leg there, 6 d); (iii) in
    any state, this UAV stands within R of the peer's target at a height whose claim keeps the
    peer's lock waiting (6 c: below the top of its working band + c): the peer cannot leave its
    layer before this UAV has left R, which is what its anticipated claim holds the leg for.
    Otherwise this UAV would wait for a peer that waits for it (full trial seed 1, session 11:
    uav2 in ABOVE_CHANNEL held its leg 180 s for uav1's anticipated claim while uav1's lock
    waited for uav2's target 3.2 m away; both let their bricks go.  Seed 2, session 15: uav2,
    done placing 2.4 m from uav1's place, held its leg to the stack at 4 m for uav1's claim while
    uav1 waited for uav2; 160 s and twice, uav1's two bricks let go)."""
    waits, works = waiting_for_lock(state), working(state)
    layer = next((alt for (idx, alt) in team.layers.values() if idx == me_index), None)
    reach = team.radius + team.hold
    out = set()
    for name, peer in peers.items():
        if name not in team.layers:
            continue
        cl = anticipated(peer, team)
        if cl is None:
            continue
        if here is not None and len(here) > 2 and dist2(here, peer.target) < team.radius:
            lo = min(here[2], layer) if layer is not None else here[2]
            if lo < cl[2] + team.clearance - 1e-9:
                out.add(name)
                continue
        if target is None:
            continue
        d = dist2(peer.target, target)
        if waits and team.layers[name][0] > me_index and d < team.radius:
            out.add(name)
        elif works and (d < team.radius or (
                d < reach and peer.position is not None and
                d < dist2(peer.position, target) - 0.05)):
            out.add(name)
    return frozenset(out)


def _band_conflict(lo, hi, a, b, c):
    """The band [lo, hi] comes within c of [a, b] (strict: layers exactly c apart are fine)."""
    return a < hi + c - 1e-9 and b > lo - c + 1e-9


def column_blockers(q, a, b, peers, team):
    """Peers whose claim is within R of q (x, y) with a band within c of [a, b] [m] (rule 4)."""
    out = []
    lo_q, hi_q = min(a, b), max(a, b)
    for name in sorted(peers):
        cl = claim(peers[name], team)
        if cl is None:
            continue
        centres, lo, hi = cl
        if _band_conflict(lo, hi, lo_q, hi_q, team.clearance) and \
                any(dist2(ct, q) < team.radius for ct in centres):
            out.append(name)
    return out


def above_blockers(q, z, z_top, peers, team):
    """Peers physically in the column a working climb at q from z to z_top [m] would sweep
    (rule 4b): alive, not landed, within R of q horizontally, between z + m and z_top + c.  The
    climb out of a grasp (S10 ASCEND, RECOVER) waits for them; a working peer's claim alone does
    not stop it (that peer is below or beside it and climbs by the same rule).  Trial_short
    seed 5: uav3 climbed from the stack into uav2, which was holding at 4 m above it."""
    out = []
    for name in sorted(peers):
        peer = peers[name]
        if not peer.alive or peer.landed or peer.position is None:
            continue
        pz = float(peer.position[2])
        if z + team.margin < pz < z_top + team.clearance and dist2(peer.position, q) < team.radius:
            out.append(name)
    return out


def _level_claims(peers, z, team, ignore=()):
    """(name, claim centres) of the peers whose claim (rule 3) or anticipated claim (rule 3b,
    not for the peers in ``ignore``) has a band within c of altitude z [m]."""
    for name in sorted(peers):
        centres = []
        for cl in (claim(peers[name], team),
                   None if name in ignore else anticipated(peers[name], team)):
            if cl is not None and _band_conflict(cl[1], cl[2], z, z, team.clearance):
                centres += cl[0]
        if centres:
            yield name, centres


def seg_dist(p, a, b):
    """Horizontal distance [m] of point p from the segment a-b."""
    ax, ay, bx, by = a[0], a[1], b[0], b[1]
    dx, dy = bx - ax, by - ay
    n = dx * dx + dy * dy
    t = 0.0 if n < 1e-12 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / n))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


def leg_entry(ct, here, goal, r):
    """Fraction t in [0, 1] of the leg here-goal at which it first comes nearer than r [m] to ct
    (horizontally), or None when it never does."""
    ax, ay = here[0] - ct[0], here[1] - ct[1]
    dx, dy = goal[0] - here[0], goal[1] - here[1]
    a = dx * dx + dy * dy
    c = ax * ax + ay * ay - r * r
    if c < 0.0:
        return 0.0
    if a < 1e-12:
        return None
    b = ax * dx + ay * dy
    disc = b * b - a * c
    if b >= 0.0 or disc <= 0.0:
        return None
    t = (-b - math.sqrt(disc)) / a
    return t if t <= 1.0 else None


def level_leg(here, goal, z, peers, team, reach=None, ignore=()):
    """(blockers, point) of a level leg from ``here`` to ``goal`` at altitude z [m] (rule 5).
    Blockers: the peers with a claim whose band is within c of z and whose centre the rest of the
    leg passes closer than R + H, unless the leg never comes nearer than the UAV already is (it
    leads away).  point (x, y): where to fly now: ``goal`` when free; else the last point of the
    leg that stays R + H outside every blocking claim (the UAV flies on to it and holds there);
    ``here`` (hover) when that is not ahead; a point R + H straight away from a blocking claim
    the UAV stands within R + H/2 of (it backs away: the claim's owner, e.g. a climb waiting for
    this UAV in its column, rule 4, gets its column free).  ``reach`` [m]: R + H unless given
    (the first leg of a detour: R + H/2)."""
    reach = team.radius + team.hold if reach is None else reach
    out, t_stop, inside = [], 1.0, []
    for name, centres in _level_claims(peers, z, team, ignore):
        hit = False
        for ct in centres:
            d = dist2(ct, here)
            if d >= reach:
                t = leg_entry(ct, here, goal, reach)
            else:
                t = 0.0 if seg_dist(ct, here, goal) < d - 0.05 else None
            if t is None:
                continue
            hit = True
            t_stop = min(t_stop, t)
            if d < 0.5 * (team.radius + reach):
                inside.append((d, ct))
        if hit:
            out.append(name)
    if not out:
        return out, (goal[0], goal[1])
    if inside:
        d, ct = min(inside)
        if d < 1e-3:
            return out, (here[0], here[1])
        k = (reach - d) / d
        back = (here[0] + k * (here[0] - ct[0]), here[1] + k * (here[1] - ct[1]))
        if _away(here, back, z, peers, team, ignore):  # never toward another claim
            return out, back
        return out, (here[0], here[1])
    p = (here[0] + t_stop * (goal[0] - here[0]), here[1] + t_stop * (goal[1] - here[1]))
    return out, p


def detour(here, goal, z, blockers, peers, team, directions=16, max_extra=15.0, ignore=()):
    """(x, y) [m] of a via point R + H + 0.5 m from the centres of the claims of ``blockers`` such
    that the level legs here-via (kept R + H/2 outside the claims: the UAV was held at R + H) and
    via-goal (R + H) at z are free (:func:`path_blockers`), the shortest one at most
    ``max_extra`` longer than the direct leg; None when there is none (rule 5: a UAV whose leg
    crosses a peer's working column flies round it instead of waiting: seed 31, uav2's legs from
    channel 1 to the stack crossed channel 2, where uav3 placed, ~30 s a cycle)."""
    r = team.radius + team.hold + 0.5
    near = team.radius + 0.5 * team.hold          # the first leg, from where the UAV was held
    direct = dist2(here, goal)
    best, best_len = None, direct + max_extra
    claims = dict(_level_claims(peers, z, team, ignore))
    for name in blockers:
        for ct in claims.get(name, ()):
            for k in range(directions):
                a = 2.0 * math.pi * k / directions
                via = (ct[0] + r * math.cos(a), ct[1] + r * math.sin(a))
                n = dist2(here, via) + dist2(via, goal)
                if n >= best_len:
                    continue
                if path_blockers(here, via, z, peers, team, near, ignore) or \
                        path_blockers(via, goal, z, peers, team, ignore=ignore):
                    continue
                best, best_len = via, n
    return best


def _away(here, back, z, peers, team, ignore=()):
    """The leg here-back never comes nearer to any claim within c of z than the UAV is."""
    for _, centres in _level_claims(peers, z, team, ignore):
        for ct in centres:
            if seg_dist(ct, here, back) < dist2(ct, here) - 0.05:
                return False
    return True


def yield_point(here, z, blockers, peers, team):
    """(x, y) [m] a UAV whose vertical leg at ``here`` (altitude z) is held by ``blockers`` backs
    away to (rule 4c): R + H straight away from the nearest claim centre within R of it of a
    blocker that works (its claimed column holds this UAV, and its own move may wait for this
    one: full trial seed 33, uav2 climbing to its layer 2.1 m from uav3's place held for uav3
    descending onto it, and uav3 for uav2, 180 s); None when no working blocker's claim holds it,
    or the way back leads toward another claim."""
    best = None
    for name in blockers:
        peer = peers.get(name)
        if peer is None or not working(peer.state):
            continue
        cl = claim(peer, team)
        for ct in (cl[0] if cl else ()):
            d = dist2(ct, here)
            if d < team.radius and (best is None or d < best[0]):
                best = (d, ct)
    if best is None:
        return None
    d, ct = best
    reach = team.radius + team.hold
    if d < 1e-3:
        return None
    k = (reach - d) / d
    back = (here[0] + k * (here[0] - ct[0]), here[1] + k * (here[1] - ct[1]))
    return back if _away(here, back, z, peers, team) else None


def path_blockers(here, goal, z, peers, team, reach=None, ignore=()):
    """Peers that hold a level leg from ``here`` to ``goal`` at altitude z [m] (rule 5): a claim
    (or anticipated claim, rule 3b, but not of the peers in ``ignore``) whose band is within c of
    z and whose centre the rest of the leg passes closer than ``reach`` (default R + H), unless
    the leg never comes nearer than the UAV already is (it leads away)."""
    out = []
    reach = team.radius + team.hold if reach is None else reach
    for name, centres in _level_claims(peers, z, team, ignore):
        for ct in centres:
            d = seg_dist(ct, here, goal)
            if d < reach and d < dist2(ct, here) - 0.05:
                out.append(name)
                break
    return out


def waiting_for_lock(state):
    """The peer waits in an area lock (rule 6 b): S10 / S12 AREA_LOCK."""
    return state.endswith('/AREA_LOCK')


def lock_blockers(me_index, target, peers, team, my_band):
    """Names of the peers that keep this UAV (index ``me_index``) from leaving its layer to work at
    ``target`` (rule 6); my_band: (lo, hi) [m] this UAV will sweep there.  (b) is the tie of two
    UAVs both waiting in an area lock for places within R: a lower-index peer still on its way
    to its target does not hold the area (first come, first served)."""
    out = []
    col = set(column_blockers(target, my_band[0], my_band[1], peers, team))
    for name in sorted(peers):
        peer = peers[name]
        if not peer.alive or peer.landed or name not in team.layers:
            continue
        idx = team.layers[name][0]
        busy = _busy(name, peer, team)
        near_pos = peer.position is not None and dist2(peer.position, target) < team.radius
        near_tgt = peer.target is not None and dist2(peer.target, target) < team.radius
        tie = idx < me_index and near_tgt and waiting_for_lock(peer.state)
        if (busy and (near_pos or near_tgt)) or tie or name in col:
            out.append(name)
    return out


def _busy(name, peer, team):
    """The peer (a team member) works or is off its layer by more than m (rule 6 a)."""
    off = peer.position is not None and \
        abs(peer.position[2] - team.layers[name][1]) > team.margin
    return working(peer.state) or off


def busy_near(point, peers, team):
    """Peers working or off their layer (rule 6 a) with their position or target within R of
    ``point`` (x, y) [m]: the grasp does not follow a brick there (rule 6 e).  A grasping peer's
    position farther than s + 0.5 m from its target (the BRICK frame's, rule 3) is not used."""
    out = []
    for name in sorted(peers):
        peer = peers[name]
        if not peer.alive or peer.landed or name not in team.layers:
            continue
        if not _busy(name, peer, team):
            continue
        pts = [q for q in (peer.position, peer.target) if q is not None]
        if peer.position is not None and peer.target is not None and \
                peer.state.startswith('S10_') and \
                dist2(peer.position, peer.target) > team.excursion + 0.5:
            pts = [peer.target]
        if any(dist2(q, point) < team.radius for q in pts):
            out.append(name)
    return out


def tie_partners(target, peers, team):
    """Peers (alive, not landed) with a target within R of ``target``: the only ones that could
    enter an area lock for the same area at the same time (rule 6 b; the target is published
    before the flight there)."""
    return [n for n in sorted(peers) if peers[n].alive and not peers[n].landed and
            peers[n].target is not None and dist2(peers[n].target, target) < team.radius]


def in_the_way(here, z, blockers, peers, team):
    """Blocking peers whose position or target lies within R + H of ``here`` and whose working band
    [0, max(layer, W)] comes within c of this UAV's altitude z: this UAV stands in the column they
    will sweep (rule 7)."""
    out = []
    for name in blockers:
        peer = peers.get(name)
        if peer is None or name not in team.layers:
            continue
        top = work_top(peer.state, team.layers[name][1], team)
        if not _band_conflict(0.0, top, z, z, team.clearance):
            continue
        pts = [p for p in (peer.position, peer.target) if p is not None]
        if any(dist2(p, here) < team.radius + team.hold for p in pts):
            out.append(name)
    return out


def clear_point(place, heading, here, offset, avoid_segments, avoid_points, clearance,
                extra=(0.0, 1.0, 2.0, 3.0, 4.0)):
    """(x, y) [m] to wait at beside a place: ``offset`` + e (e in ``extra``) perpendicular to the
    channel heading [rad], on the side of ``here`` first; the first candidate at least
    ``clearance`` from every avoided segment ((a, b) pairs) and point, else the candidate farthest
    from them (rule 7)."""
    nx, ny = -math.sin(heading), math.cos(heading)
    own = 1.0 if (here[0] - place[0]) * nx + (here[1] - place[1]) * ny >= 0 else -1.0
    best, best_d = None, -math.inf
    for e in extra:
        for side in (own, -own):
            p = (place[0] + side * (offset + e) * nx, place[1] + side * (offset + e) * ny)
            d = min([seg_dist(p, a, b) for a, b in avoid_segments] +
                    [dist2(p, q) for q in avoid_points] + [math.inf])
            if d >= clearance:
                return p
            if d > best_d + 1e-6:
                best, best_d = p, d
    return best


def transfer_legs(position, goal, margin, min_move, layer=None):
    """Waypoints of a transfer from ``position`` to ``goal`` ((x, y, z) [m]) that changes altitude
    only vertically (rule 2): a climb at the start point, a descent at the end point.  One leg
    when the altitude change is within ``margin`` or the horizontal move below ``min_move``.
    With ``layer`` [m] (the UAV's transit altitude) the level leg is flown on it: vertically to
    the layer at the start (down too: uav1 leaving the 3.5 m place height flew level at 3.5 m,
    off its 3 m layer, claiming the 4 m layer all the way to the stack: ROS trial seed 31), then
    vertically to the goal's altitude at the end."""
    p, g = tuple(float(v) for v in position), tuple(float(v) for v in goal)
    if abs(g[2] - p[2]) <= margin and (layer is None or abs(g[2] - layer) <= margin) \
            or dist2(p, g) < min_move:
        return [g]
    if layer is not None:
        z = float(layer)
        legs = [(p[0], p[1], z)] if abs(p[2] - z) > margin else []
        legs.append((g[0], g[1], z) if abs(g[2] - z) > margin else g)
        if abs(g[2] - z) > margin:
            legs.append(g)
        return legs
    if g[2] > p[2]:
        return [(p[0], p[1], g[2]), g]
    return [(g[0], g[1], p[2]), g]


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


def landed_points(peers):
    """[(x, y)] [m] of the peers that landed away from home (rule 8): alive and landed (the relay
    still carries their heartbeat), or silent with a last known position below 1 m."""
    out = []
    for name in sorted(peers):
        peer = peers[name]
        if peer.position is None:
            continue
        if (peer.alive and peer.landed) or (not peer.alive and peer.position[2] < 1.0):
            out.append((peer.position[0], peer.position[1]))
    return out
