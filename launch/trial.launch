<!-- One simulated trial (run_trial, make trial): the simulator with N UAVs, the mission when
     launch/mission.launch exists (mission:=true, passed by run_trial) or else the take-off /
     square / landing flight trial_flight, and a rosbag of the trial.  run_trial starts this on its
     own master, records and scores the trial, and stops it; see docs/trial.md. -->
<launch>
  <arg name="arena" default="$(find wall_building)/config/arenas/default.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="num_uavs" default="3"/>
  <arg name="rtf" default="0" doc="max real-time factor; 0 = as fast as possible"/>
  <arg name="cameras" default="true"/>
  <arg name="mission" default="false" doc="include launch/mission.launch per UAV (it must exist)"/>
  <arg name="state_dir" default="" doc="missions' plan files and the mappers' map files (run_trial: the report folder, with a resumed trial's files copied in)"/>
  <arg name="uav2_waits" default="false" doc="the paper's strategy: UAV2 waits until the others land"/>
  <arg name="mission_gps_only" default="false" doc="ablation: the missions grasp without the BRICK estimator (run_trial --gps-only)"/>
  <arg name="mission_map_from_arena" default="false" doc="diagnostic: the missions plan on the arena's ground-truth map (no scan)"/>
  <arg name="wall_bricks" default="" doc="YAML of the bricks already in the wall at t = 0"/>
  <arg name="report_dir" default="/tmp/wall_building_trial"/>
  <arg name="duration" default="1500" doc="[s sim] trial_flight gives up after this"/>
  <arg name="bag" default="true"/>
  <arg name="bag_exclude" default="'/sim/world_state|/clock'" doc="regex of topics not recorded"/>
  <arg name="lockstep_wait_for" default="/trial_flight"/>

  <include file="$(find wall_building)/launch/simulation.launch">
    <arg name="arena" value="$(arg arena)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="num_uavs" value="$(arg num_uavs)"/>
    <arg name="rtf" value="$(arg rtf)"/>
    <arg name="cameras" value="$(arg cameras)"/>
    <arg name="mission" value="$(arg mission)"/>
    <arg name="state_dir" value="$(arg state_dir)"/>
    <arg name="uav2_waits" value="$(arg uav2_waits)"/>
    <arg name="mission_map_from_arena" value="$(arg mission_map_from_arena)"/>
    <arg name="mission_gps_only" value="$(arg mission_gps_only)"/>
    <arg name="wall_bricks" value="$(arg wall_bricks)"/>
    <arg name="lockstep_wait_for" value="$(arg lockstep_wait_for)"/>
  </include>

  <!-- No mission: the issue-2 flight check (take-off, a 4 m square, landing at home). -->
  <node unless="$(arg mission)" pkg="wall_building" type="trial_flight" name="trial_flight" output="screen">
    <param name="arena" value="$(arg arena)"/>
    <param name="num_uavs" value="$(arg num_uavs)"/>
    <param name="timeout" value="$(arg duration)"/>
    <param name="report" value="$(arg report_dir)/trial_flight.json"/>
  </node>

  <!-- The bag: every topic except camera images (unless bag_exclude says otherwise), the 200 Hz
       world state (run_trial republishes it at 2 Hz on /trial/world_state) and /clock. -->
  <node if="$(arg bag)" pkg="rosbag" type="record" name="trial_bag" output="log"
        args="-a -x $(arg bag_exclude) --lz4 -O $(arg report_dir)/trial.bag"/>
</launch>
