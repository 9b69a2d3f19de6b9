<library path="lib/libwall_building_vision_nodelets">
  <class name="wall_building/Detector" type="wall_building::DetectorNodelet" base_class_type="nodelet::Nodelet">
    <description>
      Brick, wall and place detectors of one UAV (paper Sec. 5.2, 5.3, 6.1, 7.1) on the RealSense
      depth and mvBlueFOX fish-eye images: detections in the world frame, the UAV pose in the
      tracked brick's frame for the BRICK estimator, the place spot; modes via ~set_mode.
    </description>
  </class>
</library>
