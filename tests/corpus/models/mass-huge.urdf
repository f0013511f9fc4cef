<?xml version="1.0"?>
<!--
  The report's three-mass PRSLS (docs/theory.md §3) as a multibody model.
  URDF frames, z up, SI units. Masses come from the scenario (payload.weight,
  retractor.piston_weight) and the parachute's from its apparent mass: these links carry no
  <inertial>. A model may state them, but then they must equal the scenario's.

  Coordinates (the joints' axes give the report's signs):
    payload_slide    yp  payload height change, up
    piston_slide     y   piston travel relative to the cylinder, up (retraction)
    parachute_slide  yc  confluence point travel, down
  Pulleys: N·y − yp − yc = 0 (line shortening N·y = yc + yp, inextensible cables).
-->
<robot name="prsls" xmlns:prsls="urn:prsls:urdf-extensions">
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

  <link name="ballast">
    <inertial>
      <mass value="1e300"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="ballast_slide" type="prismatic">
    <parent link="world"/>
    <child link="ballast"/>
    <axis xyz="0 0 1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>
  <prsls:coupling name="pulleys">
    <prsls:term joint="piston_slide" coefficient="mechanical_advantage"/>
    <prsls:term joint="payload_slide" coefficient="-1"/>
    <prsls:term joint="parachute_slide" coefficient="-1"/>
  </prsls:coupling>

  <prsls:force type="gas_pressure" joint="piston_slide"/>
  <!-- Seal and sheave friction, when the scenario gives any (the report assumes none). -->
  <prsls:force type="retractor_friction" joint="piston_slide"/>
  <prsls:force type="parachute_drag" link="parachute"/>
  <prsls:apparent_mass link="parachute" model="hemisphere"/>
</robot>
