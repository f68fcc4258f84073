/**
 * The time schemes of the Cahn-Hilliard core.
 */
#include <livebridge/phase_field/time_scheme.h>

#include <algorithm>
#include <stdexcept>

namespace livebridge
{
  namespace phase_field
  {
    TimeDerivative
    TimeScheme::time_derivative(const double dt) const
    {
      TimeDerivative d;
      d.a0 = 1 / dt;
      d.a1 = -1 / dt;
      d.a2 = 0;
      return d;
    }

    Extrapolation
    TimeScheme::predictor(const double dt) const
    {
      Extrapolation e;
      e.dt = dt;
      if (accepted > 0)
        {
          e.order = 1;
          e.dt1   = previous[0];
        }
      return e;
    }

    std::optional<ErrorEstimate>
    TimeScheme::error_estimate(const double dt) const
    {
      if (accepted == 0)
        return {};
      // the first-order step against the line through the last two states:
      // the local error is the share dt/(dt + dt_old) of the deviation
      ErrorEstimate e;
      e.from.order  = 1;
      e.from.dt     = dt;
      e.from.dt1    = previous[0];
      e.numerator   = dt;
      e.denominator = dt + previous[0];
      e.order       = 1;
      return e;
    }

    double
    TimeScheme::admissible_step(const double proposed,
                                const double,
                                const double) const
    {
      return proposed;
    }

    void
    TimeScheme::accept(const double dt)
    {
      previous[1] = previous[0];
      previous[0] = dt;
      ++accepted;
    }

    TimeDerivative
    BDF2::time_derivative(const double dt) const
    {
      if (accepted == 0)
        return TimeScheme::time_derivative(dt);
      const double   om = dt / previous[0];
      TimeDerivative d;
      d.a0 = (1 + 2 * om) / ((1 + om) * dt);
      d.a1 = -(1 + om) / dt;
      d.a2 = om * om / ((1 + om) * dt);
      return d;
    }

    Extrapolation
    BDF2::predictor(const double dt) const
    {
      Extrapolation e = TimeScheme::predictor(dt);
      if (accepted > 1)
        {
          e.order = 2;
          e.dt2   = previous[1];
        }
      return e;
    }

    std::optional<ErrorEstimate>
    BDF2::error_estimate(const double dt) const
    {
      if (accepted < 2)
        return TimeScheme::error_estimate(dt);
      // Milne's device: local error = (phi - phi_pred) cc/(cc + cp) with the
      // BDF2 error constant cc (omega = dt/dt_old) and that of the quadratic
      // extrapolation cp, both in units of the third time derivative of phi
      const double dt1 = previous[0], dt2 = previous[1];
      const double om = dt / dt1;
      const double cc =
        dt * dt * dt * (1 + om) * (1 + om) / (6 * om * (1 + 2 * om));
      const double  cp = dt * (dt + dt1) * (dt + dt1 + dt2) / 6;
      ErrorEstimate e;
      e.from.order  = 2;
      e.from.dt     = dt;
      e.from.dt1    = dt1;
      e.from.dt2    = dt2;
      e.numerator   = cc;
      e.denominator = cc + cp;
      e.order       = 2;
      return e;
    }

    double
    BDF2::admissible_step(const double proposed,
                          const double full,
                          const double to_stop) const
    {
      // no tiny clipped step before an output time (two equal steps
      // instead), and at most twice the last step
      double dt = proposed;
      if (to_stop > full * (1 + 1e-12) && to_stop < 2 * full)
        dt = to_stop / 2;
      if (accepted > 0)
        dt = std::min(dt, 2 * previous[0]);
      return dt;
    }

    std::vector<std::string>
    time_scheme_names()
    {
      return {"implicit",
              "convex splitting",
              "bdf2",
              "explicit euler",
              "stabilised linear",
              "ida"};
    }

    std::unique_ptr<TimeScheme>
    create_time_scheme(const std::string &name)
    {
      if (name == "implicit")
        return std::make_unique<ImplicitEuler>();
      if (name == "convex splitting")
        return std::make_unique<ConvexSplitting>();
      if (name == "bdf2")
        return std::make_unique<BDF2>();
      if (name == "explicit euler")
        return std::make_unique<ExplicitEuler>();
      if (name == "stabilised linear")
        return std::make_unique<StabilisedLinear>();
      if (name == "ida")
        return std::make_unique<IdaScheme>();
      throw std::invalid_argument("unknown time scheme '" + name + "'");
    }
  } // namespace phase_field
} // namespace livebridge
