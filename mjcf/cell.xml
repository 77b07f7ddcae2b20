<!-- The twinpick cell: table, rack, cameras and lights around a Franka Panda with a Robotiq 2F-85.
     World frame = Panda base frame (link0), z up; the table top is the plane z = 0.
     Units: metres, kilograms, seconds, radians (camera fovy is always degrees in MJCF). -->
<mujoco model="twinpick_cell">
  <compiler angle="radian" autolimits="true"/>

  <!-- Solver settings for stable grasps (FACTS §2): elliptic cone, impratio 10, implicit, 2 ms;
       sparse constraint Jacobian (13 % faster than dense at nv = 45, measured). -->
  <option timestep="0.002" integrator="implicit" cone="elliptic" impratio="10" solver="Newton" jacobian="sparse"
          iterations="100" tolerance="1e-8">
    <!-- Several contact points per convex pair: mesh objects rest flat on the table and rack
         instead of rocking on one point (measured: deepest contact 0.09 mm vs 1-2 mm). -->
    <flag multiccd="enable"/>
  </option>
  <!-- Fixed contact/constraint buffers sized for clutter; overflows are reported as failures. -->
  <size nconmax="300" njmax="1000" nstack="2000000"/>

  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="0"/>
    <map znear="0.01" zfar="50"/>
  </visual>

  <asset>
    <texture name="floor_tex" type="2d" builtin="checker" rgb1="0.35 0.37 0.40" rgb2="0.30 0.32 0.35"
             width="256" height="256"/>
    <material name="floor_mat" texture="floor_tex" texrepeat="8 8"/>
    <material name="table_mat" rgba="0.72 0.62 0.50 1"/>
    <material name="rack_mat" rgba="0.25 0.45 0.75 1"/>
  </asset>

  <worldbody>
    <!-- Lights: one from above the table, one from the side. -->
    <light name="light_top" pos="0.5 0 2.0" dir="0 0 -1" directional="true" diffuse="0.7 0.7 0.7"/>
    <light name="light_side" pos="1.5 1.0 1.5" dir="-0.6 -0.4 -0.6" diffuse="0.3 0.3 0.3"/>

    <!-- Floor 0.75 m below the table top (visual and a catch plane for drops). -->
    <geom name="floor" type="plane" pos="0 0 -0.75" size="3 3 0.1" material="floor_mat"/>

    <!-- Table: 1.2 x 1.4 m top, surface at z = 0. -->
    <geom name="table_top" type="box" pos="0.45 0 -0.025" size="0.6 0.7 0.025" material="table_mat"
          friction="0.8 0.005 0.0001"/>
    <!-- Its top face for the executor's fast object contacts (twin/flat_face_contacts.h): a plane
         right after the box, on its top face, colliding with nothing itself; hidden (group 3). -->
    <geom name="table_top_face" type="plane" pos="0.45 0 0" size="0.6 0.7 0.01" contype="0" conaffinity="0"
          group="3" rgba="0 0 0 0"/>

    <!-- Rack: a small stand whose top face (z = 0.06) takes the placed object upright. -->
    <body name="rack" pos="0.40 -0.40 0">
      <geom name="rack_top" type="box" pos="0 0 0.05" size="0.07 0.07 0.01" material="rack_mat"
            friction="0.9 0.005 0.0001"/>
      <geom name="rack_leg" type="box" pos="0 0 0.02" size="0.03 0.03 0.02" material="rack_mat"/>
      <site name="rack_place" pos="0 0 0.06" size="0.005" rgba="1 0 0 0.5"/>
    </body>

    <!-- Depth camera over the pick area: 640x480, fx = fy = 540 px -> fovy = 2 atan(240/540) = 47.9276 deg. -->
    <camera name="cam_pick" pos="0.55 0.10 0.85" xyaxes="1 0 0 0 1 0" fovy="47.9276"/>
    <!-- Depth camera at the rack, looking at the space just above it. -->
    <body name="rack_view_target" pos="0.40 -0.40 0.15"/>
    <camera name="cam_rack" pos="0.85 -0.75 0.35" mode="targetbody" target="rack_view_target" fovy="47.9276"/>
    <!-- Overview camera for the review video. -->
    <body name="overview_target" pos="0.40 -0.10 0.25"/>
    <camera name="cam_overview" pos="1.45 0.70 1.00" mode="targetbody" target="overview_target" fovy="50"/>
  </worldbody>

  <!-- The robot: Panda base at the world origin, 2F-85 on its flange (defaults, bodies, actuators). -->
  <include file="panda.xml"/>
</mujoco>
