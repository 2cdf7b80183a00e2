cmake_minimum_required(VERSION 3.16)
project(control_msgs)

# From control_msgs 5.8.0 (ros-controls/control_msgs, branch jazzy), unchanged: the action a
# joint trajectory controller serves and the two messages it needs.
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(action_msgs REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(trajectory_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/JointTolerance.msg"
  "msg/JointComponentTolerance.msg"
  "action/FollowJointTrajectory.action"
  DEPENDENCIES action_msgs builtin_interfaces std_msgs trajectory_msgs
)

# The ROS 2 wheels from PyPI export the include directory of the interpreter
# they were built with (/opt/python/...), which does not exist here: drop it.
# Harmless in a regular ROS 2 install (nothing matches).
get_directory_property(imported IMPORTED_TARGETS)
foreach(t ${imported})
  get_target_property(inc ${t} INTERFACE_INCLUDE_DIRECTORIES)
  if(inc)
    list(FILTER inc EXCLUDE REGEX "^/opt/python")
    set_target_properties(${t} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${inc}")
  endif()
endforeach()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
