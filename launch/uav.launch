<!-- What runs on one UAV (real or simulated).  A real UAV runs this file with its drivers and the
     MRS UAV System; in simulation, simulation.launch includes it once per UAV.  Later issues add
     the detectors, the detection map, the mission and the relay here. -->
<launch>
  <arg name="UAV_NAME" default="$(optenv UAV_NAME uav1)"/>
  <arg name="frames_file" default="$(find wall_building)/config/uav_frames.yaml"/>
  <group ns="$(arg UAV_NAME)">
    <node pkg="wall_building" type="static_frames" name="static_frames" output="log">
      <param name="uav_name" value="$(arg UAV_NAME)"/>
      <param name="frames_file" value="$(arg frames_file)"/>
    </node>
  </group>
</launch>
