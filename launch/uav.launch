<!-- What runs on one UAV (real or simulated).  A real UAV runs this file with its drivers and the
     MRS UAV System; in simulation, simulation.launch includes it once per UAV.  Every part sits
     behind an arg; the UAVs talk to each other only through the relay (relay/<peer>/...). -->
<launch>
  <arg name="UAV_NAME" default="$(optenv UAV_NAME uav1)"/>
  <arg name="team" default="uav1 uav2 uav3" doc="space-separated names of the team's UAVs"/>
  <arg name="arena" default="$(find wall_building)/config/arenas/default.yaml" doc="arena file (border, take-off area)"/>
  <arg name="frames_file" default="$(find wall_building)/config/uav_frames.yaml"/>
  <arg name="detectors" default="true" doc="brick, wall and place detectors (detectors.launch, issue 4)"/>
  <arg name="manager" default="nodelet_manager" doc="the UAV's nodelet manager (cameras) the detectors load into"/>
  <arg name="mapping" default="true" doc="detection map and topological mapper (mapping.launch, issue 5)"/>
  <arg name="state_dir" default="" doc="folder of what a restart needs: the missions' plan_UAV_NAME.yaml and the topological mapper's arena_map_UAV_NAME.yaml (written during the run, reloaded at start when present; '' = nothing written)"/>
  <arg name="map_file" default="$(eval state_dir + '/arena_map_' + UAV_NAME + '.yaml' if state_dir else '')" doc="where the topological mapper writes (and at start reloads) the arena map; '' = nowhere"/>
  <arg name="relay" default="true" doc="the inter-UAV relay (relay.launch, issue 6)"/>
  <arg name="relay_key_file" default="" doc="team key file of the relay (required with relay)"/>
  <arg name="relay_create_key" default="false" doc="create relay_key_file when missing (simulation only)"/>
  <arg name="relay_port_base" default="" doc="'' = the team addresses of config/relay.yaml; else loopback ports (simulation)"/>
  <arg name="mission" default="true" doc="the mission state machine (mission.launch, issue 7)"/>
  <arg name="mission_lockstep" default="false" doc="simulation: the world waits for the mission's decisions (repeatable runs)"/>
  <arg name="mission_autostart" default="false" doc="start without waiting for the mission/start service"/>
  <arg name="uav2_waits" default="false" doc="the paper's strategy: UAV2 waits until UAV1 and UAV3 have landed"/>
  <arg name="mission_gps_only" default="false" doc="ablation: the mission grasps without the BRICK estimator (GPS-only)"/>
  <arg name="mission_map_from_arena" default="false" doc="simulation tests only: the mission plans on the arena file's ground-truth map instead of the scanned one"/>
  <group ns="$(arg UAV_NAME)">
    <node pkg="wall_building" type="static_frames" name="static_frames" output="log">
      <param name="uav_name" value="$(arg UAV_NAME)"/>
      <param name="frames_file" value="$(arg frames_file)"/>
    </node>
  </group>
  <!-- Detectors (issue 4): a nodelet in the UAV's camera nodelet manager. -->
  <include file="$(find wall_building)/launch/detectors.launch" if="$(arg detectors)">
    <arg name="UAV_NAME" value="$(arg UAV_NAME)"/>
    <arg name="manager" value="$(arg manager)"/>
  </include>
  <!-- Mapping (issue 5): detection map and topological mapper. -->
  <include file="$(find wall_building)/launch/mapping.launch" if="$(arg mapping)">
    <arg name="UAV_NAME" value="$(arg UAV_NAME)"/>
    <arg name="team" value="$(arg team)"/>
    <arg name="arena" value="$(arg arena)"/>
    <arg name="map_file" value="$(arg map_file)"/>
  </include>
  <!-- Relay (issue 6): the only link between the UAVs. -->
  <include file="$(find wall_building)/launch/relay.launch" if="$(arg relay)">
    <arg name="UAV_NAME" value="$(arg UAV_NAME)"/>
    <arg name="team" value="$(arg team)"/>
    <arg name="key_file" value="$(arg relay_key_file)"/>
    <arg name="create_key" value="$(arg relay_create_key)"/>
    <arg name="port_base" value="$(arg relay_port_base)"/>
  </include>
  <!-- Mission (issue 7): the state machine of this UAV. -->
  <include file="$(find wall_building)/launch/mission.launch" if="$(arg mission)">
    <arg name="UAV_NAME" value="$(arg UAV_NAME)"/>
    <arg name="arena" value="$(arg arena)"/>
    <arg name="lockstep" value="$(arg mission_lockstep)"/>
    <arg name="autostart" value="$(arg mission_autostart)"/>
    <arg name="uav2_waits" value="$(arg uav2_waits)"/>
    <arg name="state_dir" value="$(arg state_dir)"/>
    <arg name="map_from_arena" value="$(arg mission_map_from_arena)"/>
    <arg name="gps_only" value="$(arg mission_gps_only)"/>
  </include>
</launch>
