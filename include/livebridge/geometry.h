#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace livebridge
{
  /**
   * Geometry of a confined aggregate: a sphere of radius R0 squeezed between
   * two parallel plates at z = -b/2 and z = +b/2. The gap is either given
   * directly (Plate gap > 0) or through the compression ratio C = 1 - b/(2 R0).
   * Lengths in µm.
   */
  struct GeometryParameters
  {
    /** Spatial dimension of the phase-field mesh (2 or 3). */
    unsigned int dimension = 2;
    /** "axisymmetric" (r,z) half-plane or "cartesian" (only used with 2D). */
    std::string coordinates = "axisymmetric";
    /** Aggregate radius R0 before compression [µm]. */
    double aggregate_radius = 180.0;
    /** Compression ratio C = 1 - b/(2 R0) [-]. */
    double compression_ratio = 0.3;
    /** Plate gap b [µm]; 0 means "derive b from C". */
    double plate_gap_input = 0.0;
    /** Radius at which the phase-field domain is truncated [µm]. */
    double domain_radius = 400.0;
    /** Speed at which the plates move apart [µm/h] (every level). */
    double plate_separation_speed = 0.0;

    void
    declare(dealii::ParameterHandler &prm);

    /** Derived quantities; call after parsing. Throws InputError. */
    void
    finalize(const std::string &source);

    /** Plate gap b [µm]. */
    double
    plate_gap() const
    {
      return b;
    }
    /** Compression ratio actually used (recomputed when the gap is given). */
    double
    effective_compression_ratio() const
    {
      return 1.0 - b / (2.0 * aggregate_radius);
    }
    /** Aggregate volume V0 = 4/3 pi R0^3 [µm^3]. */
    double
    initial_volume() const;
    bool
    axisymmetric() const
    {
      return dimension == 2 && coordinates == "axisymmetric";
    }

  private:
    double b = 0.0;
  };
} // namespace livebridge
