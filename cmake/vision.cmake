# ---- C++: detectors (issue 4) ---------------------------------------------------------------------
# Included from CMakeLists.txt after the camera block (after catkin_package).
# wall_building_vision: ROS-free core (Eigen, OpenCV; the OCam model of wall_building_render).
# wall_building_vision_nodelets: the thin nodelet over it.  Tests test_vision_*, bench vision_bench.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(wall_building_vision
  src/vision/types.cpp src/vision/depth.cpp src/vision/shapes.cpp src/vision/wall_detector.cpp
  src/vision/depth_brick_detector.cpp src/vision/brick_colour.cpp src/vision/plate_detector.cpp
  src/vision/fusion.cpp src/vision/brick_relative_pose.cpp src/vision/place_detector.cpp
  src/vision/pipeline.cpp)
target_include_directories(wall_building_vision PUBLIC include)
target_include_directories(wall_building_vision SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(wall_building_vision wall_building_render ${OpenCV_LIBS})
target_compile_options(wall_building_vision PRIVATE -O3)

# Benchmark of latency and accuracy on rendered images (make bench: scripts/bench/bench_detect.py).
add_executable(vision_bench src/vision/bench/vision_bench.cpp)
target_link_libraries(vision_bench wall_building_vision wall_building_render)
target_compile_options(vision_bench PRIVATE -O2)

# --- ROS layer: mode service, dynamic_reconfigure, the nodelet --------------------------------------
# The mode service (srv/SetDetectorMode.srv) and cfg/Detection.cfg are generated in CMakeLists.txt
# (before catkin_package, as catkin requires).
add_library(wall_building_vision_nodelets
  src/nodelets/detector_core.cpp src/nodelets/detector_params.cpp src/nodelets/detector_nodelet.cpp)
target_include_directories(wall_building_vision_nodelets PRIVATE src/nodelets)
target_include_directories(wall_building_vision_nodelets SYSTEM PRIVATE ${CATKIN_DEVEL_PREFIX}/include ${catkin_INCLUDE_DIRS}
  ${dynamic_reconfigure_INCLUDE_DIRS} ${cv_bridge_INCLUDE_DIRS} ${tf2_ros_INCLUDE_DIRS} ${tf2_eigen_INCLUDE_DIRS})
target_link_libraries(wall_building_vision_nodelets wall_building_vision ${catkin_LIBRARIES}
  ${dynamic_reconfigure_LIBRARIES} ${cv_bridge_LIBRARIES} ${tf2_ros_LIBRARIES})
add_dependencies(wall_building_vision_nodelets ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

install(TARGETS wall_building_vision wall_building_vision_nodelets vision_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES vision_nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# gtests test_vision_* (built with the package so scripts/run_tests.sh finds them in devel/lib).
if(CATKIN_ENABLE_TESTING)
  foreach(T core rendered)
    catkin_add_executable_with_gtest(test_vision_${T} test/gtest/test_vision_${T}.cpp)
    target_include_directories(test_vision_${T} PRIVATE test/gtest)
    target_link_libraries(test_vision_${T} wall_building_vision wall_building_render ${OpenCV_LIBS} gtest_main)
  endforeach()
  catkin_add_executable_with_gtest(test_vision_fuzz test/gtest/test_vision_fuzz.cpp src/nodelets/detector_core.cpp)
  target_include_directories(test_vision_fuzz PRIVATE src/nodelets test/gtest)
  target_include_directories(test_vision_fuzz SYSTEM PRIVATE ${CATKIN_DEVEL_PREFIX}/include ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_vision_fuzz wall_building_vision ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_vision_fuzz ${PROJECT_NAME}_generate_messages_cpp)
endif()
# ---- end C++: detectors ---------------------------------------------------------------------------
