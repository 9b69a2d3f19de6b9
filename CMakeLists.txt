cmake_minimum_required(VERSION 3.10)
project(wall_building)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  cv_bridge diagnostic_msgs dynamic_reconfigure geometry_msgs image_transport message_generation
  nav_msgs nodelet pluginlib roscpp rosgraph_msgs sensor_msgs std_msgs std_srvs tf2_eigen tf2_msgs
  tf2_ros visualization_msgs)
# C++ (simulated cameras, issue 3; detectors): the ROS-free cores use Eigen and OpenCV.
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

catkin_python_setup()

add_message_files(FILES
  ArenaMap.msg Body.msg BrickLine.msg ControlDiagnostics.msg ControlError.msg Detection.msg
  DetectionArray.msg GripperState.msg Heartbeat.msg LockstepAck.msg MapChannel.msg MassEstimate.msg
  MissionStatus.msg PlanProgress.msg Reference.msg ReferenceStamped.msg RelayStatistics.msg RelayTopicStatistics.msg
  SimEvent.msg TrajectoryReference.msg WorldState.msg)
add_service_files(FILES
  GetArenaMap.srv GetClosestBrick.srv SetDetectorMode.srv SetReference.srv SetString.srv
  SetTrajectory.srv)
generate_messages(DEPENDENCIES geometry_msgs std_msgs)
generate_dynamic_reconfigure_options(cfg/Detection.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_render
  CATKIN_DEPENDS cv_bridge diagnostic_msgs dynamic_reconfigure geometry_msgs image_transport
    message_runtime nav_msgs nodelet pluginlib roscpp rosgraph_msgs sensor_msgs std_msgs std_srvs
    tf2_eigen tf2_msgs tf2_ros visualization_msgs
  DEPENDS EIGEN3 OpenCV)

# ---- C++: simulated cameras (issue 3) ------------------------------------------------------------
# ${PROJECT_NAME}_render: ROS-free core (Eigen, OpenCV) -- scene, OCam model, pinhole depth and
# fish-eye renderers, depth noise.  ${PROJECT_NAME}_render_nodelets: the thin nodelets over it.
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
add_library(${PROJECT_NAME}_render
  src/render/depth_camera.cpp src/render/depth_noise.cpp src/render/depth_renderer.cpp
  src/render/fisheye_boxes.cpp src/render/fisheye_renderer.cpp src/render/ground_texture.cpp
  src/render/ocam_model.cpp src/render/scene.cpp)
target_link_libraries(${PROJECT_NAME}_render ${OpenCV_LIBS})
# Hot loops: -O3 vectorises them; nothing here relies on FP exceptions or errno.
target_compile_options(${PROJECT_NAME}_render PRIVATE -O3 -fno-trapping-math -fno-math-errno)

add_library(${PROJECT_NAME}_render_nodelets
  src/nodelets/image_sink.cpp src/nodelets/sim_camera_base.cpp src/nodelets/sim_depth_camera.cpp
  src/nodelets/sim_fisheye_camera.cpp)
target_link_libraries(${PROJECT_NAME}_render_nodelets ${PROJECT_NAME}_render ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_render_nodelets ${PROJECT_NAME}_generate_messages_cpp)

# Benchmark executable (make bench: scripts/bench/bench_render.py runs it).
add_executable(render_bench src/render/bench/render_bench.cpp)
target_link_libraries(render_bench ${PROJECT_NAME}_render)

install(TARGETS render_bench ${PROJECT_NAME}_render ${PROJECT_NAME}_render_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # gtests of the core; executables test_render_* land in devel/lib/wall_building (run_tests.sh).
  foreach(T depth fisheye noise ocam robustness)
    catkin_add_gtest(test_render_${T} test/gtest/test_render_${T}.cpp)
    target_link_libraries(test_render_${T} ${PROJECT_NAME}_render ${OpenCV_LIBS} gtest_main)
  endforeach()
endif()
# ---- end C++: simulated cameras ------------------------------------------------------------------
include(cmake/vision.cmake)

# Python nodes (thin executables over src/wall_building).  scripts/ holds developer tools (install,
# build, test, benchmarks) that are not installed:
#catkin_lint: ignore uninstalled_script
catkin_install_python(PROGRAMS
  nodes/arena_tool nodes/detection_map nodes/evaluate_mapping nodes/mission nodes/plan_scan nodes/relay
  nodes/run_trial nodes/sim_world nodes/static_frames nodes/topological_mapper nodes/trial_flight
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
