<!-- A drinking cup: an open cylinder of wall segments and a base, built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="cup">
  <custom>
    <text name="parts" data="containingPart"/>
    <text name="placement" data="table"/>
  </custom>
  <worldbody>
    <body name="cup">
      <freejoint name="cup/free"/>
      <geom name="cup/containingPart1" type="box" size="0.0025 0.0155 0.0450" pos="0.0325 0.0000 0.0450" quat="1.00000 0 0 0.00000" mass="0.012" rgba="0.85 0.85 0.9 1"/>
      <geom name="cup/containingPart2" type="box" size="0.0025 0.0155 0.0450" pos="0.0230 0.0230 0.0450" quat="0.92388 0 0 0.38268" mass="0.012" rgba="0.85 0.85 0.9 1"/>
      <geom name="cup/containingPart3" type="box" size="0.0025 0.0155 0.0450" pos="0.0000 0.0325 0.0450" quat="0.70711 0 0 0.70711" mass="0.012" rgba="0.85 0.85 0.9 1"/>
      <geom name="cup/containingPart4" type="box" size="0.0025 0.0155 0.0450" pos="-0.0230 0.0230 0.0450" quat="0.38268 0 0 0.92388" mass="0.012" rgba="0.85 0.85 0.9 1"/>
      <geom name="cup/containingPart5" type="box" size="0.0025 0.0155 0.0450" pos="-0.0325 0.0000 0.0450" quat="0.00000 0 0 1.00000" mass="0.012" rgba="0.85 0.85 0.9 1"/>
      <geom name="cup/containingPart6" type="box" size="0.0025 0.0155 0.0450" pos="-0.0230 -0.0230 0.0450" quat="-0.38268 0 0 0.92388" mass="0.012" rgba="0.85 0.85 0.9 1"/>
      <geom name="cup/containingPart7" type="box" size="0.0025 0.0155 0.0450" pos="-0.0000 -0.0325 0.0450" quat="-0.70711 0 0 0.70711" mass="0.012" rgba="0.85 0.85 0.9 1"/>
      <geom name="cup/containingPart8" type="box" size="0.0025 0.0155 0.0450" pos="0.0230 -0.0230 0.0450" quat="-0.92388 0 0 0.38268" mass="0.012" rgba="0.85 0.85 0.9 1"/>
      <geom name="cup/containingPart9" type="cylinder" size="0.0350 0.003" pos="0 0 0.0030" mass="0.024" rgba="0.85 0.85 0.9 1"/>
    </body>
  </worldbody>
</mujoco>
