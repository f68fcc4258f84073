/**
 * The phase-field level: builds the Cahn-Hilliard core and the living
 * bridge from a scene, sets the initial shape and runs the time loop over
 * the time stepper, the recorder and the rupture detector.
 */
#include <deal.II/base/mpi.h>

#include <livebridge/checkpoint.h>
#include <livebridge/input_error.h>
#include <livebridge/level_check.h>
#include <livebridge/living_bridge.h>
#include <livebridge/phase_field/ida_stepper.h>
#include <livebridge/phase_field/initial_shape.h>
#include <livebridge/phase_field/run.h>
#include <livebridge/phase_field/run_output.h>
#include <livebridge/phase_field/time_stepper.h>
#include <livebridge/run_control.h>
#include <livebridge/scene_driver.h>
#include <livebridge/serialization.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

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
      s.cubic_cylinder_cells    = pf.cylinder_cells == "cubic cells";
      s.min_level               = pf.min_level;
      s.max_level               = pf.max_level;
      s.energy                  = create_free_energy(parameters);
      s.far_medium_energy       = create_far_medium_energy(parameters);
      s.refinement_threshold    = pf.refinement_threshold > 0
                                    ? pf.refinement_threshold
                                    : s.energy->band_threshold();
      s.plate_refinement_levels = pf.plate_refinement_levels;
      // the obstacle profile ends at pi eps/2 from phi = 1/2, the quartic's
      // band at about 2.3 eps: 3 eps covers the foot of either
      s.plate_refinement_distance = 3 * s.energy->interface_width();
      if (pf.interface_cells_by == "longest edge")
        s.interface_cell_size =
          2 * s.energy->interface_width() / pf.cells_per_interface;
      const bool   tissue = pf.free_energy != "double well";
      const double permeability =
        parameters.flow.effective_permeability(parameters.mechanics);
      // combinations of parameters this level cannot honour
      check_level(parameters, "phasefield");
      s.mobility.constant = pf.mobility == 0 ? permeability : pf.mobility;
      if (tissue && pf.korteweg_mobility)
        s.mobility.tissue = permeability;
      s.degree                 = pf.degree;
      s.scheme                 = pf.scheme;
      s.contact_line_mobility  = pf.contact_line_mobility;
      s.linear_solver          = pf.linear_solver;
      s.reuse_factorisation    = pf.reuse_factorisation;
      s.simplified_newton_test = pf.simplified_newton_test;
      s.newton_tolerance       = pf.newton_tolerance;
      s.max_newton             = pf.max_newton;
      s.mesh_file              = resolved_mesh_file(parameters);
      return s;
    }

    namespace
    {
      /** The smallest level with Cells per interface cells across 2 eps
       *  (along the mesh's shortest edge, or its longest as the cap of the
       *  per-cell refinement). */
      template <int dim>
      void
      choose_max_level(CahnHilliard<dim>          &ch,
                       CahnHilliardSettings       &settings,
                       const PhaseFieldParameters &pf)
      {
        if (settings.max_level != 0)
          return;
        const double want =
          2 * settings.energy->interface_width() / pf.cells_per_interface;
        const double h = settings.interface_cell_size > 0 ? ch.max_cell_edge()
                                                          : ch.min_cell_size();
        unsigned int l = settings.min_level;
        for (double hl = h; hl > want * (1 + 1e-12); hl /= 2)
          ++l;
        settings.max_level = std::max(l, settings.min_level);
        ch.set_max_level(settings.max_level);
      }

      /** Identifies the layout of state.bin in a checkpoint slot. */
      const std::string checkpoint_format = "livebridge phase field 4";

      template <int dim>
      Outcome
      simulate_dim(const SceneParameters &parameters,
                   const std::string     &dir,
                   const bool             resume,
                   std::ostream          &log)
      {
        const MPI_Comm       comm = MPI_COMM_WORLD;
        const bool           root = Utilities::MPI::this_mpi_process(comm) == 0;
        const auto          &pf   = parameters.phase_field;
        CahnHilliardSettings settings = make_settings(parameters);
        CahnHilliard<dim>    ch(comm, settings);
        ch.make_mesh();
        choose_max_level(ch, settings, pf);
        // nested iteration: levels of the interface still below Max level
        unsigned int coarse_levels =
          settings.max_level > settings.min_level
            ? std::min(pf.coarse_levels_first,
                       settings.max_level - settings.min_level)
            : 0;
        ch.set_max_level(settings.max_level - coarse_levels);

        // A resume reads the loop's state and the core's first, the state
        // of the modules once they exist (the same archive, in order).
        double t = 0, last_dt = 0, next_output = parameters.output.interval;
        std::string                         slot;
        std::unique_ptr<std::istringstream> saved_bytes;
        std::unique_ptr<CheckpointIn>       saved;
        double initial_volume = 0, initial_energy = 0, volume_defect = 0;
        if (resume)
          {
            slot = CheckpointStore::newest(dir);
            if (slot.empty())
              throw std::runtime_error("no complete checkpoint in " + dir +
                                       "/checkpoint");
            std::ifstream      in(slot + "/state.bin", std::ios::binary);
            std::ostringstream bytes;
            bytes << in.rdbuf();
            saved_bytes = std::make_unique<std::istringstream>(bytes.str());
            saved       = std::make_unique<CheckpointIn>(*saved_bytes);
            std::string format;
            double      gap     = 0;
            bool        history = false;
            *saved >> format;
            if (format != checkpoint_format)
              throw std::runtime_error(slot + "/state.bin is not a checkpoint "
                                              "of this version");
            *saved >> t >> last_dt >> next_output >> gap >> history >>
              initial_volume >> initial_energy >> volume_defect;
            ch.load_checkpoint(slot, gap, history);
            if (root)
              log << "resuming from " << slot << " at t = " << t << " h"
                  << std::endl;
          }
        else
          {
            ShapeFrame frame;
            frame.plate_gap     = settings.plate_gap;
            frame.domain_radius = settings.domain_radius;
            frame.axisymmetric  = settings.axisymmetric;
            ch.set_initial_condition(
              *create_initial_shape<dim>(parameters, *settings.energy, frame));
          }

        LivingBridge<dim> bridge(parameters, ch, settings.plate_gap);
        RunRecorder<dim>  recorder(parameters, ch, bridge, dir, log);
        // ruptured: the neck below 2 eps (or below Model/Rupture radius)
        RuptureDetector rupture(pf.shape == "compressed sphere" ||
                                  pf.shape == "cylinder",
                                std::max(2 * settings.energy->interface_width(),
                                         parameters.model.rupture_radius),
                                settings.plate_gap,
                                parameters.geometry.plate_separation_speed > 0);
        const auto      scheme = create_time_scheme(pf.scheme);
        StepHooks       hooks;
        hooks.open    = bridge.active();
        hooks.prepare = [&](double t, double dt) {
          bridge.prepare_step(t, dt);
        };
        hooks.accept = [&]() { bridge.accept_step(); };
        hooks.reject = [&]() { bridge.reject_step(); };
        std::unique_ptr<Stepper> stepper_owner;
        if (scheme->external_integrator())
          stepper_owner = std::make_unique<IdaStepper<dim>>(pf, ch);
        else
          stepper_owner =
            std::make_unique<TimeStepper<dim>>(pf, ch, *scheme, hooks);
        Stepper &stepper = *stepper_owner;

        Outcome out;
        out.max_level      = settings.max_level;
        out.min_cell_size  = ch.min_cell_size();
        out.initial_volume = saved ? initial_volume : ch.volume();
        out.initial_energy = saved ? initial_energy : ch.energy();
        out.result.max_bridge_volume_defect = volume_defect;
        if (saved)
          {
            bridge.load(*saved);
            stepper.load(*saved);
            recorder.load(*saved);
            *saved >> rupture >> coarse_levels;
            ch.set_max_level(settings.max_level - coarse_levels);
            saved.reset();
          }
        const double    t_end = parameters.time.end_time;
        const double    every = parameters.output.interval;
        CheckpointStore store(dir, comm);
        CheckpointClock clock(parameters.output.checkpoint_interval, comm);
        // the state between two steps; the run then goes on as a run
        // resumed from it would (no kept factorisation)
        const auto checkpoint = [&]() {
          const std::string slot = store.begin();
          ch.save_checkpoint(slot);
          if (root)
            {
              std::ostringstream bytes;
              {
                CheckpointOut ar(bytes);
                const bool    history = ch.has_history();
                const double  gap     = ch.plate_gap();
                ar << checkpoint_format << t << last_dt << next_output << gap
                   << history << out.initial_volume << out.initial_energy
                   << out.result.max_bridge_volume_defect;
                bridge.save(ar);
                stepper.save(ar);
                recorder.save(ar);
                ar << rupture << coarse_levels;
              }
              std::ofstream file(slot + "/state.bin", std::ios::binary);
              file << bytes.str();
              file.flush();
              if (!file)
                throw std::runtime_error("cannot write " + slot + "/state.bin");
            }
          store.commit(t);
          ch.forget_solver_state();
          bridge.forget_solver_state();
          clock.reset();
        };
        ProgressLine progress(log, t_end, root);
        const auto   record = [&]() {
          progress.clear();
          out.final_shape = recorder.record(t, last_dt);
          rupture.check(out.final_shape, t, bridge.gap());
          if (!rupture.ruptured())
            out.result.max_bridge_volume_defect =
              std::max(out.result.max_bridge_volume_defect,
                       recorder.last_volume_defect());
        };
        if (!resume)
          record();
        bool        stop = false, stopped_at_pinch_off = false;
        int         interrupted = 0;
        std::string failure;
        while (!stop && t < t_end * (1 - 1e-12))
          try
            {
              t += stepper.advance(t, std::min(next_output, t_end) - t);
              last_dt = stepper.last_step();
              // rupture at step resolution (the outputs repeat the check)
              if (rupture.watching() && t < next_output * (1 - 1e-12))
                {
                  rupture.check(ch.shape_measures(), t, bridge.gap());
                  // a run to stop at rupture ends at this step (the state
                  // after a pinch-off is stiff and of no further use)
                  if (rupture.ruptured() && parameters.model.stop_at_rupture)
                    stop = true;
                }
              if (pf.steady_state_change > 0 &&
                  stepper.last_change() < pf.steady_state_change &&
                  stepper.at_maximum_step())
                {
                  if (coarse_levels == 0)
                    stop = true;
                  else
                    {
                      // settled on the coarser interface: one level finer,
                      // then settle again
                      --coarse_levels;
                      ch.set_max_level(settings.max_level - coarse_levels);
                      ch.adapt_mesh();
                      stepper.restart();
                      // the coarse levels are a predictor: the defect is
                      // that of the outputs at the finer levels
                      out.result.max_bridge_volume_defect = 0;
                      if (root)
                        {
                          progress.clear();
                          log << "steady at t = " << t
                              << " h on the interface level "
                              << settings.max_level - coarse_levels - 1
                              << ": refined to level "
                              << settings.max_level - coarse_levels << " ("
                              << stepper.statistics().steps << " steps, "
                              << stepper.statistics().newton_iterations
                              << " Newton iterations so far)" << std::endl;
                        }
                    }
                }
              if (pf.max_steps > 0 &&
                  stepper.statistics().steps >= pf.max_steps)
                stop = true;
              progress.update(t,
                              last_dt,
                              stepper.statistics().steps,
                              stepper.statistics().rejected(),
                              ch.n_cells());
              const bool at_output =
                t >= next_output * (1 - 1e-12) || t >= t_end * (1 - 1e-12);
              if (at_output || stop)
                {
                  record();
                  while (next_output <= t * (1 + 1e-12))
                    next_output += every;
                  if (rupture.ruptured() && parameters.model.stop_at_rupture)
                    stop = true;
                }
              if ((interrupted = interrupt_signal(comm)))
                {
                  // the checkpoint first: a resume drops the extra row of
                  // the interrupted time
                  checkpoint();
                  if (!at_output && !stop)
                    record();
                  stop = true;
                }
              else if (!stop && t < t_end * (1 - 1e-12) && clock.due())
                checkpoint();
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
              if (rupture.ruptured() && parameters.model.stop_at_rupture)
                {
                  if (root)
                    log << "stopped at rupture (" << failure
                        << " at the pinch-off)" << std::endl;
                  stopped_at_pinch_off = true;
                  failure.clear();
                }
              break;
            }

        // End time before the nested iteration reached Max level: the
        // state is a coarse-level one, not the run's answer
        if (failure.empty() && !interrupted && coarse_levels > 0 &&
            t >= t_end * (1 - 1e-12))
          failure = "Time/End time reached on the interface level " +
                    std::to_string(settings.max_level - coarse_levels) +
                    " of " + std::to_string(settings.max_level) +
                    " (Mesh/Coarse levels first): raise Time/End time";

        // a run that reached its end keeps its last state, so that
        // --resume with a later Time/End time extends it
        if (failure.empty() && !interrupted &&
            parameters.output.checkpoint_interval > 0 &&
            t >= t_end * (1 - 1e-12))
          checkpoint();

        // a nested iteration started on coarser interface cells
        if (pf.coarse_levels_first > 0)
          out.min_cell_size = ch.min_cell_size();
        const StepStatistics &st     = stepper.statistics();
        out.records                  = recorder.records();
        out.result.ruptured          = rupture.ruptured();
        out.result.t_rupture         = rupture.time();
        out.result.tearing_gap_ratio = rupture.tearing_gap_ratio();
        out.result.failure_reason =
          failure.empty() ? std::string()
                          : failure + " at t = " + format_number(t) + " h";
        out.result.interrupt_signal = interrupted;
        if (interrupted && failure.empty())
          out.result.failure_reason = "interrupted by " +
                                      signal_name(interrupted) +
                                      " at t = " + format_number(t) + " h";
        out.result.steps                  = st.steps;
        out.result.max_mass_balance_error = recorder.max_mass_balance_error();
        out.max_energy_increase           = st.max_energy_increase;
        out.newton_iterations             = st.newton_iterations;
        out.linear_iterations             = st.linear_iterations;
        out.simplified_updates            = st.simplified_updates;
        out.rejected_steps                = st.rejected();
        out.remeshes                      = st.remeshes;
        out.final_time                    = t;
        out.final_volume                  = ch.volume();
        out.final_energy                  = ch.energy();
        out.n_dofs                        = ch.n_dofs();
        out.n_cells                       = ch.n_cells();
        out.wall_seconds                  = recorder.wall_time();
        if (root)
          {
            write_summary(
              parameters, out.records, out.result, out.wall_seconds, dir);
            SolverReport r;
            r.scheme               = scheme->name();
            r.linear_solver        = settings.linear_solver;
            r.reuse_factorisation  = settings.reuse_factorisation;
            r.n_dofs               = out.n_dofs;
            r.n_cells              = out.n_cells;
            r.max_level            = out.max_level;
            r.min_cell_size        = out.min_cell_size;
            r.epsilon              = settings.energy->interface_width();
            r.initial_volume       = out.initial_volume;
            r.final_volume         = out.final_volume;
            r.initial_energy       = out.initial_energy;
            r.final_energy         = out.final_energy;
            r.final_time           = out.final_time;
            r.wall_seconds         = out.wall_seconds;
            r.ranks                = Utilities::MPI::n_mpi_processes(comm);
            r.failure              = failure;
            r.stopped_at_pinch_off = stopped_at_pinch_off;
            write_solver_statistics(st, r, dir);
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
             std::ostream          &log,
             const bool             resume)
    {
      if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        std::filesystem::create_directories(output_directory);
      MPI_Barrier(MPI_COMM_WORLD);
      if (parameters.geometry.dimension == 3)
        return simulate_dim<3>(parameters, output_directory, resume, log);
      return simulate_dim<2>(parameters, output_directory, resume, log);
    }
  } // namespace phase_field

  RunResult
  run_phase_field(const SceneParameters &parameters,
                  const std::string     &output_directory,
                  const bool             resume)
  {
    std::ostringstream quiet;
    const bool         root =
      dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
    return phase_field::simulate(parameters,
                                 output_directory,
                                 root ? std::cout : quiet,
                                 resume)
      .result;
  }
} // namespace livebridge
