#pragma once

#include <livebridge/phase_field/cahn_hilliard.h>
#include <livebridge/phase_field/parameters.h>
#include <livebridge/phase_field/time_stepper.h>

#include <stdexcept>

namespace livebridge
{
  namespace phase_field
  {
    /**
     * Time integration by SUNDIALS IDA (deal.II's SUNDIALS::IDA wrapper):
     * variable-order (1-5), variable-step BDF on the (phi, mu) DAE of the
     * implicit scheme, with IDA's own error test and modified Newton
     * iteration, the Jacobian assembled and solved by the core's linear
     * solver. One advance() integrates to the next stop (an output or the
     * end time); IDA is restarted there from the consistent (y, y') it
     * reached, with the step it last took. The first advance() computes mu
     * and phi' consistent with the initial phi (IDACalcIC).
     *
     * Error test: IDA's weighted RMS norm of the phi components with
     * relative tolerance Tolerance and absolute tolerance Tolerance x
     * (c_beta - c_alpha); mu (algebraic) is not tested. Minimum time step
     * is IDA's minimum step; Maximum time step is not used. Counters: a
     * residual evaluated at a later time than the one before starts a step
     * attempt, at an earlier time a retry after a failed one (IDA's own
     * counters are not reachable through the wrapper), so "steps" and
     * "rejected" are attempts counted that way.
     */
    template <int dim>
    class IdaStepper : public Stepper
    {
    public:
      using Vector = typename CahnHilliard<dim>::Vector;

      IdaStepper(const PhaseFieldParameters &parameters, CahnHilliard<dim> &ch);

      /** Integrate from @p t over @p to_stop; returns @p to_stop. Throws
       *  std::runtime_error with IDA's reason if it fails. */
      double
      advance(double t, double to_stop) override;
      /** max |phi - phi_before| over the last advance, scaled to the
       *  wells. */
      double
      last_change() const override
      {
        return change;
      }
      /** IDA chooses its own steps: every stop is "at the largest step". */
      bool
      at_maximum_step() const override
      {
        return true;
      }
      /** The mean step IDA took in the last advance. */
      double
      last_step() const override
      {
        return mean_step;
      }
      const StepStatistics &
      statistics() const override
      {
        return stats;
      }
      /** IDA restarts at every advance(): the next step size, the counters
       *  and energies; a resumed run computes a consistent y' anew. */
      void
      save(CheckpointOut &ar) const override;
      void
      load(CheckpointIn &ar) override;
      /** Not supported: IDA integrates a fixed mesh (an input check keeps
       *  Mesh/Coarse levels first at 0 with it). */
      void
      restart() override
      {
        throw std::logic_error("IdaStepper::restart: a fixed mesh");
      }

    private:
      const PhaseFieldParameters &parameters;
      CahnHilliard<dim>          &ch;
      StepStatistics              stats;
      Vector                      y, y_dot;
      bool                        consistent = false;
      double                      next_step, change = 0, mean_step = 0;
      double                      energy_before, initial_energy;
      /** Time of the last residual evaluation (counts the attempts). */
      double last_residual_time;
    };
  } // namespace phase_field
} // namespace livebridge
