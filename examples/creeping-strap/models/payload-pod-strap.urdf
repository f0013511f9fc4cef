<?xml version="1.0"?>
<!--
  The three-mass model of prsls.urdf with an instrument pod hung 1 m below the payload on a
  nylon strap that creeps (a `creeping_strap` force element, which libcreeping_strap.so
  provides, loaded with the option "plugin" of prsls). The pod rides its own slider from the
  world, so the strap is its only link to the rest. URDF frames, z up, SI units.
-->
<robot name="prsls-payload-pod-strap" xmlns:prsls="urn:prsls:urdf-extensions">
  <link name="world"/>

  <!-- Payload, cylinder, tank and lower pulleys. -->
  <link name="payload"/>
  <joint name="payload_slide" type="prismatic">
    <parent link="world"/>
    <child link="payload"/>
    <axis xyz="0 0 1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <!-- Piston, cross member and top pulleys: slides on the cylinder. The limit bounds the
       travel the cylinder allows; the scenario's stroke must lie within it. -->
  <link name="piston"/>
  <joint name="piston_slide" type="prismatic">
    <parent link="payload"/>
    <child link="piston"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="10" effort="0" velocity="0"/>
  </joint>

  <!-- The parachute lumped at the confluence point: its mass is the air it carries along. -->
  <link name="parachute"/>
  <joint name="parachute_slide" type="prismatic">
    <parent link="world"/>
    <child link="parachute"/>
    <origin xyz="0 0 8" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <!-- The instrument pod: 2 kg on a slider from the world, 1 m below the payload. -->
  <link name="pod">
    <inertial>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="pod_slide" type="prismatic">
    <parent link="world"/>
    <child link="pod"/>
    <origin xyz="0 0 -1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <prsls:coupling name="pulleys">
    <prsls:term joint="piston_slide" coefficient="mechanical_advantage"/>
    <prsls:term joint="payload_slide" coefficient="-1"/>
    <prsls:term joint="parachute_slide" coefficient="-1"/>
  </prsls:coupling>

  <prsls:force type="gas_pressure" joint="piston_slide"/>
  <prsls:force type="parachute_drag" link="parachute"/>
  <prsls:apparent_mass link="parachute" model="hemisphere"/>
  <!-- The strap: 2000 N/m in series with a 4000 N s/m dashpot, a creep time of c/k = 2 s. -->
  <prsls:force type="creeping_strap" link="pod" to="payload" stiffness="2000" creep_damping="4000"/>
</robot>
