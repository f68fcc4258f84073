/**
 * The phase-field level: builds the Cahn-Hilliard core from a scene, sets
 * the initial shape, runs the adaptive time loop and writes the outputs.
 */
#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>
#include <deal.II/base/timer.h>

#include <livebridge/input_error.h>
#include <livebridge/level_check.h>
#include <livebridge/living_bridge.h>
#include <livebridge/phase_field/run.h>
#include <livebridge/scene_driver.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>

namespace livebridge
{
  namespace phase_field
  {
    using namespace dealii;

    CahnHilliardSettings
    make_settings(const SceneParameters &parameters)
    {
      const auto          &pf = parameters.phase_field;
      const auto          &g  = parameters.geometry;
      CahnHilliardSettings s;
      s.axisymmetric            = g.axisymmetric();
      s.plate_gap               = g.plate_gap();
      s.domain_radius           = g.domain_radius;
      s.mesh_file               = pf.mesh_file;
      s.coarse_cells_across_gap = pf.coarse_cells_across_gap;
      s.min_level               = pf.min_level;
      s.max_level               = pf.max_level;
      s.refinement_threshold    = pf.refinement_threshold;
      s.mobility                = pf.mobility;
      // combinations of parameters this level cannot honour
      check_level(parameters, "phasefield");
      if (pf.mobility == 0)
        s.mobility =
          parameters.flow.effective_permeability(parameters.mechanics);
      s.degree              = pf.degree;
      s.convex_splitting    = pf.scheme == "convex splitting";
      s.bdf2                = pf.scheme == "bdf2";
      s.linear_solver       = pf.linear_solver;
      s.reuse_factorisation = pf.reuse_factorisation;
      s.newton_tolerance    = pf.newton_tolerance;
      s.max_newton          = pf.max_newton;
      if (pf.free_energy == "tissue")
        {
          const double sigma = parameters.mechanics.surface_tension;
          const double eps   = pf.interface_width;
          s.A                = 6 * sigma / eps;
          s.kappa            = 3 * sigma * eps;
          s.c_alpha          = 0;
          s.c_beta           = 1;
          s.epsilon          = eps;
          s.wetting          = true;
          s.sigma            = sigma;
          s.cos_theta        = std::cos(parameters.mechanics.contact_angle());
          if (std::abs(s.cos_theta) < 1e-14)
            s.cos_theta = 0;
          s.contact_line_mobility = pf.contact_line_mobility;
          if (pf.korteweg_mobility)
            s.tissue_mobility =
              parameters.flow.effective_permeability(parameters.mechanics);
        }
      else
        {
          if (!(pf.c_beta > pf.c_alpha))
            throw_input_error(parameters.source(),
                              "Phase field/c_beta",
                              format_number(pf.c_beta),
                              "must exceed Phase field/c_alpha = " +
                                format_number(pf.c_alpha));
          s.A       = pf.well_height;
          s.kappa   = pf.gradient_coefficient;
          s.c_alpha = pf.c_alpha;
          s.c_beta  = pf.c_beta;
          // the 1-D profile is m + d tanh(x/l), l = sqrt(kappa/(2A))/d
          s.epsilon =
            std::sqrt(s.kappa / (2 * s.A)) / (0.5 * (s.c_beta - s.c_alpha));
          s.wetting               = false;
          s.contact_line_mobility = pf.contact_line_mobility;
        }
      if (!s.mesh_file.empty() && !std::filesystem::exists(s.mesh_file))
        {
          const auto alt =
            std::filesystem::path(parameters.source()).parent_path() /
            s.mesh_file;
          if (std::filesystem::exists(alt))
            s.mesh_file = alt.string();
          else
            throw_input_error(parameters.source(),
                              "Mesh/File",
                              pf.mesh_file,
                              "no such file (relative paths: from the working "
                              "directory or the parameter file's directory)");
        }
      return s;
    }

    namespace
    {
      /** phi from a signed distance d (> 0 outside the tissue). */
      template <int dim>
      class InitialPhi : public Function<dim>
      {
      public:
        InitialPhi(const SceneParameters &p, const CahnHilliardSettings &s)
            : p(p)
            , s(s)
        {
        }

        double
        value(const Point<dim> &x, const unsigned int = 0) const override
        {
          const auto  &ic = p.phase_field;
          const double b  = s.plate_gap;
          const double V0 = p.geometry.initial_volume();
          const double R0 = p.geometry.aggregate_radius;
          const double z  = x[dim - 1];
          const double r  = dim == 3 ? std::hypot(x[0], x[1]) : std::abs(x[0]);
          const double ca = s.c_alpha, cb = s.c_beta;
          const auto   from_distance = [&](const double d) {
            return ca + (cb - ca) * 0.5 * (1 - std::tanh(d / s.epsilon));
          };
          const double pi = numbers::PI;
          if (ic.shape == "compressed sphere")
            {
              // sphere of radius Rs cut by the plates with volume V0
              const double Rs = std::sqrt((V0 / pi + b * b * b / 12) / b);
              return from_distance(std::hypot(r, z) - Rs);
            }
          if (ic.shape == "cylinder")
            {
              const double a  = ic.perturbation;
              const double Rm = ic.cylinder_radius > 0
                                  ? ic.cylinder_radius
                                  : std::sqrt(V0 / (pi * b * (1 + a * a / 2)));
              return from_distance(r - Rm * (1 + a * std::sin(pi * z / b)));
            }
          if (ic.shape == "sessile cap")
            {
              const double al = ic.cap_angle * pi / 180;
              const double c  = std::cos(al);
              const double Rv = ic.cap_radius > 0 ? ic.cap_radius : R0;
              const double Vc = 4.0 / 3.0 * pi * Rv * Rv * Rv;
              const double Rc =
                std::cbrt(3 * Vc / (pi * (2 - 3 * c + c * c * c)));
              const double zc = -b / 2 - Rc * c;
              return from_distance(std::hypot(r, z - zc) - Rc);
            }
          // cosine (PFHub 1), coordinates from the lower left corner
          const double X  = x[0] + (s.axisymmetric ? 0.0 : s.domain_radius);
          const double Y  = (dim == 3 ? x[1] + s.domain_radius : z + b / 2);
          const double c1 = std::cos(0.13 * X) * std::cos(0.087 * Y);
          return ic.cosine_mean +
                 ic.cosine_amplitude *
                   (std::cos(0.105 * X) * std::cos(0.11 * Y) + c1 * c1 +
                    std::cos(0.025 * X - 0.15 * Y) *
                      std::cos(0.07 * X - 0.02 * Y));
        }

      private:
        const SceneParameters      &p;
        const CahnHilliardSettings &s;
      };

      template <int dim>
      Outcome
      simulate_dim(const SceneParameters &parameters,
                   const std::string     &dir,
                   std::ostream          &log)
      {
        Timer                timer;
        const MPI_Comm       comm = MPI_COMM_WORLD;
        const bool           root = Utilities::MPI::this_mpi_process(comm) == 0;
        const auto          &pf   = parameters.phase_field;
        CahnHilliardSettings settings = make_settings(parameters);
        CahnHilliard<dim>    ch(comm, settings);
        ch.make_mesh();
        if (settings.max_level == 0)
          {
            // smallest level with cells_per_interface cells across 2 eps
            const double h    = ch.min_cell_size();
            const double want = 2 * settings.epsilon / pf.cells_per_interface;
            unsigned int l    = settings.min_level;
            for (double hl = h; hl > want * (1 + 1e-12); hl /= 2)
              ++l;
            settings.max_level = std::max(l, settings.min_level);
            ch.set_max_level(settings.max_level);
          }
        ch.set_initial_condition(InitialPhi<dim>(parameters, settings));
        LivingBridge<dim> bridge(parameters, ch, settings.plate_gap);
        const bool        open_system = bridge.active();

        Outcome out;
        out.max_level     = settings.max_level;
        out.min_cell_size = ch.min_cell_size();
        TimeSeriesWriter series(dir + "/timeseries.csv");
        std::vector<std::pair<double, std::string>> pvd;
        const double                                V0 = ch.volume();
        out.initial_volume                             = V0;
        out.initial_energy                             = ch.energy();
        const double scale = settings.c_beta - settings.c_alpha;
        const bool   bridge_shape =
          pf.shape == "compressed sphere" || pf.shape == "cylinder";
        const double t_end = parameters.time.end_time;
        const double every = parameters.output.interval;
        double t = 0, dt = pf.initial_dt, dt_old = pf.initial_dt, last_dt = 0;
        // BDF2: the step before dt_old, for the quadratic error estimate
        const bool   bdf2        = settings.bdf2;
        double       dt_older    = pf.initial_dt;
        double       energy_prev = out.initial_energy;
        unsigned int counter     = 0;
        const auto   record      = [&]() {
          const ShapeMeasures m = ch.shape_measures();
          ObservableRecord    r;
          r.t_h       = t;
          r.R1_um     = m.R1;
          r.R_neck_um = m.R_neck;
          if (m.R2 && std::isfinite(*m.R2))
            r.R2_um = m.R2;
          r.r_contact_top_um    = m.r_contact_top;
          r.r_contact_bottom_um = m.r_contact_bottom;
          r.R_film_bottom_um    = bridge.film_front(0);
          r.R_film_top_um       = bridge.film_front(1);
          const double V        = ch.volume();
          const double V_film   = bridge.film_volume();
          r.V_bridge_um3        = V;
          if (parameters.film.active)
            r.V_film_um3 = V_film;
          r.energy  = ch.energy();
          r.dt_h    = last_dt;
          r.n_cells = ch.n_cells();
          r.n_dofs  = ch.n_dofs();
          r.wall_s  = timer.wall_time();
          out.result.max_mass_balance_error =
            std::max(out.result.max_mass_balance_error,
                     std::abs(V + V_film - V0 - bridge.grown_volume()) /
                       std::abs(V0));
          if (root)
            series.append(r);
          else
            out.records.push_back(r);
          pvd.emplace_back(t, ch.write_output(dir, counter++, t));
          if (root)
            write_pvd(dir + "/solution.pvd", pvd);
          out.final_shape = m;
          if (root)
            log << "t = " << std::setw(10) << t << " h  dt = " << std::setw(10)
                << last_dt << "  R1 = " << (m.R1 ? *m.R1 : -1)
                << "  r_c = " << (m.r_contact_top ? *m.r_contact_top : -1)
                << "  F = " << *r.energy << "  V-V0 = " << (V - V0)
                << "  balance = "
                << (V + V_film - V0 - bridge.grown_volume()) / V0
                << "  cells = " << ch.n_cells() << std::endl;
          if (bridge_shape && !out.result.ruptured &&
              (!m.R_neck ||
               *m.R_neck < std::max(2 * settings.epsilon,
                                    parameters.model.rupture_radius)))
            {
              out.result.ruptured  = true;
              out.result.t_rupture = t;
              if (parameters.geometry.plate_separation_speed > 0)
                out.result.tearing_gap_ratio =
                  bridge.gap() / parameters.geometry.plate_gap();
            }
        };
        record();
        double next_output      = every;
        double assembly_seconds = 0, solve_seconds = 0;
        // rejected attempts by cause: Newton failure, error estimate, energy
        long long rejected_newton = 0, rejected_error = 0, rejected_energy = 0;
        bool      stop = false, stopped_at_pinch_off = false;
        std::string failure;
        while (!stop && t < t_end * (1 - 1e-12))
          try
            {
              double dt_try =
                std::min({dt, pf.max_dt, next_output - t, t_end - t});
              if (bdf2)
                {
                  // BDF2 is zero-stable for step ratios below 1 + sqrt(2): no
                  // tiny clipped step before an output time (take two equal
                  // steps instead) and at most twice the last step
                  const double rest = std::min(next_output, t_end) - t;
                  const double full = std::min(dt, pf.max_dt);
                  if (rest > full * (1 + 1e-12) && rest < 2 * full)
                    dt_try = rest / 2;
                  if (out.result.steps > 0)
                    dt_try = std::min(dt_try, 2 * dt_old);
                }
              if (open_system)
                bridge.prepare_step(t, dt_try);
              const StepInfo info =
                ch.step(dt_try,
                        out.result.steps > 0 ? dt_old : 0.0,
                        bdf2 && out.result.steps > 1 ? dt_older : 0.0);
              out.newton_iterations += info.newton_iterations;
              assembly_seconds += info.assembly_seconds;
              solve_seconds += info.solve_seconds;
              out.linear_solves += info.linear_iterations;
              if (!info.converged)
                {
                  ++out.rejected_steps;
                  ++rejected_newton;
                  if (open_system)
                    bridge.reject_step();
                  dt = dt_try / 4;
                  if (dt < pf.min_dt)
                    throw std::runtime_error(
                      "phase field: Newton failed with dt "
                      "below Minimum time step");
                  continue;
                }
              double factor = pf.max_step_growth;
              if (out.result.steps > 0)
                {
                  double err =
                    ch.max_deviation_from_extrapolation(dt_try, dt_old) *
                    dt_try / (dt_try + dt_old) / scale;
                  double order = 1;
                  if (bdf2 && out.result.steps > 1)
                    {
                      // Milne device: local error = (phi - phi_pred) cc/(cc+cp)
                      // with the BDF2 error constant cc (omega = dt/dt_old) and
                      // that of the quadratic extrapolation cp, both in units
                      // of the third time derivative of phi
                      const double om = dt_try / dt_old;
                      const double cc = dt_try * dt_try * dt_try * (1 + om) *
                                        (1 + om) / (6 * om * (1 + 2 * om));
                      const double cp = dt_try * (dt_try + dt_old) *
                                        (dt_try + dt_old + dt_older) / 6;
                      err = ch.max_deviation_from_quadratic_extrapolation(
                              dt_try, dt_old, dt_older) *
                            cc / (cc + cp) / scale;
                      order = 2;
                    }
                  factor = std::min(pf.max_step_growth,
                                    0.9 * std::pow(pf.tolerance /
                                                     std::max(err, 1e-300),
                                                   1.0 / (order + 1)));
                  if (err > pf.tolerance && dt_try > pf.min_dt)
                    {
                      ch.reject_step();
                      if (open_system)
                        bridge.reject_step();
                      ++out.rejected_steps;
                      ++rejected_error;
                      dt = dt_try * std::max(0.2, factor);
                      continue;
                    }
                }
              const double F = ch.energy();
              // (a closed system only: growth, films and moving plates feed
              // or drain the energy)
              if (!open_system &&
                  F > energy_prev + 1e-12 * std::abs(energy_prev) &&
                  dt_try > pf.min_dt)
                {
                  // the step found a stationary point above phi^n: not the
                  // minimising movement; cut the step
                  ch.reject_step();
                  ++out.rejected_steps;
                  ++rejected_energy;
                  dt = dt_try / 4;
                  continue;
                }
              if (open_system)
                bridge.accept_step();
              const double change = ch.max_change() / scale;
              t += dt_try;
              ++out.result.steps;
              last_dt = dt_try;
              out.max_energy_increase =
                std::max(out.max_energy_increase,
                         (F - energy_prev) / std::abs(out.initial_energy));
              energy_prev = F;
              dt_older    = dt_old;
              dt_old      = dt_try;
              // grow from the controller's step, not from an output-clipped one
              const bool clipped =
                dt_try < std::min(dt, pf.max_dt) * (1 - 1e-12);
              dt = clipped ? (factor >= 1 ? dt : dt_try * factor)
                           : dt_try * std::max(0.2, factor);
              dt = std::min(dt, pf.max_dt);
              if (pf.refinement_interval > 0 &&
                  out.result.steps % pf.refinement_interval == 0)
                {
                  ch.adapt_mesh();
                  ++out.remeshes;
                  energy_prev = ch.energy();
                }
              if (pf.steady_state_change > 0 &&
                  change < pf.steady_state_change &&
                  dt_try >= pf.max_dt * (1 - 1e-12))
                stop = true;
              if (pf.max_steps > 0 && out.result.steps >= pf.max_steps)
                stop = true;
              if (t >= next_output * (1 - 1e-12) || stop ||
                  t >= t_end * (1 - 1e-12))
                {
                  record();
                  while (next_output <= t * (1 + 1e-12))
                    next_output += every;
                  if (out.result.ruptured && parameters.model.stop_at_rupture)
                    stop = true;
                }
            }
          catch (const std::runtime_error &e)
            {
              // keep what the run had: the state of the failed step is
              // recorded (it is the last accepted one), summaries written
              failure = e.what();
              record();
              // Newton fails at the pinch-off itself (the neck is below 2
              // eps when it does): a run that was to stop at rupture has
              // reached its end
              if (out.result.ruptured && parameters.model.stop_at_rupture)
                {
                  if (root)
                    log << "stopped at rupture (" << failure
                        << " at the pinch-off)" << std::endl;
                  stopped_at_pinch_off = true;
                  failure.clear();
                }
              break;
            }
        if (root)
          out.records = series.records();
        out.final_time   = t;
        out.final_volume = ch.volume();
        out.final_energy = ch.energy();
        out.n_dofs       = ch.n_dofs();
        out.n_cells      = ch.n_cells();
        out.wall_seconds = timer.wall_time();
        if (root)
          {
            write_summary(
              parameters, out.records, out.result, out.wall_seconds, dir);
            JsonSummary s;
            s.add("steps", out.result.steps);
            s.add("rejected_steps", (long long)out.rejected_steps);
            s.add("rejected_newton", rejected_newton);
            s.add("rejected_error", rejected_error);
            s.add("rejected_energy", rejected_energy);
            s.add("scheme", pf.scheme);
            s.add("remeshes", (long long)out.remeshes);
            s.add("newton_iterations", (long long)out.newton_iterations);
            s.add("linear_solves", (long long)out.linear_solves);
            s.add("linear_iterations_per_step",
                  out.result.steps > 0
                    ? double(out.linear_solves) / out.result.steps
                    : 0.0);
            s.add("assembly_s", assembly_seconds);
            s.add("linear_solve_s", solve_seconds);
            s.add("linear_solve_s_per_newton_iteration",
                  out.newton_iterations > 0
                    ? solve_seconds / out.newton_iterations
                    : 0.0);
            s.add("reuse_factorisation", settings.reuse_factorisation);
            s.add("linear_solver", settings.linear_solver);
            s.add("n_dofs", (long long)out.n_dofs);
            s.add("n_cells", (long long)out.n_cells);
            s.add("max_level", (long long)out.max_level);
            s.add("min_cell_size_um", out.min_cell_size);
            s.add("cells_across_2eps",
                  2 * settings.epsilon / out.min_cell_size);
            s.add("initial_volume", out.initial_volume);
            s.add("final_volume", out.final_volume);
            s.add("volume_relative_error",
                  std::abs(out.final_volume - out.initial_volume) /
                    std::abs(out.initial_volume));
            s.add("initial_energy", out.initial_energy);
            s.add("final_energy", out.final_energy);
            s.add("max_relative_energy_increase_per_step",
                  out.max_energy_increase);
            s.add("final_time_h", out.final_time);
            s.add("ranks", (long long)Utilities::MPI::n_mpi_processes(comm));
            s.add("wall_s", out.wall_seconds);
            if (!failure.empty())
              s.add("failure", failure);
            s.add("stopped_at_pinch_off", stopped_at_pinch_off);
            s.write(dir + "/solver_statistics.json");
          }
        if (!failure.empty())
          throw std::runtime_error(failure + " at t = " + format_number(t) +
                                   " h (outputs up to then are in " + dir +
                                   ")");
        return out;
      }
    } // namespace

    Outcome
    simulate(const SceneParameters &parameters,
             const std::string     &output_directory,
             std::ostream          &log)
    {
      if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        std::filesystem::create_directories(output_directory);
      MPI_Barrier(MPI_COMM_WORLD);
      if (parameters.geometry.dimension == 3)
        return simulate_dim<3>(parameters, output_directory, log);
      return simulate_dim<2>(parameters, output_directory, log);
    }
  } // namespace phase_field

  RunResult
  run_phase_field(const SceneParameters &parameters,
                  const std::string     &output_directory)
  {
    std::ostringstream quiet;
    const bool         root =
      dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
    return phase_field::simulate(parameters,
                                 output_directory,
                                 root ? std::cout : quiet)
      .result;
  }
} // namespace livebridge
