# The calibration study against the paper (docs/calibration.md): which
# biology, within the paper's stated ranges and the model's own choices,
# reproduces the paper's observations together?
#   snakemake -s workflows/calibration/Snakefile --profile workflows/profiles/local
prm: prm/bridge.prm            # the scene the points start from
livebridge: build/livebridge
out: results/calibration
# The parameter sets: every combination (the paper's ranges: t_d 16-30 h;
# v_s 14 um/h early, 20 um/h after the early phase of 10-30 h; the model's
# own choices: the film thickness h, the proliferation depth lambda and the
# contact angle theta, which the cylinder model (ode) does not see).
sets:
  doubling_time_h: [16, 18, 22, 26, 30]
  early_phase_h: [10, 30]
  film_thickness_um: [7, 14]
  proliferation_depth_um: [28, 42]
  contact_angle_deg: [60, 75, 90]
# the observation points (R0 um, C): rupture within 48 h, survival beyond
# 96 h, and the large bridge whose R2 and steadiness are observed
rupture_points: [[60, 0.3], [80, 0.3], [100, 0.3], [60, 0.4], [80, 0.4], [100, 0.4]]
survival_points: [[160, 0.3], [200, 0.3], [160, 0.4], [200, 0.4]]
large_bridge: [180, 0.3]
end_time_h: 96
# the phase-field confirmation of the best set (eps = 8 um, the coarse row;
# confirm_end_time_h: a shorter run, default end_time_h)
confirm_sets:
  - "Phase field/Interface width=8"
  - "Mesh/Cells per interface=4"
  - "Output/Interval=2"
  - "Output/Checkpoint interval=10"
