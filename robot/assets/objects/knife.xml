<!-- A table knife (22 cm): wooden handle, steel blade standing on its back edge, built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="knife">
  <custom>
    <text name="parts" data="holdingPart cuttingPart"/>
    <text name="placement" data="table"/>
  </custom>
  <worldbody>
    <body name="knife">
      <freejoint name="knife/free"/>
      <geom name="knife/holdingPart" type="box" size="0.05 0.0125 0.0125" pos="-0.05 0 0.0125" mass="0.06" rgba="0.55 0.35 0.2 1"/>
      <geom name="knife/cuttingPart" type="box" size="0.06 0.004 0.014" pos="0.06 0 0.014" mass="0.04" rgba="0.75 0.75 0.8 1"/>
    </body>
  </worldbody>
</mujoco>
