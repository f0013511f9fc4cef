<?xml version="1.0"?>
<!--
  The retractor in the vertical plane of the wind (x downwind, z up; URDF frames, SI units):
  the payload and the canopy each slide along x and z, the piston in its cylinder on the
  payload (which does not rotate: the cylinder stays vertical), and the retractor's line runs
  from the payload to the canopy, shortened by N × the piston's travel:
    |r_parachute − r_payload| = ℓ0 − N·y.
  With no wind and no swing it is prsls.urdf exactly: x never moves and the line's length is
  N·y = yc + yp. Masses come from the scenario; the carriages carry no mass of their own.

  Coordinates:
    payload_drift    payload's horizontal travel, downwind
    payload_slide    yp  payload height change, up
    piston_slide     y   piston travel relative to the cylinder, up (retraction)
    canopy_drift     canopy's horizontal travel, downwind
    parachute_slide  yc  canopy travel, down
  ℓ0 is the canopy's distance from the payload at valve opening: this model's 8 m, or the
  scenario's parachute.distance_from_payload (and payload.initial_swing_angle tilts it).
-->
<robot name="prsls-planar" xmlns:prsls="urn:prsls:urdf-extensions">
  <link name="world"/>

  <link name="payload_carriage"/>
  <joint name="payload_drift" type="prismatic">
    <parent link="world"/>
    <child link="payload_carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100000" upper="100000" effort="0" velocity="0"/>
  </joint>

  <!-- Payload, cylinder, tank and lower pulleys. -->
  <link name="payload"/>
  <joint name="payload_slide" type="prismatic">
    <parent link="payload_carriage"/>
    <child link="payload"/>
    <axis xyz="0 0 1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <link name="piston"/>
  <joint name="piston_slide" type="prismatic">
    <parent link="payload"/>
    <child link="piston"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="10" effort="0" velocity="0"/>
  </joint>

  <link name="canopy_carriage"/>
  <joint name="canopy_drift" type="prismatic">
    <parent link="world"/>
    <child link="canopy_carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100000" upper="100000" effort="0" velocity="0"/>
  </joint>

  <!-- The parachute lumped at a point with its air: drag on its velocity relative to the wind. -->
  <link name="parachute"/>
  <joint name="parachute_slide" type="prismatic">
    <parent link="canopy_carriage"/>
    <child link="parachute"/>
    <origin xyz="0 0 8" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-10000" upper="10000" effort="0" velocity="0"/>
  </joint>

  <prsls:coupling name="line" kind="line" from="payload" to="parachute">
    <prsls:term joint="piston_slide" coefficient="mechanical_advantage"/>
  </prsls:coupling>

  <prsls:force type="gas_pressure" joint="piston_slide"/>
  <prsls:force type="retractor_friction" joint="piston_slide"/>
  <prsls:force type="parachute_drag" link="parachute"/>
  <prsls:force type="payload_air_drag" link="payload"/>
  <prsls:apparent_mass link="parachute" model="hemisphere"/>
</robot>
