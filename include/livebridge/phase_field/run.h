#pragma once

#include <livebridge/observables.h>
#include <livebridge/phase_field/cahn_hilliard.h>
#include <livebridge/scene_parameters.h>

#include <ostream>
#include <string>
#include <vector>

namespace livebridge
{
  namespace phase_field
  {
    /** The Cahn-Hilliard settings a scene implies (tissue: A = 6 sigma/eps,
     *  kappa = 3 sigma eps, wells 0/1, wetting on the plates). */
    CahnHilliardSettings
    make_settings(const SceneParameters &parameters);

    /** What a phase-field run produced, for the driver and the tests. */
    struct Outcome
    {
      RunResult                     result;
      std::vector<ObservableRecord> records;
      ShapeMeasures                 final_shape;
      double                        initial_volume = 0, final_volume = 0;
      /** Largest F^{n+1} - F^n over steps without remeshing, relative to |F^0|
       *  (negative: decreased at every step). */
      double             max_energy_increase = -1e300;
      double             initial_energy = 0, final_energy = 0;
      unsigned long long newton_iterations = 0, linear_iterations = 0;
      /** Newton updates accepted by the simplified Newton test. */
      unsigned long long simplified_updates = 0;
      unsigned int       rejected_steps = 0, remeshes = 0;
      double             final_time = 0, wall_seconds = 0;
      unsigned int       n_dofs = 0, n_cells = 0, max_level = 0;
      double             min_cell_size = 0;
    };

    /**
     * Run the phase-field level of a scene: mesh, initial state, adaptive
     * steps of the scene's time scheme to Time/End time (or to steady state),
     * output every Output/Interval into @p output_directory (solution.pvd,
     * .vtu/ .pvtu, timeseries.csv, summary.json, solver_statistics.json).
     * Progress goes to @p log on rank 0. A checkpoint (the mesh, every
     * state with its history, the modules' state and the outputs so far)
     * goes into output_directory/checkpoint every Output/Checkpoint
     * interval and on SIGINT/SIGTERM; with @p resume the run continues from
     * the newest one.
     */
    Outcome
    simulate(const SceneParameters &parameters,
             const std::string     &output_directory,
             std::ostream          &log,
             bool                   resume = false);
  } // namespace phase_field

  /** The phase-field level (scene driver entry point); @p resume: from the
   *  newest checkpoint in @p output_directory. */
  RunResult
  run_phase_field(const SceneParameters &parameters,
                  const std::string     &output_directory,
                  bool                   resume = false);
} // namespace livebridge
