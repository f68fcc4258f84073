#include <deal.II/base/numbers.h>

#include <livebridge/geometry.h>
#include <livebridge/input_error.h>
#include <livebridge/output.h>

namespace livebridge
{
  void
  GeometryParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Geometry");
    prm.add_parameter("Dimension",
                      dimension,
                      "Spatial dimension of the phase-field mesh: 2 (with "
                      "'Coordinates') or 3. The reduced levels ignore it.",
                      Patterns::Integer(2, 3));
    prm.add_parameter("Coordinates",
                      coordinates,
                      "For Dimension = 2: 'axisymmetric' solves on the (r,z) "
                      "half-plane with r-weighted integrals, 'cartesian' on a "
                      "plane (a planar bridge; phase-field level only, an "
                      "input error at ode and quasistatic). Ignored in 3D.",
                      Patterns::Selection("axisymmetric|cartesian"));
    prm.add_parameter("Aggregate radius",
                      aggregate_radius,
                      "[µm] Radius R0 of the spherical aggregate before it is "
                      "compressed; its volume V0 = 4/3 pi R0^3 is the initial "
                      "tissue volume. Paper: 50-200 µm.",
                      Patterns::Double(1.0, 1.0e4));
    prm.add_parameter(
      "Compression ratio",
      compression_ratio,
      "[-] C = 1 - b/(2 R0): the plate gap is b = 2 R0 (1 - C). "
      "Paper: 0.3-0.4. Ignored when 'Plate gap' > 0.",
      Patterns::Double(0.0, 0.95));
    prm.add_parameter("Plate gap",
                      plate_gap_input,
                      "[µm] Plate separation b. When > 0 it overrides "
                      "'Compression ratio'; 0 derives b from C. Must be at "
                      "least 1 µm and below 2 R0 (the plates must touch the "
                      "aggregate).",
                      Patterns::Double(0.0, 2.0e4));
    prm.add_parameter("Domain radius",
                      domain_radius,
                      "[µm] Radius at which the phase-field domain between the "
                      "plates is truncated.",
                      Patterns::Double(1.0, 1.0e5));
    prm.add_parameter(
      "Plate separation speed",
      plate_separation_speed,
      "[µm/h] The gap widens as b(t) = b + speed t, to pull a bridge apart as "
      "in the paper's Fig. 2i; the summary reports the gap at tearing "
      "(rupture) in units of the initial b (gap_at_tearing_over_b). Level "
      "ode: a cylinder of volume pi R1^2 b(t) (closed form; it tears only at "
      "Model/Rupture radius); quasistatic: the Young-Laplace bridge at gap "
      "b(t), torn when its volume falls below the stability limit V_min(b(t)) "
      "= V_min(b) (b(t)/b)^3; phasefield: the mesh is stretched between the "
      "plates with the matching ALE term. 0: fixed plates. Range 0-1e4.",
      Patterns::Double(0.0, 1.0e4));
    prm.leave_subsection();
  }

  void
  GeometryParameters::finalize(const std::string &source)
  {
    if (plate_gap_input > 0.0)
      {
        if (plate_gap_input < 1.0)
          throw_input_error(source,
                            "Geometry/Plate gap",
                            format_number(plate_gap_input),
                            "must be 0 (b from Compression ratio) or at least "
                            "1 µm");
        if (plate_gap_input >= 2.0 * aggregate_radius)
          throw_input_error(source,
                            "Geometry/Plate gap",
                            format_number(plate_gap_input),
                            "must be below 2 * Geometry/Aggregate radius = " +
                              format_number(2.0 * aggregate_radius) + " µm");
        b = plate_gap_input;
      }
    else
      b = 2.0 * aggregate_radius * (1.0 - compression_ratio);
  }

  double
  GeometryParameters::initial_volume() const
  {
    return 4.0 / 3.0 * dealii::numbers::PI * aggregate_radius *
           aggregate_radius * aggregate_radius;
  }
} // namespace livebridge
