#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>
#include <deal.II/base/timer.h>

#include <livebridge/cylinder_model.h>
#include <livebridge/input_error.h>
#include <livebridge/level_check.h>
#include <livebridge/phase_field/run.h>
#include <livebridge/run_control.h>
#include <livebridge/run_record.h>
#include <livebridge/scene_driver.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace livebridge
{
  double
  initial_tissue_volume(const SceneParameters &parameters)
  {
    const auto &ic = parameters.phase_field;
    if (ic.shape == "cylinder" && ic.cylinder_radius > 0)
      {
        const double R = ic.cylinder_radius, a = ic.perturbation;
        return dealii::numbers::PI * R * R * parameters.geometry.plate_gap() *
               (1.0 + 0.5 * a * a);
      }
    return parameters.geometry.initial_volume();
  }

  RunResult
  run_cylinder_model(const SceneParameters &parameters,
                     const std::string     &output_directory)
  {
    dealii::Timer       timer;
    const double        b     = parameters.geometry.plate_gap();
    const double        V0    = initial_tissue_volume(parameters);
    const bool          films = parameters.film.active;
    const CylinderModel model(parameters.biology,
                              b,
                              V0,
                              parameters.geometry.plate_separation_speed,
                              films);
    TimeSeriesWriter    series(output_directory + "/timeseries.csv");

    RunResult    result;
    const double t_rupture =
      model.rupture_time(parameters.model.rupture_radius);
    result.ruptured = t_rupture >= 0.0 && t_rupture <= parameters.time.end_time;
    const double t_end = result.ruptured ? t_rupture : parameters.time.end_time;
    if (result.ruptured)
      {
        result.t_rupture = t_rupture;
        if (parameters.geometry.plate_separation_speed > 0)
          result.tearing_gap_ratio = model.plate_gap(t_rupture) / b;
      }

    const double dt    = parameters.output.interval;
    const auto n_steps = static_cast<long long>(std::floor(t_end / dt + 1e-9));
    double     t_previous = 0.0;
    const auto record     = [&](const double t) {
      ObservableRecord r;
      r.t_h              = t;
      r.R1_um            = model.radius(t);
      r.R_neck_um        = r.R1_um;
      r.r_contact_top_um = r.r_contact_bottom_um = r.R1_um;
      if (films)
        {
          r.R_film_top_um = r.R_film_bottom_um =
            model.initial_radius() + parameters.biology.spreading_distance(t);
          r.V_film_um3 = model.film_volume(t);
        }
      r.V_bridge_um3       = model.volume(t);
      r.V_tissue_um3       = r.V_bridge_um3;
      r.dt_h               = t - t_previous;
      r.wall_s             = timer.wall_time();
      t_previous           = t;
      const double balance = std::abs(*r.V_bridge_um3 + model.film_volume(t) -
                                      V0 - model.grown_volume(t)) /
                             V0;
      result.max_mass_balance_error =
        std::max(result.max_mass_balance_error, balance);
      series.append(r);
      ++result.steps;
    };
    for (long long i = 0; i <= n_steps; ++i)
      {
        record(i * dt);
        if ((result.interrupt_signal = interrupt_signal()))
          break;
      }
    if (!result.interrupt_signal && t_end > n_steps * dt * (1 + 1e-12) + 1e-12)
      record(t_end);
    if (result.interrupt_signal)
      {
        result.failure_reason =
          "interrupted by " + signal_name(result.interrupt_signal) +
          " at t = " + format_number(series.records().back().t_h) + " h";
        result.ruptured =
          result.ruptured && result.t_rupture <= series.records().back().t_h;
      }
    --result.steps; // the initial state is not a step

    write_summary(parameters,
                  series.records(),
                  result,
                  timer.wall_time(),
                  output_directory);
    return result;
  }

  void
  write_summary(const SceneParameters               &parameters,
                const std::vector<ObservableRecord> &records,
                const RunResult                     &result,
                const double                         wall_seconds,
                const std::string                   &output_directory)
  {
    const auto &g = parameters.geometry;
    JsonSummary s;
    s.add("level", parameters.model.level);
    s.add("dimension",
          parameters.model.level == "phasefield" ? (long long)g.dimension
                                                 : 0LL);
    // 3D ignores Geometry/Coordinates: its mesh is Cartesian
    s.add("coordinates",
          parameters.model.level != "phasefield" ? "reduced"
          : g.dimension == 3                     ? "cartesian"
                                                 : g.coordinates);
    s.add("R0_um", g.aggregate_radius);
    s.add("C", g.effective_compression_ratio());
    s.add("b_um", g.plate_gap());
    s.add("ruptured", result.ruptured);
    s.add("t_rupture_h",
          result.ruptured ? std::optional<double>(result.t_rupture)
                          : std::optional<double>());
    s.add("R1_star_um", radius_before_rupture(records, result));
    s.add("k_um_per_h", thinning_velocity(records, result));
    s.add("max_mass_balance_error", result.max_mass_balance_error);
    s.add("max_bridge_volume_defect", result.max_bridge_volume_defect);
    if (parameters.geometry.plate_separation_speed > 0)
      s.add("gap_at_tearing_over_b",
            std::isfinite(result.tearing_gap_ratio)
              ? std::optional<double>(result.tearing_gap_ratio)
              : std::optional<double>());
    s.add("steps", result.steps);
    s.add("wall_s", wall_seconds);
    s.add("status",
          result.interrupt_signal         ? "interrupted"
          : result.failure_reason.empty() ? "completed"
                                          : "failed");
    if (result.failure_reason.empty())
      s.add_null("failure_reason");
    else
      s.add("failure_reason", result.failure_reason);
    s.write(output_directory + "/summary.json");
  }

  RunResult
  run_scene(const SceneParameters          &parameters,
            const std::string              &output_directory,
            const std::vector<std::string> &command_line,
            std::ostream                   &log,
            const bool                      resume)
  {
    dealii::Timer timer;
    RunResult     result;
    const auto   &level = parameters.model.level; // the prm pattern checks it
    check_level(parameters);
    // Only now, with the input known to be good, touch the file system.
    std::filesystem::create_directories(output_directory);
    if (resume && dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
      {
        // the resumed run writes its own (a failure before it says so)
        std::error_code error;
        std::filesystem::remove(output_directory + "/summary.json", error);
        std::filesystem::remove(output_directory + "/solver_statistics.json",
                                error);
      }
    write_run_record(parameters, output_directory, command_line);
    try
      {
        if (level == "ode")
          result = run_cylinder_model(parameters, output_directory);
        else if (level == "phasefield")
          result = run_phase_field(parameters, output_directory, resume);
        else
          result = run_quasistatic_model(parameters, output_directory);
      }
    catch (const std::exception &e)
      {
        // a level that failed before its own summary: say why in one
        // (the rows it wrote stay in timeseries.csv)
        if (!std::filesystem::exists(output_directory + "/summary.json"))
          {
            RunResult failed;
            failed.failure_reason = one_line(e.what());
            write_summary(
              parameters, {}, failed, timer.wall_time(), output_directory);
          }
        throw;
      }

    std::ifstream summary(output_directory + "/summary.json");
    log << "LiveBridge " << level << " run of " << parameters.source()
        << " finished in " << timer.wall_time() << " s\n"
        << "output: " << output_directory << "/{timeseries.csv,summary.json}\n"
        << summary.rdbuf();
    return result;
  }
} // namespace livebridge
