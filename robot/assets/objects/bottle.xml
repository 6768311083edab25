<!-- A wide-mouth bottle: body and shoulder contain, the neck (4.8 cm across: the three fingers close round it) is where it is held and its mouth is wide enough to pour into, built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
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
      <geom name="bottle/containingPart1" type="cylinder" size="0.03 0.0425" pos="0 0 0.0425" mass="0.2" rgba="0.2 0.6 0.3 1"/>
      <geom name="bottle/containingPart2" type="cylinder" size="0.027 0.0075" pos="0 0 0.0925" mass="0.02" rgba="0.2 0.6 0.3 1"/>
      <geom name="bottle/holdingPart" type="cylinder" size="0.024 0.02" pos="0 0 0.12" mass="0.03" rgba="0.2 0.6 0.3 1"/>
    </body>
  </worldbody>
</mujoco>
