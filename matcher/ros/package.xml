<?xml version="1.0"?>
<!-- The ROS package of handpose's nodes, so that roslaunch and rosrun find them. -->
<package format="2">
  <name>handpose_ros</name>
  <version>0.2.0</version>
  <description>Two-camera hand pose estimation driving a Barrett BH8: the estimator node
    (handpose_ros) and the BH8 serial driver node (barrett_ros).</description>
  <maintainer email="handpose@example.org">handpose developers</maintainer>
  <license>MIT</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2_msgs</depend>
</package>
