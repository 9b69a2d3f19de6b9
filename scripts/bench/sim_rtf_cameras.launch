<!-- make bench (bench_sim_rtf_cameras.py): the simulator with three UAVs as fast as it can run,
     every camera streaming to an in-manager consumer (as the detector nodelets will). -->
<launch>
  <arg name="num_uavs" default="3"/>
  <include file="$(find wall_building)/launch/simulation.launch">
    <arg name="seed" value="1"/>
    <arg name="num_uavs" value="$(arg num_uavs)"/>
    <arg name="rtf" value="0"/>
  </include>
  <group ns="uav1">
    <node pkg="nodelet" type="nodelet" name="image_sink" args="load wall_building/ImageSink nodelet_manager">
      <rosparam param="topics">[rgbd/depth/image_rect_raw, bluefox/image_raw]</rosparam>
      <remap from="/clock" to="clock_unused"/>  <!-- the loader only holds the bond -->
    </node>
  </group>
  <group ns="uav2" if="$(eval int(num_uavs) >= 2)">
    <node pkg="nodelet" type="nodelet" name="image_sink" args="load wall_building/ImageSink nodelet_manager">
      <rosparam param="topics">[rgbd/depth/image_rect_raw, bluefox/image_raw]</rosparam>
      <remap from="/clock" to="clock_unused"/>  <!-- the loader only holds the bond -->
    </node>
  </group>
  <group ns="uav3" if="$(eval int(num_uavs) >= 3)">
    <node pkg="nodelet" type="nodelet" name="image_sink" args="load wall_building/ImageSink nodelet_manager">
      <rosparam param="topics">[rgbd/depth/image_rect_raw, bluefox/image_raw]</rosparam>
      <remap from="/clock" to="clock_unused"/>  <!-- the loader only holds the bond -->
    </node>
  </group>
</launch>
