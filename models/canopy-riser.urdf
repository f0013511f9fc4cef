<?xml version="1.0"?>
<!--
  The retractor with a separate canopy: the three-mass model of prsls.urdf with the parachute
  split into the confluence hardware, where the retractor's line ends, and the canopy, which
  carries the drag and the air, joined by elastic suspension lines. URDF frames, z up, SI.

  Masses: payload and piston from the scenario (payload.weight, retractor.piston_weight); the
  canopy's own mass from parachute.canopy_weight, its apparent mass from
  parachute.apparent_mass; the lines' mass (suspension_lines.weight) lumped half a segment at
  each end and a segment at each node between segments (suspension_lines.segments). The
  confluence point is the lines' lower end and weighs what they put there.

  Coordinates (the joints' axes give the report's signs):
    payload_slide     yp  payload height change, up
    piston_slide      y   piston travel relative to the cylinder, up (retraction)
    confluence_slide  yc  confluence point travel, down
    canopy_slide          canopy travel, down
  Pulleys: N·y − yp − yc = 0. Lines: tension-only spring-dampers from the confluence point up
  to the canopy, stretched at valve opening by the weight they carry. The origins below draw
  the lines 14 ft long; their length and stiffness are the scenario's.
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

  <!-- The confluence point: where the suspension lines meet the retractor's line. -->
  <link name="confluence"/>
  <joint name="confluence_slide" type="prismatic">
    <parent link="world"/>
    <child link="confluence"/>
    <origin xyz="0 0 8" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <!-- The canopy: its fabric and the air it carries along; the drag acts here. -->
  <link name="canopy"/>
  <joint name="canopy_slide" type="prismatic">
    <parent link="world"/>
    <child link="canopy"/>
    <origin xyz="0 0 12.2672" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <prsls:coupling name="pulleys">
    <prsls:term joint="piston_slide" coefficient="mechanical_advantage"/>
    <prsls:term joint="payload_slide" coefficient="-1"/>
    <prsls:term joint="confluence_slide" coefficient="-1"/>
  </prsls:coupling>

  <prsls:force type="gas_pressure" joint="piston_slide"/>
  <prsls:force type="parachute_drag" link="canopy"/>
  <prsls:force type="tension_line" link="confluence" to="canopy"/>
  <prsls:apparent_mass link="canopy"/>
</robot>
