#pragma once

#include <deal.II/base/timer.h>

#include <livebridge/living_bridge.h>
#include <livebridge/output.h>
#include <livebridge/phase_field/cahn_hilliard.h>
#include <livebridge/phase_field/time_stepper.h>
#include <livebridge/scene_parameters.h>

#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace livebridge
{
  namespace phase_field
  {
    /**
     * The outputs of a phase-field run at each output time: a row of
     * timeseries.csv (shape measures, volumes, the coupling's books), a
     * solution_NNNNN.pvtu with its solution.pvd record, and a progress line;
     * it also keeps the worst tissue-budget error.
     */
    template <int dim>
    class RunRecorder
    {
    public:
      RunRecorder(const SceneParameters   &parameters,
                  const CahnHilliard<dim> &ch,
                  LivingBridge<dim>       &bridge,
                  const std::string       &directory,
                  std::ostream            &log);

      /** Record the state at time @p t (last step @p dt); returns its shape
       *  measures. */
      ShapeMeasures
      record(double t, double dt);

      /** The rows written so far (the same on all ranks at the end). */
      std::vector<ObservableRecord>
      records() const;
      /** |V_bridge - V_tissue| / V_tissue of the last record. */
      double
      last_volume_defect() const
      {
        return volume_defect;
      }
      /** max |V + V_film - V_0 - grown| / V_0 over the records. */
      double
      max_mass_balance_error() const
      {
        return max_balance_error;
      }
      double
      initial_volume() const
      {
        return V0;
      }
      /** The wall clock of the run [s]: since the recorder was made, plus
       *  that of the run before a resume. */
      double
      wall_time() const
      {
        return wall_before + timer.wall_time();
      }

      /** The outputs written so far (rows, solution files, books) into a
       *  checkpoint (the same on all ranks). */
      void
      save(CheckpointOut &ar) const;
      /** Read what save() wrote: timeseries.csv and solution.pvd are
       *  rewritten with the saved rows, later solution files removed. */
      void
      load(CheckpointIn &ar);

    private:
      const SceneParameters                      &parameters;
      const CahnHilliard<dim>                    &ch;
      LivingBridge<dim>                          &bridge;
      const std::string                           directory;
      std::ostream                               &log;
      const bool                                  root;
      dealii::Timer                               timer;
      TimeSeriesWriter                            series;
      std::vector<ObservableRecord>               rows_elsewhere;
      std::vector<std::pair<double, std::string>> pvd;
      /** The terms' own series (e.g. film_bottom): name -> its pvd. */
      std::map<std::string, std::vector<std::pair<double, std::string>>>
                                     series_pvd;
      std::vector<dealii::XDMFEntry> xdmf;
      unsigned int                   counter = 0;
      double                         V0;
      double                         max_balance_error = 0;
      double                         volume_defect     = 0;
      double                         wall_before       = 0;
    };

    /**
     * Rupture of a bridge-shaped run: the tissue no longer joins the plates
     * once the neck R_neck is below @p neck_threshold (or gone). The run
     * checks every accepted step; the time of rupture (and, for plates pulled
     * apart, the gap at tearing over the initial gap) is interpolated
     * linearly in R_neck between the last step above the threshold and the
     * first below it, so it is located at step resolution, not at the
     * output interval.
     */
    class RuptureDetector
    {
    public:
      RuptureDetector(bool   bridge_shape,
                      double neck_threshold,
                      double initial_gap,
                      bool   moving_plates);

      /** Check the shape at time @p t with plate gap @p gap. */
      void
      check(const ShapeMeasures &m, double t, double gap);
      /** Does a check still matter (a bridge that has not ruptured)? */
      bool
      watching() const
      {
        return bridge_shape && !has_ruptured;
      }

      bool
      ruptured() const
      {
        return has_ruptured;
      }
      double
      time() const
      {
        return t_rupture;
      }
      double
      tearing_gap_ratio() const
      {
        return gap_ratio;
      }
      /** Its state (checkpoints). */
      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &has_ruptured &t_rupture &gap_ratio &has_previous &t_previous
          &neck_previous &gap_previous;
      }

    private:
      bool   bridge_shape, moving_plates, has_ruptured = false;
      double threshold, initial_gap;
      double t_rupture, gap_ratio;
      /** The last check above the threshold: time, neck, gap. */
      bool   has_previous = false;
      double t_previous = 0, neck_previous = 0, gap_previous = 0;
    };

    /** What solver_statistics.json reports besides the step statistics. */
    struct SolverReport
    {
      std::string  scheme, linear_solver;
      bool         reuse_factorisation = false;
      unsigned int n_dofs = 0, n_cells = 0, max_level = 0;
      double       min_cell_size = 0, epsilon = 0;
      double       initial_volume = 0, final_volume = 0;
      double       initial_energy = 0, final_energy = 0;
      double       final_time = 0, wall_seconds = 0;
      unsigned int ranks = 1;
      std::string  failure;
      bool         stopped_at_pinch_off = false;
    };

    /** Write solver_statistics.json into @p directory. */
    void
    write_solver_statistics(const StepStatistics &statistics,
                            const SolverReport   &report,
                            const std::string    &directory);
  } // namespace phase_field
} // namespace livebridge
