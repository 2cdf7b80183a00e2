<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>vision_msgs</name>
  <version>4.1.1</version>
  <description>
    The message definitions of vision_msgs 4.1.1 (ros-perception/vision_msgs, tag 4.1.1: the
    release for ROS 2 Jazzy), unchanged, built here because no wheel of them is on the package
    index. Same names, fields and constants, so the type hashes equal a real perception node's.
    Where a ROS 2 install already has vision_msgs, build that one instead (make VISION_MSGS=system).
  </description>
  <maintainer email="pushgrasp@example.com">pushgrasp developers</maintainer>
  <license>Apache License 2.0</license>
  <author email="adam.d.allevato@gmail.com">Adam Allevato</author>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
