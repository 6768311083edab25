<!-- A mug: an open cylinder and a wide handle loop (7.5 cm, room for the Jaco's fingers), built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="mug">
  <custom>
    <text name="parts" data="holdingPart containingPart"/>
    <text name="placement" data="table"/>
  </custom>
  <worldbody>
    <body name="mug">
      <freejoint name="mug/free"/>
      <geom name="mug/containingPart1" type="box" size="0.0030 0.0176 0.0450" pos="0.0370 0.0000 0.0450" quat="1.00000 0 0 0.00000" mass="0.018" rgba="0.9 0.5 0.3 1"/>
      <geom name="mug/containingPart2" type="box" size="0.0030 0.0176 0.0450" pos="0.0262 0.0262 0.0450" quat="0.92388 0 0 0.38268" mass="0.018" rgba="0.9 0.5 0.3 1"/>
      <geom name="mug/containingPart3" type="box" size="0.0030 0.0176 0.0450" pos="0.0000 0.0370 0.0450" quat="0.70711 0 0 0.70711" mass="0.018" rgba="0.9 0.5 0.3 1"/>
      <geom name="mug/containingPart4" type="box" size="0.0030 0.0176 0.0450" pos="-0.0262 0.0262 0.0450" quat="0.38268 0 0 0.92388" mass="0.018" rgba="0.9 0.5 0.3 1"/>
      <geom name="mug/containingPart5" type="box" size="0.0030 0.0176 0.0450" pos="-0.0370 0.0000 0.0450" quat="0.00000 0 0 1.00000" mass="0.018" rgba="0.9 0.5 0.3 1"/>
      <geom name="mug/containingPart6" type="box" size="0.0030 0.0176 0.0450" pos="-0.0262 -0.0262 0.0450" quat="-0.38268 0 0 0.92388" mass="0.018" rgba="0.9 0.5 0.3 1"/>
      <geom name="mug/containingPart7" type="box" size="0.0030 0.0176 0.0450" pos="-0.0000 -0.0370 0.0450" quat="-0.70711 0 0 0.70711" mass="0.018" rgba="0.9 0.5 0.3 1"/>
      <geom name="mug/containingPart8" type="box" size="0.0030 0.0176 0.0450" pos="0.0262 -0.0262 0.0450" quat="-0.92388 0 0 0.38268" mass="0.018" rgba="0.9 0.5 0.3 1"/>
      <geom name="mug/containingPart9" type="cylinder" size="0.0400 0.003" pos="0 0 0.0030" mass="0.036" rgba="0.9 0.5 0.3 1"/>
      <geom name="mug/holdingPart1" type="box" size="0.0375 0.006 0.0075" pos="0.0775 0 0.0775" mass="0.012" rgba="0.9 0.5 0.3 1"/>
      <geom name="mug/holdingPart2" type="box" size="0.0375 0.006 0.006" pos="0.0775 0 0.026" mass="0.01" rgba="0.9 0.5 0.3 1"/>
      <geom name="mug/holdingPart3" type="box" size="0.005 0.006 0.0325" pos="0.11 0 0.052" mass="0.01" rgba="0.9 0.5 0.3 1"/>
    </body>
  </worldbody>
</mujoco>
