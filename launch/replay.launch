<!-- Detection and mapping of one UAV on a recorded flight (issue 5): `rosbag play` (with the bag clock) of the
     camera images, camera infos and tf of the bag, the UAV's detector in its own nodelet manager
     and mapping.launch, on sim time.  The bag needs (UAV = UAV_NAME): /tf, /tf_static,
     /UAV/rgbd/depth/image_rect_raw, /UAV/rgbd/depth/camera_info, /UAV/bluefox/image_raw (the
     OCam model comes from config/bluefox_ocam.yaml); nothing else of it (e.g. the recorded
     detections) is played.  Played with wait-for-subscribers: no frame is lost at the start.
     roslaunch wall_building replay.launch bag:=/path/scan.bag arena:=FILE [rate:=0.5] [out_bag:=FILE] -->
<launch>
  <arg name="bag"/>
  <arg name="UAV_NAME" default="uav1"/>
  <arg name="arena" default="$(find wall_building)/config/arenas/default.yaml"/>
  <arg name="rate" default="1.0" doc="playback rate; below 1 when the detector cannot keep up (no frame is then dropped)"/>
  <arg name="map_file" default="" doc="where the topological mapper writes the map"/>
  <arg name="out_bag" default="" doc="'' or a bag file that records the replay's detections and detection map"/>
  <arg name="required" default="false" doc="true: the launch ends when the bag is played"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="rosbag_play" output="screen" required="$(arg required)"
        args="--clock --quiet --wait-for-subscribers -r $(arg rate) $(arg bag) --topics /tf /tf_static
              /$(arg UAV_NAME)/rgbd/depth/image_rect_raw /$(arg UAV_NAME)/rgbd/depth/camera_info
              /$(arg UAV_NAME)/bluefox/image_raw"/>
  <group ns="$(arg UAV_NAME)">
    <rosparam command="load" file="$(find wall_building)/config/bluefox_ocam.yaml" ns="bluefox/ocam"/>
    <node pkg="nodelet" type="nodelet" name="nodelet_manager" args="manager" output="screen">
      <param name="num_worker_threads" value="2"/>
    </node>
  </group>
  <include file="$(find wall_building)/launch/detectors.launch">
    <arg name="UAV_NAME" value="$(arg UAV_NAME)"/>
    <arg name="manager" value="nodelet_manager"/>
  </include>
  <include file="$(find wall_building)/launch/mapping.launch">
    <arg name="UAV_NAME" value="$(arg UAV_NAME)"/>
    <arg name="arena" value="$(arg arena)"/>
    <arg name="map_file" value="$(arg map_file)"/>
    <arg name="reload" value="false"/>
  </include>
  <node if="$(eval out_bag != '')" pkg="rosbag" type="record" name="rosbag_record_replay" output="log"
        args="-O $(arg out_bag) /$(arg UAV_NAME)/detections /$(arg UAV_NAME)/detection_map"/>
</launch>
