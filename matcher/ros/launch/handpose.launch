<!-- The two nodes of the second paper's system: the estimator on two cameras and
     the BH8 over its serial line, the estimator's guarded command driving the hand.
       roslaunch handpose_ros handpose.launch db:=DB.h5 cam0:=SRC cam1:=SRC device:=/dev/ttyUSB0
     Leave cam0/cam1 empty to take sensor_msgs/Image from /handpose/cam0/image and
     /handpose/cam1/image instead. -->
<launch>
  <arg name="db"/>
  <arg name="cam0" default=""/>
  <arg name="cam1" default=""/>
  <arg name="device"/>
  <arg name="baud" default="9600"/>
  <arg name="hand" default="right"/>
  <arg name="realtime" default="false"/>
  <arg name="wait_for_subscribers" default="0"/>
  <node pkg="handpose_ros" type="barrett_ros" name="barrett" output="screen" required="true">
    <param name="device" value="$(arg device)"/>
    <param name="baud" value="$(arg baud)"/>
    <remap from="command" to="/handpose/barrett_command"/>
  </node>
  <node pkg="handpose_ros" type="handpose_ros" name="handpose" output="screen" required="true">
    <param name="db" value="$(arg db)"/>
    <param name="cam0" value="$(arg cam0)"/>
    <param name="cam1" value="$(arg cam1)"/>
    <param name="hand" value="$(arg hand)"/>
    <param name="realtime" value="$(arg realtime)"/>
    <param name="wait_for_subscribers" value="$(arg wait_for_subscribers)"/>
  </node>
</launch>
