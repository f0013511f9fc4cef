<?xml version="1.0"?>
<!--
  The retractor with a separate canopy and an elastic riser: the three-mass model of
  prsls.urdf with the parachute split into three bodies. From the bottom up: the retractor's
  line ends at the riser's foot (the pulleys' third body, so the line tension is the force on
  it); the riser runs up to the confluence point; the suspension lines run on up to the canopy,
  which carries the drag and the air. URDF frames, z up, SI.

  Masses: payload and piston from the scenario (payload.weight, retractor.piston_weight); the
  canopy's own mass from parachute.canopy_weight, its apparent mass from
  parachute.apparent_mass; each line's mass (risers.weight, suspension_lines.weight) lumped
  half a segment at each end and a segment at each node between segments (its segments). The
  riser's foot and the confluence point weigh what the lines put there.

  Coordinates (the joints' axes give the report's signs):
    payload_slide     yp  payload height change, up
    piston_slide      y   piston travel relative to the cylinder, up (retraction)
    riser_foot_slide      the retractor line's end, travel down
    confluence_slide  yc  confluence point travel, down
    canopy_slide          canopy travel, down
  Pulleys: N·y − yp − (riser foot's travel) = 0. Riser and lines: tension-only
  spring-dampers, stretched at valve opening by the weight they carry. The origins below draw
  the riser 3 ft and the lines 14 ft long; their lengths and stiffnesses are the scenario's.
-->
<robot name="prsls-canopy-riser" xmlns:prsls="urn:prsls:urdf-extensions">
  <link name="world"/>

  <!-- Payload, cylinder, tank and lower pulleys. -->
  <link name="payload"/>
  <joint name="payload_slide" type="prismatic">
    <parent link="world"/>
    <child link="payload"/>
    <axis xyz="0 0 1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <!-- Piston, cross member and top pulleys: slides on the cylinder. -->
  <link name="piston"/>
  <joint name="piston_slide" type="prismatic">
    <parent link="payload"/>
    <child link="piston"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="10" effort="0" velocity="0"/>
  </joint>

  <!-- The riser's foot: where the retractor's line, over the top pulleys, meets the riser. -->
  <link name="riser_foot"/>
  <joint name="riser_foot_slide" type="prismatic">
    <parent link="world"/>
    <child link="riser_foot"/>
    <origin xyz="0 0 8" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <!-- The confluence point: where the suspension lines meet the riser. -->
  <link name="confluence"/>
  <joint name="confluence_slide" type="prismatic">
    <parent link="world"/>
    <child link="confluence"/>
    <origin xyz="0 0 8.9144" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <!-- The canopy: its fabric and the air it carries along; the drag acts here. -->
  <link name="canopy"/>
  <joint name="canopy_slide" type="prismatic">
    <parent link="world"/>
    <child link="canopy"/>
    <origin xyz="0 0 13.1816" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <prsls:coupling name="pulleys">
    <prsls:term joint="piston_slide" coefficient="mechanical_advantage"/>
    <prsls:term joint="payload_slide" coefficient="-1"/>
    <prsls:term joint="riser_foot_slide" coefficient="-1"/>
  </prsls:coupling>

  <prsls:force type="gas_pressure" joint="piston_slide"/>
  <!-- Seal and sheave friction, when the scenario gives any (the report assumes none). -->
  <prsls:force type="retractor_friction" joint="piston_slide"/>
  <prsls:force type="parachute_drag" link="canopy"/>
  <prsls:force type="tension_line" section="risers" link="riser_foot" to="confluence"/>
  <prsls:force type="tension_line" section="suspension_lines" link="confluence" to="canopy"/>
  <prsls:apparent_mass link="canopy"/>
</robot>
