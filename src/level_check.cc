#include <livebridge/input_error.h>
#include <livebridge/level_check.h>
#include <livebridge/output.h>
#include <livebridge/phase_field/time_scheme.h>

namespace livebridge
{
  void
  check_level(const SceneParameters &parameters, const std::string &level)
  {
    const auto &pf        = parameters.phase_field;
    const auto &mechanics = parameters.mechanics;
    const auto &geometry  = parameters.geometry;
    // the declared defaults
    const MechanicsParameters               default_mechanics;
    const phase_field::PhaseFieldParameters default_pf;

    const auto fail = [&](const std::string &parameter,
                          const std::string &value,
                          const std::string &why) {
      throw_input_error(parameters.source(),
                        parameter,
                        value,
                        "not available at Model/Level = " + level + ": " + why);
    };

    if (level == "ode" || level == "quasistatic")
      {
        if (level == "ode" && mechanics.contact_angle_degrees !=
                                default_mechanics.contact_angle_degrees)
          fail("Mechanics/Contact angle",
               format_number(mechanics.contact_angle_degrees),
               "the cylinder model is a straight cylinder (90 degrees); "
               "other angles need quasistatic or phasefield");
        if (geometry.dimension == 2 && geometry.coordinates == "cartesian")
          fail("Geometry/Coordinates",
               geometry.coordinates,
               "a planar bridge (Dimension = 2); the reduced levels solve "
               "the axisymmetric bridge");
        if (pf.free_energy == "double well")
          fail("Phase field/Free energy",
               pf.free_energy,
               "a phase-field free energy without tissue tension or "
               "wetting; the reduced levels solve the tissue bridge");
        if (pf.shape == "sessile cap" || pf.shape == "cosine")
          fail("Initial condition/Shape",
               pf.shape,
               "not a bridge between the plates; the reduced levels start "
               "from the bridge of the initial volume (compressed sphere or "
               "cylinder)");
        if (pf.contact_line_mobility != default_pf.contact_line_mobility)
          fail("Mechanics/Contact line mobility",
               format_number(pf.contact_line_mobility),
               "the reduced levels have static wetting, the Young angle at "
               "every instant (Contact line mobility = 0)");
      }
    else if (level == "phasefield")
      {
        if (pf.min_dt > pf.max_dt)
          throw_input_error(parameters.source(),
                            "Phase field/Time stepping/Minimum time step",
                            format_number(pf.min_dt),
                            "must not exceed Maximum time step (" +
                              format_number(pf.max_dt) + ")");
        if (pf.free_energy == "double well")
          {
            if (pf.korteweg_mobility)
              fail("Phase field/Korteweg mobility",
                   "true",
                   "it adds the tissue's Darcy permeability to the "
                   "mobility and needs Phase field/Free energy = tissue, "
                   "not double well");
            if (pf.mobility == 0)
              throw_input_error(parameters.source(),
                                "Phase field/Mobility",
                                "0",
                                "must be > 0 with Free energy = double well "
                                "(0 derives it from the tissue viscosity)");
            if (mechanics.contact_angle_degrees !=
                default_mechanics.contact_angle_degrees)
              fail("Mechanics/Contact angle",
                   format_number(mechanics.contact_angle_degrees),
                   "Phase field/Free energy = double well has no wetting "
                   "energy (its contact angle is 90 degrees); use tissue");
            if (mechanics.surface_tension != default_mechanics.surface_tension)
              fail("Mechanics/Surface tension",
                   format_number(mechanics.surface_tension),
                   "with Phase field/Free energy = double well the tension "
                   "follows from Double well height and Gradient "
                   "coefficient; use tissue");
          }
        if (geometry.plate_separation_speed > 0 &&
            !phase_field::create_time_scheme(pf.scheme)
               ->supports_moving_plates())
          throw_input_error(parameters.source(),
                            "Phase field/Time stepping/Scheme",
                            pf.scheme,
                            "moving plates (Geometry/Plate separation speed > "
                            "0) need Scheme = implicit, convex splitting or "
                            "stabilised linear (the ALE mass term is first "
                            "order)");
        if (pf.scheme == "ida")
          {
            const auto ida_needs = [&](const std::string &what) {
              throw_input_error(parameters.source(),
                                "Phase field/Time stepping/Scheme",
                                pf.scheme,
                                "SUNDIALS IDA integrates a fixed mesh of a "
                                "closed system with a smooth free energy: " +
                                  what);
            };
            if (pf.free_energy == "tissue obstacle")
              ida_needs("not with Free energy = tissue obstacle (a "
                        "variational inequality); use double well or tissue");
            if (pf.refinement_interval > 0)
              ida_needs("set Mesh/Refinement interval = 0");
            if (parameters.biology.growth)
              ida_needs("set Biology/Growth = false");
            if (parameters.film.active)
              ida_needs("set Film/Active = false");
            if (parameters.model.flow == "darcy" && parameters.flow.korteweg)
              ida_needs("not with the Korteweg-driven Darcy flow (Model/Flow "
                        "= darcy with Flow/Korteweg = true)");
          }
        if (pf.scheme == "stabilised linear" &&
            pf.free_energy == "tissue obstacle")
          throw_input_error(parameters.source(),
                            "Phase field/Time stepping/Scheme",
                            pf.scheme,
                            "not with Free energy = tissue obstacle: its "
                            "stiff wells outside [0, 1] would need a "
                            "stabiliser of their curvature; use implicit, "
                            "convex splitting or bdf2");
      }
  }

  void
  check_level(const SceneParameters &parameters)
  {
    check_level(parameters, parameters.model.level);
  }
} // namespace livebridge
