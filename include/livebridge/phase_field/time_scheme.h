#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace livebridge
{
  namespace phase_field
  {
    /**
     * Extrapolation of phi to t_{n+1} = t_n + dt from the last accepted
     * states: order 0 phi^n, order 1 the line through phi^n, phi^{n-1}
     * (steps dt1 = t_n - t_{n-1}), order 2 the parabola through phi^n,
     * phi^{n-1}, phi^{n-2} (dt2 = t_{n-1} - t_{n-2}). Newton starts from it;
     * the error estimates compare the new state with it.
     */
    struct Extrapolation
    {
      unsigned int order = 0;
      double       dt = 0, dt1 = 0, dt2 = 0;
    };

    /** d phi/dt ~ a0 phi^{n+1} + a1 phi^n + a2 phi^{n-1}. */
    struct TimeDerivative
    {
      double a0 = 1, a1 = -1, a2 = 0;
    };

    /**
     * Local error of an accepted step: err = |phi^{n+1} - extrapolation|
     * * numerator / denominator (the max over the DoFs of phi, before the
     * scaling to the wells), of order @p order in dt, so the next step
     * scales with (tolerance/err)^(1/(order+1)).
     */
    struct ErrorEstimate
    {
      Extrapolation from;
      double        numerator = 1, denominator = 1;
      unsigned int  order = 1;
    };

    /**
     * A time scheme of the Cahn-Hilliard core: the coefficients of d phi/dt,
     * whether the energy is split, the Newton predictor, the local error
     * estimate and the step-size limits, all from the history of accepted
     * steps it keeps. A rejected step changes nothing (the history holds
     * only accepted steps); the state vectors are restored by
     * CahnHilliard::reject_step(). A new scheme is one class derived from
     * this one plus a name in create_time_scheme().
     */
    class TimeScheme
    {
    public:
      virtual ~TimeScheme() = default;

      /** The name used by Phase field/Time stepping/Scheme. */
      virtual std::string
      name() const = 0;
      /** true: Eyre's convex splitting (concave parts explicit). */
      virtual bool
      splits_energy() const
      {
        return false;
      }
      /** Can the scheme carry the ALE mass factor of moving plates? */
      virtual bool
      supports_moving_plates() const
      {
        return true;
      }
      /** Coefficients of d phi/dt for a step of size @p dt now. */
      virtual TimeDerivative
      time_derivative(double dt) const;
      /** Start of Newton for a step of size @p dt. */
      virtual Extrapolation
      predictor(double dt) const;
      /** Local error estimate of a step of size @p dt just solved; none on
       *  the first step. */
      virtual std::optional<ErrorEstimate>
      error_estimate(double dt) const;
      /**
       * The step to take when the controller proposes @p proposed, its
       * unclipped step is @p full and @p to_stop remains to the next output
       * or end time (@p proposed <= @p to_stop).
       */
      virtual double
      admissible_step(double proposed, double full, double to_stop) const;

      /** Book an accepted step of size @p dt. */
      void
      accept(double dt);

    protected:
      std::array<double, 2> previous = {{0, 0}};
      unsigned long         accepted = 0;
    };

    /** Backward Euler with f' and the wetting term at the new time (the
     *  minimising-movement step); error from the linear extrapolation. */
    class ImplicitEuler : public TimeScheme
    {
    public:
      std::string
      name() const override
      {
        return "implicit";
      }
    };

    /** Backward Euler with Eyre's convex splitting of the energy:
     *  unconditionally energy stable. */
    class ConvexSplitting : public ImplicitEuler
    {
    public:
      std::string
      name() const override
      {
        return "convex splitting";
      }
      bool
      splits_energy() const override
      {
        return true;
      }
    };

    /**
     * Variable-step BDF2 (backward Euler on the first step), its local error
     * by Milne's device against the quadratic extrapolation, the step ratio
     * kept below 2 (zero stability holds below 1 + sqrt 2), and no tiny
     * clipped step before an output time.
     */
    class BDF2 : public TimeScheme
    {
    public:
      std::string
      name() const override
      {
        return "bdf2";
      }
      bool
      supports_moving_plates() const override
      {
        return false;
      }
      TimeDerivative
      time_derivative(double dt) const override;
      Extrapolation
      predictor(double dt) const override;
      std::optional<ErrorEstimate>
      error_estimate(double dt) const override;
      double
      admissible_step(double proposed,
                      double full,
                      double to_stop) const override;
    };

    /** The names of the time schemes, for Phase field/Time stepping/Scheme. */
    std::vector<std::string>
    time_scheme_names();

    /** The scheme of that name (one of time_scheme_names()). */
    std::unique_ptr<TimeScheme>
    create_time_scheme(const std::string &name);
  } // namespace phase_field
} // namespace livebridge
