# What the drop at Tustin MCAS on 20 April 1994 measured, as the Natick report states it
# (its Figure 3, read by eye; restated in docs/theory.md §11). The figure is not
# tabulated in the report, so every value here is approximate: the uncertainties are the
# resolution of reading a small printed plot, not of the instruments.
name: Tustin MCAS drop test, 20 April 1994 (measured)
points:
  - quantity: peak_line_tension_lbf
    value: 100
    uncertainty: 5
    source: "report, Figure 3: rises almost vertically to about 100 pounds at valve opening"
  - quantity: final_line_tension_lbf
    value: 50
    uncertainty: 5
    source: "report, Figure 3: decreases in a non-linear manner to about 50 pounds at 9.0 s"
  - quantity: terminal_velocity_in_s
    value: 252
    uncertainty: 12
    source: "report, Figure 3: terminal descent velocity of approximately 21 feet per second"
  - quantity: payload_speed_at_end_in_s
    value: 84
    uncertainty: 24
    source: "report, Figure 3: to around one-third of that value at the end"
  - quantity: stroke_time_s
    value: 1.5
    uncertainty: 0.15
    source: "report, Figure 3: retraction from about 7.5 s to about 9.0 s"
