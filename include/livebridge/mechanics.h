#pragma once

#include <deal.II/base/parameter_handler.h>

namespace livebridge
{
  /**
   * Tissue mechanics: the aggregate behaves as a viscous liquid with surface
   * tension sigma against the medium that wets the plates at Young angle
   * theta (measured inside the tissue).
   */
  struct MechanicsParameters
  {
    /** Tissue surface tension sigma [mN/m]. */
    double surface_tension = 6.0;
    /** Tissue viscosity eta [Pa s]. */
    double viscosity = 2.0e5;
    /** Young contact angle theta on the plates [degrees]. */
    double contact_angle_degrees = 90.0;

    void
    declare(dealii::ParameterHandler &prm);

    /** Contact angle in radians. */
    double
    contact_angle() const;
  };
} // namespace livebridge
