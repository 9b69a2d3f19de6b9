<!-- The relay of one UAV (issue 6; paper Sec. 4.2 nimbro_network): carries the topics of
     config/relay.yaml between the UAVs' ROS masters (UDP/TCP, HMAC-SHA256 with the team key) and
     publishes the peers' topics as relay/<peer>/<topic> in this UAV's namespace.  The UAVs talk
     only through it, also in the single-master simulation (over loopback).
     Real UAV:   roslaunch wall_building relay.launch UAV_NAME:=uav1 key_file:=/etc/wall_building/team.key
     Simulation: simulation.launch passes port_base (loopback ports) and a key file it creates. -->
<launch>
  <arg name="UAV_NAME" default="$(optenv UAV_NAME uav1)"/>
  <arg name="config" default="$(find wall_building)/config/relay.yaml"/>
  <arg name="key_file" doc="team key file (shared by all UAVs; make one with: rosrun wall_building relay --generate-key FILE)"/>
  <arg name="create_key" default="false" doc="true: create key_file with a random key when missing (simulation only)"/>
  <arg name="team" default="uav1 uav2 uav3" doc="with port_base: space-separated names of the team"/>
  <arg name="port_base" default="" doc="'' = the team of config (real addresses); else a loopback team: the k-th name of team on port port_base + k (simulation)"/>
  <group ns="$(arg UAV_NAME)">
    <node pkg="wall_building" type="relay" name="relay" output="screen">
      <rosparam command="load" file="$(arg config)"/>
      <rosparam if="$(eval port_base != '')" param="team" subst_value="true">$(eval str([{'name': n, 'host': '127.0.0.1', 'port': b + k} for k, n, b in zip(range(100), str(team).split(), [int(port_base)] * 100)]))</rosparam>
      <param name="uav_name" value="$(arg UAV_NAME)"/>
      <param name="key_file" value="$(arg key_file)"/>
      <param name="create_key" value="$(arg create_key)"/>
    </node>
  </group>
</launch>
