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

    /** How a step evaluates f' and the plate term f_w'. */
    enum class EnergyTreatment
    {
      /** f'(phi^{n+1}), f_w'(phi^{n+1}): nonlinear, solved by Newton. */
      implicit,
      /** Eyre's convex splitting: the convex part of f' and the stabilised
       *  f_w' at phi^{n+1}, the concave parts at phi^n. */
      convex_splitting,
      /** f'(phi^n) + S (phi^{n+1} - phi^n) with S half the largest |f''| on
       *  the wells' interval (likewise f_w'): linear, one solve per step,
       *  energy stable for such S (Shen and Yang 2010). */
      linearised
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
      /** How f' and f_w' enter the step. */
      virtual EnergyTreatment
      energy_treatment() const
      {
        return EnergyTreatment::implicit;
      }
      /** true: the flux M grad mu (and the advection) at t_n, so phi^{n+1}
       *  follows from phi^n by a mass-matrix solve (explicit Euler). */
      virtual bool
      explicit_flux() const
      {
        return false;
      }
      /** true: the step's equations are linear in (phi, mu)^{n+1}, so one
       *  Newton iteration (one linear solve) solves them. */
      virtual bool
      is_linear() const
      {
        return false;
      }
      /** Can the scheme carry the ALE mass factor of moving plates? */
      virtual bool
      supports_moving_plates() const
      {
        return true;
      }
      /** true: the scheme is an external integrator with its own step
       *  control (IdaStepper), not a step of the in-house controller. */
      virtual bool
      external_integrator() const
      {
        return false;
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
      /** Forget the accepted steps: the next step is a first step. */
      void
      restart()
      {
        previous = {{0, 0}};
        accepted = 0;
      }

      /** The history of accepted steps (checkpoints). */
      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &previous &accepted;
      }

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
      EnergyTreatment
      energy_treatment() const override
      {
        return EnergyTreatment::convex_splitting;
      }
    };

    /**
     * Forward Euler in phi, the scheme of the explicit phase-field codes:
     * phi^{n+1} = phi^n + dt div(M grad mu^n), then mu^{n+1} from phi^{n+1}.
     * Stable only below dt ~ h^4/(M kappa); beyond it the update grows until
     * Newton reports divergence. The baseline of the stability map.
     */
    class ExplicitEuler : public TimeScheme
    {
    public:
      std::string
      name() const override
      {
        return "explicit euler";
      }
      bool
      explicit_flux() const override
      {
        return true;
      }
      /** The ALE mass term of moving plates is tested with the implicit
       *  flux only. */
      bool
      supports_moving_plates() const override
      {
        return false;
      }
    };

    /**
     * The linearly stabilised semi-implicit step (backward Euler with
     * f'(phi^n) + S (phi^{n+1} - phi^n)): one linear solve per step, no
     * Newton, energy stable for S at least half the largest |f''| (its
     * energy law is on the true free energy).
     */
    class StabilisedLinear : public ImplicitEuler
    {
    public:
      std::string
      name() const override
      {
        return "stabilised linear";
      }
      EnergyTreatment
      energy_treatment() const override
      {
        return EnergyTreatment::linearised;
      }
      bool
      is_linear() const override
      {
        return true;
      }
    };

    /**
     * SUNDIALS IDA: variable-order (1-5), variable-step BDF on the (phi, mu)
     * DAE of the implicit scheme, with its own error control and Newton
     * iteration; IdaStepper runs it. Fixed meshes, closed systems and the
     * smooth free energies only.
     */
    class IdaScheme : public ImplicitEuler
    {
    public:
      std::string
      name() const override
      {
        return "ida";
      }
      bool
      external_integrator() const override
      {
        return true;
      }
      bool
      supports_moving_plates() const override
      {
        return false;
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
