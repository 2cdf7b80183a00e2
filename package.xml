<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pushgrasp_ros</name>
  <version>0.1.0</version>
  <description>Push-grasp planning for a 7-DoF Barrett WAM with a BarrettHand, or a Franka Panda with its gripper, under object pose uncertainty (Dogar and Srinivasa, IROS 2010).</description>
  <maintainer email="pushgrasp@example.com">pushgrasp developers</maintainer>
  <license>BSD-3-Clause</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>pushgrasp_msgs</exec_depend>
  <exec_depend>vision_msgs</exec_depend>
  <exec_depend>control_msgs</exec_depend>
  <exec_depend>action_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>coal</exec_depend>
  <exec_depend>ompl</exec_depend>
  <!-- launch/pushgrasp.launch.xml (a full ROS install) -->
  <exec_depend>ros2launch</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <!-- From PyPI (no rosdep keys): rosbags, mujoco, example-robot-data (toppra: the tests' reference only); see requirements.in -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
