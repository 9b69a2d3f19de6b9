cmake_minimum_required(VERSION 3.10)
project(wall_building)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  diagnostic_msgs geometry_msgs message_generation nav_msgs rosgraph_msgs sensor_msgs std_msgs
  std_srvs tf2_msgs visualization_msgs
  image_transport nodelet pluginlib roscpp)  # C++ nodelets (simulated cameras, detectors)

catkin_python_setup()

add_message_files(FILES
  ArenaMap.msg Body.msg BrickLine.msg ControlDiagnostics.msg ControlError.msg Detection.msg
  DetectionArray.msg GripperState.msg Heartbeat.msg LockstepAck.msg MapChannel.msg MassEstimate.msg
  PlanProgress.msg Reference.msg ReferenceStamped.msg RelayStatistics.msg RelayTopicStatistics.msg
  SimEvent.msg TrajectoryReference.msg WorldState.msg)
add_service_files(FILES
  GetArenaMap.srv GetClosestBrick.srv SetReference.srv SetString.srv SetTrajectory.srv)
generate_messages(DEPENDENCIES geometry_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES wall_building_render
  CATKIN_DEPENDS diagnostic_msgs geometry_msgs message_runtime nav_msgs
    rosgraph_msgs sensor_msgs std_msgs std_srvs tf2_msgs visualization_msgs
    image_transport nodelet pluginlib roscpp
  DEPENDS EIGEN3 OpenCV)

# ---- C++: simulated cameras (issue 3) ------------------------------------------------------------
# wall_building_render: ROS-free core (Eigen, OpenCV core) -- scene, OCam model, pinhole depth and
# fish-eye renderers, depth noise.  wall_building_render_nodelets: the thin nodelets over it.
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(wall_building_render
  src/render/scene.cpp src/render/ocam_model.cpp src/render/depth_renderer.cpp
  src/render/depth_noise.cpp src/render/depth_camera.cpp src/render/ground_texture.cpp
  src/render/fisheye_renderer.cpp)
target_include_directories(wall_building_render PUBLIC include)
target_include_directories(wall_building_render SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(wall_building_render ${OpenCV_LIBS})
target_compile_options(wall_building_render PRIVATE -O3 -fno-trapping-math -fno-math-errno)

add_library(wall_building_render_nodelets
  src/nodelets/sim_camera_base.cpp src/nodelets/sim_depth_camera.cpp src/nodelets/sim_fisheye_camera.cpp
  src/nodelets/image_sink.cpp)
target_include_directories(wall_building_render_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(wall_building_render_nodelets wall_building_render ${catkin_LIBRARIES})
add_dependencies(wall_building_render_nodelets ${PROJECT_NAME}_generate_messages_cpp)

# Benchmark executable (make bench: scripts/bench/bench_render.py runs it).
add_executable(render_bench src/render/bench/render_bench.cpp)
target_link_libraries(render_bench wall_building_render)

install(TARGETS wall_building_render wall_building_render_nodelets render_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # gtests of the core; executables test_render_* land in devel/lib/wall_building (run_tests.sh).
  foreach(T ocam depth noise fisheye robustness)
    catkin_add_gtest(test_render_${T} test/gtest/test_render_${T}.cpp)
    target_link_libraries(test_render_${T} wall_building_render ${OpenCV_LIBS} gtest_main)
  endforeach()
endif()
# ---- end C++: simulated cameras ------------------------------------------------------------------

# Python nodes (thin executables over src/wall_building).  scripts/ holds developer tools (install,
# build, test, benchmarks) that are not installed:
#catkin_lint: ignore uninstalled_script
catkin_install_python(PROGRAMS
  nodes/arena_tool nodes/detection_map nodes/plan_scan nodes/relay nodes/sim_world
  nodes/static_frames nodes/topological_mapper nodes/trial_flight
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB WB_ROSTESTS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/test/rostest/*.test)
  # rostests are run by scripts/run_tests.sh (one master each, in parallel); registering them
  # here keeps `catkin_make run_tests` working as well.
  foreach(T ${WB_ROSTESTS})
    add_rostest(${T})
  endforeach()
endif()
