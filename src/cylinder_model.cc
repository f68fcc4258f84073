#include <deal.II/base/numbers.h>

#include <livebridge/cylinder_model.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace livebridge
{
  using dealii::numbers::PI;

  CylinderModel::CylinderModel(const BiologyParameters &biology,
                               const double             plate_gap,
                               const double             initial_volume,
                               const double             separation_speed,
                               const bool               films)
      : biology(biology)
      , b(plate_gap)
      , V0(initial_volume)
      , v(separation_speed)
      , films(films)
      , g(biology.growth ? biology.growth_rate() * biology.proliferation_depth
                         : 0.0)
  {
    const double T = biology.early_phase_duration;
    pieces[0]      = {
           0.0, initial_radius(), b, biology.spreading_velocity_at(0.0), 0.0, 0.0};
    pieces[1]     = pieces[0];
    pieces[1].v_s = biology.spreading_velocity;
    if (v > 0 && T > 0)
      {
        const auto [R, int_R, int_Rb] = on_piece(pieces[0], T);
        pieces[1]                     = {T,
                                         R,
                                         plate_gap + v * T,
                                         biology.spreading_velocity,
                                         2.0 * PI * g * int_Rb,
                     films ? 4.0 * PI * biology.film_thickness * pieces[0].v_s *
                               int_R
                                               : 0.0};
      }
  }

  double
  CylinderModel::rate(const double v_s, const double gap) const
  {
    return g - (films ? 2.0 * biology.film_thickness * v_s / gap : 0.0);
  }

  double
  CylinderModel::k(const double t) const
  {
    const double k_fixed = rate(biology.spreading_velocity_at(t), b);
    if (v == 0)
      return k_fixed;
    const double gap = plate_gap(t);
    return rate(biology.spreading_velocity_at(t), gap) -
           radius(t) * v / (2.0 * gap);
  }

  double
  CylinderModel::k_late() const
  {
    return rate(biology.spreading_velocity, b);
  }

  double
  CylinderModel::plate_gap(const double t) const
  {
    return b + v * t;
  }

  double
  CylinderModel::initial_radius() const
  {
    return std::sqrt(V0 / (PI * b));
  }

  const CylinderModel::Piece &
  CylinderModel::piece(const double t) const
  {
    return t < biology.early_phase_duration ? pieces[0] : pieces[1];
  }

  std::array<double, 3>
  CylinderModel::on_piece(const Piece &p, const double tau) const
  {
    // u = sqrt(b): the closed forms are polynomials in u over the piece,
    // written with u - u0 = v tau / (u + u0) so that v cancels exactly.
    const double u0 = std::sqrt(p.b), gap = p.b + v * tau, u = std::sqrt(gap);
    const double s  = u + u0;
    const double S1 = gap + u * u0 + p.b; // u^2 + u u0 + u0^2
    const double F  = films ? 4.0 * biology.film_thickness * p.v_s : 0.0;
    const double t2 = tau * tau / (s * s);
    const double R =
      (p.R * u0 + 2.0 / 3.0 * g * tau * S1 / s - F * tau / s) / u;
    const double int_R = 2.0 * p.R * u0 * tau / s +
                         2.0 / 3.0 * g * (0.5 * tau * tau + p.b * t2) - F * t2;
    const double int_Rb = 2.0 / 3.0 * p.R * u0 * tau * S1 / s +
                          2.0 / 9.0 * g * S1 * S1 * t2 -
                          F / 6.0 * (3.0 * gap + 2.0 * u * u0 + p.b) * t2;
    return {R, int_R, int_Rb};
  }

  double
  CylinderModel::radius(const double t) const
  {
    if (v > 0)
      {
        const Piece &p = piece(t);
        return on_piece(p, t - p.t0)[0];
      }
    const double T = biology.early_phase_duration;
    return initial_radius() + k(0.0) * std::min(t, T) +
           k_late() * std::max(0.0, t - T);
  }

  double
  CylinderModel::volume(const double t) const
  {
    const double R = radius(t);
    return PI * R * R * plate_gap(t);
  }

  double
  CylinderModel::radius_integral(const double t0, const double t1) const
  {
    return 0.5 * (radius(t0) + radius(t1)) * (t1 - t0);
  }

  double
  CylinderModel::grown_volume(const double t) const
  {
    if (!biology.growth)
      return 0.0;
    if (v > 0)
      {
        const Piece &p = piece(t);
        return p.grown + 2.0 * PI * g * on_piece(p, t - p.t0)[2];
      }
    // R1 is linear on [0, T] and on [T, t]: integrate piece by piece.
    const double t_early = std::min(t, biology.early_phase_duration);
    return biology.growth_rate() * 2.0 * PI * b * biology.proliferation_depth *
           (radius_integral(0.0, t_early) + radius_integral(t_early, t));
  }

  double
  CylinderModel::film_volume(const double t) const
  {
    if (!films)
      return 0.0;
    if (v > 0)
      {
        const Piece &p = piece(t);
        return p.shed + 4.0 * PI * biology.film_thickness * p.v_s *
                          on_piece(p, t - p.t0)[1];
      }
    const double T       = biology.early_phase_duration;
    const double t_early = std::min(t, T);
    return 4.0 * PI * biology.film_thickness *
           (biology.early_spreading_velocity * radius_integral(0.0, t_early) +
            biology.spreading_velocity *
              radius_integral(t_early, std::max(t, t_early)));
  }

  double
  CylinderModel::rupture_on_piece(const Piece &p,
                                  const double tau_end,
                                  const double rupture_radius) const
  {
    if (p.R <= rupture_radius)
      return 0.0;
    const double u0 = std::sqrt(p.b);
    const double F  = films ? 4.0 * biology.film_thickness * p.v_s : 0.0;
    if (g == 0)
      {
        // R1 sqrt(b) falls linearly in sqrt(b): u - u0 = u0 (R - R_r) v /
        // (F + R_r v) where R1 = R_r
        const double denominator = F + rupture_radius * v;
        if (!(denominator > 0))
          return -1.0;
        const double du = u0 * (p.R - rupture_radius) * v / denominator;
        const double tau =
          u0 * (p.R - rupture_radius) * (2.0 * u0 + du) / denominator;
        return tau <= tau_end ? tau : -1.0;
      }
    // sqrt(b) (R1 - R_r) is convex in sqrt(b): it falls until b reaches
    // (F + R_r v) / (2 alpha lambda) and rises after, so the first crossing
    // lies before that gap, where R1 - R_r changes sign once.
    const double tau_hi =
      std::min(tau_end, ((F + rupture_radius * v) / (2.0 * g) - p.b) / v);
    if (!(tau_hi > 0) || on_piece(p, tau_hi)[0] > rupture_radius)
      return -1.0;
    double lo = 0.0, hi = tau_hi;
    while (hi - lo > 1e-14 * std::max(1.0, hi))
      {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi)
          break;
        (on_piece(p, mid)[0] <= rupture_radius ? hi : lo) = mid;
      }
    return hi;
  }

  double
  CylinderModel::rupture_time(const double rupture_radius) const
  {
    const double T  = biology.early_phase_duration;
    const double R0 = initial_radius();
    if (R0 <= rupture_radius)
      return 0.0;
    if (v > 0)
      {
        if (T > 0)
          {
            const double tau = rupture_on_piece(pieces[0], T, rupture_radius);
            if (tau >= 0)
              return tau;
          }
        const double tau =
          rupture_on_piece(pieces[1],
                           std::numeric_limits<double>::infinity(),
                           rupture_radius);
        return tau >= 0 ? pieces[1].t0 + tau : -1.0;
      }
    if (T > 0.0 && k(0.0) < 0.0 && R0 + k(0.0) * T <= rupture_radius)
      return (rupture_radius - R0) / k(0.0);
    if (k_late() >= 0.0)
      return -1.0;
    const double R_T = radius(T);
    if (R_T <= rupture_radius) // only possible with k(0) < 0, handled above
      return T;
    return T + (rupture_radius - R_T) / k_late();
  }

  double
  CylinderModel::critical_gap(const BiologyParameters &biology)
  {
    return 2.0 * biology.film_thickness * biology.spreading_velocity /
           (biology.growth_rate() * biology.proliferation_depth);
  }

  double
  CylinderModel::critical_aggregate_radius(const BiologyParameters &biology,
                                           const double             C)
  {
    return biology.film_thickness * biology.spreading_velocity /
           (biology.growth_rate() * biology.proliferation_depth * (1.0 - C));
  }
} // namespace livebridge
