<!-- The detectors of one UAV (paper Sec. 5.2, 5.3, 6.1, 7.1): one nodelet, loaded into the UAV's
     nodelet manager (the one of sim_cameras.launch in simulation) so images pass without copies.
     Modes via <UAV>/detector/set_mode (wall_building/SetDetectorMode); thresholds in
     config/detection.yaml, field-tunable with dynamic_reconfigure.
     roslaunch wall_building detectors.launch UAV_NAME:=uav1 -->
<launch>
  <arg name="UAV_NAME" default="$(optenv UAV_NAME uav1)"/>
  <arg name="manager" default="nodelet_manager"/>
  <arg name="initial_mode" default="scan" doc="scan or off"/>
  <arg name="odom_to_tf" default="false" doc="true: take world -> body from estimation_manager/odom_main instead of tf (for a UAV without that tf; wrong while the BRICK estimator flies)"/>
  <arg name="detection_file" default="$(find wall_building)/config/detection.yaml"/>
  <arg name="ocam_file" default="$(find wall_building)/config/bluefox_ocam.yaml"/>
  <arg name="override_file" default="" doc="optional YAML with threshold overrides"/>
  <group ns="$(arg UAV_NAME)">
    <node pkg="nodelet" type="nodelet" name="detector" output="screen"
          args="load wall_building/Detector $(arg manager)">
      <rosparam command="load" file="$(arg detection_file)"/>
      <rosparam command="load" file="$(arg ocam_file)" ns="ocam"/>
      <rosparam if="$(eval override_file != '')" command="load" file="$(arg override_file)"/>
      <param name="body_frame" value="$(arg UAV_NAME)/fcu"/>
      <param name="initial_mode" value="$(arg initial_mode)"/>
      <param name="odom_to_tf" value="$(arg odom_to_tf)"/>
      <remap from="/clock" to="clock_unused"/>  <!-- the loader process only holds the bond: spare it the 200 Hz /clock -->
    </node>
  </group>
</launch>
