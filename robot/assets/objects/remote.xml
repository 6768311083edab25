<!-- A TV remote: the case and two spring-loaded buttons on slide joints, built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="remote">
  <custom>
    <text name="parts" data="holdingPart buttonPart"/>
    <text name="placement" data="table"/>
  </custom>
  <worldbody>
    <body name="remote">
      <freejoint name="remote/free"/>
      <geom name="remote/holdingPart" type="box" size="0.08 0.025 0.011" pos="0 0 0.011" mass="0.12" rgba="0.15 0.15 0.15 1"/>
      <body name="remote/button1" pos="0.035 0 0.022">
        <joint name="remote/button1" type="slide" axis="0 0 1" range="-0.004 0" limited="true" stiffness="200" springref="0" damping="0.3"/>
        <geom name="remote/buttonPart1" type="box" size="0.011 0.011 0.003" pos="0 0 0.003" mass="0.004" rgba="0.8 0.1 0.1 1"/>
      </body>
      <body name="remote/button2" pos="-0.01 0 0.022">
        <joint name="remote/button2" type="slide" axis="0 0 1" range="-0.004 0" limited="true" stiffness="200" springref="0" damping="0.3"/>
        <geom name="remote/buttonPart2" type="box" size="0.011 0.011 0.003" pos="0 0 0.003" mass="0.004" rgba="0.1 0.6 0.1 1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
