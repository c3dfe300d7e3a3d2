<?xml version="1.0"?>
<!-- Double pendulum of Newman's Computational Physics, exercise 8.15: two 1 kg bobs on
     massless 0.4 m arms (here: bobs with a tiny inertia), released with both arms horizontal.
     Total energy is 0 J with the potential zero at the pivot height. -->
<robot name="double_pendulum" xmlns:sprung="https://sprung.dev/urdf">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3"/></inertial>
  </link>
  <link name="arm1">
    <inertial><origin xyz="0.4 0 0"/><mass value="1"/><inertia ixx="1e-9" iyy="1e-9" izz="1e-9"/></inertial>
  </link>
  <link name="arm2">
    <inertial><origin xyz="0.4 0 0"/><mass value="1"/><inertia ixx="1e-9" iyy="1e-9" izz="1e-9"/></inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/><child link="arm1"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="arm1"/><child link="arm2"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <sprung:options dt="1e-4" integrator="rk4"/>
</robot>
