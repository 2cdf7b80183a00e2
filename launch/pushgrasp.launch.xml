<?xml version="1.0"?>
<!--
  The push-grasp planning service, for a full ROS 2 Jazzy install (ros2 launch):

    ros2 launch pushgrasp_ros pushgrasp.launch.xml
    ros2 launch pushgrasp_ros pushgrasp.launch.xml params_file:=/path/to/my.yaml state_publisher:=false
    ros2 launch pushgrasp_ros pushgrasp.launch.xml robot:=panda

  The node publishes the world-rooted URDF on robot_description (latched); robot_state_publisher,
  started here with the same description (`pushgrasp urdf`), turns joint_states into TF so that
  RViz draws the arm in the node's frame_id (world).
-->
<launch>
  <arg name="params_file" default="$(find-pkg-share pushgrasp_ros)/config/pushgrasp.yaml" description="the node's parameters (ros__parameters of node pushgrasp)"/>
  <arg name="state_publisher" default="true" description="also start robot_state_publisher with the world-rooted URDF"/>
  <arg name="frame_id" default="world" description="the world link's name: the node's frame_id"/>
  <arg name="robot" default="wam_barrett" description="the robot: a name of config/robots/ (wam_barrett, panda, z1)"/>

  <node pkg="pushgrasp_ros" exec="pushgrasp_node" name="pushgrasp" output="screen">
    <param from="$(var params_file)"/>
    <param name="frame_id" value="$(var frame_id)"/>
    <param name="robot" value="$(var robot)"/>
  </node>

  <node if="$(var state_publisher)" pkg="robot_state_publisher" exec="robot_state_publisher" name="robot_state_publisher" output="screen">
    <param name="robot_description" value="$(command '$(find-pkg-prefix pushgrasp_ros)/lib/pushgrasp_ros/pushgrasp urdf --frame-id $(var frame_id) --robot $(var robot)')"/>
  </node>
</launch>
