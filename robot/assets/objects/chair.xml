<!-- A small (child's) chair, seat 26 cm square at 0.5 m, standing on the floor beside the table, its back turned away from it:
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
      <geom name="chair/supportingPart1" type="box" size="0.13 0.13 0.015" pos="0 0 0.49" mass="0.4" rgba="0.5 0.3 0.15 1"/>
      <!-- the seat's apron: vertical faces under its edges (where a chair is pushed) -->
      <geom name="chair/supportingPart2" type="box" size="0.13 0.01 0.025" pos="0 0.12 0.45" mass="0.03" rgba="0.45 0.28 0.14 1"/>
      <geom name="chair/supportingPart3" type="box" size="0.13 0.01 0.025" pos="0 -0.12 0.45" mass="0.03" rgba="0.45 0.28 0.14 1"/>
      <geom name="chair/supportingPart4" type="box" size="0.01 0.11 0.025" pos="0.12 0 0.45" mass="0.03" rgba="0.45 0.28 0.14 1"/>
      <geom name="chair/supportingPart5" type="box" size="0.01 0.11 0.025" pos="-0.12 0 0.45" mass="0.03" rgba="0.45 0.28 0.14 1"/>
      <geom name="chair/leg1" type="box" size="0.015 0.015 0.2375" pos="0.115 0.115 0.2375" mass="0.06" rgba="0.4 0.25 0.12 1"/>
      <geom name="chair/leg2" type="box" size="0.015 0.015 0.2375" pos="-0.115 0.115 0.2375" mass="0.06" rgba="0.4 0.25 0.12 1"/>
      <geom name="chair/leg3" type="box" size="0.015 0.015 0.2375" pos="0.115 -0.115 0.2375" mass="0.06" rgba="0.4 0.25 0.12 1"/>
      <geom name="chair/leg4" type="box" size="0.015 0.015 0.2375" pos="-0.115 -0.115 0.2375" mass="0.06" rgba="0.4 0.25 0.12 1"/>
      <geom name="chair/back" type="box" size="0.015 0.13 0.14" pos="-0.115 0 0.645" mass="0.2" rgba="0.5 0.3 0.15 1"/>
    </body>
  </worldbody>
</mujoco>
