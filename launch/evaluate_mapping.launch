<!-- One run of evaluate_mapping (issue 5): the simulator with cameras and detectors, the mapping
     of uav1 (the scanning UAV; the others wait on the ground, in view), and the scanning flight,
     which writes result_file and ends the launch.  Started by `rosrun wall_building
     evaluate_mapping`, one master per run. -->
<launch>
  <arg name="arena"/>
  <arg name="seed" default="0"/>
  <arg name="result_file"/>
  <arg name="map_file" default=""/>
  <arg name="detection_map_file" default=""/>
  <arg name="rtf" default="0" doc="0 = as fast as the cameras allow (lockstep keeps the run repeatable)"/>
  <include file="$(find wall_building)/launch/simulation.launch">
    <arg name="arena" value="$(arg arena)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="num_uavs" value="3"/>
    <arg name="rtf" value="$(arg rtf)"/>
    <arg name="cameras" value="true"/>
    <!-- only uav1's detector: sim_world subscribes every UAV's brick measurement output, which
         would keep the waiting UAVs' detectors and cameras busy -->
    <arg name="detectors" value="false"/>
    <arg name="mapping" value="false"/>
    <arg name="relay" value="false"/>
    <arg name="lockstep_wait_for" value="/evaluate_mapping_flight"/>
  </include>
  <include file="$(find wall_building)/launch/detectors.launch">
    <arg name="UAV_NAME" value="uav1"/>
  </include>
  <include file="$(find wall_building)/launch/mapping.launch">
    <arg name="UAV_NAME" value="uav1"/>
    <arg name="arena" value="$(arg arena)"/>
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="reload" value="false"/>
  </include>
  <node pkg="wall_building" type="evaluate_mapping" name="evaluate_mapping_flight" output="screen"
        required="true" args="--flight">
    <param name="arena" value="$(arg arena)"/>
    <param name="result_file" value="$(arg result_file)"/>
    <param name="detection_map_file" value="$(arg detection_map_file)"/>
  </node>
</launch>
