#include <deal.II/base/numbers.h>
#include <deal.II/base/timer.h>
#include <deal.II/lac/vector.h>
#include <deal.II/sundials/arkode.h>

#include <arkode/arkode_arkstep.h>

#include <livebridge/observables.h>
#include <livebridge/profile_output.h>
#include <livebridge/quasistatic_model.h>
#include <livebridge/scene_driver.h>

#include <cmath>

namespace livebridge
{
  using dealii::numbers::PI;

  QuasistaticBridge::QuasistaticBridge(const BiologyParameters &biology,
                                       const double             plate_gap,
                                       const double             contact_angle)
      : biology(biology)
      , young_laplace(plate_gap, contact_angle)
  {
  }

  const BridgeProfile &
  QuasistaticBridge::shape(const double V) const
  {
    if (have_shape && std::abs(last_shape.volume - V) <= 1e-14 * V)
      return last_shape;
    if (have_shape)
      {
        try
          {
            last_shape = young_laplace.solve_for_volume(V, last_shape);
            return last_shape;
          }
        catch (const std::exception &)
          {
          } // fall back to the continuation from the cylinder
      }
    last_shape = young_laplace.solve_for_volume(V);
    have_shape = true;
    return last_shape;
  }

  const StabilityLimit &
  QuasistaticBridge::stability_limit(const double V_start) const
  {
    if (!have_limit)
      {
        limit      = young_laplace.stability_limit(shape(V_start));
        have_limit = true;
      }
    return limit;
  }

  std::pair<double, double>
  QuasistaticBridge::growth_and_loss(const double t, const double V) const
  {
    // Below the stability limit there is no stable shape: the rates are
    // continued at the limit, which only serves to locate the crossing.
    const double         V_eval = have_limit ? std::max(V, limit.volume) : V;
    const BridgeProfile &p      = shape(V_eval);
    return {biology.growth_rate() * biology.proliferation_depth * p.free_area,
            4.0 * PI * p.contact_radius * biology.film_thickness *
              biology.spreading_velocity_at(t)};
  }

  double
  QuasistaticBridge::volume_rate(const double t, const double V) const
  {
    const auto [growth, loss] = growth_and_loss(t, V);
    return growth - loss;
  }

  namespace
  {
    using VectorType = dealii::Vector<double>;

    /**
     * ARKODE (explicit adaptive Runge-Kutta) on y = (V, int growth, V_film)
     * over [t0, t1], calling @p output at every multiple of @p period.
     * Returns the number of steps.
     */
    long
    integrate(
      const QuasistaticBridge                                       &model,
      VectorType                                                    &y,
      const double                                                   t0,
      const double                                                   t1,
      const double                                                   period,
      const std::function<void(double, const VectorType &, double)> &output)
    {
      if (t1 <= t0)
        return 0;
      dealii::SUNDIALS::ARKode<VectorType> ode(
        dealii::SUNDIALS::ARKode<VectorType>::AdditionalData(t0,
                                                             t1,
                                                             std::min(1e-2,
                                                                      t1 - t0),
                                                             period,
                                                             1e-10,
                                                             5,
                                                             10,
                                                             false,
                                                             false,
                                                             false,
                                                             1e-7,
                                                             1e-11));
      ode.explicit_function =
        [&model](const double t, const VectorType &u, VectorType &f) {
          const auto [growth, loss] = model.growth_and_loss(t, u[0]);
          f[0]                      = growth - loss;
          f[1]                      = growth;
          f[2]                      = loss;
          return 0;
        };
      if (output)
        ode.output_step =
          [&](const double t, const VectorType &u, const unsigned int step) {
            double h = 0;
            ARKStepGetLastStep(ode.get_arkode_memory(), &h);
            if (step > 0)
              output(t, u, h);
          };
      ode.solve_ode(y);
      long n = 0;
      ARKStepGetNumSteps(ode.get_arkode_memory(), &n);
      return n;
    }

    /** y at t1 from (t0, y), no output. */
    VectorType
    integrate(const QuasistaticBridge &model,
              const VectorType        &y,
              const double             t0,
              const double             t1)
    {
      VectorType u = y;
      integrate(model, u, t0, t1, t1 - t0, {});
      return u;
    }
  } // namespace

  RunResult
  run_quasistatic_model(const SceneParameters &parameters,
                        const std::string     &output_directory)
  {
    dealii::Timer       timer;
    const auto         &bio   = parameters.biology;
    const double        b     = parameters.geometry.plate_gap();
    const double        V0    = parameters.geometry.initial_volume();
    const double        sigma = parameters.mechanics.surface_tension;
    const double        theta = parameters.mechanics.contact_angle();
    QuasistaticBridge   model(bio, b, theta);
    TimeSeriesWriter    series(output_directory + "/timeseries.csv");
    ProfileSeriesWriter profiles(output_directory);

    const double V_min       = model.stability_limit(V0).volume;
    const double r_contact_0 = model.shape(V0).contact_radius;

    RunResult  result;
    VectorType y(3);
    y[0]                 = V0;
    double     last_step = 0.0;
    const auto record    = [&](const double t) {
      const BridgeProfile &p = model.shape(std::max(y[0], V_min));
      ObservableRecord     r;
      r.t_h                 = t;
      r.R1_um               = p.R1;
      r.R_neck_um           = p.neck_radius;
      r.R2_um               = signed_meniscus_radius(p.contour(), p.R1);
      r.r_contact_top_um    = p.contact_radius;
      r.r_contact_bottom_um = p.contact_radius;
      r.R_film_top_um       = r_contact_0 + bio.spreading_distance(t);
      r.R_film_bottom_um    = r.R_film_top_um;
      r.V_bridge_um3        = y[0];
      r.V_film_um3          = y[2];
      r.energy = sigma * (p.free_area - std::cos(theta) * 2.0 * PI *
                                          p.contact_radius * p.contact_radius);
      r.dt_h = series.records().empty() ? 0.0 : t - series.records().back().t_h;
      r.wall_s = timer.wall_time();
      series.append(r);
      profiles.write(t, p);
      result.max_mass_balance_error =
        std::max(result.max_mass_balance_error,
                 std::abs(y[0] + y[2] - V0 - y[1]) / V0);
    };

    if (V0 < V_min)
      {
        result.ruptured  = true;
        result.t_rupture = 0.0;
        record(0.0);
      }
    else
      {
        record(0.0);
        // One ARKODE run over the whole interval; at each output time either
        // record the state or, once V has fallen below V_min, locate the
        // crossing by bisection on fresh integrations from the last output
        // (the rates are continued at V_min beyond it, so the solver itself
        // is not disturbed).
        double     t_last = 0.0;
        VectorType y_last = y;
        const auto output =
          [&](const double t, const VectorType &u, const double step) {
            last_step = step;
            if (result.ruptured)
              return;
            if (u[0] >= V_min)
              {
                y      = u;
                t_last = t;
                y_last = u;
                record(t);
                return;
              }
            double lo = t_last, hi = t;
            while (hi - lo > 1e-9 * std::max(1.0, hi))
              {
                const double mid = 0.5 * (lo + hi);
                (integrate(model, y_last, t_last, mid)[0] < V_min ? hi : lo) =
                  mid;
              }
            y                = integrate(model, y_last, t_last, hi);
            result.ruptured  = true;
            result.t_rupture = hi;
            record(hi);
          };
        VectorType u = y;
        result.steps = integrate(model,
                                 u,
                                 0.0,
                                 parameters.time.end_time,
                                 parameters.output.interval,
                                 output);
      }
    write_summary(parameters,
                  series.records(),
                  result,
                  timer.wall_time(),
                  output_directory);
    return result;
  }
} // namespace livebridge
