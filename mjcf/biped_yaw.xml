<!--
  contourwalk yaw biped (mjcf/README.md, "The hip-yaw biped"): biped.xml with one more hinge in each
  leg, hip_yaw_L/R, about the thigh's long axis through the hip joint (after hip roll and pitch), so
  that the robot can turn: 13 hinges.  The masses, lengths and everything else are biped.xml's; with
  both yaw angles at zero it is the 9-joint model below, joint for joint.

  (biped.xml's header:) contourwalk biped: the 9-joint 3-D biped of "Straight-Line Contouring Control of Fully
  Actuated 3-D Bipedal Robotic Walking" (Fig. 1, Sec. VI), plus the two swing-ankle hinges
  that the paper's massless foot drops.  mjcf/README.md gives the sources and every choice made here.

  Paper parameters: m1 = 3 kg (lower limb), m2 = 6 kg (upper limb), mT = 20 kg (trunk),
  l1 = l2 = 0.4 m, l3 = 0.8 m, hip width w = 0.3 m, link masses lumped at link centres.
  Frame: X forward, Y left, Z up.  Left leg at +w/2.  Pitch joints rotate about +Y,
  roll joints about +X.  Knee flexion is positive (shin swings backwards).
  The feet, contacts and weld written here are the defaults of contourwalk.model.ModelParams;
  a scenario's model: keys override them at load time.
-->
<mujoco model="contourwalk_biped_yaw">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>

  <default>
    <default class="biped">
      <joint type="hinge" damping="0" armature="0" frictionloss="0" limited="true"/>
      <motor ctrllimited="false" gear="1"/>
      <default class="visual">
        <geom type="capsule" contype="0" conaffinity="0" group="1" density="0" rgba="0.55 0.6 0.7 1"/>
      </default>
      <default class="pitch">
        <joint axis="0 1 0"/>
      </default>
      <default class="roll">
        <joint axis="1 0 0"/>
      </default>
      <default class="yaw">
        <joint axis="0 0 1"/>
      </default>
    </default>
    <!-- the ground contact, feet and floor alike (scene.xml's floor uses it): mu = 0.8 and the
         solref/solimp chosen from `contourwalk impact-check` (docs/impact.md) -->
    <default class="contact">
      <geom condim="6" friction="0.8 0.02 0.001" solref="0.002 2.5" solimp="0.99 0.999 0.0005 0.5 2"/>
      <default class="foot">
        <!-- feet are the only colliding geoms: contype 1 against the floor's conaffinity 1 -->
        <geom type="box" contype="1" conaffinity="0" group="2" density="0" rgba="0.25 0.25 0.3 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- pelvis = the hip link H_L H_R of Fig. 1; massless in the paper -->
    <body name="pelvis" pos="0 0 0.84" childclass="biped">
      <freejoint name="root"/>
      <!-- massless in the paper; a massless hip link makes M singular (pelvis pitch with counter-rotating
           trunk and hip-pitch joints moves no mass), so it gets a small, realistic inertia -->
      <inertial pos="0 0 0" mass="0.1" diaginertia="1e-3 1e-3 1e-3"/>
      <geom class="visual" fromto="0 -0.15 0 0 0.15 0" size="0.03" rgba="0.8 0.5 0.2 1"/>
      <site name="hip" pos="0 0 0" size="0.02"/>
      <site name="hip_L" pos="0 0.15 0" size="0.015"/>
      <site name="hip_R" pos="0 -0.15 0" size="0.015"/>

      <body name="trunk" pos="0 0 0">
        <!-- q9: trunk pitch relative to the pelvis (the paper's figure is not in the text) -->
        <joint name="trunk" class="pitch" range="-1.2 1.2"/>
        <inertial pos="0 0 0.4" mass="20" diaginertia="1e-4 1e-4 1e-4"/>
        <geom class="visual" fromto="0 0 0 0 0 0.8" size="0.05" rgba="0.8 0.5 0.2 1"/>
        <site name="trunk_com" pos="0 0 0.4" size="0.02"/>
        <site name="trunk_top" pos="0 0 0.8" size="0.02"/>
      </body>

      <body name="thigh_L" pos="0 0.15 0">
        <joint name="hip_roll_L" class="roll" range="-0.8 0.8"/>
        <joint name="hip_pitch_L" class="pitch" range="-1.6 1.2"/>
        <!-- about the thigh's long axis (z of the thigh after roll and pitch), through the hip joint -->
        <joint name="hip_yaw_L" class="yaw" range="-0.8 0.8"/>
        <inertial pos="0 0 -0.2" mass="6" diaginertia="1e-4 1e-4 1e-4"/>
        <geom class="visual" fromto="0 0 0 0 0 -0.4" size="0.035"/>
        <body name="shin_L" pos="0 0 -0.4">
          <joint name="knee_L" class="pitch" range="0 2.6"/>
          <inertial pos="0 0 -0.2" mass="3" diaginertia="1e-4 1e-4 1e-4"/>
          <geom class="visual" fromto="0 0 0 0 0 -0.4" size="0.03"/>
          <site name="knee_L" pos="0 0 0" size="0.015"/>
          <body name="foot_L" pos="0 0 -0.4">
            <joint name="ankle_pitch_L" class="pitch" range="-1.2 1.2"/>
            <joint name="ankle_roll_L" class="roll" range="-0.8 0.8"/>
            <!-- a solid 0.22 x 0.12 x 0.02 m box of 0.3 kg: m/12 (b² + c², a² + c², a² + b²) in double
                 precision, written to 17 digits so that this file is exactly the model contourwalk builds -->
            <inertial pos="0 0 -0.01" mass="0.3"
                      diaginertia="0.00036999999999999994 0.0012199999999999997 0.0015699999999999998"/>
            <geom name="foot_L" class="foot" pos="0 0 -0.01" size="0.11 0.06 0.01"/>
            <site name="sole_L" pos="0 0 -0.02" size="0.01"/>
          </body>
        </body>
      </body>

      <body name="thigh_R" pos="0 -0.15 0">
        <joint name="hip_roll_R" class="roll" range="-0.8 0.8"/>
        <joint name="hip_pitch_R" class="pitch" range="-1.6 1.2"/>
        <!-- about the thigh's long axis (z of the thigh after roll and pitch), through the hip joint -->
        <joint name="hip_yaw_R" class="yaw" range="-0.8 0.8"/>
        <inertial pos="0 0 -0.2" mass="6" diaginertia="1e-4 1e-4 1e-4"/>
        <geom class="visual" fromto="0 0 0 0 0 -0.4" size="0.035"/>
        <body name="shin_R" pos="0 0 -0.4">
          <joint name="knee_R" class="pitch" range="0 2.6"/>
          <inertial pos="0 0 -0.2" mass="3" diaginertia="1e-4 1e-4 1e-4"/>
          <geom class="visual" fromto="0 0 0 0 0 -0.4" size="0.03"/>
          <site name="knee_R" pos="0 0 0" size="0.015"/>
          <body name="foot_R" pos="0 0 -0.4">
            <joint name="ankle_pitch_R" class="pitch" range="-1.2 1.2"/>
            <joint name="ankle_roll_R" class="roll" range="-0.8 0.8"/>
            <!-- a solid 0.22 x 0.12 x 0.02 m box of 0.3 kg: m/12 (b² + c², a² + c², a² + b²) in double
                 precision, written to 17 digits so that this file is exactly the model contourwalk builds -->
            <inertial pos="0 0 -0.01" mass="0.3"
                      diaginertia="0.00036999999999999994 0.0012199999999999997 0.0015699999999999998"/>
            <geom name="foot_R" class="foot" pos="0 0 -0.01" size="0.11 0.06 0.01"/>
            <site name="sole_R" pos="0 0 -0.02" size="0.01"/>
          </body>
        </body>
      </body>
    </body>

    <!-- stance anchors for `support: held`: mocap bodies that a weld ties the stance foot to -->
    <body name="anchor_L" mocap="true" pos="0 0.15 0.02"/>
    <body name="anchor_R" mocap="true" pos="0 -0.15 0.02"/>
  </worldbody>

  <equality>
    <!-- switched on at the landing pose through d.eq_active, released at the next touchdown -->
    <weld name="hold_L" body1="foot_L" body2="anchor_L" relpose="0 0 0 1 0 0 0" active="false"
          solref="0.002 1" solimp="0.9999 0.9999 0.001 0.5 2"/>
    <weld name="hold_R" body1="foot_R" body2="anchor_R" relpose="0 0 0 1 0 0 0" active="false"
          solref="0.002 1" solimp="0.9999 0.9999 0.001 0.5 2"/>
  </equality>

  <keyframe>
    <!-- standing at rest: legs straight, both soles flat on the floor, each foot at its anchor -->
    <key name="stand" qpos="0 0 0.82 1 0 0 0  0  0 0 0 0 0 0  0 0 0 0 0 0"/>
  </keyframe>

  <actuator>
    <motor name="trunk" joint="trunk" class="biped"/>
    <motor name="hip_roll_L" joint="hip_roll_L" class="biped"/>
    <motor name="hip_pitch_L" joint="hip_pitch_L" class="biped"/>
    <motor name="hip_yaw_L" joint="hip_yaw_L" class="biped"/>
    <motor name="knee_L" joint="knee_L" class="biped"/>
    <motor name="ankle_pitch_L" joint="ankle_pitch_L" class="biped"/>
    <motor name="ankle_roll_L" joint="ankle_roll_L" class="biped"/>
    <motor name="hip_roll_R" joint="hip_roll_R" class="biped"/>
    <motor name="hip_pitch_R" joint="hip_pitch_R" class="biped"/>
    <motor name="hip_yaw_R" joint="hip_yaw_R" class="biped"/>
    <motor name="knee_R" joint="knee_R" class="biped"/>
    <motor name="ankle_pitch_R" joint="ankle_pitch_R" class="biped"/>
    <motor name="ankle_roll_R" joint="ankle_roll_R" class="biped"/>
  </actuator>
</mujoco>
