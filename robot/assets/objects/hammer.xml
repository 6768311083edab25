<!-- A hammer: handle and a head lying flat, built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="hammer">
  <custom>
    <text name="parts" data="holdingPart poundingPart"/>
    <text name="placement" data="table"/>
  </custom>
  <worldbody>
    <body name="hammer">
      <freejoint name="hammer/free"/>
      <geom name="hammer/holdingPart" type="box" size="0.07 0.012 0.012" pos="-0.03 0 0.012" mass="0.04" rgba="0.6 0.4 0.2 1"/>
      <geom name="hammer/poundingPart" type="box" size="0.015 0.045 0.02" pos="0.055 0 0.02" mass="0.12" rgba="0.3 0.3 0.35 1"/>
    </body>
  </worldbody>
</mujoco>
