<?xml version="1.0"?>
<!-- A block with two box feet and a capsule shin guard, from the links' <collision> shapes
     (geometry="collision"), dropped onto terrain declared in the URDF: a 3 cm step under one
     foot beside a 5 degree ramp (a height field from a CSV) -->
<robot name="box_feet" xmlns:sprung="https://sprung.dev/urdf">
  <link name="body">
    <inertial><mass value="4"/><inertia ixx="0.02" iyy="0.02" izz="0.02"/></inertial>
    <collision><origin xyz="0 0.1 -0.1"/><geometry><box size="0.16 0.08 0.04"/></geometry></collision>
    <collision><origin xyz="0 -0.1 -0.1"/><geometry><box size="0.16 0.08 0.04"/></geometry></collision>
    <collision><origin xyz="0.1 0 0" rpy="1.5708 0 0"/><geometry><capsule radius="0.02" length="0.15"/></geometry></collision>
  </link>
  <sprung:root type="floating" xyz="0 0 0.25"/>
  <sprung:options dt="1e-4"/>
  <sprung:contact link="body" geometry="collision" k="2e4" c="200" friction="coulomb" mu_k="0.8"/>
  <sprung:ground type="box" name="step" size="0.3 0.12 3cm" xyz="0 0.1 0.015"/>
  <sprung:ground type="heightfield" name="ramp" file="../terrain/ramp5deg.csv" dx="0.1" dy="0.1" xyz="1 0 0"/>
</robot>
