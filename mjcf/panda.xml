<!-- Franka Emika Panda (our own MJCF, built from Franka's modified-DH kinematics, FACTS §4) with a
     Robotiq 2F-85 (mjcf/robotiq_2f85.xml) on its flange.
     Included at the top level of cell.xml: world frame = Panda base frame (panda_link0).
     Units: metres, kilograms, seconds, radians (cell.xml sets angle="radian", autolimits="true").

     Link frames: body panda_link<i> sits at RotX(alpha_i) * TransX(a_i) * TransZ(d_i) of its parent,
     i.e. pos = (a_i, -sin(alpha_i) d_i, cos(alpha_i) d_i), quat = (cos(alpha_i/2), sin(alpha_i/2), 0, 0);
     the hinge panda_joint<i> turns about the body's z axis, so the body frame IS the DH frame i.
     Site "flange" = TransZ(0.107) of panda_link7 (the DH flange frame, same orientation).

     qpos0 (all zeros) is the arm stretched straight up: collision-free, but joint 4 (range
     -3.0718 .. -0.0698) sits 0.0698 rad past its upper limit. Start every rollout from the
     "ready" pose instead: keyframe "ready" in mjcf/panda_keyframes.xml (include it in a scene that
     adds no degrees of freedom) or twin::SetReadyPose() (twin/gripper_state.h), which works in
     every scene. See docs/cell_model.md. -->
<mujoco>
  <default>
    <!-- Arm joints: armature 0.1 kg m^2, viscous damping 1 N m s/rad (Menagerie-like). -->
    <default class="panda">
      <joint axis="0 0 1" armature="0.1" damping="1"/>
      <!-- Arm links: solid primitives, visual = collision; mass split between a link's geoms. -->
      <geom type="capsule" rgba="0.92 0.92 0.95 1" condim="3" friction="0.8 0.005 0.0001"/>
      <!-- PD position servo (MuJoCo 2.2.2 has no <position kv>): force = kp (ctrl - q) - kv qdot. -->
      <general gaintype="fixed" biastype="affine" dyntype="none"/>
      <default class="panda_dark">
        <geom rgba="0.25 0.25 0.27 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="panda_link0" childclass="panda">
      <!-- Base: column under joint 1 and the rear cable housing. -->
      <geom name="panda_link0_col" type="capsule" fromto="0 0 0.06 0 0 0.13" size="0.06" mass="0.42"/>
      <geom name="panda_link0_rear" class="panda_dark" type="capsule" fromto="-0.10 0 0.05 -0.02 0 0.05"
            size="0.045" mass="0.21"/>

      <!-- J1: a 0, alpha 0, d 0.333. -->
      <body name="panda_link1" pos="0 0 0.333">
        <joint name="panda_joint1" range="-2.8973 2.8973"/>
        <geom name="panda_link1_col" fromto="0 0 -0.19 0 0 -0.05" size="0.06" mass="4.971"/>

        <!-- J2: a 0, alpha -pi/2, d 0. -->
        <body name="panda_link2" quat="0.7071067811865476 -0.7071067811865476 0 0">
          <joint name="panda_joint2" range="-1.7628 1.7628"/>
          <geom name="panda_link2_hub" fromto="0 0 -0.06 0 0 0.06" size="0.06" mass="0.25"/>
          <geom name="panda_link2_col" fromto="0 -0.05 0 0 -0.19 0" size="0.06" mass="0.397"/>

          <!-- J3: a 0, alpha pi/2, d 0.316. -->
          <body name="panda_link3" pos="0 -0.316 0" quat="0.7071067811865476 0.7071067811865476 0 0">
            <joint name="panda_joint3" range="-2.8973 2.8973"/>
            <geom name="panda_link3_col" fromto="0 0 -0.14 0 0 -0.06" size="0.06" mass="1.6"/>
            <geom name="panda_link3_elbow" fromto="0.0825 0.06 0 0.0825 -0.02 0" size="0.055" mass="1.629"/>

            <!-- J4: a 0.0825, alpha pi/2, d 0. -->
            <body name="panda_link4" pos="0.0825 0 0" quat="0.7071067811865476 0.7071067811865476 0 0">
              <joint name="panda_joint4" range="-3.0718 -0.0698"/>
              <geom name="panda_link4_hub" class="panda_dark" fromto="0 0 -0.03 0 0 0.055" size="0.055" mass="1.8"/>
              <geom name="panda_link4_col" fromto="-0.025 0.045 0 -0.0825 0.06 0" size="0.05" mass="1.788"/>

              <!-- J5: a -0.0825, alpha -pi/2, d 0.384. -->
              <body name="panda_link5" pos="-0.0825 0.384 0" quat="0.7071067811865476 -0.7071067811865476 0 0">
                <joint name="panda_joint5" range="-2.8973 2.8973"/>
                <geom name="panda_link5_col" fromto="0 0 -0.31 0 0 -0.13" size="0.05" mass="0.8"/>
                <geom name="panda_link5_low" fromto="0 0.075 -0.10 0 0.075 -0.02" size="0.035" mass="0.426"/>

                <!-- J6: a 0, alpha pi/2, d 0. -->
                <body name="panda_link6" quat="0.7071067811865476 0.7071067811865476 0 0">
                  <joint name="panda_joint6" range="-0.0175 3.7525"/>
                  <geom name="panda_link6_hub" fromto="0 0 -0.045 0 0 0.01" size="0.05" mass="0.9"/>
                  <geom name="panda_link6_col" class="panda_dark" fromto="0.02 0 0.015 0.088 0 0.015"
                        size="0.04" mass="0.767"/>

                  <!-- J7: a 0.088, alpha pi/2, d 0. -->
                  <body name="panda_link7" pos="0.088 0 0" quat="0.7071067811865476 0.7071067811865476 0 0">
                    <joint name="panda_joint7" range="-2.8973 2.8973"/>
                    <geom name="panda_link7_col" class="panda_dark" fromto="0 0 0.035 0 0 0.07" size="0.045"
                          mass="0.736"/>
                    <!-- Franka flange frame: TransZ(0.107) of frame 7, same orientation. -->
                    <site name="flange" pos="0 0 0.107" size="0.005" rgba="1 0.5 0 1"/>
                    <!-- 2F-85 with its flange adapter (gripper_base frame = flange frame turned -pi/4 about z). -->
                    <include file="robotiq_2f85_body.xml"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Adjacent links never touch in the real arm (MuJoCo filters parent-child pairs too). -->
  <contact>
    <exclude body1="panda_link0" body2="panda_link1"/>
    <exclude body1="panda_link1" body2="panda_link2"/>
    <exclude body1="panda_link2" body2="panda_link3"/>
    <exclude body1="panda_link3" body2="panda_link4"/>
    <exclude body1="panda_link4" body2="panda_link5"/>
    <exclude body1="panda_link5" body2="panda_link6"/>
    <exclude body1="panda_link6" body2="panda_link7"/>
    <exclude body1="panda_link7" body2="gripper_base"/>
  </contact>

  <!-- Joint PD servos: gainprm = kp, biasprm = (0, -kp, -kv), kv = kp / 10; torque limits from FACTS §4. -->
  <actuator>
    <general name="panda_act1" class="panda" joint="panda_joint1" gainprm="4500" biasprm="0 -4500 -450"
             ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <general name="panda_act2" class="panda" joint="panda_joint2" gainprm="4500" biasprm="0 -4500 -450"
             ctrlrange="-1.7628 1.7628" forcerange="-87 87"/>
    <general name="panda_act3" class="panda" joint="panda_joint3" gainprm="3500" biasprm="0 -3500 -350"
             ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <general name="panda_act4" class="panda" joint="panda_joint4" gainprm="3500" biasprm="0 -3500 -350"
             ctrlrange="-3.0718 -0.0698" forcerange="-87 87"/>
    <general name="panda_act5" class="panda" joint="panda_joint5" gainprm="2000" biasprm="0 -2000 -200"
             ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
    <general name="panda_act6" class="panda" joint="panda_joint6" gainprm="2000" biasprm="0 -2000 -200"
             ctrlrange="-0.0175 3.7525" forcerange="-12 12"/>
    <general name="panda_act7" class="panda" joint="panda_joint7" gainprm="2000" biasprm="0 -2000 -200"
             ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
  </actuator>

  <!-- The gripper's defaults, loop closures, drive tendon and actuator (after the arm's actuators). -->
  <include file="robotiq_2f85.xml"/>
</mujoco>
