<!-- A bottle: body and shoulder contain, the neck is where it is held, built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="bottle">
  <custom>
    <text name="parts" data="holdingPart containingPart"/>
    <text name="placement" data="table"/>
  </custom>
  <worldbody>
    <body name="bottle">
      <freejoint name="bottle/free"/>
      <geom name="bottle/containingPart1" type="cylinder" size="0.03 0.05" pos="0 0 0.05" mass="0.2" rgba="0.2 0.6 0.3 1"/>
      <geom name="bottle/containingPart2" type="cylinder" size="0.021 0.01" pos="0 0 0.11" mass="0.02" rgba="0.2 0.6 0.3 1"/>
      <geom name="bottle/holdingPart" type="cylinder" size="0.014 0.035" pos="0 0 0.155" mass="0.03" rgba="0.2 0.6 0.3 1"/>
    </body>
  </worldbody>
</mujoco>
