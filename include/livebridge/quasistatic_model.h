#pragma once

#include <livebridge/biology.h>
#include <livebridge/young_laplace.h>

namespace livebridge
{
  /**
   * The quasi-static level: the bridge is at each instant the Young-Laplace
   * bridge of its current volume V at gap b and angle theta, and V follows
   *   dV/dt = alpha lambda A_free(V) - 2 * 2 pi r_c(V) h v_s(t),
   * growth in a rim of depth lambda under the free surface and loss through
   * the two feet into the films. It ruptures when V falls below the
   * stability limit V_min(b, theta). For theta = 90° it is the cylinder
   * model. Units: µm, h.
   */
  class QuasistaticBridge
  {
  public:
    QuasistaticBridge(const BiologyParameters &biology,
                      double                   plate_gap,
                      double                   contact_angle);

    /** Right-hand side of the volume balance at time t and volume V. */
    double
    volume_rate(double t, double V) const;
    /** Growth rate alpha lambda A_free and film loss 4 pi r_c h v_s. */
    std::pair<double, double>
    growth_and_loss(double t, double V) const;

    /** Equilibrium shape of volume V (warm-started from the last one). */
    const BridgeProfile &
    shape(double V) const;

    /** Stability limit of the family (computed on first use). */
    const StabilityLimit &
    stability_limit(double V_start) const;

    const YoungLaplaceBridge &
    bridge() const
    {
      return young_laplace;
    }

  private:
    const BiologyParameters  biology;
    const YoungLaplaceBridge young_laplace;
    mutable BridgeProfile    last_shape;
    mutable bool             have_shape = false;
    mutable StabilityLimit   limit;
    mutable bool             have_limit = false;
  };
} // namespace livebridge
