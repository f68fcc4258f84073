#include <deal.II/base/numbers.h>

#include <livebridge/mechanics.h>

namespace livebridge
{
  void
  MechanicsParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Mechanics");
    prm.add_parameter("Surface tension",
                      surface_tension,
                      "[mN/m] Tissue-medium surface tension sigma. Paper: "
                      "about 6 mN/m. The reduced levels' shapes and rates do "
                      "not depend on it (only the quasi-static energy does).",
                      Patterns::Double(1.0e-6, 1.0e3));
    prm.add_parameter("Viscosity",
                      viscosity,
                      "[Pa s] Tissue viscosity eta; sets the capillary "
                      "relaxation time eta R/sigma (phase-field level; the "
                      "reduced levels are the limit of fast relaxation and "
                      "do not depend on it).",
                      Patterns::Double(1.0e-6, 1.0e12));
    prm.add_parameter("Contact angle",
                      contact_angle_degrees,
                      "[degrees] Young contact angle theta of the tissue on "
                      "the plates, measured inside the tissue: < 90 wets "
                      "(concave bridge), 90 gives the cylinder of the paper's "
                      "model. Not measured in the paper. Level ode is that "
                      "cylinder: another angle is an input error there.",
                      Patterns::Double(1.0, 179.0));
    prm.leave_subsection();
  }

  double
  MechanicsParameters::contact_angle() const
  {
    return contact_angle_degrees * dealii::numbers::PI / 180.0;
  }
} // namespace livebridge
