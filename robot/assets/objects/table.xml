<!-- The robot's work table (also the ontology's "table" object: its top is the
     supportingPart). Static: no joint. Origin on the floor under the near edge, where the
     Jaco's base is bolted; the top surface is at z = 0.72 and spans x in [-0.1, 0.8]. -->
<mujoco model="table">
  <custom>
    <text name="parts" data="supportingPart"/>
    <text name="placement" data="fixed"/>
  </custom>
  <worldbody>
    <body name="table">
      <geom name="table/supportingPart" type="box" size="0.45 0.45 0.02" pos="0.35 0 0.70" rgba="0.75 0.65 0.5 1"/>
      <geom name="table/leg1" type="box" size="0.025 0.025 0.34" pos="-0.05 0.4 0.34" rgba="0.4 0.35 0.3 1"/>
      <geom name="table/leg2" type="box" size="0.025 0.025 0.34" pos="-0.05 -0.4 0.34" rgba="0.4 0.35 0.3 1"/>
      <geom name="table/leg3" type="box" size="0.025 0.025 0.34" pos="0.75 0.4 0.34" rgba="0.4 0.35 0.3 1"/>
      <geom name="table/leg4" type="box" size="0.025 0.025 0.34" pos="0.75 -0.4 0.34" rgba="0.4 0.35 0.3 1"/>
    </body>
  </worldbody>
</mujoco>
