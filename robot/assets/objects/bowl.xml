<!-- A small bowl: a shallow open cylinder, 9 cm across (the open Jaco hand spans 10.8 cm), built from primitive geoms. Every geom is named <object>/<part>[k] so that contacts and
     segmentation ids map back to functional parts; the "parts" text lists this object's
     functional parts, "placement" says where the world builder puts it (table or floor).
     Body frame: origin at the centre of the footprint, z = 0 on the supporting surface. -->
<mujoco model="bowl">
  <custom>
    <text name="parts" data="containingPart"/>
    <text name="placement" data="table"/>
  </custom>
  <worldbody>
    <body name="bowl">
      <freejoint name="bowl/free"/>
      <geom name="bowl/containingPart1" type="box" size="0.0025 0.0131 0.0225" pos="0.0425 0.0000 0.0225" quat="1.00000 0 0 0.00000" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart2" type="box" size="0.0025 0.0131 0.0225" pos="0.0368 0.0212 0.0225" quat="0.96593 0 0 0.25882" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart3" type="box" size="0.0025 0.0131 0.0225" pos="0.0213 0.0368 0.0225" quat="0.86603 0 0 0.50000" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart4" type="box" size="0.0025 0.0131 0.0225" pos="0.0000 0.0425 0.0225" quat="0.70711 0 0 0.70711" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart5" type="box" size="0.0025 0.0131 0.0225" pos="-0.0212 0.0368 0.0225" quat="0.50000 0 0 0.86603" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart6" type="box" size="0.0025 0.0131 0.0225" pos="-0.0368 0.0212 0.0225" quat="0.25882 0 0 0.96593" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart7" type="box" size="0.0025 0.0131 0.0225" pos="-0.0425 0.0000 0.0225" quat="0.00000 0 0 1.00000" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart8" type="box" size="0.0025 0.0131 0.0225" pos="-0.0368 -0.0212 0.0225" quat="-0.25882 0 0 0.96593" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart9" type="box" size="0.0025 0.0131 0.0225" pos="-0.0213 -0.0368 0.0225" quat="-0.50000 0 0 0.86603" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart10" type="box" size="0.0025 0.0131 0.0225" pos="-0.0000 -0.0425 0.0225" quat="-0.70711 0 0 0.70711" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart11" type="box" size="0.0025 0.0131 0.0225" pos="0.0213 -0.0368 0.0225" quat="-0.86603 0 0 0.50000" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart12" type="box" size="0.0025 0.0131 0.0225" pos="0.0368 -0.0213 0.0225" quat="-0.96593 0 0 0.25882" mass="0.011" rgba="0.8 0.9 0.8 1"/>
      <geom name="bowl/containingPart13" type="cylinder" size="0.0450 0.003" pos="0 0 0.0030" mass="0.022" rgba="0.8 0.9 0.8 1"/>

    </body>
  </worldbody>
</mujoco>
