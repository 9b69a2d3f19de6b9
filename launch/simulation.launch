<!-- The embedded simulator with N UAVs (default 3) and the per-UAV graph of uav.launch.
     roslaunch wall_building simulation.launch arena:=FILE seed:=N num_uavs:=3 rtf:=1.0 -->
<launch>
  <arg name="arena" default="$(find wall_building)/config/arenas/default.yaml"/>
  <arg name="seed" default="0"/>
  <arg name="num_uavs" default="3"/>
  <arg name="rtf" default="1.0" doc="max real-time factor; 0 = as fast as possible"/>
  <arg name="sim_config" default="$(find wall_building)/config/sim.yaml"/>
  <param name="/use_sim_time" value="true"/>

  <node pkg="wall_building" type="sim_world" name="sim_world" output="screen" required="true">
    <rosparam command="load" file="$(arg sim_config)"/>
    <param name="arena" value="$(arg arena)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="num_uavs" value="$(arg num_uavs)"/>
    <param name="max_real_time_factor" value="$(arg rtf)"/>
  </node>

  <include file="$(find wall_building)/launch/uav.launch">
    <arg name="UAV_NAME" value="uav1"/>
  </include>
  <include file="$(find wall_building)/launch/uav.launch" if="$(eval int(num_uavs) >= 2)">
    <arg name="UAV_NAME" value="uav2"/>
  </include>
  <include file="$(find wall_building)/launch/uav.launch" if="$(eval int(num_uavs) >= 3)">
    <arg name="UAV_NAME" value="uav3"/>
  </include>
</launch>
