#pragma once

#include <livebridge/biology.h>

namespace livebridge
{
  /**
   * The paper's cylinder model, eq. (2): the bridge is a cylinder of radius
   * R1 and fixed height b; it gains alpha * 2 pi R1 b lambda per unit time by
   * growth in its rim and loses 2 * 2 pi R1 h v_s to the two films, so
   *   R1(t) = k t + R1(0),  k = alpha lambda - 2 h v_s / b,
   *   R1(0) = sqrt(V0 / (pi b)).
   * With an early spreading phase v_s is piecewise constant and R1(t)
   * piecewise linear. Everything here is closed form. Units: µm, h.
   */
  class CylinderModel
  {
  public:
    CylinderModel(const BiologyParameters &biology,
                  double                   plate_gap,
                  double                   initial_volume);

    /** Thinning velocity k = dR1/dt at time t [µm/h]. */
    double
    k(double t) const;
    /** k for the late (constant) spreading velocity [µm/h]. */
    double
    k_late() const
    {
      return k(biology.early_phase_duration + 1.0);
    }
    /** R1(0) = sqrt(V0/(pi b)) [µm]. */
    double
    initial_radius() const;
    /** R1(t) [µm], eq. (2). */
    double
    radius(double t) const;
    /** Bridge volume pi R1^2 b [µm^3]. */
    double
    volume(double t) const;
    /** Volume grown up to t: int_0^t alpha 2 pi R1 b lambda dt [µm^3]. */
    double
    grown_volume(double t) const;
    /** Volume shed to both films up to t: int_0^t 4 pi R1 h v_s dt [µm^3]. */
    double
    film_volume(double t) const;
    /**
     * First time at which R1 reaches @p rupture_radius, or a negative value
     * if it never does (k >= 0 after the early phase).
     */
    double
    rupture_time(double rupture_radius) const;

    /** b_crit = 2 h v_s / (alpha lambda) for the late v_s [µm]. */
    static double
    critical_gap(const BiologyParameters &biology);
    /**
     * Smallest aggregate radius with k >= 0 at compression ratio C:
     * R0 = h v_s / (alpha lambda (1 - C)) [µm].
     */
    static double
    critical_aggregate_radius(const BiologyParameters &biology, double C);

  private:
    /** int_{t0}^{t1} R1 dt on a piece where R1 is linear. */
    double
    radius_integral(double t0, double t1) const;

    const BiologyParameters biology;
    const double            b;
    const double            V0;
  };
} // namespace livebridge
