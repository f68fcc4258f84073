/**
 * @file
 * SUNDIALS IDA as a time integrator of the phase-field core.
 */
#include <deal.II/base/timer.h>
#include <deal.II/sundials/ida.h>

#include <livebridge/phase_field/ida_stepper.h>
#include <livebridge/serialization.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace livebridge
{
  namespace phase_field
  {
    using namespace dealii;

    namespace
    {
      /** The first line of an exception text that names IDA, else its
       *  first non-empty line (deal.II's texts span many lines). */
      std::string
      short_reason(const std::string &what)
      {
        std::string first, line;
        for (std::size_t i = 0; i <= what.size(); ++i)
          if (i == what.size() || what[i] == '\n')
            {
              const auto b = line.find_first_not_of(" \t");
              if (b != std::string::npos)
                {
                  line = line.substr(b);
                  if (first.empty())
                    first = line;
                  if (line.find("IDA") != std::string::npos &&
                      line.find("error") != std::string::npos)
                    return line;
                }
              line.clear();
            }
          else
            line += what[i];
        return first;
      }
    } // namespace

    template <int dim>
    IdaStepper<dim>::IdaStepper(const PhaseFieldParameters &parameters,
                                CahnHilliard<dim>          &ch)
        : parameters(parameters)
        , ch(ch)
        , y(ch.owned_vector())
        , y_dot(ch.owned_vector())
        , next_step(parameters.initial_dt)
        , energy_before(ch.energy())
        , initial_energy(ch.energy())
        , last_residual_time(-1e300)
    {
      y = ch.current_solution();
    }

    template <int dim>
    void
    IdaStepper<dim>::save(CheckpointOut &ar) const
    {
      ar << stats << next_step << change << mean_step << energy_before
         << initial_energy;
    }

    template <int dim>
    void
    IdaStepper<dim>::load(CheckpointIn &ar)
    {
      ar >> stats >> next_step >> change >> mean_step >> energy_before >>
        initial_energy;
      y          = ch.current_solution();
      consistent = false;
    }

    template <int dim>
    double
    IdaStepper<dim>::advance(const double t, const double to_stop)
    {
      using IDA                = SUNDIALS::IDA<Vector>;
      const FreeEnergy &energy = ch.free_energy();
      const double      atol =
        parameters.tolerance * (energy.c_beta() - energy.c_alpha());
      typename IDA::AdditionalData data(t,
                                        t + to_stop,
                                        std::min(next_step, to_stop),
                                        to_stop,
                                        parameters.min_dt,
                                        5,
                                        parameters.max_newton,
                                        0.0,
                                        atol,
                                        parameters.tolerance,
                                        true,
                                        consistent
                                          ? IDA::AdditionalData::none
                                          : IDA::AdditionalData::use_y_diff,
                                        IDA::AdditionalData::none,
                                        parameters.max_newton);
      IDA                          ida(data, ch.communicator());

      const Vector       start    = y;
      unsigned long long attempts = 0, retries = 0;
      last_residual_time          = t;
      ida.reinit_vector           = [this](Vector &v) { v.reinit(y); };
      ida.differential_components = [this]() {
        return ch.differential_components();
      };
      ida.residual = [&](const double  time,
                         const Vector &state,
                         const Vector &rate,
                         Vector       &residual) -> int {
        if (time > last_residual_time)
          ++attempts;
        else if (time < last_residual_time)
          ++retries;
        last_residual_time = time;
        Timer timer;
        try
          {
            ch.dae_residual(state, rate, residual);
          }
        catch (const std::exception &)
          {
            stats.assembly_seconds += timer.wall_time();
            return 1; // recoverable: IDA cuts the step
          }
        stats.assembly_seconds += timer.wall_time();
        return 0;
      };
      ida.setup_jacobian = [&](const double  time,
                               const Vector &state,
                               const Vector &rate,
                               const double  alpha) -> int {
        (void)time;
        Timer timer;
        ch.dae_setup_jacobian(state, rate, alpha);
        stats.assembly_seconds += timer.wall_time();
        return 0;
      };
      ida.solve_with_jacobian =
        [&](const Vector &rhs, Vector &dst, const double) -> int {
        Timer timer;
        try
          {
            stats.linear_iterations += ch.dae_solve_jacobian(rhs, dst);
          }
        catch (const std::exception &)
          {
            stats.solve_seconds += timer.wall_time();
            return 1;
          }
        stats.solve_seconds += timer.wall_time();
        ++stats.newton_iterations;
        return 0;
      };

      try
        {
          ida.solve_dae(y, y_dot);
        }
      catch (const std::exception &e)
        {
          ch.set_state(start, start);
          y = start;
          throw std::runtime_error("SUNDIALS IDA failed: " +
                                   short_reason(e.what()));
        }
      consistent = true;
      // the steps IDA took here, for the first step after the restart
      const unsigned long long accepted = std::max(1ull, attempts);
      next_step                         = to_stop / accepted;
      mean_step                         = next_step;
      stats.steps += accepted;
      stats.rejected_error += retries;

      ch.set_state(y, start);
      change         = ch.max_change() / energy.phase_scale();
      const double F = ch.energy();
      stats.max_energy_increase =
        std::max(stats.max_energy_increase,
                 (F - energy_before) / std::abs(initial_energy));
      energy_before = F;
      return to_stop;
    }

    template class IdaStepper<2>;
    template class IdaStepper<3>;
  } // namespace phase_field
} // namespace livebridge
