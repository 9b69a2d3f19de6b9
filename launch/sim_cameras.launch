<!-- The simulated cameras of one UAV: one nodelet manager per UAV with the depth (RealSense D435)
     and colour (mvBlueFOX fish-eye) renderers; the detector nodelets load into the same manager
     (arg manager) and get the images without copies.  Each camera renders only while its image
     has subscribers.  Included per UAV by simulation.launch (arg cameras).
     roslaunch wall_building sim_cameras.launch UAV_NAME:=uav1 -->
<launch>
  <arg name="UAV_NAME" default="$(optenv UAV_NAME uav1)"/>
  <arg name="seed" default="0"/>
  <arg name="lockstep" default="true" doc="the world waits for every frame (results independent of machine speed)"/>
  <arg name="lockstep_lag" default="3.0" doc="[frame periods] how far the world may run ahead while a frame renders"/>
  <arg name="manager" default="nodelet_manager"/>
  <arg name="cameras_file" default="$(find wall_building)/config/cameras.yaml"/>
  <arg name="ocam_file" default="$(find wall_building)/config/bluefox_ocam.yaml"/>
  <arg name="frames_file" default="$(find wall_building)/config/uav_frames.yaml"/>
  <group ns="$(arg UAV_NAME)">
    <!-- The OCam model where the camera and the brick detector both read it. -->
    <rosparam command="load" file="$(arg ocam_file)" ns="bluefox/ocam"/>
    <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
      <param name="num_worker_threads" value="4"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="sim_depth_camera" output="screen"
          args="load wall_building/SimDepthCamera $(arg manager)">
      <rosparam command="load" file="$(arg cameras_file)"/>
      <rosparam command="load" file="$(arg frames_file)" ns="uav_frames"/>
      <param name="uav_name" value="$(arg UAV_NAME)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param name="lockstep_lag" value="$(arg lockstep_lag)"/>
      <remap from="sim/world_state" to="/sim/world_state"/>
      <remap from="sim/lockstep/ack" to="/sim/lockstep/ack"/>
      <!-- The loader process only holds the bond (steady timers): spare it the 200 Hz /clock. -->
      <remap from="/clock" to="clock_unused"/>
    </node>
    <node pkg="nodelet" type="nodelet" name="sim_fisheye_camera" output="screen"
          args="load wall_building/SimFisheyeCamera $(arg manager)">
      <rosparam command="load" file="$(arg cameras_file)"/>
      <rosparam command="load" file="$(arg frames_file)" ns="uav_frames"/>
      <param name="uav_name" value="$(arg UAV_NAME)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="lockstep" value="$(arg lockstep)"/>
      <param name="lockstep_lag" value="$(arg lockstep_lag)"/>
      <remap from="sim/world_state" to="/sim/world_state"/>
      <remap from="sim/lockstep/ack" to="/sim/lockstep/ack"/>
      <!-- The loader process only holds the bond (steady timers): spare it the 200 Hz /clock. -->
      <remap from="/clock" to="clock_unused"/>
    </node>
  </group>
</launch>
