cmake_minimum_required(VERSION 3.16)
project(vision_msgs)

# vision_msgs 4.1.1's interfaces (ros-perception/vision_msgs, tag 4.1.1, vision_msgs/msg/),
# copied unchanged; its C++ helper header and tests are not needed here.
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/BoundingBox2D.msg"
  "msg/BoundingBox2DArray.msg"
  "msg/BoundingBox3D.msg"
  "msg/BoundingBox3DArray.msg"
  "msg/Classification.msg"
  "msg/Detection2DArray.msg"
  "msg/Detection2D.msg"
  "msg/Detection3DArray.msg"
  "msg/Detection3D.msg"
  "msg/LabelInfo.msg"
  "msg/ObjectHypothesis.msg"
  "msg/ObjectHypothesisWithPose.msg"
  "msg/VisionClass.msg"
  "msg/Point2D.msg"
  "msg/Pose2D.msg"
  "msg/VisionInfo.msg"
  DEPENDENCIES std_msgs geometry_msgs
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
