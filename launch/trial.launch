<!-- The main job (make trial): simulator + UAVs + the trial node, which prints the summary and
     ends the launch when done.  Until the mission exists: take-off, a square, landing. -->
<launch>
  <arg name="arena" default="$(find wall_building)/config/arenas/default.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="num_uavs" default="3"/>
  <arg name="rtf" default="0" doc="max real-time factor; 0 = as fast as possible"/>
  <arg name="report" default=""/>
  <include file="$(find wall_building)/launch/simulation.launch">
    <arg name="arena" value="$(arg arena)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="num_uavs" value="$(arg num_uavs)"/>
    <arg name="rtf" value="$(arg rtf)"/>
    <arg name="lockstep_wait_for" value="/trial_flight"/>
  </include>
  <node pkg="wall_building" type="trial_flight" name="trial_flight" output="screen" required="true">
    <param name="arena" value="$(arg arena)"/>
    <param name="num_uavs" value="$(arg num_uavs)"/>
    <param name="report" value="$(arg report)"/>
  </node>
</launch>
