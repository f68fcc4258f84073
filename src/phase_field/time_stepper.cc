/**
 * The step controller and the time stepper of the phase-field level.
 */
#include <livebridge/phase_field/time_stepper.h>
#include <livebridge/serialization.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace livebridge
{
  namespace phase_field
  {
    StepController::StepController(const PhaseFieldParameters &p)
        : dt(p.initial_dt)
        , min_dt(p.min_dt)
        , max_dt(p.max_dt)
        , tolerance(p.tolerance)
        , max_growth(p.max_step_growth)
    {
    }

    double
    StepController::proposal(const double to_stop) const
    {
      return std::min({dt, max_dt, to_stop});
    }

    double
    StepController::full() const
    {
      return std::min(dt, max_dt);
    }

    double
    StepController::growth_factor(const std::optional<double> err,
                                  const unsigned int          order) const
    {
      if (!err)
        return max_growth;
      return std::min(max_growth,
                      0.9 * std::pow(tolerance / std::max(*err, 1e-300),
                                     1.0 / (order + 1)));
    }

    bool
    StepController::too_inaccurate(const double err, const double step) const
    {
      return err > tolerance && step > min_dt;
    }

    bool
    StepController::may_cut(const double step) const
    {
      return step > min_dt;
    }

    void
    StepController::after_newton_failure(const double       step,
                                         const std::string &reason)
    {
      dt = step / 4;
      if (dt < min_dt)
        throw std::runtime_error(
          "phase field: Newton failed with dt below Minimum time step (" +
          reason + ")");
    }

    void
    StepController::after_error_rejection(const double step,
                                          const double factor)
    {
      dt = step * std::max(0.2, factor);
    }

    void
    StepController::after_energy_rejection(const double step)
    {
      dt = step / 4;
    }

    void
    StepController::after_acceptance(const double step, const double factor)
    {
      // grow from the controller's step, not from an output-clipped one
      const bool clipped = step < std::min(dt, max_dt) * (1 - 1e-12);
      dt                 = clipped ? (factor >= 1 ? dt : step * factor)
                                   : step * std::max(0.2, factor);
      // never below Minimum time step (a step of that size is accepted
      // whatever its error): Minimum = Maximum time step gives fixed steps
      dt = std::min(std::max(dt, min_dt), max_dt);
    }

    void
    StepController::save(CheckpointOut &ar) const
    {
      ar << dt;
    }

    void
    StepController::load(CheckpointIn &ar)
    {
      ar >> dt;
    }

    template <int dim>
    void
    TimeStepper<dim>::save(CheckpointOut &ar) const
    {
      controller.save(ar);
      ar << scheme << stats << energy_before << initial_energy << change
         << last_dt << steps_on_mesh;
    }

    template <int dim>
    void
    TimeStepper<dim>::load(CheckpointIn &ar)
    {
      controller.load(ar);
      ar >> scheme >> stats >> energy_before >> initial_energy >> change >>
        last_dt >> steps_on_mesh;
    }

    template <int dim>
    TimeStepper<dim>::TimeStepper(const PhaseFieldParameters &parameters,
                                  CahnHilliard<dim>          &ch,
                                  TimeScheme                 &scheme,
                                  StepHooks                   hooks)
        : parameters(parameters)
        , ch(ch)
        , scheme(scheme)
        , hooks(std::move(hooks))
        , controller(parameters)
        , energy_before(ch.energy())
        , initial_energy(energy_before)
    {
    }

    template <int dim>
    bool
    TimeStepper<dim>::at_maximum_step() const
    {
      return last_dt >= parameters.max_dt * (1 - 1e-12);
    }

    template <int dim>
    double
    TimeStepper<dim>::advance(const double t, const double to_stop)
    {
      const double scale = ch.free_energy().phase_scale();
      while (true)
        {
          const double dt = scheme.admissible_step(controller.proposal(to_stop),
                                                   controller.full(),
                                                   to_stop);
          if (hooks.open)
            hooks.prepare(t, dt);
          const StepInfo info = ch.step(dt, scheme);
          stats.newton_iterations += info.newton_iterations;
          stats.linear_iterations += info.linear_iterations;
          stats.simplified_updates += info.simplified_updates;
          stats.assembly_seconds += info.assembly_seconds;
          stats.solve_seconds += info.solve_seconds;
          if (!info.converged)
            {
              ++stats.rejected_newton;
              if (hooks.open)
                hooks.reject();
              controller.after_newton_failure(dt, info.failure);
              continue;
            }
          double factor = controller.growth_factor({}, 1);
          if (const auto estimate = scheme.error_estimate(dt))
            {
              const double err = ch.max_deviation_from(estimate->from) *
                                 estimate->numerator / estimate->denominator /
                                 scale;
              factor = controller.growth_factor(err, estimate->order);
              if (!parameters.test_steps_after_remesh &&
                  steps_on_mesh <= estimate->from.order)
                {
                  // phi^n, or an older state of the extrapolation, is an
                  // interpolation onto the new mesh: the estimate holds the
                  // relaxation of that transfer, which a shorter step does
                  // not reduce. Accept the step and keep its size.
                  factor = 1;
                }
              else if (controller.too_inaccurate(err, dt))
                {
                  ch.reject_step();
                  if (hooks.open)
                    hooks.reject();
                  ++stats.rejected_error;
                  controller.after_error_rejection(dt, factor);
                  continue;
                }
            }
          const double F = ch.energy();
          // a closed system only: growth, films and moving plates feed or
          // drain the energy
          if (!hooks.open &&
              F > energy_before + 1e-12 * std::abs(energy_before) &&
              controller.may_cut(dt))
            {
              // the step found a stationary point above phi^n: not the
              // minimising movement; cut the step
              ch.reject_step();
              ++stats.rejected_energy;
              controller.after_energy_rejection(dt);
              continue;
            }
          if (hooks.open)
            hooks.accept();
          change = ch.max_change() / scale;
          ++stats.steps;
          last_dt = dt;
          scheme.accept(dt);
          stats.max_energy_increase =
            std::max(stats.max_energy_increase,
                     (F - energy_before) / std::abs(initial_energy));
          energy_before = F;
          controller.after_acceptance(dt, factor);
          ++steps_on_mesh;
          // remesh and choose the far medium anew (each changes the
          // functional the next steps minimise: the energy is measured
          // again); on a fixed mesh the far medium every 5 steps
          const bool remesh = parameters.refinement_interval > 0 &&
                              stats.steps % parameters.refinement_interval == 0;
          const bool far_medium =
            ch.has_far_medium() &&
            (remesh ||
             (parameters.refinement_interval == 0 && stats.steps % 5 == 0));
          if (remesh)
            {
              ch.adapt_mesh();
              ++stats.remeshes;
              steps_on_mesh = 0;
            }
          if (far_medium)
            ch.update_far_medium();
          if (remesh || far_medium)
            energy_before = ch.energy();
          return dt;
        }
    }

    template <int dim>
    void
    TimeStepper<dim>::restart()
    {
      controller = StepController(parameters);
      scheme.restart();
      steps_on_mesh = 0;
      energy_before = ch.energy();
    }

    template class TimeStepper<2>;
    template class TimeStepper<3>;
  } // namespace phase_field
} // namespace livebridge
