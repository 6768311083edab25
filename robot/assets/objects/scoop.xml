<!-- A scoop: handle and a shallow open box (5 x 4 cm: it fits into the bowl's opening tilted), built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="scoop">
  <custom>
    <text name="parts" data="holdingPart scoopingPart"/>
    <text name="placement" data="table"/>
  </custom>
  <worldbody>
    <body name="scoop">
      <freejoint name="scoop/free"/>
      <geom name="scoop/holdingPart" type="box" size="0.06 0.011 0.011" pos="-0.06 0 0.011" mass="0.04" rgba="0.2 0.5 0.8 1"/>
      <geom name="scoop/scoopingPart1" type="box" size="0.025 0.02 0.002" pos="0.025 0 0.002" mass="0.006" rgba="0.2 0.6 0.9 1"/>
      <geom name="scoop/scoopingPart2" type="box" size="0.002 0.02 0.012" pos="0.048 0 0.012" mass="0.004" rgba="0.2 0.6 0.9 1"/>
      <geom name="scoop/scoopingPart3" type="box" size="0.025 0.002 0.012" pos="0.025 0.018 0.012" mass="0.004" rgba="0.2 0.6 0.9 1"/>
      <geom name="scoop/scoopingPart4" type="box" size="0.025 0.002 0.012" pos="0.025 -0.018 0.012" mass="0.004" rgba="0.2 0.6 0.9 1"/>
    </body>
  </worldbody>
</mujoco>
