<!-- The mission state machine of one UAV (issue 7; paper Sec. 4.1, Fig. 6, 16, 19), in the UAV's
     namespace.  Parameters: config/mission.yaml (thresholds, each with its paper source) and
     config/planning.yaml (task split, plan state); topics and services: README "mission".
     roslaunch wall_building mission.launch UAV_NAME:=uav1 arena:=FILE lockstep:=true
     Start it with:  rosservice call /uav1/mission/start  (or autostart:=true). -->
<launch>
  <arg name="UAV_NAME" default="$(optenv UAV_NAME uav1)"/>
  <arg name="arena" default="$(find wall_building)/config/arenas/default.yaml" doc="border (scan) and pattern"/>
  <arg name="lockstep" default="false" doc="true in simulation: the world waits for the mission's decisions (repeatable runs)"/>
  <arg name="uav2_waits" default="false" doc="the paper's strategy: UAV2 waits until UAV1 and UAV3 have landed"/>
  <arg name="autostart" default="false" doc="start without waiting for mission/start"/>
  <arg name="scan" default="true" doc="false: no scanning flight (the map is given or shared)"/>
  <arg name="map_from_arena" default="false" doc="simulation tests: the ground-truth map of the arena instead of a scan"/>
  <arg name="max_items" default="0" doc="bricks of the plan handled (0 = all)"/>
  <arg name="gps_only" default="false" doc="ablation: grasp in the GPS frame, never with the BRICK estimator (grasp.brick_estimator false)"/>
  <arg name="state_dir" default="" doc="folder of the plan state file plan_UAV_NAME.yaml: written after every change of the plan's execution and, when it exists at start (a restart), resumed ('' = none)"/>
  <arg name="plan_file" default="$(eval state_dir + '/plan_' + UAV_NAME + '.yaml' if state_dir else '')" doc="plan state file to resume from and write ('' = none)"/>
  <arg name="config" default="$(find wall_building)/config/mission.yaml"/>
  <arg name="planning_config" default="$(find wall_building)/config/planning.yaml"/>
  <group ns="$(arg UAV_NAME)">
    <node pkg="wall_building" type="mission" name="mission" output="screen">
      <param name="uav_name" value="$(arg UAV_NAME)"/>
      <param name="config" value="$(arg config)"/>
      <param name="planning_config" value="$(arg planning_config)"/>
      <param name="arena" value="$(arg arena)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param name="map_from_arena" value="$(arg map_from_arena)"/>
      <param name="plan_file" value="$(arg plan_file)"/>
      <param name="uav2_waits" value="$(arg uav2_waits)"/>
      <param name="autostart" value="$(arg autostart)"/>
      <param name="scan" value="$(arg scan)"/>
      <param name="max_items" value="$(arg max_items)"/>
      <param name="gps_only" value="$(arg gps_only)"/>
    </node>
  </group>
</launch>
