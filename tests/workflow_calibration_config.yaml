# A small calibration (ctest workflow_calibration): two parameter sets, one
# rupture point, one survival point, 2 h phase-field confirmation runs.
sets:
  doubling_time_h: [18, 30]
  early_phase_h: [10]
  film_thickness_um: [14]
  proliferation_depth_um: [42]
  contact_angle_deg: [90]
rupture_points: [[60, 0.4]]
survival_points: [[200, 0.3]]
confirm_end_time_h: 2
