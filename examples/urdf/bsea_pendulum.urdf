<?xml version="1.0"?>
<!-- A thigh-like pendulum (2 kg at 0.3 m below the hip, hanging) on a BioBiped1-style hip b-SEA:
     a 60 W DC motor (rotor 3.35e-6 kg m^2) with a 66:1 gearbox (0.7e-7 kg m^2, 12 N m peak) behind
     an 87 N m/rad torsion spring; PD kp = 0.5 N m/rad, kd = 2e-3 N m s/rad at the motor shaft (the
     bsea plugin names no motor: every motor value is given here). The actuator holds
     the hip at 10 degrees with gravity compensation: hold = m g L sin(10 deg) = 1.0221 N m, so the
     pendulum starts, and stays, at rest. -->
<robot name="bsea_pendulum" xmlns:sprung="https://sprung.dev/urdf">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3"/></inertial>
  </link>
  <link name="thigh">
    <inertial><origin xyz="0 0 -0.3"/><mass value="2"/><inertia ixx="0.015" iyy="0.015" izz="0.002"/></inertial>
  </link>
  <joint name="hip" type="continuous">
    <parent link="base"/><child link="thigh"/><axis xyz="0 1 0"/>
    <sprung:joint q0="10deg"/>
  </joint>
  <sprung:actuator plugin="bsea" joint="hip" k="87" target="10deg" hold="1.0221"
                   N="66" J_rotor="3.35e-6" J_gear="0.7e-7" kp="0.5" kd="2e-3" tau_limit="12"/>
</robot>
