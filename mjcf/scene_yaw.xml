<!-- scene.xml for the hip-yaw biped (biped_yaw.xml, mjcf/README.md), otherwise the same file.
     The world around the biped: floor, light, a tracking camera, solver options.  Timestep,
     contact and solver parameters are the project's defaults, chosen from `contourwalk impact-check`
     (docs/impact.md); the floor has the feet's contact parameters (class "contact"), and this file
     alone is the model `contourwalk run` simulates (mjcf/README.md). -->
<mujoco model="contourwalk_scene_yaw">
  <include file="biped_yaw.xml"/>

  <option timestep="0.001" integrator="implicitfast" cone="elliptic" solver="Newton"
          impratio="1" iterations="50" tolerance="1e-10"/>

  <visual>
    <global offwidth="1280" offheight="720"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.86" rgb2="0.7 0.72 0.75"
             width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true" reflectance="0.05"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.6 0.75 0.9" rgb2="0.95 0.97 1"
             width="256" height="256"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 5" dir="0.2 0.3 -1" directional="true" diffuse="0.7 0.7 0.7"/>
    <!-- the ground contact of biped.xml's class "contact", the feet's -->
    <geom name="floor" class="contact" type="plane" size="0 0 0.05" material="grid" contype="0" conaffinity="1"/>
    <!-- keeps its offset from the centre of mass: the view of src/contourwalk/analysis/render.py's "follow" camera (3.4 m from
         a point 0.8 m up, azimuth 105 deg, elevation -12 deg) at the initial state, whole robot in frame -->
    <camera name="track" mode="trackcom" pos="0.66 -3.21 1.51" xyaxes="0.966 0.259 0 -0.054 0.201 0.978"/>
  </worldbody>
</mujoco>
