<!-- wam_barrett: the 7-dof Barrett WAM (published DH parameters and joint limits) with a BarrettHand BH8-280.
     The single source for both MuJoCo and Pinocchio (kinematics.load_robot). Units: m, rad, kg, N.
     Body i+1 sits at (a_i, 0, d_i) with quat Rx(alpha_i) in body i, its joint about local z (standard DH).
     Rules for this file (Pinocchio's MJCF parser): angle="radian", unit joint axes, no joint `ref`,
     capsules given by pos/quat/size (no fromto), every jointed body has an explicit <inertial>.
     Collision geometry: primitives only. Dimensions and limits: see README.md. -->
<mujoco model="wam_barrett">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <worldbody>
    <body name="wam_base" pos="0 0 0" gravcomp="1">
      <geom name="wam_base_box" type="box" size="0.12 0.12 0.11" pos="0 0 0.11" rgba="0.25 0.25 0.28 1" condim="4" friction="0.6 0.02 0.0001"/>
      <body name="wam_link1" pos="0 0 0.346" gravcomp="1">
        <joint name="wam_j1" type="hinge" axis="0 0 1" range="-2.6 2.6" damping="5" armature="0.3"/>
        <inertial pos="0 0 -0.07" mass="10.77" diaginertia="0.14 0.12 0.09"/>
        <geom name="wam_shoulder_housing" type="cylinder" size="0.1 0.05" pos="0 0 -0.07" rgba="0.8 0.8 0.82 1" condim="4" friction="0.6 0.02 0.0001"/>
        <body name="wam_link2" pos="0 0 0" quat="0.70710678118654752 -0.70710678118654752 0 0" gravcomp="1">
          <joint name="wam_j2" type="hinge" axis="0 0 1" range="-2.0 2.0" damping="5" armature="0.3"/>
          <inertial pos="0 0 0" mass="3.87" diaginertia="0.02 0.02 0.015"/>
          <geom name="wam_shoulder_pitch" type="sphere" size="0.085" pos="0 0 0" rgba="0.8 0.8 0.82 1" condim="4" friction="0.6 0.02 0.0001"/>
          <body name="wam_link3" pos="0 0 0" quat="0.70710678118654752 0.70710678118654752 0 0" gravcomp="1">
            <joint name="wam_j3" type="hinge" axis="0 0 1" range="-2.8 2.8" damping="3" armature="0.15"/>
            <inertial pos="0 0 0.3" mass="1.80" diaginertia="0.06 0.06 0.002"/>
            <geom name="wam_upper_arm" type="capsule" size="0.045 0.2" pos="0 0 0.3" rgba="0.8 0.8 0.82 1" condim="4" friction="0.6 0.02 0.0001"/>
            <body name="wam_link4" pos="0.045 0 0.55" quat="0.70710678118654752 -0.70710678118654752 0 0" gravcomp="1">
              <joint name="wam_j4" type="hinge" axis="0 0 1" range="-0.9 3.1" damping="2" armature="0.1"/>
              <inertial pos="-0.03 -0.1 0" mass="2.40" diaginertia="0.02 0.005 0.02"/>
              <geom name="wam_elbow" type="sphere" size="0.055" pos="0 0 0" rgba="0.8 0.8 0.82 1" condim="4" friction="0.6 0.02 0.0001"/>
              <body name="wam_link5" pos="-0.045 0 0" quat="0.70710678118654752 0.70710678118654752 0 0" gravcomp="1">
                <joint name="wam_j5" type="hinge" axis="0 0 1" range="-4.76 1.24" damping="0.5" armature="0.02"/>
                <inertial pos="0 0 0.15" mass="0.124" diaginertia="0.001 0.001 0.0001"/>
                <geom name="wam_forearm" type="capsule" size="0.04 0.09" pos="0 0 0.15" rgba="0.8 0.8 0.82 1" condim="4" friction="0.6 0.02 0.0001"/>
                <body name="wam_link6" pos="0 0 0.3" quat="0.70710678118654752 -0.70710678118654752 0 0" gravcomp="1">
                  <joint name="wam_j6" type="hinge" axis="0 0 1" range="-1.6 1.6" damping="0.5" armature="0.02"/>
                  <inertial pos="0 0 0" mass="0.418" diaginertia="0.0006 0.0006 0.0004"/>
                  <geom name="wam_wrist" type="sphere" size="0.045" pos="0 0 0" rgba="0.8 0.8 0.82 1" condim="4" friction="0.6 0.02 0.0001"/>
                  <body name="wam_link7" pos="0 0 0" quat="0.70710678118654752 0.70710678118654752 0 0" gravcomp="1">
                    <joint name="wam_j7" type="hinge" axis="0 0 1" range="-3.0 3.0" damping="0.2" armature="0.01"/>
                    <inertial pos="0 0 0.03" mass="0.069" diaginertia="0.00005 0.00005 0.00005"/>
                    <geom name="wam_wrist_flange" type="cylinder" size="0.04 0.02" pos="0 0 0.04" rgba="0.25 0.25 0.28 1" condim="4" friction="0.6 0.02 0.0001"/>
                    <body name="bh_palm" pos="0 0 0.06" gravcomp="1">
                      <inertial pos="0 0 0.04" mass="0.47" diaginertia="0.0008 0.0007 0.0008"/>
                      <geom name="bh_palm_body" type="cylinder" size="0.045 0.033" pos="0 0 0.033" rgba="0.25 0.25 0.28 1" condim="4" friction="0.6 0.02 0.0001"/>
                      <geom name="bh_palm_plate" type="box" size="0.045 0.026 0.00675" pos="0 0 0.07275" rgba="0.25 0.25 0.28 1" condim="4" friction="0.6 0.02 0.0001"/>
                      <body name="bh_hand_center" pos="0 0 0.165" quat="0.70710678118654752 0 -0.70710678118654752 0"/>
            <body name="bh_f1_spread" pos="-0.025 0 0.0415" quat="0.70710678118654752 0 0 -0.70710678118654752" gravcomp="1">
              <joint name="bh_f1_spread" type="hinge" axis="0 0 1" range="0 3.14159265358979" damping="0.1" armature="0.01"/>
              <inertial pos="-0.03 0 0.025" mass="0.1" diaginertia="0.00002 0.00004 0.00004"/>
              <geom name="bh_f1_knuckle" type="capsule" size="0.012 0.013" pos="-0.037 0 0.0339" quat="0.70710678118654752 0 0.70710678118654752 0" rgba="0.25 0.25 0.28 1" condim="4" friction="0.6 0.02 0.0001"/>
              <body name="bh_f1_prox" pos="-0.05 0 0.0339" quat="0.70710678118654752 0.70710678118654752 0 0" gravcomp="1">
                <joint name="bh_f1_prox" type="hinge" axis="0 0 -1" range="0 2.44" damping="0.1" armature="0.012"/>
                <inertial pos="-0.035 0.0015 0" mass="0.1" diaginertia="0.00001 0.00005 0.00005"/>
                <geom name="bh_f1_prox_link" type="capsule" size="0.011 0.025" pos="-0.035 0.0015 0" quat="0.70710678118654752 0 0.70710678118654752 0" rgba="0.8 0.8 0.82 1" condim="4" friction="0.6 0.02 0.0001"/>
                <body name="bh_f1_dist" pos="-0.069936 0.003 0" gravcomp="1">
                  <joint name="bh_f1_dist" type="hinge" axis="0 0 -1" range="0.733038285837618 1.573038285837618" damping="0.05" armature="0.006"/>
                  <inertial pos="-0.028 0 0" mass="0.07" diaginertia="0.000005 0.00002 0.00002"/>
                  <geom name="bh_f1_dist_link" type="capsule" size="0.0095 0.0195" pos="-0.029 0 0" quat="0.70710678118654752 0 0.70710678118654752 0" rgba="0.8 0.8 0.82 1" condim="4" friction="0.9 0.02 0.0001"/>
                  <body name="bh_fingertip_1" pos="-0.058 0 0"/>
                </body>
              </body>
            </body>
            <body name="bh_f2_spread" pos="0.025 0 0.0415" quat="0.70710678118654752 0 0 -0.70710678118654752" gravcomp="1">
              <joint name="bh_f2_spread" type="hinge" axis="0 0 -1" range="0 3.14159265358979" damping="0.1" armature="0.01"/>
              <inertial pos="-0.03 0 0.025" mass="0.1" diaginertia="0.00002 0.00004 0.00004"/>
              <geom name="bh_f2_knuckle" type="capsule" size="0.012 0.013" pos="-0.037 0 0.0339" quat="0.70710678118654752 0 0.70710678118654752 0" rgba="0.25 0.25 0.28 1" condim="4" friction="0.6 0.02 0.0001"/>
              <body name="bh_f2_prox" pos="-0.05 0 0.0339" quat="0.70710678118654752 0.70710678118654752 0 0" gravcomp="1">
                <joint name="bh_f2_prox" type="hinge" axis="0 0 -1" range="0 2.44" damping="0.1" armature="0.012"/>
                <inertial pos="-0.035 0.0015 0" mass="0.1" diaginertia="0.00001 0.00005 0.00005"/>
                <geom name="bh_f2_prox_link" type="capsule" size="0.011 0.025" pos="-0.035 0.0015 0" quat="0.70710678118654752 0 0.70710678118654752 0" rgba="0.8 0.8 0.82 1" condim="4" friction="0.6 0.02 0.0001"/>
                <body name="bh_f2_dist" pos="-0.069936 0.003 0" gravcomp="1">
                  <joint name="bh_f2_dist" type="hinge" axis="0 0 -1" range="0.733038285837618 1.573038285837618" damping="0.05" armature="0.006"/>
                  <inertial pos="-0.028 0 0" mass="0.07" diaginertia="0.000005 0.00002 0.00002"/>
                  <geom name="bh_f2_dist_link" type="capsule" size="0.0095 0.0195" pos="-0.029 0 0" quat="0.70710678118654752 0 0.70710678118654752 0" rgba="0.8 0.8 0.82 1" condim="4" friction="0.9 0.02 0.0001"/>
                  <body name="bh_fingertip_2" pos="-0.058 0 0"/>
                </body>
              </body>
            </body>
            <body name="bh_f3_prox" pos="0 -0.05 0.0754" quat="0.5 0.5 0.5 0.5" gravcomp="1">
                <joint name="bh_f3_prox" type="hinge" axis="0 0 -1" range="0 2.44" damping="0.1" armature="0.012"/>
                <inertial pos="-0.035 0.0015 0" mass="0.1" diaginertia="0.00001 0.00005 0.00005"/>
                <geom name="bh_f3_prox_link" type="capsule" size="0.011 0.025" pos="-0.035 0.0015 0" quat="0.70710678118654752 0 0.70710678118654752 0" rgba="0.8 0.8 0.82 1" condim="4" friction="0.6 0.02 0.0001"/>
                <body name="bh_f3_dist" pos="-0.069936 0.003 0" gravcomp="1">
                  <joint name="bh_f3_dist" type="hinge" axis="0 0 -1" range="0.733038285837618 1.573038285837618" damping="0.05" armature="0.006"/>
                  <inertial pos="-0.028 0 0" mass="0.07" diaginertia="0.000005 0.00002 0.00002"/>
                  <geom name="bh_f3_dist_link" type="capsule" size="0.0095 0.0195" pos="-0.029 0 0" quat="0.70710678118654752 0 0.70710678118654752 0" rgba="0.8 0.8 0.82 1" condim="4" friction="0.9 0.02 0.0001"/>
                  <body name="bh_fingertip_3" pos="-0.058 0 0"/>
                </body>
              </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <!-- each finger's coupling residual q_dist - 0.344 q_prox (= 0.733 rad, the distal's fixed 42 deg, while coupled) -->
    <fixed name="bh_f1_residual"><joint joint="bh_f1_dist" coef="1"/><joint joint="bh_f1_prox" coef="-0.3442622950819672"/></fixed>
    <fixed name="bh_f2_residual"><joint joint="bh_f2_dist" coef="1"/><joint joint="bh_f2_prox" coef="-0.3442622950819672"/></fixed>
    <fixed name="bh_f3_residual"><joint joint="bh_f3_dist" coef="1"/><joint joint="bh_f3_prox" coef="-0.3442622950819672"/></fixed>
  </tendon>
  <equality>
    <joint name="bh_spread_coupling" joint1="bh_f2_spread" joint2="bh_f1_spread" polycoef="0 1 0 0 0" solref="0.005 1"/>
    <joint name="bh_f1_coupling" joint1="bh_f1_dist" joint2="bh_f1_prox" polycoef="0.733038285837618 0.3442622950819672 0 0 0" solref="0.005 1"/>
    <joint name="bh_f2_coupling" joint1="bh_f2_dist" joint2="bh_f2_prox" polycoef="0.733038285837618 0.3442622950819672 0 0 0" solref="0.005 1"/>
    <joint name="bh_f3_coupling" joint1="bh_f3_dist" joint2="bh_f3_prox" polycoef="0.733038285837618 0.3442622950819672 0 0 0" solref="0.005 1"/>
  </equality>
  <contact>
    <exclude body1="bh_palm" body2="bh_f1_prox"/>
    <exclude body1="bh_palm" body2="bh_f2_prox"/>
    <exclude body1="bh_palm" body2="bh_f3_prox"/>
    <exclude body1="bh_palm" body2="bh_f1_dist"/>
    <exclude body1="bh_palm" body2="bh_f2_dist"/>
    <exclude body1="bh_palm" body2="bh_f3_dist"/>
    <exclude body1="bh_f1_spread" body2="bh_f2_spread"/>
    <exclude body1="wam_link7" body2="bh_palm"/>
    <exclude body1="wam_base" body2="wam_link2"/>
    <exclude body1="wam_base" body2="wam_link1"/>
    <exclude body1="wam_link5" body2="wam_link7"/>
  </contact>
  <actuator>
    <position name="wam_j1" joint="wam_j1" kp="1500" kv="60" ctrlrange="-2.6 2.6" forcerange="-150 150"/>
    <position name="wam_j2" joint="wam_j2" kp="1500" kv="60" ctrlrange="-2.0 2.0" forcerange="-150 150"/>
    <position name="wam_j3" joint="wam_j3" kp="800" kv="30" ctrlrange="-2.8 2.8" forcerange="-80 80"/>
    <position name="wam_j4" joint="wam_j4" kp="800" kv="30" ctrlrange="-0.9 3.1" forcerange="-80 80"/>
    <position name="wam_j5" joint="wam_j5" kp="300" kv="6" ctrlrange="-4.76 1.24" forcerange="-15 15"/>
    <position name="wam_j6" joint="wam_j6" kp="300" kv="6" ctrlrange="-1.6 1.6" forcerange="-15 15"/>
    <position name="wam_j7" joint="wam_j7" kp="150" kv="3" ctrlrange="-3.0 3.0" forcerange="-8 8"/>
    <!-- Hand drives (README, "Finger drives"): stiff position servos with a high force limit stand in for the
         non-backdrivable worm drives; sim/finger_drive.py ramps their targets at the real closing speed and
         limits the active torque (TorqueSwitch breakaway). bh_fK_dist: the distal link's extra bend beyond the
         coupling (ctrl 0 = coupled), used by the drive after the proximal link broke away. -->
    <position name="bh_spread" joint="bh_f1_spread" kp="100" kv="2.5" ctrlrange="0 3.14159265358979" forcerange="-10 10"/>
    <position name="bh_f1" joint="bh_f1_prox" kp="200" kv="2.5" ctrlrange="0 2.44" forcerange="-30 30"/>
    <position name="bh_f2" joint="bh_f2_prox" kp="200" kv="2.5" ctrlrange="0 2.44" forcerange="-30 30"/>
    <position name="bh_f3" joint="bh_f3_prox" kp="200" kv="2.5" ctrlrange="0 2.44" forcerange="-30 30"/>
    <general name="bh_f1_dist" tendon="bh_f1_residual" gainprm="20" biastype="affine" biasprm="14.66076571675236 -20 -0.3" ctrlrange="0 0.84" forcerange="-5 5"/>
    <general name="bh_f2_dist" tendon="bh_f2_residual" gainprm="20" biastype="affine" biasprm="14.66076571675236 -20 -0.3" ctrlrange="0 0.84" forcerange="-5 5"/>
    <general name="bh_f3_dist" tendon="bh_f3_residual" gainprm="20" biastype="affine" biasprm="14.66076571675236 -20 -0.3" ctrlrange="0 0.84" forcerange="-5 5"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0 0 2.4 0 0.8 0  0 0 0.733038285837618 0 0 0.733038285837618 0 0.733038285837618" ctrl="0 0 0 2.4 0 0.8 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
