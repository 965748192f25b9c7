<?xml version="1.0"?>
<!-- The Barrett BH8-262 as a URDF, for RViz and ROS tools: the same kinematics
     as barrett_bh8.xml (MJCF, handrobot-sim), link for link and joint for joint
     (names, axes, zero positions and ranges; angles in radians here, degrees
     there), without the simulator's masses, contacts and object.
     tests/matcher/robot_sim/urdf_matches_mjcf_test.cc checks that both models
     put the fingertips at the same places. The hand frame: palm face at z = 0,
     +z out of the palm; barrett_ros publishes these joints' states. -->
<robot name="barrett_bh8">
  <material name="palm"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="metal"><color rgba="0.75 0.75 0.78 1"/></material>
  <link name="hand">
    <visual>
      <origin xyz="0 0 -0.04"/>
      <geometry><cylinder length="0.08" radius="0.045"/></geometry>
      <material name="palm"/>
    </visual>
  </link>
  <link name="f1_base">
    <visual>
      <origin xyz="0.025 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder length="0.05" radius="0.013"/></geometry>
      <material name="metal"/>
    </visual>
  </link>
  <joint name="f1_spread" type="revolute">
    <parent link="hand"/>
    <child link="f1_base"/>
    <origin xyz="0.025 0.025 0" rpy="0 0 1.570796"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.141593" effort="5" velocity="1.5"/>
  </joint>
  <link name="f1_inner">
    <visual>
      <origin xyz="0.035 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder length="0.07" radius="0.012"/></geometry>
      <material name="metal"/>
    </visual>
  </link>
  <joint name="f1_inner" type="revolute">
    <parent link="f1_base"/>
    <child link="f1_inner"/>
    <origin xyz="0.05 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.042935" upper="2.486396" effort="5" velocity="2.5"/>
  </joint>
  <link name="f1_outer">
    <visual>
      <origin xyz="0.028 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder length="0.056" radius="0.01"/></geometry>
      <material name="metal"/>
    </visual>
  </link>
  <joint name="f1_outer" type="revolute">
    <parent link="f1_inner"/>
    <child link="f1_outer"/>
    <origin xyz="0.07 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.872665" upper="2.268928" effort="5" velocity="2.5"/>
  </joint>
  <link name="f1_tip"/>
  <joint name="f1_tip" type="fixed">
    <parent link="f1_outer"/>
    <child link="f1_tip"/>
    <origin xyz="0.056 0 0"/>
  </joint>
  <link name="f2_base">
    <visual>
      <origin xyz="0.025 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder length="0.05" radius="0.013"/></geometry>
      <material name="metal"/>
    </visual>
  </link>
  <joint name="f2_spread" type="revolute">
    <parent link="hand"/>
    <child link="f2_base"/>
    <origin xyz="-0.025 0.025 0" rpy="0 0 1.570796"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="3.141593" effort="5" velocity="1.5"/>
  </joint>
  <link name="f2_inner">
    <visual>
      <origin xyz="0.035 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder length="0.07" radius="0.012"/></geometry>
      <material name="metal"/>
    </visual>
  </link>
  <joint name="f2_inner" type="revolute">
    <parent link="f2_base"/>
    <child link="f2_inner"/>
    <origin xyz="0.05 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.042935" upper="2.486396" effort="5" velocity="2.5"/>
  </joint>
  <link name="f2_outer">
    <visual>
      <origin xyz="0.028 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder length="0.056" radius="0.01"/></geometry>
      <material name="metal"/>
    </visual>
  </link>
  <joint name="f2_outer" type="revolute">
    <parent link="f2_inner"/>
    <child link="f2_outer"/>
    <origin xyz="0.07 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.872665" upper="2.268928" effort="5" velocity="2.5"/>
  </joint>
  <link name="f2_tip"/>
  <joint name="f2_tip" type="fixed">
    <parent link="f2_outer"/>
    <child link="f2_tip"/>
    <origin xyz="0.056 0 0"/>
  </joint>
  <link name="f3_base">
    <visual>
      <origin xyz="0.025 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder length="0.05" radius="0.013"/></geometry>
      <material name="metal"/>
    </visual>
  </link>
  <joint name="f3_base" type="fixed">
    <parent link="hand"/>
    <child link="f3_base"/>
    <origin xyz="0 -0.025 0" rpy="0 0 -1.570796"/>
  </joint>
  <link name="f3_inner">
    <visual>
      <origin xyz="0.035 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder length="0.07" radius="0.012"/></geometry>
      <material name="metal"/>
    </visual>
  </link>
  <joint name="f3_inner" type="revolute">
    <parent link="f3_base"/>
    <child link="f3_inner"/>
    <origin xyz="0.05 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.042935" upper="2.486396" effort="5" velocity="2.5"/>
  </joint>
  <link name="f3_outer">
    <visual>
      <origin xyz="0.028 0 0" rpy="0 1.570796 0"/>
      <geometry><cylinder length="0.056" radius="0.01"/></geometry>
      <material name="metal"/>
    </visual>
  </link>
  <joint name="f3_outer" type="revolute">
    <parent link="f3_inner"/>
    <child link="f3_outer"/>
    <origin xyz="0.07 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.872665" upper="2.268928" effort="5" velocity="2.5"/>
  </joint>
  <link name="f3_tip"/>
  <joint name="f3_tip" type="fixed">
    <parent link="f3_outer"/>
    <child link="f3_tip"/>
    <origin xyz="0.056 0 0"/>
  </joint>
</robot>
