<!-- The embedded simulator with N UAVs (default 3) and the per-UAV graph of uav.launch.
     roslaunch wall_building simulation.launch arena:=FILE seed:=N num_uavs:=3 rtf:=1.0 -->
<launch>
  <arg name="arena" default="$(find wall_building)/config/arenas/default.yaml"/>
  <arg name="seed" default="0"/>
  <arg name="num_uavs" default="3"/>
  <arg name="rtf" default="1.0" doc="max real-time factor; 0 = as fast as possible"/>
  <arg name="sim_config" default="$(find wall_building)/config/sim.yaml"/>
  <arg name="lockstep_wait_for" default="" doc="space-separated node names the world waits for at t=0"/>
  <arg name="cameras" default="true" doc="simulated depth and fish-eye cameras per UAV (sim_cameras.launch)"/>
  <arg name="detectors" default="$(arg cameras)" doc="detector nodelets per UAV (they load into the cameras' manager)"/>
  <arg name="mission" default="false" doc="the mission state machine per UAV (uav.launch -> mission.launch, issue 7; run_trial sets it)"/>
  <arg name="mapping" default="$(arg mission)" doc="detection map + topological mapper per UAV (they subscribe to the detectors, so the cameras render all the time): on with the mission, for evaluate_mapping and the mapping tests"/>
  <arg name="relay" default="true" doc="one relay per UAV: the UAVs talk only through it, over loopback"/>
  <arg name="relay_key_file" default="$(optenv ROS_HOME /tmp)/wall_building_sim_team.key" doc="created with a random key when missing (simulation only)"/>
  <arg name="relay_port_base" default="$(eval 20000 + 3 * (hash(anon('relay_ports')) % 2900))"
       doc="loopback port of uav1's relay (uav2: +1, uav3: +2); default a random block in [20000, 28700) per launch, so simulations running side by side (parallel rostests) never share one"/>
  <arg name="team" value="$(eval ' '.join(['uav1', 'uav2', 'uav3'][:int(num_uavs)]))"/>
  <arg name="state_dir" default="" doc="missions and mappers: folder of the plan and map files (written, and reloaded at start when present: a restart; docs/trial.md)"/>
  <arg name="uav2_waits" default="false" doc="mission: UAV2 waits until the others land (paper strategy)"/>
  <arg name="mission_gps_only" default="false" doc="ablation: the missions grasp without the BRICK estimator (GPS-only; run_trial --gps-only)"/>
  <arg name="mission_map_from_arena" default="false" doc="tests only: the missions plan on the ground-truth map of the arena file (no scan needed)"/>
  <arg name="wall_bricks" default="" doc="YAML of bricks already in the wall at t = 0 (a restarted trial)"/>
  <param name="/use_sim_time" value="true"/>

  <node pkg="wall_building" type="sim_world" name="sim_world" output="screen" required="true">
    <rosparam command="load" file="$(arg sim_config)"/>
    <param name="arena" value="$(arg arena)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="num_uavs" value="$(arg num_uavs)"/>
    <param name="max_real_time_factor" value="$(arg rtf)"/>
    <param name="lockstep_wait_for" value="$(arg lockstep_wait_for)"/>
    <param name="wall_bricks" value="$(arg wall_bricks)"/>
  </node>

  <include file="$(find wall_building)/launch/uav.launch">
    <arg name="UAV_NAME" value="uav1"/>
    <arg name="detectors" value="$(arg detectors)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="mission_lockstep" value="true"/>
    <arg name="mission_autostart" value="true"/>
    <arg name="uav2_waits" value="$(arg uav2_waits)"/>
    <arg name="state_dir" value="$(arg state_dir)"/>
    <arg name="mission_map_from_arena" value="$(arg mission_map_from_arena)"/>
    <arg name="mission_gps_only" value="$(arg mission_gps_only)"/>
    <arg name="arena" value="$(arg arena)"/>
    <arg name="team" value="$(arg team)"/>
    <arg name="mapping" value="$(arg mapping)"/>
    <arg name="relay" value="$(arg relay)"/>
    <arg name="relay_key_file" value="$(arg relay_key_file)"/>
    <arg name="relay_create_key" value="true"/>
    <arg name="relay_port_base" value="$(arg relay_port_base)"/>
  </include>
  <include file="$(find wall_building)/launch/uav.launch" if="$(eval int(num_uavs) >= 2)">
    <arg name="UAV_NAME" value="uav2"/>
    <arg name="detectors" value="$(arg detectors)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="mission_lockstep" value="true"/>
    <arg name="mission_autostart" value="true"/>
    <arg name="uav2_waits" value="$(arg uav2_waits)"/>
    <arg name="state_dir" value="$(arg state_dir)"/>
    <arg name="mission_map_from_arena" value="$(arg mission_map_from_arena)"/>
    <arg name="mission_gps_only" value="$(arg mission_gps_only)"/>
    <arg name="arena" value="$(arg arena)"/>
    <arg name="team" value="$(arg team)"/>
    <arg name="mapping" value="$(arg mapping)"/>
    <arg name="relay" value="$(arg relay)"/>
    <arg name="relay_key_file" value="$(arg relay_key_file)"/>
    <arg name="relay_create_key" value="true"/>
    <arg name="relay_port_base" value="$(arg relay_port_base)"/>
  </include>
  <include file="$(find wall_building)/launch/uav.launch" if="$(eval int(num_uavs) >= 3)">
    <arg name="UAV_NAME" value="uav3"/>
    <arg name="detectors" value="$(arg detectors)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="mission_lockstep" value="true"/>
    <arg name="mission_autostart" value="true"/>
    <arg name="uav2_waits" value="$(arg uav2_waits)"/>
    <arg name="state_dir" value="$(arg state_dir)"/>
    <arg name="mission_map_from_arena" value="$(arg mission_map_from_arena)"/>
    <arg name="mission_gps_only" value="$(arg mission_gps_only)"/>
    <arg name="arena" value="$(arg arena)"/>
    <arg name="team" value="$(arg team)"/>
    <arg name="mapping" value="$(arg mapping)"/>
    <arg name="relay" value="$(arg relay)"/>
    <arg name="relay_key_file" value="$(arg relay_key_file)"/>
    <arg name="relay_create_key" value="true"/>
    <arg name="relay_port_base" value="$(arg relay_port_base)"/>
  </include>

  <!-- Simulated cameras (issue 3): one nodelet manager per UAV, rendering only while subscribed. -->
  <include file="$(find wall_building)/launch/sim_cameras.launch" if="$(arg cameras)">
    <arg name="UAV_NAME" value="uav1"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>
  <include file="$(find wall_building)/launch/sim_cameras.launch" if="$(eval arg('cameras') and int(num_uavs) >= 2)">
    <arg name="UAV_NAME" value="uav2"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>
  <include file="$(find wall_building)/launch/sim_cameras.launch" if="$(eval arg('cameras') and int(num_uavs) >= 3)">
    <arg name="UAV_NAME" value="uav3"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>

</launch>
