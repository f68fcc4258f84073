#pragma once

#include <livebridge/checkpoint.h>
#include <livebridge/phase_field/cahn_hilliard.h>
#include <livebridge/phase_field/parameters.h>
#include <livebridge/phase_field/time_scheme.h>

#include <functional>
#include <optional>

namespace livebridge
{
  namespace phase_field
  {
    /**
     * The step-size controller: proposes dt, and after each attempt sets the
     * next one from the scheme's local error (elementary controller
     * dt (Tolerance/err)^(1/(p+1)) with safety 0.9, growth at most Maximum
     * step growth, cut at most to 1/5) or cuts it after a failure.
     */
    class StepController
    {
    public:
      explicit StepController(const PhaseFieldParameters &parameters);

      /** The controller's step before clipping to Maximum time step. */
      double
      current() const
      {
        return dt;
      }
      /** The step it proposes with @p to_stop left to the next stop. */
      double
      proposal(double to_stop) const;
      /** Its step clipped to Maximum time step only. */
      double
      full() const;
      /** Growth factor for the scaled error @p err of a scheme of order
       *  @p order; none (first step): Maximum step growth. */
      double
      growth_factor(std::optional<double> err, unsigned int order) const;
      /** Does a step of size @p dt with scaled error @p err fail the
       *  tolerance (and may it still be cut)? */
      bool
      too_inaccurate(double err, double dt) const;
      /** May a step of size @p dt that raised the energy still be cut? */
      bool
      may_cut(double dt) const;

      /** Newton failed at @p dt: a quarter of it; throws below Minimum. */
      void
      after_newton_failure(double dt, const std::string &reason);
      /** The error test failed at @p dt with growth factor @p factor. */
      void
      after_error_rejection(double dt, double factor);
      /** The energy rose in a step of @p dt: a quarter of it. */
      void
      after_energy_rejection(double dt);
      /** Step @p dt accepted with growth factor @p factor; a step clipped
       *  to an output time does not shrink the next one. */
      void
      after_acceptance(double dt, double factor);

      /** The controller's step (checkpoints). */
      void
      save(CheckpointOut &ar) const;
      void
      load(CheckpointIn &ar);

    private:
      double dt, min_dt, max_dt, tolerance, max_growth;
    };

    /** Counters and timings of the time loop. */
    struct StepStatistics
    {
      unsigned long long steps = 0, newton_iterations = 0,
                         linear_iterations = 0, simplified_updates = 0;
      long long    rejected_newton = 0, rejected_error = 0, rejected_energy = 0;
      unsigned int remeshes         = 0;
      double       assembly_seconds = 0, solve_seconds = 0;
      /** Largest F^{n+1} - F^n over steps without remeshing, relative to
       *  |F^0| (negative: decreased at every step). */
      double max_energy_increase = -1e300;
      long long
      rejected() const
      {
        return rejected_newton + rejected_error + rejected_energy;
      }
      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &steps &newton_iterations &linear_iterations &simplified_updates
          &rejected_newton &rejected_error &rejected_energy &remeshes
            &assembly_seconds &solve_seconds &max_energy_increase;
      }
    };

    /**
     * Hooks of the coupled physics around each attempt: prepare the explicit
     * terms of the step t -> t + dt, and accept or undo them.
     */
    struct StepHooks
    {
      std::function<void(double t, double dt)> prepare;
      std::function<void()>                    accept, reject;
      /** Is the system open (sources, moving plates)? A closed system's
       *  energy must not rise. */
      bool open = false;
    };

    /**
     * Advances the Cahn-Hilliard core by accepted steps: attempts with the
     * controller's step, rejects on Newton failure, on the error estimate
     * and (closed systems) on an energy rise, books the accepted step in the
     * scheme, and adapts the mesh every Refinement interval steps.
     */
    /**
     * What the run loop needs of a time integrator: accepted steps to the
     * next stop, the last change (steady state) and the counters. The
     * in-house schemes share TimeStepper; an external integrator (SUNDIALS
     * IDA, IdaStepper) brings its own step control behind the same calls.
     */
    class Stepper
    {
    public:
      virtual ~Stepper() = default;
      /** Advance from @p t by at most @p to_stop; returns the time gone. */
      virtual double
      advance(double t, double to_stop) = 0;
      /** max |phi - phi_before| of the last advance, scaled to the wells. */
      virtual double
      last_change() const = 0;
      /** Is the integrator at its largest step (steady-state test)? */
      virtual bool
      at_maximum_step() const = 0;
      /** The (mean) step of the last advance: the dt column of the time
       *  series. */
      virtual double
      last_step() const = 0;
      virtual const StepStatistics &
      statistics() const = 0;
      /** Write the integrator's history (step size, scheme history,
       *  counters, energies) into a checkpoint. */
      virtual void
      save(CheckpointOut &ar) const = 0;
      /** Read what save() wrote; the core holds the saved state already. */
      virtual void
      load(CheckpointIn &ar) = 0;
      /** Start again from Initial time step, as on a new run, from the
       *  core's current state on its current mesh (nested iteration). */
      virtual void
      restart() = 0;
    };

    template <int dim>
    class TimeStepper : public Stepper
    {
    public:
      TimeStepper(const PhaseFieldParameters &parameters,
                  CahnHilliard<dim>          &ch,
                  TimeScheme                 &scheme,
                  StepHooks                   hooks);

      /** One accepted step from @p t, at most @p to_stop long; returns its
       *  size. Throws std::runtime_error if Newton fails below Minimum time
       *  step. */
      double
      advance(double t, double to_stop) override;

      /** max |phi^{n+1} - phi^n| of the last accepted step, scaled to the
       *  wells. */
      double
      last_change() const override
      {
        return change;
      }
      /** Did the last accepted step use the full Maximum time step? */
      bool
      at_maximum_step() const override;
      double
      last_step() const override
      {
        return last_dt;
      }
      const StepStatistics &
      statistics() const override
      {
        return stats;
      }
      void
      save(CheckpointOut &ar) const override;
      void
      load(CheckpointIn &ar) override;
      void
      restart() override;

    private:
      const PhaseFieldParameters &parameters;
      CahnHilliard<dim>          &ch;
      TimeScheme                 &scheme;
      StepHooks                   hooks;
      StepController              controller;
      StepStatistics              stats;
      double                      energy_before, initial_energy;
      double                      change = 0, last_dt = 0;
      /** Accepted steps since the last mesh adaptation (a large number
       *  before the first): an error estimate whose extrapolation starts
       *  from a state interpolated onto the new mesh measures the transfer,
       *  not the step (docs/numerics.md). */
      unsigned int steps_on_mesh = 1u << 30;
    };
  } // namespace phase_field
} // namespace livebridge
