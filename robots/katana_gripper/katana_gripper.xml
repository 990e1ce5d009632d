<!-- katana_gripper: the Neuronics Katana 6M180 (5 dofs) with its angle gripper (two pivoting fingers, one dof).
     The single source for both MuJoCo and Pinocchio (kinematics.load_robot). Units: m, rad, kg, N.
     Kinematics, joint limits and inertials from the ROS description uos/katana_driver,
     katana_description/urdf/katana_300_6m180.urdf.xacro (see README.md): every body frame here is parallel
     to the world at q = 0 (the URDF's zero: the arm stretched out horizontally along +x), and every arm joint
     angle is the URDF's. The finger joints are the URDF's finger angles negated (positive closes).
     Rules for this file (Pinocchio's MJCF parser): angle="radian", unit joint axes, no joint `ref`,
     capsules and cylinders given by pos/quat/size (no fromto), every jointed body has an explicit <inertial>.
     Collision geometry: primitives only. -->
<mujoco model="katana_gripper">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <worldbody>
    <body name="katana_base" pos="0 0 0" gravcomp="1">
      <geom name="katana_base_column" type="cylinder" size="0.055 0.069" pos="0 0 0.069" rgba="0.25 0.25 0.28 1" condim="4" friction="0.6 0.02 0.0001"/>
      <!-- joint 1 (URDF katana_motor1_pan_joint): base_height 0.2015 above the base -->
      <body name="katana_link1" pos="0 0 0.2015" gravcomp="1">
        <joint name="katana_j1" type="hinge" axis="0 0 1" range="-3.025528 2.891097" damping="2" armature="0.05"/>
        <inertial pos="-0.00041 -0.001285 -0.016774" mass="0.74793301875" fullinertia="0.001737241 0.000998782 0.00134917 4.21e-07 6.5e-07 1.6114e-05"/>
        <geom name="katana_link1_body" type="box" size="0.045 0.045 0.034" pos="0 0 -0.034" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
        <geom name="katana_link1_hub" type="cylinder" size="0.046 0.055" pos="0 0 0" quat="0.70710678 -0.70710678 0 0" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
        <!-- joint 2 (katana_motor2_lift_joint): the upper arm's elevation above the horizontal -->
        <body name="katana_link2" pos="0 0 0" gravcomp="1">
          <joint name="katana_j2" type="hinge" axis="0 -1 0" range="-0.135228 2.168572" damping="2" armature="0.05"/>
          <inertial pos="0.09242 -0.000172 0.005283" mass="0.80174941875" fullinertia="0.000478252 0.004625444 0.004314636 -3.961e-06 8.1166e-05 -3.32e-07"/>
          <geom name="katana_upper_arm" type="capsule" size="0.025 0.095" pos="0.095 0 0" quat="0.70710678 0 0.70710678 0" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
          <geom name="katana_upper_arm_motor" type="box" size="0.023 0.035 0.024" pos="0.0975 0.015 0" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
          <!-- joint 3 (katana_motor3_lift_joint): link2_length 0.19 out -->
          <body name="katana_link3" pos="0.19 0 0" gravcomp="1">
            <joint name="katana_j3" type="hinge" axis="0 -1 0" range="-2.221804 2.054223" damping="1" armature="0.03"/>
            <inertial pos="0.058036 0.000187 0.008963" mass="0.79241664375" fullinertia="0.001156089 0.003128648 0.002305646 4.398e-06 0.000112877 3.6e-08"/>
            <geom name="katana_elbow" type="cylinder" size="0.04 0.045" pos="0 0 0" quat="0.70710678 -0.70710678 0 0" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
            <geom name="katana_forearm" type="box" size="0.045 0.02 0.022" pos="0.09 0 0" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
            <geom name="katana_forearm_motor" type="box" size="0.02 0.025 0.022" pos="0.05 0.052 0" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
            <!-- joint 4 (katana_motor4_lift_joint): link3_length 0.139 out; the URDF turns this joint's frame over
                 (rpy pi 0 0), so positive angles bend the wrist down -->
            <body name="katana_link4" pos="0.139 0 0" gravcomp="1">
              <joint name="katana_j4" type="hinge" axis="0 1 0" range="-2.033309 1.876133" damping="0.5" armature="0.02"/>
              <inertial pos="0.050401 0 -0.005807" mass="0.69149323125" fullinertia="0.000765999 0.001887277 0.001504115 -1.21e-06 -4.526e-05 -1.47e-07"/>
              <geom name="katana_wrist_hub" type="cylinder" size="0.038 0.04" pos="0 0 0" quat="0.70710678 -0.70710678 0 0" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
              <geom name="katana_wrist" type="cylinder" size="0.03 0.041" pos="0.081 0 0" quat="0.70710678 0 0.70710678 0" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
              <geom name="katana_wrist_motor" type="box" size="0.012 0.02 0.02" pos="0.04 0.05 0" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
              <!-- joint 5 (katana_motor5_wrist_roll_joint): link4_length 0.1523 out, the roll about the wrist's
                   axis (the URDF's z axis there points back along the arm: axis -x) -->
              <body name="katana_link5" pos="0.1523 0 0" gravcomp="1">
                <joint name="katana_j5" type="hinge" axis="-1 0 0" range="-2.99324 2.870985" damping="0.3" armature="0.01"/>
                <inertial pos="-0.001680144 1.392e-05 -0.003140899" mass="0.25622555625" fullinertia="9.3522e-05 0.00013213 0.000120481 1.24e-07 1.089e-06 1.5e-08"/>
                <geom name="katana_wrist_roll" type="cylinder" size="0.027 0.016" pos="0.016 0 0" quat="0.70710678 0 0.70710678 0" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
                <!-- the gripper body (URDF katana_gripper_link, 0.0323 past joint 5): x approach, y closing, z lateral -->
                <body name="katana_gripper_base" pos="0.0323 0 0" gravcomp="1">
                  <inertial pos="-0.014379 0 6e-06" mass="0.0552136183596" fullinertia="1.1468e-05 1.383e-05 1.129e-05 0 7e-09 0"/>
                  <geom name="katana_palm" type="box" size="0.017 0.02 0.0175" pos="0.017 0 0" rgba="0.2 0.2 0.22 1" condim="4" friction="0.6 0.02 0.0001"/>
                  <geom name="katana_finger_hub" type="cylinder" size="0.0095 0.013" pos="0.034 0 0" rgba="0.2 0.2 0.22 1" condim="4" friction="0.6 0.02 0.0001"/>
                  <!-- the hand centre: on the axis 0.065 past the finger pivots (README "Hand frame") -->
                  <body name="katana_hand_center" pos="0.099 0 0"/>
                  <!-- the URDF's katana_gripper_tool_frame: link5_length 0.1505 past joint 5 -->
                  <body name="katana_gripper_tool_frame" pos="0.1182 0 0"/>
                  <!-- the fingers pivot on the axis 0.034 past the gripper body's origin (URDF finger joints);
                       finger r on +y, finger l its mirror image; joint angle = -(URDF angle): -0.30 open, 0.44 closed -->
                  <body name="katana_r_finger" pos="0.034 0 0" gravcomp="1">
                    <joint name="katana_r_finger" type="hinge" axis="0 0 -1" range="-0.3 0.44" damping="0.02" armature="0.002"/>
                    <inertial pos="0.001784 0.025167 -0.001603" mass="0.0251722230462" fullinertia="5.99e-06 1.9757e-05 2.3588e-05 8.473e-06 1.448e-06 -9.96e-07"/>
                    <geom name="katana_r_finger_shank" type="box" size="0.0236 0.003 0.01" pos="0.0308 0.0288 0" quat="0.95489213 0 0 0.29695288" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
                    <geom name="katana_r_finger_knee" type="box" size="0.0096 0.0025 0.01" pos="0.0572 0.0373 0" quat="0.96677451 0 0 -0.25563068" rgba="0.7 0.7 0.72 1" condim="4" friction="0.9 0.02 0.0001"/>
                    <geom name="katana_r_finger_pad" type="box" size="0.01285 0.0025 0.01" pos="0.074038 0.038026 0" quat="0.97697639 0 0 0.21334743" rgba="0.15 0.15 0.15 1" condim="4" friction="0.9 0.02 0.0001"/>
                    <body name="katana_fingertip_1" pos="0.08676 0.04111 0"/>
                  </body>
                  <body name="katana_l_finger" pos="0.034 0 0" gravcomp="1">
                    <joint name="katana_l_finger" type="hinge" axis="0 0 1" range="-0.3 0.44" damping="0.02" armature="0.002"/>
                    <inertial pos="0.001784 -0.025167 0.001603" mass="0.0251722230462" fullinertia="5.99e-06 1.9757e-05 2.3588e-05 -8.473e-06 -1.448e-06 -9.96e-07"/>
                    <geom name="katana_l_finger_shank" type="box" size="0.0236 0.003 0.01" pos="0.0308 -0.0288 0" quat="0.95489213 0 0 -0.29695288" rgba="0.7 0.7 0.72 1" condim="4" friction="0.6 0.02 0.0001"/>
                    <geom name="katana_l_finger_knee" type="box" size="0.0096 0.0025 0.01" pos="0.0572 -0.0373 0" quat="0.96677451 0 0 0.25563068" rgba="0.7 0.7 0.72 1" condim="4" friction="0.9 0.02 0.0001"/>
                    <geom name="katana_l_finger_pad" type="box" size="0.01285 0.0025 0.01" pos="0.074038 -0.038026 0" quat="0.97697639 0 0 -0.21334743" rgba="0.15 0.15 0.15 1" condim="4" friction="0.9 0.02 0.0001"/>
                    <body name="katana_fingertip_2" pos="0.08676 -0.04111 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint name="katana_finger_coupling" joint1="katana_l_finger" joint2="katana_r_finger" polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>
  <contact>
    <exclude body1="katana_r_finger" body2="katana_l_finger"/>
    <exclude body1="katana_base" body2="katana_link1"/>
  </contact>
  <actuator>
    <position name="katana_j1" joint="katana_j1" kp="400" kv="14" ctrlrange="-3.025528 2.891097" forcerange="-40 40"/>
    <position name="katana_j2" joint="katana_j2" kp="600" kv="22" ctrlrange="-0.135228 2.168572" forcerange="-60 60"/>
    <position name="katana_j3" joint="katana_j3" kp="400" kv="15" ctrlrange="-2.221804 2.054223" forcerange="-40 40"/>
    <position name="katana_j4" joint="katana_j4" kp="200" kv="7.5" ctrlrange="-2.033309 1.876133" forcerange="-20 20"/>
    <position name="katana_j5" joint="katana_j5" kp="100" kv="3.7" ctrlrange="-2.99324 2.870985" forcerange="-10 10"/>
    <!-- the gripper motor: a position servo on finger r (finger l follows through the coupling); its torque
         is the sum of both fingers' (README "Grip force"); hand.json's drive stops it at primary_stall -->
    <position name="katana_gripper" joint="katana_r_finger" kp="50" kv="0.5" ctrlrange="-0.3 0.5" forcerange="-3 3"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 1.9 -1.3 1.3 0 -0.3 -0.3" ctrl="0 1.9 -1.3 1.3 0 -0.3"/>
  </keyframe>
</mujoco>
