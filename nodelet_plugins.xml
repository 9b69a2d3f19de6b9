<library path="lib/libwall_building_render_nodelets">
  <class name="wall_building/SimDepthCamera" type="wall_building::SimDepthCamera" base_class_type="nodelet::Nodelet">
    <description>
      Simulated Intel RealSense D435 depth camera of one UAV: renders /sim/world_state from the
      UAV's true pose (848x480 16UC1 [mm], z^2 stereo noise, invalid bands, occlusion shadows,
      dropouts) on rgbd/depth/image_rect_raw + camera_info, only while subscribed.
    </description>
  </class>
  <class name="wall_building/SimFisheyeCamera" type="wall_building::SimFisheyeCamera" base_class_type="nodelet::Nodelet">
    <description>
      Simulated mvBlueFOX + Sunex DSL215 fish-eye colour camera of one UAV: renders /sim/world_state
      through the OCamCalib model (752x480 bgr8) on bluefox/image_raw + camera_info, only while
      subscribed.
    </description>
  </class>
  <class name="wall_building/ImageSink" type="wall_building::ImageSink" base_class_type="nodelet::Nodelet">
    <description>
      Counts the images of the topics in ~topics, received in its manager without copies: a
      stand-in consumer for benchmarks and tests of the simulated cameras.
    </description>
  </class>
</library>
