# The simulator's environment half (wall_building.sim.environment): bricks, magnet gripper,
# contacts, trial events.  Units in brackets; every number gives its SOURCE: the paper
# (shared/reference/wall_building_paper.txt), a datasheet, the MBZIRC 2020 rules, another config
# file, or "chosen" (no published value; the reasoning is given).  Geometry of the UAV (feet, magnet
# face, spring travel, magnet footprint) comes from uav_frames.yaml, brick sizes and masses from
# wall_building.arena.constants (paper Table 2 / MBZIRC 2020 rules).
gravity: 9.81                  # [m/s^2] (same as uav_dynamics.yaml)

broad_phase:
  cell: 2.0                    # [m] 2D grid cell; chosen: a few bricks' lengths, ~1 cell per UAV
  margin: 1.0                  # [m] items are listed in every cell within this distance; chosen >= the
                               # 0.6 m reach of a UAV without a brick (feet at 0.55 m from the origin),
                               # so a far-from-everything UAV costs one lookup

gripper:
  magnet_diameter: 0.04        # [m] YJ-40/20 datasheet: 40 mm diameter x 20 mm (two side by side,
                               # centres +-(magnet_size[0] - diameter)/2 = +-0.03 m along body x)
  plate_margin: 0.01           # [m] a magnet centre this far beyond a plate's edge still engages it;
                               # chosen (~1/4 of the magnet diameter overlaps the plate)
  attach_gap: 0.005            # [m] a powered magnet pulls a plate from this far; chosen (few mm)
  grasp_from_wall: false       # bricks ON_WALL stay there for the whole trial (issue)
  holding_force: 245.0         # [N] per magnet: 25 kg equivalent (paper Sec. 2 "up to a 25 kg
                               # equivalent of holding force"; YJ-40/20 datasheet) x 9.81; run at 24 V
                               # (paper Sec. 2) - the datasheet figure is kept, the extra voltage only
                               # offsets the losses below
  holding_efficiency: 0.35     # [-] share of the rated force on a 6 mm painted plate, tilted/partial
                               # contact; chosen (rated forces are for a thick flush steel target)
  peel_arm: 0.04               # [m] lever of the holding force against peeling (edge of the 0.10 m
                               # two-magnet footprint to its centre, minus the tilt margin); chosen
  drop_rate_at_capacity: 50.0  # [1/s] detachment hazard at utilisation 1 (lost within ~20 ms); chosen
  drop_exponent: 7.0           # [-] hazard 50 u^7 /s, hovering: a centred RED/GREEN (u = 0.06) never
                               # drops (1e-7 /s), RED 0.08 m off centre 1 %/min, GREEN at its plate
                               # edge (0.14 m) 20 %/min, BLUE at its plate edge (0.15 m, u = 0.41)
                               # 0.09 /s, ORANGE held by a side plate (u = 2.4) at once; chosen to
                               # reproduce paper Sec. 8 ("significantly higher detachment probability"
                               # of the longer BLUE brick; no RED/GREEN lost in flight in Table 2);
                               # in flight only: zero while a surface still carries the held brick
                               # (sim/gripper.py, docs/trial.md "In-flight drops")
  hazard_filter_tau: 0.05      # [s] low-pass of the accelerations entering the load; chosen

contacts:                      # spring-damper normal + stick/slip Coulomb friction (contacts.py).
  # Tuned for the explicit 200 Hz step with the wrench held over the step, for the 3.5 kg UAV with
  # Jxx = Jyy = 0.075 kg m^2 (uav_dynamics.yaml), stable down to 0.045 kg m^2 (-40 %): per foot
  # k = 2500 N/m -> 4 feet: 53 rad/s vertical mode (omega dt = 0.27), 3.4 mm static sag; the normal
  # damping 40 N s/m gives zeta ~0.4 vertically and 0.25 c dt / Jxx = 0.67 in roll/pitch (explicit
  # limit 2); tangential damping is small because the feet are 0.42 m below the origin.
  foot:
    stiffness: 2500.0          # [N/m] chosen (above)
    damping: 40.0              # [N s/m] chosen (above)
    tangential_stiffness: 1200.0   # [N/m] stick spring; chosen (2.9 mm under a 3.5 N side load)
    tangential_damping: 5.0    # [N s/m] chosen (0.7 ct dt / Jxx < 0.25)
    friction: 0.8              # [-] rubber foot on concrete/sand; chosen (typical 0.6-1.0)
  prop:                        # the four motors/props: any new contact is a prop strike (events)
    stiffness: 2500.0          # [N/m] chosen (as the feet)
    damping: 40.0              # [N s/m] chosen
    tangential_stiffness: 1200.0   # [N/m] chosen
    tangential_damping: 5.0    # [N s/m] chosen
    friction: 0.5              # [-] chosen
  brick:                       # points of a held brick; stiffness/damping shared by its bottom points
    stiffness: 2500.0          # [N/m] per point x 4 / (number of bottom points); chosen (as the feet)
    damping: 20.0              # [N s/m] chosen: a held ORANGE's corners are 0.9 m from the origin
    tangential_stiffness: 1200.0   # [N/m] chosen
    tangential_damping: 3.0    # [N s/m] chosen
    friction: 0.6              # [-] painted brick on concrete / acrylic; chosen
  face:                        # the sprung magnet face (when nothing is held); travel from uav_frames
    spring: 400.0              # [N/m] rod spring: 20 N (60 % of the UAV weight) at full travel;
                               # chosen ("spring mechanism ... for dampening the shocks", paper Sec. 2)
    spring_damping: 50.0       # [N s/m] chosen (zeta ~0.7 with 3.5 kg)
    hard_stiffness: 8000.0     # [N/m] rod bottomed out; chosen (48 rad/s, omega dt = 0.24)
    hard_damping: 150.0        # [N s/m] chosen (zeta ~0.45)
    tangential_stiffness: 1200.0   # [N/m] chosen
    tangential_damping: 5.0    # [N s/m] chosen
    friction: 0.6              # [-] steel magnet on the steel plate / brick; chosen
  motor_points: [[0.23, 0.23, 0.0], [0.23, -0.23, 0.0], [-0.23, 0.23, 0.0], [-0.23, -0.23, 0.0]]
                               # [m] body frame: uav_dynamics.yaml motor_arm 0.23 (Tarot 650 X layout)
  brick_point_spacing: 0.3     # [m] bottom-face samples of a held brick at most this far apart; chosen

bricks:
  # Stay-or-bounce model (bricks.py docstring).  Calibrated to paper Sec. 8 / Table 2 (7 of 17
  # released bricks bounced off: RED 4/11, GREEN 3/6) by the Monte Carlo in test_sim_bricks.py:
  # lateral error ~ N(0, 0.08 m), heading error ~ N(0, 8 deg), release height of the brick bottom
  # above the channel floor ~ U(0.05, 0.3) m, released at rest -> RED 38 %, GREEN 50 %, 42 % for
  # 11 RED : 6 GREEN (paper: 36 %, 50 %, 41 %); e0 0.075 -> 45 %, 0.085 -> 41 %, 0.09 -> 38 %.
  bounce_overhang_scale: 0.08  # [m] e0: corner overhang beyond the floor edge at which p = 63 % at v0
  bounce_speed_scale: 1.85     # [m/s] v0: impact speed of a 0.175 m drop (the middle of the range)
  bounce_out_speed: [0.3, 1.0] # [m/s] uniform outward speed of a bounced brick; chosen (lands
                               # 0.2-0.6 m beside the wall after the 1.7 m fall)
  bounce_restitution: 0.2      # [-] upward speed / impact speed of a bounce; chosen
  bounce_heading_sigma_deg: 20.0   # [deg] heading spread a bounce adds; chosen
  support_tolerance: 0.03      # [m] a support is "below" a falling brick within this; chosen

events:
  proximity_distance: 2.0      # [m] UAV-UAV distance that raises UAV_PROXIMITY; chosen (~2 UAV spans)
  proximity_hysteresis: 0.5    # [m] re-armed beyond distance + this; chosen
  collision_radius: 0.52       # [m] rotor disc radius: 0.325 m motor radius (650 mm wheelbase, paper
                               # Sec. 2) + 0.19 m prop (15"): two UAVs collide closer than 2x this
  collision_height: 0.3        # [m] ... and less than this apart vertically; chosen (frame + legs)
  crash_impact_speed: 2.0      # [m/s] normal approach speed of a foot / magnet / held brick that
                               # breaks the UAV (ground, wall, brick); chosen (~0.2 m free fall)
  prop_strike_speed: 0.0       # [m/s] any contact of a motor/prop point is a crash; chosen
  border_hysteresis: 0.5       # [m] re-armed once this far back inside the border; chosen

raycast:
  uav_radius: 0.3              # [m] other UAVs appear as spheres to ray casts (0 = invisible); chosen
                               # (frame + battery, without the props)
  max_length: 100.0            # [m] longest grid traversal of one ray; chosen (> the 64 m arena diagonal)
