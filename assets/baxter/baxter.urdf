<?xml version="1.0"?>
<!-- Embody's description of Rethink Robotics Baxter (electric grippers, pedestal).
     Kinematics (joint names, origins, axes, limits, mimic) follow Baxter's published description
     (baxter_common 1.2.0, BSD); the visual geometry is Embody's own primitive shapes.
     Frames: base is x forward, y left, z up; left_gripper / right_gripper are the endpoints. -->
<robot name="baxter">
  <link name="base"/>
  <link name="torso">
    <visual>
      <origin xyz="0 0 0.28" rpy="0 0 0"/>
      <geometry><box size="0.30 0.36 0.76"/></geometry>
      <material name="darkgray"><color rgba=".2 .2 .2 1"/></material>
    </visual>
  </link>
  <link name="head">
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.12 0.24 0.12"/></geometry>
      <material name="darkgray"><color rgba=".2 .2 .2 1"/></material>
    </visual>
  </link>
  <link name="sonar_ring">
    <visual>
      <origin xyz="-.0347 0 .00953" rpy="0 0 0"/>
      <geometry><cylinder radius="0.085" length="0.01"/></geometry>
      <material name="darkgray"><color rgba=".2 .2 .2 1"/></material>
    </visual>
  </link>
  <link name="screen">
    <visual>
      <origin xyz="0 -0.0095 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.25 0.19 0.02"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="display">
    <visual>
      <origin xyz="0 0 0" rpy="0.2617993877991494 0 0"/>
      <geometry><box size="0.218 0.16 0.001"/></geometry>
      <material name="black"><color rgba="0 0 0 1"/></material>
    </visual>
  </link>
  <link name="head_camera"/>
  <link name="right_arm_mount"/>
  <link name="right_upper_shoulder">
    <visual>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="right_lower_shoulder">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="right_upper_elbow">
    <visual>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="right_upper_elbow_visual">
    <visual>
      <origin xyz="0 0 0.1365" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="right_lower_elbow">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="right_upper_forearm">
    <visual>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="right_upper_forearm_visual">
    <visual>
      <origin xyz="0 0 0.136" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="right_lower_forearm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="right_wrist">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
      <material name="lightgrey"><color rgba=".1 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="right_hand">
    <visual>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="right_hand_camera">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.01"/></geometry>
      <material name="blue"><color rgba="0 0 1 0.8"/></material>
    </visual>
  </link>
  <link name="left_arm_mount"/>
  <link name="left_upper_shoulder">
    <visual>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="left_lower_shoulder">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="left_upper_elbow">
    <visual>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="left_upper_elbow_visual">
    <visual>
      <origin xyz="0 0 0.1365" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="left_lower_elbow">
    <visual>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="left_upper_forearm">
    <visual>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="left_upper_forearm_visual">
    <visual>
      <origin xyz="0 0 0.136" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="left_lower_forearm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
      <material name="darkred"><color rgba=".5 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="left_wrist">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
      <material name="lightgrey"><color rgba=".1 .1 .1 1"/></material>
    </visual>
  </link>
  <link name="left_hand">
    <visual>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="left_hand_camera">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.01"/></geometry>
      <material name="blue"><color rgba="0 0 1 0.8"/></material>
    </visual>
  </link>
  <link name="pedestal">
    <visual>
      <origin xyz="0 0 -0.45" rpy="0 0 0"/>
      <geometry><cylinder radius="0.16" length="0.86"/></geometry>
      <material name="darkgray"><color rgba=".2 .2 .2 1"/></material>
    </visual>
  </link>
  <link name="left_gripper_base">
    <visual>
      <origin xyz="0 0 0.0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.029" length="0.05"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="l_gripper_l_finger">
    <visual>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 -3.141592653589793"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.005 -0.003 0.0083" rpy="0 0 -3.141592653589793"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="l_gripper_l_finger_tip">
    <visual>
      <origin xyz="0 -0.0045 -0.015" rpy="0 0 3.141592653589793"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="l_gripper_r_finger">
    <visual>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 -0.0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.005 0.003 0.0083" rpy="0 0 -0.0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="l_gripper_r_finger_tip">
    <visual>
      <origin xyz="0 0.0045 -0.015" rpy="0 0 0.0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="left_gripper"/>
  <link name="right_gripper_base">
    <visual>
      <origin xyz="0 0 0.0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.029" length="0.05"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="r_gripper_l_finger">
    <visual>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 -3.141592653589793"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.005 -0.003 0.0083" rpy="0 0 -3.141592653589793"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="r_gripper_l_finger_tip">
    <visual>
      <origin xyz="0 -0.0045 -0.015" rpy="0 0 3.141592653589793"/>
      <geometry><cylinder radius="0.008" length="0.037"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="r_gripper_r_finger">
    <visual>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 -0.0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.005 0.003 0.0083" rpy="0 0 -0.0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="r_gripper_r_finger_tip">
    <visual>
      <origin xyz="0 0.0045 -0.015" rpy="0 0 0.0"/>
      <geometry><cylinder radius="0.008" length="0.037"/></geometry>
      <material name="gray"><color rgba=".4 .4 .4 1"/></material>
    </visual>
  </link>
  <link name="right_gripper"/>
  <joint name="torso_t0" type="fixed">
    <parent link="base"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="head_pan" type="revolute">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0.06 0 0.686" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3963" upper="1.3963" effort="50000" velocity="10000"/>
  </joint>
  <joint name="head_nod" type="fixed">
    <parent link="head"/>
    <child link="screen"/>
    <origin xyz=".1227 0 0" rpy="1.75057 0 1.57079632679"/>
  </joint>
  <joint name="head_camera" type="fixed">
    <parent link="head"/>
    <child link="head_camera"/>
    <origin xyz="0.12839 0 0.06368" rpy="1.75057 0 1.57079632679"/>
  </joint>
  <joint name="display_joint" type="fixed">
    <parent link="screen"/>
    <child link="display"/>
    <origin xyz="0.0 -0.016 0.0" rpy="0 0 0"/>
  </joint>
  <joint name="sonar_s0" type="fixed">
    <parent link="torso"/>
    <child link="sonar_ring"/>
    <origin xyz="0.0947 0 .817" rpy="0 0 0"/>
  </joint>
  <joint name="right_torso_arm_mount" type="fixed">
    <parent link="torso"/>
    <child link="right_arm_mount"/>
    <origin xyz="0.024645 -0.219645 0.118588" rpy="0 0 -0.7854"/>
  </joint>
  <joint name="right_s0" type="revolute">
    <parent link="right_arm_mount"/>
    <child link="right_upper_shoulder"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50.0" velocity="1.5"/>
  </joint>
  <joint name="right_s1" type="revolute">
    <parent link="right_upper_shoulder"/>
    <child link="right_lower_shoulder"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="50.0" velocity="1.5"/>
  </joint>
  <joint name="right_e0" type="revolute">
    <parent link="right_lower_shoulder"/>
    <child link="right_upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50.0" velocity="1.5"/>
  </joint>
  <joint name="right_e0_fixed" type="fixed">
    <parent link="right_lower_shoulder"/>
    <child link="right_upper_elbow_visual"/>
    <origin xyz="0.107 0 0" rpy="1.57079632679 0 1.57079632679"/>
  </joint>
  <joint name="right_e1" type="revolute">
    <parent link="right_upper_elbow"/>
    <child link="right_lower_elbow"/>
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50.0" velocity="1.5"/>
  </joint>
  <joint name="right_w0" type="revolute">
    <parent link="right_lower_elbow"/>
    <child link="right_upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15.0" velocity="4.0"/>
  </joint>
  <joint name="right_w0_fixed" type="fixed">
    <parent link="right_lower_elbow"/>
    <child link="right_upper_forearm_visual"/>
    <origin xyz="0.088 0 0" rpy="1.57079632679 0 1.57079632679"/>
  </joint>
  <joint name="right_w1" type="revolute">
    <parent link="right_upper_forearm"/>
    <child link="right_lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15.0" velocity="4.0"/>
  </joint>
  <joint name="right_w2" type="revolute">
    <parent link="right_lower_forearm"/>
    <child link="right_wrist"/>
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15.0" velocity="4.0"/>
  </joint>
  <joint name="right_hand" type="fixed">
    <parent link="right_wrist"/>
    <child link="right_hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
  <joint name="right_hand_camera" type="fixed">
    <parent link="right_hand"/>
    <child link="right_hand_camera"/>
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.57079633"/>
  </joint>
  <joint name="left_torso_arm_mount" type="fixed">
    <parent link="torso"/>
    <child link="left_arm_mount"/>
    <origin xyz="0.024645 0.219645 0.118588" rpy="0 0 0.7854"/>
  </joint>
  <joint name="left_s0" type="revolute">
    <parent link="left_arm_mount"/>
    <child link="left_upper_shoulder"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50.0" velocity="1.5"/>
  </joint>
  <joint name="left_s1" type="revolute">
    <parent link="left_upper_shoulder"/>
    <child link="left_lower_shoulder"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="50.0" velocity="1.5"/>
  </joint>
  <joint name="left_e0" type="revolute">
    <parent link="left_lower_shoulder"/>
    <child link="left_upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50.0" velocity="1.5"/>
  </joint>
  <joint name="left_e0_fixed" type="fixed">
    <parent link="left_lower_shoulder"/>
    <child link="left_upper_elbow_visual"/>
    <origin xyz="0.107 0 0" rpy="1.57079632679 0 1.57079632679"/>
  </joint>
  <joint name="left_e1" type="revolute">
    <parent link="left_upper_elbow"/>
    <child link="left_lower_elbow"/>
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50.0" velocity="1.5"/>
  </joint>
  <joint name="left_w0" type="revolute">
    <parent link="left_lower_elbow"/>
    <child link="left_upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15.0" velocity="4.0"/>
  </joint>
  <joint name="left_w0_fixed" type="fixed">
    <parent link="left_lower_elbow"/>
    <child link="left_upper_forearm_visual"/>
    <origin xyz="0.088 0 0" rpy="1.57079632679 0 1.57079632679"/>
  </joint>
  <joint name="left_w1" type="revolute">
    <parent link="left_upper_forearm"/>
    <child link="left_lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15.0" velocity="4.0"/>
  </joint>
  <joint name="left_w2" type="revolute">
    <parent link="left_lower_forearm"/>
    <child link="left_wrist"/>
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15.0" velocity="4.0"/>
  </joint>
  <joint name="left_hand" type="fixed">
    <parent link="left_wrist"/>
    <child link="left_hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
  <joint name="left_hand_camera" type="fixed">
    <parent link="left_hand"/>
    <child link="left_hand_camera"/>
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.57079633"/>
  </joint>
  <joint name="pedestal_fixed" type="fixed">
    <parent link="torso"/>
    <child link="pedestal"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
  </joint>
  <joint name="l_gripper_l_finger_tip_joint" type="fixed">
    <parent link="l_gripper_l_finger"/>
    <child link="l_gripper_l_finger_tip"/>
    <origin xyz="0.0 0.01725 0.1127" rpy="0 0 0"/>
  </joint>
  <joint name="l_gripper_r_finger_tip_joint" type="fixed">
    <parent link="l_gripper_r_finger"/>
    <child link="l_gripper_r_finger_tip"/>
    <origin xyz="0.0 -0.01725 0.1127" rpy="0 0 0"/>
  </joint>
  <joint name="left_gripper_base" type="fixed">
    <parent link="left_hand"/>
    <child link="left_gripper_base"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
  <joint name="left_endpoint" type="fixed">
    <parent link="left_gripper_base"/>
    <child link="left_gripper"/>
    <origin xyz="0 0 0.13269999999999998" rpy="0 0 0"/>
  </joint>
  <joint name="l_gripper_l_finger_joint" type="prismatic">
    <parent link="left_gripper_base"/>
    <child link="l_gripper_l_finger"/>
    <origin xyz="0.0 -0.0014999999999999996 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.020833" effort="20.0" velocity="5.0"/>
  </joint>
  <joint name="l_gripper_r_finger_joint" type="prismatic">
    <parent link="left_gripper_base"/>
    <child link="l_gripper_r_finger"/>
    <origin xyz="0.0 0.0014999999999999996 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.020833" upper="0.0" effort="20.0" velocity="5.0"/>
    <mimic joint="l_gripper_l_finger_joint" multiplier="-1.0"/>
  </joint>
  <joint name="r_gripper_l_finger_tip_joint" type="fixed">
    <parent link="r_gripper_l_finger"/>
    <child link="r_gripper_l_finger_tip"/>
    <origin xyz="0.0 0.01725 0.1127" rpy="0 0 0"/>
  </joint>
  <joint name="r_gripper_r_finger_tip_joint" type="fixed">
    <parent link="r_gripper_r_finger"/>
    <child link="r_gripper_r_finger_tip"/>
    <origin xyz="0.0 -0.01725 0.1127" rpy="0 0 0"/>
  </joint>
  <joint name="right_gripper_base" type="fixed">
    <parent link="right_hand"/>
    <child link="right_gripper_base"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
  <joint name="right_endpoint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="right_gripper"/>
    <origin xyz="0 0 0.13269999999999998" rpy="0 0 0"/>
  </joint>
  <joint name="r_gripper_l_finger_joint" type="prismatic">
    <parent link="right_gripper_base"/>
    <child link="r_gripper_l_finger"/>
    <origin xyz="0.0 -0.0014999999999999996 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.020833" effort="20.0" velocity="5.0"/>
  </joint>
  <joint name="r_gripper_r_finger_joint" type="prismatic">
    <parent link="right_gripper_base"/>
    <child link="r_gripper_r_finger"/>
    <origin xyz="0.0 0.0014999999999999996 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.020833" upper="0.0" effort="20.0" velocity="5.0"/>
    <mimic joint="r_gripper_l_finger_joint" multiplier="-1.0"/>
  </joint>
</robot>
