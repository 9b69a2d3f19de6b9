cmake_minimum_required(VERSION 3.10)
project(wall_building)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs std_srvs geometry_msgs sensor_msgs nav_msgs visualization_msgs
  diagnostic_msgs rosgraph_msgs tf2_msgs)

catkin_python_setup()

add_message_files(FILES
  Reference.msg ReferenceStamped.msg TrajectoryReference.msg ControlDiagnostics.msg
  MassEstimate.msg ControlError.msg GripperState.msg Body.msg WorldState.msg SimEvent.msg
  LockstepAck.msg)
add_service_files(FILES SetReference.srv SetTrajectory.srv SetString.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs std_srvs geometry_msgs sensor_msgs
  nav_msgs visualization_msgs diagnostic_msgs rosgraph_msgs tf2_msgs)

file(GLOB WB_NODES ${PROJECT_SOURCE_DIR}/nodes/*)
catkin_install_python(PROGRAMS ${WB_NODES} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB WB_ROSTESTS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/test/rostest/*.test)
  # rostests are run by scripts/run_tests.sh (one master each, in parallel); registering them
  # here keeps `catkin_make run_tests` working as well.
  foreach(T ${WB_ROSTESTS})
    add_rostest(${T})
  endforeach()
endif()
