<!-- A drinks can (closed cylinder), built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="can">
  <custom>
    <text name="parts" data="containingPart"/>
    <text name="placement" data="table"/>
  </custom>
  <worldbody>
    <body name="can">
      <freejoint name="can/free"/>
      <geom name="can/containingPart" type="cylinder" size="0.033 0.055" pos="0 0 0.055" mass="0.2" rgba="0.8 0.1 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
