#pragma once

#include <livebridge/observables.h>
#include <livebridge/scene_parameters.h>

#include <string>
#include <vector>

namespace livebridge
{
  /**
   * Run a scene at the level chosen by Model/Level, writing parameters.prm
   * and run_info.json (write_run_record(), with @p command_line as the argv),
   * then timeseries.csv, summary.json and shape files into
   * @p output_directory, which is created if need be.
   * Returns the run's result; prints a short summary on @p log. With
   * @p resume, the phase-field level continues from the newest checkpoint
   * in @p output_directory; a reduced level runs again from t = 0 (it keeps
   * no checkpoints: a run takes about a second, and recomputing gives the
   * same rows bit for bit).
   */
  RunResult
  run_scene(const SceneParameters          &parameters,
            const std::string              &output_directory,
            const std::vector<std::string> &command_line,
            std::ostream                   &log,
            bool                            resume = false);

  /**
   * Tissue volume of the initial condition [µm^3], from which the reduced
   * levels start: V0 = 4/3 pi R0^3, or for Initial condition/Shape =
   * cylinder with a Cylinder radius R > 0 the volume pi R^2 b (1 + a^2/2)
   * of that cylinder (a: Perturbation), as at the phase-field level.
   */
  double
  initial_tissue_volume(const SceneParameters &parameters);

  /** The ODE level (the paper's cylinder model). */
  RunResult
  run_cylinder_model(const SceneParameters &parameters,
                     const std::string     &output_directory);

  /** The quasi-static Young-Laplace level. */
  RunResult
  run_quasistatic_model(const SceneParameters &parameters,
                        const std::string     &output_directory);

  /**
   * Write summary.json (docs/model.md §4.3) from a finished run.
   */
  void
  write_summary(const SceneParameters               &parameters,
                const std::vector<ObservableRecord> &records,
                const RunResult                     &result,
                double                               wall_seconds,
                const std::string                   &output_directory);
} // namespace livebridge
