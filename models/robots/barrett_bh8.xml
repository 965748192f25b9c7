<!-- A Barrett BH8-262 hand for handrobot-sim (MuJoCo MJCF), written for this
     project; docs/robot.md describes it.

     Hand frame (the "hand" body): palm face at z = 0, +z out of the palm on the
     grasping side; the finger frames are those of Gil et al. eqs. 18-19: each
     finger's base body has its x axis along the finger's direction in the palm
     plane, the inner joint at l1 = 50 mm from the spread axis, links l2 = 70 mm
     and l3 = 56 mm. F1 and F2 turn about their spread axes (25 mm from the palm
     centre) in opposite senses, coupled by an equality constraint to one
     actuator, as the BH8's fourth motor drives both. Each finger's two joints
     have their own position servo; handrobot-sim couples them to the finger
     motor (eq. 16) and models the breakaway clutch.

     The hand hangs palm down from a mocap body (the arm), so a grasped object
     must be held against gravity. Masses follow the BH8's 1.18 kg: palm 0.8 kg,
     knuckle bases 0.05 kg, inner links 0.08 kg, outer links 0.04 kg.

     Contacts: the fingers (contype 1) touch the table and the object, not the
     palm (contype 2), which the real hand's knuckle housings keep them off; the
     knuckle bases (4) touch nothing; the object (3, affinity 11) touches fingers,
     palm, table and its post (8). -->
<mujoco model="barrett_bh8">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" cone="elliptic" impratio="5"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
  </visual>
  <default>
    <joint damping="0.02" armature="0.0005"/>
    <geom friction="1.2 0.01 0.0005" solref="0.004 1" solimp="0.95 0.99 0.001"/>
    <default class="link">
      <geom type="capsule" rgba="0.75 0.75 0.78 1"/>
    </default>
  </default>
  <asset>
    <texture name="floor" type="2d" builtin="checker" rgb1="0.35 0.38 0.42" rgb2="0.28 0.3 0.34"
             width="256" height="256"/>
    <material name="floor" texture="floor" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="0.3 -0.4 0.8" dir="-0.3 0.4 -0.8" diffuse="0.8 0.8 0.8"/>
    <light pos="-0.4 0.3 0.6" dir="0.4 -0.3 -0.6" diffuse="0.3 0.3 0.3"/>
    <geom name="table" type="plane" size="0.5 0.5 0.01" material="floor"/>
    <!-- A thin post holds the object up, so the fingertips can reach under it; two
         lips on top keep it from rolling off when one finger arrives first. The
         post touches only the object (contype 8). -->
    <geom name="post" type="box" size="0.01 0.006 0.0475" pos="0 0 0.0475" rgba="0.5 0.5 0.5 1"
          contype="8" conaffinity="0"/>
    <geom name="lip_a" type="box" size="0.01 0.003 0.003" pos="0 0.024 0.098"
          rgba="0.5 0.5 0.5 1" contype="8" conaffinity="0"/>
    <geom name="lip_b" type="box" size="0.01 0.003 0.003" pos="0 -0.024 0.098"
          rgba="0.5 0.5 0.5 1" contype="8" conaffinity="0"/>

    <body name="hand" mocap="true" pos="0 0 0.18" quat="0 1 0 0">
      <geom name="palm" type="cylinder" size="0.045 0.04" pos="0 0 -0.04" rgba="0.25 0.25 0.28 1"
            mass="0.8" contype="2" conaffinity="2"/>
      <geom name="palm_pad" type="box" size="0.03 0.03 0.003" pos="0 0 -0.003"
            rgba="0.15 0.15 0.15 1" mass="0" contype="2" conaffinity="2"/>

      <!-- F1: spread axis at (+25, +25) mm, points +y at spread 0 and turns towards +x. -->
      <body name="f1_base" pos="0.025 0.025 0" euler="0 0 90">
        <joint name="f1_spread" type="hinge" axis="0 0 -1" range="0 180"/>
        <geom class="link" fromto="0 0 0 0.05 0 0" size="0.013" mass="0.05" contype="4" conaffinity="0"/>
        <body name="f1_inner" pos="0.05 0 0">
          <joint name="f1_inner" type="hinge" axis="0 -1 0" range="2.46 142.46"/>
          <geom class="link" fromto="0 0 0 0.07 0 0" size="0.012" mass="0.08"/>
          <body name="f1_outer" pos="0.07 0 0">
            <joint name="f1_outer" type="hinge" axis="0 -1 0" range="50 130"/>
            <geom class="link" fromto="0 0 0 0.056 0 0" size="0.01" mass="0.04"/>
            <site name="f1_tip" pos="0.056 0 0"/>
          </body>
        </body>
      </body>

      <!-- F2: spread axis at (-25, +25) mm, points +y at spread 0 and turns towards -x. -->
      <body name="f2_base" pos="-0.025 0.025 0" euler="0 0 90">
        <joint name="f2_spread" type="hinge" axis="0 0 1" range="0 180"/>
        <geom class="link" fromto="0 0 0 0.05 0 0" size="0.013" mass="0.05" contype="4" conaffinity="0"/>
        <body name="f2_inner" pos="0.05 0 0">
          <joint name="f2_inner" type="hinge" axis="0 -1 0" range="2.46 142.46"/>
          <geom class="link" fromto="0 0 0 0.07 0 0" size="0.012" mass="0.08"/>
          <body name="f2_outer" pos="0.07 0 0">
            <joint name="f2_outer" type="hinge" axis="0 -1 0" range="50 130"/>
            <geom class="link" fromto="0 0 0 0.056 0 0" size="0.01" mass="0.04"/>
            <site name="f2_tip" pos="0.056 0 0"/>
          </body>
        </body>
      </body>

      <!-- F3: fixed, base at (0, -25) mm, points -y. -->
      <body name="f3_base" pos="0 -0.025 0" euler="0 0 -90">
        <geom class="link" fromto="0 0 0 0.05 0 0" size="0.013" mass="0.05" contype="4" conaffinity="0"/>
        <body name="f3_inner" pos="0.05 0 0">
          <joint name="f3_inner" type="hinge" axis="0 -1 0" range="2.46 142.46"/>
          <geom class="link" fromto="0 0 0 0.07 0 0" size="0.012" mass="0.08"/>
          <body name="f3_outer" pos="0.07 0 0">
            <joint name="f3_outer" type="hinge" axis="0 -1 0" range="50 130"/>
            <geom class="link" fromto="0 0 0 0.056 0 0" size="0.01" mass="0.04"/>
            <site name="f3_tip" pos="0.056 0 0"/>
          </body>
        </body>
      </body>
    </body>

    <!-- The object handrobot-sim can place between the fingers (--object): a
         cylinder on the post under the palm, axis along x, 15 mm below the palm
         face. Parked far away when not asked for. -->
    <body name="object" pos="0 0 0.13" euler="0 90 0">
      <freejoint name="object"/>
      <geom name="object" type="cylinder" size="0.035 0.07" mass="0.15" rgba="0.85 0.45 0.15 1"
            contype="3" conaffinity="11"/>
    </body>
  </worldbody>

  <equality>
    <joint joint1="f2_spread" joint2="f1_spread" polycoef="0 1 0 0 0"/>
  </equality>

  <actuator>
    <position name="f1_inner" joint="f1_inner" kp="4" forcerange="-1.5 1.5"/>
    <position name="f1_outer" joint="f1_outer" kp="2" forcerange="-0.8 0.8"/>
    <position name="f2_inner" joint="f2_inner" kp="4" forcerange="-1.5 1.5"/>
    <position name="f2_outer" joint="f2_outer" kp="2" forcerange="-0.8 0.8"/>
    <position name="f3_inner" joint="f3_inner" kp="4" forcerange="-1.5 1.5"/>
    <position name="f3_outer" joint="f3_outer" kp="2" forcerange="-0.8 0.8"/>
    <position name="spread" joint="f1_spread" kp="100" forcerange="-20 20"/>
  </actuator>
</mujoco>
