#include <deal.II/base/numbers.h>

#include <livebridge/cylinder_model.h>

#include <algorithm>
#include <cmath>

namespace livebridge
{
  using dealii::numbers::PI;

  CylinderModel::CylinderModel(const BiologyParameters &biology,
                               const double             plate_gap,
                               const double             initial_volume)
      : biology(biology)
      , b(plate_gap)
      , V0(initial_volume)
  {
  }

  double
  CylinderModel::k(const double t) const
  {
    return biology.growth_rate() * biology.proliferation_depth -
           2.0 * biology.film_thickness * biology.spreading_velocity_at(t) / b;
  }

  double
  CylinderModel::initial_radius() const
  {
    return std::sqrt(V0 / (PI * b));
  }

  double
  CylinderModel::radius(const double t) const
  {
    const double T = biology.early_phase_duration;
    return initial_radius() + k(0.0) * std::min(t, T) +
           k_late() * std::max(0.0, t - T);
  }

  double
  CylinderModel::volume(const double t) const
  {
    const double R = radius(t);
    return PI * R * R * b;
  }

  double
  CylinderModel::radius_integral(const double t0, const double t1) const
  {
    return 0.5 * (radius(t0) + radius(t1)) * (t1 - t0);
  }

  double
  CylinderModel::grown_volume(const double t) const
  {
    // R1 is linear on [0, T] and on [T, t]: integrate piece by piece.
    const double t_early = std::min(t, biology.early_phase_duration);
    return biology.growth_rate() * 2.0 * PI * b * biology.proliferation_depth *
           (radius_integral(0.0, t_early) + radius_integral(t_early, t));
  }

  double
  CylinderModel::film_volume(const double t) const
  {
    const double T       = biology.early_phase_duration;
    const double t_early = std::min(t, T);
    return 4.0 * PI * biology.film_thickness *
           (biology.early_spreading_velocity * radius_integral(0.0, t_early) +
            biology.spreading_velocity *
              radius_integral(t_early, std::max(t, t_early)));
  }

  double
  CylinderModel::rupture_time(const double rupture_radius) const
  {
    const double T  = biology.early_phase_duration;
    const double R0 = initial_radius();
    if (R0 <= rupture_radius)
      return 0.0;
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
