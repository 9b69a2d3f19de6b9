<!-- What runs on one UAV (real or simulated).  A real UAV runs this file with its drivers and the
     MRS UAV System; in simulation, simulation.launch includes it once per UAV.  Later issues add
     the detectors, the detection map, the mission and the relay here. -->
<launch>
  <arg name="UAV_NAME" default="$(optenv UAV_NAME uav1)"/>
  <arg name="frames_file" default="$(find wall_building)/config/uav_frames.yaml"/>
  <arg name="detectors" default="true" doc="brick, wall and place detectors (detectors.launch, issue 4)"/>
  <arg name="manager" default="nodelet_manager" doc="the UAV's nodelet manager (cameras) the detectors load into"/>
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
</launch>
