# The (R0, C) stability diagram: one livebridge run per grid point and level.
# Override on the command line, e.g.
#   snakemake -s workflows/stability/Snakefile -j 2 --config levels=[ode,quasistatic]
prm: prm/bridge.prm            # the scene; relative to the repository
livebridge: build/livebridge   # relative to the repository
R0_um: [50, 75, 100, 125, 150, 175, 200]
C: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
levels: [ode, quasistatic]     # add phasefield for the PDE level (hours)
# a level's own grid instead of R0_um x C (either key may be left out)
grid:
  phasefield:
    R0_um: [50, 75, 100, 125, 150, 175, 200]
    C: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
end_time_h: 96                 # the paper's window
contact_angle_deg: 90          # the cylinder model's angle, so ode is comparable
ranks: 1                       # MPI ranks per run (phasefield)
# extra --set overrides per level (the phase-field default here is the
# coarse eps = 8 um row of docs/speed_accuracy.md)
sets:
  ode: []
  quasistatic: []
  phasefield:
    - "Phase field/Interface width=8"
    - "Mesh/Cells per interface=4"
    - "Output/Interval=2"
    - "Output/Checkpoint interval=10"
    - "Model/Stop at rupture=true"   # the diagram needs t_rupture, not the pieces
out: results/stability           # where runs, tables and figures go
