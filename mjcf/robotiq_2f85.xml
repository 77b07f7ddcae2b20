<!-- Robotiq 2F-85 (our own MJCF): defaults, the loop-closing equalities, the drive tendon, the
     actuator and the contact filter. The bodies are in robotiq_2f85_body.xml (included inside
     panda_link7 by panda.xml). Both files are included by panda.xml at the top level of <mujoco>.

     Per finger (planar, all pins along the gripper x axis; joint 0 = fully open):
       driver (crank, actuated) -> coupler (pinned to the driver tip) --connect--> follower
       spring link (proximal phalanx, passive)  -> follower (distal phalanx with the pad)
     With the coupler on its stop the chain base-driver/coupler-follower-spring link is a
     parallelogram (both links 57.12 mm, pivots 17.9 mm apart in y, 6.5 mm in z): the pad translates
     (parallel pinch) 42.5 mm inward and 13.2 mm outward along z while the driver turns 0 -> 0.8 rad.
     When the spring link (proximal phalanx) is blocked, the driver keeps turning, the coupler leaves
     its stop against its preloaded spring and the follower turns inward about the spring link's tip
     (power wrap). Left and right drivers are equal (joint equality). Dimensions: docs/cell_model.md. -->
<mujoco>
  <default>
    <default class="gripper">
      <!-- Gripper geoms collide with the world (contype 1 bodies) but never with each other. -->
      <geom type="capsule" contype="2" conaffinity="1" condim="3" friction="0.9 0.005 0.0001"
            rgba="0.15 0.15 0.16 1"/>
      <joint armature="0.0005" damping="0.002" limited="true"/>
      <equality solref="0.004 1" solimp="0.95 0.99 0.001 0.5 2"/>
      <default class="gripper_driver">
        <joint range="0 0.8" armature="0.005" damping="0.1"/>
      </default>
      <default class="gripper_coupler">
        <!-- Stop at 0 (upper limit); spring preload 0.5 N m pushes it there. -->
        <joint range="-1.6 0" stiffness="1.0" springref="0.5" solreflimit="0.004 1"/>
      </default>
      <default class="gripper_passive">
        <joint solreflimit="0.004 1"/>
      </default>
      <default class="gripper_pad">
        <!-- Pads: one capsule per finger (no box-box contact), 14 mm thick, 44 mm long; priority over
             objects, friction 0.9 (rubber). The real pad is a ~2 x 4 cm rubber patch (issue 11,
             docs/cell_model.md "Pad contact patch"): condim 6 with the patch's torsional friction
             mu * r_mean = 0.9 * 11.9 mm = 0.0107 m (r_mean: mean distance from the centre of a uniformly
             pressed 2 x 4 cm rectangle) and rolling friction 0.01 m (the patch's half width: the moment
             it resists about an in-plane axis per newton), and a stiff impedance (solimp 0.99-0.999)
             so a torque below that capacity does not creep (1 kg 5 cm off its centre of mass:
             6.8 deg -> 1.1 deg over a 4.5 s hold). -->
        <geom size="0.007" condim="6" friction="0.9 0.0107 0.01" priority="1"
              solref="0.004 1" solimp="0.99 0.999 0.001 0.5 2" rgba="0.35 0.35 0.38 1"/>
      </default>
    </default>
  </default>

  <!-- One drive tendon: the mean of both driver angles [rad]. -->
  <tendon>
    <fixed name="gripper_drive">
      <joint joint="gripper_left_driver" coef="0.5"/>
      <joint joint="gripper_right_driver" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <!-- Close each finger's loop: coupler tip = the follower's outer knuckle point. -->
    <connect name="gripper_left_loop" class="gripper" body1="gripper_left_coupler" body2="gripper_left_follower"
             anchor="0 0 0.03"/>
    <connect name="gripper_right_loop" class="gripper" body1="gripper_right_coupler" body2="gripper_right_follower"
             anchor="0 0 0.03"/>
    <!-- Both fingers move together (the real gripper's single drive). -->
    <joint name="gripper_sync" class="gripper" joint1="gripper_right_driver" joint2="gripper_left_driver"
           polycoef="0 1 0 0 0"/>
  </equality>

  <!-- Position servo on the drive tendon [rad]: the command passes a first-order filter (act, time
       constant 0.2 s: full stroke in about 0.6 s, pad speed <= ~0.15 m/s like the real gripper), then
       force = 320 act - 400 L - 7 Ldot [N m], i.e. target L = 0.8 rad * act, saturated at 10 N m
       (5 N m per driver): about 90-115 N pad force over the stroke. -->
  <actuator>
    <general name="gripper_act" tendon="gripper_drive" ctrlrange="0 1" dyntype="filter" dynprm="0.2" gaintype="fixed" gainprm="320"
             biastype="affine" biasprm="0 -400 -7" forcerange="-10 10"/>
  </actuator>
</mujoco>
