cmake_minimum_required(VERSION 3.10)
project(wall_building)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  diagnostic_msgs geometry_msgs message_generation nav_msgs rosgraph_msgs sensor_msgs std_msgs
  std_srvs tf2_msgs visualization_msgs)

catkin_python_setup()

add_message_files(FILES
  Body.msg ControlDiagnostics.msg ControlError.msg GripperState.msg LockstepAck.msg
  MassEstimate.msg Reference.msg ReferenceStamped.msg SimEvent.msg TrajectoryReference.msg
  WorldState.msg)
add_service_files(FILES SetReference.srv SetString.srv SetTrajectory.srv)
generate_messages(DEPENDENCIES geometry_msgs std_msgs)

catkin_package(CATKIN_DEPENDS diagnostic_msgs geometry_msgs message_runtime nav_msgs
  rosgraph_msgs sensor_msgs std_msgs std_srvs tf2_msgs visualization_msgs)

# Python nodes (thin executables over src/wall_building).  scripts/ holds developer tools (install,
# build, test, benchmarks) that are not installed:
#catkin_lint: ignore uninstalled_script
catkin_install_python(PROGRAMS
  nodes/arena_tool nodes/sim_world nodes/static_frames nodes/trial_flight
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
