#pragma once

#include <livebridge/biology.h>
#include <livebridge/young_laplace.h>

namespace livebridge
{
  /**
   * The quasi-static level: the bridge is at each instant the Young-Laplace
   * bridge of its current volume V at gap b(t) and angle theta, and V follows
   *   dV/dt = alpha lambda A_free(V, b) - 2 * 2 pi r_c(V, b) h v_s(t),
   * growth in a rim of depth lambda under the free surface and loss through
   * the two feet into the films (either term can be switched off). It
   * ruptures when V falls below the stability limit V_min(b(t), theta). For
   * theta = 90° it is the cylinder model. Units: µm, h.
   *
   * Plates that move apart (b(t) = b0 + v t): without gravity a capillary
   * bridge has no length scale of its own, so the bridge of volume V at gap
   * b is the bridge of volume V (b0/b)^3 at gap b0 scaled by b/b0, and
   * V_min(b) = V_min(b0) (b/b0)^3. All shapes are solved at b0.
   */
  class QuasistaticBridge
  {
  public:
    /**
     * @param separation_speed v [µm/h], >= 0
     * @param films the films on both plates (Film/Active); growth is
     *        biology.growth
     */
    QuasistaticBridge(const BiologyParameters &biology,
                      double                   plate_gap,
                      double                   contact_angle,
                      double                   separation_speed = 0.0,
                      bool                     films            = true);

    /** Plate gap b(t) = b0 + v t [µm]. */
    double
    plate_gap(double t) const
    {
      return young_laplace.plate_gap() + v * t;
    }

    /** Right-hand side of the volume balance at time t and volume V. */
    double
    volume_rate(double t, double V) const;
    /** Growth rate alpha lambda A_free and film loss 4 pi r_c h v_s. */
    std::pair<double, double>
    growth_and_loss(double t, double V) const;
    /** The same with the spreading velocity @p v_s [µm/h] given. */
    std::pair<double, double>
    growth_and_loss(double t, double V, double v_s) const;

    /** Equilibrium shape of volume V at the initial gap b0 (warm-started
     *  from the last one). */
    const BridgeProfile &
    shape(double V) const;
    /** Equilibrium shape of volume V at the gap b(t). */
    BridgeProfile
    shape(double t, double V) const;

    /** Whether the bridge of volume V at b0 is past the antisymmetric
     *  stability limit (the Jacobi field's Robin residual is <= 0), like a
     *  cylinder with b > pi R: it has no stable neighbours to walk from. */
    bool
    beyond_antisymmetric_limit(double V) const;
    /** Stability limit of the family at the initial gap b0 (computed on
     *  first use, from the stable bridge of volume @p V_start). */
    const StabilityLimit &
    stability_limit(double V_start) const;
    /** V_min(b(t)) = V_min(b0) (b(t)/b0)^3; needs stability_limit(). */
    double
    minimum_volume(double t) const;

    const YoungLaplaceBridge &
    bridge() const
    {
      return young_laplace;
    }

  private:
    /** b(t)/b0. */
    double
    scale(double t) const;

    const BiologyParameters  biology;
    const YoungLaplaceBridge young_laplace;
    const double             v;
    const bool               films;
    mutable BridgeProfile    last_shape;
    mutable bool             have_shape = false;
    mutable StabilityLimit   limit;
    mutable bool             have_limit = false;
  };

  /** @p p scaled by @p s: lengths times s, volume s^3, area s^2. */
  BridgeProfile
  scaled(const BridgeProfile &p, double s);
} // namespace livebridge
