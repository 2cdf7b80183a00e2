<?xml version="1.0"?>
<!--
  Barrett WAM 7-DoF arm with a BarrettHand BH8-280, written for pushgrasp.

  Sources (shared/notes/robot-facts.md):
    [DH]   Barrett WAM User's Manual, Table 5: standard DH (a, alpha, d), no theta offsets,
           zero pose = arm straight up.  Joint i+1's origin below is DH row i:
           xyz = (a_i, 0, d_i), rpy = (alpha_i, 0, 0).
    [LIM]  Barrett WAM User's Manual, Table 6 (position limits).
    [VEL]  HERB driver defaults (velocity limits).
    [GEO]  public meshes and HERB's CHOMP spheres (collision radii, padded values used).
    [BH]   BarrettHand BH8-280 datasheet numbers as collected in robot-facts.md.
    [PG]   pushgrasp modelling choice, the same number as pushgrasp_ros/hand/barrett.py
           (BarrettHandGeometry), which test/robot/test_model.py checks against this file.
  Effort values are nominal placeholders (kinematics only; not used by the planner).
-->
<robot name="wam_barrett">

  <!-- ============================ WAM arm ============================ -->
  <link name="wam_base">
    <!-- base block about 0.36 x 0.28 x 0.16 m [DH/robot-facts] -->
    <collision name="wam_base_block">
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.36 0.28 0.16"/></geometry>
    </collision>
  </link>

  <!-- J1: shoulder yaw; shoulder (J1/J2 axes) 0.346 m above the base's bottom [DH/robot-facts] -->
  <joint name="wam_j1" type="revolute">
    <parent link="wam_base"/>
    <child link="wam_link1"/>
    <origin xyz="0 0 0.346" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" velocity="0.75" effort="100"/> <!-- [LIM] [VEL] -->
  </joint>
  <link name="wam_link1">
    <!-- shoulder housing: sphere r 0.15 [GEO] -->
    <collision name="wam_shoulder">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.15"/></geometry>
    </collision>
  </link>

  <!-- J2: shoulder pitch; DH row 1: a=0, alpha=-pi/2, d=0 [DH] -->
  <joint name="wam_j2" type="revolute">
    <parent link="wam_link1"/>
    <child link="wam_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" velocity="0.75" effort="100"/> <!-- [LIM] [VEL] -->
  </joint>
  <link name="wam_link2"/>

  <!-- J3: upper-arm roll; DH row 2: a=0, alpha=pi/2, d=0 [DH] -->
  <joint name="wam_j3" type="revolute">
    <parent link="wam_link2"/>
    <child link="wam_link3"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" velocity="2.0" effort="50"/> <!-- [LIM] [VEL] -->
  </joint>
  <link name="wam_link3">
    <!-- upper arm, 0.55 m along z (d3) [DH]; cylinder r 0.06 (0.045 padded) [GEO];
         starts 0.15 m out, clear of the shoulder sphere -->
    <collision name="wam_upper_arm">
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.40"/></geometry>
    </collision>
  </link>

  <!-- J4: elbow; DH row 3: a=0.045, alpha=-pi/2, d=0.55 [DH] -->
  <joint name="wam_j4" type="revolute">
    <parent link="wam_link3"/>
    <child link="wam_link4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" velocity="2.0" effort="50"/> <!-- [LIM] [VEL] -->
  </joint>
  <link name="wam_link4">
    <!-- elbow: sphere r 0.10 [GEO], centred between the upper arm and forearm axes -->
    <collision name="wam_elbow">
      <origin xyz="-0.0225 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.10"/></geometry>
    </collision>
  </link>

  <!-- J5: forearm roll; DH row 4: a=-0.045, alpha=pi/2, d=0 [DH] -->
  <joint name="wam_j5" type="revolute">
    <parent link="wam_link4"/>
    <child link="wam_link5"/>
    <origin xyz="-0.045 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" velocity="2.5" effort="20"/> <!-- [LIM] [VEL] -->
  </joint>
  <link name="wam_link5">
    <!-- forearm, 0.30 m along z (d5) [DH]; cylinder r 0.06 (0.05 padded) [GEO]; from the
         elbow sphere to the wrist -->
    <collision name="wam_forearm">
      <origin xyz="0 0 0.17" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.18"/></geometry>
    </collision>
  </link>

  <!-- J6: wrist pitch; DH row 5: a=0, alpha=-pi/2, d=0.30 [DH] -->
  <joint name="wam_j6" type="revolute">
    <parent link="wam_link5"/>
    <child link="wam_link6"/>
    <origin xyz="0 0 0.3" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" velocity="2.5" effort="20"/> <!-- [LIM] [VEL] -->
  </joint>
  <link name="wam_link6">
    <!-- wrist: sphere r 0.045 [GEO] -->
    <collision name="wam_wrist">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>

  <!-- J7: wrist roll; DH row 6: a=0, alpha=pi/2, d=0 [DH] -->
  <joint name="wam_j7" type="revolute">
    <parent link="wam_link6"/>
    <child link="wam_link7"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" velocity="2.5" effort="10"/> <!-- [LIM] [VEL] -->
  </joint>
  <link name="wam_link7">
    <!-- wrist to tool plate, 0.06 m (d7) [DH]; r 0.045 [GEO] -->
    <collision name="wam_wrist_plate">
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.06"/></geometry>
    </collision>
  </link>

  <!-- Tool plate; DH row 7: a=0, alpha=0, d=0.06 (Barrett's libbarrett uses 0.0609;
       the manual's 0.06 chosen) [DH].  The zero pose puts it 0.91 m above the shoulder. -->
  <joint name="wam_tool_plate_joint" type="fixed">
    <parent link="wam_link7"/>
    <child link="wam_tool_plate"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <link name="wam_tool_plate"/>

  <!-- ========================== BarrettHand ========================== -->
  <!-- Hand frame at the mounting face, z out of the palm, y towards F3.  Mounted directly
       on the tool plate (HERB's 0.012 m F/T sensor is left out) [BH] -->
  <joint name="bh_mount" type="fixed">
    <parent link="wam_tool_plate"/>
    <child link="bh_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bh_base">
    <!-- palm: cylinder diameter 0.089, from the mounting face to the palm surface at 0.0795
         (0.079-0.080 [BH]; 0.0795 [PG]) -->
    <collision name="bh_palm">
      <origin xyz="0 0 0.03975" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0445" length="0.0795"/></geometry>
    </collision>
  </link>

  <!-- Tool frame: palm centre on the palm surface [PG]; the planar hand frame of the
       mechanics is x_H = z, y_H = y of this frame -->
  <joint name="bh_tool_joint" type="fixed">
    <parent link="bh_base"/>
    <child link="bh_tool"/>
    <origin xyz="0 0 0.0795" rpy="0 0 0"/>
  </joint>
  <link name="bh_tool"/>

  <!-- F1: spread axis at (-0.025, 0, 0.0754) [BH]; its finger points to -y at spread 0
       (rpy yaw pi), opposite F3; positive spread moves it away from F2 -->
  <joint name="bh_f1_spread" type="revolute">
    <parent link="bh_base"/>
    <child link="bh_f1_knuckle"/>
    <origin xyz="-0.025 0 0.0754" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="3.141592653589793" velocity="1.0" effort="5"/> <!-- spread 0..pi [BH] -->
  </joint>
  <link name="bh_f1_knuckle"/>
  <!-- F1 proximal: 0.05 m radially out from the spread axis [BH]; q=0: link in the palm
       plane pointing out; q>0 turns it towards the palm normal; 0..2.443 rad [BH] -->
  <joint name="bh_f1_proximal" type="revolute">
    <parent link="bh_f1_knuckle"/>
    <child link="bh_f1_proximal_link"/>
    <origin xyz="0 0.05 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.443" velocity="1.0" effort="5"/>
  </joint>
  <link name="bh_f1_proximal_link">
    <!-- proximal link 0.070 m joint to joint [BH]; finger r 0.010 [PG] (0.02 m section [BH]) -->
    <collision name="bh_f1_proximal_cyl">
      <origin xyz="0 0.035 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.01" length="0.07"/></geometry>
    </collision>
    <collision name="bh_f1_base_ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <!-- F1 distal: fixed bend 45 deg at zero (sources 40-50; 45 [PG]) in the origin rpy;
       coupled to the proximal at 1/3 [BH]; 0..0.838 rad [BH] -->
  <joint name="bh_f1_distal" type="revolute">
    <parent link="bh_f1_proximal_link"/>
    <child link="bh_f1_distal_link"/>
    <origin xyz="0 0.07 0" rpy="0.7853981633974483 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.838" velocity="1.0" effort="5"/>
    <mimic joint="bh_f1_proximal" multiplier="0.3333333333333333" offset="0"/>
  </joint>
  <link name="bh_f1_distal_link">
    <!-- distal 0.055 m joint to tip (0.05-0.059 [BH]; 0.055 [PG]): a 0.045 m segment plus
         the r 0.010 tip cap [PG] -->
    <collision name="bh_f1_distal_cyl">
      <origin xyz="0 0.0225 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
    </collision>
    <collision name="bh_f1_knuckle_ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision name="bh_f1_tip">
      <origin xyz="0 0.045 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <!-- F2: spread axis at (+0.025, 0, 0.0754) [BH]; spreads with F1, mirror image
       (axis -z, mimic multiplier 1) -->
  <joint name="bh_f2_spread" type="revolute">
    <parent link="bh_base"/>
    <child link="bh_f2_knuckle"/>
    <origin xyz="0.025 0 0.0754" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.141592653589793" velocity="1.0" effort="5"/>
    <mimic joint="bh_f1_spread" multiplier="1" offset="0"/>
  </joint>
  <link name="bh_f2_knuckle"/>
  <joint name="bh_f2_proximal" type="revolute">
    <parent link="bh_f2_knuckle"/>
    <child link="bh_f2_proximal_link"/>
    <origin xyz="0 0.05 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.443" velocity="1.0" effort="5"/>
  </joint>
  <link name="bh_f2_proximal_link">
    <collision name="bh_f2_proximal_cyl">
      <origin xyz="0 0.035 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.01" length="0.07"/></geometry>
    </collision>
    <collision name="bh_f2_base_ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="bh_f2_distal" type="revolute">
    <parent link="bh_f2_proximal_link"/>
    <child link="bh_f2_distal_link"/>
    <origin xyz="0 0.07 0" rpy="0.7853981633974483 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.838" velocity="1.0" effort="5"/>
    <mimic joint="bh_f2_proximal" multiplier="0.3333333333333333" offset="0"/>
  </joint>
  <link name="bh_f2_distal_link">
    <collision name="bh_f2_distal_cyl">
      <origin xyz="0 0.0225 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
    </collision>
    <collision name="bh_f2_knuckle_ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision name="bh_f2_tip">
      <origin xyz="0 0.045 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <!-- F3: fixed (no spread), proximal joint at (0, 0.05, 0.0754) [BH], pointing to +y -->
  <joint name="bh_f3_proximal" type="revolute">
    <parent link="bh_base"/>
    <child link="bh_f3_proximal_link"/>
    <origin xyz="0 0.05 0.0754" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.443" velocity="1.0" effort="5"/>
  </joint>
  <link name="bh_f3_proximal_link">
    <collision name="bh_f3_proximal_cyl">
      <origin xyz="0 0.035 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.01" length="0.07"/></geometry>
    </collision>
    <collision name="bh_f3_base_ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="bh_f3_distal" type="revolute">
    <parent link="bh_f3_proximal_link"/>
    <child link="bh_f3_distal_link"/>
    <origin xyz="0 0.07 0" rpy="0.7853981633974483 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.838" velocity="1.0" effort="5"/>
    <mimic joint="bh_f3_proximal" multiplier="0.3333333333333333" offset="0"/>
  </joint>
  <link name="bh_f3_distal_link">
    <collision name="bh_f3_distal_cyl">
      <origin xyz="0 0.0225 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
    </collision>
    <collision name="bh_f3_knuckle_ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision name="bh_f3_tip">
      <origin xyz="0 0.045 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
</robot>
