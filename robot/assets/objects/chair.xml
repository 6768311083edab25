<!-- A small chair standing on the floor beside the table, its back turned away from it:
     the seat supports, legs and back are structure. Built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="chair">
  <custom>
    <text name="parts" data="supportingPart"/>
    <text name="placement" data="floor"/>
  </custom>
  <worldbody>
    <body name="chair" quat="0.70710678 0 0 -0.70710678">
      <freejoint name="chair/free"/>
      <geom name="chair/supportingPart" type="box" size="0.17 0.17 0.015" pos="0 0 0.435" mass="0.8" rgba="0.5 0.3 0.15 1"/>
      <geom name="chair/leg1" type="box" size="0.015 0.015 0.21" pos="0.15 0.15 0.21" mass="0.1" rgba="0.4 0.25 0.12 1"/>
      <geom name="chair/leg2" type="box" size="0.015 0.015 0.21" pos="-0.15 0.15 0.21" mass="0.1" rgba="0.4 0.25 0.12 1"/>
      <geom name="chair/leg3" type="box" size="0.015 0.015 0.21" pos="0.15 -0.15 0.21" mass="0.1" rgba="0.4 0.25 0.12 1"/>
      <geom name="chair/leg4" type="box" size="0.015 0.015 0.21" pos="-0.15 -0.15 0.21" mass="0.1" rgba="0.4 0.25 0.12 1"/>
      <geom name="chair/back" type="box" size="0.015 0.17 0.16" pos="-0.155 0 0.61" mass="0.3" rgba="0.5 0.3 0.15 1"/>
    </body>
  </worldbody>
</mujoco>
