#include <deal.II/base/numbers.h>
#include <deal.II/base/timer.h>
#include <deal.II/lac/vector.h>
#include <deal.II/sundials/arkode.h>

#include <arkode/arkode_arkstep.h>

#include <livebridge/observables.h>
#include <livebridge/profile_output.h>
#include <livebridge/quasistatic_model.h>
#include <livebridge/run_control.h>
#include <livebridge/scene_driver.h>

#include <cmath>

namespace livebridge
{
  using dealii::numbers::PI;

  QuasistaticBridge::QuasistaticBridge(const BiologyParameters &biology,
                                       const double             plate_gap,
                                       const double             contact_angle,
                                       const double separation_speed,
                                       const bool   films)
      : biology(biology)
      , young_laplace(plate_gap, contact_angle)
      , v(separation_speed)
      , films(films)
  {
  }

  BridgeProfile
  scaled(const BridgeProfile &p, const double s)
  {
    if (s == 1)
      return p;
    BridgeProfile q  = p;
    q.R1             = s * p.R1;
    q.P              = p.P / s;
    q.L              = s * p.L;
    q.volume         = s * s * s * p.volume;
    q.free_area      = s * s * p.free_area;
    q.contact_radius = s * p.contact_radius;
    q.neck_radius    = s * p.neck_radius;
    for (auto *x : {&q.r, &q.z})
      for (double &value : *x)
        value *= s;
    return q;
  }

  double
  QuasistaticBridge::scale(const double t) const
  {
    return plate_gap(t) / young_laplace.plate_gap();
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

  bool
  QuasistaticBridge::beyond_antisymmetric_limit(const double V) const
  {
    return !(young_laplace.antisymmetric_indicator(shape(V)) > 0);
  }

  const StabilityLimit &
  QuasistaticBridge::stability_limit(const double V_start) const
  {
    if (!have_limit)
      {
        bool beyond = false;
        try
          {
            beyond = beyond_antisymmetric_limit(V_start);
          }
        catch (const std::runtime_error &)
          {
          } // no equilibrium of V_start: see below
        if (beyond)
          throw std::runtime_error(
            "quasistatic: the start volume is beyond the stability limit");
        // Below the fold where the stable branch ends there is no bridge of
        // V_start: march down from a larger volume (the start then lies
        // below the limit found, and the bridge ruptures at once).
        double V = V_start;
        for (unsigned int attempt = 0;; ++attempt)
          try
            {
              limit = young_laplace.stability_limit(shape(V));
              break;
            }
          catch (const std::runtime_error &)
            {
              if (attempt == 8)
                throw;
              V *= 1.25;
            }
        if (V > V_start && !(V_start < limit.volume))
          throw std::runtime_error("quasistatic: no equilibrium of the start "
                                   "volume, though above the stability "
                                   "limit");
        have_limit = true;
      }
    return limit;
  }

  BridgeProfile
  QuasistaticBridge::shape(const double t, const double V) const
  {
    const double s = scale(t);
    return scaled(shape(V / (s * s * s)), s);
  }

  double
  QuasistaticBridge::minimum_volume(const double t) const
  {
    const double s = scale(t);
    return limit.volume * s * s * s;
  }

  std::pair<double, double>
  QuasistaticBridge::growth_and_loss(const double t, const double V) const
  {
    return growth_and_loss(t, V, biology.spreading_velocity_at(t));
  }

  std::pair<double, double>
  QuasistaticBridge::growth_and_loss(const double t,
                                     const double V,
                                     const double v_s) const
  {
    // Below the stability limit there is no stable shape: the rates are
    // continued at the limit, which only serves to locate the crossing.
    // Shapes are solved at the initial gap and scaled by s = b(t)/b0.
    const double s         = scale(t);
    const double V_b0      = V / (s * s * s);
    const double V_eval    = have_limit ? std::max(V_b0, limit.volume) : V_b0;
    const BridgeProfile &p = shape(V_eval);
    return {biology.growth ? biology.growth_rate() *
                               biology.proliferation_depth * p.free_area * s * s
                           : 0.0,
            films
              ? 4.0 * PI * p.contact_radius * s * biology.film_thickness * v_s
              : 0.0};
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

    using Output = std::function<void(double, const VectorType &, double)>;

    /**
     * ARKODE (explicit adaptive Runge-Kutta) on y = (V, int growth, V_film)
     * over [t0, t1] with the spreading velocity v_s, calling @p output at
     * t0 + every multiple of @p period. Returns the number of steps.
     */
    long
    integrate_smooth(const QuasistaticBridge &model,
                     VectorType              &y,
                     const double             t0,
                     const double             t1,
                     const double             period,
                     const double             v_s,
                     const Output            &output)
    {
      if (t1 <= t0)
        return 0;
      // y is a few volumes of 1e4-1e8 um^3: a relative tolerance of 1e-9
      // keeps the integration error far below what the outputs print
      dealii::SUNDIALS::ARKode<VectorType>::AdditionalData settings(
        t0, t1, std::min(1e-2, t1 - t0), period, 1e-10);
      settings.absolute_tolerance = 1e-6;
      settings.relative_tolerance = 1e-9;
      dealii::SUNDIALS::ARKode<VectorType> ode(settings);
      ode.explicit_function =
        [&model, v_s](const double t, const VectorType &u, VectorType &f) {
          const auto [growth, loss] = model.growth_and_loss(t, u[0], v_s);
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

    /**
     * y over [t0, t1] (t0 = 0 or a multiple of @p period), calling @p output
     * at every multiple of @p period. v_s jumps at the end T of the early
     * spreading phase: if T lies inside, each side is a separate ARKODE run
     * with its own constant v_s, and outputs stay on the multiples (one run
     * across the jump loses 2e-3 µm of R1 at 90°: ARKODE steps over it).
     */
    long
    integrate(const QuasistaticBridge &model,
              const BiologyParameters &bio,
              VectorType              &y,
              const double             t0,
              const double             t1,
              const double             period,
              const Output            &output)
    {
      const double T   = bio.early_phase_duration;
      const double tol = 1e-9 * std::max(1.0, t1);
      if (!(T > t0 + tol && T < t1 - tol))
        return integrate_smooth(model,
                                y,
                                t0,
                                t1,
                                period,
                                bio.spreading_velocity_at(0.5 * (t0 + t1)),
                                output);
      const double early = bio.early_spreading_velocity,
                   late  = bio.spreading_velocity;
      long n             = 0;
      if (!output)
        {
          n += integrate_smooth(model, y, t0, T, T - t0, early, {});
          return n + integrate_smooth(model, y, T, t1, t1 - T, late, {});
        }
      // the last output time m <= T and the next one after it
      const double m    = std::floor((T + tol) / period) * period;
      const double next = m + period;
      if (m > t0 + tol)
        n += integrate_smooth(model, y, t0, m, period, early, output);
      const double from = std::max(m, t0);
      if (T > from + tol)
        n += integrate_smooth(model, y, from, T, T - from, early, {});
      if (next < t1 - tol)
        {
          n += integrate_smooth(model, y, T, next, next - T, late, output);
          n += integrate_smooth(model, y, next, t1, period, late, output);
        }
      else
        n += integrate_smooth(model, y, T, t1, t1 - T, late, output);
      return n;
    }

    /** y at t1 from (t0, y), no output. */
    VectorType
    integrate(const QuasistaticBridge &model,
              const BiologyParameters &bio,
              const VectorType        &y,
              const double             t0,
              const double             t1)
    {
      VectorType u = y;
      integrate(model, bio, u, t0, t1, t1 - t0, {});
      return u;
    }
  } // namespace

  RunResult
  run_quasistatic_model(const SceneParameters &parameters,
                        const std::string     &output_directory)
  {
    dealii::Timer       timer;
    const auto         &bio       = parameters.biology;
    const double        b         = parameters.geometry.plate_gap();
    const double        v         = parameters.geometry.plate_separation_speed;
    const bool          films     = parameters.film.active;
    const double        V0        = initial_tissue_volume(parameters);
    const double        sigma     = parameters.mechanics.surface_tension;
    const double        theta     = parameters.mechanics.contact_angle();
    const double        R_rupture = parameters.model.rupture_radius;
    QuasistaticBridge   model(bio, b, theta, v, films);
    TimeSeriesWriter    series(output_directory + "/timeseries.csv");
    ProfileSeriesWriter profiles(output_directory);

    // A bridge that starts beyond the antisymmetric limit (a cylinder with
    // b > pi R, say) ruptures at once; V_min is then not needed.
    // A start volume with no equilibrium at all (below the fold of the
    // stable branch) is left to the stability limit, found from larger
    // volumes.
    bool stable_start = true;
    try
      {
        stable_start = !model.beyond_antisymmetric_limit(V0);
      }
    catch (const std::runtime_error &)
      {
      }
    if (stable_start)
      model.stability_limit(V0);
    const double r_contact_0 =
      model.shape(stable_start ? std::max(V0, model.minimum_volume(0.0)) : V0)
        .contact_radius;
    // No stable bridge of volume V at b(t), or its neck is down to the
    // rupture radius.
    const auto broken = [&](const double t, const double V) {
      if (!stable_start || V < model.minimum_volume(t))
        return true;
      return R_rupture > 0 && model.shape(t, V).neck_radius <= R_rupture;
    };

    RunResult  result;
    VectorType y(3);
    y[0]                 = V0;
    double     last_step = 0.0;
    const auto record    = [&](const double t) {
      const BridgeProfile p =
        model.shape(t, std::max(y[0], model.minimum_volume(t)));
      ObservableRecord r;
      r.t_h                 = t;
      r.R1_um               = p.R1;
      r.R_neck_um           = p.neck_radius;
      r.R2_um               = signed_meniscus_radius(p.contour(), p.R1);
      r.r_contact_top_um    = p.contact_radius;
      r.r_contact_bottom_um = p.contact_radius;
      if (films)
        {
          r.R_film_top_um    = r_contact_0 + bio.spreading_distance(t);
          r.R_film_bottom_um = r.R_film_top_um;
          r.V_film_um3       = y[2];
        }
      r.V_bridge_um3 = y[0];
      r.V_tissue_um3 = y[0];
      r.energy       = sigma * (p.free_area - std::cos(theta) * 2.0 * PI *
                                          p.contact_radius * p.contact_radius);
      r.dt_h = series.records().empty() ? 0.0 : t - series.records().back().t_h;
      r.wall_s = timer.wall_time();
      series.append(r);
      profiles.write(t, p);
      result.max_mass_balance_error =
        std::max(result.max_mass_balance_error,
                 std::abs(y[0] + y[2] - V0 - y[1]) / V0);
    };
    const auto rupture = [&](const double t) {
      result.ruptured  = true;
      result.t_rupture = t;
      if (v > 0)
        result.tearing_gap_ratio = model.plate_gap(t) / b;
      record(t);
    };

    if (broken(0.0, V0))
      rupture(0.0);
    else
      {
        record(0.0);
        // ARKODE over the whole interval (split only where v_s jumps); at
        // each output time either record the state or, once the bridge is
        // broken (V below V_min(b), or the neck down to the rupture radius),
        // locate the crossing by bisection on fresh integrations from the
        // last output (the rates are continued at V_min beyond it, so the
        // solver itself is not disturbed).
        double     t_last = 0.0;
        VectorType y_last = y;
        const auto output =
          [&](const double t, const VectorType &u, const double step) {
            stop_if_interrupted();
            last_step = step;
            if (result.ruptured)
              return;
            if (!broken(t, u[0]))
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
                (broken(mid, integrate(model, bio, y_last, t_last, mid)[0])
                   ? hi
                   : lo)         = mid;
              }
            y = integrate(model, bio, y_last, t_last, hi);
            rupture(hi);
          };
        VectorType u = y;
        try
          {
            result.steps = integrate(model,
                                     bio,
                                     u,
                                     0.0,
                                     parameters.time.end_time,
                                     parameters.output.interval,
                                     output);
          }
        catch (const RunInterrupted &e)
          {
            result.interrupt_signal = e.signal;
            result.failure_reason =
              std::string(e.what()) +
              " at t = " + format_number(series.records().back().t_h) + " h";
          }
      }
    write_summary(parameters,
                  series.records(),
                  result,
                  timer.wall_time(),
                  output_directory);
    return result;
  }
} // namespace livebridge
