<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>control_msgs</name>
  <version>5.8.0</version>
  <description>
    The part of control_msgs 5.8.0 (ros-controls/control_msgs, branch jazzy) that
    FollowJointTrajectory needs: action/FollowJointTrajectory.action, msg/JointTolerance.msg and
    msg/JointComponentTolerance.msg, unchanged, built here because no wheel of them is on the
    package index. Same definitions, so the type hashes equal ros2_control's joint trajectory
    controller's. Where a ROS 2 install already has control_msgs, build that one instead
    (make CONTROL_MSGS=system).
  </description>
  <maintainer email="pushgrasp@example.com">pushgrasp developers</maintainer>
  <license>BSD-3-Clause</license>
  <author email="sglaser@willowgarage.com">Stuart Glaser</author>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>action_msgs</depend>
  <depend>builtin_interfaces</depend>
  <depend>std_msgs</depend>
  <depend>trajectory_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
