<?xml version="1.0"?>
<!--
  A cluster of two canopies on the report's three-mass retractor: canopy_a is the pulleys'
  third body (the confluence point), canopy_b is tied to it rigidly (a coupling of its own),
  so the two descend together and each carries its own drag, its own air and its own share of
  the line. The scenario describes each canopy under parachutes:, keyed by these links.
  URDF frames, z up, SI units.
-->
<robot name="prsls-cluster" xmlns:prsls="urn:prsls:urdf-extensions">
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

  <!-- The first canopy, lumped at the confluence point: its mass is the air it carries along
       and its own weight. -->
  <link name="canopy_a"/>
  <joint name="canopy_a_slide" type="prismatic">
    <parent link="world"/>
    <child link="canopy_a"/>
    <origin xyz="0 0 8" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <prsls:coupling name="pulleys">
    <prsls:term joint="piston_slide" coefficient="mechanical_advantage"/>
    <prsls:term joint="payload_slide" coefficient="-1"/>
    <prsls:term joint="canopy_a_slide" coefficient="-1"/>
  </prsls:coupling>

  <!-- The second canopy, beside the first and tied to it. -->
  <link name="canopy_b"/>
  <joint name="canopy_b_slide" type="prismatic">
    <parent link="world"/>
    <child link="canopy_b"/>
    <origin xyz="0 0 8" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>
  <prsls:coupling name="tie">
    <prsls:term joint="canopy_b_slide" coefficient="1"/>
    <prsls:term joint="canopy_a_slide" coefficient="-1"/>
  </prsls:coupling>

  <prsls:force type="gas_pressure" joint="piston_slide"/>
  <!-- Seal and sheave friction, when the scenario gives any (the report assumes none). -->
  <prsls:force type="retractor_friction" joint="piston_slide"/>
  <prsls:force type="parachute_drag" link="canopy_a"/>
  <prsls:apparent_mass link="canopy_a"/>
  <prsls:force type="parachute_drag" link="canopy_b"/>
  <prsls:apparent_mass link="canopy_b"/>
</robot>
