<!-- A toothbrush: handle, head and a bristle block, built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="toothbrush">
  <custom>
    <text name="parts" data="holdingPart brushingPart"/>
    <text name="placement" data="table"/>
  </custom>
  <worldbody>
    <body name="toothbrush">
      <freejoint name="toothbrush/free"/>
      <geom name="toothbrush/holdingPart" type="box" size="0.07 0.01 0.01" pos="-0.03 0 0.01" mass="0.03" rgba="0.9 0.9 0.95 1"/>
      <geom name="toothbrush/brushingPart1" type="box" size="0.02 0.01 0.008" pos="0.06 0 0.008" mass="0.008" rgba="0.9 0.9 0.95 1"/>
      <geom name="toothbrush/brushingPart2" type="box" size="0.016 0.008 0.008" pos="0.062 0 0.024" mass="0.004" rgba="0.3 0.7 1 1"/>
    </body>
  </worldbody>
</mujoco>
