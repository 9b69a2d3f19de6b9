# ---- C++: detectors (issue 4) ---------------------------------------------------------------------
# Included from CMakeLists.txt after the camera block (after catkin_package).
# ${PROJECT_NAME}_vision: ROS-free core (Eigen, OpenCV; the OCam model of ${PROJECT_NAME}_render).
# ${PROJECT_NAME}_vision_nodelets: the thin nodelet over it.  Tests test_vision_*, bench vision_bench.
add_library(${PROJECT_NAME}_vision
  src/vision/brick_colour.cpp src/vision/brick_relative_pose.cpp src/vision/depth.cpp
  src/vision/depth_brick_detector.cpp src/vision/fusion.cpp src/vision/pipeline.cpp
  src/vision/place_channel.cpp src/vision/place_detector.cpp src/vision/place_levels.cpp src/vision/place_memory.cpp src/vision/plate_detector.cpp src/vision/plate_layer.cpp src/vision/plate_orange.cpp
  src/vision/shapes.cpp
  src/vision/types.cpp src/vision/wall_detector.cpp)
# include/, Eigen and OpenCV come from CMakeLists.txt's include_directories() (catkin_package
# exports include/ and DEPENDS EIGEN3 OpenCV).
target_link_libraries(${PROJECT_NAME}_vision ${PROJECT_NAME}_render ${OpenCV_LIBS})
target_compile_options(${PROJECT_NAME}_vision PRIVATE -O3)

# Benchmark of latency and accuracy on rendered images (make bench: scripts/bench/bench_detect.py).
add_executable(vision_bench src/vision/bench/vision_bench.cpp)
target_link_libraries(vision_bench ${PROJECT_NAME}_vision ${PROJECT_NAME}_render)
target_compile_options(vision_bench PRIVATE -O2)

# --- ROS layer: mode service, dynamic_reconfigure, the nodelet --------------------------------------
# The mode service (srv/SetDetectorMode.srv) and cfg/Detection.cfg are generated in CMakeLists.txt
# (before catkin_package, as catkin requires).
add_library(${PROJECT_NAME}_vision_nodelets
  src/nodelets/detector_core.cpp src/nodelets/detector_nodelet.cpp src/nodelets/detector_params.cpp)
target_include_directories(${PROJECT_NAME}_vision_nodelets PRIVATE src/nodelets)
# (cv_bridge, dynamic_reconfigure, tf2_ros, tf2_eigen are catkin components of CMakeLists.txt)
target_include_directories(${PROJECT_NAME}_vision_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_vision_nodelets ${PROJECT_NAME}_vision ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_vision_nodelets ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

install(TARGETS vision_bench ${PROJECT_NAME}_vision ${PROJECT_NAME}_vision_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES vision_nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# gtests test_vision_* (built with the package so scripts/run_tests.sh finds them in devel/lib).
if(CATKIN_ENABLE_TESTING)
  foreach(T core rendered place place_spots place_levels layer ground)
    catkin_add_executable_with_gtest(test_vision_${T} test/gtest/test_vision_${T}.cpp)
    target_include_directories(test_vision_${T} PRIVATE test/gtest)
    target_link_libraries(test_vision_${T} ${PROJECT_NAME}_vision ${PROJECT_NAME}_render ${OpenCV_LIBS} gtest_main)
  endforeach()
  catkin_add_executable_with_gtest(test_vision_fuzz test/gtest/test_vision_fuzz.cpp src/nodelets/detector_core.cpp)
  target_include_directories(test_vision_fuzz PRIVATE src/nodelets test/gtest)
  target_include_directories(test_vision_fuzz SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_vision_fuzz ${PROJECT_NAME}_vision ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_vision_fuzz ${PROJECT_NAME}_generate_messages_cpp)
endif()
# ---- end C++: detectors ---------------------------------------------------------------------------
