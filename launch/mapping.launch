<!-- The mapping of one UAV (paper Sec. 5.4, 5.5): the detection map (bank of Kalman filters over
     the detector's `detections`) and the topological mapper (the arena map, built on request at
     the end of the scan with `get_arena_map {rebuild: true}` and shared with the team through the
     relay).  All names are relative to the UAV's namespace; other UAVs' current targets arrive
     through the relay as relay/<peer>/mission/target (5 m exclusion of Sec. 5.4), never from the
     peer's own namespace.  Thresholds: config/mapping.yaml.  Included by uav.launch (arg mapping).
     roslaunch wall_building mapping.launch UAV_NAME:=uav1 team:="uav1 uav2 uav3" -->
<launch>
  <arg name="UAV_NAME" default="$(optenv UAV_NAME uav1)"/>
  <arg name="team" default="uav1 uav2 uav3" doc="space-separated names of the team (the peers are all but UAV_NAME)"/>
  <arg name="arena" default="$(find wall_building)/config/arenas/default.yaml" doc="arena file: border (objects outside are dropped) and take-off area (its bricks are false positives)"/>
  <arg name="config" default="$(find wall_building)/config/mapping.yaml"/>
  <arg name="override_file" default="" doc="optional YAML with overrides of the detection_map / bricks / walls sections"/>
  <arg name="topological_mapper" default="true" doc="the arena map builder (needed on the UAV that scans)"/>
  <arg name="map_file" default="" doc="where the arena map is written (arena format); '' = not written"/>
  <arg name="reload" default="true" doc="publish the map in map_file at start (a restart does not scan again)"/>
  <arg name="publish_rate" default="1.0" doc="[Hz] detection map output rate"/>
  <group ns="$(arg UAV_NAME)">
    <node pkg="wall_building" type="detection_map" name="detection_map" output="screen">
      <param name="config" value="$(arg config)"/>
      <rosparam if="$(eval override_file != '')" command="load" file="$(arg override_file)"/>
      <param name="arena" value="$(arg arena)"/>
      <param name="publish_rate" value="$(arg publish_rate)"/>
      <rosparam param="other_target_topics" subst_value="true">$(eval str(['relay/%s/mission/target' % p for p in sorted(set(str(team).split()) - set([str(UAV_NAME)]))]))</rosparam>
    </node>
    <node if="$(arg topological_mapper)" pkg="wall_building" type="topological_mapper"
          name="topological_mapper" output="screen">
      <param name="config" value="$(arg config)"/>
      <rosparam if="$(eval override_file != '')" command="load" file="$(arg override_file)"/>
      <param name="arena" value="$(arg arena)"/>
      <param name="source_uav" value="$(arg UAV_NAME)"/>
      <param name="map_file" value="$(arg map_file)"/>
      <param name="reload" value="$(arg reload)"/>
    </node>
  </group>
</launch>
