<?xml version="1.0"?>
<!-- A 7-DOF biped on a vertical guide (slider root + two hip-knee-ankle legs) with heel and
     toe contacts on the seed-003 ground. Joint springs hold a slightly flexed posture; the
     robot is dropped from 5 cm. Used by the examples, the URDF tests and the engine benchmark. -->
<robot name="biped7" xmlns:sprung="https://sprung.dev/urdf">
  <link name="trunk">
    <inertial><origin xyz="0 0 0.1"/><mass value="4.0"/><inertia ixx="0.03" iyy="0.025" izz="0.015"/></inertial>
  </link>
  <link name="thigh_l">
    <inertial><origin xyz="0 0 -0.11"/><mass value="0.9"/><inertia ixx="0.004" iyy="0.004" izz="0.0005"/></inertial>
  </link>
  <link name="shank_l">
    <inertial><origin xyz="0 0 -0.11"/><mass value="0.6"/><inertia ixx="0.0025" iyy="0.0025" izz="0.0003"/></inertial>
  </link>
  <link name="foot_l">
    <inertial><origin xyz="0.03 0 -0.03"/><mass value="0.3"/><inertia ixx="0.0002" iyy="0.0004" izz="0.0004"/></inertial>
  </link>
  <joint name="hip_l" type="revolute">
    <parent link="trunk"/><child link="thigh_l"/><origin xyz="0 0.08 -0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="10"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/><child link="shank_l"/><origin xyz="0 0 -0.25"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="0.0" effort="20" velocity="10"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shank_l"/><child link="foot_l"/><origin xyz="0 0 -0.25"/><axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="20" velocity="10"/>
  </joint>
  <sprung:contact name="heel_l" link="foot_l" xyz="-0.04 0 -0.05" preset="biobiped"/>
  <sprung:contact name="toe_l" link="foot_l" xyz="0.12 0 -0.05" preset="biobiped"/>
  <link name="thigh_r">
    <inertial><origin xyz="0 0 -0.11"/><mass value="0.9"/><inertia ixx="0.004" iyy="0.004" izz="0.0005"/></inertial>
  </link>
  <link name="shank_r">
    <inertial><origin xyz="0 0 -0.11"/><mass value="0.6"/><inertia ixx="0.0025" iyy="0.0025" izz="0.0003"/></inertial>
  </link>
  <link name="foot_r">
    <inertial><origin xyz="0.03 0 -0.03"/><mass value="0.3"/><inertia ixx="0.0002" iyy="0.0004" izz="0.0004"/></inertial>
  </link>
  <joint name="hip_r" type="revolute">
    <parent link="trunk"/><child link="thigh_r"/><origin xyz="0 -0.08 -0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="10"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/><child link="shank_r"/><origin xyz="0 0 -0.25"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="0.0" effort="20" velocity="10"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shank_r"/><child link="foot_r"/><origin xyz="0 0 -0.25"/><axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="20" velocity="10"/>
  </joint>
  <sprung:contact name="heel_r" link="foot_r" xyz="-0.04 0 -0.05" preset="biobiped"/>
  <sprung:contact name="toe_r" link="foot_r" xyz="0.12 0 -0.05" preset="biobiped"/>
  <sprung:root type="slider" axis="0 0 1" xyz="0 0 0.6" q0="0.05"/>
  <sprung:joint name="hip_l" stiffness="60" rest="0.17" damping="0.5" q0="0.17"/>
  <sprung:joint name="hip_r" stiffness="60" rest="0.17" damping="0.5" q0="0.17"/>
  <sprung:joint name="knee_l" stiffness="60" rest="-0.44" damping="0.5" q0="-0.44"/>
  <sprung:joint name="knee_r" stiffness="60" rest="-0.44" damping="0.5" q0="-0.44"/>
  <sprung:joint name="ankle_l" stiffness="40" rest="0.27" damping="0.3" q0="0.27"/>
  <sprung:joint name="ankle_r" stiffness="40" rest="0.27" damping="0.3" q0="0.27"/>
  <sprung:options dt="1e-4"/>
</robot>
