<!-- A light switch: a weighted base plate and a tall spring-loaded rocker on a slide joint, built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="switch">
  <custom>
    <text name="parts" data="buttonPart"/>
    <text name="placement" data="table"/>
  </custom>
  <worldbody>
    <body name="switch">
      <freejoint name="switch/free"/>
      <geom name="switch/base" type="box" size="0.045 0.045 0.006" pos="0 0 0.006" mass="0.3" rgba="0.95 0.95 0.9 1"/>
      <body name="switch/button" pos="0 0 0.012">
        <joint name="switch/button" type="slide" axis="0 0 1" range="-0.006 0" limited="true" stiffness="300" springref="0" damping="0.3"/>
        <geom name="switch/buttonPart" type="box" size="0.02 0.02 0.011" pos="0 0 0.011" mass="0.01" rgba="0.9 0.8 0.2 1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
