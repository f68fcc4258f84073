/**
 * Outputs of the phase-field level: time series, solution files, progress,
 * rupture detection and solver statistics.
 */
#include <deal.II/base/mpi.h>

#include <livebridge/phase_field/run_output.h>
#include <livebridge/serialization.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <limits>

namespace livebridge
{
  namespace phase_field
  {
    using namespace dealii;

    template <int dim>
    RunRecorder<dim>::RunRecorder(const SceneParameters   &parameters,
                                  const CahnHilliard<dim> &ch,
                                  LivingBridge<dim>       &bridge,
                                  const std::string       &directory,
                                  std::ostream            &log)
        : parameters(parameters)
        , ch(ch)
        , bridge(bridge)
        , directory(directory)
        , log(log)
        , root(Utilities::MPI::this_mpi_process(ch.communicator()) == 0)
        , series(directory + "/timeseries.csv")
        , V0(ch.volume())
    {
    }

    template <int dim>
    ShapeMeasures
    RunRecorder<dim>::record(const double t, const double dt)
    {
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
      r.V_bridge_um3        = ch.tissue_region_volume();
      r.V_tissue_um3        = V;
      volume_defect         = std::abs(*r.V_bridge_um3 - V) / std::abs(V);
      if (parameters.film.active)
        r.V_film_um3 = V_film;
      r.energy             = ch.energy();
      r.dt_h               = dt;
      r.n_cells            = ch.n_cells();
      r.n_dofs             = ch.n_dofs();
      r.wall_s             = timer.wall_time();
      const double balance = V + V_film - V0 - bridge.grown_volume();
      max_balance_error =
        std::max(max_balance_error, std::abs(balance) / std::abs(V0));
      if (root)
        series.append(r);
      else
        rows_elsewhere.push_back(r);
      // the fields of a step from here (the first output has no last step)
      const double field_dt = dt > 0 ? dt : parameters.phase_field.initial_dt;
      const auto   more     = [&](DataOut<dim> &data_out) {
        bridge.add_output(data_out, t, field_dt);
      };
      for (const auto &f : bridge.write_series(directory, counter, t))
        series_pvd[f.series].emplace_back(t, f.file);
      if (parameters.output.format == "hdf5")
        {
          ch.write_hdf5_output(directory, counter++, t, xdmf, more);
        }
      else
        pvd.emplace_back(t, ch.write_output(directory, counter++, t, more));
      if (root)
        {
          if (!pvd.empty())
            write_pvd(directory + "/solution.pvd", pvd);
          for (const auto &[name, entries] : series_pvd)
            write_pvd(directory + "/" + name + ".pvd", entries);
          log << "t = " << std::setw(10) << t << " h  dt = " << std::setw(10)
              << dt << "  R1 = " << (m.R1 ? *m.R1 : -1)
              << "  r_c = " << (m.r_contact_top ? *m.r_contact_top : -1)
              << "  F = " << *r.energy << "  V-V0 = " << (V - V0)
              << "  balance = " << balance / V0 << "  cells = " << ch.n_cells()
              << std::endl;
        }
      return m;
    }

    template <int dim>
    std::vector<ObservableRecord>
    RunRecorder<dim>::records() const
    {
      return root ? series.records() : rows_elsewhere;
    }

    template <int dim>
    void
    RunRecorder<dim>::save(CheckpointOut &ar) const
    {
      const std::vector<ObservableRecord> rows = records();
      ar << rows << pvd << series_pvd << xdmf << counter << V0
         << max_balance_error << volume_defect << wall_time();
    }

    template <int dim>
    void
    RunRecorder<dim>::load(CheckpointIn &ar)
    {
      std::vector<ObservableRecord> rows;
      ar >> rows >> pvd >> series_pvd >> xdmf >> counter >> V0 >>
        max_balance_error >> volume_defect >> wall_before;
      if (!root)
        {
          rows_elsewhere = std::move(rows);
          return;
        }
      series.restore(rows);
      if (!pvd.empty())
        write_pvd(directory + "/solution.pvd", pvd);
      for (const auto &[name, entries] : series_pvd)
        write_pvd(directory + "/" + name + ".pvd", entries);
      if (!xdmf.empty())
        write_xdmf(directory + "/solution.xdmf", xdmf, dim);
      // the solution files of outputs after the checkpoint
      namespace fs = std::filesystem;
      std::error_code error;
      for (const auto &entry : fs::directory_iterator(directory, error))
        {
          const std::string name   = entry.path().filename().string();
          unsigned int      n      = 0;
          const auto        number = name.rfind('_');
          const bool        ours   = number != std::string::npos &&
                            (name.compare(0, number, "solution") == 0 ||
                             series_pvd.count(name.substr(0, number)));
          if (ours && std::sscanf(name.c_str() + number, "_%u.", &n) == 1 &&
              n >= counter)
            fs::remove(entry.path(), error);
        }
    }

    RuptureDetector::RuptureDetector(const bool   bridge_shape,
                                     const double neck_threshold,
                                     const double initial_gap,
                                     const bool   moving_plates)
        : bridge_shape(bridge_shape)
        , moving_plates(moving_plates)
        , threshold(neck_threshold)
        , initial_gap(initial_gap)
        , t_rupture(std::numeric_limits<double>::quiet_NaN())
        , gap_ratio(std::numeric_limits<double>::quiet_NaN())
    {
    }

    void
    RuptureDetector::check(const ShapeMeasures &m,
                           const double         t,
                           const double         gap)
    {
      if (!watching())
        return;
      if (m.R_neck && *m.R_neck >= threshold)
        {
          has_previous  = true;
          t_previous    = t;
          neck_previous = *m.R_neck;
          gap_previous  = gap;
          return;
        }
      has_ruptured = true;
      // the crossing R_neck = threshold between the previous check and this
      // one (a vanished neck counts as R_neck = 0)
      const double neck = m.R_neck ? *m.R_neck : 0.0;
      double       w    = 1;
      if (has_previous && neck_previous > neck)
        w = (neck_previous - threshold) / (neck_previous - neck);
      t_rupture = has_previous ? t_previous + w * (t - t_previous) : t;
      if (moving_plates)
        gap_ratio =
          (has_previous ? gap_previous + w * (gap - gap_previous) : gap) /
          initial_gap;
    }

    void
    write_solver_statistics(const StepStatistics &st,
                            const SolverReport   &r,
                            const std::string    &directory)
    {
      JsonSummary s;
      s.add("steps", (long long)st.steps);
      s.add("rejected_steps", st.rejected());
      s.add("rejected_newton", st.rejected_newton);
      s.add("rejected_error", st.rejected_error);
      s.add("rejected_energy", st.rejected_energy);
      s.add("scheme", r.scheme);
      s.add("remeshes", (long long)st.remeshes);
      s.add("newton_iterations", (long long)st.newton_iterations);
      s.add("linear_iterations", (long long)st.linear_iterations);
      s.add("linear_iterations_per_step",
            st.steps > 0 ? double(st.linear_iterations) / st.steps : 0.0);
      s.add("assembly_s", st.assembly_seconds);
      s.add("linear_solve_s", st.solve_seconds);
      s.add("linear_solve_s_per_newton_iteration",
            st.newton_iterations > 0 ? st.solve_seconds / st.newton_iterations
                                     : 0.0);
      s.add("reuse_factorisation", r.reuse_factorisation);
      s.add("linear_solver", r.linear_solver);
      s.add("n_dofs", (long long)r.n_dofs);
      s.add("n_cells", (long long)r.n_cells);
      s.add("max_level", (long long)r.max_level);
      s.add("min_cell_size_um", r.min_cell_size);
      s.add("cells_across_2eps", 2 * r.epsilon / r.min_cell_size);
      s.add("initial_volume", r.initial_volume);
      s.add("final_volume", r.final_volume);
      s.add("volume_relative_error",
            std::abs(r.final_volume - r.initial_volume) /
              std::abs(r.initial_volume));
      s.add("initial_energy", r.initial_energy);
      s.add("final_energy", r.final_energy);
      s.add("max_relative_energy_increase_per_step", st.max_energy_increase);
      s.add("final_time_h", r.final_time);
      s.add("ranks", (long long)r.ranks);
      s.add("wall_s", r.wall_seconds);
      if (!r.failure.empty())
        s.add("failure", r.failure);
      s.add("stopped_at_pinch_off", r.stopped_at_pinch_off);
      s.write(directory + "/solver_statistics.json");
    }

    template class RunRecorder<2>;
    template class RunRecorder<3>;
  } // namespace phase_field
} // namespace livebridge
